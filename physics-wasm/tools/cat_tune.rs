// Cat tuning: builds the key poses of the cat's two mappings (3 × 3 grids) from paw targets by
// inverse kinematics, puts them into characters/cat.json's text in memory, and runs it. The
// defaults are the tuned values that characters/cat.json holds (`json` prints its poses).
//
//   cargo run --release --example cat_tune -- json     the generated initialDeg, poses and gains
//   cargo run --release --example cat_tune -- grid     the grids, one row a line
//   cargo run --release --example cat_tune -- run      stand 10 s; then circle (R, F, DIR) for SECS
//   cargo run --release --example cat_tune -- static   hold each input of a 5 × 5 lattice for 3 s
//   cargo run --release --example cat_tune -- objectives   the control objectives' measures
//   cargo run --release --example cat_tune -- search | random | refine   searches over the circle
//                                                      and the parameters (worst case of 5 circles)
//   cargo run --release --example cat_tune -- check    tests/cat.rs's checks on the generated cat
//   cargo run --release --example cat_tune -- fit      random search then hill climbing on them
//                                                      (the circle is the tests': R 0.5, 3 Hz)
// Parameters come from env vars (see `Params::from_env`; STAGGER and LEAD shape the far legs,
// TROT=1 runs the trot grid in the first mapping's place, V=1 traces the run).
use physics_wasm::sim::Sim;
use serde_json::{json, Value};

#[derive(Clone, Copy, Debug)]
struct Params {
    /// standing height of the shoulder and hip joints above the paws, m
    h0: f64,
    /// fore and hind paw reach forward/back at the edges of the input square, m
    reach_f: f64,
    reach_h: f64,
    /// at the edges of the square, how much one pair of legs shortens and the other extends, m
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
    /// +1 anticlockwise, -1 clockwise
    dir: f64,
}

fn env(k: &str, d: f64) -> f64 {
    std::env::var(k).ok().and_then(|s| s.parse().ok()).unwrap_or(d)
}

impl Params {
    fn from_env() -> Params {
        Params {
            h0: env("H0", 0.19),
            reach_f: env("RF", 0.02),
            reach_h: env("RH", 0.0503),
            lift: env("LIFT", 0.0324),
            push: env("PUSH", 0.0032),
            ks: env("KS", 28.5),
            kd: env("KD", 0.634),
            tl: env("TL", 6.0),
            r: env("R", 0.5),
            f: env("F", 3.0),
            secs: env("SECS", 4.0),
            dir: env("DIR", -1.0),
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

/// The bound: u stretches (right: fore paws forward, hind paws back) or gathers (left); v rocks
/// the body: up extends the fore legs and shortens the hind ones (chest up, rump down), down the
/// reverse. The legs shorten far more than they extend, so a loaded pair that shortens lowers its
/// end of the body and an unloaded one lifts its paws. A clockwise circle bounds forward.
fn bound_grid(p: &Params) -> Vec<Vec<Vec<f64>>> {
    let mut rows = Vec::new();
    for j in 0..3 {
        let v = j as f64 / 2.0;
        let mut row = Vec::new();
        for i in 0..3 {
            let u = i as f64 / 2.0;
            let s = 2.0 * u - 1.0;
            let w = 2.0 * v - 1.0;
            let near = legs(p, s, w, 0.0);
            // the far legs LEAD degrees out of phase around the circle (0 in cat.json: a true
            // bound), their paws STAGGER m wider apart than the near ones (so both pairs show)
            let d = env("LEAD", 0.0).to_radians();
            let far = legs(p, s * d.cos() - w * d.sin(), s * d.sin() + w * d.cos(), env("STAGGER", 0.015));
            row.push(vec![near[0], near[1], far[0], far[1], near[4], near[5], far[4], far[5]]);
        }
        rows.push(row);
    }
    rows
}

/// the pose for stretch s ∈ [-1, 1] and weight shift w ∈ [-1, 1]
fn legs(p: &Params, s: f64, w: f64, stagger: f64) -> Vec<f64> {
    // w < 0: fore legs shortened, hind legs extended; w > 0 the reverse
    let (lf, lh) = if w < 0.0 { (p.lift * -w, -p.push * -w) } else { (-p.push * w, p.lift * w) };
    pose(p, p.reach_f * s + stagger, lf, -p.reach_h * s - stagger, lh)
}

/// The trot: the diagonal pairs (near fore with far hind, far fore with near hind) move as one.
/// u strides (right: the near-fore pair reaches forward, the other pair back); v shifts the
/// weight (up: the near-fore pair shortens and lifts, the other pair extends). A clockwise circle
/// trots forward, as in the bound.
fn trot_grid(p: &Params) -> Vec<Vec<Vec<f64>>> {
    let st = env("STAGGER", 0.015);
    let height = |w: f64| if w < 0.0 { p.lift * -w } else { -p.push * w };
    let mut rows = Vec::new();
    for j in 0..3 {
        let w = 1.0 - j as f64;
        let mut row = Vec::new();
        for i in 0..3 {
            let s = i as f64 - 1.0;
            let a = pose(p, p.reach_f * s, height(w), p.reach_h * s, height(w));
            let b = pose(p, -p.reach_f * s, height(-w), -p.reach_h * s, height(-w));
            let af = pose(p, p.reach_f * s + st, height(w), p.reach_h * s - st, height(w));
            let bf = pose(p, -p.reach_f * s + st, height(-w), -p.reach_h * s - st, height(-w));
            // FL (a), FR (b, far), HL (b), HR (a, far)
            row.push(vec![a[0], a[1], bf[0], bf[1], b[4], b[5], af[4], af[5]]);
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
    if std::env::var("TROT").is_ok() {
        s["mappings"][0]["posesDeg"] = json!(trot_grid(p));
    }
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

/// Circles from (0.5 + r, 0.5), clockwise for dir = -1. Returns (COM dx, seconds run, failed, max |tilt|°, flight fraction).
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


/// The generated cat with both mappings from `p`, as `json` would write it into cat.json.
fn full_spec(p: &Params) -> String {
    let mut s: Value = serde_json::from_str(&spec(p)).unwrap();
    s["mappings"][0]["posesDeg"] = json!(bound_grid(p));
    s["mappings"][1]["posesDeg"] = json!(trot_grid(p));
    s.to_string()
}

/// tests/cat.rs's scripted circle: 0.5 s at neutral, then `secs` of the circle (R 0.5). Returns
/// (travel, first time one body length was covered, failed, tilt °, flight, fore-only, hind-only).
fn test_circle(spec: &str, mapping: &str, hz: f64, clockwise: bool, secs: f64) -> (f64, Option<f64>, bool, f64, f64, f64, f64) {
    let mut sim = Sim::from_json(spec).unwrap();
    sim.set_mapping(mapping).unwrap();
    sim.step(90).unwrap();
    let x0 = sim.com().x;
    let n = (secs / sim.dt()).round() as u32;
    let paws: Vec<usize> = ["pawFL", "pawFR", "pawHL", "pawHR"].iter().map(|n| sim.model.contacts.iter().position(|c| &c.name == n).unwrap()).collect();
    let (mut at, mut tilt, mut fl, mut fo, mut ho) = (None, 0f64, 0.0, 0.0, 0.0);
    let turn = if clockwise { -1.0 } else { 1.0 };
    for k in 0..n {
        let ph = std::f64::consts::TAU * hz * f64::from(k) * sim.dt();
        sim.set_input(0.5 + 0.5 * libm::cos(ph), 0.5 + turn * 0.5 * libm::sin(ph)).unwrap();
        if sim.step(1).is_err() {
            return (sim.com().x - x0, at, true, tilt, fl, fo, ho);
        }
        let dx = sim.com().x - x0;
        if at.is_none() && dx.abs() >= 0.4 {
            at = Some(f64::from(k + 1) * sim.dt());
        }
        tilt = tilt.max(sim.link_poses()[2].to_degrees().abs());
        let down: Vec<bool> = paws.iter().map(|&c| sim.state.contact_active[c] != 0.0).collect();
        let share = 1.0 / f64::from(n);
        match (down[0] || down[1], down[2] || down[3]) {
            (false, false) => fl += share,
            (true, false) => fo += share,
            (false, true) => ho += share,
            _ => {}
        }
        if sim.failed() {
            return (dx, at, true, tilt, fl, fo, ho);
        }
    }
    (sim.com().x - x0, at, false, tilt, fl, fo, ho)
}

/// The margins of tests/cat.rs's checks (each ≥ 0 passes) and their minimum, the score.
fn test_margins(p: &Params) -> (f64, Vec<(&'static str, f64)>) {
    let spec = full_spec(p);
    let mut m = Vec::new();
    let (dx, at, failed, tilt, fl, fo, ho) = test_circle(&spec, "bound", 3.0, true, 3.0);
    m.push(("bound cw: not failed", if failed { -1.0 } else { 1.0 }));
    m.push(("bound cw: travel - 0.4 m", dx - 0.4));
    m.push(("bound cw: (1.5 s - body length at) / 4", (1.5 - at.unwrap_or(3.0)) / 4.0));
    m.push(("bound cw: (20° - tilt) / 100", (20.0 - tilt) / 100.0));
    m.push(("bound cw: flight - 0.1", fl - 0.1));
    m.push(("bound cw: fore only - 0.05", fo - 0.05));
    m.push(("bound cw: hind only - 0.05", ho - 0.05));
    let (dx, _, failed, _, _, _, _) = test_circle(&spec, "bound", 3.0, false, 3.0);
    m.push(("bound ccw: not failed", if failed { -1.0 } else { 1.0 }));
    m.push(("bound ccw: -travel - 0.4 m", -dx - 0.4));
    let (dx, _, failed, tilt, _, _, _) = test_circle(&spec, "trot", 2.0, true, 3.0);
    m.push(("trot: not failed", if failed { -1.0 } else { 1.0 }));
    m.push(("trot: travel - 0.4 m", dx - 0.4));
    m.push(("trot: (5° - tilt) / 100", (5.0 - tilt) / 100.0));
    // standing 10 s, and standing again 2 s after 2 s of bounding
    let mut sim = Sim::from_json(&spec).unwrap();
    sim.step(180).unwrap();
    let a = paws_x(&mut sim);
    let mut failed = false;
    for _ in 0..1620 {
        sim.step(1).unwrap();
        failed |= sim.failed();
    }
    let b = paws_x(&mut sim);
    let creep = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    m.push(("stand: not failed and good", if failed || !sim.good() { -1.0 } else { 1.0 }));
    m.push(("stand: creep under half the 1e-4 m allowed", if creep < 0.5e-4 { 1.0 } else { -1.0 }));
    let mut sim = Sim::from_json(&spec).unwrap();
    sim.step(90).unwrap();
    let mut failed = false;
    for k in 0..360u32 {
        let ph = std::f64::consts::TAU * 3.0 * f64::from(k) * sim.dt();
        sim.set_input(0.5 + 0.5 * libm::cos(ph), 0.5 - 0.5 * libm::sin(ph)).unwrap();
        failed |= sim.step(1).is_err() || sim.failed();
    }
    sim.set_input(0.5, 0.5).unwrap();
    for _ in 0..360 {
        failed |= sim.step(1).is_err() || sim.failed();
    }
    m.push(("stop: not failed and good", if failed || !sim.good() { -1.0 } else { 1.0 }));
    let score = m.iter().map(|x| x.1).fold(f64::INFINITY, f64::min);
    (score, m)
}

fn main() {
    let mode = std::env::args().nth(1).unwrap_or_else(|| "run".into());
    let p = Params::from_env();
    match mode.as_str() {
        "check" => {
            let (score, m) = test_margins(&p);
            for (name, v) in m {
                println!("{:>8.4}  {name}", v);
            }
            println!("score {score:.4}");
        }
        "fit" => {
            // random search over the gait (the circle is the tests'), then hill climbing, on the
            // smallest margin of tests/cat.rs's checks
            let mut seed: u64 = env("SEED", 1.0) as u64;
            let mut rnd = move || {
                seed ^= seed << 13;
                seed ^= seed >> 7;
                seed ^= seed << 17;
                (seed >> 11) as f64 / (1u64 << 53) as f64
            };
            let mut cur = p;
            let mut best = test_margins(&cur).0;
            println!("start {best:.4}");
            for t in 0..env("TRIES", 300.0) as usize {
                let climb = t >= env("RANDOM", 150.0) as usize;
                let j = |x: f64, lo: f64, hi: f64, r: f64| if climb { (x * (1.0 + 0.2 * (r - 0.5))).clamp(lo, hi) } else { lo + (hi - lo) * r };
                let q = Params {
                    h0: j(cur.h0, 0.19, 0.225, rnd()),
                    reach_f: j(cur.reach_f, 0.02, 0.08, rnd()),
                    reach_h: j(cur.reach_h, 0.02, 0.08, rnd()),
                    lift: j(cur.lift, 0.01, 0.07, rnd()),
                    push: j(cur.push, 0.0, 0.03, rnd()),
                    ks: j(cur.ks, 10.0, 40.0, rnd()),
                    kd: j(cur.kd, 0.1, 0.8, rnd()),
                    ..cur
                };
                let s = test_margins(&q).0;
                if s > best {
                    best = s;
                    cur = q;
                    println!("{t}: score {s:.4} H0={:.4} RF={:.4} RH={:.4} LIFT={:.4} PUSH={:.4} KS={:.2} KD={:.3}", q.h0, q.reach_f, q.reach_h, q.lift, q.push, q.ks, q.kd);
                }
            }
        }
        "json" => {
            // the generated data as one JSON object, for characters/cat.json
            println!("{}", json!({ "initialDeg": bound_grid(&p)[1][1], "bound": bound_grid(&p), "trot": trot_grid(&p), "ks": p.ks, "kd": p.kd, "torqueLimit": p.tl }));
        }
        "grid" => {
            let g = bound_grid(&p);
            println!("\"initialDeg\": {},", json!(g[1][1]));
            for row in &g {
                println!("{}", json!(row));
            }
            println!("trot:");
            for row in &trot_grid(&p) {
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
                    f: env("FMIN", 1.0) + (env("FMAX", 3.5) - env("FMIN", 1.0)) * rnd(),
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
        "refine" => {
            // hill climbing from the env parameters, on the same worst-case score
            let mut seed: u64 = env("SEED", 1.0) as u64;
            let mut rnd = move || {
                seed ^= seed << 13;
                seed ^= seed >> 7;
                seed ^= seed << 17;
                (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            };
            let score = |q: &Params| {
                let mut worst = f64::INFINITY;
                let mut tmax: f64 = 0.0;
                let mut fmin: f64 = 1.0;
                for (dr, df) in [(0.0, 1.0), (-0.05, 1.0), (0.05, 1.0), (0.0, 0.85), (0.0, 1.15)] {
                    let c = Params { r: q.r + dr, f: q.f * df, ..*q };
                    let (dx, _, failed, tilt, fl) = bound(&c, false);
                    tmax = tmax.max(tilt);
                    fmin = fmin.min(fl);
                    worst = worst.min(if failed { -1.0 } else { dx });
                }
                (worst - 0.02 * (tmax - 15.0).max(0.0) + env("FLIGHT", 0.0) * fmin.min(0.25), worst, tmax, fmin)
            };
            let mut cur = p;
            let mut best = score(&cur);
            println!("start {best:?}");
            let step = env("STEP", 0.1);
            for _ in 0..env("TRIES", 100.0) as usize {
                let q = Params {
                    h0: (cur.h0 * (1.0 + 0.3 * step * rnd())).clamp(0.17, 0.23),
                    reach_f: (cur.reach_f * (1.0 + step * rnd())).clamp(0.0, 0.09),
                    reach_h: (cur.reach_h * (1.0 + step * rnd())).clamp(0.0, 0.09),
                    lift: (cur.lift * (1.0 + step * rnd())).clamp(0.0, 0.08),
                    push: (cur.push * (1.0 + step * rnd())).clamp(0.0, 0.035),
                    ks: cur.ks * (1.0 + step * rnd()),
                    kd: cur.kd * (1.0 + step * rnd()),
                    r: (cur.r * (1.0 + step * rnd())).clamp(0.2, 0.45),
                    f: (cur.f * (1.0 + 0.5 * step * rnd())).clamp(env("FMIN", 1.0), env("FMAX", 3.5)),
                    ..cur
                };
                let s = score(&q);
                if s.0 > best.0 {
                    best = s;
                    cur = q;
                    println!("score {:.3} worst dx={:.3} tilt={:.1} flight={:.2} H0={:.4} RF={:.4} RH={:.4} LIFT={:.4} PUSH={:.4} KS={:.2} KD={:.3} R={:.3} F={:.3} DIR={}", s.0, s.1, s.2, s.3, q.h0, q.reach_f, q.reach_h, q.lift, q.push, q.ks, q.kd, q.r, q.f, q.dir);
                }
            }
        }
        "static" => {
            // from standing, jump to each input of a 5 × 5 lattice and hold it for 3 s
            for j in (0..5).rev() {
                let mut line = String::new();
                for i in 0..5 {
                    let (u, v) = (f64::from(i) / 4.0, f64::from(j) / 4.0);
                    let mut sim = Sim::from_json(&spec(&p)).unwrap();
                    sim.step(90).unwrap();
                    sim.set_input(u, v).unwrap();
                    let mut failed = false;
                    for _ in 0..540 {
                        sim.step(1).unwrap();
                        failed |= sim.failed();
                    }
                    let poses = sim.link_poses();
                    line.push_str(&format!("  ({u:.2},{v:.2}) {} {:+5.1}° {}", if failed { "FAIL" } else { " ok " }, poses[2].to_degrees(), if sim.good() { "good" } else { "    " }));
                }
                println!("{line}");
            }
        }
        "objectives" => {
            // the control objectives' measures after holding (u, v) for 1.5 s: COM x minus the
            // mean x of the near lower legs, and the torso angle
            for &(u, v) in &[(0.0, 0.5), (0.25, 0.5), (0.5, 0.5), (0.75, 0.5), (1.0, 0.5), (0.5, 0.0), (0.5, 0.25), (0.5, 0.75), (0.5, 1.0)] {
                let mut sim = Sim::from_json(&spec(&p)).unwrap();
                sim.set_input(u, v).unwrap();
                sim.step(270).unwrap();
                let poses = sim.link_poses();
                let c = sim.com();
                let near = c.x - 0.5 * (poses[3 * 2] + poses[3 * 6]);
                let all = c.x - 0.25 * (poses[3 * 2] + poses[3 * 4] + poses[3 * 6] + poses[3 * 8]);
                println!("u={u:.2} v={v:.2}: com-near={near:+.4} com-all={all:+.4} torso={:+.2}°", poses[2].to_degrees());
            }
        }
        _ => println!("modes: grid, run, search, random, refine, static, objectives"),
    }
}
