// Biped: crouch, then stand up fast: does it leave the ground and land standing?
use physics_wasm::sim::Sim;
fn main() {
    let a: Vec<f64> = std::env::args().skip(1).map(|s| s.parse().unwrap()).collect();
    let mut sim = Sim::new("biped").unwrap();
    sim.step(90).unwrap();
    let mut air = 0;
    let mut maxy: f64 = 0.0;
    for seg in a.chunks(3) {
        sim.set_input(seg[0], seg[1]).unwrap();
        for _ in 0..((seg[2] / sim.dt()) as u32) {
            sim.step(1).unwrap();
            let touching = sim.state.contact_active[..4].iter().any(|&c| c > 0.0);
            if !touching { air += 1; }
            maxy = maxy.max(sim.com().y);
            if sim.failed() { println!("FAILED at {:.2}", sim.time()); return; }
        }
        let p = sim.link_poses();
        println!("t={:.2} torso=({:.3},{:.3},{:.0}°) com_y_max={:.3} airborne_steps={} good={}", sim.time(), p[0], p[1], p[2].to_degrees(), maxy, air, sim.good());
    }
}
