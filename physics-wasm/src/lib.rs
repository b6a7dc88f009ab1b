//! Glimpse's planar physics, for the browser, its workers and Node.
//!
//! This file is the wasm boundary only: `Sim` wraps `sim::Sim` (all physics lives in the other
//! modules and is tested natively), errors become JS `Error`s, and only numbers, strings, typed
//! arrays and one plain object of numbers (`limits`) cross.
#![deny(clippy::unwrap_used)]

pub mod challenge;
pub mod contact;
pub mod dynamics;
pub mod forces;
pub mod hash;
pub mod integrate;
pub mod kinematics;
pub mod mapping;
pub mod model;
pub mod pd;
pub mod sim;
pub mod snapshot;
pub mod solve;
pub mod spec;
pub mod state;
pub mod step;
pub mod world;

use wasm_bindgen::prelude::*;

fn js(e: String) -> JsError {
    JsError::new(&e)
}

#[wasm_bindgen(typescript_custom_section)]
const LIMITS_TS: &'static str = r#"
/** What `Sim.limits()` returns: the physics' limits, for the front end to check input against. */
export interface SimLimits {
  /** links per character */
  readonly maxLinks: number;
  /** ground contact points per character */
  readonly maxContacts: number;
  /** mappings a Sim holds, the character's own and custom ones together */
  readonly maxMappings: number;
  /** longest custom mapping name, in UTF-8 bytes */
  readonly mappingNameBytes: number;
  /** grid points per side of a mapping (nu, nv ∈ 1..mappingGridMax) */
  readonly mappingGridMax: number;
  /** setGainScale's range */
  readonly gainScaleMin: number;
  readonly gainScaleMax: number;
  /** numbers before the first strobe frame in rollout()'s result */
  readonly rolloutHeader: number;
  /** rollout()'s longest `seconds` */
  readonly rolloutMaxSeconds: number;
  /** the largest snapshot restore() accepts, bytes */
  readonly snapshotMaxBytes: number;
}
"#;

#[wasm_bindgen]
extern "C" {
    #[wasm_bindgen(typescript_type = "SimLimits")]
    pub type SimLimits;
}

#[wasm_bindgen]
pub struct Sim(sim::Sim, Vec<u8>);

#[wasm_bindgen]
impl Sim {
    /// "luxo" | "biped" | …; an unknown name throws an Error naming the choices.
    #[wasm_bindgen(constructor)]
    pub fn new(character: &str) -> Result<Sim, JsError> {
        sim::Sim::new(character).map(|s| Sim(s, Vec::with_capacity(1024))).map_err(js)
    }

    /// A character given as JSON at run time (the format of `characterSpec`'s), refused with
    /// the same errors as an embedded one's.
    #[wasm_bindgen(js_name = fromJson)]
    pub fn from_json(json: &str) -> Result<Sim, JsError> {
        sim::Sim::from_json(json).map(|s| Sim(s, Vec::with_capacity(1024))).map_err(js)
    }

    pub fn characters() -> Vec<String> {
        sim::Sim::characters()
    }

    /// An embedded character in an embedded world ("flat" | "steps" | …, `Sim.worlds()`); an
    /// unknown name throws an Error naming the choices.
    #[wasm_bindgen(js_name = withWorld)]
    pub fn with_world(character: &str, world: &str) -> Result<Sim, JsError> {
        sim::Sim::with_world(character, world).map(|s| Sim(s, Vec::with_capacity(1024))).map_err(js)
    }

    /// A character and a world, both given as JSON at run time, with the checks of embedded ones.
    #[wasm_bindgen(js_name = fromJsonWithWorld)]
    pub fn from_json_with_world(character: &str, world: &str) -> Result<Sim, JsError> {
        sim::Sim::from_json_with_world(character, world).map(|s| Sim(s, Vec::with_capacity(1024))).map_err(js)
    }

    /// The embedded worlds' ids, sorted.
    pub fn worlds() -> Vec<String> {
        crate::world::world_ids()
    }

    /// A world's JSON as embedded.
    #[wasm_bindgen(js_name = worldSpec)]
    pub fn world_spec(id: &str) -> Result<String, JsError> {
        crate::world::world_json(id).map(str::to_string).map_err(js)
    }

    /// The id of the world this Sim is in.
    #[wasm_bindgen(getter)]
    pub fn world(&self) -> String {
        self.0.model.world.id.clone()
    }

    /// What to draw of the world, as JSON: `{ id, description, ground: [[from, to]], pits:
    /// [[from, to, depth]], polygons: [{ kind, points: [[x, y]], mu }] }`, metres.
    #[wasm_bindgen(js_name = worldOutline)]
    pub fn world_outline(&self) -> String {
        self.0.model.world.outline_json()
    }

    /// The physics' limits as a plain JS object (typed `SimLimits`, a fresh object per call,
    /// nothing to free): `{ maxLinks, maxContacts, maxMappings, mappingNameBytes, mappingGridMax,
    /// gainScaleMin, gainScaleMax, rolloutHeader, rolloutMaxSeconds, snapshotMaxBytes }`, all
    /// numbers. The front end reads them here instead of keeping copies.
    pub fn limits() -> Result<SimLimits, JsError> {
        let l = sim::Sim::limits();
        let o = js_sys::Object::new();
        let entries: [(&str, f64); 10] = [
            ("maxLinks", l.max_links as f64),
            ("maxContacts", l.max_contacts as f64),
            ("maxMappings", l.max_mappings as f64),
            ("mappingNameBytes", l.mapping_name_bytes as f64),
            ("mappingGridMax", l.mapping_grid_max as f64),
            ("gainScaleMin", l.gain_scale_min),
            ("gainScaleMax", l.gain_scale_max),
            ("rolloutHeader", l.rollout_header as f64),
            ("rolloutMaxSeconds", l.rollout_max_seconds),
            ("snapshotMaxBytes", l.snapshot_max_bytes as f64),
        ];
        for (k, v) in entries {
            js_sys::Reflect::set(&o, &JsValue::from_str(k), &JsValue::from_f64(v)).map_err(|_| JsError::new(&format!("limits: could not set {k}")))?;
        }
        Ok(o.unchecked_into())
    }

    /// The character's JSON as embedded.
    #[wasm_bindgen(js_name = characterSpec)]
    pub fn character_spec(name: &str) -> Result<String, JsError> {
        sim::Sim::character_spec(name).map(str::to_string).map_err(js)
    }

    #[wasm_bindgen(getter)]
    pub fn character(&self) -> String {
        self.0.model.name.clone()
    }

    /// actuated joints
    #[wasm_bindgen(getter)]
    pub fn dof(&self) -> usize {
        self.0.dof()
    }

    /// fixed step, s
    #[wasm_bindgen(getter)]
    pub fn dt(&self) -> f64 {
        self.0.dt()
    }

    pub fn time(&self) -> f64 {
        self.0.time()
    }

    /// steps since the start
    #[wasm_bindgen(js_name = stepCount)]
    pub fn step_count(&self) -> f64 {
        self.0.state.step as f64
    }

    #[wasm_bindgen(js_name = setTargets)]
    pub fn set_targets(&mut self, angles: &[f64]) -> Result<(), JsError> {
        self.0.set_targets(angles).map_err(js)
    }

    pub fn targets(&self) -> Vec<f64> {
        self.0.targets()
    }

    pub fn mappings(&self) -> Vec<String> {
        self.0.mappings()
    }

    /// Adds (or replaces) a mapping: JSON like a character's `mappings[]` entry. Returns its name.
    #[wasm_bindgen(js_name = addMapping)]
    pub fn add_mapping(&mut self, json: &str) -> Result<String, JsError> {
        self.0.add_mapping(json).map_err(js)
    }

    #[wasm_bindgen(js_name = setMapping)]
    pub fn set_mapping(&mut self, name: &str) -> Result<(), JsError> {
        self.0.set_mapping(name).map_err(js)
    }

    pub fn mapping(&self) -> String {
        self.0.mapping().to_string()
    }

    #[wasm_bindgen(js_name = setMirror)]
    pub fn set_mirror(&mut self, on: bool) {
        self.0.set_mirror(on);
    }

    pub fn mirror(&self) -> bool {
        self.0.state.mirror
    }

    /// Evaluates the active mapping at (u, v) ∈ [0,1]² (clamped) into the PD targets.
    #[wasm_bindgen(js_name = setInput)]
    pub fn set_input(&mut self, u: f64, v: f64) -> Result<(), JsError> {
        self.0.set_input(u, v).map_err(js)
    }

    pub fn step(&mut self, n: u32) -> Result<(), JsError> {
        self.0.step(n).map_err(js)
    }

    /// everything that affects the future, versioned and checksummed
    pub fn snapshot(&mut self) -> Vec<u8> {
        self.0.snapshot()
    }

    /// Malformed, of another character or version: throws, and the state is unchanged.
    /// The bytes are copied into a buffer the Sim keeps, so a restore allocates nothing.
    pub fn restore(&mut self, bytes: &js_sys::Uint8Array) -> Result<(), JsError> {
        let n = bytes.length() as usize;
        if n > snapshot::MAX_BYTES {
            return Err(js(format!("restore: a snapshot of {n} bytes is larger than any character's ({} at most)", snapshot::MAX_BYTES)));
        }
        self.1.resize(n, 0);
        bytes.copy_to(&mut self.1[..n]);
        self.0.restore(&self.1).map_err(js)
    }

    /// 16 hex digits: 64-bit hash of the snapshot bytes
    #[wasm_bindgen(js_name = stateHash)]
    pub fn state_hash(&mut self) -> String {
        hash::hex(self.0.state_hash())
    }

    /// [x, y, angle] per link, world frame, y up, metres
    #[wasm_bindgen(js_name = linkPoses)]
    pub fn link_poses(&mut self) -> Vec<f64> {
        self.0.link_poses()
    }

    #[wasm_bindgen(js_name = jointAngles)]
    pub fn joint_angles(&self) -> Vec<f64> {
        self.0.joint_angles()
    }

    /// [x, y] centre of mass
    pub fn com(&mut self) -> Vec<f64> {
        let c = self.0.com();
        vec![c.x, c.y]
    }

    pub fn failed(&mut self) -> bool {
        self.0.failed()
    }

    /// the character's highlight criterion holds now (upright, grounded, balanced)
    pub fn good(&mut self) -> bool {
        self.0.good()
    }

    /// Holds (u, v) from the current state for `seconds` or until failure. Layout (f64):
    /// [steps taken, failed 0/1, frames F, links L, good 0/1, F × L × (x, y, angle) strobe,
    ///  L × (x, y, angle) final]. The mapping is re-evaluated every step.
    /// A strobe frame every `strobeEvery` steps (0: none). The Sim is left at the rollout's end.
    pub fn rollout(&mut self, u: f64, v: f64, seconds: f64, strobe_every: u32) -> Result<Vec<f64>, JsError> {
        self.0.rollout(u, v, seconds, strobe_every).map_err(js)
    }

    /// Multiplies every PD gain, in [0.1, 4]; carried by snapshots.
    #[wasm_bindgen(js_name = setGainScale)]
    pub fn set_gain_scale(&mut self, scale: f64) -> Result<(), JsError> {
        self.0.set_gain_scale(scale).map_err(js)
    }

    #[wasm_bindgen(js_name = gainScale)]
    pub fn gain_scale(&self) -> f64 {
        self.0.state.gain_scale
    }

    /// The desired pose (root where it is, joints at their targets), laid out like linkPoses.
    #[wasm_bindgen(js_name = targetPoses)]
    pub fn target_poses(&mut self) -> Vec<f64> {
        self.0.target_poses()
    }

    /// The input (u, v) the targets came from.
    pub fn input(&self) -> Vec<f64> {
        self.0.state.input.to_vec()
    }

    #[wasm_bindgen(js_name = setGravity)]
    pub fn set_gravity(&mut self, gx: f64, gy: f64) -> Result<(), JsError> {
        self.0.set_gravity(gx, gy).map_err(js)
    }

    /// kinetic + gravitational energy, J
    pub fn energy(&mut self) -> Result<f64, JsError> {
        self.0.energy().map_err(js)
    }

    /// Research API: sets initial conditions. `comVelocity` is [vx, vy], m/s (a fixed-root
    /// character takes only [0, 0]); `rates` the coordinate rates, rad/s: the root's angular rate
    /// (floating) then one per joint, as `coordinateRates` returns them. Throws, changing
    /// nothing, on a wrong count or a value not finite within ±1000.
    #[wasm_bindgen(js_name = setRates)]
    pub fn set_rates(&mut self, com_velocity: &[f64], rates: &[f64]) -> Result<(), JsError> {
        let [vx, vy] = com_velocity else {
            return Err(js(format!("setRates: the COM velocity is [vx, vy], got {} numbers", com_velocity.len())));
        };
        self.0.set_rates(glam::DVec2::new(*vx, *vy), rates).map_err(js)
    }

    /// The coordinate rates now: the root's angular rate (floating) then the joints', rad/s.
    #[wasm_bindgen(js_name = coordinateRates)]
    pub fn coordinate_rates(&mut self) -> Result<Vec<f64>, JsError> {
        self.0.coordinate_rates().map_err(js)
    }

    /// Angular momentum about the whole body's COM, kg·m²/s (counter-clockwise positive).
    #[wasm_bindgen(js_name = angularMomentum)]
    pub fn angular_momentum(&mut self) -> Result<f64, JsError> {
        self.0.angular_momentum().map_err(js)
    }

    /// [vx, vy], the COM velocity, m/s.
    #[wasm_bindgen(js_name = comVelocity)]
    pub fn com_velocity(&mut self) -> Result<Vec<f64>, JsError> {
        self.0.com_velocity().map(|v| vec![v.x, v.y]).map_err(js)
    }

    /// Moves the whole body, pose unchanged, so its COM is at (x, y), m; floating characters
    /// only (a fixed root throws), within ±1000 m.
    #[wasm_bindgen(js_name = placeCom)]
    pub fn place_com(&mut self, x: f64, y: f64) -> Result<(), JsError> {
        self.0.place_com(x, y).map_err(js)
    }
}

/// One attempt at a challenge (challenges/*.json). It reads what a Sim reports after each step
/// (link poses, centre of mass, failed, good) and gives a verdict from those alone, so a replay
/// anywhere gives the verdict the performance got.
#[wasm_bindgen]
pub struct Judge(challenge::Judge);

#[wasm_bindgen]
impl Judge {
    /// The embedded challenges' ids, sorted.
    pub fn challenges() -> Vec<String> {
        challenge::challenge_ids()
    }

    /// A challenge's JSON, as embedded; an unknown id throws naming the choices.
    #[wasm_bindgen(js_name = challengeSpec)]
    pub fn challenge_spec(id: &str) -> Result<String, JsError> {
        challenge::challenge_json(id).map(str::to_string).map_err(js)
    }

    /// A judge of challenge `id` for its character; throws for an unknown id or a bad test.
    #[wasm_bindgen(constructor)]
    pub fn new(id: &str) -> Result<Judge, JsError> {
        let spec = challenge::challenge_json(id).and_then(challenge::parse_spec).map_err(js)?;
        let sim = sim::Sim::with_world(&spec.character, &spec.world).map_err(js)?;
        challenge::Judge::new(spec, &sim).map(Judge).map_err(js)
    }

    /// The attempt starts from the state with these link poses and centre of mass.
    pub fn begin(&mut self, poses: &[f64], com: &[f64]) -> Result<(), JsError> {
        let c = two(com)?;
        self.0.begin(poses, c).map_err(js)
    }

    /// After each step, the Sim's reading: 0 running, 1 done, 2 fell, 3 time up. Once given, a
    /// verdict stays.
    pub fn observe(&mut self, poses: &[f64], com: &[f64], failed: bool, good: bool) -> Result<u8, JsError> {
        let c = two(com)?;
        self.0.observe(&challenge::Reading { poses, com: c, failed, good }).map(challenge::Verdict::code).map_err(js)
    }

    /// JSON: {id, verdict, steps, seconds, limit, stage, stages, progress: {done, of, unit}, turn}.
    pub fn status(&self) -> String {
        self.0.status_json()
    }
}

fn two(xs: &[f64]) -> Result<[f64; 2], JsError> {
    match xs {
        [x, y] => Ok([*x, *y]),
        _ => Err(JsError::new(&format!("a centre of mass is two numbers, got {}", xs.len()))),
    }
}
