//! Mappings: (u, v) ∈ [0,1]² → desired joint angles, bilinear over a grid of key poses.
//! Evaluated here, in wasm, so that main simulation, rollouts and replays agree to the bit.

use crate::model::{Mapping, MAX_COORDS};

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
