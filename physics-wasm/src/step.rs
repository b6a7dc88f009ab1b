//! One fixed step, as a table of contents of its stages, in a fixed order:
//!   impact? (a contact point about to strike the ground splits the step into sub-steps)
//!   then per (sub-)step of length h:
//!   derive at the start (positions → Jacobians → mass matrix → q̇ = M⁻¹p → velocities)
//!   → PD and joint limits → contact rows
//!   → the midpoint q + ½h·q̇: its mass matrix and smooth forces → active-set velocity solve
//!   → the velocity-product forces at the solved rates → the same factors solved again
//!     (an impact's sub-steps instead: the start's mass matrix and smooth forces → the solve)
//!   → settle the contact forces → kick and drift
//!   → check (finite, within BOUND).
//! Each stage reads the model and the state only, so two equal states give equal next steps.

use crate::dynamics::{cholesky, mass_matrix, solve as cholesky_solve, velocity_forces, Matrix};
use crate::integrate::Kick;
use crate::forces::{ContactRows, Forces, MAX_RATES};
use crate::kinematics::{jacobians, pose, positions, velocities, Workspace};
use crate::model::{Model, MAX_COORDS};
use crate::snapshot::BOUND;
use crate::state::State;
use crate::{integrate, solve};
use glam::DVec2;

/// Sub-steps of an impact step at most. A point striking the ground is first seen inside it up
/// to |ẏ|·dt deep (13.5 mm at 2.4 m/s for dt = 1/180 s), which made landings depend on the
/// phase of the step at touch-down; sub-steps bound that to IMPACT_DEPTH. The impact's turn and
/// rebound are sub-stepped too (contact.rs); at 8 a dropped block's restitution still varied
/// ±15 % with the phase, at 16 ±8 %.
pub const MAX_SUBSTEPS: u32 = 16;
/// the depth a striking point may gain in one sub-step, m
const IMPACT_DEPTH: f64 = 0.001;
/// a touching point pressing in faster than this is still in its impact, m/s
const IMPACT_SPEED: f64 = 0.25;

/// positions → Jacobians → mass matrix (`ws.mass`, its factor `ws.chol`) → velocities q̇ = M⁻¹ p.
/// Shared by the step and by read-outs that need velocities (energy, momentum).
pub fn derive(model: &Model, s: &State, ws: &mut Workspace) -> Result<(), String> {
    positions(model, s, ws);
    jacobians(model, ws);
    mass_matrix(model, &ws.own, &ws.jac_com, &mut ws.mass);
    let nc = model.coords();
    // the whole matrix in one copy (in wasm a copy per row is a call each); the factorisation
    // reads and writes the leading block only
    ws.chol = ws.mass;
    cholesky(&mut ws.chol, nc)?;
    let mut qd = s.p;
    cholesky_solve(&ws.chol, nc, &mut qd);
    ws.qd = qd;
    ws.com_vel = if model.floating { DVec2::new(s.com_momentum[0], s.com_momentum[1]) / model.mass } else { DVec2::ZERO };
    velocities(model, ws);
    Ok(())
}

/// Gravity's generalised force on the rotational coordinates. Zero for a floating body (gravity
/// acts on its COM alone), the pendulum's restoring torque for a fixed root.
pub fn gravity(model: &Model, s: &State, ws: &Workspace, out: &mut [f64; MAX_COORDS]) {
    if model.floating {
        return;
    }
    let g = DVec2::new(s.gravity[0], s.gravity[1]);
    for k in 0..model.coords() {
        let mut sum = 0.0;
        for &i in &model.moved_by[k] {
            sum += model.links[i].mass * ws.own[i][k].dot(g);
        }
        out[k] += sum;
    }
}

/// The diagonal of M⁻¹ from its Cholesky factor, (M⁻¹)_kk = |L⁻¹ e_k|², for the coordinates
/// from `first` on (the actuated ones: a floating root's angle has no drive, and its column is
/// the dearest).
fn inverse_diagonal(l: &Matrix, n: usize, first: usize) -> [f64; MAX_COORDS] {
    crate::dynamics::at_coords!(n, |n| inverse_diagonal_n(l, n, first))
}

/// `inverse_diagonal` for one n; inlined into each of its cases.
#[inline(always)]
fn inverse_diagonal_n(l: &Matrix, n: usize, first: usize) -> [f64; MAX_COORDS] {
    let mut out = [0.0; MAX_COORDS];
    for (k, d) in out.iter_mut().enumerate().take(n).skip(first) {
        let mut y = [0.0; MAX_COORDS];
        for i in k..n {
            let mut s = if i == k { 1.0 } else { 0.0 };
            for j in k..i {
                s -= l[i][j] * y[j];
            }
            y[i] = s / l[i][i];
            *d += y[i] * y[i];
        }
    }
    out
}

/// The smooth forces (gravity, ∂T/∂q) and the mass matrix (`ws.mid`) at the midpoint q + ½h·x
/// of rates x, the velocities there being x. Leaves `ws` at the midpoint.
fn smooth_at(model: &Model, s: &State, x: &[f64; MAX_RATES], h: f64, ws: &mut Workspace, out: &mut [f64; MAX_RATES]) {
    let off = model.coord_offset();
    let nc = model.coords();
    let mut com = s.com;
    if model.floating {
        for ax in 0..2 {
            com[ax] += 0.5 * h * x[ax];
        }
    }
    let mut q = s.q;
    for k in 0..nc {
        q[k] += 0.5 * h * x[off + k];
    }
    pose(model, &com, &q, ws);
    jacobians(model, ws);
    mass_matrix(model, &ws.own, &ws.jac_com, &mut ws.mid);
    smooth_with_rates(model, s, x, ws, out);
}

/// The smooth forces at the pose `ws` holds, the velocities there being the rates x.
fn smooth_with_rates(model: &Model, s: &State, x: &[f64; MAX_RATES], ws: &mut Workspace, out: &mut [f64; MAX_RATES]) {
    let off = model.coord_offset();
    let nc = model.coords();
    ws.qd[..nc].copy_from_slice(&x[off..off + nc]);
    ws.com_vel = if model.floating { DVec2::new(x[0], x[1]) } else { DVec2::ZERO };
    velocities(model, ws);
    smooth_here(model, s, ws, out);
}

/// The smooth forces at the pose and velocities `ws` holds.
fn smooth_here(model: &Model, s: &State, ws: &Workspace, out: &mut [f64; MAX_RATES]) {
    let off = model.coord_offset();
    let nc = model.coords();
    let mut q = [0.0; MAX_COORDS];
    velocity_forces(model, ws, &mut q);
    gravity(model, s, ws, &mut q);
    if model.floating {
        out[0] = model.mass * s.gravity[0];
        out[1] = model.mass * s.gravity[1];
    }
    out[off..off + nc].copy_from_slice(&q[..nc]);
}

/// How many sub-steps this step needs: one unless a contact point strikes a surface in it.
/// `ws` holds the step's start (`derive`).
fn substeps(model: &Model, s: &State, ws: &Workspace) -> u32 {
    let mut n = 1u32;
    let deep = crate::contact::impact_deep(model, s, IMPACT_DEPTH);
    for c in 0..model.contacts.len() {
        n = n.max(crate::contact::substeps(model, s, ws, c, IMPACT_DEPTH, deep, IMPACT_SPEED, MAX_SUBSTEPS));
    }
    n
}

/// One (sub-)step of length h: the velocity solve, kick and drift. `ws` holds the sub-step's
/// start (`derive`); `kick` is scratch, filled anew.
///
/// A whole step (`second_order`) solves at the midpoint and corrects ∂T/∂q at the solved rates.
/// An impact's sub-steps take the mass matrix and the smooth forces at their start instead, which
/// `derive` has already made: first order in them, as the stiff contact forces are in every step
/// (backward Euler), over sub-steps of half a step or less (1 mm of depth each, a sixteenth of a
/// step in the impact's turn) where the contact forces are what changes the motion. It saves 8 %
/// of the bench's rollouts' instructions (docs/fidelity.md); nothing without an impact (the
/// pendulums, free flight, the passive tumbling biped) takes these sub-steps.
fn advance(model: &Model, s: &mut State, ws: &mut Workspace, rows: &mut ContactRows, kick: &mut Kick, h: f64, second_order: bool) -> Result<(), String> {
    let nc = model.coords();
    let off = model.coord_offset();
    let minv = inverse_diagonal(&ws.chol, nc, usize::from(model.floating));
    let mut f = Forces::zero();
    crate::pd::actuators(model, s, &minv, h, &mut f);
    crate::contact::ground(model, s, ws, h, &mut f, rows);
    let mut x = [0.0; MAX_RATES];
    if model.floating {
        x[0] = ws.com_vel.x;
        x[1] = ws.com_vel.y;
    }
    x[off..off + nc].copy_from_slice(&ws.qd[..nc]);
    let mut smooth = [0.0; MAX_RATES];
    if second_order {
        smooth_at(model, s, &x, h, ws, &mut smooth);
        integrate::system(model, s, &ws.mid, &smooth, &f, h, kick);
    } else {
        smooth_here(model, s, ws, &mut smooth);
        integrate::system(model, s, &ws.mass, &smooth, &f, h, kick);
    }
    let first = solve::rates(model, &f, rows, (&kick.a, &kick.rhs, &mut kick.factors), &mut kick.set, &x, h)?;
    let x = if second_order { correct(model, s, ws, kick, &smooth, &first, h) } else { first };
    solve::settle(model, s, &f, rows, &x, &kick.set.mode, &mut kick.contact);
    integrate::kick_drift(model, s, kick, &f, rows, &x, h);
    Ok(())
}

/// The velocity solve's rates corrected for the velocity-product forces ∂T/∂q at those rates,
/// where the solve took them at the start's. The midpoint's configuration stays q + ½h·q̇ (the
/// start's rates), so the matrix and the active set are the solve's: only the right-hand side
/// changes, by ½h·ΔS, and the solve's factors give the rates' change. Taking ∂T/∂q at the solved
/// rates is what keeps the step second order: at the start's rates, O(h) off, the double pendulum
/// was 6.8° off in 2 s; the configuration at q + ½h·q̇ is O(h²) off the midpoint's, which the
/// order allows (0.106° in 2 s, where a second derivation at q + ½h·x gave 0.088° for 1.3 times
/// the cost; a second re-solve gives 0.056° for 8 % more: docs/fidelity.md).
fn correct(model: &Model, s: &State, ws: &mut Workspace, kick: &mut Kick, smooth: &[f64; MAX_RATES], first: &[f64; MAX_RATES], h: f64) -> [f64; MAX_RATES] {
    let n = model.rates();
    let mut again = [0.0; MAX_RATES];
    smooth_with_rates(model, s, first, ws, &mut again);
    let mut dx = [0.0; MAX_RATES];
    for i in 0..n {
        let change = again[i] - smooth[i];
        kick.explicit[i] += change;
        dx[i] = 0.5 * h * change;
        kick.rhs[i] += dx[i];
    }
    kick.factors.resolve(model, &mut dx);
    let mut x = *first;
    for i in 0..n {
        x[i] += dx[i];
    }
    x
}

/// Advances `s` by one step. On error (a singular solve, a non-finite or exploding value) `s`
/// is left exactly as it was.
/// `rows` and `kick` are scratch that the caller keeps between steps.
pub fn step(model: &Model, s: &mut State, ws: &mut Workspace, rows: &mut ContactRows, kick: &mut Kick) -> Result<(), String> {
    // the start's derived stages serve both the impact check and the first sub-step
    derive(model, s, ws).map_err(|e| blown(model, s, &e))?;
    let n = substeps(model, s, ws);
    let h = model.dt / f64::from(n);
    let mut next = s.clone();
    let whole = n == 1;
    advance(model, &mut next, ws, rows, kick, h, whole).map_err(|e| blown(model, s, &e))?;
    for _ in 1..n {
        derive(model, &next, ws).map_err(|e| blown(model, s, &e))?;
        advance(model, &mut next, ws, rows, kick, h, whole).map_err(|e| blown(model, s, &e))?;
    }
    next.step += 1;
    check(model, &next).map_err(|e| blown(model, s, &e))?;
    *s = next;
    Ok(())
}

fn blown(model: &Model, s: &State, why: &str) -> String {
    format!("simulation blew up in step {} (t = {:.4} s) of '{}': {why}; the last good state is kept", s.step + 1, s.time(model), model.name)
}

/// Every value finite and within BOUND.
fn check(model: &Model, s: &State) -> Result<(), String> {
    let nc = model.coords();
    let ok = |x: f64| x.is_finite() && x.abs() <= BOUND;
    let all = s.com.iter().chain(&s.com_momentum).chain(&s.q[..nc]).chain(&s.p[..nc]).chain(&s.anchors[..model.contacts.len()]);
    for &x in all {
        if !ok(x) {
            return Err(format!("a state value became {x}"));
        }
    }
    Ok(())
}
