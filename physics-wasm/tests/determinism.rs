//! Snapshot/restore and determinism, after Box2D's test_snapshot / test_determinism and MuJoCo's
//! GetSetStateStepEqual. Each runs natively and in wasm.

mod support;
use physics_wasm::sim::Sim;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

const GOLDEN: &str = include_str!("golden.json");

/// Plays a character's scripted sequence from golden.json; returns the final hash.
fn play_script(name: &str) -> String {
    let doc: serde_json::Value = serde_json::from_str(GOLDEN).unwrap();
    let script = &doc["scripts"][name];
    let mirror_at: Vec<u64> = script["mirrorAt"].as_array().unwrap().iter().map(|x| x.as_u64().unwrap()).collect();
    let mut sim = Sim::new(name).unwrap();
    let mut mirror = false;
    for (i, seg) in script["steps"].as_array().unwrap().iter().enumerate() {
        if mirror_at.contains(&(i as u64)) {
            mirror = !mirror;
            sim.set_mirror(mirror);
        }
        let s = seg.as_array().unwrap();
        sim.set_input(s[0].as_f64().unwrap(), s[1].as_f64().unwrap()).unwrap();
        sim.step(s[2].as_u64().unwrap() as u32).unwrap();
    }
    physics_wasm::hash::hex(sim.state_hash())
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn golden_hash_after_a_scripted_sequence() {
    let doc: serde_json::Value = serde_json::from_str(GOLDEN).unwrap();
    let mut wrong = Vec::new();
    for name in ["luxo", "biped"] {
        let expected = doc["scripts"][name]["hash"].as_str().unwrap();
        let actual = play_script(name);
        // printed before asserting, so a deliberate physics change can update golden.json
        println!("golden {name}: {actual}");
        if actual != expected {
            wrong.push(format!("{name}: expected {expected}, got {actual}"));
        }
    }
    assert!(wrong.is_empty(), "golden hashes changed (update physics-wasm/tests/golden.json if intended): {wrong:?}");
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn get_step_set_step_is_equal() {
    for name in ["luxo", "biped"] {
        let mut sim = Sim::new(name).unwrap();
        sim.set_input(0.3, 0.2).unwrap();
        sim.step(50).unwrap();
        let saved = sim.snapshot();
        sim.set_input(0.8, 0.9).unwrap();
        sim.step(300).unwrap();
        let first = sim.state_hash();
        sim.restore(&saved).unwrap();
        sim.set_input(0.8, 0.9).unwrap();
        sim.step(300).unwrap();
        assert_eq!(first, sim.state_hash(), "{name}: stepping from a restored snapshot diverged");
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn restored_and_original_stay_in_lockstep_for_1000_steps() {
    for name in ["luxo", "biped"] {
        let mut a = Sim::new(name).unwrap();
        a.set_input(0.2, 0.0).unwrap();
        a.step(100).unwrap();
        let mut b = Sim::new(name).unwrap();
        b.restore(&a.snapshot()).unwrap();
        for i in 0..1000u32 {
            // a moving input, so contacts make and break and anchors slide
            let u = 0.5 + 0.45 * (f64::from(i) * 0.013).sin();
            let v = 0.5 + 0.45 * (f64::from(i) * 0.021).cos();
            a.set_input(u, v).unwrap();
            b.set_input(u, v).unwrap();
            a.step(1).unwrap();
            b.step(1).unwrap();
            assert_eq!(a.state_hash(), b.state_hash(), "{name}: diverged at step {i}");
        }
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn every_mutated_snapshot_is_rejected_and_the_state_kept() {
    for name in ["luxo", "biped"] {
        let mut sim = Sim::new(name).unwrap();
        sim.set_input(0.1, 0.9).unwrap();
        sim.step(200).unwrap();
        let good = sim.snapshot();
        let before = sim.state_hash();
        let mut rejected = 0;
        let mut check = |bytes: &[u8], what: &str, sim: &mut Sim| {
            let err = sim.restore(bytes).expect_err(&format!("{name}: {what} was accepted"));
            assert!(err.starts_with("restore: "), "{what}: unclear error {err}");
            assert_eq!(sim.state_hash(), before, "{name}: {what} changed the state");
            rejected += 1;
        };
        for i in 0..good.len() {
            for flip in [0x01u8, 0x80, 0xff] {
                let mut bad = good.clone();
                bad[i] ^= flip;
                check(&bad, &format!("byte {i} ^ {flip:#x}"), &mut sim);
            }
        }
        for len in 0..good.len() {
            check(&good[..len], &format!("truncated to {len}"), &mut sim);
        }
        let mut longer = good.clone();
        longer.push(0);
        check(&longer, "one byte longer", &mut sim);
        let mut other_version = good.clone();
        other_version[4] = 2;
        check(&other_version, "version 2", &mut sim);
        let other = if name == "luxo" { "biped" } else { "luxo" };
        check(&Sim::new(other).unwrap().snapshot(), "another character's snapshot", &mut sim);
        // NaN, infinities and huge values in each f64 field, with a valid checksum so that the
        // field checks, not the checksum, must catch them
        let words = (good.len() - 24 - 8) / 8;
        for w in 1..words {
            for bad_value in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e300] {
                let mut bad = good.clone();
                let at = 24 + 8 * w;
                bad[at..at + 8].copy_from_slice(&bad_value.to_le_bytes());
                let n = bad.len();
                let sum = physics_wasm::hash::hash64(&bad[..n - 8]);
                bad[n - 8..].copy_from_slice(&sum.to_le_bytes());
                check(&bad, &format!("field {w} = {bad_value}"), &mut sim);
            }
        }
        assert!(rejected > 4 * good.len());
        // and the good one is still accepted
        sim.restore(&good).unwrap();
        assert_eq!(sim.state_hash(), before);
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn a_blow_up_is_reported_and_the_last_good_state_kept() {
    let mut sim = Sim::new("biped").unwrap();
    sim.step(10).unwrap();
    let before = sim.state_hash();
    // an absurd state: a momentum that throws the body past any bound within one step
    sim.state.com_momentum[1] = 1e12;
    let poisoned = sim.state_hash();
    let err = sim.step(1).expect_err("a blow-up must be an error");
    assert!(err.contains("blew up") && err.contains("last good state"), "unclear error: {err}");
    assert_eq!(sim.state_hash(), poisoned, "the state before the failing step must be kept");
    assert_ne!(before, poisoned);
    // NaN targets are refused at the boundary, state unchanged
    let mut sim = Sim::new("luxo").unwrap();
    let h = sim.state_hash();
    assert!(sim.set_targets(&[f64::NAN, 0.0, 0.0]).is_err());
    assert!(sim.set_targets(&[0.0, 0.0]).is_err());
    assert!(sim.set_input(f64::INFINITY, 0.5).is_err());
    assert_eq!(sim.state_hash(), h);
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn unknown_character_names_the_choices() {
    let err = Sim::new("teapot").err().expect("teapot is not a character");
    assert!(err.contains("teapot") && err.contains("luxo") && err.contains("biped"), "{err}");
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn rollout_matches_stepping_the_main_simulation() {
    for name in ["luxo", "biped"] {
        let mut main = Sim::new(name).unwrap();
        main.step(60).unwrap();
        let snap = main.snapshot();
        let mut worker = Sim::new(name).unwrap();
        worker.restore(&snap).unwrap();
        let out = worker.rollout(0.3, 0.2, 0.35, 12).unwrap();
        let steps = out[0] as u32;
        main.set_input(0.3, 0.2).unwrap();
        main.step(steps).unwrap();
        assert_eq!(main.state_hash(), worker.state_hash(), "{name}: the prediction is not what happens");
        let links = main.model.links.len();
        let frames = out[2] as usize;
        assert_eq!(out.len(), 5 + 3 * links * (frames + 1));
        assert_eq!(&out[out.len() - 3 * links..], main.link_poses().as_slice());
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn custom_mappings_drive_the_character_and_guard_snapshots() {
    let mut sim = Sim::new("luxo").unwrap();
    let plain = sim.snapshot();
    let name = sim.add_mapping(r#"{"name": "nod", "nu": 2, "nv": 1, "posesDeg": [[[30, -70, -60], [30, -70, 60]]]}"#).unwrap();
    assert_eq!(name, "nod");
    assert!(sim.mappings().contains(&"nod".to_string()));
    sim.set_mapping("nod").unwrap();
    sim.set_input(1.0, 0.0).unwrap();
    assert!((sim.targets()[2] - 60f64.to_radians()).abs() < 1e-12);
    sim.step(180).unwrap();
    assert!((sim.joint_angles()[2] - 60f64.to_radians()).abs() < 0.05, "the neck follows the custom mapping");
    // a snapshot with the custom mapping restores only into a Sim that has it
    let with_custom = sim.snapshot();
    let mut other = Sim::new("luxo").unwrap();
    assert!(other.restore(&with_custom).is_err());
    other.add_mapping(r#"{"name": "nod", "nu": 2, "nv": 1, "posesDeg": [[[30, -70, -60], [30, -70, 60]]]}"#).unwrap();
    other.restore(&with_custom).unwrap();
    assert_eq!(other.state_hash(), sim.state_hash());
    assert!(other.restore(&plain).is_err(), "a snapshot from before the mapping belongs to another model");
    // bad mappings are refused with the model unchanged
    for bad in [r#"{"name": "x", "nu": 1, "nv": 1, "posesDeg": [[[1, 2]]]}"#, r#"{"name": "", "nu": 1, "nv": 1, "posesDeg": [[[1, 2, 3]]]}"#, "nonsense", r#"{"name": "y", "nu": 1, "nv": 1, "posesDeg": [[[1, 2, null]]]}"#] {
        assert!(sim.add_mapping(bad).is_err(), "{bad} was accepted");
    }
    assert_eq!(sim.mappings().len(), 2);
}
