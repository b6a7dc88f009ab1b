// npm run bench:ab -- <dirA> <dirB> [rounds]: two builds of the physics, A and B, timed against
// each other in one process, for a speed-up too small to see between separate runs. Each dir
// holds a wasm-pack output (physics_wasm.js and physics_wasm_bg.wasm), e.g. a copy of
// physics-wasm/pkg made before a change. One JSON line per character: both builds' µs per
// simulated step (CPU time, the median over the rounds), the median of the rounds' ratios A/B
// (above 1: B is faster) with its quartiles, and whether the two give the same state hashes
// over the bench's 25 rollouts.
//
// Why paired: a shared machine's speed drifts by up to 2× within a minute, so two runs of the
// same build one after the other differ by more than most changes. Here every round times A and
// B for 150 ms each, one right after the other (the order alternating), and the ratio of each
// round is taken over the same stretch of time. Two copies of one build measure 1.00–1.01.
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import os from 'node:os';

const [dirA, dirB, roundsArg = '30'] = process.argv.slice(2);
if (!dirA || !dirB) {
  console.error('usage: npm run bench:ab -- <dirA> <dirB> [rounds]  (each dir: physics_wasm.js + physics_wasm_bg.wasm)');
  process.exit(2);
}
const rounds = Number(roundsArg);
if (!Number.isInteger(rounds) || rounds < 2) {
  console.error(`bench:ab: rounds must be an integer ≥ 2, got ${roundsArg}`);
  process.exit(2);
}

/** a build's Sim class; each dir's glue is its own module, so the two instances do not share memory */
async function load(dir) {
  const glue = await import(pathToFileURL(resolve(dir, 'physics_wasm.js')).href);
  await glue.default({ module_or_path: readFileSync(resolve(dir, 'physics_wasm_bg.wasm')) });
  return glue.Sim;
}
const builds = [await load(dirA), await load(dirB)];
const machine = `${os.cpus()[0]?.model ?? 'cpu'} ×${os.cpus().length}, node ${process.version}, load ${os.loadavg().map((l) => l.toFixed(2)).join(' ')}`;
const grid = (k) => [(k % 5) / 4, ((k >> 2) % 5) / 4];
const sorted = (xs) => [...xs].sort((a, b) => a - b);
const quantile = (xs, f) => sorted(xs)[Math.round(f * (xs.length - 1))];

for (const name of ['biped', 'luxo', 'cat']) {
  // as npm run bench: settle 1 s, then restore + a 0.5 s rollout per input
  const sides = builds.map((Sim) => {
    const sim = new Sim(name);
    sim.step(Math.round(1 / sim.dt));
    return { sim, from: sim.snapshot(), k: 0 };
  });
  const hashes = sides.map(({ sim, from }) => Array.from({ length: 25 }, (_, k) => {
    sim.restore(from);
    sim.rollout(...grid(k), 0.5, 12);
    return sim.stateHash();
  }).join());
  /** µs of this process's CPU time per simulated step over `ms` of rollouts */
  const run = (side, ms) => {
    let steps = 0;
    const c0 = process.cpuUsage();
    const t0 = performance.now();
    while (performance.now() - t0 < ms) {
      side.sim.restore(side.from);
      steps += side.sim.rollout(...grid(side.k++), 0.5, 12)[0];
    }
    const c = process.cpuUsage(c0);
    return (c.user + c.system) / steps;
  };
  run(sides[0], 300);
  run(sides[1], 300);
  const a = [], b = [], ratios = [];
  for (let r = 0; r < rounds; r++) {
    const t = [];
    for (const i of r % 2 ? [1, 0] : [0, 1]) t[i] = run(sides[i], 150);
    a.push(t[0]);
    b.push(t[1]);
    ratios.push(t[0] / t[1]);
  }
  sides.forEach(({ sim }) => sim.free());
  console.log(JSON.stringify({
    bench: 'ab', character: name, a: dirA, b: dirB, rounds,
    a_us_per_step_cpu: quantile(a, 0.5), b_us_per_step_cpu: quantile(b, 0.5),
    ratio_a_over_b: quantile(ratios, 0.5), ratio_q25: quantile(ratios, 0.25), ratio_q75: quantile(ratios, 0.75),
    same_results: hashes[0] === hashes[1], machine,
  }));
}
