// The embedded cat under a circling input, as tests/cat.rs scripts it: prints the COM, the torso
// tilt and which paws are down (F fore, H hind, . in the air) ten times a second, then a summary.
//   cargo run --release --example cat_bound -- [mapping] [hz] [radius] [seconds] [cw|ccw]
use physics_wasm::sim::Sim;
fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let mapping = a.first().map(String::as_str).unwrap_or("bound");
    let hz: f64 = a.get(1).and_then(|s| s.parse().ok()).unwrap_or(3.0);
    let radius: f64 = a.get(2).and_then(|s| s.parse().ok()).unwrap_or(0.45);
    let secs: f64 = a.get(3).and_then(|s| s.parse().ok()).unwrap_or(3.0);
    let turn = if a.get(4).map(String::as_str) == Some("ccw") { 1.0 } else { -1.0 };
    let mut sim = Sim::new("cat").unwrap();
    sim.set_mapping(mapping).unwrap();
    sim.step((0.5 / sim.dt()).round() as u32).unwrap();
    let x0 = sim.com().x;
    let paws: Vec<usize> = ["pawFL", "pawFR", "pawHL", "pawHR"].iter().map(|n| sim.model.contacts.iter().position(|c| &c.name == n).unwrap()).collect();
    let n = (secs / sim.dt()).round() as u32;
    let (mut flight, mut fore, mut hind, mut tilt, mut length_at) = (0u32, 0u32, 0u32, 0f64, None);
    for k in 0..n {
        let t = f64::from(k) * sim.dt();
        let ph = std::f64::consts::TAU * hz * t;
        sim.set_input(0.5 + radius * libm::cos(ph), 0.5 + turn * radius * libm::sin(ph)).unwrap();
        sim.step(1).unwrap();
        let down: Vec<bool> = paws.iter().map(|&c| sim.state.contact_active[c] != 0.0).collect();
        let (f, h) = (down[0] || down[1], down[2] || down[3]);
        match (f, h) {
            (false, false) => flight += 1,
            (true, false) => fore += 1,
            (false, true) => hind += 1,
            _ => {}
        }
        let p = sim.link_poses();
        tilt = tilt.max(p[2].abs());
        let dx = sim.com().x - x0;
        if length_at.is_none() && dx.abs() >= 0.4 {
            length_at = Some(t + sim.dt());
        }
        if (k + 1) % 18 == 0 {
            println!("t={:.2} com x {:+.3} y {:.3} tilt {:+5.1}° paws {}{}", t + sim.dt(), dx, sim.com().y, p[2].to_degrees(), if f { 'F' } else { '.' }, if h { 'H' } else { '.' });
        }
        if sim.failed() {
            println!("FAILED at t={:.2}", t + sim.dt());
            break;
        }
    }
    let share = |c: u32| 100.0 * f64::from(c) / f64::from(n);
    println!(
        "{mapping} {hz} Hz r={radius} {}: travelled {:+.3} m in {secs} s ({:.2} m/s); one body length (0.4 m) at {}; max tilt {:.1}°; flight {:.0} %, fore only {:.0} %, hind only {:.0} %",
        if turn < 0.0 { "clockwise" } else { "anticlockwise" },
        sim.com().x - x0,
        (sim.com().x - x0) / secs,
        length_at.map_or("never".to_string(), |t| format!("{t:.2} s")),
        tilt.to_degrees(),
        share(flight),
        share(fore),
        share(hind)
    );
}
