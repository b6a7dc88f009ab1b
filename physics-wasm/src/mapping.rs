//! Mappings: (u, v) ∈ [0,1]² → desired joint angles, bilinear over a grid of key poses.
//! Evaluated here, in wasm, so that main simulation, rollouts and replays agree to the bit.
//!
//! A Sim's mappings live in its `MappingTable`, beside the constant `Model`: they start as the
//! character's own and grow by `Sim::add_mapping`. The state names the active one by its index
//! in the table, so the table is part of what a snapshot needs to mean the same thing, and its
//! identity (below) is what the snapshot header carries.

use crate::hash::Fnv1a;
use crate::model::{Model, MAX_COORDS, MAX_MAPPINGS};
use std::fmt::Write;

/// grid points per side of a mapping, at most
pub const MAX_GRID: usize = 16;
/// longest name of a mapping added at run time, in UTF-8 bytes (the characters' own are not held
/// to it)
pub const MAX_NAME_BYTES: usize = 40;

/// A grid of key poses over the input square, interpolated bilinearly.
// The derived Debug text (type name, field names and order) is hashed into the identity: renaming
// or reordering these fields changes every snapshot's header and every golden hash.
#[derive(Clone, Debug)]
pub struct Mapping {
    pub name: String,
    /// grid points along u (columns) and v (rows); poses[row * nu + col], each `dof` angles in rad
    pub nu: usize,
    pub nv: usize,
    pub poses: Vec<Vec<f64>>,
    /// joint index pairs swapped by the mirror switch (the paper's Tab)
    pub mirror: Vec<(usize, usize)>,
}

impl Mapping {
    /// Builds a mapping from a grid given in degrees, rows along v.
    pub fn from_grid(name: &str, nu: usize, nv: usize, poses_deg: &[Vec<Vec<f64>>], dof: usize, mirror: &[(usize, usize)]) -> Result<Mapping, String> {
        if !(1..=MAX_GRID).contains(&nu) || !(1..=MAX_GRID).contains(&nv) {
            return Err(format!("mapping '{name}': grid must be 1..{MAX_GRID} × 1..{MAX_GRID}, got {nu} × {nv}"));
        }
        if poses_deg.len() != nv || poses_deg.iter().any(|r| r.len() != nu) {
            return Err(format!("mapping '{name}': posesDeg must be {nv} rows of {nu} poses"));
        }
        let mut poses = Vec::with_capacity(nu * nv);
        for row in poses_deg {
            for pose in row {
                if pose.len() != dof {
                    return Err(format!("mapping '{name}': each pose needs {dof} angles, got {}", pose.len()));
                }
                if pose.iter().any(|a| !a.is_finite()) {
                    return Err(format!("mapping '{name}': angles must be finite"));
                }
                poses.push(pose.iter().map(|a| a.to_radians()).collect());
            }
        }
        for &(a, b) in mirror {
            if a >= dof || b >= dof || a == b {
                return Err(format!("mapping '{name}': bad mirror pair ({a}, {b})"));
            }
        }
        Ok(Mapping { name: name.to_string(), nu, nv, poses, mirror: mirror.to_vec() })
    }
}

/// The mappings a Sim holds, in order (the state's `mapping` indexes them), and the identity of
/// its model together with them.
#[derive(Clone, Debug)]
pub struct MappingTable {
    list: Vec<Mapping>,
    identity: u64,
}

impl MappingTable {
    /// The table of a character's own mappings (at least one, at most MAX_MAPPINGS: the spec
    /// checks that).
    pub fn new(model: &Model, own: Vec<Mapping>) -> MappingTable {
        let mut t = MappingTable { list: own, identity: 0 };
        t.refresh_identity(model);
        t
    }

    /// 64-bit identity of everything that shapes the motion: the model's physics and this table.
    /// A snapshot carries it, so one taken with another character, or with other mappings
    /// (a custom mapping added, replaced, or missing) is refused whole.
    #[inline]
    #[must_use]
    pub fn identity(&self) -> u64 {
        self.identity
    }

    // The text hashed is "{physics}|{mappings:?}", exactly what the identity covered while the
    // mappings lived in the Model, so snapshots and golden hashes are unchanged by the move.
    fn refresh_identity(&mut self, model: &Model) {
        let mut h = Fnv1a::new();
        // writing into the hasher cannot fail
        let _ = write!(h, "{}|{:?}", model.physics, self.list);
        self.identity = h.finish();
    }

    #[inline]
    #[must_use]
    pub fn len(&self) -> usize {
        self.list.len()
    }

    /// never true: a character has at least one mapping
    #[inline]
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// # Panics
    /// if `i` is not below `len()`; the state's index always is (restore checks it)
    #[inline]
    #[must_use]
    pub fn get(&self, i: usize) -> &Mapping {
        &self.list[i]
    }

    pub fn index(&self, name: &str) -> Option<usize> {
        self.list.iter().position(|m| m.name == name)
    }

    pub fn names(&self) -> Vec<String> {
        self.list.iter().map(|m| m.name.clone()).collect()
    }

    /// Adds a mapping, or replaces the one of the same name in its place; returns its index.
    /// A new name beyond MAX_MAPPINGS is refused and the table is unchanged.
    pub fn insert(&mut self, model: &Model, mapping: Mapping) -> Result<usize, String> {
        let at = match self.index(&mapping.name) {
            Some(i) => {
                self.list[i] = mapping;
                i
            }
            None => {
                if self.list.len() >= MAX_MAPPINGS {
                    return Err(format!("addMapping: '{}' has {MAX_MAPPINGS} mappings already", model.name));
                }
                self.list.push(mapping);
                self.list.len() - 1
            }
        };
        self.refresh_identity(model);
        Ok(at)
    }
}

/// Desired joint angles for input (u, v); the mirror switch swaps the mapping's joint pairs.
pub fn evaluate(m: &Mapping, u: f64, v: f64, mirror: bool, dof: usize, out: &mut [f64; MAX_COORDS]) {
    let (i0, i1, tu) = cell(m.nu, u);
    let (j0, j1, tv) = cell(m.nv, v);
    let p00 = &m.poses[j0 * m.nu + i0];
    let p10 = &m.poses[j0 * m.nu + i1];
    let p01 = &m.poses[j1 * m.nu + i0];
    let p11 = &m.poses[j1 * m.nu + i1];
    for d in 0..dof {
        let bottom = p00[d] + tu * (p10[d] - p00[d]);
        let top = p01[d] + tu * (p11[d] - p01[d]);
        out[d] = bottom + tv * (top - bottom);
    }
    if mirror {
        for &(a, b) in &m.mirror {
            out.swap(a, b);
        }
    }
}

/// grid cell and fraction along one axis of n points spread over [0, 1]
fn cell(n: usize, x: f64) -> (usize, usize, f64) {
    if n == 1 {
        return (0, 0, 0.0);
    }
    let g = x.clamp(0.0, 1.0) * (n - 1) as f64;
    let i = (g as usize).min(n - 2);
    (i, i + 1, g - i as f64)
}
