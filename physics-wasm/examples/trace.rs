// Traces the biped holding one input: torso and foot angles, COM x against heel/toe, contacts.
use physics_wasm::sim::Sim;
fn main() {
    let a: Vec<f64> = std::env::args().skip(1).map(|s| s.parse().unwrap()).collect();
    let mut sim = Sim::new("biped").unwrap();
    if let Some(gs) = a.get(3) { sim.set_gain_scale(*gs).unwrap(); }
    sim.set_input(a[0], a[1]).unwrap();
    for i in 0..((a[2] / sim.dt()) as u32) {
        sim.step(1).unwrap();
        if i % 9 == 0 {
            let p = sim.link_poses();
            let c = sim.com();
            let heel = p[9] - 0.08 * p[11].cos();
            println!("t={:.2} torso={:.0}° foot={:.1}° com.x={:.3} heel.x={:.3} com.y={:.2} act={:?} joints={:?}", sim.time(), p[2].to_degrees(), p[11].to_degrees(), c.x, heel, c.y,
              &sim.state.contact_active[..8], sim.joint_angles().iter().take(3).map(|x| x.to_degrees().round()).collect::<Vec<_>>());
        }
    }
}
