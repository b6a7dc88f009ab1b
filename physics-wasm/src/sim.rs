//! The simulator as a plain Rust value: the constant model, the mapping table, the state and
//! scratch. lib.rs only wraps this for JS, so every behaviour is tested natively and under wasm
//! alike.

use crate::forces::ContactRows;
use crate::integrate::Kick;
use crate::kinematics::Workspace;
use crate::mapping::{MappingTable, MAX_GRID, MAX_NAME_BYTES};
use crate::model::{Model, MAX_CONTACTS, MAX_COORDS, MAX_LINKS, MAX_MAPPINGS};
use crate::state::State;
use crate::{hash, mapping, snapshot, spec, step};
use glam::DVec2;

include!(concat!(env!("OUT_DIR"), "/characters.rs"));

pub struct Sim {
    /// never changed after it is built from the JSON
    pub model: Model,
    /// the character's own mappings then the custom ones; `state.mapping` indexes it
    mappings: MappingTable,
    pub state: State,
    ws: Workspace,
    rows: Box<ContactRows>,
    kick: Box<Kick>,
    scratch: Vec<u8>,
}

/// Rollout output, as `Sim::rollout` returns it (all f64):
///   [0] steps taken   [1] failed (0/1)   [2] frames F   [3] links L   [4] good (0/1)
///   then F strobe frames of L × (x, y, angle), then the final pose, L × (x, y, angle).
pub const ROLLOUT_HEADER: usize = 5;
/// the longest rollout, s
pub const ROLLOUT_MAX_SECONDS: f64 = 60.0;

/// The limits the front end checks its input against, so that it refuses what the physics
/// would (and says why) before asking. `Sim.limits()` hands them to JS.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    pub max_links: usize,
    pub max_contacts: usize,
    /// the character's own and custom mappings together
    pub max_mappings: usize,
    /// a custom mapping's name, UTF-8 bytes
    pub mapping_name_bytes: usize,
    /// grid points per side of a mapping
    pub mapping_grid_max: usize,
    pub gain_scale_min: f64,
    pub gain_scale_max: f64,
    /// numbers before the first strobe frame in `rollout`'s output
    pub rollout_header: usize,
    pub rollout_max_seconds: f64,
    /// the largest snapshot `restore` accepts, bytes
    pub snapshot_max_bytes: usize,
}

pub const LIMITS: Limits = Limits {
    max_links: MAX_LINKS,
    max_contacts: MAX_CONTACTS,
    max_mappings: MAX_MAPPINGS,
    mapping_name_bytes: MAX_NAME_BYTES,
    mapping_grid_max: MAX_GRID,
    gain_scale_min: snapshot::GAIN_SCALE_MIN,
    gain_scale_max: snapshot::GAIN_SCALE_MAX,
    rollout_header: ROLLOUT_HEADER,
    rollout_max_seconds: ROLLOUT_MAX_SECONDS,
    snapshot_max_bytes: snapshot::MAX_BYTES,
};

impl Sim {
    pub fn characters() -> Vec<String> {
        CHARACTERS.iter().map(|(n, _)| (*n).to_string()).collect()
    }

    pub fn character_spec(name: &str) -> Result<&'static str, String> {
        CHARACTERS.iter().find(|(n, _)| *n == name).map(|(_, j)| *j).ok_or_else(|| {
            format!("unknown character '{name}'; the choices are: {}", Sim::characters().join(", "))
        })
    }

    pub fn new(name: &str) -> Result<Sim, String> {
        Sim::from_json(Sim::character_spec(name)?)
    }

    /// A character given as JSON (the embedded ones are `new`'s), with the same checks.
    pub fn from_json(json: &str) -> Result<Sim, String> {
        Sim::in_world(json, crate::world::flat())
    }

    /// An embedded character in an embedded world (`worlds/*.json`).
    pub fn with_world(name: &str, world: &str) -> Result<Sim, String> {
        Sim::in_world(Sim::character_spec(name)?, crate::world::embedded(world)?)
    }

    /// A character and a world, both as JSON, with the checks of each.
    pub fn from_json_with_world(character: &str, world: &str) -> Result<Sim, String> {
        Sim::in_world(character, crate::world::parse(world)?)
    }

    fn in_world(json: &str, world: crate::world::World) -> Result<Sim, String> {
        let spec::Character { mut model, mappings } = spec::parse(json)?;
        model.world = world;
        let mappings = MappingTable::new(&model, mappings);
        let state = State::zeroed(&model);
        let mut sim = Sim { model, mappings, state, ws: Workspace::new(), rows: Box::new(ContactRows::new()), kick: Box::new(Kick::new()), scratch: Vec::new() };
        sim.reset();
        Ok(sim)
    }

    pub fn limits() -> Limits {
        LIMITS
    }

    /// Back to the character at rest in its initial pose, its lowest contact point on the ground,
    /// at its neutral input under its first mapping. The mapping table is kept.
    pub fn reset(&mut self) {
        let model = &self.model;
        let mut s = State::zeroed(model);
        s.input = model.neutral_input;
        let off = usize::from(model.floating);
        if model.floating {
            s.q[0] = model.root_angle;
        }
        for j in 0..model.dof() {
            s.q[off + j] = model.initial[j];
            s.targets[j] = model.initial[j];
        }
        if model.floating {
            s.com = [model.root_position.x, model.root_position.y];
            crate::kinematics::positions(model, &s, &mut self.ws);
            let lowest = (0..model.contacts.len()).map(|c| self.ws.contact_point(model, c).y).fold(f64::INFINITY, f64::min);
            if lowest.is_finite() {
                s.com[1] -= lowest;
            }
        }
        self.state = s;
        // the neutral input lies in [0, 1]² (the spec checks it), so this is set_input's work
        self.reapply_input();
    }

    /// the mappings and the identity a snapshot carries
    pub fn mapping_table(&self) -> &MappingTable {
        &self.mappings
    }

    pub fn dof(&self) -> usize {
        self.model.dof()
    }

    pub fn dt(&self) -> f64 {
        self.model.dt
    }

    pub fn time(&self) -> f64 {
        self.state.time(&self.model)
    }

    pub fn set_targets(&mut self, angles: &[f64]) -> Result<(), String> {
        let dof = self.dof();
        if angles.len() != dof {
            return Err(format!("setTargets: '{}' has {dof} joints, got {} angles", self.model.name, angles.len()));
        }
        if let Some(i) = angles.iter().position(|a| !a.is_finite()) {
            return Err(format!("setTargets: angle {i} is {}, not finite", angles[i]));
        }
        self.state.targets[..dof].copy_from_slice(angles);
        Ok(())
    }

    pub fn mappings(&self) -> Vec<String> {
        self.mappings.names()
    }

    pub fn set_mapping(&mut self, name: &str) -> Result<(), String> {
        let i = self.mappings.index(name).ok_or_else(|| {
            format!("setMapping: '{}' has no mapping '{name}'; the choices are: {}", self.model.name, self.mappings().join(", "))
        })?;
        self.state.mapping = i as u32;
        self.reapply_input();
        Ok(())
    }

    /// Adds (or replaces) a mapping from JSON in the form of a character's `mappings[]` entry
    /// (`spec::mapping`); a bad one is refused and nothing changes. Changes the identity, so
    /// snapshots taken before no longer restore, and ones taken after need the same mapping.
    pub fn add_mapping(&mut self, json: &str) -> Result<String, String> {
        let mapping = spec::mapping(&self.model, json)?;
        let active = self.state.mapping as usize;
        let at = self.mappings.insert(&self.model, mapping)?;
        // replacing the active mapping changes the targets it gave
        if at == active {
            self.reapply_input();
        }
        Ok(self.mappings.get(at).name.clone())
    }

    pub fn mapping(&self) -> &str {
        &self.mappings.get(self.state.mapping as usize).name
    }

    pub fn set_mirror(&mut self, on: bool) {
        self.state.mirror = on;
        self.reapply_input();
    }

    /// Evaluates the active mapping at (u, v), clamped to the input square, into the PD targets.
    pub fn set_input(&mut self, u: f64, v: f64) -> Result<(), String> {
        if !u.is_finite() || !v.is_finite() {
            return Err(format!("setInput: input ({u}, {v}) is not finite"));
        }
        self.state.input = [u.clamp(0.0, 1.0), v.clamp(0.0, 1.0)];
        self.reapply_input();
        Ok(())
    }

    fn reapply_input(&mut self) {
        let m = self.mappings.get(self.state.mapping as usize);
        let mut t = [0.0; MAX_COORDS];
        mapping::evaluate(m, self.state.input[0], self.state.input[1], self.state.mirror, self.model.dof(), &mut t);
        let dof = self.model.dof();
        self.state.targets[..dof].copy_from_slice(&t[..dof]);
    }

    /// n fixed steps; stops at the first step that blows up, keeping the state before it.
    pub fn step(&mut self, n: u32) -> Result<(), String> {
        for _ in 0..n {
            step::step(&self.model, &mut self.state, &mut self.ws, &mut self.rows, &mut self.kick)?;
        }
        Ok(())
    }

    pub fn snapshot(&mut self) -> Vec<u8> {
        let mut out = Vec::new();
        snapshot::write(&self.model, &self.mappings, &self.state, &mut out);
        out
    }

    pub fn restore(&mut self, bytes: &[u8]) -> Result<(), String> {
        snapshot::read_into(&self.model, &self.mappings, bytes, &mut self.state).map_err(|e| format!("restore: {e}"))
    }

    pub fn state_hash(&mut self) -> u64 {
        let mut buf = std::mem::take(&mut self.scratch);
        snapshot::write(&self.model, &self.mappings, &self.state, &mut buf);
        let h = hash::hash64(&buf);
        self.scratch = buf;
        h
    }

    /// [x, y, angle] per link, world frame, y up, metres
    pub fn link_poses(&mut self) -> Vec<f64> {
        let mut out = Vec::with_capacity(3 * self.model.links.len());
        self.push_poses(&mut out);
        out
    }

    fn push_poses(&mut self, out: &mut Vec<f64>) {
        crate::kinematics::positions(&self.model, &self.state, &mut self.ws);
        for i in 0..self.model.links.len() {
            out.extend_from_slice(&[self.ws.pos[i].x, self.ws.pos[i].y, self.ws.angle[i]]);
        }
    }

    pub fn joint_angles(&self) -> Vec<f64> {
        let off = usize::from(self.model.floating);
        self.state.q[off..off + self.dof()].to_vec()
    }

    pub fn targets(&self) -> Vec<f64> {
        self.state.targets[..self.dof()].to_vec()
    }

    pub fn com(&mut self) -> DVec2 {
        crate::kinematics::positions(&self.model, &self.state, &mut self.ws);
        let mut g = DVec2::ZERO;
        for (i, l) in self.model.links.iter().enumerate() {
            g += l.mass * self.ws.pos[i];
        }
        g / self.model.mass
    }

    /// The character's failure condition: its failure link tilted past the limit, or a
    /// failing contact point (head, hip) touching the ground or any piece of the world.
    pub fn failed(&mut self) -> bool {
        crate::kinematics::positions(&self.model, &self.state, &mut self.ws);
        self.failed_at_positions()
    }

    fn failed_at_positions(&self) -> bool {
        if let Some(f) = &self.model.failure {
            let a = self.ws.angle[f.link];
            let tilt = libm::remainder(a, std::f64::consts::TAU);
            if tilt.abs() > f.max_tilt {
                return true;
            }
        }
        self.model.contacts.iter().enumerate().any(|(c, cp)| cp.fails && self.model.world.clearance(self.ws.contact_point(&self.model, c)) < 0.0)
    }

    /// The character's highlight criterion (a prediction worth jumping out): upright, grounded,
    /// balanced, as its data says. Never true while failed.
    pub fn good(&mut self) -> bool {
        crate::kinematics::positions(&self.model, &self.state, &mut self.ws);
        !self.failed_at_positions() && self.good_at_positions()
    }

    fn good_at_positions(&self) -> bool {
        let Some(h) = &self.model.highlight else { return false };
        let tilt = libm::remainder(self.ws.angle[h.link], std::f64::consts::TAU);
        if tilt.abs() > h.max_tilt {
            return false;
        }
        if h.grounded.iter().any(|&c| self.model.world.clearance(self.ws.contact_point(&self.model, c)) > 0.002) {
            return false;
        }
        if h.com_over_support {
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for c in 0..self.model.contacts.len() {
                let x = self.ws.contact_point(&self.model, c);
                if self.model.world.clearance(x) <= 0.002 {
                    lo = lo.min(x.x);
                    hi = hi.max(x.x);
                }
            }
            let mut g = DVec2::ZERO;
            for (i, l) in self.model.links.iter().enumerate() {
                g += l.mass * self.ws.pos[i];
            }
            let gx = g.x / self.model.mass;
            if !(lo..=hi).contains(&gx) {
                return false;
            }
        }
        true
    }

    /// From the current state, holds input (u, v) and steps until `seconds` have passed or the
    /// character fails. Returns the layout of ROLLOUT_HEADER; the Sim is left at the end.
    pub fn rollout(&mut self, u: f64, v: f64, seconds: f64, strobe_every: u32) -> Result<Vec<f64>, String> {
        if !seconds.is_finite() || seconds < 0.0 || seconds > ROLLOUT_MAX_SECONDS {
            return Err(format!("rollout: seconds must be in [0, {ROLLOUT_MAX_SECONDS}], got {seconds}"));
        }
        self.set_input(u, v)?;
        let steps = (seconds / self.model.dt).round() as u64;
        let (u, v) = (self.state.input[0], self.state.input[1]);
        let links = self.model.links.len();
        let every = u64::from(strobe_every.max(1));
        let frames = if strobe_every == 0 { 0 } else { steps / every };
        let mut out = Vec::with_capacity(ROLLOUT_HEADER + 3 * links * (frames as usize + 1));
        out.extend_from_slice(&[0.0, 0.0, 0.0, links as f64, 0.0]);
        let mut taken = 0u64;
        let mut failed = false;
        let mut strobed = 0u64;
        while taken < steps {
            // the mapping is evaluated every step, as the main loop does with a held input
            self.state.input = [u, v];
            self.reapply_input();
            step::step(&self.model, &mut self.state, &mut self.ws, &mut self.rows, &mut self.kick)?;
            taken += 1;
            crate::kinematics::positions(&self.model, &self.state, &mut self.ws);
            if strobe_every != 0 && taken % every == 0 && strobed < frames {
                for i in 0..links {
                    out.extend_from_slice(&[self.ws.pos[i].x, self.ws.pos[i].y, self.ws.angle[i]]);
                }
                strobed += 1;
            }
            if self.failed_at_positions() {
                failed = true;
                break;
            }
        }
        out[0] = taken as f64;
        out[1] = if failed { 1.0 } else { 0.0 };
        out[2] = strobed as f64;
        out[4] = if !failed && self.good_at_positions() { 1.0 } else { 0.0 };
        self.push_poses(&mut out);
        Ok(out)
    }

    /// Multiplies every PD gain by `scale` ∈ [0.1, 4]; part of the state, so snapshots carry it.
    pub fn set_gain_scale(&mut self, scale: f64) -> Result<(), String> {
        if !scale.is_finite() || !(snapshot::GAIN_SCALE_MIN..=snapshot::GAIN_SCALE_MAX).contains(&scale) {
            return Err(format!("setGainScale: {scale} is outside [{}, {}]", snapshot::GAIN_SCALE_MIN, snapshot::GAIN_SCALE_MAX));
        }
        self.state.gain_scale = scale;
        Ok(())
    }

    /// The desired pose drawn as the wireframe: the root where it is, every joint at its target.
    pub fn target_poses(&mut self) -> Vec<f64> {
        let mut s = self.state.clone();
        let off = usize::from(self.model.floating);
        let dof = self.dof();
        s.q[off..off + dof].copy_from_slice(&self.state.targets[..dof]);
        crate::kinematics::positions(&self.model, &self.state, &mut self.ws);
        let root = self.ws.pos[0];
        crate::kinematics::positions(&self.model, &s, &mut self.ws);
        let shift = root - self.ws.pos[0];
        let mut out = Vec::with_capacity(3 * self.model.links.len());
        for i in 0..self.model.links.len() {
            let p = self.ws.pos[i] + shift;
            out.extend_from_slice(&[p.x, p.y, self.ws.angle[i]]);
        }
        out
    }

    pub fn set_gravity(&mut self, gx: f64, gy: f64) -> Result<(), String> {
        if !gx.is_finite() || !gy.is_finite() {
            return Err(format!("setGravity: ({gx}, {gy}) is not finite"));
        }
        self.state.gravity = [gx, gy];
        Ok(())
    }

    /// Mechanical energy (kinetic + gravitational; contact springs excluded), J. The stored
    /// momenta are the step's start values, so this is the energy at the state's time.
    pub fn energy(&mut self) -> Result<f64, String> {
        // rates() derived this state, so the workspace holds its mass matrix
        let (qd, com_vel) = self.rates()?;
        let nc = self.model.coords();
        let mut t = 0.5 * self.model.mass * com_vel.length_squared();
        for k in 0..nc {
            for l in 0..nc {
                t += 0.5 * qd[k] * self.ws.mass[k][l] * qd[l];
            }
        }
        let g = DVec2::new(self.state.gravity[0], self.state.gravity[1]);
        let v: f64 = self.model.links.iter().enumerate().map(|(i, l)| -l.mass * g.dot(self.ws.pos[i])).sum();
        Ok(t + v)
    }

    /// Angular momentum about the whole body's COM, kg·m²/s.
    pub fn angular_momentum(&mut self) -> Result<f64, String> {
        let (qd, com_vel) = self.rates()?;
        step::derive(&self.model, &self.state, &mut self.ws)?;
        self.ws.qd = qd;
        self.ws.com_vel = com_vel;
        crate::kinematics::velocities(&self.model, &mut self.ws);
        let g = {
            let mut g = DVec2::ZERO;
            for (i, l) in self.model.links.iter().enumerate() {
                g += l.mass * self.ws.pos[i];
            }
            g / self.model.mass
        };
        let com_vel = self.ws.com_vel;
        let mut l = 0.0;
        for (i, link) in self.model.links.iter().enumerate() {
            l += link.inertia * self.ws.omega[i] + link.mass * (self.ws.pos[i] - g).perp_dot(self.ws.vel[i] - com_vel);
        }
        Ok(l)
    }

    /// COM velocity, m/s: the linear momentum over the mass, exact while nothing touches (while
    /// the ground pushes, the stored momentum plus the contact's lag, see state.rs).
    pub fn com_velocity(&mut self) -> Result<DVec2, String> {
        Ok(self.rates()?.1)
    }

    /// q̇ and ċ at the state's time: the stored momenta plus the stiff forces' lag (state.rs).
    fn rates(&mut self) -> Result<([f64; MAX_COORDS], DVec2), String> {
        let s = &self.state;
        let nc = self.model.coords();
        step::derive(&self.model, s, &mut self.ws)?;
        let mut qd = [0.0; MAX_COORDS];
        for k in 0..nc {
            qd[k] = s.p[k] + s.lag[k];
        }
        crate::dynamics::solve(&self.ws.chol, nc, &mut qd);
        let com_vel = if self.model.floating { DVec2::new(s.com_momentum[0] + s.com_lag[0], s.com_momentum[1] + s.com_lag[1]) / self.model.mass } else { DVec2::ZERO };
        Ok((qd, com_vel))
    }

    /// The coordinate rates: the root's angular rate (floating) then the joint rates, rad/s.
    pub fn coordinate_rates(&mut self) -> Result<Vec<f64>, String> {
        let nc = self.model.coords();
        Ok(self.rates()?.0[..nc].to_vec())
    }

    /// Sets the COM velocity and the coordinate rates (root angular rate if floating, then
    /// every joint's), as initial conditions: q̇ → p = M q̇. A fixed root takes no COM velocity.
    pub fn set_rates(&mut self, com_vel: DVec2, qd: &[f64]) -> Result<(), String> {
        let nc = self.model.coords();
        let what = if self.model.floating { "the root's angular rate then one per joint" } else { "one per joint" };
        if qd.len() != nc {
            return Err(format!("setRates: '{}' needs {nc} rates ({what}), got {}", self.model.name, qd.len()));
        }
        if let Some(i) = qd.iter().position(|a| !a.is_finite() || a.abs() > 1e3) {
            return Err(format!("setRates: rate {i} is {}, not a finite number within ±1000 rad/s", qd[i]));
        }
        if !com_vel.is_finite() || com_vel.abs().max_element() > 1e3 {
            return Err(format!("setRates: COM velocity ({}, {}) is not finite within ±1000 m/s", com_vel.x, com_vel.y));
        }
        if !self.model.floating && com_vel != DVec2::ZERO {
            return Err(format!("setRates: '{}' has a fixed root, so its COM velocity cannot be set", self.model.name));
        }
        step::derive(&self.model, &self.state, &mut self.ws)?;
        for k in 0..nc {
            self.state.p[k] = (0..nc).map(|l| self.ws.mass[k][l] * qd[l]).sum();
        }
        self.state.com_momentum = [self.model.mass * com_vel.x, self.model.mass * com_vel.y];
        self.state.com_lag = [0.0; 2];
        self.state.lag = [0.0; MAX_COORDS];
        Ok(())
    }

    /// Moves the whole body so that its COM is at (x, y), m (floating characters only).
    pub fn place_com(&mut self, x: f64, y: f64) -> Result<(), String> {
        if !self.model.floating {
            return Err(format!("placeCom: '{}' has a fixed root", self.model.name));
        }
        if !x.is_finite() || !y.is_finite() || x.abs() > 1e3 || y.abs() > 1e3 {
            return Err(format!("placeCom: ({x}, {y}) is not finite within ±1000 m"));
        }
        self.set_com(x, y);
        Ok(())
    }

    pub fn set_com(&mut self, x: f64, y: f64) {
        self.state.com = [x, y];
    }
}
