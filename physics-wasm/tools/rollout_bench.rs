// The rollouts `npm run bench:fidelity` times, natively: settle 1 s, then restore + a 0.5 s
// rollout with a held input, over the same 25 inputs. Prints µs per step and a hash over the
// 25 rollouts' end states, so a speed-up can be checked to leave the results alone.
// Run: cargo run --release --example rollout_bench [seconds per character]
use physics_wasm::sim::Sim;
use std::time::Instant;

fn grid(k: u64) -> (f64, f64) {
    ((k % 5) as f64 / 4.0, ((k >> 2) % 5) as f64 / 4.0)
}

/// this process's CPU seconds (user + system), which other jobs on a shared machine disturb far
/// less than wall time (Linux only; 0 elsewhere)
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let fields: Vec<&str> = stat.rsplit(')').next().unwrap_or("").split_whitespace().collect();
    let ticks = |i: usize| fields.get(i).and_then(|f| f.parse::<f64>().ok()).unwrap_or(0.0);
    (ticks(11) + ticks(12)) / 100.0
}

fn main() {
    let seconds: f64 = std::env::args().nth(1).map_or(3.0, |s| s.parse().unwrap());
    for name in ["biped", "luxo"] {
        let mut sim = Sim::new(name).unwrap();
        sim.step((1.0 / sim.dt()).round() as u32).unwrap();
        let from = sim.snapshot();
        let mut hash = 0xcbf29ce484222325u64;
        for k in 0..25 {
            sim.restore(&from).unwrap();
            let (u, v) = grid(k);
            sim.rollout(u, v, 0.5, 12).unwrap();
            hash = (hash ^ sim.state_hash()).wrapping_mul(0x100000001b3);
        }
        let (mut steps, mut k) = (0u64, 0u64);
        let (t0, c0) = (Instant::now(), cpu_seconds());
        while t0.elapsed().as_secs_f64() < seconds {
            sim.restore(&from).unwrap();
            let (u, v) = grid(k);
            k += 1;
            steps += sim.rollout(u, v, 0.5, 12).unwrap()[0] as u64;
        }
        let us = t0.elapsed().as_secs_f64() * 1e6 / steps as f64;
        let cpu = (cpu_seconds() - c0) * 1e6 / steps as f64;
        println!("{name}: {us:.3} us/step wall, {cpu:.3} us/step CPU, over {steps} steps, results {hash:016x}");
    }
}
