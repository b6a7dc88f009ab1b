// Feasibility of the paper's §4 balance: each frame, three rollouts at u_c − δ, u_c, u_c + δ;
// interpolate the torso angle at the look-ahead to zero; drive the ankles with that u.
use physics_wasm::sim::Sim;
fn main() {
    let a: Vec<f64> = std::env::args().skip(1).map(|s| s.parse().unwrap()).collect();
    let (uc, delta, look, hz, steps_per_frame, objective) = (a[0], a[1], a[2], a[3], a[4] as u32, a[5] as u32);
    let who = if objective >= 2 { "luxo" } else { "biped" };
    let mut main = Sim::new(who).unwrap();
    let mut worker = Sim::new(who).unwrap();
    let secs = 30.0;
    let frames = (secs / (main.dt() * steps_per_frame as f64)) as u32;
    let mut u = uc;
    let mut sat = 0;
    for f in 0..frames {
        let t = main.time();
        let v = if objective >= 2 { if (t * hz).fract() < 0.6 { 0.0 } else { 1.0 } } else { 0.5 + 0.5 * (2.0 * std::f64::consts::PI * hz * t).cos() };
        let snap = main.snapshot();
        let mut pts = vec![];
        for s in [uc - delta, uc, uc + delta] {
            worker.restore(&snap).unwrap();
            let out = worker.rollout(s, v, look, 0).unwrap();
            let failed = out[1] > 0.0;
            let n = out.len();
            let links = out[3] as usize;
            let fin = &out[n - 3 * links..];
            let m = if objective == 3 {
                let masses = [0.35, 0.12, 0.12, 0.25];
                let mut cx = 0.0; let mut mt = 0.0;
                for i in 0..4 { cx += masses[i] * fin[3 * i]; mt += masses[i]; }
                cx / mt - fin[0]
            } else if objective == 0 || objective == 2 { if objective == 2 { -fin[2] } else { fin[2] } } else {
                // COM x minus feet centre
                let masses = [17.0, 2.8, 1.4, 0.5, 2.8, 1.4, 0.5];
                let mut cx = 0.0; let mut mt = 0.0;
                for i in 0..7 { cx += masses[i] * fin[3 * i]; mt += masses[i]; }
                cx / mt - 0.5 * (fin[9] + fin[18]) - 0.01
            };
            if !failed { pts.push((s, m)); }
        }
        // want m = 0; torso angle decreases (leans forward) as u grows
        let mut chosen = None;
        for w in pts.windows(2) {
            let ((u0, m0), (u1, m1)) = (w[0], w[1]);
            if (m0 <= 0.0 && m1 >= 0.0) || (m0 >= 0.0 && m1 <= 0.0) {
                chosen = Some(if m1 == m0 { u0 } else { u0 + (0.0 - m0) * (u1 - u0) / (m1 - m0) });
                break;
            }
        }
        match chosen {
            Some(x) => u = x,
            None => { sat += 1; if let Some(b) = pts.iter().min_by(|a, b| a.1.abs().partial_cmp(&b.1.abs()).unwrap()) { u = b.0; } }
        }
        main.set_input(u, v).unwrap();
        main.step(steps_per_frame).unwrap();
        if main.failed() { println!("FAILED at {:.2}s (frame {f}, saturated frames {sat})", main.time()); return; }
    }
    println!("survived {secs}s, saturated frames {sat}");
}
