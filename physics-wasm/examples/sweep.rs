// Biped: v swept as a cosine between stand (1) and crouch (0) at `hz`, u held; reports failure time.
use physics_wasm::sim::Sim;
fn main() {
    let a: Vec<f64> = std::env::args().skip(1).map(|s| s.parse().unwrap()).collect();
    let (u, hz, secs, lo) = (a[0], a[1], a[2], *a.get(3).unwrap_or(&0.0));
    let mut sim = Sim::new("biped").unwrap();
    let mut miny: f64 = 9.0;
    for i in 0..((secs / sim.dt()) as u32) {
        let t = i as f64 * sim.dt();
        let v = lo + (1.0 - lo) * (0.5 + 0.5 * (2.0 * std::f64::consts::PI * hz * t).cos());
        sim.set_input(u, v).unwrap();
        sim.step(1).unwrap();
        miny = miny.min(sim.com().y);
        if sim.failed() { println!("u={u} hz={hz}: FAILED at {:.2}s (min com y {:.2})", sim.time(), miny); return; }
    }
    println!("u={u} hz={hz}: survived {secs}s, min com y {:.2}", miny);
}
