// Luxo hop/flip exploration: crouch for a while, then a quick extension; prints base height/angle.
use physics_wasm::sim::Sim;
fn main() {
    let a: Vec<f64> = std::env::args().skip(1).map(|s| s.parse().unwrap()).collect();
    // args: crouch_u crouch_v crouch_s extend_u extend_v extend_s [then_u then_v then_s]
    let mut sim = Sim::new("luxo").unwrap();
    sim.step(90).unwrap();
    let mut max_h: f64 = 0.0;
    let mut rot: f64 = 0.0;
    let mut last_angle = sim.link_poses()[2];
    for seg in a.chunks(3) {
        sim.set_input(seg[0], seg[1]).unwrap();
        let n = (seg[2] / sim.dt()).round() as u32;
        for _ in 0..n {
            if let Err(e) = sim.step(1) { println!("ERR {e}"); return; }
            let p = sim.link_poses();
            // base lift: lowest base-bottom corner height
            let (y, an) = (p[1], p[2]);
            let lift = y - 0.015 * an.cos() - 0.08 * an.sin().abs();
            max_h = max_h.max(lift);
            rot += p[2] - last_angle;
            last_angle = p[2];
        }
        let p = sim.link_poses();
        println!("t={:.2} base=({:.3},{:.3},{:.0}°) maxlift={:.3} rotated={:.0}° failed={} good={}", sim.time(), p[0], p[1], p[2].to_degrees(), max_h, rot.to_degrees(), sim.failed(), sim.good());
    }
}
