// npm run bench:fidelity: Glimpse's physics against MuJoCo (mujoco-js, the official wasm
// bindings), one JSON line per measurement (docs/fidelity.md has the table and what differs).
//  - pendulum: a passive double pendulum (two 1 kg, 0.5 m rods, 60°/30° relative, fixed pivot).
//    The reference is MuJoCo's RK4 at 1/11520 s; ours runs at the product's dt, 1/180 s. The
//    worst angle deviation over 2 s, and the energy drift over 10 s (ours at 1/180 s, MuJoCo at
//    its defaults: Euler, 2 ms).
//  - block: the support block dropped from 0.3 m, touching down at 12 phases of the step: peak
//    depth and restitution (mean, spread), and the same contact model at a fine step.
//  - throughput: rollouts (restore, then 0.5 s with a held input; the steps actually simulated)
//    of the biped and Luxo, against MuJoCo-wasm stepping an equivalent model (same links, masses,
//    inertias, hinges, limits, PD drives and contact points, built from the character's JSON) at
//    its default 2 ms step, in the same run: six alternating rounds of each, ≥ 3 s in all per
//    side, and the median of the rounds' ratios per CPU second.
// FIDELITY_SECONDS=s changes the ≥ 3 s of each side's throughput measurement. GLIMPSE_WASM=path measures
// another build of the same crate (an older one, say, against MuJoCo in the same session).
// GLIMPSE_ALSO=dir adds a third side to the throughput rounds: the wasm-pack output in dir (its
// own JS glue and physics_wasm_bg.wasm), e.g. an older commit's build whose glue differs from
// today's; it is reported as `also`, with its own median ratio to MuJoCo.
import { existsSync, readFileSync, realpathSync } from 'node:fs';
import { fileURLToPath, pathToFileURL } from 'node:url';
import os from 'node:os';
import loadMujoco from 'mujoco-js';
import init, { Sim } from '../physics-wasm/pkg/physics_wasm.js';

const wasm = readFileSync(process.env.GLIMPSE_WASM || fileURLToPath(new URL('../physics-wasm/pkg/physics_wasm_bg.wasm', import.meta.url)));
await init({ module_or_path: wasm });
const mj = await loadMujoco();
const also = process.env.GLIMPSE_ALSO ? await loadAlso(process.env.GLIMPSE_ALSO) : null;
/** another build's Sim class, with its own glue (dir is a wasm-pack `pkg`) */
async function loadAlso(dir) {
  // the same glue file is the same module instance, already initialised with the current build:
  // the third side would silently time the current build twice
  const ownGlue = fileURLToPath(new URL('../physics-wasm/pkg/physics_wasm.js', import.meta.url));
  if (existsSync(`${dir}/physics_wasm.js`) && realpathSync(`${dir}/physics_wasm.js`) === realpathSync(ownGlue)) {
    throw new Error(`GLIMPSE_ALSO=${dir} is the current build's own pkg directory: its glue is already loaded with the current build, so the third side would time that build again; name another build's pkg directory`);
  }
  try {
    const glue = await import(pathToFileURL(`${dir}/physics_wasm.js`).href);
    await glue.default({ module_or_path: readFileSync(`${dir}/physics_wasm_bg.wasm`) });
    return glue.Sim;
  } catch (e) {
    throw new Error(`GLIMPSE_ALSO=${dir}: not a loadable wasm-pack build (physics_wasm.js and physics_wasm_bg.wasm): ${e.message}`);
  }
}
mj.FS.mkdir('/fidelity');
mj.FS.mount(mj.MEMFS, { root: '.' }, '/fidelity');

const machine = `${os.cpus()[0]?.model ?? 'cpu'} ×${os.cpus().length}, node ${process.version}, load ${os.loadavg().map((l) => l.toFixed(2)).join(' ')}`;
const emit = (o) => console.log(JSON.stringify({ ...o, machine }));
const now = () => performance.now() / 1000;
const DT = 1 / 180;
const deg = (r) => (r * 180) / Math.PI;
const spread = (xs) => {
  const mean = xs.reduce((a, b) => a + b, 0) / xs.length;
  const lo = Math.min(...xs), hi = Math.max(...xs);
  return { mean, min: lo, max: hi, spread_pct: (100 * Math.max(hi - mean, mean - lo)) / mean };
};

let files = 0;
/** an MJCF string → [model, data] */
function mujoco(xml) {
  const path = `/fidelity/m${files++}.xml`;
  mj.FS.writeFile(path, xml);
  const model = mj.MjModel.loadFromXML(path);
  const data = new mj.MjData(model);
  return [model, data];
}
const free = (...objs) => objs.forEach((o) => o.delete());

// ---------------------------------------------------------------- the double pendulum
const ROD_I = 1 / 48; // m L² / 12
function pendulumJson(dt, a, b) {
  const rod = (name) => ({ name, mass: 1, inertia: ROD_I });
  const joint = (name, parent, child, y) => ({ name, parent, child, parentAnchor: [0, y], childAnchor: [0, 0.25], minDeg: -1e5, maxDeg: 1e5, ks: 0, kd: 0, torqueLimit: 1 });
  return JSON.stringify({
    name: 'double-pendulum', dt, gravity: [0, -9.81],
    root: { link: 'pivot', position: [0, 2], angleDeg: 0, floating: false },
    links: [{ name: 'pivot', mass: 1, inertia: 0.01 }, rod('upper'), rod('lower')],
    joints: [joint('a', 'pivot', 'upper', 0), joint('b', 'upper', 'lower', -0.25)],
    contacts: [], ground: { kn: 1000, cn: 0, kt: 1000, ct: 0, mu: 1 }, jointLimits: { ks: 0, kd: 0 },
    initialDeg: [a, b], mappings: [{ name: 'hold', nu: 1, nv: 1, posesDeg: [[[0, 0]]] }],
  });
}
// The plane of motion is MuJoCo's x–z; a hinge about −y turns counter-clockwise in it, as ours do.
function pendulumXml(timestep, integrator) {
  const inertial = `<inertial pos="0 0 -0.25" mass="1" diaginertia="${ROD_I} ${ROD_I} ${ROD_I}"/>`;
  return `<mujoco model="double pendulum"><compiler angle="radian"/>
  <option timestep="${timestep}" integrator="${integrator}" gravity="0 0 -9.81"><flag contact="disable" energy="enable"/></option>
  <worldbody><body name="upper" pos="0 0 2"><joint name="a" type="hinge" axis="0 -1 0"/>${inertial}
    <body name="lower" pos="0 0 -0.5"><joint name="b" type="hinge" axis="0 -1 0"/>${inertial}</body>
  </body></worldbody></mujoco>`;
}
/** MuJoCo's pendulum from 60°/30°: stepped, with `sample(t, φ1, φ2, energy)` every `every` steps */
function mujocoPendulum(timestep, integrator, seconds, every, sample) {
  const [m, d] = mujoco(pendulumXml(timestep, integrator));
  const energy = () => { mj.mj_forward(m, d); const e = d.energy; return e[0] + e[1]; };
  const rest = energy();
  d.qpos[0] = Math.PI / 3; d.qpos[1] = Math.PI / 6;
  const e0 = energy();
  const n = Math.round(seconds / timestep);
  for (let k = 1; k <= n; k++) {
    mj.mj_step(m, d);
    if (k % every === 0) {
      const q = d.qpos;
      sample(k * timestep, q[0], q[0] + q[1], energy, e0);
    }
  }
  free(d, m);
  return { e0, swing: e0 - rest };
}
/** the compound double pendulum's equations (as physics-wasm/tests/fidelity.rs has them), by RK4 */
function analyticPendulum(h, steps, every, sample) {
  const [m, l, g] = [1, 0.5, 9.81];
  const f = ([a, b, da, db]) => {
    const m11 = (4 / 3) * m * l * l, m22 = (m * l * l) / 3, m12 = 0.5 * m * l * l * Math.cos(a - b);
    const r1 = -0.5 * m * l * l * Math.sin(a - b) * db * db - 1.5 * m * g * l * Math.sin(a);
    const r2 = 0.5 * m * l * l * Math.sin(a - b) * da * da - 0.5 * m * g * l * Math.sin(b);
    const det = m11 * m22 - m12 * m12;
    return [da, db, (m22 * r1 - m12 * r2) / det, (m11 * r2 - m12 * r1) / det];
  };
  let y = [Math.PI / 3, Math.PI / 2, 0, 0];
  const add = (y, k, s) => y.map((v, i) => v + s * k[i]);
  for (let k = 1; k <= steps; k++) {
    const k1 = f(y), k2 = f(add(y, k1, h / 2)), k3 = f(add(y, k2, h / 2)), k4 = f(add(y, k3, h));
    y = y.map((v, i) => v + (h / 6) * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]));
    if (k % every === 0) sample(y[0], y[1]);
  }
}

{
  const FINE = 64; // 1/11520 s = (1/180 s) / 64
  const reference = [];
  mujocoPendulum(DT / FINE, 'RK4', 2, FINE, (_t, a, b) => reference.push([a, b]));
  // the reference against the equations: checks the MJCF is the same pendulum
  let refVsEquations = 0, i = 0;
  analyticPendulum(DT / FINE, 2 * 180 * FINE, FINE, (a, b) => {
    refVsEquations = Math.max(refVsEquations, Math.abs(a - reference[i][0]), Math.abs(b - reference[i][1]));
    i++;
  });
  const sim = Sim.fromJson(pendulumJson(DT, 60, 30));
  let ours = 0;
  for (const [a, b] of reference) {
    sim.step(1);
    const p = sim.linkPoses();
    ours = Math.max(ours, Math.abs(p[5] - a), Math.abs(p[8] - b));
  }
  sim.free();
  // MuJoCo's own RK4 at the product's dt, for scale
  let mjAtDt = 0; i = 0;
  mujocoPendulum(DT, 'RK4', 2, 1, (_t, a, b) => { mjAtDt = Math.max(mjAtDt, Math.abs(a - reference[i][0]), Math.abs(b - reference[i][1])); i++; });
  emit({ bench: 'pendulum-angle', seconds: 2, reference: 'MuJoCo RK4 at 1/11520 s', ours_dt: DT, ours_max_deviation_deg: deg(ours), mujoco_rk4_at_ours_dt_max_deviation_deg: deg(mjAtDt), reference_vs_equations_deg: deg(refVsEquations) });
}

{
  const rest = Sim.fromJson(pendulumJson(DT, 0, 0));
  const sim = Sim.fromJson(pendulumJson(DT, 60, 30));
  const e0 = sim.energy(), swing = e0 - rest.energy();
  let worst = 0;
  for (let k = 0; k < 1800; k++) { sim.step(1); worst = Math.max(worst, Math.abs(sim.energy() - e0)); }
  sim.free(); rest.free();
  const drift = (timestep, integrator) => {
    let w = 0;
    const { swing } = mujocoPendulum(timestep, integrator, 10, 1, (_t, _a, _b, e, e0) => { w = Math.max(w, Math.abs(e() - e0)); });
    return (100 * w) / swing;
  };
  emit({ bench: 'pendulum-energy', seconds: 10, swing_energy_j: swing, ours_dt: DT, ours_max_drift_pct: (100 * worst) / swing, mujoco_default_euler_2ms_max_drift_pct: drift(0.002, 'Euler'), mujoco_rk4_2ms_max_drift_pct: drift(0.002, 'RK4'), mujoco_rk4_at_ours_dt_max_drift_pct: drift(DT, 'RK4') });
}

// ---------------------------------------------------------------- the block drop
// the support block of physics-wasm/tests/support.rs: 2 kg, 0.3 × 0.04 m, three contact points
function blockJson(dt) {
  return JSON.stringify({
    name: 'block', dt, gravity: [0, -9.81],
    root: { link: 'block', position: [0, 0.02], angleDeg: 0, floating: true },
    links: [{ name: 'block', mass: 2, inertia: 0.0168 }], joints: [],
    contacts: [{ name: 'left', link: 'block', point: [-0.15, -0.02] }, { name: 'middle', link: 'block', point: [0, -0.02] }, { name: 'right', link: 'block', point: [0.15, -0.02] }],
    ground: { kn: 20000, cn: 200, kt: 20000, ct: 200, mu: 1 }, jointLimits: { ks: 0, kd: 0 },
    initialDeg: [], mappings: [{ name: 'none', nu: 1, nv: 1, posesDeg: [[[]]] }],
  });
}
/** dropped flat from `height` (underside above the ground): [deepest, restitution], as fidelity.rs */
function blockDrop(dt, height) {
  const sim = Sim.fromJson(blockJson(dt));
  sim.placeCom(0, height + 0.02);
  const vIn = Math.sqrt(2 * 9.81 * height);
  let deepest = 0, apex = 0, touched = false;
  const n = Math.round(0.6 / dt);
  for (let k = 0; k < n; k++) {
    sim.step(1);
    const depth = 0.02 - sim.com()[1];
    if (depth > 0) { touched = true; deepest = Math.max(deepest, depth); }
    if (touched) apex = Math.max(apex, -depth);
  }
  sim.free();
  // lift-off where kn·d − cn·ẏ reaches 0, at d = (cn/kn)·v; the apex is v²/2g above it
  const [g, tau] = [9.81, 200 / 20000];
  const vOut = g * (tau + Math.sqrt(Math.max(0, tau * tau + (2 * apex) / g)));
  return [deepest, vOut / vIn];
}
{
  const t0 = Math.sqrt((2 * 0.3) / 9.81);
  const drops = Array.from({ length: 12 }, (_, k) => { const t = t0 + (k * DT) / 12; return blockDrop(DT, 0.5 * 9.81 * t * t); });
  const [fineDepth, fineBounce] = blockDrop(DT / 64, 0.3);
  const depth = spread(drops.map((d) => d[0] * 1e3)), bounce = spread(drops.map((d) => d[1]));
  emit({ bench: 'block-drop', height_m: 0.3, phases: 12, ours_dt: DT, depth_mm: depth, restitution: bounce, same_model_at_dt_over_64: { depth_mm: fineDepth * 1e3, restitution: fineBounce } });
}

// ---------------------------------------------------------------- throughput
/** an MJCF planar chain from a character's JSON: bodies at their COMs, hinges about −y at the
 *  joint points, the floating root on x and z slides and a hinge; PD drives as `general`
 *  actuators (force = ks(target − q) − kd·q̇, clamped to the torque limit); contact points as
 *  2 mm spheres against a plane, with the character's friction. */
function characterXml(spec, timestep) {
  const r2 = (v) => `${v[0]} 0 ${v[1]}`;
  const children = new Map();
  spec.joints.forEach((j) => children.set(j.parent, [...(children.get(j.parent) ?? []), j]));
  const inertial = (l) => `<inertial pos="0 0 0" mass="${l.mass}" diaginertia="${l.inertia} ${l.inertia} ${l.inertia}"/>`;
  const points = (name) => spec.contacts.filter((c) => c.link === name)
    .map((c) => `<geom type="sphere" size="0.002" pos="${r2(c.point)}" contype="1" conaffinity="0" friction="${spec.ground.mu} 0.005 0.0001"/>`).join('');
  const link = (name) => spec.links.find((l) => l.name === name);
  const body = (j) => {
    const pos = [j.parentAnchor[0] - j.childAnchor[0], j.parentAnchor[1] - j.childAnchor[1]];
    const range = `range="${(j.minDeg * Math.PI) / 180} ${(j.maxDeg * Math.PI) / 180}" limited="true"`;
    return `<body name="${j.child}" pos="${r2(pos)}"><joint name="${j.name}" type="hinge" axis="0 -1 0" pos="${r2(j.childAnchor)}" ${range}/>${inertial(link(j.child))}${points(j.child)}${(children.get(j.child) ?? []).map(body).join('')}</body>`;
  };
  const root = link(spec.root.link);
  const p = spec.root.position;
  const rootJoints = spec.root.floating
    ? '<joint name="rx" type="slide" axis="1 0 0"/><joint name="rz" type="slide" axis="0 0 1"/><joint name="ra" type="hinge" axis="0 -1 0"/>'
    : '';
  const actuators = spec.joints.map((j) => `<general joint="${j.name}" gainprm="${j.ks}" biastype="affine" biasprm="0 ${-j.ks} ${-j.kd}" forcelimited="true" forcerange="${-j.torqueLimit} ${j.torqueLimit}"/>`).join('');
  return `<mujoco model="${spec.name}"><compiler angle="radian"/>
  <option timestep="${timestep}" gravity="${spec.gravity[0]} 0 ${spec.gravity[1]}"/>
  <worldbody><geom type="plane" size="50 50 0.1" contype="0" conaffinity="1" friction="${spec.ground.mu} 0.005 0.0001"/>
    <body name="${root.name}" pos="${spec.root.floating ? '0 0 0' : r2(p)}">${rootJoints}${inertial(root)}${points(root.name)}${(children.get(root.name) ?? []).map(body).join('')}</body>
  </worldbody><actuator>${actuators}</actuator></mujoco>`;
}

const seconds = Number(process.env.FIDELITY_SECONDS ?? 3);
// The two are timed in alternating rounds, not one after the other: a shared machine's speed
// drifts by up to 2× within a minute, and a drift between two back-to-back runs would land in
// the ratio. Each round's ratio is taken over the same stretch of time; the median is reported.
const ROUNDS = 6;
/** runs fn repeatedly for at least `s` seconds; returns [wall seconds, CPU seconds of this process] */
function timed(fn, s) {
  const c0 = process.cpuUsage();
  const t0 = now();
  let t = t0;
  while (t - t0 < s) { fn(); t = now(); }
  const c = process.cpuUsage(c0);
  return [t - t0, (c.user + c.system) / 1e6];
}
const median = (xs) => { const s = [...xs].sort((a, b) => a - b); const m = s.length >> 1; return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2; };
const grid = (k) => [(k % 5) / 4, ((k >> 2) % 5) / 4];

/** a side of the comparison: `run()` does one rollout and returns the steps it simulated; the
 *  totals and each round's sim-s per CPU-s are kept */
function side(dt, run) {
  return { dt, run, steps: 0, rollouts: 0, wall: 0, cpu: 0, rounds: [] };
}
function round(x) {
  let steps = 0;
  const [wall, cpu] = timed(() => { steps += x.run(); x.rollouts++; }, seconds / ROUNDS);
  x.steps += steps; x.wall += wall; x.cpu += cpu;
  x.rounds.push((steps * x.dt) / cpu);
}

/** a Glimpse side from a build's Sim class: settled 1 s, then restore + a 0.5 s rollout per input;
 *  returns the sim, its settled snapshot, the side and a count of the rollouts that stopped early */
function rollouts(S, name) {
  const sim = new S(name);
  sim.step(Math.round(1 / sim.dt));
  const from = sim.snapshot();
  let k = 0;
  const early = { count: 0 };
  const x = side(sim.dt, () => {
    sim.restore(from);
    const [u, v] = grid(k++);
    const raw = sim.rollout(u, v, 0.5, 12);
    if (raw[0] < 90) early.count++;
    return raw[0];
  });
  return { sim, from, side: x, early };
}

for (const name of ['biped', 'luxo']) {
  const spec = JSON.parse(Sim.characterSpec(name));
  // ours, as npm run bench measures it: settle 1 s, then restore + a 0.5 s rollout per input
  const { sim, from, side: ours, early: stoppedEarly } = rollouts(Sim, name);
  const settledPoses = sim.linkPoses(), settledJoints = sim.jointAngles();
  const { sim: alsoSim, side: alsoSide } = also ? rollouts(also, name) : {};
  // each input's PD targets, for MuJoCo's drives
  const targets = Array.from({ length: 25 }, (_, i) => { sim.restore(from); sim.setInput(...grid(i)); return [...sim.targets()]; });
  sim.restore(from);

  // MuJoCo: the same pose, settled 1 s under its own contact, then restore + 0.5 s per input
  const [m, d] = mujoco(characterXml(spec, 0.002));
  const dof = spec.joints.length;
  const q0 = spec.root.floating ? [settledPoses[0], settledPoses[1], settledPoses[2], ...settledJoints] : [...settledJoints];
  q0.forEach((q, i) => { d.qpos[i] = q; });
  const neutral = new Sim(name); const neutralTargets = [...neutral.targets()]; neutral.free();
  neutralTargets.forEach((t, i) => { d.ctrl[i] = t; });
  const dt = m.opt.timestep, steps = Math.round(0.5 / dt);
  for (let s = 0; s < Math.round(1 / dt); s++) mj.mj_step(m, d);
  const qpos = Float64Array.from(d.qpos), qvel = Float64Array.from(d.qvel), time = d.time;
  const settledHeight = spec.root.floating ? d.qpos[1] : null;
  const contactsSettled = d.ncon;
  let j = 0;
  const theirs = side(dt, () => {
    d.qpos.set(qpos); d.qvel.set(qvel); d.time = time;
    d.ctrl.set(targets[j++ % 25]);
    for (let s = 0; s < steps; s++) mj.mj_step(m, d);
    return steps;
  });
  // each round runs every side once, the order rotating, so that none always follows the same one
  const sides = [ours, theirs, ...(alsoSide ? [alsoSide] : [])];
  for (let r = 0; r < ROUNDS; r++) {
    for (let i = 0; i < sides.length; i++) round(sides[(r + i) % sides.length]);
  }
  const finite = Array.from(d.qpos).every(Number.isFinite);
  sim.free();
  alsoSim?.free();
  free(d, m);
  /** a Glimpse side's ratio to MuJoCo in each round */
  const ratiosOf = (x) => x.rounds.map((o, r) => o / theirs.rounds[r]);
  const ratios = ratiosOf(ours);
  const figures = (x) => ({ rollouts: x.rollouts, steps_simulated: x.steps, sim_seconds_per_wall_second: (x.steps * x.dt) / x.wall, sim_seconds_per_cpu_second: (x.steps * x.dt) / x.cpu, us_per_step_cpu: (x.cpu * 1e6) / x.steps, rounds_sim_seconds_per_cpu_second: x.rounds.map(Math.round) });
  const ratioCpu = median(ratios);
  emit({
    bench: 'throughput', character: name, links: spec.links.length, joints: dof, contact_points: spec.contacts.length,
    ours: { dt: 1 / 180, settled_root_height_m: spec.root.floating ? settledPoses[1] : null, stopped_early: stoppedEarly.count, ...figures(ours) },
    mujoco: { timestep: dt, integrator: 'Euler', ...figures(theirs), settled_root_height_m: settledHeight, contacts_when_settled: contactsSettled, finite, version: mj.mj_version() },
    rounds: ROUNDS, ratio_cpu: ratioCpu, ratio_cpu_rounds: { min: Math.min(...ratios), max: Math.max(...ratios) },
    ratio_wall_totals: ((ours.steps * ours.dt) / ours.wall) / ((theirs.steps * theirs.dt) / theirs.wall),
    at_least_10x: ratioCpu >= 10,
    ...(alsoSide && { also: { build: process.env.GLIMPSE_ALSO, dt: alsoSide.dt, ratio_cpu: median(ratiosOf(alsoSide)), ...figures(alsoSide) } }),
  });
}
mj.FS.unmount('/fidelity');
