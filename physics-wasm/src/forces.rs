//! Generalised forces gathered by the stages of one step, before the velocity solve.
//!
//! The unknown of the solve is the step's rate vector x = (ċ, q̇) — COM velocity (floating bodies
//! only) then the rotational coordinates — by which the coordinates drift: q' = q + h·x. Stiff
//! forces are linearly implicit in it:
//!   joint actuators   τ_k = r_k − d_k·x_k                           (diagonal)
//!   contact springs   f   = f0 − c·(g·x),  g the contact direction's Jacobian row
//! so they stay stable at a step far longer than the lightest link's period under them.

use crate::model::{MAX_CONTACTS, MAX_COORDS};
use glam::DVec2;

/// size of x': COM translation (2) + rotational coordinates
pub const MAX_RATES: usize = MAX_COORDS + 2;
pub const MAX_ROWS: usize = 2 * MAX_CONTACTS;

pub struct Forces {
    /// explicit force on the COM translation, N
    pub com: DVec2,
    /// explicit generalised force on the rotational coordinates, N·m
    pub q: [f64; MAX_COORDS],
    /// implicit joint limits (one-sided springs)
    pub implicit_r: [f64; MAX_COORDS],
    pub implicit_d: [f64; MAX_COORDS],
    /// implicit PD actuators: the drive ks·(θd − θ) − dt·ks·θ̇' (bounded by the torque limit) and
    /// the damping −kd·θ̇' (always on); limit 0 means no actuator on that coordinate
    pub pd_r: [f64; MAX_COORDS],
    pub pd_stiff: [f64; MAX_COORDS],
    pub pd_kd: [f64; MAX_COORDS],
    pub pd_limit: [f64; MAX_COORDS],
    /// where in the step each actuator is evaluated (integrate.rs): ½ is the implicit midpoint,
    /// 1 backward Euler; a joint too stiff to resolve at the step gets more than ½
    pub pd_theta: [f64; MAX_COORDS],
    /// implicit contact rows in use (their data lives in `ContactRows`)
    pub rows: usize,
}

/// One implicit contact direction.
#[derive(Clone, Copy)]
pub struct Row {
    /// Jacobian of the contact point's velocity along the direction, over x'
    pub g: [f64; MAX_RATES],
    pub f0: f64,
    pub c: f64,
    pub contact: usize,
    /// the contact point's coordinate along the touched surface's tangent at the step's start
    /// (x on level ground; a sliding point's anchor is dragged from it)
    pub x: f64,
    /// normal rows never pull; tangential rows are clamped to the cone of their contact's normal
    pub normal: bool,
    /// the velocity solve's first guess: the normal force pushed at the step's start (explicitly),
    /// so the row starts in the solve (a tangential row copies its normal's)
    pub pushing: bool,
    /// the touched surface's friction coefficient (its own, or the character's ground μ)
    pub mu: f64,
}

impl Forces {
    pub fn zero() -> Forces {
        Forces { com: DVec2::ZERO, q: [0.0; MAX_COORDS], implicit_r: [0.0; MAX_COORDS], implicit_d: [0.0; MAX_COORDS], pd_r: [0.0; MAX_COORDS], pd_stiff: [0.0; MAX_COORDS], pd_kd: [0.0; MAX_COORDS], pd_limit: [0.0; MAX_COORDS], pd_theta: [0.5; MAX_COORDS], rows: 0 }
    }
}

/// Scratch storage for the contact rows, kept between steps so that it is never re-zeroed.
pub struct ContactRows(pub [Row; MAX_ROWS]);

impl ContactRows {
    pub fn new() -> ContactRows {
        ContactRows([Row { g: [0.0; MAX_RATES], f0: 0.0, c: 0.0, contact: 0, x: 0.0, normal: true, pushing: false, mu: 0.0 }; MAX_ROWS])
    }
}

impl Default for ContactRows {
    fn default() -> Self {
        Self::new()
    }
}
