//! Penalty ground contact (ground is y = 0) with Coulomb friction through stick anchors.
//!
//! Normal: Fn = kn·depth − cn·ẏ, never negative (the ground pushes, never pulls).
//! Tangential: a spring-damper to the anchor, Ft = −kt (x − a) − ct ẋ, clamped to |Ft| ≤ μ Fn.
//! When the clamp binds the point slides: the anchor is dragged to x + Ft/kt, so that the spring
//! alone holds exactly the cone's force. Anchors are state (the paper's §3.4 pitfall): a restored
//! simulation that lost them would slip where the original sticks.
//!
//! Both springs are backward Euler, linearly implicit in the step's rate (depth' = depth − h·ẏ'):
//!   Fn' = kn·depth − (cn + h·kn)·ẏ',   Ft' = −kt (x − a) − (ct + h·kt)·ẋ'.
//! (Not the midpoint: a contact's modes are far faster than the step, and the midpoint would let
//! them ring.)
//! This stage only writes the rows: every touching point gets both, and whether it pushes,
//! sticks or slides is decided at the solved rates by the active set (solve.rs), which also
//! drags the anchors of sliding points (`solve::settle`).

use crate::forces::{ContactRows, Forces, MAX_RATES};
use crate::kinematics::Workspace;
use crate::model::{Model, MAX_COORDS};
use crate::state::State;
use glam::DVec2;

/// the Jacobian row of a world point x on `link` along direction `dir`, over x' = (ċ', q̇')
fn row_jacobian(model: &Model, jac: &[DVec2; MAX_COORDS], dir: DVec2, g: &mut [f64; MAX_RATES]) {
    let off = if model.floating { 2 } else { 0 };
    if model.floating {
        g[0] = dir.x;
        g[1] = dir.y;
    }
    for k in 0..model.coords() {
        g[off + k] = jac[k].dot(dir);
    }
}

pub fn ground(model: &Model, s: &mut State, ws: &Workspace, h: f64, f: &mut Forces, rows: &mut ContactRows) {
    let gr = &model.ground;
    let dt = h;
    for c in 0..model.contacts.len() {
        let link = model.contacts[c].link;
        let x = ws.contact_point(model, c);
        let depth = -x.y;
        if depth <= 0.0 {
            s.contact_active[c] = 0.0;
            s.anchors[c] = 0.0;
            continue;
        }
        if s.contact_active[c] == 0.0 {
            s.contact_active[c] = 1.0;
            s.anchors[c] = x.x;
        }
        // A point leaving the ground faster than its spring pushes starts outside the solve; the
        // active set (solve.rs) brings it back if the solved motion presses it in after all.
        let pushing = gr.kn * depth - gr.cn * ws.point_velocity(link, x).y > 0.0;
        let mut jac = [DVec2::ZERO; MAX_COORDS];
        ws.point_jacobian(model, link, x, &mut jac);
        push_row(model, &jac, DVec2::Y, gr.kn * depth, gr.cn + dt * gr.kn, (c, x.x), true, pushing, f, rows);
        // Always a row, sliding or not: whether the point sticks is decided at the solved rates,
        // not from the explicit forces at the step's start, which at an impact (ẏ large and
        // negative) give a cone far wider than the step's and pumped energy into the feet.
        let spring = -gr.kt * (x.x - s.anchors[c]);
        push_row(model, &jac, DVec2::X, spring, gr.ct + dt * gr.kt, (c, x.x), false, pushing, f, rows);
    }
}

/// Appends a contact row: a force f0 − c·(g·x') along `dir` at the contact point.
#[allow(clippy::too_many_arguments)]
fn push_row(model: &Model, jac: &[DVec2; MAX_COORDS], dir: DVec2, f0: f64, c: f64, (contact, x): (usize, f64), normal: bool, pushing: bool, f: &mut Forces, rows: &mut ContactRows) {
    let r = &mut rows.0[f.rows];
    row_jacobian(model, jac, dir, &mut r.g);
    r.f0 = f0;
    r.c = c;
    r.contact = contact;
    r.x = x;
    r.normal = normal;
    r.pushing = pushing;
    f.rows += 1;
}
