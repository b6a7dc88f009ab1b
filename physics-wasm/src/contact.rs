//! Penalty ground contact (ground is y = 0) with Coulomb friction through stick anchors.
//!
//! Normal: Fn = kn·depth − cn·ẏ, never negative (the ground pushes, never pulls).
//! Tangential: a spring-damper to the anchor, Ft = −kt (x − a) − ct ẋ, clamped to |Ft| ≤ μ Fn.
//! When the clamp binds the point slides: the anchor is dragged to x + Ft/kt, so that the spring
//! alone holds exactly the cone's force. Anchors are state (the paper's §3.4 pitfall): a restored
//! simulation that lost them would slip where the original sticks.
//!
//! Both springs are linearly implicit in the end-of-step velocity (depth' = depth − dt·ẏ'):
//!   Fn' = kn·depth − (cn + dt·kn)·ẏ',   Ft' = −kt (x − a) − (ct + dt·kt)·ẋ'.
//! Whether a point sticks or slides is decided from the explicit forces at the step's start;
//! a sliding point gets the explicit cone force. After the solve (`settle`) the implicit forces
//! are clamped again: no pull, and no more friction than the cone allows.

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

pub fn ground(model: &Model, s: &mut State, ws: &Workspace, f: &mut Forces, rows: &mut ContactRows) {
    let gr = &model.ground;
    let dt = model.dt;
    for c in 0..model.contacts.len() {
        let link = model.contacts[c].link;
        let x = ws.contact_point(model, c);
        let depth = -x.y;
        if depth <= 0.0 {
            s.contact_active[c] = 0.0;
            s.anchors[c] = 0.0;
            continue;
        }
        let v = ws.point_velocity(link, x);
        if s.contact_active[c] == 0.0 {
            s.contact_active[c] = 1.0;
            s.anchors[c] = x.x;
        }
        let fn_explicit = gr.kn * depth - gr.cn * v.y;
        if fn_explicit <= 0.0 {
            // leaving the ground faster than the spring pushes: no force, the point slides freely
            s.anchors[c] = x.x;
            continue;
        }
        let mut jac = [DVec2::ZERO; MAX_COORDS];
        ws.point_jacobian(model, link, x, &mut jac);
        let r = &mut rows.0[f.rows];
        row_jacobian(model, &jac, DVec2::Y, &mut r.g);
        r.f0 = gr.kn * depth;
        r.c = gr.cn + dt * gr.kn;
        r.contact = c;
        r.normal = true;
        f.rows += 1;

        let limit = gr.mu * fn_explicit;
        let spring = -gr.kt * (x.x - s.anchors[c]);
        let trial = spring - gr.ct * v.x;
        if trial.abs() > limit {
            let ft = limit.copysign(trial);
            s.anchors[c] = x.x + ft / gr.kt;
            add_explicit(model, &jac, DVec2::new(ft, 0.0), f);
        } else {
            let r = &mut rows.0[f.rows];
            row_jacobian(model, &jac, DVec2::X, &mut r.g);
            r.f0 = spring;
            r.c = gr.ct + dt * gr.kt;
            r.contact = c;
            r.normal = false;
            f.rows += 1;
        }
    }
}

fn add_explicit(model: &Model, jac: &[DVec2; MAX_COORDS], force: DVec2, f: &mut Forces) {
    if model.floating {
        f.com += force;
    }
    for k in 0..model.coords() {
        f.q[k] += jac[k].dot(force);
    }
}

/// The implicit contact forces for the solved rates, clamped; slides anchors whose cone binds.
/// Returns each row's force in `out` (rows in order, a tangential row right after its normal).
pub fn settle(model: &Model, s: &mut State, ws: &Workspace, f: &Forces, rows: &ContactRows, rates: &[f64; MAX_RATES], out: &mut [f64]) {
    let n = model.coords() + if model.floating { 2 } else { 0 };
    let mut normal_force = 0.0;
    for i in 0..f.rows {
        let r = &rows.0[i];
        let speed: f64 = (0..n).map(|k| r.g[k] * rates[k]).sum();
        let mut force = r.f0 - r.c * speed;
        if r.normal {
            force = force.max(0.0);
            normal_force = force;
        } else {
            let limit = model.ground.mu * normal_force;
            if force.abs() > limit {
                force = limit.copysign(force);
                let x = ws.contact_point(model, r.contact);
                s.anchors[r.contact] = x.x + force / model.ground.kt;
            }
        }
        out[i] = force;
    }
}
