//! Integration: the implicit midpoint rule in momentum form, with the stiff forces at their own
//! point θ of the step (a one-leg θ-method). The stored momenta p are those at the step's start.
//!
//!   (M(q̄) + Σ θ h ∂F/∂x) x = p + h·(½ S(q̄, x) + Σ θ F(x)),   q̄ = q + ½ h x
//!   p' = p + h·(S(q̄, x) + Σ F(x)),   (c, q)' = (c, q) + h·x
//!
//! S are the smooth forces (gravity, ∂T/∂q), taken at the midpoint q̄ with the step's rate x: for
//! them this is the implicit midpoint rule, symmetric and second order, and for a mass matrix
//! that changes with the configuration too (the double pendulum, a tumbling chain), where the
//! symplectic Euler before it was first order and let energy drift by 10 % in 10 s. The step
//! (step.rs) solves it linearised once: M and the configuration's terms at q + ½h·q̇ (the start's
//! rates, O(h²) off q̄, which second order allows), S's velocities at the solved x by one re-solve
//! with the same factors; an impact's sub-steps (h ≤ dt/2) take M and S at the sub-step's
//! start, first order in them as they are in the contact forces. F are the stiff forces: PD
//! actuators at their θ ∈ [½, 1] (pd.rs), joint limits and ground contact at θ = 1 (backward
//! Euler), which damps modes far faster than the step instead of letting them ring.
//!
//! `system` builds the kick's matrix and right-hand side without the bounded forces; the active
//! set (solve.rs) adds those and solves for x; `kick_drift` then applies exactly the forces that
//! solve saw.
//!
//! Momentum form matters: the root coordinates (COM translation, root angle) are cyclic, so their
//! momenta change only by external forces. In free flight the linear momentum changes by exactly
//! h·M·g per step and the angular momentum about the COM not at all, and the COM runs on the
//! exact parabola (the midpoint rule is exact for a constant force).

use crate::dynamics::{at_rates, Matrix};
use crate::forces::{ContactRows, Forces, MAX_RATES, MAX_ROWS};
use crate::model::Model;
use crate::solve::{ActiveSet, Big, Factors};
use crate::state::State;

/// The kick's linear system before the active set's forces: `a·x = rhs`; scratch that a Sim keeps
/// between steps, of which a step fills and reads the leading n×n block only (n the rates in use).
pub struct Kick {
    /// the explicit generalised force on every rate over the step: the smooth forces at the
    /// midpoint, the joint limits' constant part
    pub explicit: [f64; MAX_RATES],
    /// M(q̄) + h·D (the joint limits' damping)
    pub a: Big,
    /// p + h·(½·smooth + the limits' constant part)
    pub rhs: [f64; MAX_RATES],
    /// the velocity solve's factorisation of `a` plus the active set's forces, the active set it
    /// settled on, and each contact row's settled force (solve.rs)
    pub factors: Factors,
    pub set: ActiveSet,
    pub contact: [f64; MAX_ROWS],
}

impl Kick {
    pub fn new() -> Kick {
        Kick { explicit: [0.0; MAX_RATES], a: [[0.0; MAX_RATES]; MAX_RATES], rhs: [0.0; MAX_RATES], factors: Factors::new(), set: ActiveSet::new(), contact: [0.0; MAX_ROWS] }
    }
}

impl Default for Kick {
    fn default() -> Self {
        Self::new()
    }
}

/// Fills `kick`'s system anew. `smooth` is gravity and ∂T/∂q at the
/// midpoint, over the rates (COM translation first).
pub fn system(model: &Model, s: &State, mass: &Matrix, smooth: &[f64; MAX_RATES], f: &Forces, h: f64, kick: &mut Kick) {
    let nc = model.coords();
    let off = model.coord_offset();
    let Kick { explicit, a, rhs, .. } = kick;
    // zeroed whole: in wasm one memory.fill, where a fill per row is a call each
    *a = [[0.0; MAX_RATES]; MAX_RATES];
    if model.floating {
        for ax in 0..2 {
            explicit[ax] = smooth[ax];
            a[ax][ax] = model.mass;
            rhs[ax] = s.com_momentum[ax] + 0.5 * h * smooth[ax];
        }
    }
    for k in 0..nc {
        let i = off + k;
        explicit[i] = smooth[i] + f.implicit_r[k];
        a[i][off..off + nc].copy_from_slice(&mass[k][..nc]);
        a[i][i] += h * f.implicit_d[k];
        rhs[i] = s.p[k] + h * (0.5 * smooth[i] + f.implicit_r[k]);
    }
}

/// Kicks the momenta with the forces at the solved rates and drifts the coordinates by them, the
/// forces as the last solve left them in `kick`: its active set's saturated drives (0: implicit)
/// and each contact row's settled force.
pub fn kick_drift(model: &Model, s: &mut State, kick: &Kick, f: &Forces, rows: &ContactRows, rates: &[f64; MAX_RATES], h: f64) {
    let (drive, contact) = (&kick.set.drive, &kick.contact);
    let nc = model.coords();
    let off = model.coord_offset();
    let mut total = kick.explicit;
    // h·(θ − ½)·F of the stiff forces: what their θ put into p beyond the motion's momenta
    let mut lag = [0.0; MAX_RATES];
    for k in 0..nc {
        let limit = f.implicit_r[k] - f.implicit_d[k] * rates[off + k];
        let theta = if drive[k] != 0.0 { 1.0 } else { f.pd_theta[k] };
        let drive = if drive[k] != 0.0 { drive[k] } else { f.pd_r[k] - f.pd_stiff[k] * rates[off + k] };
        let pd = drive - f.pd_kd[k] * rates[off + k];
        total[off + k] += pd - f.implicit_d[k] * rates[off + k];
        lag[off + k] = -h * ((theta - 0.5) * pd + 0.5 * limit);
    }
    at_rates!(model.rates(), |n| {
        for (i, r) in rows.0[..f.rows].iter().enumerate() {
            for k in 0..n {
                total[k] += r.g[k] * contact[i];
                lag[k] -= 0.5 * h * r.g[k] * contact[i];
            }
        }
    });
    if model.floating {
        s.com_lag = [lag[0], lag[1]];
    }
    s.lag[..nc].copy_from_slice(&lag[off..off + nc]);
    if model.floating {
        for ax in 0..2 {
            s.com_momentum[ax] += h * total[ax];
            s.com[ax] += h * rates[ax];
        }
    }
    for k in 0..nc {
        s.p[k] += h * total[off + k];
        s.q[k] += h * rates[off + k];
    }
}
