//! Integration: symplectic Euler in momentum form, i.e. a leapfrog whose stored momenta are the
//! half-step momenta.
//!
//!   kick:   (M + dt·D + dt·Σ c gᵀg) x' = p + dt·(F + ∂T/∂q + r + Σ f0 g)     x' = (ċ', q̇')
//!   p'  = p + dt·(F + ∂T/∂q + τ(x') + Σ gᵀ f(x'))
//!   drift:  (c, q)' = (c, q) + dt·x'
//!
//! The stiff forces with bounds (torque limits, contacts that never pull, the friction cone) are
//! sorted out by an active set, re-solved a few rounds at most (see `kick_drift`). A sliding
//! contact's friction is ±μ·Fn(x'), its normal row's force at the same end-of-step rates, so the
//! sliding rows make the matrix unsymmetric, and it is solved by LU with partial pivoting.
//!
//! Momentum form matters: the root coordinates (COM translation, root angle) are cyclic, so their
//! momenta change only by external forces. In free flight the linear momentum changes by exactly
//! dt·M·g per step and the angular momentum about the COM not at all, and the COM runs on the
//! exact parabola of the leapfrog. The energy of conservative motion oscillates at O((ω·dt)²)
//! with no drift when read with synchronised momenta (see `Sim::energy`).

use crate::contact::{row_force, settle};
use crate::dynamics::{lu_solve, Matrix};
use crate::forces::{ContactRows, Forces, Row, MAX_RATES, MAX_ROWS};
use crate::kinematics::Workspace;
use crate::model::{Model, MAX_COORDS};
use crate::state::State;

pub type Big = [[f64; MAX_RATES]; MAX_RATES];

/// velocity solves per step at most while sorting out which actuators saturate and which
/// contact rows push, stick or slide
const MAX_ROUNDS: usize = 6;

/// How a contact row takes part in the velocity solve.
#[derive(Clone, Copy, PartialEq, Debug)]
pub enum Mode {
    /// no force: a normal row that would pull, and its tangential row
    Off,
    /// the implicit spring-damper f0 − c·(g·x'): a pushing normal row, a sticking tangential row
    Implicit,
    /// a sliding tangential row: the cone's force ±μ·Fn(x') (the sign given), Fn its normal row's
    Slide(f64),
}

/// Where each stiff force stands in the velocity solve.
struct ActiveSet {
    /// per coordinate: 0 for an implicit drive, else its torque limit with the drive's sign
    drive: [f64; MAX_COORDS],
    /// per contact row
    mode: [Mode; MAX_ROWS],
}

impl ActiveSet {
    /// The first guess: every drive implicit, every contact that pushed at the step's start in
    /// the solve with its friction sticking.
    fn first_guess(f: &Forces, rows: &ContactRows) -> ActiveSet {
        let mut set = ActiveSet { drive: [0.0; MAX_COORDS], mode: [Mode::Off; MAX_ROWS] };
        for (i, r) in rows.0[..f.rows].iter().enumerate() {
            set.mode[i] = if r.pushing { Mode::Implicit } else { Mode::Off };
        }
        set
    }
}

pub fn kick_drift(model: &Model, s: &mut State, ws: &Workspace, mass: &Matrix, dtdq: &[f64; MAX_COORDS], f: &Forces, rows: &ContactRows) -> Result<(), String> {
    let dt = model.dt;
    let nc = model.coords();
    let off = if model.floating { 2 } else { 0 };
    let n = off + nc;
    let gravity = [model.mass * s.gravity[0], model.mass * s.gravity[1]];

    // explicit generalised force on every rate, and the system matrix without the active set's
    // forces
    let mut explicit = [0.0; MAX_RATES];
    let mut a: Big = [[0.0; MAX_RATES]; MAX_RATES];
    if model.floating {
        explicit[0] = f.com.x + gravity[0];
        explicit[1] = f.com.y + gravity[1];
        a[0][0] = model.mass;
        a[1][1] = model.mass;
    }
    for k in 0..nc {
        explicit[off + k] = f.q[k] + dtdq[k] + f.implicit_r[k];
        for l in 0..nc {
            a[off + k][off + l] = mass[k][l];
        }
        a[off + k][off + k] += dt * f.implicit_d[k];
    }
    let mut rhs = [0.0; MAX_RATES];
    if model.floating {
        rhs[0] = s.com_momentum[0] + dt * explicit[0];
        rhs[1] = s.com_momentum[1] + dt * explicit[1];
    }
    for k in 0..nc {
        rhs[off + k] = s.p[k] + dt * explicit[off + k];
    }
    // The active set: solve with the current guess, then re-sort every bounded force at the
    // solved rates (a drive past its torque limit becomes the limit; a normal row that would pull
    // leaves, one that would push comes back; friction past the cone slides, sliding friction
    // that no longer asks for more than the cone sticks) and re-solve. A few rounds at most: the
    // rounds are capped so that a step's cost stays bounded, and the order is fixed, so the result
    // is deterministic. What the last round leaves out of bounds, `settle` clamps.
    let mut set = ActiveSet::first_guess(f, rows);
    let mut rates = [0.0; MAX_RATES];
    for round in 0..MAX_ROUNDS {
        rates = solve_with(model, f, rows, &a, &rhs, &set)?;
        if round + 1 == MAX_ROUNDS || !reclassify(model, f, rows, &rates, &mut set) {
            break;
        }
    }

    // momenta from the forces the last solve saw, clamped where the capped rounds left them out
    // of bounds
    let mut contact = [0.0; MAX_ROWS];
    settle(model, s, ws, f, rows, &rates, &set.mode, &mut contact);
    let mut total = explicit;
    for k in 0..nc {
        total[off + k] -= f.implicit_d[k] * rates[off + k];
        let drive = if set.drive[k] != 0.0 { set.drive[k] } else { f.pd_r[k] - f.pd_stiff[k] * rates[off + k] };
        total[off + k] += drive - f.pd_kd[k] * rates[off + k];
    }
    for (i, r) in rows.0[..f.rows].iter().enumerate() {
        for k in 0..n {
            total[k] += r.g[k] * contact[i];
        }
    }
    if model.floating {
        for ax in 0..2 {
            s.com_momentum[ax] += dt * total[ax];
            s.com[ax] += dt * rates[ax];
        }
    }
    for k in 0..nc {
        s.p[k] += dt * total[off + k];
        s.q[k] += dt * rates[off + k];
    }
    s.step += 1;
    Ok(())
}

/// One velocity solve: the system matrix with the active set's implicit forces added, the
/// constants of the rest on the right-hand side.
fn solve_with(model: &Model, f: &Forces, rows: &ContactRows, a: &Big, rhs: &[f64; MAX_RATES], set: &ActiveSet) -> Result<[f64; MAX_RATES], String> {
    let dt = model.dt;
    let off = if model.floating { 2 } else { 0 };
    let n = off + model.coords();
    let mut l = *a;
    let mut x = *rhs;
    for k in 0..model.coords() {
        // the damper always acts; only the drive saturates
        l[off + k][off + k] += dt * f.pd_kd[k];
        if set.drive[k] == 0.0 {
            l[off + k][off + k] += dt * f.pd_stiff[k];
            x[off + k] += dt * f.pd_r[k];
        } else {
            x[off + k] += dt * set.drive[k];
        }
    }
    for (i, r) in rows.0[..f.rows].iter().enumerate() {
        match set.mode[i] {
            Mode::Off => {}
            // f = f0 − c·(g·x') along g
            Mode::Implicit => add_force(&mut l, &mut x, n, dt, &r.g, &r.g, r.f0, r.c),
            // f = ±μ·(f0n − cn·(gn·x')) along g, its normal row's force (the row before)
            Mode::Slide(sign) => {
                let normal = &rows.0[i - 1];
                let mu = sign * model.ground.mu;
                add_force(&mut l, &mut x, n, dt, &r.g, &normal.g, mu * normal.f0, mu * normal.c);
            }
        }
    }
    lu_solve(&mut l, n, &mut x).map_err(|e| format!("velocity solve: {e}"))?;
    Ok(x)
}

/// Adds a force f0 − c·(h·x') acting along g: dt·c·g hᵀ to the matrix, dt·f0·g to the right side.
#[allow(clippy::too_many_arguments)]
fn add_force(l: &mut Big, x: &mut [f64; MAX_RATES], n: usize, dt: f64, g: &[f64; MAX_RATES], h: &[f64; MAX_RATES], f0: f64, c: f64) {
    let w = dt * c;
    for p in 0..n {
        let gp = g[p];
        if gp == 0.0 {
            continue;
        }
        x[p] += dt * f0 * gp;
        for q in 0..n {
            l[p][q] += w * gp * h[q];
        }
    }
}

/// Re-sorts the active set at the solved rates; true if anything changed, and then the next
/// solve follows.
fn reclassify(model: &Model, f: &Forces, rows: &ContactRows, rates: &[f64; MAX_RATES], set: &mut ActiveSet) -> bool {
    let off = if model.floating { 2 } else { 0 };
    let mut changed = false;
    for k in 0..model.coords() {
        let limit = f.pd_limit[k];
        if limit <= 0.0 {
            continue;
        }
        let wanted = f.pd_r[k] - f.pd_stiff[k] * rates[off + k];
        let now = if wanted.abs() > limit { limit.copysign(wanted) } else { 0.0 };
        if now != set.drive[k] {
            set.drive[k] = now;
            changed = true;
        }
    }
    // rows come in pairs, a contact's normal row then its tangential row; the tangential row is
    // sorted with its normal row's mode in this solve
    let mut normal_force = 0.0;
    let mut normal_was = Mode::Off;
    for (i, r) in rows.0[..f.rows].iter().enumerate() {
        let now = if r.normal {
            normal_was = set.mode[i];
            normal_force = row_force(model, r, rates);
            if normal_force > 0.0 { Mode::Implicit } else { Mode::Off }
        } else {
            friction_mode(model, r, rates, set.mode[i], normal_was, normal_force)
        };
        if now != set.mode[i] {
            set.mode[i] = now;
            changed = true;
        }
    }
    changed
}

/// A tangential row's next mode, from the solved rates and its normal row's mode and force there.
fn friction_mode(model: &Model, r: &Row, rates: &[f64; MAX_RATES], was: Mode, normal_was: Mode, normal_force: f64) -> Mode {
    if normal_was != Mode::Implicit {
        // The normal row was not in this solve, so its "force" at these rates is that of a point
        // moving freely into the ground: no cone to judge friction by. A returning contact comes
        // back without friction, and the next solve's Fn decides. (Back sticking, it cycled:
        // friction made the normal pull, without it the point pressed in.)
        return Mode::Off;
    }
    if normal_force <= 0.0 {
        return Mode::Off;
    }
    let limit = model.ground.mu * normal_force;
    // what the spring-damper to the anchor would give at these rates
    let wanted = row_force(model, r, rates);
    match was {
        // a sliding row keeps sliding while the spring-damper would still ask for more than the
        // cone in the same direction, i.e. while the slip goes on against the friction
        Mode::Slide(sign) if sign * wanted > limit => was,
        _ if wanted.abs() > limit => Mode::Slide(1f64.copysign(wanted)),
        _ => Mode::Implicit,
    }
}
