// npm run bench: the physics core in wasm under Node, one JSON line per measurement.
// Step cost, rollout throughput (restore, then 0.5 s with targets recomputed every step,
// repeated ≥ 3 s), snapshot and restore cost and size, for every character. The rollout line also
// gives throughput per second of this process's own CPU time, which a machine shared with other
// jobs disturbs far less than wall time. GLIMPSE_WASM=path benches another build of the same crate
// (the wasm before wasm-opt, say).
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import os from 'node:os';
import init, { Sim } from '../physics-wasm/pkg/physics_wasm.js';

const wasm = readFileSync(process.env.GLIMPSE_WASM || fileURLToPath(new URL('../physics-wasm/pkg/physics_wasm_bg.wasm', import.meta.url)));
await init({ module_or_path: wasm });

const machine = `${os.cpus()[0]?.model ?? 'cpu'} ×${os.cpus().length}, node ${process.version}`;
const emit = (o) => console.log(JSON.stringify({ ...o, machine }));
const now = () => performance.now() / 1000;

/** runs fn repeatedly for at least `seconds`, returns [iterations, wall seconds] */
function timed(fn, seconds) {
  let n = 0;
  const t0 = now();
  let t = t0;
  while (t - t0 < seconds) {
    fn();
    n++;
    t = now();
  }
  return [n, t - t0];
}

for (const name of Sim.characters()) {
  const sim = new Sim(name);
  // a moving input so the character is doing something, not resting
  const start = sim.snapshot();
  let phase = 0;
  const [stepBatches, stepWall] = timed(() => {
    phase += 0.01;
    sim.setInput(0.5 + 0.4 * Math.sin(phase), 0.5 + 0.4 * Math.cos(phase * 0.7));
    try { sim.step(100); } catch { sim.restore(start); }
  }, 2);
  const steps = stepBatches * 100;
  emit({ bench: 'step', character: name, dt: sim.dt, us_per_step: (stepWall * 1e6) / steps, sim_seconds_per_wall_second: (steps * sim.dt) / stepWall });

  sim.restore(start);
  sim.step(Math.round(1 / sim.dt));
  const from = sim.snapshot();
  const rolloutSteps = Math.round(0.5 / sim.dt);
  let k = 0;
  // the steps actually simulated: a rollout stops at a failure, and its header says where
  // (raw[0], steps taken), so one that fell early does not count as the full 0.5 s
  let simulated = 0;
  let stoppedEarly = 0;
  const cpu0 = process.cpuUsage();
  const [rollouts, rolloutWall] = timed(() => {
    sim.restore(from);
    const u = (k % 5) / 4, v = ((k >> 2) % 5) / 4;
    k++;
    // the worker's path: rollout() re-evaluates the mapping every step, strobe every 12 steps
    const raw = sim.rollout(u, v, 0.5, 12);
    simulated += raw[0];
    if (raw[0] < rolloutSteps) stoppedEarly++;
  }, 3);
  const cpu = process.cpuUsage(cpu0);
  const cpuSeconds = (cpu.user + cpu.system) / 1e6;
  emit({ bench: 'rollout', character: name, seconds_each: 0.5, steps_each: rolloutSteps, rollouts, stopped_early: stoppedEarly, steps_simulated: simulated, rollouts_per_second: rollouts / rolloutWall, sim_seconds_per_wall_second: (simulated * sim.dt) / rolloutWall, sim_seconds_per_cpu_second: (simulated * sim.dt) / cpuSeconds });

  let snap;
  const [snaps, snapWall] = timed(() => { snap = sim.snapshot(); }, 1);
  emit({ bench: 'snapshot', character: name, bytes: snap.length, us_each: (snapWall * 1e6) / snaps });
  const [restores, restoreWall] = timed(() => { sim.restore(snap); }, 1);
  emit({ bench: 'restore', character: name, bytes: snap.length, us_each: (restoreWall * 1e6) / restores });
  sim.free();
}
