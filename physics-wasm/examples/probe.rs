// Quick look at a character: stands for a while, prints pose, penetration and speed.
use physics_wasm::sim::Sim;
use std::time::Instant;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map(String::as_str).unwrap_or("biped");
    let u: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(0.5);
    let v: f64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(0.5);
    let secs: f64 = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(10.0);
    let mut sim = Sim::new(name).unwrap();
    sim.set_input(u, v).unwrap();
    let steps = (secs / sim.dt()).round() as u32;
    let t0 = Instant::now();
    for i in 0..steps {
        if let Err(e) = sim.step(1) { println!("ERR {e}"); break; }
        if i % (steps / 10).max(1) == 0 {
            let p = sim.link_poses();
            let c = sim.com();
            let miny = (0..sim.model.contacts.len()).map(|_| 0.0).fold(0.0, f64::min);
            println!("t={:.2} com=({:.4},{:.4}) root=({:.3},{:.3},{:.1}°) failed={} joints={:?} {}", sim.time(), c.x, c.y, p[0], p[1], p[2].to_degrees(), sim.failed(),
                sim.joint_angles().iter().map(|a| (a.to_degrees() * 10.0).round() / 10.0).collect::<Vec<_>>(), miny);
        }
    }
    let el = t0.elapsed().as_secs_f64();
    println!("{} steps in {:.3}s: {:.2} us/step, {:.0} sim-s/s", steps, el, el * 1e6 / steps as f64, secs / el);
    println!("anchors {:?} active {:?}", &sim.state.anchors[..sim.model.contacts.len()], &sim.state.contact_active[..sim.model.contacts.len()]);
}
