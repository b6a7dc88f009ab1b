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
//! Every touching point gets both rows, and whether it pushes, sticks or slides is decided at the
//! solved rates by the active set of the velocity solve (integrate.rs): a normal row that would
//! pull leaves the solve; a tangential row whose force passes μ·Fn' slides, its force becoming
//! ±μ·Fn' at the same end-of-step rates; it stays sliding only while the slip at those rates goes
//! on against it, so friction can stop a slip but not reverse it. (Classing points from the explicit forces at the step's start gave
//! a sliding point μ·(kn·depth − cn·ẏ) for the whole step; at an impact, ẏ large and negative, that
//! reversed the slip and pumped energy into the biped's feet.) `settle` turns the last solve into
//! forces and drags the anchors of sliding points.

use crate::forces::{ContactRows, Forces, Row, MAX_RATES};
use crate::integrate::Mode;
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
        if s.contact_active[c] == 0.0 {
            s.contact_active[c] = 1.0;
            s.anchors[c] = x.x;
        }
        // A point leaving the ground faster than its spring pushes starts outside the solve; the
        // active set (integrate.rs) brings it back if the solved motion presses it in after all.
        let pushing = gr.kn * depth - gr.cn * ws.point_velocity(link, x).y > 0.0;
        let mut jac = [DVec2::ZERO; MAX_COORDS];
        ws.point_jacobian(model, link, x, &mut jac);
        push_row(model, &jac, DVec2::Y, gr.kn * depth, gr.cn + dt * gr.kn, c, true, pushing, f, rows);
        // Always a row, sliding or not: whether the point sticks is decided at the solved rates,
        // not from the explicit forces at the step's start, which at an impact (ẏ large and
        // negative) give a cone far wider than the step's and pumped energy into the feet.
        let spring = -gr.kt * (x.x - s.anchors[c]);
        push_row(model, &jac, DVec2::X, spring, gr.ct + dt * gr.kt, c, false, pushing, f, rows);
    }
}

/// Appends a contact row: a force f0 − c·(g·x') along `dir` at the contact point.
#[allow(clippy::too_many_arguments)]
fn push_row(model: &Model, jac: &[DVec2; MAX_COORDS], dir: DVec2, f0: f64, c: f64, contact: usize, normal: bool, pushing: bool, f: &mut Forces, rows: &mut ContactRows) {
    let r = &mut rows.0[f.rows];
    row_jacobian(model, jac, dir, &mut r.g);
    r.f0 = f0;
    r.c = c;
    r.contact = contact;
    r.normal = normal;
    r.pushing = pushing;
    f.rows += 1;
}

/// A row's implicit force at the rates x': f0 − c·(g·x'), unclamped.
pub fn row_force(model: &Model, r: &Row, rates: &[f64; MAX_RATES]) -> f64 {
    let n = model.coords() + if model.floating { 2 } else { 0 };
    let speed: f64 = (0..n).map(|k| r.g[k] * rates[k]).sum();
    r.f0 - r.c * speed
}

/// The contact forces of the last solve, so that the momenta get the forces the solve saw, each
/// clamped to its bound at the solved rates (all that a capped active set may have left out of
/// bounds). A normal row gives its implicit force if it was in the solve, never a pull, and nothing
/// if it was not: recomputing a dropped row once pushed a foot with (cn + dt·kn)·ẏ', a force
/// nothing had balanced. A sticking row gives its spring-damper force clamped to the cone of that
/// normal force, a sliding row the cone's force. Every tangential row that ends at its cone
/// slides: its anchor is dragged to x + Ft/kt, so that the spring alone holds the cone's force.
/// Returns each row's force in `out` (rows in order, a tangential row right after its normal).
#[allow(clippy::too_many_arguments)]
pub fn settle(model: &Model, s: &mut State, ws: &Workspace, f: &Forces, rows: &ContactRows, rates: &[f64; MAX_RATES], mode: &[Mode], out: &mut [f64]) {
    let mut normal_force = 0.0;
    for i in 0..f.rows {
        let r = &rows.0[i];
        let force = if r.normal {
            normal_force = if mode[i] == Mode::Implicit { row_force(model, r, rates).max(0.0) } else { 0.0 };
            normal_force
        } else {
            let limit = model.ground.mu * normal_force;
            let (force, slides) = match mode[i] {
                Mode::Off => (0.0, true),
                Mode::Slide(sign) => (sign * limit, true),
                Mode::Implicit => {
                    let wanted = row_force(model, r, rates);
                    (wanted.clamp(-limit, limit), wanted.abs() > limit)
                }
            };
            if slides {
                s.anchors[r.contact] = ws.contact_point(model, r.contact).x + force / model.ground.kt;
            }
            force
        };
        out[i] = force;
    }
}
