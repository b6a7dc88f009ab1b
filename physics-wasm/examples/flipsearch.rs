// Searches simple three-phase inputs for a Luxo backflip that lands on its base.
use physics_wasm::sim::Sim;
fn run(uc: f64, ue: f64, te: f64, ut: f64, vt: f64) -> (f64, f64, bool) {
    let mut sim = Sim::new("luxo").unwrap();
    let gs: f64 = std::env::var("GS").ok().and_then(|s| s.parse().ok()).unwrap_or(1.0);
    sim.set_gain_scale(gs).unwrap();
    sim.step((0.5 / sim.dt()).round() as u32).unwrap();
    sim.set_input(uc, 0.0).unwrap();
    sim.step((0.6 / sim.dt()).round() as u32).unwrap();
    let mut last = sim.link_poses()[2];
    let mut rot = 0.0;
    let mut maxlift: f64 = 0.0;
    let phases = [(ue, 1.0, te), (ut, vt, 0.9), (0.5, 0.5, 0.8)];
    for (u, v, t) in phases {
        sim.set_input(u, v).unwrap();
        for _ in 0..((t / sim.dt()).round() as u32) {
            if sim.step(1).is_err() { return (rot, maxlift, false); }
            let p = sim.link_poses();
            let mut d = p[2] - last;
            if d > 3.0 { d -= std::f64::consts::TAU } else if d < -3.0 { d += std::f64::consts::TAU }
            rot += d; last = p[2];
            maxlift = maxlift.max(p[1]);
            if sim.failed() { return (rot, maxlift, false); }
        }
    }
    (rot, maxlift, sim.good())
}
fn main() {
    let mut best = (0.0, String::new());
    for &uc in &[0.0, 0.25, 0.5, 0.75, 1.0] { for &ue in &[0.0, 0.25, 0.5, 0.75, 1.0] { for &te in &[0.06, 0.1, 0.14, 0.18, 0.24, 0.3] {
        for &ut in &[0.0, 0.25, 0.5, 0.75, 1.0] { for &vt in &[0.0, 0.25, 0.5, 0.75, 1.0] {
            let (rot, lift, good) = run(uc, ue, te, ut, vt);
            if rot > best.0 { best = (rot, format!("uc={uc} ue={ue} te={te} ut={ut} vt={vt} rot={:.0} lift={lift:.2} good={good}", rot.to_degrees())); }
            if rot.abs() > 5.5 && good { println!("FLIP uc={uc} ue={ue} te={te} ut={ut} vt={vt} rot={:.0} lift={lift:.2}", rot.to_degrees()); }
        }}
    }}}
    println!("best {}", best.1);
}
