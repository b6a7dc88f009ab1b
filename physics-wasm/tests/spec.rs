//! The character schema (src/spec.rs) and the limits `Sim::limits()` reports, each checked
//! against what the physics enforces. Each runs natively and in wasm.

mod support;
use physics_wasm::sim::Sim;
use serde_json::{json, Value};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

fn luxo() -> Value {
    serde_json::from_str(Sim::character_spec("luxo").unwrap()).unwrap()
}

fn build(v: &Value) -> Result<Sim, String> {
    Sim::from_json(&v.to_string())
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn display_is_any_object_and_the_physics_ignores_it() {
    let mut plain = Sim::new("luxo").unwrap();
    let mut v = luxo();
    v["display"] = json!({ "style": "lamp", "shapes": {}, "somethingLater": [1, { "x": 2 }] });
    let mut styled = build(&v).unwrap();
    let mut without = {
        v.as_object_mut().unwrap().remove("display");
        build(&v).unwrap()
    };
    v["display"] = Value::Null;
    let mut null = build(&v).unwrap();
    // the identity, and so every snapshot and hash, does not see the drawing
    let h = plain.state_hash();
    for sim in [&mut styled, &mut without, &mut null] {
        assert_eq!(sim.state_hash(), h);
    }
    for bad in [json!({ "style": 3 }), json!("lamp"), json!([1])] {
        v["display"] = bad.clone();
        let err = build(&v).err().unwrap_or_else(|| panic!("display {bad} was accepted"));
        assert!(err.contains("display"), "display {bad}: unclear error {err}");
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn unknown_fields_are_refused_outside_display_and_control() {
    let mut v = luxo();
    v["colour"] = json!("red");
    let err = build(&v).err().expect("an unknown top-level field was accepted");
    assert!(err.starts_with("character JSON: unknown field `colour`"), "{err}");
    let mut v = luxo();
    v["joints"][0]["stiffness"] = json!(3);
    assert!(build(&v).err().expect("an unknown joint field was accepted").contains("unknown field `stiffness`"));
    let mut v = luxo();
    v["control"] = json!({ "objectives": [], "anythingElse": true });
    build(&v).expect("control belongs to the front end");
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn a_character_from_json_gets_the_same_errors_as_an_embedded_one() {
    assert!(Sim::from_json("not json").err().unwrap().starts_with("character JSON: "));
    let mut v = luxo();
    v["dt"] = json!(1.0);
    assert_eq!(build(&v).err().unwrap(), "character 'luxo': dt 1 s is too large");
    let mut v = luxo();
    v["mappings"][0]["posesDeg"][0][0] = json!([1, 2]);
    assert!(build(&v).err().unwrap().starts_with("character 'luxo': mapping 'hop': each pose needs 3 angles"));
}

/// A chain of `links` links on a fixed root, each with one contact point.
fn chain(links: usize, contacts: usize) -> Value {
    let ls: Vec<Value> = (0..links).map(|i| json!({ "name": format!("l{i}"), "mass": 1, "inertia": 0.01 })).collect();
    let js: Vec<Value> = (1..links).map(|i| json!({ "name": format!("j{i}"), "parent": format!("l{}", i - 1), "child": format!("l{i}"),
        "parentAnchor": [0, -0.1], "childAnchor": [0, 0.1], "minDeg": -90, "maxDeg": 90, "ks": 10, "kd": 1, "torqueLimit": 10 })).collect();
    let cs: Vec<Value> = (0..contacts).map(|i| json!({ "name": format!("c{i}"), "link": "l0", "point": [0, 0] })).collect();
    json!({
        "name": "chain", "dt": 0.005555555555555556, "gravity": [0, -9.81],
        "root": { "link": "l0", "position": [0, 5], "angleDeg": 0, "floating": false },
        "links": ls, "joints": js, "contacts": cs,
        "ground": { "kn": 1000, "cn": 10, "kt": 1000, "ct": 10, "mu": 1 },
        "jointLimits": { "ks": 0, "kd": 0 },
        "initialDeg": vec![0; links - 1],
        "mappings": [{ "name": "hold", "nu": 1, "nv": 1, "posesDeg": [[vec![0; links - 1]]] }]
    })
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn the_limits_are_the_ones_the_physics_enforces() {
    let l = Sim::limits();
    // links and contacts
    build(&chain(l.max_links, l.max_contacts)).expect("a character at the limits");
    assert!(build(&chain(l.max_links + 1, 1)).err().unwrap().contains(&format!("needs 1..={} links", l.max_links)));
    assert!(build(&chain(2, l.max_contacts + 1)).err().unwrap().contains(&format!("at most {} contact points", l.max_contacts)));
    // mappings: the character's own and custom ones together
    let mut sim = Sim::new("luxo").unwrap();
    let pose = |name: &str, nu: usize| json!({ "name": name, "nu": nu, "nv": 1, "posesDeg": [vec![[0, 0, 0]; nu]] }).to_string();
    while sim.mappings().len() < l.max_mappings {
        let n = sim.mappings().len();
        sim.add_mapping(&pose(&format!("m{n}"), 1)).unwrap();
    }
    let err = sim.add_mapping(&pose("one more", 1)).expect_err("a mapping past the limit");
    assert!(err.contains(&format!("{} mappings already", l.max_mappings)), "{err}");
    sim.add_mapping(&pose("m1", 2)).expect("replacing one is not adding one");
    // a custom mapping's name counts UTF-8 bytes
    let mut sim = Sim::new("luxo").unwrap();
    let two_bytes = "é".repeat(l.mapping_name_bytes / 2);
    assert_eq!(sim.add_mapping(&pose(&two_bytes, 1)).unwrap(), two_bytes);
    assert!(sim.add_mapping(&pose(&format!("{two_bytes}x"), 1)).is_err());
    assert!(sim.add_mapping(&pose("", 1)).is_err());
    // the grid
    sim.add_mapping(&pose("wide", l.mapping_grid_max)).unwrap();
    assert!(sim.add_mapping(&pose("wider", l.mapping_grid_max + 1)).is_err());
    // the gain scale
    sim.set_gain_scale(l.gain_scale_min).unwrap();
    sim.set_gain_scale(l.gain_scale_max).unwrap();
    assert!(sim.set_gain_scale(l.gain_scale_min * 0.999).is_err());
    assert!(sim.set_gain_scale(l.gain_scale_max * 1.001).is_err());
    // the rollout: its header and its longest hold
    let out = sim.rollout(0.5, 0.5, 0.1, 3).unwrap();
    let (frames, links) = (out[2] as usize, out[3] as usize);
    assert_eq!(out.len(), l.rollout_header + 3 * links * (frames + 1));
    assert!(sim.rollout(0.5, 0.5, l.rollout_max_seconds * 1.0001, 0).is_err());
    let mut sim = Sim::new("luxo").unwrap();
    sim.rollout(0.5, 0.5, l.rollout_max_seconds, 0).unwrap();
    // every snapshot fits what restore accepts, even at the limits
    let mut biggest = build(&chain(l.max_links, l.max_contacts)).unwrap();
    assert!(biggest.snapshot().len() <= l.snapshot_max_bytes);
}
