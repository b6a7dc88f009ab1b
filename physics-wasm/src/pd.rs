//! PD actuators and joint limits: τ = ks (θd − θ) − kd θ̇ on every joint.
//!
//! Treated linearly implicitly (Tan, Liu & Turk's stable PD): with θ' = θ + dt·θ̇',
//!   τ = ks (θd − θ − dt θ̇') − kd θ̇'  =  r − d θ̇',   r = ks (θd − θ),  d = kd + dt·ks.
//! This stays stable for any gain on the lightest link at the chosen dt; the price is extra
//! damping dt·ks (at the biped's hip, 300 N·m/rad × 1/180 s ≈ 1.7 N·m·s/rad).
//! Torque limits bound the drive, ks (θd − θ − dt θ̇'): a joint whose drive at the solved rates
//! passes its limit is re-solved with the limit as a constant drive (solve.rs). The damper
//! −kd θ̇' always acts, so a saturated light link (a foot in the air) cannot chatter at the step
//! rate, which an exactly clamped total torque did at high gain scales (it blew up).
//! Joint limits are stiff one-sided springs, implicit in the same way.

use crate::forces::Forces;
use crate::model::Model;
use crate::state::State;

pub fn actuators(model: &Model, s: &State, f: &mut Forces) {
    let dt = model.dt;
    for (j, joint) in model.joints.iter().enumerate() {
        let k = model.joint_coord(j);
        let theta = s.q[k];
        let (ks, kd) = (joint.ks * s.gain_scale, joint.kd * s.gain_scale);
        f.pd_r[k] = ks * (s.targets[j] - theta);
        f.pd_stiff[k] = dt * ks;
        f.pd_kd[k] = kd;
        f.pd_limit[k] = joint.torque_limit;
        let beyond = if theta < joint.min { joint.min - theta } else if theta > joint.max { joint.max - theta } else { 0.0 };
        if beyond != 0.0 {
            f.implicit_r[k] += model.limit_ks * beyond;
            f.implicit_d[k] += model.limit_kd + dt * model.limit_ks;
        }
    }
}
