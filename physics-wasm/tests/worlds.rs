//! Worlds: contact against each kind of piece (a box's top and side, a ramp, a step's edge at hop
//! speed, a gap's pit), the world JSON's checks, and the world's identity in the snapshot.
//! Each runs natively (`cargo test`) and in wasm (`wasm-pack test --node`).

mod support;
use glam::DVec2;
use physics_wasm::sim::Sim;
use physics_wasm::world;
use support::*;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

const KN: f64 = 20000.0;

/// A 4 cm square puck of 1 kg with a contact point at each corner, in `world` (JSON).
fn puck(world: &str, mu: f64) -> Sim {
    Sim::from_json_with_world(&format!(r#"{{
      "name": "puck", "dt": 0.005555555555555556, "gravity": [0, -9.81],
      "root": {{ "link": "puck", "position": [0, 0.02], "angleDeg": 0, "floating": true }},
      "links": [ {{ "name": "puck", "mass": 1, "inertia": 0.0003 }} ],
      "joints": [],
      "contacts": [ {{ "name": "bl", "link": "puck", "point": [-0.02, -0.02] }}, {{ "name": "br", "link": "puck", "point": [0.02, -0.02] }},
                    {{ "name": "tr", "link": "puck", "point": [0.02, 0.02] }}, {{ "name": "tl", "link": "puck", "point": [-0.02, 0.02] }} ],
      "ground": {{ "kn": {KN}, "cn": 200, "kt": 20000, "ct": 200, "mu": {mu} }},
      "jointLimits": {{ "ks": 0, "kd": 0 }},
      "initialDeg": [],
      "mappings": [ {{ "name": "none", "nu": 1, "nv": 1, "posesDeg": [[[]]] }} ]
    }}"#), world).expect("puck model")
}

/// every contact point's world position
fn corners(sim: &mut Sim) -> Vec<DVec2> {
    let p = sim.link_poses();
    let (c, a) = (DVec2::new(p[0], p[1]), p[2]);
    let rot = DVec2::new(a.cos(), a.sin());
    sim.model.contacts.iter().map(|cp| c + rot.rotate(cp.point)).collect()
}

/// the normal of the face contact point c touches, if it touches one
fn touched_normal(sim: &Sim, c: usize) -> Option<DVec2> {
    let flag = sim.state.contact_active[c];
    (flag != 0.0).then(|| sim.model.world.faces[flag as usize - 1].n)
}

const BOX: &str = r#"{ "id": "test-box", "pieces": [ { "kind": "box", "from": [0.5, 0], "to": [1.0, 0.1] } ] }"#;

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn a_block_rests_on_a_box_top_at_the_springs_depth() {
    let mut sim = puck(BOX, 1.0);
    sim.place_com(0.75, 0.1 + 0.02 + 0.005).unwrap();
    sim.step(steps_for(&sim, 2.0)).unwrap();
    let c = corners(&mut sim);
    // two corners bear the weight W: each sinks W / (2 kn)
    let expected = 9.81 / (2.0 * KN);
    for k in 0..2 {
        let depth = 0.1 - c[k].y;
        assert!((depth - expected).abs() < 0.03 * expected, "corner {k}: {depth:e} m into the box top, W/(n·kn) = {expected:e}");
        assert_eq!(touched_normal(&sim, k), Some(DVec2::Y), "corner {k} touches the box top");
    }
    let before = sim.com();
    sim.step(steps_for(&sim, 1.0)).unwrap();
    let crept = (sim.com() - before).length();
    assert!(crept < 1e-6, "at rest on the box, it moved {crept:e} m in a second");
}

/// A puck on a ramp of slope tan α whose μ is `mu` (the puck's own ground μ is 1): its position
/// along the slope at 0.5, 1.25 and 2 s after it settles.
fn on_ramp(mu: f64, tan_alpha: f64) -> [f64; 3] {
    let world = format!(r#"{{ "id": "test-ramp", "pieces": [ {{ "kind": "ramp", "from": [0.5, 0], "to": [4.5, {}], "mu": {mu} }} ] }}"#, 4.0 * tan_alpha);
    let mut sim = puck(&world, 1.0);
    let a = tan_alpha.atan();
    let normal = DVec2::new(-a.sin(), a.cos());
    let on = DVec2::new(3.5, 3.0 * tan_alpha);
    sim.state.q[0] = a;
    let com = on + (0.02 + 0.0003) * normal;
    sim.place_com(com.x, com.y).unwrap();
    let along = |sim: &mut Sim| sim.com().dot(DVec2::new(a.cos(), a.sin()));
    sim.step(steps_for(&sim, 0.5)).unwrap();
    let x0 = along(&mut sim);
    sim.step(steps_for(&sim, 0.75)).unwrap();
    let x1 = along(&mut sim);
    sim.step(steps_for(&sim, 0.75)).unwrap();
    [x0, x1, along(&mut sim)]
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn friction_on_a_ramp_sticks_below_its_own_mu_and_slides_above_with_coulombs_acceleration() {
    for mu in [0.3, 0.5] {
        let [x0, _, x2] = on_ramp(mu, mu - 0.02);
        assert!((x2 - x0).abs() < 1e-5, "ramp μ {mu}, tan α = μ − 0.02: sticks, moved {:e} m", x2 - x0);
        let tan_alpha: f64 = mu + 0.05;
        let [x0, x1, x2] = on_ramp(mu, tan_alpha);
        let a = tan_alpha.atan();
        // down the slope is −along; Coulomb: g (sin α − μ cos α)
        let coulomb = 9.81 * (a.sin() - mu * a.cos());
        let accel = -(x2 - 2.0 * x1 + x0) / (0.75 * 0.75);
        assert!((accel - coulomb).abs() < 0.03 * coulomb, "ramp μ {mu}, tan α = {tan_alpha}: slides at {accel:.4} m/s², Coulomb says {coulomb:.4}");
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn a_point_at_hop_speed_meets_a_5_cm_step_edge_and_does_not_tunnel() {
    let step = r#"{ "id": "test-step", "pieces": [ { "kind": "box", "from": [0.5, 0], "to": [1.5, 0.05] } ] }"#;
    // level at 3 m/s with the upper corners 2, 5 and 8 mm under the edge, and down at 45° at the corner
    for (height, v) in [(0.028, DVec2::new(3.0, 0.0)), (0.025, DVec2::new(3.0, 0.0)), (0.022, DVec2::new(3.0, 0.0)), (0.06, DVec2::new(2.2, -2.2))] {
        let mut sim = puck(step, 1.0);
        sim.set_gravity(0.0, 0.0).unwrap();
        let start = DVec2::new(0.5 - 0.021 - 0.006 * v.x / 3.0, height);
        sim.place_com(start.x, start.y).unwrap();
        sim.set_rates(v, &[0.0]).unwrap();
        let mut deepest: f64 = 0.0;
        let mut sides = 0;
        for _ in 0..steps_for(&sim, 0.3) {
            sim.step(1).unwrap();
            for (k, p) in corners(&mut sim).into_iter().enumerate() {
                if p.x > 0.5 && p.y < 0.05 && p.y > 0.0 {
                    deepest = deepest.max(p.x - 0.5);
                }
                if touched_normal(&sim, k) == Some(-DVec2::X) {
                    sides += 1;
                }
            }
        }
        let after = sim.com_velocity().unwrap();
        if v.y == 0.0 {
            // the side face stops it: never more than a few mm in, and it comes back
            assert!(sides > 0, "at {height} m the puck never touched the step's side");
            assert!(deepest < 0.008, "at {height} m the puck went {deepest} m into the step's side");
            assert!(after.x < 0.0 && after.y.abs() < 0.5, "at {height} m the side pushed it back horizontally: {after}");
            // (weightless, it drifts on up and spins: the side's friction gripped the corner)
            assert!(sim.com().x < 0.5 - 0.02, "at {height} m the puck ended at x = {}, not back off the step", sim.com().x);
        } else {
            // down onto the corner: it stays outside the box, pushed back up or back
            assert!(deepest < 0.008, "onto the corner the puck went {deepest} m into the step");
            assert!(after.y > 0.0 || after.x < 0.0, "onto the corner it bounced off, moving at {after}");
        }
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn a_side_face_pushes_horizontally_and_holds_by_friction() {
    let mut sim = puck(BOX, 1.0);
    // gravity sideways towards the box's left face, a little down: the wall bears it and its
    // friction (μ 1 against 9.81 N) holds the 2 N downward pull
    sim.set_gravity(9.81, -2.0).unwrap();
    sim.place_com(0.5 - 0.021, 0.06).unwrap();
    sim.step(steps_for(&sim, 1.0)).unwrap();
    let y0 = sim.com().y;
    sim.step(steps_for(&sim, 1.0)).unwrap();
    let c = corners(&mut sim);
    for k in [1, 2] {
        assert_eq!(touched_normal(&sim, k), Some(-DVec2::X), "corner {k} touches the side face");
    }
    // the two corners share the sideways weight (the wall's friction tilts the share between them)
    let depth = 0.5 * (c[1].x + c[2].x) - 0.5;
    let expected = 9.81 / (2.0 * KN);
    assert!((depth - expected).abs() < 0.03 * expected, "the corners are {depth:e} m into the side on average, W/(2 kn) = {expected:e}");
    assert!((sim.com().y - y0).abs() < 1e-5, "friction on the side holds it: it slid {:e} m", sim.com().y - y0);
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn a_gap_drops_into_its_pit_and_a_step_flight_is_climbable_ground() {
    let gap = r#"{ "id": "test-gap", "ground": { "gaps": [ { "from": 0.5, "to": 0.8, "depth": 0.2 } ] } }"#;
    let mut sim = puck(gap, 1.0);
    sim.place_com(0.65, 0.05).unwrap();
    sim.step(steps_for(&sim, 1.5)).unwrap();
    let low = corners(&mut sim).iter().map(|p| p.y).fold(f64::INFINITY, f64::min);
    assert!((low + 0.2).abs() < 0.001, "the puck rests on the pit floor 0.2 m down, its lowest corner at {low}");
    // every embedded world builds, and a Luxo dropped on the middle step rests on its top
    for id in world::world_ids() {
        world::embedded(&id).unwrap_or_else(|e| panic!("{id}: {e}"));
    }
    let mut luxo = Sim::with_world("luxo", "steps").unwrap();
    luxo.step(steps_for(&luxo, 2.0)).unwrap();
    let at = luxo.com();
    luxo.place_com(at.x + 0.85, at.y + 0.12 + 0.002).unwrap();
    luxo.step(steps_for(&luxo, 2.0)).unwrap();
    assert!(!luxo.failed() && luxo.good(), "Luxo stands on the second step");
    assert!((luxo.com().y - at.y - 0.12).abs() < 0.003, "on the step's top, 12 cm up: COM {} (was {} on the ground)", luxo.com().y, at.y);
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn the_flat_world_is_the_ground_of_before_bit_for_bit() {
    for c in every_character().into_iter().filter(|c| c.shipped()) {
        let mut plain = c.sim();
        let mut flat = Sim::with_world(&c.name, "flat").unwrap();
        for sim in [&mut plain, &mut flat] {
            sim.set_input(0.2, 0.1).unwrap();
            sim.step(200).unwrap();
            sim.set_input(0.9, 1.0).unwrap();
            sim.step(200).unwrap();
        }
        assert_eq!(plain.state_hash(), flat.state_hash(), "{}: the flat world changes nothing", c.name);
        assert_eq!(plain.snapshot(), flat.snapshot());
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn a_snapshot_restores_only_into_its_own_world() {
    let mut steps = Sim::with_world("luxo", "steps").unwrap();
    steps.step(90).unwrap();
    let bytes = steps.snapshot();
    let mut flat = Sim::new("luxo").unwrap();
    let err = flat.restore(&bytes).unwrap_err();
    assert!(err.contains("world 'steps'") && err.contains("not in world 'flat'"), "{err}");
    let err = Sim::with_world("luxo", "box").unwrap().restore(&bytes).unwrap_err();
    assert!(err.contains("world 'steps'") && err.contains("not in world 'box'"), "{err}");
    let err = steps.restore(&flat.snapshot()).unwrap_err();
    assert!(err.contains("in world 'flat', not in world 'steps'"), "{err}");
    // in its own world it continues bit for bit
    let mut again = Sim::with_world("luxo", "steps").unwrap();
    again.restore(&bytes).unwrap();
    steps.set_input(0.6, 0.0).unwrap();
    again.set_input(0.6, 0.0).unwrap();
    steps.step(300).unwrap();
    again.step(300).unwrap();
    assert_eq!(steps.state_hash(), again.state_hash());
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn a_malformed_world_is_refused_with_the_reason() {
    let cases = [
        (r#"{ "id": "w", "pieces": [], "gravity": 1 }"#, "unknown field `gravity`"),
        (r#"{ "id": "W!" }"#, "must be 1 to 40 of a-z"),
        (r#"{ "id": "w", "pieces": [ { "kind": "cone", "from": [1, 0], "to": [2, 1] } ] }"#, "kind \"cone\" is not one of box, ramp, steps"),
        (r#"{ "id": "w", "pieces": [ { "kind": "box", "from": [1, 0], "to": [2, 1], "rise": 0.1 } ] }"#, "pieces[0]: a box does not take 'rise'"),
        (r#"{ "id": "w", "pieces": [ { "kind": "box", "from": [1, 0] } ] }"#, "a box needs 'to'"),
        (r#"{ "id": "w", "pieces": [ { "kind": "box", "from": [2, 0], "to": [1, 1] } ] }"#, "a box needs from < to"),
        (r#"{ "id": "w", "pieces": [ { "kind": "box", "from": [1, 0], "to": [2, 1], "mu": -1 } ] }"#, "pieces[0].mu is -1, not in [0, 10]"),
        (r#"{ "id": "w", "pieces": [ { "kind": "ramp", "from": [1, 0], "to": [2, 1e9] } ] }"#, "pieces[0].to[1] is 1000000000, not a finite number"),
        (r#"{ "id": "w", "pieces": [ { "kind": "steps", "at": 0.1, "rise": 0.05, "run": 0.3, "count": 3 } ] }"#, "within 0.25 m of the start"),
        (r#"{ "id": "w", "pieces": [ { "kind": "steps", "at": 1, "rise": 0.05, "run": 0.3, "count": 30 } ] }"#, "count 1 to 8"),
        (r#"{ "id": "w", "ground": { "gaps": [ { "from": 1, "to": 2 }, { "from": 1.5, "to": 3 } ] } }"#, "ground.gaps overlap"),
        (r#"{ "id": "w", "ground": { "gaps": [ { "from": 1, "to": 2, "depth": 0 } ] } }"#, "depth in (0, 10]"),
        ("[1, 2]", "world JSON:"),
    ];
    for (json, why) in cases {
        let err = world::parse(json).err().unwrap_or_else(|| panic!("accepted {json}"));
        assert!(err.contains(why), "{json}: said {err:?}, not {why:?}");
    }
    let err = Sim::with_world("luxo", "moon").err().unwrap();
    assert!(err.contains("unknown world 'moon'") && err.contains("steps"), "{err}");
}
