//! The velocity solve and its active set: which bounded forces act, and how, at the step's rates
//! x' = (ċ', q̇') (the coordinates drift by h·x').
//!
//! The kick (integrate.rs) is linear in x' once every bounded force is either implicit in x' or a
//! constant: (A + Σ w·c·g hᵀ) x' = b + Σ w·f0·g, w = θ·h the force's weight. The bounds are
//!   - a PD drive's torque limit: a drive past it becomes the limit, a constant;
//!   - a normal contact row never pulls: one that would leaves the solve;
//!   - friction within the cone μ·Fn': sticking friction is the implicit spring-damper to its
//!     anchor; past the cone it slides, its force ±μ·Fn' at the same end-of-step rates.
//!
//! Without sliding rows the matrix is symmetric positive definite (the mass matrix, positive
//! damping on the diagonal, and c·g gᵀ with c > 0 for every row in the solve) and is solved by
//! Cholesky; a sliding row's force along g follows its normal row's rate, which makes the matrix
//! unsymmetric, and then it is solved by LU with partial pivoting.
//!
//! Whether a point pushes, sticks or slides is decided at the solved rates, not from the explicit
//! forces at the step's start: those, at an impact (ẏ large and negative), give a cone far wider
//! than the step's, reverse the slip and pump energy into the feet. A sliding row stays sliding
//! only while the slip at those rates goes on against it, so friction can stop a slip but not
//! reverse it.
//!
//! The loop solves, re-sorts every bounded force at the solved rates in a fixed order, and
//! re-solves, MAX_ROUNDS solves at most: a step's cost stays bounded and the result is
//! deterministic. `settle` turns the last solve into forces, clamped where the capped rounds left
//! them out of bounds, and drags the anchors of sliding points.

use crate::dynamics::{at_rates, lu_resolve, lu_solve, spd_resolve, spd_solve};
use crate::forces::{ContactRows, Forces, Row, MAX_RATES, MAX_ROWS};
use crate::model::{Model, MAX_COORDS};
use crate::state::State;

/// the velocity system's matrix, over x' (COM translation, then the rotational coordinates)
pub type Big = [[f64; MAX_RATES]; MAX_RATES];

/// The last velocity solve's factors, so that the step can solve that system again for another
/// right-hand side: its matrix with the active set's forces in it, factorised by Cholesky
/// (`dynamics::spd_solve`) when it is symmetric, else by LU (`dynamics::lu_solve`) with its row
/// exchanges.
pub struct Factors {
    pub factors: Big,
    pub piv: [usize; MAX_RATES],
    pub symmetric: bool,
}

impl Factors {
    pub fn new() -> Factors {
        Factors { factors: [[0.0; MAX_RATES]; MAX_RATES], piv: [0; MAX_RATES], symmetric: true }
    }

    /// Solves the last solve's system for the right-hand side `b`, in place.
    pub fn resolve(&self, model: &Model, b: &mut [f64; MAX_RATES]) {
        let n = model.rates();
        if self.symmetric {
            spd_resolve(&self.factors, n, b);
        } else {
            lu_resolve(&self.factors, n, b, &self.piv);
        }
    }
}

impl Default for Factors {
    fn default() -> Self {
        Self::new()
    }
}

/// velocity solves per step at most while sorting out which actuators saturate and which
/// contact rows push, stick or slide (under random inputs 0.3 % of the biped's steps reach the
/// last one)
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
pub struct ActiveSet {
    /// per coordinate: 0 for an implicit drive, else its torque limit with the drive's sign
    pub drive: [f64; MAX_COORDS],
    /// per contact row
    pub mode: [Mode; MAX_ROWS],
}

impl ActiveSet {
    pub fn new() -> ActiveSet {
        ActiveSet { drive: [0.0; MAX_COORDS], mode: [Mode::Off; MAX_ROWS] }
    }

    /// The first guess, over the rows in use (the rest are never read): every contact that
    /// pushed at the step's start in the solve with its friction sticking.
    fn first_guess(&mut self, f: &Forces, rows: &ContactRows) {
        for (m, r) in self.mode.iter_mut().zip(&rows.0[..f.rows]) {
            *m = if r.pushing { Mode::Implicit } else { Mode::Off };
        }
    }
}

impl Default for ActiveSet {
    fn default() -> Self {
        Self::new()
    }
}

/// Solves `a·x' = rhs` with the bounded forces of `f` and `rows` sorted out by the active set;
/// returns the end-of-step rates of the last solve, and leaves in `set` the set it was solved
/// with (scratch, filled anew). `start` is the rates at the step's start: a drive already past
/// its limit there starts saturated, which saves the biped's held-input rollouts a quarter of
/// their solves.
pub fn rates(model: &Model, f: &Forces, rows: &ContactRows, (a, rhs, factors): (&Big, &[f64; MAX_RATES], &mut Factors), set: &mut ActiveSet, start: &[f64; MAX_RATES], h: f64) -> Result<[f64; MAX_RATES], String> {
    set.first_guess(f, rows);
    let off = model.coord_offset();
    for k in 0..model.coords() {
        set.drive[k] = saturated(f, k, start[off + k]);
    }
    let mut rates = [0.0; MAX_RATES];
    for round in 0..MAX_ROUNDS {
        rates = solve_with(model, f, rows, (a, rhs, factors), set, h)?;
        if round + 1 == MAX_ROUNDS || !reclassify(model, f, rows, &rates, set) {
            break;
        }
    }
    Ok(rates)
}

/// One velocity solve of the kick's system `a·x' = rhs` (integrate.rs) with the active set's
/// implicit forces added to the matrix (factorised in the scratch `factors`), the constants of the rest
/// on the right-hand side.
fn solve_with(model: &Model, f: &Forces, rows: &ContactRows, (a, rhs, factors): (&Big, &[f64; MAX_RATES], &mut Factors), set: &ActiveSet, h: f64) -> Result<[f64; MAX_RATES], String> {
    let dt = h;
    let off = model.coord_offset();
    let n = model.rates();
    // only the leading n×n block is in use, but one copy of the whole is cheaper in wasm than a
    // copy per row (each a call of memory.copy)
    let Factors { factors: l, piv, symmetric } = factors;
    *symmetric = !set.mode[..f.rows].iter().any(|m| matches!(m, Mode::Slide(_)));
    *l = *a;
    let mut x = *rhs;
    for k in 0..model.coords() {
        // an actuator weighs θ·h in the solve (pd.rs), a saturated one h (θ = 1, pd.rs); the
        // damper always acts, only the drive saturates
        let w = dt * pd_theta(f, set, k);
        l[off + k][off + k] += w * f.pd_kd[k];
        if set.drive[k] == 0.0 {
            l[off + k][off + k] += w * f.pd_stiff[k];
            x[off + k] += w * f.pd_r[k];
        } else {
            x[off + k] += w * set.drive[k];
        }
    }
    for (i, r) in rows.0[..f.rows].iter().enumerate() {
        match set.mode[i] {
            Mode::Off => {}
            // f = f0 − c·(g·x') along g
            Mode::Implicit => add_force(l, &mut x, n, dt, &r.g, &r.g, r.f0, r.c, *symmetric),
            // f = ±μ·(f0n − cn·(gn·x')) along g, its normal row's force (the row before)
            Mode::Slide(sign) => {
                let normal = &rows.0[i - 1];
                let mu = sign * r.mu;
                add_force(l, &mut x, n, dt, &r.g, &normal.g, mu * normal.f0, mu * normal.c, false);
            }
        }
    }
    if *symmetric {
        spd_solve(l, n, &mut x).map_err(|e| format!("velocity solve: {e}"))?;
    } else {
        lu_solve(l, n, &mut x, piv).map_err(|e| format!("velocity solve: {e}"))?;
    }
    Ok(x)
}

/// The θ of actuator k in this solve: its own while its drive is implicit, 1 once the drive
/// saturates (a constant torque is applied in the same phase as the contacts that bear it, pd.rs).
pub fn pd_theta(f: &Forces, set: &ActiveSet, k: usize) -> f64 {
    if set.drive[k] == 0.0 { f.pd_theta[k] } else { 1.0 }
}

/// Adds a force f0 − c·(h·x') acting along g: dt·c·g hᵀ to the matrix, dt·f0·g to the right side;
/// with `lower` (h = g, the matrix symmetric) to its lower triangle only, all that `spd_solve` reads.
#[allow(clippy::too_many_arguments)]
fn add_force(l: &mut Big, x: &mut [f64; MAX_RATES], n: usize, dt: f64, g: &[f64; MAX_RATES], h: &[f64; MAX_RATES], f0: f64, c: f64, lower: bool) {
    // LOWER a constant, so that each case of at_rates! unrolls its own loop
    if lower {
        at_rates!(n, |n| add_force_n::<true>(l, x, n, dt, g, h, f0, c));
    } else {
        at_rates!(n, |n| add_force_n::<false>(l, x, n, dt, g, h, f0, c));
    }
}

/// `add_force` for one n; inlined into each of its cases.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn add_force_n<const LOWER: bool>(l: &mut Big, x: &mut [f64; MAX_RATES], n: usize, dt: f64, g: &[f64; MAX_RATES], h: &[f64; MAX_RATES], f0: f64, c: f64) {
    let w = dt * c;
    for p in 0..n {
        let gp = g[p];
        if gp == 0.0 {
            continue;
        }
        x[p] += dt * f0 * gp;
        for q in 0..if LOWER { p + 1 } else { n } {
            l[p][q] += w * gp * h[q];
        }
    }
}

/// Re-sorts the active set at the solved rates; true if anything changed, and then the next
/// solve follows.
fn reclassify(model: &Model, f: &Forces, rows: &ContactRows, rates: &[f64; MAX_RATES], set: &mut ActiveSet) -> bool {
    let off = model.coord_offset();
    let mut changed = false;
    for k in 0..model.coords() {
        let now = saturated(f, k, rates[off + k]);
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

/// Actuator k's drive at the rate `rate`: 0 within its limit (implicit), else the limit with the
/// drive's sign; 0 for a coordinate without an actuator.
fn saturated(f: &Forces, k: usize, rate: f64) -> f64 {
    let limit = f.pd_limit[k];
    if limit <= 0.0 {
        return 0.0;
    }
    let wanted = f.pd_r[k] - f.pd_stiff[k] * rate;
    if wanted.abs() > limit { limit.copysign(wanted) } else { 0.0 }
}

/// A tangential row's next mode, from the solved rates and its normal row's mode and force there.
fn friction_mode(model: &Model, r: &Row, rates: &[f64; MAX_RATES], was: Mode, normal_was: Mode, normal_force: f64) -> Mode {
    if normal_was != Mode::Implicit {
        // The normal row was not in this solve, so its "force" at these rates is that of a point
        // moving freely into the ground: no cone to judge friction by. A returning contact comes
        // back without friction, and the next solve's Fn decides; coming back sticking, it
        // cycled: friction made the normal pull, without it the point pressed in.
        return Mode::Off;
    }
    if normal_force <= 0.0 {
        return Mode::Off;
    }
    let limit = r.mu * normal_force;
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

/// A row's implicit force at the rates x': f0 − c·(g·x'), unclamped.
pub fn row_force(model: &Model, r: &Row, rates: &[f64; MAX_RATES]) -> f64 {
    let speed: f64 = at_rates!(model.rates(), |n| (0..n).map(|k| r.g[k] * rates[k]).sum());
    r.f0 - r.c * speed
}

/// The contact forces of the last solve, so that the momenta get the forces the solve saw, each
/// clamped to its bound at the solved rates (all that a capped active set may have left out of
/// bounds). A normal row gives its implicit force if it was in the solve, never a pull, and nothing
/// if it was not: recomputing a dropped row pushes a foot with (cn + dt·kn)·ẏ', a force nothing
/// balanced. A sticking row gives its spring-damper force clamped to the cone of that normal
/// force, a sliding row the cone's force. Every tangential row that ends at its cone slides: its
/// anchor is dragged to x + Ft/kt, so that the spring alone holds the cone's force.
/// Returns each row's force in `out` (rows in order, a tangential row right after its normal).
#[allow(clippy::too_many_arguments)]
pub fn settle(model: &Model, s: &mut State, f: &Forces, rows: &ContactRows, rates: &[f64; MAX_RATES], mode: &[Mode], out: &mut [f64]) {
    let mut normal_force = 0.0;
    for i in 0..f.rows {
        let r = &rows.0[i];
        let force = if r.normal {
            normal_force = if mode[i] == Mode::Implicit { row_force(model, r, rates).max(0.0) } else { 0.0 };
            normal_force
        } else {
            let limit = r.mu * normal_force;
            let (force, slides) = match mode[i] {
                Mode::Off => (0.0, true),
                Mode::Slide(sign) => (sign * limit, true),
                Mode::Implicit => {
                    let wanted = row_force(model, r, rates);
                    (wanted.clamp(-limit, limit), wanted.abs() > limit)
                }
            };
            if slides {
                s.anchors[r.contact] = r.x + force / model.ground.kt;
            }
            force
        };
        out[i] = force;
    }
}
