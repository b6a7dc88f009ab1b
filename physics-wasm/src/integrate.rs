//! Integration: symplectic Euler in momentum form, i.e. a leapfrog whose stored momenta are the
//! half-step momenta.
//!
//!   kick:   (M + dt·D + dt·Σ c gᵀg) x' = p + dt·(F + ∂T/∂q + r + Σ f0 g)     x' = (ċ', q̇')
//!   p'  = p + dt·(F + ∂T/∂q + τ(x') + Σ gᵀ f(x'))
//!   drift:  (c, q)' = (c, q) + dt·x'
//!
//! Momentum form matters: the root coordinates (COM translation, root angle) are cyclic, so their
//! momenta change only by external forces. In free flight the linear momentum changes by exactly
//! dt·M·g per step and the angular momentum about the COM not at all, and the COM runs on the
//! exact parabola of the leapfrog. The energy of conservative motion oscillates at O((ω·dt)²)
//! with no drift when read with synchronised momenta (see `Sim::energy`).

use crate::contact::settle;
use crate::dynamics::{cholesky, solve_n, Matrix};
use crate::forces::{ContactRows, Forces, MAX_RATES, MAX_ROWS};
use crate::kinematics::Workspace;
use crate::model::{Model, MAX_COORDS};
use crate::state::State;

pub type Big = [[f64; MAX_RATES]; MAX_RATES];

/// velocity solves per step at most while sorting out which actuators saturate
const MAX_ROUNDS: usize = 4;

pub fn kick_drift(model: &Model, s: &mut State, ws: &Workspace, mass: &Matrix, dtdq: &[f64; MAX_COORDS], f: &Forces, rows: &ContactRows) -> Result<(), String> {
    let dt = model.dt;
    let nc = model.coords();
    let off = if model.floating { 2 } else { 0 };
    let n = off + nc;
    let gravity = [model.mass * s.gravity[0], model.mass * s.gravity[1]];

    // explicit generalised force on every rate, and the system matrix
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
    for r in &rows.0[..f.rows] {
        let w = dt * r.c;
        for i in 0..n {
            let gi = r.g[i];
            if gi == 0.0 {
                continue;
            }
            rhs[i] += dt * r.f0 * gi;
            for j in 0..=i {
                a[i][j] += w * gi * r.g[j];
            }
        }
    }
    for i in 0..n {
        for j in 0..i {
            a[j][i] = a[i][j];
        }
    }
    // PD actuators: implicit, except that a drive which at the solved rates would pass its limit
    // becomes the limit as a constant (its damper stays implicit). The split is an active set:
    // re-solve until every saturated drive still asks for more than its limit in the same
    // direction and no free drive asks for more than its limit (a few rounds at most; the rounds are capped so that a
    // step's cost stays bounded, and the order is fixed, so the result is deterministic).
    let mut saturated = [0.0f64; MAX_COORDS];
    let mut rates = [0.0; MAX_RATES];
    for round in 0..MAX_ROUNDS {
        let mut l = a;
        let mut x = rhs;
        for k in 0..nc {
            l[off + k][off + k] += dt * f.pd_kd[k];
            if saturated[k] == 0.0 {
                l[off + k][off + k] += dt * f.pd_stiff[k];
                x[off + k] += dt * f.pd_r[k];
            } else {
                x[off + k] += dt * saturated[k];
            }
        }
        cholesky(&mut l, n).map_err(|e| format!("velocity solve: {e}"))?;
        solve_n(&l, n, &mut x);
        rates = x;
        if round + 1 == MAX_ROUNDS {
            break;
        }
        let mut changed = false;
        for k in 0..nc {
            let limit = f.pd_limit[k];
            if limit <= 0.0 {
                continue;
            }
            let wanted = f.pd_r[k] - f.pd_stiff[k] * rates[off + k];
            let now = if wanted.abs() > limit { limit.copysign(wanted) } else { 0.0 };
            if now != saturated[k] {
                saturated[k] = now;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }

    // momenta from the forces at the solved rates (clamped where a contact would pull)
    let mut contact = [0.0; MAX_ROWS];
    settle(model, s, ws, f, rows, &rates, &mut contact);
    let mut total = explicit;
    for k in 0..nc {
        total[off + k] -= f.implicit_d[k] * rates[off + k];
        let drive = if saturated[k] != 0.0 { saturated[k] } else { f.pd_r[k] - f.pd_stiff[k] * rates[off + k] };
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
