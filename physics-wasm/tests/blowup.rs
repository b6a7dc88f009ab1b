//! Blow-ups: a hunt for them under wild inputs, and what happens when one does occur.
//! Each runs natively and in wasm.

mod support;
use physics_wasm::sim::Sim;
use support::{every_character, xorshift};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

/// The character with its torque limits raised out of reach and/or its joint limits off: the
/// bounded forces that a wild input saturates, taken away.
fn without_limits(json: &str, torque: bool, joints: bool) -> Sim {
    let mut v: serde_json::Value = serde_json::from_str(json).unwrap();
    if torque {
        for j in v["joints"].as_array_mut().unwrap() {
            j["torqueLimit"] = serde_json::json!(1000.0);
        }
    }
    if joints {
        v["jointLimits"] = serde_json::json!({ "ks": 0, "kd": 0 });
    }
    Sim::from_json(&v.to_string()).unwrap()
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn wild_inputs_at_high_gains_find_no_blow_up_even_without_limits() {
    // random jumps of the input at the top of the gain range, as the hunt ran them; it found
    // none since the active set took the torque limits into the solve, and none without them
    let mut rnd = xorshift(12345);
    for c in every_character() {
        for (torque, joints) in [(true, false), (false, true), (true, true)] {
            for gs in [2.0, 4.0] {
                for trial in 0..2 {
                    let mut sim = without_limits(c.json(), torque, joints);
                    sim.set_gain_scale(gs).unwrap();
                    let (mut u, mut v) = (0.5, 0.5);
                    for i in 0..3000 {
                        if i % 30 == 0 {
                            (u, v) = (rnd(), rnd());
                        }
                        sim.set_input(u, v).unwrap();
                        if let Err(e) = sim.step(1) {
                            panic!("{} (torque limits off: {torque}, joint limits off: {joints}) at gain scale {gs}, trial {trial}: {e}", c.name);
                        }
                    }
                }
            }
        }
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn a_blow_up_is_detected_at_its_step_and_the_last_good_state_kept() {
    // Gravity 10⁵ g, pointing up so that the body leaves the ground and only gravity acts: the
    // linear momentum grows by dt·M·g a step until it passes snapshot::BOUND (10⁶), in some tens
    // of steps for these masses. That step must fail with an error that names it, and leave the
    // state exactly as the step before left it. (Gravity itself stays within BOUND, where a
    // snapshot can carry it.)
    for c in every_character() {
        let mut sim = c.sim();
        sim.step(60).unwrap();
        sim.set_gravity(0.0, 9.81e5).unwrap();
        let mut last_good;
        let mut steps = 0;
        let err = loop {
            last_good = sim.snapshot();
            if let Err(e) = sim.step(1) {
                break e;
            }
            steps += 1;
            assert!(steps < 10_000, "{}: no blow-up in {steps} steps", c.name);
        };
        let failing = sim.state.step + 1;
        assert!(err.contains(&format!("blew up in step {failing} ")), "{}: the error does not name step {failing}: {err}", c.name);
        assert!(err.contains("the last good state is kept"), "{}: {err}", c.name);
        assert_eq!(sim.snapshot(), last_good, "{}: the failing step changed the state", c.name);
        // the kept state is a state like any other: it restores, and it steps on once sane
        let mut other = c.sim();
        other.restore(&last_good).unwrap();
        assert_eq!(other.state_hash(), sim.state_hash());
        sim.set_gravity(0.0, -9.81).unwrap();
        sim.state.com_momentum = [0.0; 2];
        sim.state.p = [0.0; physics_wasm::model::MAX_COORDS];
        sim.step(1).unwrap_or_else(|e| panic!("{}: after the blow-up, with sane gravity and momenta: {e}", c.name));
    }
}
