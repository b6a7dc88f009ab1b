//! Penalty contact against the world's surfaces (world.rs: the ground, boxes, steps, ramps) with
//! Coulomb friction through stick anchors.
//!
//! Each contact point inside a solid touches one face (`World::touch`: the unburied face it crossed
//! last over the solids it is inside, or the one it touched before while that is nearly as near). With
//! n that face's outward normal, t = (n.y, −n.x) its tangent and depth = c − n·x:
//! Normal: Fn = kn·depth − cn·(v·n), never negative (the surface pushes, never pulls).
//! Tangential: a spring-damper to the anchor, Ft = −kt (x·t − a) − ct (v·t), clamped to |Ft| ≤ μ Fn
//! with the face's own μ. When the clamp binds the point slides: the anchor is dragged to
//! x·t + Ft/kt, so that the spring alone holds exactly the cone's force. Anchors are state (the
//! paper's §3.4 pitfall): a restored simulation that lost them would slip where the original sticks.
//!
//! How an anchor is kept on a slanted or side face: as a coordinate along that face's tangent,
//! a = x·t (on level ground a = x, as before worlds). The contact flag names the face, as its
//! index plus one (0 off), so the anchor is read on the line it was set on; a point that comes to
//! touch another face has its anchor put where it is, along the new face.
//!
use crate::forces::{ContactRows, Forces, MAX_RATES};
use crate::kinematics::Workspace;
use crate::model::{Model, MAX_COORDS};
use crate::state::State;
use glam::DVec2;

/// the Jacobian row of a world point x on `link` along direction `dir`, over x' = (ċ', q̇')
fn row_jacobian(model: &Model, jac: &[DVec2; MAX_COORDS], dir: DVec2, g: &mut [f64; MAX_RATES]) {
    let off = model.coord_offset();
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
        let held = if s.contact_active[c] == 0.0 { None } else { Some(s.contact_active[c] as usize - 1) };
        let v = ws.point_velocity(link, x);
        let Some(touch) = model.world.touch(x, v, held) else {
            s.contact_active[c] = 0.0;
            s.anchors[c] = 0.0;
            continue;
        };
        let face = &model.world.faces[touch.face];
        let (depth, along) = (touch.depth, x.dot(face.t));
        if held != Some(touch.face) {
            s.contact_active[c] = (touch.face + 1) as f64;
            s.anchors[c] = along;
        }
        let mu = face.mu.unwrap_or(gr.mu);
        // A point leaving the surface faster than its spring pushes starts outside the solve; the
        // active set (solve.rs) brings it back if the solved motion presses it in after all.
        let pushing = gr.kn * depth - gr.cn * v.dot(face.n) > 0.0;
        let mut jac = [DVec2::ZERO; MAX_COORDS];
        ws.point_jacobian(model, link, x, &mut jac);
        push_row(model, &jac, face.n, gr.kn * depth, gr.cn + dt * gr.kn, (c, along, mu), true, pushing, f, rows);
        // Always a row, sliding or not: whether the point sticks is decided at the solved rates,
        // not from the explicit forces at the step's start, which at an impact (ẏ large and
        // negative) give a cone far wider than the step's and pumped energy into the feet.
        let spring = -gr.kt * (along - s.anchors[c]);
        push_row(model, &jac, face.t, spring, gr.ct + dt * gr.kt, (c, along, mu), false, pushing, f, rows);
    }
}

/// How many sub-steps contact point c asks of this step (1 if none): a point that will strike a
/// surface within the step, or is pressing into one faster than IMPACT_SPEED, is split so that it
/// gains at most IMPACT_DEPTH of depth per sub-step. On the flat ground this is the test of before
/// worlds, exactly; elsewhere it is a swept test of the point's path over the step against every
/// solid (`World::strike`), so a point at hop speed (3 m/s: 16.7 mm a step) meets a 5 cm step's
/// side in 2 mm sub-steps and is pushed back by the side, not up through the corner. `deep` is
/// `impact_deep`'s, the same for every point of the step.
#[allow(clippy::too_many_arguments)]
pub fn substeps(model: &Model, s: &State, ws: &Workspace, c: usize, impact_depth: f64, deep: f64, impact_speed: f64, max: u32) -> u32 {
    let x = ws.contact_point(model, c);
    let v = ws.point_velocity(model.contacts[c].link, x);
    let fall = if model.world.is_flat() {
        let fall = -v.y * model.dt;
        if x.y > 0.0 { (x.y < fall).then_some(fall) } else { in_impact(-x.y, -v.y, deep, impact_speed, model.dt) }
    } else {
        let held = if s.contact_active[c] == 0.0 { None } else { Some(s.contact_active[c] as usize - 1) };
        match model.world.touch(x, v, held) {
            Some(t) => in_impact(t.depth, -v.dot(model.world.faces[t.face].n), deep, impact_speed, model.dt),
            None => model.world.strike(x, v, model.dt),
        }
    };
    match fall {
        Some(fall) => libm::ceil(fall / impact_depth).clamp(1.0, f64::from(max)) as u32,
        None => 1,
    }
}

/// A touching point `depth` deep, pressing in at `into` (negative: coming out), asks for sub-steps
/// for the whole of an impact, not only its approach: while it presses in fast, while it is far
/// deeper than it would rest (`deep`, the bounce's turn), and while it springs back out fast.
/// The bounce's contact mode is about as fast as the step (ω·dt ≈ 1 for a 2 kg block on three
/// points), so whole steps around its deepest point made the restitution depend on the phase of
/// touch-down.
fn in_impact(depth: f64, into: f64, deep: f64, impact_speed: f64, dt: f64) -> Option<f64> {
    if into.abs() > impact_speed {
        Some(into.abs() * dt)
    } else if depth > deep {
        Some(f64::INFINITY)
    } else {
        None
    }
}

/// How deep a touching point must be to be in an impact's turn: IMPACT_DEEP times as deep as the
/// whole weight would press one point (W/kn), and never less than a sub-step's depth. Only an impact
/// presses a point that hard (a 2 kg block dropped 0.3 m: 5.7 mm, six times its weight's
/// depth); a heavy body loading one foot in a crouch does not (the biped's rollouts: +2 % cost).
pub fn impact_deep(model: &Model, s: &State, impact_depth: f64) -> f64 {
    // |g| by f64::sqrt, which is what glam's length() computes, without libm's software sqrt in wasm
    let g = DVec2::new(s.gravity[0], s.gravity[1]);
    let weight = model.mass * g.dot(g).sqrt();
    (IMPACT_DEEP * weight / model.ground.kn).max(impact_depth)
}

/// See `impact_deep`.
const IMPACT_DEEP: f64 = 3.0;

/// Appends a contact row: a force f0 − c·(g·x') along `dir` at the contact point.
#[allow(clippy::too_many_arguments)]
fn push_row(model: &Model, jac: &[DVec2; MAX_COORDS], dir: DVec2, f0: f64, c: f64, (contact, x, mu): (usize, f64, f64), normal: bool, pushing: bool, f: &mut Forces, rows: &mut ContactRows) {
    let r = &mut rows.0[f.rows];
    row_jacobian(model, jac, dir, &mut r.g);
    r.f0 = f0;
    r.c = c;
    r.contact = contact;
    r.x = x;
    r.normal = normal;
    r.pushing = pushing;
    r.mu = mu;
    f.rows += 1;
}
