//! Shared by the test files: the characters every test runs over, characters built for tests,
//! and helpers.
#![allow(dead_code)]

use physics_wasm::sim::Sim;

// tests/characters/*.json, embedded by build.rs for the tests only
include!(concat!(env!("OUT_DIR"), "/test_characters.rs"));

/// A character the tests run over.
pub struct Character {
    pub name: String,
    /// the JSON of a test-only character; shipped ones are built by name, as the front end does
    json: Option<&'static str>,
}

impl Character {
    pub fn sim(&self) -> Sim {
        match self.json {
            None => Sim::new(&self.name),
            Some(json) => Sim::from_json(json),
        }
        .unwrap_or_else(|e| panic!("{}: {e}", self.name))
    }

    pub fn shipped(&self) -> bool {
        self.json.is_none()
    }

    /// the character's JSON text
    pub fn json(&self) -> &'static str {
        self.json.unwrap_or_else(|| Sim::character_spec(&self.name).unwrap())
    }
}

/// Every shipped character (`Sim::characters()`), then every test-only one: adding a file to
/// characters/ or tests/characters/ adds it to every test that iterates these.
pub fn every_character() -> Vec<Character> {
    let mut all: Vec<Character> = Sim::characters().into_iter().map(|name| Character { name, json: None }).collect();
    all.extend(TEST_CHARACTERS.iter().map(|(name, json)| Character { name: (*name).to_string(), json: Some(json) }));
    all
}

/// A link hanging from a fixed pivot (the root link, which never moves).
pub fn pendulum(ks: f64, kd: f64, gravity: f64) -> Sim {
    Sim::from_json(&format!(r#"{{
      "name": "pendulum", "dt": 0.005555555555555556, "gravity": [0, {gravity}],
      "root": {{ "link": "pivot", "position": [0, 2], "angleDeg": 0, "floating": false }},
      "links": [ {{ "name": "pivot", "mass": 1, "inertia": 0.01 }},
                 {{ "name": "bob", "mass": 2, "inertia": 0.02 }} ],
      "joints": [ {{ "name": "swing", "parent": "pivot", "child": "bob", "parentAnchor": [0, 0], "childAnchor": [0, 0.5],
                    "minDeg": -1000, "maxDeg": 1000, "ks": {ks}, "kd": {kd}, "torqueLimit": 1e9 }} ],
      "contacts": [], "ground": {{ "kn": 1000, "cn": 0, "kt": 1000, "ct": 0, "mu": 1 }},
      "jointLimits": {{ "ks": 0, "kd": 0 }},
      "initialDeg": [0],
      "mappings": [ {{ "name": "hold", "nu": 1, "nv": 1, "posesDeg": [[[0]]] }} ]
    }}"#)).expect("pendulum model")
}

/// moment of inertia of the pendulum's bob about its pivot: I + m r²
pub const PENDULUM_I: f64 = 0.02 + 2.0 * 0.25;

/// A flat free block resting on two corner contacts.
pub fn block(mu: f64) -> Sim {
    Sim::from_json(&format!(r#"{{
      "name": "block", "dt": 0.005555555555555556, "gravity": [0, -9.81],
      "root": {{ "link": "block", "position": [0, 0.02], "angleDeg": 0, "floating": true }},
      "links": [ {{ "name": "block", "mass": 2, "inertia": 0.0168 }} ],
      "joints": [],
      "contacts": [ {{ "name": "left", "link": "block", "point": [-0.15, -0.02] }},
                    {{ "name": "middle", "link": "block", "point": [0, -0.02] }},
                    {{ "name": "right", "link": "block", "point": [0.15, -0.02] }} ],
      "ground": {{ "kn": 20000, "cn": 200, "kt": 20000, "ct": 200, "mu": {mu} }},
      "jointLimits": {{ "ks": 0, "kd": 0 }},
      "initialDeg": [],
      "mappings": [ {{ "name": "none", "nu": 1, "nv": 1, "posesDeg": [[[]]] }} ]
    }}"#)).expect("block model")
}

pub fn steps_for(sim: &Sim, seconds: f64) -> u32 {
    (seconds / sim.dt()).round() as u32
}

/// deepest penetration of any contact point, m
pub fn penetration(sim: &mut Sim) -> f64 {
    let poses = sim.link_poses();
    let mut deepest: f64 = 0.0;
    for cp in &sim.model.contacts {
        let (x, y, a) = (poses[3 * cp.link], poses[3 * cp.link + 1], poses[3 * cp.link + 2]);
        let _ = x;
        let py = y + a.sin() * cp.point.x + a.cos() * cp.point.y;
        deepest = deepest.max(-py);
    }
    deepest
}

/// world x of every contact point touching the ground
pub fn grounded_x(sim: &mut Sim) -> Vec<f64> {
    let poses = sim.link_poses();
    let mut out = Vec::new();
    for cp in &sim.model.contacts {
        let (x, y, a) = (poses[3 * cp.link], poses[3 * cp.link + 1], poses[3 * cp.link + 2]);
        let px = x + a.cos() * cp.point.x - a.sin() * cp.point.y;
        let py = y + a.sin() * cp.point.x + a.cos() * cp.point.y;
        if py < 0.0 {
            out.push(px);
        }
    }
    out
}

/// A seeded xorshift64 stream of inputs in [0, 1), so random-input tests are the same every run.
pub fn xorshift(mut seed: u64) -> impl FnMut() -> f64 {
    move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed % 1_000_000) as f64 / 1e6
    }
}
