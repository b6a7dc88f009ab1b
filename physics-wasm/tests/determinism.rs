//! Snapshot/restore and determinism, after Box2D's test_snapshot / test_determinism and MuJoCo's
//! GetSetStateStepEqual. Each runs natively and in wasm.

mod support;
use physics_wasm::sim::Sim;
use support::{every_character, Character};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

const GOLDEN: &str = include_str!("golden.json");

/// The script a new character's golden row starts from, when it has none yet.
const NEW_ROW_STEPS: &str = "[[0.5, 0.5, 120], [0.5, 0.0, 60], [0.6, 1.0, 40], [0.5, 0.5, 200], [0.2, 0.1, 90], [0.9, 0.9, 120], [0.5, 0.5, 240]]";

/// Plays a scripted sequence (golden.json's form: `steps` of [u, v, n], `mirrorAt` the segments
/// before which the mirror flips); returns the final state hash.
fn play_script(mut sim: Sim, script: &serde_json::Value) -> String {
    let mirror_at: Vec<u64> = script["mirrorAt"].as_array().map(|a| a.iter().map(|x| x.as_u64().unwrap()).collect()).unwrap_or_default();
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

/// golden.json's table for a character: shipped ones under "scripts" (tests/determinism.test.ts
/// plays those through JS too), test-only ones under "testOnly"
fn table(c: &Character) -> &'static str {
    if c.shipped() { "scripts" } else { "testOnly" }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn golden_hash_per_character_after_its_scripted_sequence() {
    let doc: serde_json::Value = serde_json::from_str(GOLDEN).unwrap();
    let mut wrong = Vec::new();
    let all = every_character();
    for c in &all {
        let Some(script) = doc[table(c)].get(&c.name) else {
            let steps: serde_json::Value = serde_json::from_str(NEW_ROW_STEPS).unwrap();
            let actual = play_script(c.sim(), &serde_json::json!({ "steps": steps, "mirrorAt": [] }));
            println!("golden {}: no row; under \"{}\" add \"{}\": {{ \"steps\": {NEW_ROW_STEPS}, \"mirrorAt\": [], \"hash\": \"{actual}\" }}", c.name, table(c), c.name);
            wrong.push(format!("{}: no golden row in tests/golden.json \"{}\"", c.name, table(c)));
            continue;
        };
        let expected = script["hash"].as_str().unwrap();
        let actual = play_script(c.sim(), script);
        // printed before asserting, so a deliberate physics change can update golden.json
        println!("golden {}: {actual}", c.name);
        if actual != expected {
            wrong.push(format!("{}: expected {expected}, got {actual}", c.name));
        }
    }
    for t in ["scripts", "testOnly"] {
        for name in doc[t].as_object().map(|o| o.keys().collect::<Vec<_>>()).unwrap_or_default() {
            if !all.iter().any(|c| &c.name == name && table(c) == t) {
                wrong.push(format!("golden.json \"{t}\" has a row for '{name}', which is not a character there"));
            }
        }
    }
    assert!(wrong.is_empty(), "golden hashes changed (update physics-wasm/tests/golden.json if intended): {wrong:?}");
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn get_step_set_step_is_equal() {
    for c in every_character() {
        let mut sim = c.sim();
        sim.set_input(0.3, 0.2).unwrap();
        sim.step(50).unwrap();
        let saved = sim.snapshot();
        sim.set_input(0.8, 0.9).unwrap();
        sim.step(300).unwrap();
        let first = sim.state_hash();
        sim.restore(&saved).unwrap();
        sim.set_input(0.8, 0.9).unwrap();
        sim.step(300).unwrap();
        assert_eq!(first, sim.state_hash(), "{}: stepping from a restored snapshot diverged", c.name);
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn restored_and_original_stay_in_lockstep_for_1000_steps() {
    for c in every_character() {
        let mut a = c.sim();
        a.set_input(0.2, 0.0).unwrap();
        a.step(100).unwrap();
        let mut b = c.sim();
        b.restore(&a.snapshot()).unwrap();
        for i in 0..1000u32 {
            // a moving input, so contacts make and break and anchors slide
            let u = 0.5 + 0.45 * (f64::from(i) * 0.013).sin();
            let v = 0.5 + 0.45 * (f64::from(i) * 0.021).cos();
            a.set_input(u, v).unwrap();
            b.set_input(u, v).unwrap();
            a.step(1).unwrap();
            b.step(1).unwrap();
            assert_eq!(a.state_hash(), b.state_hash(), "{}: diverged at step {i}", c.name);
        }
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn every_mutated_snapshot_is_rejected_and_the_state_kept() {
    let all = every_character();
    for (ci, c) in all.iter().enumerate() {
        let name = &c.name;
        let mut sim = c.sim();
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
        // version 1 stored half-step momenta; the midpoint integrator stores the step's start's
        let other = physics_wasm::snapshot::VERSION - 1;
        other_version[4..6].copy_from_slice(&other.to_le_bytes());
        check(&other_version, "an older version", &mut sim);
        let other = &all[(ci + 1) % all.len()];
        check(&other.sim().snapshot(), &format!("{}'s snapshot", other.name), &mut sim);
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
fn a_snapshot_carries_every_state_field() {
    // every field set to a value of its own, within what restore accepts: a field missing from
    // snapshot::FIELDS would come back as the blank's
    for c in every_character() {
        let mut sim = c.sim();
        let (nc, dof, nct) = (sim.model.coords(), sim.dof(), sim.model.contacts.len());
        let last_mapping = (sim.mappings().len() - 1) as u32;
        let s = &mut sim.state;
        let mut x = 0.0;
        let mut next = || {
            x += 0.125;
            x
        };
        s.step = 12345;
        s.gravity = [next(), -next()];
        s.com = [next(), next()];
        s.com_momentum = [next(), next()];
        s.com_lag = [next(), -next()];
        s.q[..nc].iter_mut().chain(s.lag[..nc].iter_mut()).for_each(|v| *v = -next());
        s.q[..nc].iter_mut().chain(s.p[..nc].iter_mut()).chain(s.targets[..dof].iter_mut()).for_each(|v| *v = next());
        for k in 0..nct {
            s.contact_active[k] = (k % 2) as f64;
            s.anchors[k] = if k % 2 == 1 { next() } else { 0.0 };
        }
        s.input = [0.25, 0.75];
        s.mapping = last_mapping;
        s.mirror = true;
        s.gain_scale = 2.5;
        let bytes = sim.snapshot();
        let mut other = c.sim();
        other.restore(&bytes).unwrap();
        assert_eq!(other.state, sim.state, "{}: a field did not survive the snapshot", c.name);
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn a_blow_up_is_reported_and_the_last_good_state_kept() {
    for c in every_character() {
        let mut sim = c.sim();
        sim.step(10).unwrap();
        let before = sim.state_hash();
        // an absurd state: a momentum that throws the body past any bound within one step
        if sim.model.floating {
            sim.state.com_momentum[1] = 1e12;
        } else {
            sim.state.p[0] = 1e12;
        }
        let poisoned = sim.state_hash();
        let err = sim.step(1).expect_err("a blow-up must be an error");
        assert!(err.contains("blew up") && err.contains("last good state"), "{}: unclear error: {err}", c.name);
        assert_eq!(sim.state_hash(), poisoned, "{}: the state before the failing step must be kept", c.name);
        assert_ne!(before, poisoned);
        // NaN targets are refused at the boundary, state unchanged
        let mut sim = c.sim();
        let h = sim.state_hash();
        let dof = sim.dof();
        let mut nan = vec![0.0; dof];
        nan[0] = f64::NAN;
        assert!(sim.set_targets(&nan).is_err());
        assert!(sim.set_targets(&vec![0.0; dof - 1]).is_err());
        assert!(sim.set_targets(&vec![0.0; dof + 1]).is_err());
        assert!(sim.set_input(f64::INFINITY, 0.5).is_err());
        assert_eq!(sim.state_hash(), h);
    }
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
    for c in every_character() {
        let name = &c.name;
        let mut main = c.sim();
        main.step(60).unwrap();
        let snap = main.snapshot();
        let mut worker = c.sim();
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

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn custom_mappings_keep_their_pinned_hashes() {
    // Mappings moved out of the Model into the Sim's MappingTable; these values were measured
    // before the move, so they pin that a custom mapping's identity, and with it the snapshot
    // bytes, is what it was (the golden scripts pin it for the characters' own mappings).
    // Re-pinned when the integrator became the implicit midpoint (issue 15): every trajectory moved;
    // again when its corrector became a re-solve at the same midpoint; and again when an impact
    // step's sub-steps became first order in the smooth forces and the velocity solve Cholesky.
    let mut sim = Sim::new("luxo").unwrap();
    sim.step(30).unwrap();
    sim.add_mapping(r#"{"name": "nod", "nu": 2, "nv": 1, "posesDeg": [[[30, -70, -60], [30, -70, 60]]], "mirror": [["hinge", "neck"]]}"#).unwrap();
    sim.set_mapping("nod").unwrap();
    sim.set_input(1.0, 0.0).unwrap();
    sim.step(180).unwrap();
    let added = physics_wasm::hash::hex(sim.state_hash());
    println!("golden custom mapping added: {added}");
    assert_eq!(added, "82b0f9f6814e15da");
    // replacing the active mapping re-evaluates the input under the new grid
    sim.add_mapping(r#"{"name": "nod", "nu": 1, "nv": 2, "posesDeg": [[[10, -50, -20]], [[20, -60, 30]]]}"#).unwrap();
    sim.set_input(0.3, 0.7).unwrap();
    sim.step(60).unwrap();
    let replaced = physics_wasm::hash::hex(sim.state_hash());
    println!("golden custom mapping replaced: {replaced}");
    assert_eq!(replaced, "f571d9e8e252f9bc");
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn every_character_refuses_a_snapshot_taken_with_other_mappings() {
    for c in every_character() {
        let mut sim = c.sim();
        let plain = sim.snapshot();
        let model_before = format!("{:?}", sim.model);
        let hold = format!(r#"{{"name": "hold", "nu": 1, "nv": 1, "posesDeg": [[{:?}]]}}"#, vec![0.0; sim.dof()]);
        sim.add_mapping(&hold).unwrap();
        assert_eq!(format!("{:?}", sim.model), model_before, "{}: adding a mapping changed the model", c.name);
        let with_custom = sim.snapshot();
        let mut other = c.sim();
        assert!(other.restore(&with_custom).is_err(), "{}: a snapshot with a custom mapping restored without it", c.name);
        other.add_mapping(&hold).unwrap();
        other.restore(&with_custom).unwrap();
        assert_eq!(other.state_hash(), sim.state_hash());
        assert!(other.restore(&plain).is_err(), "{}: a snapshot from before the mapping restored after it", c.name);
        // the same name with other poses is another table
        let mut third = c.sim();
        third.add_mapping(&hold.replace("0.0", "1.0")).unwrap();
        assert!(third.restore(&with_custom).is_err(), "{}: a snapshot restored under a different mapping of the same name", c.name);
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn test_only_characters_do_not_ship() {
    for (name, json) in support::TEST_CHARACTERS {
        assert!(!Sim::characters().iter().any(|n| n == name), "{name} is embedded in the shipped build");
        assert!(Sim::new(name).is_err(), "{name} can be built by name");
        assert_eq!(Sim::from_json(json).unwrap().model.name, *name, "tests/characters/{name}.json names another character");
    }
    assert!(!support::TEST_CHARACTERS.is_empty(), "tests/characters/ holds no character");
}
