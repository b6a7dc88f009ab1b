//! The wasm boundary itself (src/lib.rs), where JS values are made: only under
//! `wasm-pack test --node`, since js-sys needs a JS host.
#![cfg(target_arch = "wasm32")]

mod support;
use physics_wasm::sim;
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::wasm_bindgen_test;

fn number(o: &JsValue, key: &str) -> f64 {
    js_sys::Reflect::get(o, &JsValue::from_str(key)).unwrap().as_f64().unwrap_or_else(|| panic!("limits().{key} is not a number"))
}

#[wasm_bindgen_test]
fn limits_is_a_plain_object_of_the_physics_numbers() {
    let o: JsValue = physics_wasm::Sim::limits().unwrap().into();
    assert!(o.is_object());
    let l = sim::LIMITS;
    let expected = [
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
    for (key, value) in expected {
        assert_eq!(number(&o, key), value, "limits().{key}");
    }
    let keys = js_sys::Object::keys(o.unchecked_ref::<js_sys::Object>());
    assert_eq!(keys.length() as usize, expected.len(), "limits() has keys beyond the documented ones");
    // the numbers the front end copied until now
    assert_eq!((l.max_mappings, l.mapping_name_bytes, l.rollout_header), (9, 40, 5));
    assert_eq!((l.gain_scale_min, l.gain_scale_max), (0.1, 4.0));
}

#[wasm_bindgen_test]
fn from_json_builds_a_character_given_at_run_time() {
    for (name, json) in support::TEST_CHARACTERS {
        let mut s = physics_wasm::Sim::from_json(json).unwrap();
        assert_eq!(s.character(), *name);
        s.step(10).unwrap();
        let mut native = sim::Sim::from_json(json).unwrap();
        native.step(10).unwrap();
        assert_eq!(s.state_hash(), physics_wasm::hash::hex(native.state_hash()));
    }
    let err: JsValue = physics_wasm::Sim::from_json("{}").err().expect("an empty object is no character").into();
    let message = js_sys::Reflect::get(&err, &JsValue::from_str("message")).unwrap().as_string().unwrap();
    assert!(message.starts_with("character JSON: missing field"), "{message}");
}
