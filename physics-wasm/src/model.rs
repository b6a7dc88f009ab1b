//! Model: the constant description of a character and its world (MuJoCo's mjModel).
//!
//! Built once from a character's JSON by `spec.rs` (the format is in `characters/README.md`) and
//! never changed after: what a performer changes at run time lives in `State` (input, mirror, gain
//! scale, gravity) or in the Sim's `MappingTable` (custom mappings). Angles in the JSON are
//! degrees; everything here is SI (metres, kilograms, seconds, radians).
//!
//! The derived Debug text of `Link`, `Joint`, `ContactPoint` and `Ground` is part of the
//! identity (`physics`): a field added, renamed or reordered there changes every snapshot header
//! and golden hash.

use glam::DVec2;

/// Upper bounds that size the fixed arrays of `State` and the step's workspace.
/// Fixed sizes keep the hot loop free of heap traffic.
pub const MAX_LINKS: usize = 12;
/// Generalised coordinates besides the COM translation: root angle (if floating) + one per joint.
pub const MAX_COORDS: usize = MAX_LINKS;
pub const MAX_CONTACTS: usize = 24;
/// Mappings a Sim holds, the character's own and custom ones together (`MappingTable`).
pub const MAX_MAPPINGS: usize = 9;

#[derive(Clone, Debug)]
pub struct Link {
    pub name: String,
    /// kg
    pub mass: f64,
    /// kg·m² about the link's centre of mass (the link frame's origin)
    pub inertia: f64,
    /// index of the parent link; the root has none
    pub parent: Option<usize>,
    /// joint position in the parent's frame, m
    pub parent_anchor: DVec2,
    /// joint position in this link's frame, m
    pub child_anchor: DVec2,
}

#[derive(Clone, Debug)]
pub struct Joint {
    pub name: String,
    /// the link this joint moves (its parent is `links[child].parent`)
    pub child: usize,
    /// joint limits, rad (relative angle child − parent)
    pub min: f64,
    pub max: f64,
    /// PD gains: τ = ks (θd − θ) − kd θ̇; N·m/rad and N·m·s/rad
    pub ks: f64,
    pub kd: f64,
    /// |τ| ≤ torque_limit, N·m
    pub torque_limit: f64,
}

#[derive(Clone, Debug)]
pub struct ContactPoint {
    pub name: String,
    pub link: usize,
    /// in the link's frame, m
    pub point: DVec2,
    /// touching the ground is a failure (a head, a hip)
    pub fails: bool,
}

/// Penalty ground: a spring-damper normal that never pulls, and a spring-damper to a stick
/// anchor clamped to the Coulomb cone μ·Fn.
#[derive(Clone, Copy, Debug)]
pub struct Ground {
    /// N/m and N·s/m per contact point
    pub kn: f64,
    pub cn: f64,
    pub kt: f64,
    pub ct: f64,
    /// Coulomb friction coefficient
    pub mu: f64,
}

/// What makes a prediction worth highlighting (paper §3.3): the named link near upright, the named
/// contact points on the ground, and optionally the COM over the span of the touching points.
#[derive(Clone, Debug)]
pub struct Highlight {
    pub link: usize,
    pub max_tilt: f64,
    pub grounded: Vec<usize>,
    pub com_over_support: bool,
}

#[derive(Clone, Debug)]
pub struct Failure {
    /// the link whose tilt from its upright angle may not pass `max_tilt`
    pub link: usize,
    pub max_tilt: f64,
}

#[derive(Clone, Debug)]
pub struct Model {
    pub name: String,
    /// the character's JSON exactly as given (embedded, or to `Sim::from_json`)
    pub spec: String,
    /// fixed step, s
    pub dt: f64,
    pub gravity: DVec2,
    pub floating: bool,
    /// initial root pose: position of the root link's COM (m) and its angle (rad)
    pub root_position: DVec2,
    pub root_angle: f64,
    pub links: Vec<Link>,
    pub joints: Vec<Joint>,
    pub contacts: Vec<ContactPoint>,
    pub ground: Ground,
    /// the static pieces the character stands on (`world.rs`); the flat ground unless the Sim
    /// was built with another world. Not part of `physics`: the snapshot mixes its identity in.
    pub world: crate::world::World,
    /// joint-limit penalty: N·m/rad and N·m·s/rad
    pub limit_ks: f64,
    pub limit_kd: f64,
    pub failure: Option<Failure>,
    pub highlight: Option<Highlight>,
    /// initial joint angles, rad
    pub initial: Vec<f64>,
    /// the input (u, v) that holds the initial pose under the first mapping
    pub neutral_input: [f64; 2],
    /// total mass, kg
    pub mass: f64,
    /// the rotational coordinates that move each link (its own and its ancestors'), ascending
    pub moving: Vec<Vec<usize>>,
    /// the links each rotational coordinate moves (itself and its descendants), ascending
    pub moved_by: Vec<Vec<usize>>,
    /// The text of everything that shapes the motion except the mappings (not the drawing,
    /// descriptions or control objectives): the identity hashes it with the Sim's mapping table
    /// (`MappingTable::identity`), so snapshots of another character are refused.
    pub physics: String,
}

impl Model {
    /// actuated joints
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// generalised coordinates besides the COM translation
    pub fn coords(&self) -> usize {
        self.joints.len() + usize::from(self.floating)
    }

    /// the velocity solve's unknowns: the COM translation (floating only), then the coordinates
    pub fn rates(&self) -> usize {
        self.coords() + self.coord_offset()
    }

    /// index of coordinate 0 among the velocity solve's unknowns: after the COM translation's two
    #[inline]
    pub fn coord_offset(&self) -> usize {
        if self.floating { 2 } else { 0 }
    }

    /// coordinate index of joint j
    #[inline]
    pub fn joint_coord(&self, j: usize) -> usize {
        j + usize::from(self.floating)
    }

    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }
}
