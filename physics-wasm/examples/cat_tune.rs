// Cat tuning: builds the bound mapping's 3 × 3 key poses from paw targets by inverse kinematics,
// writes them into characters/cat.json's text in memory, and runs the standing and bounding tests.
//
//   cargo run --release --example cat_tune -- grid            print the grid and initialDeg as JSON
//   cargo run --release --example cat_tune -- run             stand 10 s, then bound under the circle
//   cargo run --release --example cat_tune -- search          a small search over the circle
// Parameters come from env vars (see `Params::from_env`).
use physics_wasm::sim::Sim;
use serde_json::{json, Value};

#[derive(Clone, Copy, Debug)]
struct Params {
    /// standing height of the shoulder and hip joints above the paws, m
    h0: f64,
    /// fore and hind paw reach forward/back at u = 1 / u = 0, m
    reach_f: f64,
    reach_h: f64,
    /// paw lift of the swinging pair and push (extension) of the stance pair at v = 0 / v = 1, m
    lift: f64,
    push: f64,
    /// gains
    ks: f64,
    kd: f64,
    tl: f64,
    /// circle: radius, frequency (Hz), seconds
    r: f64,
    f: f64,
    secs: f64,
    /// +1 counter-clockwise, -1 clockwise
    dir: f64,
}

fn env(k: &str, d: f64) -> f64 {
    std::env::var(k).ok().and_then(|s| s.parse().ok()).unwrap_or(d)
}

impl Params {
    fn from_env() -> Params {
        Params {
            h0: env("H0", 0.205),
            reach_f: env("RF", 0.05),
            reach_h: env("RH", 0.05),
            lift: env("LIFT", 0.05),
            push: env("PUSH", 0.015),
            ks: env("KS", 15.0),
            kd: env("KD", 0.3),
            tl: env("TL", 6.0),
            r: env("R", 0.5),
            f: env("F", 2.0),
            secs: env("SECS", 4.0),
            dir: env("DIR", 1.0),
        }
    }
}

/// (joint-1 angle from straight down, knee angle) in degrees that put the paw at (x, y) from the
/// hinge, for segments a, b; `elbow_back` bends the lower segment forward (fore legs).
fn ik(a: f64, b: f64, x: f64, y: f64, elbow_back: bool) -> [f64; 2] {
    let d = (x * x + y * y).sqrt().min(a + b - 1e-6);
    let c = ((d * d - a * a - b * b) / (2.0 * a * b)).clamp(-1.0, 1.0);
    let k = if elbow_back { c.acos() } else { -c.acos() };
    let beta = x.atan2(-y);
    let alpha = (b * k.sin()).atan2(a + b * k.cos());
    [(beta - alpha).to_degrees(), k.to_degrees()]
}

/// the pose with fore paws at (xf, -(h0 - lf)) and hind paws at (xh, -(h0 - lh)) from their hinges
fn pose(p: &Params, xf: f64, lf: f64, xh: f64, lh: f64) -> Vec<f64> {
    let f = ik(0.12, 0.12, xf, -(p.h0 - lf), true);
    let h = ik(0.13, 0.13, xh, -(p.h0 - lh), false);
    let r = |x: f64| (x * 10.0).round() / 10.0;
    vec![r(f[0]), r(f[1]), r(f[0]), r(f[1]), r(h[0]), r(h[1]), r(h[0]), r(h[1])]
}

/// The bound: u stretches (right: fore paws forward, hind paws back) or gathers (left); v shifts
/// the weight: down lifts the fore paws while the hind legs push, up lifts the hind paws while
/// the fore legs push. A counter-clockwise circle is a bound forward.
fn bound_grid(p: &Params) -> Vec<Vec<Vec<f64>>> {
    let mut rows = Vec::new();
    for j in 0..3 {
        let v = j as f64 / 2.0;
        let mut row = Vec::new();
        for i in 0..3 {
            let u = i as f64 / 2.0;
            let s = 2.0 * u - 1.0;
            let w = 2.0 * v - 1.0;
            // w < 0: fore lifted, hind pushing; w > 0: hind lifted, fore pushing
            let (lf, lh) = if w < 0.0 { (p.lift * -w, -p.push * -w) } else { (-p.push * w, p.lift * w) };
            row.push(pose(p, p.reach_f * s, lf, -p.reach_h * s, lh));
        }
        rows.push(row);
    }
    rows
}

fn spec(p: &Params) -> String {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/characters/cat.json")).unwrap();
    let mut s: Value = serde_json::from_str(&text).unwrap();
    let grid = bound_grid(p);
    s["initialDeg"] = json!(grid[1][1]);
    s["mappings"][0]["nu"] = json!(3);
    s["mappings"][0]["nv"] = json!(3);
    s["mappings"][0]["posesDeg"] = json!(grid);
    for j in s["joints"].as_array_mut().unwrap() {
        j["ks"] = json!(p.ks);
        j["kd"] = json!(p.kd);
        j["torqueLimit"] = json!(p.tl);
    }
    s.to_string()
}

fn paws_x(sim: &mut Sim) -> Vec<f64> {
    let poses = sim.link_poses();
    // paws: lower links 2, 4 (fore, 0.06 below COM), 6, 8 (hind, 0.065)
    [(2, 0.06), (4, 0.06), (6, 0.065), (8, 0.065)].iter().map(|&(i, h)| poses[3 * i] + h * poses[3 * i + 2].sin()).collect()
}

fn stand(p: &Params) -> (bool, f64, f64, f64) {
    let mut sim = Sim::from_json(&spec(p)).unwrap();
    sim.step(180).unwrap();
    let a = paws_x(&mut sim);
    let mut failed = false;
    for _ in 0..1620 {
        sim.step(1).unwrap();
        failed |= sim.failed();
    }
    let b = paws_x(&mut sim);
    let creep = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    let poses = sim.link_poses();
    (failed, creep, poses[1], poses[2].to_degrees())
}

/// Circles counter-clockwise from (0.5 + r, 0.5). Returns (COM dx, seconds run, failed, max |tilt|°, flight fraction).
fn bound(p: &Params, verbose: bool) -> (f64, f64, bool, f64, f64) {
    let mut sim = Sim::from_json(&spec(p)).unwrap();
    sim.step(90).unwrap();
    let x0 = sim.com().x;
    let n = (p.secs / sim.dt()).round() as u32;
    let mut tilt: f64 = 0.0;
    let mut flight = 0u32;
    for k in 0..n {
        let t = f64::from(k) * sim.dt();
        let ph = std::f64::consts::TAU * p.f * t;
        sim.set_input(0.5 + p.r * ph.cos(), 0.5 + p.dir * p.r * ph.sin()).unwrap();
        if let Err(e) = sim.step(1) {
            println!("ERR {e}");
            return (sim.com().x - x0, t, true, tilt, 0.0);
        }
        let poses = sim.link_poses();
        tilt = tilt.max(poses[2].to_degrees().abs());
        if sim.state.contact_active[..4].iter().all(|&a| a == 0.0) {
            flight += 1;
        }
        if verbose && k % 9 == 0 {
            let act: String = sim.state.contact_active[..sim.model.contacts.len()].iter().map(|&a| if a > 0.0 { '#' } else { '.' }).collect();
            println!("t={t:.2} com=({:.3},{:.3}) tilt={:.1} {act}", sim.com().x - x0, sim.com().y, poses[2].to_degrees());
        }
        if sim.failed() {
            return (sim.com().x - x0, t, true, tilt, f64::from(flight) / f64::from(k + 1));
        }
    }
    (sim.com().x - x0, p.secs, false, tilt, f64::from(flight) / f64::from(n))
}

fn main() {
    let mode = std::env::args().nth(1).unwrap_or_else(|| "run".into());
    let p = Params::from_env();
    match mode.as_str() {
        "grid" => {
            let g = bound_grid(&p);
            println!("\"initialDeg\": {},", json!(g[1][1]));
            for row in &g {
                println!("{}", json!(row));
            }
        }
        "run" => {
            println!("{p:?}");
            println!("stand: {:?}", stand(&p));
            println!("bound: {:?}", bound(&p, std::env::var("V").is_ok()));
        }
        "search" => {
            for &r in &[0.3, 0.4, 0.5] {
                for &f in &[1.5, 2.0, 2.5, 3.0] {
                    let q = Params { r, f, ..p };
                    let (dx, t, failed, tilt, fl) = bound(&q, false);
                    println!("r={r} f={f}: dx={dx:.3} t={t:.2} failed={failed} tilt={tilt:.1} flight={fl:.2}");
                }
            }
        }
        "random" => {
            // random search; each candidate is scored by its worst case over a few nearby circles
            let mut seed: u64 = env("SEED", 1.0) as u64;
            let mut rnd = move || {
                seed ^= seed << 13;
                seed ^= seed >> 7;
                seed ^= seed << 17;
                (seed >> 11) as f64 / (1u64 << 53) as f64
            };
            let tries = env("TRIES", 200.0) as usize;
            let mut best = f64::NEG_INFINITY;
            for _ in 0..tries {
                let q = Params {
                    h0: 0.19 + 0.03 * rnd(),
                    reach_f: 0.02 + 0.06 * rnd(),
                    reach_h: 0.02 + 0.06 * rnd(),
                    lift: 0.01 + 0.06 * rnd(),
                    push: 0.03 * rnd(),
                    ks: 10.0 + 30.0 * rnd(),
                    kd: 0.1 + 0.6 * rnd(),
                    r: 0.25 + 0.25 * rnd(),
                    f: 1.0 + 2.5 * rnd(),
                    dir: if env("DIR", 0.0) != 0.0 { env("DIR", 0.0) } else if rnd() < 0.5 { 1.0 } else { -1.0 },
                    ..p
                };
                let mut worst = f64::INFINITY;
                let mut tmax: f64 = 0.0;
                for (dr, df) in [(0.0, 1.0), (-0.05, 1.0), (0.05, 1.0), (0.0, 0.85), (0.0, 1.15)] {
                    let c = Params { r: q.r + dr, f: q.f * df, ..q };
                    let (dx, _, failed, tilt, _) = bound(&c, false);
                    tmax = tmax.max(tilt);
                    worst = worst.min(if failed { -1.0 } else { dx });
                }
                if worst > best {
                    best = worst;
                    println!("worst dx={worst:.3} tilt={tmax:.1} H0={:.4} RF={:.4} RH={:.4} LIFT={:.4} PUSH={:.4} KS={:.2} KD={:.3} R={:.3} F={:.3} DIR={}", q.h0, q.reach_f, q.reach_h, q.lift, q.push, q.ks, q.kd, q.r, q.f, q.dir);
                }
            }
        }
        _ => println!("modes: grid, run, search, random"),
    }
}
