//! Integration: symplectic Euler in momentum form, i.e. a leapfrog whose stored momenta are the
//! half-step momenta.
//!
//!   kick:   (M + dt·D + dt·Σ c gᵀg) x' = p + dt·(F + ∂T/∂q + r + Σ f0 g)     x' = (ċ', q̇')
//!   p'  = p + dt·(F + ∂T/∂q + τ(x') + Σ gᵀ f(x'))
//!   drift:  (c, q)' = (c, q) + dt·x'
//!
//! `system` builds the kick's matrix and right-hand side without the bounded forces; the active
//! set (solve.rs) adds those and solves for x'; `kick_drift` then applies exactly the forces that
//! solve saw.
//!
//! Momentum form matters: the root coordinates (COM translation, root angle) are cyclic, so their
//! momenta change only by external forces. In free flight the linear momentum changes by exactly
//! dt·M·g per step and the angular momentum about the COM not at all, and the COM runs on the
//! exact parabola of the leapfrog. The energy of conservative motion oscillates at O((ω·dt)²)
//! with no drift when read with synchronised momenta (see `Sim::energy`).

use crate::dynamics::Matrix;
use crate::forces::{ContactRows, Forces, MAX_RATES, MAX_ROWS};
use crate::model::{Model, MAX_COORDS};
use crate::solve::Big;
use crate::state::State;

/// The kick's linear system before the active set's forces: `a·x' = rhs`.
pub struct Kick {
    /// explicit generalised force on every rate: gravity on the COM, ∂T/∂q, the joint limits'
    /// constant part
    pub explicit: [f64; MAX_RATES],
    /// M + dt·D (the joint limits' damping)
    pub a: Big,
    /// p + dt·explicit
    pub rhs: [f64; MAX_RATES],
}

pub fn system(model: &Model, s: &State, mass: &Matrix, dtdq: &[f64; MAX_COORDS], f: &Forces) -> Kick {
    let dt = model.dt;
    let nc = model.coords();
    let off = if model.floating { 2 } else { 0 };
    let gravity = [model.mass * s.gravity[0], model.mass * s.gravity[1]];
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
    Kick { explicit, a, rhs }
}

/// Kicks the momenta with the forces at the solved rates and drifts the coordinates by them.
/// `drive` is the active set's saturated drives (0: implicit), `contact` each row's settled force.
#[allow(clippy::too_many_arguments)]
pub fn kick_drift(model: &Model, s: &mut State, kick: &Kick, f: &Forces, rows: &ContactRows, rates: &[f64; MAX_RATES], drive: &[f64; MAX_COORDS], contact: &[f64; MAX_ROWS]) {
    let dt = model.dt;
    let nc = model.coords();
    let off = if model.floating { 2 } else { 0 };
    let n = off + nc;
    let mut total = kick.explicit;
    for k in 0..nc {
        total[off + k] -= f.implicit_d[k] * rates[off + k];
        let drive = if drive[k] != 0.0 { drive[k] } else { f.pd_r[k] - f.pd_stiff[k] * rates[off + k] };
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
}
