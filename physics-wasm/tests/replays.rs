//! Recordings made in the browser's code (tests/fixtures/recordings) replayed natively: the
//! golden recordings' scripts and 50 generated random performances must reach the hash the wasm
//! build recorded. Native only: it reads the fixtures from disk.
#![cfg(not(target_arch = "wasm32"))]

use physics_wasm::sim::Sim;
use serde_json::Value;
use std::path::PathBuf;

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/fixtures/recordings")
}

fn bits(v: &Value) -> f64 {
    f64::from_bits(u64::from_str_radix(v.as_str().unwrap(), 16).unwrap())
}

fn k(v: &Value) -> f64 {
    v.as_f64().unwrap() / 65535.0
}

/// The replay rule: events of step s in order, then one step while s < endStep.
fn play(character: &str, gain: f64, mapping: &str, mirror: bool, start: (f64, f64), end: u64, events: &[(u64, Box<dyn Fn(&mut Sim)>)]) -> String {
    let mut sim = Sim::new(character).unwrap();
    sim.set_gain_scale(gain).unwrap();
    sim.set_mapping(mapping).unwrap();
    sim.set_mirror(mirror);
    sim.set_input(start.0, start.1).unwrap();
    let mut next = 0;
    for s in 0..=end {
        while next < events.len() && events[next].0 == s {
            (events[next].1)(&mut sim);
            next += 1;
        }
        if s < end {
            sim.step(1).unwrap();
        }
    }
    physics_wasm::hash::hex(sim.state_hash())
}

#[test]
fn golden_recordings_replay_natively_to_their_hash() {
    let mut played = 0;
    for entry in std::fs::read_dir(fixtures()).unwrap() {
        let path = entry.unwrap().path();
        if !path.to_string_lossy().ends_with(".replay.json") {
            continue;
        }
        let d: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let events: Vec<(u64, Box<dyn Fn(&mut Sim)>)> = d["events"].as_array().unwrap().iter().map(|e| {
            let step = e["step"].as_u64().unwrap();
            let f: Box<dyn Fn(&mut Sim)> = match e["kind"].as_str().unwrap() {
                "input" => { let (u, v) = (k(&e["ku"]), k(&e["kv"])); Box::new(move |s: &mut Sim| s.set_input(u, v).unwrap()) }
                "mapping" => { let m = e["mapping"].as_str().unwrap().to_string(); Box::new(move |s: &mut Sim| s.set_mapping(&m).unwrap()) }
                "mirror" => { let on = e["mirror"].as_bool().unwrap(); Box::new(move |s: &mut Sim| s.set_mirror(on)) }
                "gain" => { let g = bits(&e["gainScaleBits"]); Box::new(move |s: &mut Sim| s.set_gain_scale(g).unwrap()) }
                other => panic!("{}: unknown event {other}", path.display()),
            };
            (step, f)
        }).collect();
        let st = &d["start"];
        let hash = play(d["character"].as_str().unwrap(), bits(&d["gainScaleBits"]), st["mapping"].as_str().unwrap(), st["mirror"].as_bool().unwrap(), (k(&st["ku"]), k(&st["kv"])), d["endStep"].as_u64().unwrap(), &events);
        assert_eq!(hash, d["expectedHash"].as_str().unwrap(), "{} replays natively to another hash", path.display());
        played += 1;
    }
    assert!(played >= 5, "only {played} golden recordings found");
}

#[test]
fn fifty_random_performances_replay_natively_to_their_hash() {
    let d: Value = serde_json::from_str(&std::fs::read_to_string(fixtures().join("random-50.replays.json")).unwrap()).unwrap();
    let all = d["performances"].as_array().unwrap();
    assert_eq!(all.len(), 50);
    for (i, p) in all.iter().enumerate() {
        let events: Vec<(u64, Box<dyn Fn(&mut Sim)>)> = p["events"].as_array().unwrap().iter().map(|e| {
            let step = e[0].as_u64().unwrap();
            let f: Box<dyn Fn(&mut Sim)> = match e[1].as_str().unwrap() {
                "i" => { let (u, v) = (k(&e[2]), k(&e[3])); Box::new(move |s: &mut Sim| s.set_input(u, v).unwrap()) }
                "m" => { let m = e[2].as_str().unwrap().to_string(); Box::new(move |s: &mut Sim| s.set_mapping(&m).unwrap()) }
                "r" => { let on = e[2].as_bool().unwrap(); Box::new(move |s: &mut Sim| s.set_mirror(on)) }
                "g" => { let g = bits(&e[2]); Box::new(move |s: &mut Sim| s.set_gain_scale(g).unwrap()) }
                other => panic!("performance {i}: unknown event {other}"),
            };
            (step, f)
        }).collect();
        let st = &p["start"];
        let hash = play(p["character"].as_str().unwrap(), bits(&p["gainScaleBits"]), st["mapping"].as_str().unwrap(), st["mirror"].as_bool().unwrap(), (k(&st["ku"]), k(&st["kv"])), p["endStep"].as_u64().unwrap(), &events);
        assert_eq!(hash, p["expectedHash"].as_str().unwrap(), "random performance {i} replays natively to another hash");
    }
}
