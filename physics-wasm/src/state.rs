//! State: everything that changes and affects the future (MuJoCo's mjData, mjSTATE_INTEGRATION).
//!
//! Two equal `State`s of the same `Model` produce bit-identical next steps: the step reads nothing
//! else (no clock, no globals, no unordered maps). The snapshot is exactly this struct.
//!
//! Coordinates of a floating character are the whole body's centre of mass `com` (2), the root
//! link's absolute angle, and one relative angle per joint (`q`, coords). COM coordinates decouple
//! translation from the rest of the mass matrix, so linear momentum and angular momentum about
//! the COM are integrated exactly (see integrate.rs). A fixed-root character has joints only.
//!
//! Plain data: nothing here computes physics, so this file imports only the model's sizes (the
//! initial pose, which needs kinematics, is `Sim::reset`'s). A field added here needs its row in
//! `snapshot::FIELDS`; the size check there trips until it has one.

use crate::model::{Model, MAX_CONTACTS, MAX_COORDS, MAX_MAPPINGS};

// `mapping` indexes the Sim's mapping table
const _: () = assert!(MAX_MAPPINGS <= u32::MAX as usize);

#[derive(Clone, Debug, PartialEq)]
pub struct State {
    /// steps taken since the start; time = step · dt
    pub step: u64,
    /// environment: gravity, m/s² (part of the state so that a snapshot carries it)
    pub gravity: [f64; 2],
    /// floating: centre of mass of the whole body, m                     (2)
    pub com: [f64; 2],
    /// floating: linear momentum, kg·m/s                                   (2)
    pub com_momentum: [f64; 2],
    /// root angle (floating) then joint angles, rad                        (coords)
    pub q: [f64; MAX_COORDS],
    /// generalised momenta conjugate to q (half-step momenta of the leapfrog)   (coords)
    pub p: [f64; MAX_COORDS],
    /// the motion's momenta minus the stored ones: h·(θ − ½)·F of the last (sub-)step's stiff
    /// forces (integrate.rs), so that read-outs see the motion's velocity      (2, coords)
    pub com_lag: [f64; 2],
    pub lag: [f64; MAX_COORDS],
    /// desired joint angles of the PD actuators, rad                       (dof)
    pub targets: [f64; MAX_COORDS],
    /// the face each contact point touches, its index in `World::faces` + 1; 0.0 off (on the
    /// flat ground 1.0 or 0.0)                                              (contacts)
    pub contact_active: [f64; MAX_CONTACTS],
    /// stick anchors along the touched face's tangent, x·t, m (x on level ground; 0 when not
    /// touching; contact.rs)                                                (contacts)
    pub anchors: [f64; MAX_CONTACTS],
    /// the input the targets came from, and the mapping that made them
    pub input: [f64; 2],
    pub mapping: u32,
    pub mirror: bool,
    /// multiplies every joint's PD gains (a performer's setting that changes the physics)
    pub gain_scale: f64,
}

impl State {
    /// All zeros but gravity and a centred input: the blank that restore fills in.
    pub fn zeroed(model: &Model) -> State {
        State {
            step: 0,
            gravity: [model.gravity.x, model.gravity.y],
            com: [0.0; 2],
            com_momentum: [0.0; 2],
            q: [0.0; MAX_COORDS],
            p: [0.0; MAX_COORDS],
            com_lag: [0.0; 2],
            lag: [0.0; MAX_COORDS],
            targets: [0.0; MAX_COORDS],
            contact_active: [0.0; MAX_CONTACTS],
            anchors: [0.0; MAX_CONTACTS],
            input: [0.5, 0.5],
            mapping: 0,
            mirror: false,
            gain_scale: 1.0,
        }
    }

    pub fn time(&self, model: &Model) -> f64 {
        self.step as f64 * model.dt
    }
}
