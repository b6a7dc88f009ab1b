//! Kinematics: generalised coordinates → link poses, Jacobians, velocities.
//!
//! Link frames sit at each link's centre of mass. For a joint of link i with parent p:
//!   joint point  p_i = c_p + R(φ_p)·a_parent = c_i + R(φ_i)·a_child,   φ_i = φ_p + q_i.
//! A rotational coordinate k turns everything distal of its pivot (the root COM for the root
//! angle, the joint point for a joint), so a point x on a link it moves has ∂x/∂q_k = perp(x − pivot_k).
//! With COM coordinates the whole-body COM must stay put when q_k changes, so the COM's own
//! Jacobian J_G = Σ m_i J_i / M is subtracted from every column.

use crate::model::{Model, MAX_COORDS, MAX_LINKS};
use crate::state::State;
use glam::DVec2;

/// perp(v) = ẑ × v: the velocity of v under a unit counter-clockwise rotation
#[inline]
#[must_use]
pub fn perp(v: DVec2) -> DVec2 {
    DVec2::new(-v.y, v.x)
}

/// Per-step scratch: derived from the state, never part of it.
#[derive(Clone)]
pub struct Workspace {
    /// link angle, COM position, and cos/sin of the angle
    pub angle: [f64; MAX_LINKS],
    pub rot: [DVec2; MAX_LINKS],
    pub pos: [DVec2; MAX_LINKS],
    /// joint point of each non-root link (the root's entry is its COM: the root angle's pivot)
    pub pivot: [DVec2; MAX_LINKS],
    /// own[i][k] = perp(c_i − pivot_k), filled for the coordinates k in model.moving[i] only
    pub own: [[DVec2; MAX_COORDS]; MAX_LINKS],
    /// COM Jacobian J_G[k] = Σ m_i own[i][k] / M; a floating body's link Jacobian is own − J_G
    pub jac_com: [DVec2; MAX_COORDS],
    /// velocities (world frame): link COM linear, link angular, coordinate rates
    pub vel: [DVec2; MAX_LINKS],
    pub omega: [f64; MAX_LINKS],
    pub qd: [f64; MAX_COORDS],
    pub com_vel: DVec2,
    /// the mass matrix at the step's start and its Cholesky factor (`step::derive`), and the mass
    /// matrix at the step's midpoint: held here and written in place, so that a step does not
    /// build and move them on the stack
    pub mass: [[f64; MAX_COORDS]; MAX_COORDS],
    pub chol: [[f64; MAX_COORDS]; MAX_COORDS],
    pub mid: [[f64; MAX_COORDS]; MAX_COORDS],
    /// the (COM, coordinates) the poses above were computed from, bit for bit, if any: a rollout
    /// reads the poses of the state it then steps from, and a step's first stage is those poses,
    /// so they are computed once (a Workspace serves one model)
    posed: Option<[u64; MAX_COORDS + 2]>,
}

impl Default for Workspace {
    fn default() -> Self {
        Self::new()
    }
}

impl Workspace {
    pub fn new() -> Workspace {
        Workspace {
            angle: [0.0; MAX_LINKS],
            rot: [DVec2::X; MAX_LINKS],
            pos: [DVec2::ZERO; MAX_LINKS],
            pivot: [DVec2::ZERO; MAX_LINKS],
            own: [[DVec2::ZERO; MAX_COORDS]; MAX_LINKS],
            jac_com: [DVec2::ZERO; MAX_COORDS],
            vel: [DVec2::ZERO; MAX_LINKS],
            omega: [0.0; MAX_LINKS],
            qd: [0.0; MAX_COORDS],
            com_vel: DVec2::ZERO,
            mass: [[0.0; MAX_COORDS]; MAX_COORDS],
            chol: [[0.0; MAX_COORDS]; MAX_COORDS],
            mid: [[0.0; MAX_COORDS]; MAX_COORDS],
            posed: None,
        }
    }

    /// a point given in link i's frame, in the world
    #[inline]
    #[must_use]
    pub fn world(&self, link: usize, local: DVec2) -> DVec2 {
        self.pos[link] + self.rot[link].rotate(local)
    }

    #[inline]
    #[must_use]
    pub fn contact_point(&self, model: &Model, c: usize) -> DVec2 {
        let cp = &model.contacts[c];
        self.world(cp.link, cp.point)
    }

    /// velocity of a world point rigidly attached to link i
    #[inline]
    #[must_use]
    pub fn point_velocity(&self, link: usize, x: DVec2) -> DVec2 {
        self.vel[link] + self.omega[link] * perp(x - self.pos[link])
    }

    /// Linear Jacobian of a world point x on `link`, every rotational coordinate, into `out`
    /// (COM-corrected when floating).
    #[inline]
    pub fn point_jacobian(&self, model: &Model, link: usize, x: DVec2, out: &mut [DVec2; MAX_COORDS]) {
        let nc = model.coords();
        if model.floating {
            for k in 0..nc {
                out[k] = -self.jac_com[k];
            }
        } else {
            out[..nc].fill(DVec2::ZERO);
        }
        for &k in &model.moving[link] {
            out[k] += perp(x - self.pivot[link_of_coord(model, k)]);
        }
    }

    /// the link Jacobian column J_i[k] (COM-corrected when floating)
    #[inline]
    #[must_use]
    pub fn link_jacobian(&self, model: &Model, i: usize, k: usize) -> DVec2 {
        let own = if model.moving[i].contains(&k) { self.own[i][k] } else { DVec2::ZERO };
        if model.floating { own - self.jac_com[k] } else { own }
    }
}

/// the link whose angle coordinate k sets relative to its parent (the root for the root angle)
#[inline]
#[must_use]
pub fn link_of_coord(model: &Model, k: usize) -> usize {
    if model.floating { k } else { k + 1 }
}

/// Link angles and positions from the state's coordinates.
pub fn positions(model: &Model, s: &State, ws: &mut Workspace) {
    pose(model, &s.com, &s.q, ws);
}

/// Link angles and positions at the COM `com` and the coordinates `q`; nothing is recomputed
/// when the workspace already holds the poses of these very bits.
pub fn pose(model: &Model, com: &[f64; 2], q: &[f64; MAX_COORDS], ws: &mut Workspace) {
    let nc = model.coords();
    let same = |a: &[f64], b: &[u64]| a.iter().zip(b).all(|(x, y)| x.to_bits() == *y);
    if let Some(key) = &ws.posed {
        if same(com, &key[..2]) && same(&q[..nc], &key[2..2 + nc]) {
            return;
        }
    }
    let mut key = [0u64; MAX_COORDS + 2];
    key[0] = com[0].to_bits();
    key[1] = com[1].to_bits();
    for k in 0..nc {
        key[2 + k] = q[k].to_bits();
    }
    ws.posed = Some(key);
    let n = model.links.len();
    let off = usize::from(model.floating);
    ws.angle[0] = if model.floating { q[0] } else { model.root_angle };
    ws.rot[0] = DVec2::from_angle(ws.angle[0]);
    ws.pos[0] = if model.floating { DVec2::ZERO } else { model.root_position };
    for i in 1..n {
        let l = &model.links[i];
        let p = l.parent.unwrap_or(0);
        ws.angle[i] = ws.angle[p] + q[off + i - 1];
        ws.rot[i] = DVec2::from_angle(ws.angle[i]);
        let joint = ws.pos[p] + ws.rot[p].rotate(l.parent_anchor);
        ws.pivot[i] = joint;
        ws.pos[i] = joint - ws.rot[i].rotate(l.child_anchor);
    }
    if model.floating {
        // shift so that the mass-weighted centre lands on the state's COM
        let mut g = DVec2::ZERO;
        for i in 0..n {
            g += model.links[i].mass * ws.pos[i];
        }
        let shift = DVec2::new(com[0], com[1]) - g / model.mass;
        for i in 0..n {
            ws.pos[i] += shift;
            ws.pivot[i] += shift;
        }
    }
    ws.pivot[0] = ws.pos[0];
}

/// Jacobians of every link COM for the rotational coordinates, sparse: only the coordinates that
/// move a link touch it.
pub fn jacobians(model: &Model, ws: &mut Workspace) {
    for k in 0..model.coords() {
        let pivot = ws.pivot[link_of_coord(model, k)];
        let mut jg = DVec2::ZERO;
        for &i in &model.moved_by[k] {
            let col = perp(ws.pos[i] - pivot);
            ws.own[i][k] = col;
            jg += model.links[i].mass * col;
        }
        ws.jac_com[k] = jg / model.mass;
    }
}

/// Link velocities from coordinate rates `ws.qd` and `ws.com_vel`:
/// v_i = ċ + Σ_k (own_i[k] − J_G[k]) q̇_k = ċ − Σ_k J_G[k] q̇_k + Σ_{k moves i} own_i[k] q̇_k.
pub fn velocities(model: &Model, ws: &mut Workspace) {
    let nc = model.coords();
    let mut base = ws.com_vel;
    if model.floating {
        for k in 0..nc {
            base -= ws.jac_com[k] * ws.qd[k];
        }
    }
    for i in 0..model.links.len() {
        let mut v = base;
        let mut w = 0.0;
        for &k in &model.moving[i] {
            v += ws.own[i][k] * ws.qd[k];
            w += ws.qd[k];
        }
        ws.vel[i] = v;
        ws.omega[i] = w;
    }
}
