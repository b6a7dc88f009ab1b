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
    // PD actuators: implicit unless their torque comes out past the limit, then a constant
    // limit torque and a second solve (saturation is rare and decided in coordinate order)
    let mut saturated = [0.0f64; MAX_COORDS];
    let mut rates = [0.0; MAX_RATES];
    for attempt in 0..2 {
        let mut l = a;
        let mut x = rhs;
        for k in 0..nc {
            if saturated[k] == 0.0 {
                l[off + k][off + k] += dt * f.pd_d[k];
                x[off + k] += dt * f.pd_r[k];
            } else {
                x[off + k] += dt * saturated[k];
            }
        }
        cholesky(&mut l, n).map_err(|e| format!("velocity solve: {e}"))?;
        solve_n(&l, n, &mut x);
        rates = x;
        if attempt == 1 {
            break;
        }
        let mut again = false;
        for k in 0..nc {
            let tau = f.pd_r[k] - f.pd_d[k] * rates[off + k];
            if f.pd_limit[k] > 0.0 && tau.abs() > f.pd_limit[k] {
                saturated[k] = f.pd_limit[k].copysign(tau);
                again = true;
            }
        }
        if !again {
            break;
        }
    }

    // momenta from the forces at the solved rates (clamped where a contact would pull)
    let mut contact = [0.0; MAX_ROWS];
    settle(model, s, ws, f, rows, &rates, &mut contact);
    let mut total = explicit;
    for k in 0..nc {
        total[off + k] -= f.implicit_d[k] * rates[off + k];
        total[off + k] += if saturated[k] != 0.0 { saturated[k] } else { f.pd_r[k] - f.pd_d[k] * rates[off + k] };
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
