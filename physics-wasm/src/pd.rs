//! PD actuators and joint limits: τ = ks (θd − θ) − kd θ̇ on every joint.
//!
//! Each actuator is evaluated at a point θ of the step (the one-leg θ-method, integrate.rs):
//! at the coordinates q + θ·h·x and the rate x,
//!   τ = ks (θd − q − θ h x) − kd x  =  r − (θ h ks + kd) x,   r = ks (θd − q).
//! θ = ½ is the implicit midpoint: second order, no numerical damping, and A-stable, so the
//! step response follows the continuous law (the biped's knee within 1.7 % of the step, where
//! stable PD, θ = 1, over-damped it by dt·ks and was 5 % off). But the midpoint does not damp
//! modes far faster than the step: a stiff, heavily damped joint on a light link (the biped's
//! ankle, ζ ≈ 8, its fast mode at h·kd/I ≈ 50) would ring at the step rate. So θ rises towards
//! backward Euler (θ = 1, Tan, Liu & Turk's stable PD) for a joint whose mode the step cannot
//! resolve: θ = max(½, 1 − 1/(h·ω), 1 − 1/(h·kd/I)), I = 1/(M⁻¹)_kk the least inertia the joint
//! can see. For every θ ≥ ½ the scheme stays A-stable, at every gain scale.
//! Torque limits bound the drive, r − θ h ks x: a joint whose drive at the solved rates passes
//! its limit is re-solved with the limit as a constant drive (solve.rs). The damper −kd x always
//! acts, so a saturated light link (a foot in the air) cannot chatter at the step rate, which an
//! exactly clamped total torque did at high gain scales (it blew up).
//! A saturated actuator, damper and all, is at θ = 1, the contacts' θ: a limit torque switches on
//! whole at a step boundary (a key pose picked, an input jump), and at θ = ½ the ground bore only
//! half of it in that step and the rest a step late. With the biped's knees and hips at their
//! 100 N·m limits on a sudden crouch, the un-borne half kicked the body off its feet (up 0.5 m/s,
//! back 0.5 m/s, +17 J in four steps) where the same model at dt/16 crouches and stands.
//! Joint limits are stiff one-sided springs, always backward Euler (θ = 1).

use crate::forces::Forces;
use crate::model::{Model, MAX_COORDS};
use crate::state::State;

/// `minv` is the diagonal of the inverse mass matrix at the step's start.
pub fn actuators(model: &Model, s: &State, minv: &[f64; MAX_COORDS], h: f64, f: &mut Forces) {
    for (j, joint) in model.joints.iter().enumerate() {
        let k = model.joint_coord(j);
        let theta = s.q[k];
        let (ks, kd) = (joint.ks * s.gain_scale, joint.kd * s.gain_scale);
        let w = theta_for(ks, kd, minv[k], h);
        f.pd_theta[k] = w;
        f.pd_r[k] = ks * (s.targets[j] - theta);
        f.pd_stiff[k] = w * h * ks;
        f.pd_kd[k] = kd;
        f.pd_limit[k] = joint.torque_limit;
        let beyond = if theta < joint.min { joint.min - theta } else if theta > joint.max { joint.max - theta } else { 0.0 };
        if beyond != 0.0 {
            f.implicit_r[k] += model.limit_ks * beyond;
            f.implicit_d[k] += model.limit_kd + h * model.limit_ks;
        }
    }
}

/// The actuator's θ: ½ while the step resolves both its modes, towards 1 as it cannot.
fn theta_for(ks: f64, kd: f64, minv: f64, h: f64) -> f64 {
    // f64::sqrt, not libm's: a square root is correctly rounded either way, so native and wasm
    // still agree bit for bit, and in wasm it is one instruction, not libm's software loop
    let spring = h * (ks * minv).sqrt();
    let damper = h * kd * minv;
    let mut theta: f64 = 0.5;
    if spring > 0.0 {
        theta = theta.max(1.0 - 1.0 / spring);
    }
    if damper > 0.0 {
        theta = theta.max(1.0 - 1.0 / damper);
    }
    theta.min(1.0)
}
