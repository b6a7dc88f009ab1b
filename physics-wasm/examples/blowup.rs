// Hunts for blow-ups: random inputs at high gain scales, printing the first error.
use physics_wasm::sim::Sim;
fn main() {
    let mut seed: u64 = 12345;
    let mut rnd = move || { seed ^= seed << 13; seed ^= seed >> 7; seed ^= seed << 17; (seed % 1_000_000) as f64 / 1e6 };
    for name in ["biped", "luxo"] {
        for gs in [2.0, 3.0, 4.0] {
            for trial in 0..20 {
                let mut spec = Sim::character_spec(name).unwrap().to_string();
                if std::env::var("NOLIMIT").is_ok() { spec = spec.replace("\"torqueLimit\": ", "\"torqueLimit\": 1000"); }
                if std::env::var("NOJL").is_ok() { spec = spec.replace("\"jointLimits\": { \"ks\": 1000, \"kd\": 30 }", "\"jointLimits\": { \"ks\": 0, \"kd\": 0 }"); }
                let mut sim = Sim::from_json(&spec).unwrap();
                sim.set_gain_scale(gs).unwrap();
                let (mut u, mut v) = (0.5, 0.5);
                for i in 0..4000 {
                    if i % 30 == 0 { u = rnd(); v = rnd(); }
                    sim.set_input(u, v).unwrap();
                    if let Err(e) = sim.step(1) { println!("{name} gs={gs} trial={trial}: {e}"); break; }
                }
            }
        }
    }
}
