//! The cat (issue 7): a third character made of data only, `characters/cat.json`. It stands still
//! at its neutral input, and bounds forward under a scripted input: the mouse circling clockwise.
//! Each test runs natively (`cargo test`) and in wasm (`wasm-pack test --node`).

mod support;
use physics_wasm::sim::Sim;
use support::*;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

/// The scripted bound: the input circles the centre of the input square clockwise (right, down,
/// left, up), 3 times a second: the largest circle the square holds.
const CIRCLE_HZ: f64 = 3.0;
const CIRCLE_RADIUS: f64 = 0.5;

fn circle(t: f64, clockwise: bool) -> (f64, f64) {
    let phase = std::f64::consts::TAU * CIRCLE_HZ * t;
    let turn = if clockwise { -1.0 } else { 1.0 };
    (0.5 + CIRCLE_RADIUS * libm::cos(phase), 0.5 + turn * CIRCLE_RADIUS * libm::sin(phase))
}

/// the torso's length from the character's data: the cat's body length
fn body_length() -> f64 {
    let spec: serde_json::Value = serde_json::from_str(Sim::character_spec("cat").unwrap()).unwrap();
    spec["links"][0]["length"].as_f64().unwrap()
}

/// which of the four paws (FL, FR, HL, HR) touch the ground
fn paws_down(sim: &Sim) -> [bool; 4] {
    let names = ["pawFL", "pawFR", "pawHL", "pawHR"];
    names.map(|n| {
        let c = sim.model.contacts.iter().position(|c| c.name == n).unwrap();
        sim.state.contact_active[c] != 0.0
    })
}

/// What a scripted run did.
struct Run {
    /// COM travel along x, m
    travel: f64,
    /// seconds until the COM had travelled one body length forward (or back), if it did
    body_length_at: Option<f64>,
    failed: bool,
    /// largest torso tilt, rad
    max_tilt: f64,
    /// share of steps with all four paws in the air, with only the fore paws down, with only the hind paws down
    flight: f64,
    fore_only: f64,
    hind_only: f64,
}

/// Settles for 0.5 s at the neutral input, then circles for `seconds`.
fn run_circle(seconds: f64, clockwise: bool) -> Run {
    let mut sim = Sim::new("cat").unwrap();
    sim.step(steps_for(&sim, 0.5)).unwrap();
    let x0 = sim.com().x;
    let length = body_length();
    let n = steps_for(&sim, seconds);
    let mut run = Run { travel: 0.0, body_length_at: None, failed: false, max_tilt: 0.0, flight: 0.0, fore_only: 0.0, hind_only: 0.0 };
    for k in 0..n {
        let (u, v) = circle(f64::from(k) * sim.dt(), clockwise);
        sim.set_input(u, v).unwrap();
        sim.step(1).unwrap();
        run.travel = sim.com().x - x0;
        if run.body_length_at.is_none() && run.travel.abs() >= length {
            run.body_length_at = Some(f64::from(k + 1) * sim.dt());
        }
        run.max_tilt = run.max_tilt.max(sim.link_poses()[2].abs());
        let [fl, fr, hl, hr] = paws_down(&sim);
        let (fore, hind) = (fl || fr, hl || hr);
        let share = 1.0 / f64::from(n);
        match (fore, hind) {
            (false, false) => run.flight += share,
            (true, false) => run.fore_only += share,
            (false, true) => run.hind_only += share,
            (true, true) => {}
        }
        if sim.failed() {
            run.failed = true;
            break;
        }
    }
    run
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn the_cat_is_listed_with_a_torso_and_four_two_segment_legs() {
    assert!(Sim::characters().iter().any(|n| n == "cat"), "characters: {:?}", Sim::characters());
    let sim = Sim::new("cat").unwrap();
    assert_eq!(sim.model.links.len(), 9);
    assert_eq!(sim.dof(), 8);
    assert_eq!(sim.model.links[0].name, "torso");
    // every leg is two links hanging off the torso: upper from the torso, lower from the upper
    for leg in ["FL", "FR", "HL", "HR"] {
        let upper = sim.model.link_index(&format!("upper{leg}")).unwrap();
        let lower = sim.model.link_index(&format!("lower{leg}")).unwrap();
        assert_eq!(sim.model.links[upper].parent, Some(0));
        assert_eq!(sim.model.links[lower].parent, Some(upper));
    }
    assert!((3.5..4.5).contains(&sim.model.mass), "a house cat weighs about 4 kg, this one {} kg", sim.model.mass);
    assert!((0.3..0.5).contains(&body_length()));
    assert_eq!(sim.mappings(), ["bound", "trot"]);
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn the_cat_stands_still_for_ten_seconds_at_its_neutral_input() {
    let mut sim = Sim::new("cat").unwrap();
    assert_eq!(sim.state.input, sim.model.neutral_input);
    sim.step(steps_for(&sim, 1.0)).unwrap();
    let settled = grounded_x(&mut sim);
    let com = sim.com();
    assert_eq!(paws_down(&sim), [true; 4], "the cat should stand on all four paws");
    assert_eq!(settled.len(), 4, "only the four paws should touch the ground");
    let mut failed = false;
    let mut deepest: f64 = 0.0;
    for _ in 0..steps_for(&sim, 9.0) {
        sim.step(1).unwrap();
        failed |= sim.failed();
        deepest = deepest.max(penetration(&mut sim));
    }
    assert!(!failed, "the cat fell while standing");
    assert!(sim.good(), "standing level on four paws over its support is the cat's highlight");
    assert!(deepest <= 0.002, "penetration {deepest:.5} m exceeds 2 mm");
    let later = grounded_x(&mut sim);
    assert_eq!(later.len(), settled.len(), "paws lifted or landed while standing");
    let creep = settled.iter().zip(&later).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(creep < 1e-4, "a paw crept {creep:e} m along the ground between 1 s and 10 s");
    let tilt = sim.link_poses()[2].to_degrees();
    assert!(tilt.abs() < 2.0, "the back should be level, it is tilted {tilt:.2}°");
    let drift = (sim.com() - com).length();
    assert!(drift < 1e-4, "the COM drifted {drift:e} m between 1 s and 10 s");
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn a_clockwise_circle_bounds_the_cat_forward_a_body_length() {
    let length = body_length();
    let run = run_circle(3.0, true);
    assert!(!run.failed, "the cat fell while bounding, after {:.3} m", run.travel);
    let at = run.body_length_at.expect("the cat should cover a body length in 3 s");
    assert!(run.travel >= length, "travelled {:.3} m, less than a body length ({length} m)", run.travel);
    assert!(at <= 1.5, "a body length took {at:.2} s");
    assert!(run.max_tilt < 20f64.to_radians(), "the back tilted {:.1}°", run.max_tilt.to_degrees());
    // a bound, not a shuffle: the fore and hind pairs take turns, with moments of flight between
    assert!(run.flight > 0.1, "all paws in the air for only {:.1} % of the time", run.flight * 100.0);
    assert!(run.fore_only > 0.05 && run.hind_only > 0.05, "fore-only {:.2}, hind-only {:.2}", run.fore_only, run.hind_only);
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn an_anticlockwise_circle_bounds_the_cat_back() {
    let run = run_circle(3.0, false);
    assert!(!run.failed, "the cat fell while bounding back, after {:.3} m", run.travel);
    assert!(run.travel <= -body_length(), "travelled {:.3} m, not a body length back", run.travel);
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn the_cat_stops_and_stands_again_after_bounding() {
    let mut sim = Sim::new("cat").unwrap();
    sim.step(steps_for(&sim, 0.5)).unwrap();
    for k in 0..steps_for(&sim, 2.0) {
        let (u, v) = circle(f64::from(k) * sim.dt(), true);
        sim.set_input(u, v).unwrap();
        sim.step(1).unwrap();
        assert!(!sim.failed());
    }
    let [u, v] = sim.model.neutral_input;
    sim.set_input(u, v).unwrap();
    for _ in 0..steps_for(&sim, 2.0) {
        sim.step(1).unwrap();
        assert!(!sim.failed(), "the cat fell while coming to a stop");
    }
    assert!(sim.good(), "after stopping, the cat should stand level on four paws");
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn a_clockwise_circle_in_the_trot_mapping_trots_the_cat_forward() {
    let mut sim = Sim::new("cat").unwrap();
    sim.set_mapping("trot").unwrap();
    sim.step(steps_for(&sim, 0.5)).unwrap();
    let x0 = sim.com().x;
    let mut max_tilt: f64 = 0.0;
    for k in 0..steps_for(&sim, 3.0) {
        // a slower, larger circle: 2 Hz around the whole input square
        let phase = std::f64::consts::TAU * 2.0 * f64::from(k) * sim.dt();
        sim.set_input(0.5 + 0.5 * libm::cos(phase), 0.5 - 0.5 * libm::sin(phase)).unwrap();
        sim.step(1).unwrap();
        assert!(!sim.failed(), "the cat fell while trotting");
        max_tilt = max_tilt.max(sim.link_poses()[2].abs());
    }
    let travel = sim.com().x - x0;
    assert!(travel >= body_length(), "trotted {travel:.3} m in 3 s, less than a body length");
    // a trot always has a fore and a hind paw down: the back stays level
    assert!(max_tilt < 5f64.to_radians(), "the back tilted {:.1}°", max_tilt.to_degrees());
}

/// the contact points' world positions, by name
fn contact_points(sim: &mut Sim) -> Vec<(String, f64, f64)> {
    let poses = sim.link_poses();
    sim.model.contacts.iter().map(|cp| {
        let (x, y, a) = (poses[3 * cp.link], poses[3 * cp.link + 1], poses[3 * cp.link + 2]);
        (cp.name.clone(), x + a.cos() * cp.point.x - a.sin() * cp.point.y, y + a.sin() * cp.point.x + a.cos() * cp.point.y)
    }).collect()
}

/// Tilts the cat's torso to `tilt` and sets it so that the lowest of the contact points `among`
/// is `depth` into the ground (the others may be anywhere); returns that point's name.
fn lowered_at(sim: &mut Sim, tilt: f64, among: &[&str], depth: f64) -> String {
    sim.state.q[0] = tilt;
    let (name, _, y) = contact_points(sim).into_iter().filter(|p| among.contains(&p.0.as_str())).min_by(|a, b| a.2.total_cmp(&b.2)).unwrap();
    let c = sim.com();
    sim.set_com(c.x, c.y - y - depth);
    name
}

const HEAD: [&str; 3] = ["chin", "nose", "crown"];
const BACK: [&str; 3] = ["withers", "back", "rump"];

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn the_head_or_the_back_on_the_ground_is_a_failure() {
    let sim = Sim::new("cat").unwrap();
    for cp in &sim.model.contacts {
        let fails = HEAD.contains(&cp.name.as_str()) || BACK.contains(&cp.name.as_str());
        assert_eq!(cp.fails, fails, "contact {} should {}fail", cp.name, if fails { "" } else { "not " });
    }
    // nose-down within the tilt limit: fine until the head touches the ground
    let nose_down = -45f64.to_radians();
    let mut sim = Sim::new("cat").unwrap();
    lowered_at(&mut sim, nose_down, &HEAD, -0.001);
    assert!(!sim.failed(), "45° nose-down with the head clear of the ground is not a failure");
    let low = lowered_at(&mut sim, nose_down, &HEAD, 0.001);
    assert!(sim.failed(), "the {low} on the ground should fail");
    // rolled onto its back: the back's points touch, and the tilt is past the limit
    let mut sim = Sim::new("cat").unwrap();
    let low = lowered_at(&mut sim, std::f64::consts::PI, &["pawFL", "pawFR", "pawHL", "pawHR", "chest", "belly", "chin", "nose", "crown", "withers", "back", "rump"], 0.001);
    assert!(BACK.contains(&low.as_str()) || HEAD.contains(&low.as_str()), "on its back, the lowest point is the {low}");
    assert!(sim.failed(), "lying on its back should fail");
}
