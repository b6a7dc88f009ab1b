//! Fidelity at the product's step (dt = 1/180 s) against analytic answers and against the same
//! model integrated finely: second order for chains, energy kept by passive systems, PD that
//! follows the continuous law, landings that do not depend on the phase of the step. Each runs
//! natively (`cargo test`) and in wasm (`wasm-pack test --node`).

mod support;
use glam::DVec2;
use physics_wasm::sim::Sim;
use support::*;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

const DT: f64 = 1.0 / 180.0;

/// Two uniform rods, 1 kg and 0.5 m each, hanging from a fixed pivot, released from rest at
/// `deg` (the joints' relative angles, as the character JSON has them).
fn double_pendulum(dt: f64, deg: [f64; 2]) -> Sim {
    Sim::from_json(&format!(r#"{{
      "name": "double-pendulum", "dt": {dt}, "gravity": [0, -9.81],
      "root": {{ "link": "pivot", "position": [0, 2], "angleDeg": 0, "floating": false }},
      "links": [ {{ "name": "pivot", "mass": 1, "inertia": 0.01 }},
                 {{ "name": "upper", "mass": 1, "inertia": 0.020833333333333332 }},
                 {{ "name": "lower", "mass": 1, "inertia": 0.020833333333333332 }} ],
      "joints": [ {{ "name": "a", "parent": "pivot", "child": "upper", "parentAnchor": [0, 0], "childAnchor": [0, 0.25],
                    "minDeg": -100000, "maxDeg": 100000, "ks": 0, "kd": 0, "torqueLimit": 1 }},
                  {{ "name": "b", "parent": "upper", "child": "lower", "parentAnchor": [0, -0.25], "childAnchor": [0, 0.25],
                    "minDeg": -100000, "maxDeg": 100000, "ks": 0, "kd": 0, "torqueLimit": 1 }} ],
      "contacts": [], "ground": {{ "kn": 1000, "cn": 0, "kt": 1000, "ct": 0, "mu": 1 }},
      "jointLimits": {{ "ks": 0, "kd": 0 }},
      "initialDeg": [{}, {}],
      "mappings": [ {{ "name": "hold", "nu": 1, "nv": 1, "posesDeg": [[[0, 0]]] }} ]
    }}"#, deg[0], deg[1])).expect("double pendulum")
}

/// The compound double pendulum's equations in absolute angles φ from the downward vertical
/// (m = 1, L = 0.5, I = mL²/12), by RK4: [φ1, φ2, φ1', φ2'] → its derivative.
fn double_pendulum_rate(y: [f64; 4]) -> [f64; 4] {
    let (m, l, g) = (1.0, 0.5, 9.81);
    let (a, b, da, db) = (y[0], y[1], y[2], y[3]);
    let m11 = 4.0 / 3.0 * m * l * l;
    let m22 = m * l * l / 3.0;
    let m12 = 0.5 * m * l * l * (a - b).cos();
    let r1 = -0.5 * m * l * l * (a - b).sin() * db * db - 1.5 * m * g * l * a.sin();
    let r2 = 0.5 * m * l * l * (a - b).sin() * da * da - 0.5 * m * g * l * b.sin();
    let det = m11 * m22 - m12 * m12;
    [da, db, (m22 * r1 - m12 * r2) / det, (m11 * r2 - m12 * r1) / det]
}

fn rk4(y: [f64; 4], h: f64, f: fn([f64; 4]) -> [f64; 4]) -> [f64; 4] {
    let add = |y: [f64; 4], k: [f64; 4], s: f64| [y[0] + s * k[0], y[1] + s * k[1], y[2] + s * k[2], y[3] + s * k[3]];
    let k1 = f(y);
    let k2 = f(add(y, k1, h / 2.0));
    let k3 = f(add(y, k2, h / 2.0));
    let k4 = f(add(y, k3, h));
    let mut out = y;
    for i in 0..4 {
        out[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    out
}

/// the absolute angles of the two rods
fn rod_angles(sim: &mut Sim) -> [f64; 2] {
    let p = sim.link_poses();
    [p[5], p[8]]
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn double_pendulum_follows_its_equations_to_a_fifth_of_a_degree() {
    let mut sim = double_pendulum(DT, [60.0, 30.0]);
    let mut y = [60f64.to_radians(), 90f64.to_radians(), 0.0, 0.0];
    let fine = 64;
    let mut worst: f64 = 0.0;
    for _ in 0..steps_for(&sim, 2.0) {
        sim.step(1).unwrap();
        for _ in 0..fine {
            y = rk4(y, DT / f64::from(fine), double_pendulum_rate);
        }
        let got = rod_angles(&mut sim);
        worst = worst.max((got[0] - y[0]).abs()).max((got[1] - y[1]).abs());
    }
    let worst = worst.to_degrees();
    assert!(worst <= 0.2, "the rods' angles left the equations' by {worst:.3}° within 2 s (at most 0.2°)");
    // second order: the error shrinks by about four when the step halves
    let mut half = double_pendulum(DT / 2.0, [60.0, 30.0]);
    half.step(2 * steps_for(&sim, 0.5)).unwrap();
    let mut y = [60f64.to_radians(), 90f64.to_radians(), 0.0, 0.0];
    let mut full = double_pendulum(DT, [60.0, 30.0]);
    full.step(steps_for(&full, 0.5)).unwrap();
    for _ in 0..(90 * 64) {
        y = rk4(y, DT / 64.0, double_pendulum_rate);
    }
    let e_full = (rod_angles(&mut full)[1] - y[1]).abs();
    let e_half = (rod_angles(&mut half)[1] - y[1]).abs();
    assert!(e_half < e_full / 3.0, "halving dt took the error at 0.5 s from {e_full:e} to {e_half:e}: not second order");
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn double_pendulum_keeps_its_swing_energy_within_one_percent_for_ten_seconds() {
    let mut rest = double_pendulum(DT, [0.0, 0.0]);
    let mut sim = double_pendulum(DT, [60.0, 30.0]);
    let e0 = sim.energy().unwrap();
    let swing = e0 - rest.energy().unwrap();
    let mut worst: f64 = 0.0;
    for _ in 0..steps_for(&sim, 10.0) {
        sim.step(1).unwrap();
        worst = worst.max((sim.energy().unwrap() - e0).abs());
    }
    let relative = worst / swing;
    assert!(relative <= 0.01, "energy strayed by {:.3} % of the swing's energy in 10 s", relative * 100.0);
}

/// The biped without actuators or joint limits, in zero gravity: a passive chain.
fn passive_biped() -> Sim {
    let mut spec: serde_json::Value = serde_json::from_str(Sim::character_spec("biped").unwrap()).unwrap();
    for j in spec["joints"].as_array_mut().unwrap() {
        j["ks"] = 0.0.into();
        j["kd"] = 0.0.into();
        j["minDeg"] = (-100000.0).into();
        j["maxDeg"] = 100000.0.into();
    }
    spec["gravity"] = serde_json::json!([0.0, 0.0]);
    Sim::from_json(&spec.to_string()).unwrap()
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn a_passive_tumbling_biped_keeps_its_energy_within_two_percent_for_ten_seconds() {
    let mut sim = passive_biped();
    sim.place_com(0.0, 50.0).unwrap();
    sim.set_rates(DVec2::new(0.3, 0.2), &[2.0, 5.0, -4.0, 6.0, -3.0, 7.0, -5.0]).unwrap();
    let e0 = sim.energy().unwrap();
    let l0 = sim.angular_momentum().unwrap();
    let internal = e0 - 0.5 * sim.model.mass * sim.com_velocity().unwrap().length_squared();
    let mut worst: f64 = 0.0;
    for _ in 0..steps_for(&sim, 10.0) {
        sim.step(1).unwrap();
        worst = worst.max((sim.energy().unwrap() - e0).abs());
    }
    let relative = worst / internal;
    assert!(relative <= 0.02, "the tumbling biped's energy strayed by {:.3} % of its internal kinetic energy", relative * 100.0);
    let l = sim.angular_momentum().unwrap();
    assert!(((l - l0) / l0).abs() < 1e-9, "angular momentum about the COM went from {l0} to {l}");
    let joints = sim.joint_angles();
    assert!(joints.iter().any(|a| a.abs() > 3.0), "the chain should have tumbled: {joints:?}");
}

/// A shipped character at step `dt`, in zero gravity high above the ground, at rest in its
/// initial pose; joint `joint`'s target steps by `step` rad at t = 0. Returns that joint's angle
/// after every 1/180 s for 1.5 s.
fn pd_step_response(name: &str, dt: f64, joint: usize, step: f64, gain: f64) -> Vec<f64> {
    let mut spec: serde_json::Value = serde_json::from_str(Sim::character_spec(name).unwrap()).unwrap();
    spec["dt"] = dt.into();
    spec["gravity"] = serde_json::json!([0.0, 0.0]);
    let mut sim = Sim::from_json(&spec.to_string()).unwrap();
    sim.set_gain_scale(gain).unwrap();
    sim.place_com(0.0, 20.0).unwrap();
    let mut targets = sim.joint_angles();
    targets[joint] += step;
    sim.set_targets(&targets).unwrap();
    let per = (DT / dt).round() as u32;
    (0..270).map(|_| {
        sim.step(per).unwrap();
        sim.joint_angles()[joint]
    }).collect()
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn pd_step_responses_follow_the_continuous_law_within_two_percent_of_the_step() {
    // the continuous law: the same model at a step 32 times finer (the scheme is second order,
    // so that is within 0.1 % of the limit). The knee flexes: it stands at 0°, its stop (range
    // −150°..0°), so a +0.3 rad step would drive it into the joint limit and measure that.
    for (name, joint, what, step) in [("biped", 0, "hip", 0.3), ("biped", 1, "knee", -0.3), ("luxo", 2, "neck", 0.3)] {
        let got = pd_step_response(name, DT, joint, step, 1.0);
        let fine = pd_step_response(name, DT / 32.0, joint, step, 1.0);
        let worst = got.iter().zip(&fine).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / step.abs();
        assert!(worst <= 0.02, "{name} {what}: the step response strays {:.2} % of the step from the continuous law's", worst * 100.0);
        for gain in [0.1, 0.5, 2.0, 4.0] {
            let r = pd_step_response(name, DT, joint, step, gain);
            let start = r[0] - (r[0] - r[1]);
            let end = *r.last().unwrap();
            assert!(r.iter().all(|a| a.is_finite()) && (end - start).abs() < 2.0 * step.abs(), "{name} {what} at gain scale {gain}: unstable, ended at {end}");
        }
    }
}

/// The biped on the ground, squat mapping, the input jumping at t = 0 from standing to a
/// crouch, (u, v) = (0.5, 0.6), held: the COM over `seconds`, every 1/180 s, at step `dt`.
fn sudden_crouch(dt: f64, seconds: f64) -> Vec<DVec2> {
    let mut spec: serde_json::Value = serde_json::from_str(Sim::character_spec("biped").unwrap()).unwrap();
    spec["dt"] = dt.into();
    let mut sim = Sim::from_json(&spec.to_string()).unwrap();
    sim.set_mapping("squat").unwrap();
    sim.set_input(0.5, 0.6).unwrap();
    let per = (DT / dt).round() as u32;
    (0..(seconds / DT).round() as u32).map(|_| {
        sim.step(per).unwrap();
        assert!(!sim.failed(), "the biped fell in a sudden crouch at dt = {dt}");
        sim.com()
    }).collect()
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn a_sudden_crouch_at_the_torque_limits_follows_the_fine_step() {
    // The knees' and hips' drives saturate at their 100 N·m limits at once. Saturated drives act
    // at θ = 1 with the contacts that bear them (pd.rs); at θ = ½ the ground bore half the
    // torque a step late, and this crouch threw the biped up and back off its feet (COM up
    // 0.5 m/s in four steps) and it fell, where the same model at dt/16 crouches and stays up.
    let got = sudden_crouch(DT, 1.0);
    let fine = sudden_crouch(DT / 16.0, 1.0);
    let dy = got.iter().zip(&fine).map(|(a, b)| (a.y - b.y).abs()).fold(0.0, f64::max);
    // the horizontal drift is a balance's: it grows as the crouched body tips, so over half a second
    let dx = got[..90].iter().zip(&fine).map(|(a, b)| (a.x - b.x).abs()).fold(0.0, f64::max);
    // Not closer yet: at the product's step the feet slide back about 6 cm as the crouch starts
    // (20 mm of height, 34 mm of drift), where dt/16 keeps them within 5 mm (README, fidelity).
    assert!(dy < 0.025, "the COM's height strayed {:.1} mm from the fine step's in a sudden crouch", dy * 1e3);
    assert!(dx < 0.04, "the COM drifted {:.1} mm from the fine step's in half a second of a sudden crouch", dx * 1e3);
}

/// A character at rest in its standing pose dropped from `drop` m above where it stands, input
/// held: its COM every 1/180 s over `seconds`, at step `dt`.
fn landing(name: &str, dt: f64, drop: f64, seconds: f64) -> Vec<DVec2> {
    let mut spec: serde_json::Value = serde_json::from_str(Sim::character_spec(name).unwrap()).unwrap();
    spec["dt"] = dt.into();
    let mut sim = Sim::from_json(&spec.to_string()).unwrap();
    let c = sim.com();
    sim.place_com(c.x, c.y + drop).unwrap();
    let per = (DT / dt).round() as u32;
    (0..(seconds / DT).round() as u32).map(|_| {
        sim.step(per).unwrap();
        sim.com()
    }).collect()
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn an_articulated_landing_follows_the_fine_step() {
    // An impact's sub-steps take the mass matrix and ∂T/∂q at their start (step.rs), first order
    // in them; the same model at dt/16 strikes in whole steps (a sixteenth of a step falls less
    // than a sub-step's 1 mm) at second order. Measured at 0.3 m: Luxo 0.06 mm, the biped 2.8 mm,
    // the cat 4.3 mm of height, the same to 0.05 mm as when every sub-step took the midpoint; the
    // bounds are about twice that.
    for (name, bound) in [("luxo", 0.0005), ("biped", 0.006), ("cat", 0.009)] {
        let got = landing(name, DT, 0.3, 1.0);
        let fine = landing(name, DT / 16.0, 0.3, 1.0);
        let dy = got.iter().zip(&fine).map(|(a, b)| (a.y - b.y).abs()).fold(0.0, f64::max);
        let dx = got.iter().zip(&fine).map(|(a, b)| (a.x - b.x).abs()).fold(0.0, f64::max);
        println!("{name} dropped 0.3 m: COM within {:.2} mm (height), {:.2} mm (along) of dt/16's", dy * 1e3, dx * 1e3);
        assert!(dy < bound && dx < bound, "{name} dropped 0.3 m: its COM strayed {:.2} mm (height), {:.2} mm (along) from the fine step's", dy * 1e3, dx * 1e3);
    }
}

/// The support block dropped flat with its underside `height` above the ground, at rest:
/// (the deepest its contact points go, the restitution v_out / v_in of its first bounce).
fn block_drop(height: f64) -> (f64, f64) {
    let mut sim = block(1.0);
    sim.place_com(0.0, height + 0.02).unwrap();
    let v_in = (2.0 * 9.81 * height).sqrt();
    let (mut deepest, mut apex, mut touched) = (0.0f64, 0.0f64, false);
    for _ in 0..steps_for(&sim, 0.6) {
        sim.step(1).unwrap();
        let depth = 0.02 - sim.com().y;
        if depth > 0.0 {
            touched = true;
            deepest = deepest.max(depth);
        }
        if touched {
            apex = apex.max(-depth);
        }
    }
    // The speed it left the ground with, from the bounce's apex: free flight is exact (the COM
    // on the parabola) and the apex is flat, where the speed read at step ends misses the
    // moment of lift-off by up to g·dt, a quarter of it. The ground lets go where its force
    // kn·d − cn·ẏ reaches 0, at depth d = (cn/kn)·v: the apex is v²/2g above that, so
    // apex = v²/2g − (cn/kn)·v, solved for v.
    let (g, tau) = (9.81, 200.0 / 20000.0);
    let v_out = g * (tau + (tau * tau + 2.0 * apex / g).max(0.0).sqrt());
    assert!(touched, "the block dropped from {height} m never landed");
    (deepest, v_out / v_in)
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn a_block_dropped_from_thirty_centimetres_lands_the_same_at_every_phase_of_the_step() {
    // 12 heights around 0.3 m whose fall times differ by dt/12, so touch-down comes at 12 phases
    // of the step. Found only at a step's start, a point was up to |ẏ|·dt = 13.5 mm deep on its
    // first sight, and depth and bounce depended on the phase (5.0–14.2 mm, restitution 0–0.20);
    // impact sub-steps (step.rs, contact.rs: the approach, the turn and the rebound) make them
    // repeatable. The depth is read at step ends, which miss the deepest moment by up to a step.
    let t0 = (2.0 * 0.3 / 9.81f64).sqrt();
    let drops: Vec<(f64, f64)> = (0..12).map(|k| {
        let t = t0 + f64::from(k) * DT / 12.0;
        block_drop(0.5 * 9.81 * t * t)
    }).collect();
    let mean = |f: fn(&(f64, f64)) -> f64| drops.iter().map(f).sum::<f64>() / 12.0;
    let (depth, bounce) = (mean(|d| d.0), mean(|d| d.1));
    eprintln!("block drop: depth {:.2} mm, restitution {bounce:.3} (means over 12 phases); {drops:?}", depth * 1e3);
    for (k, &(d, e)) in drops.iter().enumerate() {
        assert!((d - depth).abs() <= 0.15 * depth, "phase {k}/12: {:.2} mm deep, the mean {:.2} mm", d * 1e3, depth * 1e3);
        assert!((e - bounce).abs() <= 0.15 * bounce, "phase {k}/12: restitution {e:.3}, the mean {bounce:.3}");
    }
}
