// The step-size study behind physics-wasm/README.md: for each candidate dt, throughput (biped),
// the biped ankle's PD overshoot against the continuous prediction, and the deepest penetration
// of Luxo landing a hop. Run: cargo run --release --example dt_study
use physics_wasm::sim::Sim;
use std::time::Instant;

fn with_dt(name: &str, dt: f64) -> Sim {
    let spec = Sim::character_spec(name).unwrap();
    let at = spec.find("\"dt\":").unwrap();
    let end = at + spec[at..].find(',').unwrap();
    Sim::from_json(&format!("{}\"dt\": {dt}{}", &spec[..at], &spec[end..])).unwrap()
}

fn main() {
    for dt in [1.0 / 120.0, 1.0 / 180.0, 1.0 / 240.0, 1.0 / 480.0] {
        // throughput: the biped squatting and rising
        let mut sim = with_dt("biped", dt);
        let steps = (20.0 / dt) as u32;
        let t0 = Instant::now();
        for i in 0..steps {
            let v = 0.5 + 0.5 * (i as f64 * dt * 3.0).sin();
            sim.set_input(0.5, v).unwrap();
            sim.step(1).unwrap();
        }
        let rate = 20.0 / t0.elapsed().as_secs_f64();
        // a hop's landing: deepest penetration of any base point
        let mut lux = with_dt("luxo", dt);
        let mut deepest: f64 = 0.0;
        for (u, v, t) in [(0.5, 0.0, 0.6), (0.5, 1.0, 0.15), (0.5, 0.0, 0.5), (0.5, 0.5, 1.0)] {
            lux.set_input(u, v).unwrap();
            for _ in 0..((t / dt) as u32) {
                lux.step(1).unwrap();
                let p = lux.link_poses();
                let (y, a) = (p[1], p[2]);
                for x in [-0.08f64, 0.08] {
                    deepest = deepest.max(-(y + a.sin() * x - a.cos() * 0.015));
                }
            }
        }
        // PD: Luxo's neck gains on its head's inertia about the neck, no gravity
        let (ks, kd, inertia): (f64, f64, f64) = (3.0, 0.08, 0.00045 + 0.25 * 0.05 * 0.05);
        let zeta = kd / (2.0 * (ks * inertia).sqrt());
        let predicted = (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp();
        let mut theta = 0.0;
        let mut rate_ = 0.0;
        let mut peak: f64 = 0.0;
        for _ in 0..((2.0 / dt) as u32) {
            // the same stable-PD update as pd.rs / solve.rs / integrate.rs for a single coordinate
            let r = ks * (1.0 - theta);
            let d = kd + dt * ks;
            rate_ = (inertia * rate_ + dt * r) / (inertia + dt * d);
            theta += dt * rate_;
            peak = peak.max(theta);
        }
        println!(
            "{{\"dt\": {dt:.6}, \"biped_sim_seconds_per_wall_second\": {rate:.0}, \"luxo_hop_landing_penetration_mm\": {:.2}, \"neck_overshoot\": {:.4}, \"neck_overshoot_continuous\": {predicted:.4}}}",
            deepest * 1000.0,
            peak - 1.0
        );
    }
}
