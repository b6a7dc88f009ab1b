//! Physics truths. Each runs natively (`cargo test`) and in wasm (`wasm-pack test --node`).

mod support;
use glam::DVec2;
use physics_wasm::sim::Sim;
use support::*;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn free_flight_conserves_angular_momentum_and_follows_the_parabola() {
    // Luxo thrown high and spinning, its joints moving under PD: only gravity acts from outside
    let mut sim = Sim::new("luxo").unwrap();
    sim.set_com(0.0, 30.0);
    sim.set_input(0.9, 0.1).unwrap();
    sim.set_rates(DVec2::new(1.5, 8.0), &[6.0, -3.0, 4.0, -5.0]).unwrap();
    let l0 = sim.angular_momentum().unwrap();
    let c0 = sim.com();
    let v0 = sim.com_velocity().unwrap();
    let g = DVec2::new(0.0, -9.81);
    let mut worst_l: f64 = 0.0;
    let mut worst_c: f64 = 0.0;
    for k in 1..=steps_for(&sim, 2.0) {
        sim.step(1).unwrap();
        let t = f64::from(k) * sim.dt();
        let exact = c0 + v0 * t + 0.5 * g * t * t;
        worst_c = worst_c.max((sim.com() - exact).length());
        worst_l = worst_l.max(((sim.angular_momentum().unwrap() - l0) / l0).abs());
    }
    let joints = sim.joint_angles();
    assert!(joints.iter().any(|a| a.abs() > 0.1), "the joints should have moved: {joints:?}");
    assert!(worst_l < 1e-9, "angular momentum about the COM drifted by {worst_l:e} (relative)");
    assert!(worst_c < 1e-9, "COM left the parabola by {worst_c:e} m");
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn passive_pendulum_keeps_its_energy() {
    let mut sim = pendulum(0.0, 0.0, -9.81);
    sim.set_targets(&[0.0]).unwrap();
    sim.state.q[0] = 70f64.to_radians();
    let rest = {
        let mut r = pendulum(0.0, 0.0, -9.81);
        r.energy().unwrap()
    };
    let e0 = sim.energy().unwrap();
    let swing = e0 - rest;
    let mut worst: f64 = 0.0;
    for _ in 0..steps_for(&sim, 10.0) {
        sim.step(1).unwrap();
        worst = worst.max((sim.energy().unwrap() - e0).abs());
    }
    let relative = worst / swing;
    assert!(relative < 1e-3, "energy drifted by {:.4} % of the swing's energy", relative * 100.0);
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn characters_rest_on_the_ground_without_sinking_or_creeping() {
    for c in every_character() {
        let name = &c.name;
        let mut sim = c.sim();
        sim.step(steps_for(&sim, 1.0)).unwrap();
        let feet = grounded_x(&mut sim);
        assert!(feet.len() >= 2, "{name} should stand on at least two contact points, has {}", feet.len());
        let mut deepest: f64 = 0.0;
        for _ in 0..steps_for(&sim, 9.0) {
            sim.step(1).unwrap();
            deepest = deepest.max(penetration(&mut sim));
        }
        assert!(deepest <= 0.002, "{name}: penetration {deepest:.5} m exceeds 2 mm");
        let later = grounded_x(&mut sim);
        assert_eq!(later.len(), feet.len(), "{name}: contact points lifted or landed while resting");
        let creep = feet.iter().zip(&later).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(creep < 2e-5, "{name}: a contact point crept {creep:e} m along the ground between 1 s and 10 s");
    }
}

/// Rests the block, then tilts gravity by α. Returns the displacement between 0.5 s and 2 s after
/// the tilt (after the springs have taken the new load) and the speed at 2 s.
fn tilted_block(mu: f64, tan_alpha: f64) -> (f64, f64) {
    let mut sim = block(mu);
    sim.step(steps_for(&sim, 1.0)).unwrap();
    let a = tan_alpha.atan();
    sim.set_gravity(9.81 * a.sin(), -9.81 * a.cos()).unwrap();
    sim.step(steps_for(&sim, 0.5)).unwrap();
    let x0 = sim.com().x;
    sim.step(steps_for(&sim, 1.4)).unwrap();
    let x1 = sim.com().x;
    sim.step(steps_for(&sim, 0.1)).unwrap();
    let x2 = sim.com().x;
    (x2 - x0, (x2 - x1) / 0.1)
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn friction_sticks_inside_the_cone_and_slides_outside() {
    for mu in [0.3, 0.8] {
        let (moved, speed) = tilted_block(mu, mu - 0.01);
        assert!(moved.abs() < 1e-5 && speed.abs() < 1e-4, "μ={mu}, tan α = μ − 0.01: should stick, moved {moved:e} m, at {speed:e} m/s");
        let tan_alpha: f64 = mu + 0.01;
        let (moved, speed) = tilted_block(mu, tan_alpha);
        // sliding: a = g (sin α − μ cos α) once the springs have let go
        let a = tan_alpha.atan();
        let accel = 9.81 * (a.sin() - mu * a.cos());
        let expected = accel * 1.5 * 1.5 / 2.0;
        assert!(moved > expected, "μ={mu}, tan α = μ + 0.01: should slide at least {expected:.4} m in 1.5 s, moved {moved:.5} m");
        assert!(speed > accel * 1.4, "μ={mu}: sliding at {speed:.4} m/s, Coulomb's acceleration {accel:.4} m/s² gives more than {:.4}", accel * 1.4);
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn pd_joint_settles_with_the_damping_its_gains_predict() {
    // I θ̈ = ks (θd − θ) − kd θ̇: ζ = kd / (2 √(ks I)), overshoot exp(−π ζ / √(1 − ζ²))
    let (ks, kd) = (4.0, 0.6);
    let mut sim = pendulum(ks, kd, 0.0);
    let target = 0.5;
    sim.set_targets(&[target]).unwrap();
    let mut peak: f64 = 0.0;
    for _ in 0..steps_for(&sim, 30.0) {
        sim.step(1).unwrap();
        peak = peak.max(sim.joint_angles()[0]);
    }
    let zeta = kd / (2.0 * (ks * PENDULUM_I).sqrt());
    let predicted = (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp();
    let measured = (peak - target) / target;
    assert!((measured - predicted).abs() < 0.05 * predicted, "overshoot {measured:.4}, gains predict {predicted:.4} (ζ = {zeta:.3})");
    let settled = (sim.joint_angles()[0] - target).abs();
    assert!(settled < 1e-6, "still {settled:e} rad from target after 30 s");
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn characters_stand_ten_seconds_in_their_neutral_pose() {
    for c in every_character() {
        let name = &c.name;
        let mut sim = c.sim();
        for _ in 0..steps_for(&sim, 10.0) {
            sim.step(1).unwrap();
            assert!(!sim.failed(), "{name} failed at t = {:.3} s", sim.time());
        }
    }
}

/// Holds each (u, v, seconds) in turn; returns (highest base lift, net base rotation, failed, good).
fn perform_luxo(script: &[(f64, f64, f64)]) -> (f64, f64, bool, bool) {
    let mut sim = Sim::new("luxo").unwrap();
    sim.step(steps_for(&sim, 0.5)).unwrap();
    let rest = sim.link_poses()[1];
    let (mut lift, mut turned, mut last) = (0.0f64, 0.0, sim.link_poses()[2]);
    for &(u, v, t) in script {
        sim.set_input(u, v).unwrap();
        for _ in 0..steps_for(&sim, t) {
            sim.step(1).unwrap();
            let p = sim.link_poses();
            lift = lift.max(p[1] - rest);
            turned += libm::remainder(p[2] - last, std::f64::consts::TAU);
            last = p[2];
            if sim.failed() {
                return (lift, turned, true, false);
            }
        }
    }
    (lift, turned, false, sim.good())
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn luxo_hops_and_backflips_with_the_right_timing() {
    // a crouch, then a quick extension: off the ground and back on its base
    let (lift, turned, failed, good) = perform_luxo(&[(0.5, 0.0, 0.6), (0.5, 1.0, 0.15), (0.5, 0.0, 0.5), (0.5, 0.5, 1.0)]);
    assert!(lift > 0.05 && !failed && good && turned.abs() < 0.3, "hop: lift {lift:.3} m, turned {turned:.2} rad, failed {failed}, good {good}");
    // crouch leaning forward, extend leaning back for 0.2 s, tuck (retimed for the midpoint PD, which
    // no longer over-damps the drives, so the lamp jumps higher): one turn backwards, landed on the base
    let (lift, turned, failed, good) = perform_luxo(&[(1.0, 0.0, 0.6), (0.0, 1.0, 0.2), (0.5, 0.0, 0.9), (0.5, 0.5, 0.8)]);
    assert!(!failed && good, "backflip: failed {failed}, landed on its base {good}");
    assert!((turned - std::f64::consts::TAU).abs() < 0.5, "backflip turned {:.0}°, not one turn", turned.to_degrees());
    assert!(lift > 0.2, "backflip rose only {lift:.3} m");
    // the timing matters: extending for too long in the same pattern does not land
    let (_, turned_late, failed_late, good_late) = perform_luxo(&[(1.0, 0.0, 0.6), (0.0, 1.0, 0.3), (0.75, 0.0, 0.7), (0.5, 0.5, 0.8)]);
    assert!(failed_late || !good_late || (turned_late - std::f64::consts::TAU).abs() > 0.5, "a late tuck should not land the same flip");
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn high_gains_and_wild_inputs_never_blow_up() {
    // random jumps of the input at the top of the gain range, where saturated light links
    // (a foot in the air) once chattered at the step rate and blew up
    let mut rnd = xorshift(0x9e37_79b9_7f4a_7c15);
    for c in every_character() {
        let name = &c.name;
        for gs in [2.0, 3.0, 4.0] {
            for _ in 0..6 {
                let mut sim = c.sim();
                sim.set_gain_scale(gs).unwrap();
                let (mut u, mut v) = (0.5, 0.5);
                for i in 0..3000 {
                    if i % 30 == 0 {
                        u = rnd();
                        v = rnd();
                    }
                    sim.set_input(u, v).unwrap();
                    if let Err(e) = sim.step(1) {
                        panic!("{name} at gain scale {gs}: {e}");
                    }
                }
            }
        }
    }
}

/// The biped with ground damping `ct` (its JSON holds the value the character uses).
fn biped_with_ground_ct(ct: f64) -> Sim {
    let spec = Sim::character_spec("biped").unwrap();
    let at = spec.find("\"ct\": ").expect("biped ground ct");
    let end = at + spec[at..].find(',').unwrap();
    Sim::from_json(&format!("{}\"ct\": {ct}{}", &spec[..at], &spec[end..])).unwrap()
}

/// Energy held by the penalty springs, which `Sim::energy` leaves out: per contact point, its
/// ground spring and stick-anchor spring (0 off the ground); last, the joint limits' springs.
fn spring_energy(sim: &mut Sim) -> Vec<f64> {
    let poses = sim.link_poses();
    let (g, m) = (&sim.model.ground, &sim.model);
    let mut e = Vec::new();
    for (c, cp) in m.contacts.iter().enumerate() {
        let (x, y, a) = (poses[3 * cp.link], poses[3 * cp.link + 1], poses[3 * cp.link + 2]);
        let px = x + a.cos() * cp.point.x - a.sin() * cp.point.y;
        let py = y + a.sin() * cp.point.x + a.cos() * cp.point.y;
        let touching = py < 0.0 && sim.state.contact_active[c] != 0.0;
        e.push(if touching { 0.5 * g.kn * py * py + 0.5 * g.kt * (px - sim.state.anchors[c]).powi(2) } else { 0.0 });
    }
    let limits: f64 = m.joints.iter().zip(sim.joint_angles()).map(|(j, angle)| 0.5 * m.limit_ks * (j.min - angle).max(angle - j.max).max(0.0).powi(2)).sum();
    e.push(limits);
    e
}

/// Holds each input for its step; returns the largest rise, in one step, of the mechanical energy
/// plus the springs' beyond what the drives can have done (each at most its torque limit through
/// the angle its joint turned; their dampers only take energy out), with the step it came in.
/// A point that lands in the step is counted from the next: found at some depth with no force
/// during the step, its spring holds energy the body never paid, and its damper takes most of it.
fn worst_unexplained_rise(sim: &mut Sim, inputs: &mut dyn FnMut(u32) -> (f64, f64), steps: u32) -> (f64, u32) {
    let limits: Vec<f64> = sim.model.joints.iter().map(|j| j.torque_limit).collect();
    let (mut e, mut springs, mut q) = (sim.energy().unwrap(), spring_energy(sim), sim.joint_angles());
    let mut worst = (f64::NEG_INFINITY, 0);
    for i in 0..steps {
        let (u, v) = inputs(i);
        sim.set_input(u, v).unwrap();
        sim.step(1).unwrap();
        let (e1, springs1, q1) = (sim.energy().unwrap(), spring_energy(sim), sim.joint_angles());
        let last = springs.len() - 1;
        let released: f64 = (0..=last).filter(|&c| c == last || springs[c] > 0.0).map(|c| springs[c] - springs1[c]).sum();
        let drives: f64 = limits.iter().zip(q.iter().zip(&q1)).map(|(l, (a, b))| l * (b - a).abs()).sum();
        let rise = e1 - e - released - drives;
        if rise > worst.0 {
            worst = (rise, i);
        }
        (e, springs, q) = (e1, springs1, q1);
    }
    worst
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn ground_contact_never_adds_energy_at_impacts() {
    // Mechanical energy plus what the penalty springs hold can rise in a step only by the drives'
    // work, at most Σ limit·|Δθ| (their dampers, the contact dampers and friction only take energy
    // out); 2 J covers the read-out (synchronised momenta at O(dt)). A sliding point once got an
    // explicit friction force μ·(kn·depth − cn·ẏ) for a whole step at an impact (ẏ large and
    // negative), which reversed the slip and pumped energy into the feet: at ground ct 800 a hard
    // crouch took the biped from 193 J to 13.8 kJ in four steps, and random inputs gave kilojoules
    // in a step at ct 500 too. The random trials run on after falls (lying, kicking), where
    // contacts come and go most. Every character runs as it is, and the biped also at the ground
    // damping where it pumped.
    // (name, shipped or a variant of a shipped one, the maker)
    let mut cases: Vec<(String, bool, Box<dyn Fn() -> Sim>)> = Vec::new();
    for c in every_character() {
        cases.push((c.name.clone(), c.shipped(), Box::new(move || c.sim())));
    }
    for ct in [500.0, 800.0] {
        cases.push((format!("biped at ground ct {ct}"), true, Box::new(move || biped_with_ground_ct(ct))));
    }
    // the worst rise of the shipped characters, and of the test-only ones
    let mut worst = [(f64::NEG_INFINITY, String::new()), (f64::NEG_INFINITY, String::new())];
    for (name, shipped, make) in &cases {
        let w = &mut worst[usize::from(!*shipped)];
        let mut note = |rise: f64, what: String| {
            eprintln!("{what}: energy rose {rise:.1} J beyond what the drives can do");
            if rise > w.0 {
                *w = (rise, what);
            }
        };
        let mut sim = make();
        let second = steps_for(&sim, 1.0);
        let (rise, at) = worst_unexplained_rise(&mut sim, &mut |_| (0.96, 0.93), second);
        note(rise, format!("{name}, a held crouch, step {at}"));
        // random jumps of the input, as in `high_gains_and_wild_inputs_never_blow_up`
        let mut rnd = xorshift(0x9e37_79b9_7f4a_7c15);
        for gs in [1.0, 2.0] {
            for trial in 0..3 {
                let mut sim = make();
                sim.set_gain_scale(gs).unwrap();
                let mut held = (0.5, 0.5);
                let (rise, at) = worst_unexplained_rise(&mut sim, &mut |i| {
                    if i % 30 == 0 {
                        held = (rnd(), rnd());
                    }
                    held
                }, 3000);
                note(rise, format!("{name}, gain scale {gs}, random trial {trial}, step {at}"));
            }
        }
    }
    // 2 J covers the read-out for the shipped characters (under 1 J measured). The read-out
    // velocity is M⁻¹(p + lag), the lag carrying half the contact's impulse, ½h·F (state.rs), an
    // O(h·F) term: for the test-only stilts (a 4 kg body on 0.5 kg stilts, ground kn 40 kN/m) a
    // stilt driven into the ground stores up to 3.5 J in its spring over a few steps at 300–600 N,
    // and the read-out rises 1–1.5 J a step beyond the drives' work with it (6.6 J at gain scale 2
    // at worst), so 8 J for them. The pumping this guards against was kilojoules.
    let [shipped, test_only] = worst;
    assert!(shipped.0 < 2.0, "{}: energy rose {:.2} J in a step beyond what the drives can do", shipped.1, shipped.0);
    assert!(test_only.0 < 8.0, "{}: energy rose {:.2} J in a step beyond what the drives can do", test_only.1, test_only.0);
}
