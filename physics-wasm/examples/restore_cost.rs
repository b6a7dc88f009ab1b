use physics_wasm::sim::Sim;
use std::time::Instant;
fn main() {
    let mut sim = Sim::new("biped").unwrap();
    sim.step(100).unwrap();
    let snap = sim.snapshot();
    let n: u32 = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(2_000_000);
    let t0 = Instant::now();
    for _ in 0..n { sim.restore(&snap).unwrap(); }
    println!("restore {:.1} ns", t0.elapsed().as_secs_f64() * 1e9 / n as f64);
    let t0 = Instant::now();
    let mut x = 0u64;
    for _ in 0..n { x ^= physics_wasm::hash::hash64(&snap); }
    println!("hash {:.1} ns {x}", t0.elapsed().as_secs_f64() * 1e9 / n as f64);
}
