// Where is the COM relative to the feet when a pose stands with its left foot flat?
use physics_wasm::sim::Sim;
fn main() {
    let a: Vec<f64> = std::env::args().skip(1).map(|s| s.parse().unwrap()).collect();
    let mut sim = Sim::new("biped").unwrap();
    let (h, k, an) = (a[0].to_radians(), a[1].to_radians(), a[2].to_radians());
    sim.state.q[0] = -(h + k + an);
    for (i, x) in [h, k, an, h, k, an].iter().enumerate() { sim.state.q[1 + i] = *x; }
    let p = sim.link_poses();
    let c = sim.com();
    let foot = (p[9], p[10], p[11]);
    let heel = foot.0 - 0.08 * foot.2.cos();
    let toe = foot.0 + 0.10 * foot.2.cos();
    println!("torso {:.0}° foot {:.0}°  com.x-heel {:.3}  toe-heel {:.3}", p[2].to_degrees(), foot.2.to_degrees(), c.x - heel, toe - heel);
}
