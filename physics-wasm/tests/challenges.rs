//! Challenges (challenges/*.json) and their judge: every embedded one parses and builds for its
//! character; a verdict comes from the Sim's readings alone, at the step it happens; bad data is
//! refused with a reason. Each test runs natively (`cargo test`) and in wasm (`wasm-pack test
//! --node`), so the two judge the same steps alike.

use physics_wasm::challenge::{challenge_ids, challenge_json, parse_spec, Judge, Reading, Verdict};
use physics_wasm::sim::Sim;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

fn judge(id: &str, sim: &mut Sim) -> Judge {
    let spec = parse_spec(challenge_json(id).unwrap()).unwrap();
    let mut j = Judge::new(spec, sim).unwrap();
    let (poses, com, _, _) = Reading::of(sim);
    j.begin(&poses, com).unwrap();
    j
}

/// Steps `sim` holding (u, v) until the judge gives a verdict or `max` steps pass.
fn run(j: &mut Judge, sim: &mut Sim, input: impl Fn(f64) -> (f64, f64), max: u64) -> Verdict {
    for _ in 0..max {
        let (u, v) = input(sim.time());
        sim.set_input(u, v).unwrap();
        sim.step(1).unwrap();
        let (poses, com, failed, good) = Reading::of(sim);
        let v = j.observe(&Reading { poses: &poses, com, failed, good }).unwrap();
        if v != Verdict::Running {
            return v;
        }
    }
    j.verdict()
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn every_challenge_parses_and_builds_for_its_character_in_its_mapping() {
    let ids = challenge_ids();
    assert_eq!(ids.len(), 11);
    for id in ids {
        let spec = parse_spec(challenge_json(&id).unwrap()).unwrap();
        assert_eq!(spec.id, id, "the file's name is its id");
        let mut sim = Sim::with_world(&spec.character, &spec.world).unwrap();
        sim.set_mapping(&spec.mapping).unwrap_or_else(|e| panic!("{id}: {e}"));
        Judge::new(spec, &sim).unwrap_or_else(|e| panic!("{id}: {e}"));
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn standing_still_runs_out_of_time_at_exactly_the_limit() {
    let mut sim = Sim::new("luxo").unwrap();
    let mut j = judge("luxo-hop-forward", &mut sim);
    let limit = (j.spec.seconds / sim.dt()).round() as u64;
    let input = sim.state.input;
    assert_eq!(run(&mut j, &mut sim, |_| (input[0], input[1]), limit + 10), Verdict::TimeUp(limit));
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn a_fall_ends_the_attempt_at_the_step_the_character_fails() {
    let mut sim = Sim::new("luxo").unwrap();
    let mut j = judge("luxo-hop-forward", &mut sim);
    let mut probe = Sim::new("luxo").unwrap();
    // leaning hard back, the lamp tips over: the judge and the Sim's own criterion agree on the step
    let mut fell_at = 0;
    for k in 1..2000 {
        probe.set_input(0.0, 1.0).unwrap();
        probe.step(1).unwrap();
        if probe.failed() {
            fell_at = k;
            break;
        }
    }
    assert!(fell_at > 0, "leaning back must topple Luxo");
    assert_eq!(run(&mut j, &mut sim, |_| (0.0, 1.0), 3000), Verdict::Fell(fell_at));
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn a_distance_is_reached_at_the_first_step_the_centre_of_mass_passes_it() {
    let mut sim = Sim::new("cat").unwrap();
    sim.set_mapping("bound").unwrap();
    let mut j = judge("cat-bound", &mut sim);
    let x0 = sim.com().x;
    let circle = |t: f64| {
        let a = -std::f64::consts::TAU * 1.2 * t;
        (0.5 + 0.42 * libm::cos(a), 0.5 + 0.42 * libm::sin(a))
    };
    let Verdict::Done(at) = run(&mut j, &mut sim, circle, 20_000) else { panic!("the cat bounds a metre: {}", j.status_json()) };
    assert_eq!(at, sim.state.step);
    assert!(sim.com().x - x0 >= 1.0);
    // a step earlier it had not: replay to there
    let mut again = Sim::new("cat").unwrap();
    again.set_mapping("bound").unwrap();
    for _ in 0..at - 1 {
        let (u, v) = circle(again.time());
        again.set_input(u, v).unwrap();
        again.step(1).unwrap();
    }
    assert!(again.com().x - x0 < 1.0);
}

/// Readings made up for the judge alone: the cat's standing poses with the centre of mass at `y`.
fn reading_at(poses: &[f64], y: f64) -> (Vec<f64>, [f64; 2]) {
    (poses.to_vec(), [0.0, y])
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn cycles_count_low_then_high_and_a_hold_must_not_break() {
    let mut sim = Sim::new("biped").unwrap();
    let mut j = judge("biped-five-squats", &mut sim);
    let poses = sim.link_poses();
    let feed = |j: &mut Judge, y: f64| {
        let (p, c) = reading_at(&poses, y);
        j.observe(&Reading { poses: &p, com: c, failed: false, good: true }).unwrap()
    };
    // high without a low first counts nothing; four squats are not five
    for _ in 0..3 {
        feed(&mut j, 0.74);
    }
    for _ in 0..4 {
        feed(&mut j, 0.45);
        feed(&mut j, 0.6);
        feed(&mut j, 0.74);
    }
    assert_eq!(j.verdict(), Verdict::Running);
    assert!(j.status_json().contains("\"done\":4.0"), "{}", j.status_json());
    feed(&mut j, 0.45);
    assert_eq!(feed(&mut j, 0.74), Verdict::Done(3 + 12 + 2));

    // one foot for 3 s: lifting for 2.9 s, putting it down, then 3 s is what counts
    let mut sim = Sim::new("biped").unwrap();
    sim.set_mapping("cossack").unwrap();
    let mut j = judge("biped-one-foot", &mut sim);
    let base = sim.link_poses();
    let foot_r = 3 * sim.model.links.iter().position(|l| l.name == "footR").unwrap();
    let mut lifted = base.clone();
    lifted[foot_r + 1] += 0.05;
    let steps = (3.0 / sim.dt()).round() as u64;
    let feed = |j: &mut Judge, p: &[f64]| j.observe(&Reading { poses: p, com: [0.0, 0.7], failed: false, good: false }).unwrap();
    for _ in 0..steps - 10 {
        feed(&mut j, &lifted);
    }
    feed(&mut j, &base);
    for _ in 0..steps - 1 {
        assert_eq!(feed(&mut j, &lifted), Verdict::Running);
    }
    assert_eq!(feed(&mut j, &lifted), Verdict::Done(steps - 10 + 1 + steps));
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn bad_challenges_are_refused_with_the_reason() {
    let ok = challenge_json("cat-bound").unwrap();
    assert!(parse_spec(&ok.replace("\"finish\"", "\"finnish\"")).unwrap_err().contains("unknown field `finnish`"));
    assert!(parse_spec(&ok.replace("\"seconds\": 12", "\"seconds\": 0")).unwrap_err().contains("seconds must be in (0, 120]"));
    assert!(challenge_json("moonwalk").unwrap_err().contains("unknown challenge \"moonwalk\""));
    let cossack = challenge_json("biped-cossack").unwrap().replace("heelR", "heelX");
    let sim = Sim::new("biped").unwrap();
    let e = Judge::new(parse_spec(&cossack).unwrap(), &sim).unwrap_err();
    assert!(e.contains("no contact point \"heelX\"") && e.contains("heelL"), "{e}");
    let luxo = Sim::new("luxo").unwrap();
    assert!(Judge::new(parse_spec(ok).unwrap(), &luxo).unwrap_err().contains("is for cat, not luxo"));
    // a reading the judge cannot use is an error, not a verdict
    let mut sim = Sim::new("cat").unwrap();
    let mut j = judge("cat-bound", &mut sim);
    assert!(j.observe(&Reading { poses: &[f64::NAN; 60], com: [0.0, 0.0], failed: false, good: false }).is_err());
    assert_eq!(j.verdict(), Verdict::Running);
}
