// Automatic control on the simulation's clock, through the code the page runs (LiveLoop on the real
// RolloutPool, the worker's own rollouts, the real wasm): the input at every step is a function of
// the performance alone, so a fast machine, a slow uneven one and the manual clock all reach the
// same state, bit for bit; and the paper's tasks (the biped's 0.5 Hz squat, Luxo's pumped hops
// off-centre) stay up with it and fall without it.
import { afterEach, beforeAll, describe, expect, it } from 'vitest';
import { decode, encode, replay } from '../web/core/recording';
import { mulberry32 as random } from '../web/core/recording/random';
import { Sim } from '../web/physics';
import { CONTROL_PERIOD_SECONDS } from '../web/core/step-gate';
import { compiledPhysics } from './support/delayed-workers';
import { liveRig, type LiveRig, type RigOptions } from './support/live-harness';
import { loadWasm } from './support/wasm';

let module: WebAssembly.Module;
const rigs: LiveRig[] = [];
beforeAll(async () => {
  await loadWasm();
  module = await compiledPhysics();
});
afterEach(() => {
  for (const r of rigs.splice(0)) r.dispose();
});

const rig = async (o: RigOptions) => {
  const r = await liveRig(module, o);
  rigs.push(r);
  return r;
};

/** The paper's task: the performer moves only vertically, crouch ↔ stand at 0.5 Hz. */
export const squat = (t: number) => ({ u: 0.5, v: 0.5 + 0.5 * Math.cos(2 * Math.PI * 0.5 * t) });
/** Luxo hopping in place off centre: crouch for 60 % of each 0.6 Hz cycle, extend for the rest. */
export const pump = (u: number) => (t: number) => ({ u, v: (t * 0.6) % 1 < 0.6 ? 0 : 1 });

/** Frames at the fake 60 Hz clock until the session pauses itself (pauseAtStep) or fails. */
async function liveUntilPaused(r: LiveRig, maxFrames: number): Promise<{ frames: number; slowest: number }> {
  let frames = 0;
  let slowest = r.session.tempo;
  while (!r.session.paused && !r.session.sim.failed() && frames < maxFrames) {
    await r.frame();
    frames++;
    slowest = Math.min(slowest, r.session.runningTempo);
  }
  return { frames, slowest };
}

describe('automatic control waits for the predictions of the state it acts on', () => {
  it('control points come every 1/60 s of simulated time, each applying an input chosen from the predictions of the point before', async () => {
    const r = await rig({ character: 'biped', objective: 'balance', script: squat, tempo: 1 });
    const period = Math.round(CONTROL_PERIOD_SECONDS / r.session.sim.dt);
    expect(period).toBe(3);
    await r.advance({ seconds: 1 });
    const events = r.session.timeline.recording().events.filter((e) => e.kind === 'input');
    // one automatic input per control point (an unchanged input is not recorded again)
    expect(events.every((e) => e.kind === 'input' && e.auto && e.step % period === 0)).toBe(true);
    expect(events.length).toBeGreaterThan(0.8 * (180 / period));
    // the sets it asks are of control points' states, one period before the last one applied
    const shown = r.driver.displayed()!;
    expect(shown.source.steps % period).toBe(0);
    expect(shown.source.steps).toBeGreaterThanOrEqual(r.session.sim.stepCount() - 2 * period);
    expect(r.live.gate.chosen).not.toBeNull();
  });

  it('the biped squat reaches the same state with instant answers, uneven slow ones, and live frames that drop what the gate held', async () => {
    const steps = 1800; // 10 s
    const fast = await rig({ character: 'biped', objective: 'balance', script: squat, tempo: 1 });
    await fast.advance({ steps });
    const hash = fast.session.sim.stateHash();
    expect(fast.session.sim.failed()).toBe(false);

    const rand = random(11);
    const slow = await rig({ character: 'biped', objective: 'balance', script: squat, tempo: 1, delay: () => Math.floor(rand() * 4) });
    const a = await slow.advance({ steps });
    expect(a.waits).toBeGreaterThan(100);
    expect(slow.session.sim.stateHash()).toBe(hash);

    // live frames at 60 Hz, answers 0–2 frames late: the gate holds, frames drop their steps,
    // adaptive tempo slows the simulation down; the state at step 1800 is the same
    const rand2 = random(12);
    const live = await rig({ character: 'biped', objective: 'balance', script: squat, tempo: 1, delay: () => Math.floor(rand2() * 3) });
    live.session.stepper.pauseAtStep(steps);
    const run = await liveUntilPaused(live, 20_000);
    expect(live.session.sim.stepCount()).toBe(steps);
    expect(live.session.sim.stateHash()).toBe(hash);
    expect(run.slowest).toBeLessThan(1);
    // and the take, performed at whatever tempo adaptive tempo ran it, replays to it exactly,
    // also through the link's codec
    const rec = await decode(await encode(live.session.timeline.recording()));
    expect(rec.finalHash).toBe(hash);
    const sim = new Sim('biped');
    try {
      expect(replay(rec, sim)).toMatchObject({ matched: true, hash });
    } finally {
      sim.free();
    }
    expect(live.stopped).toEqual([]);
  }, 120_000);
});

describe('the paper\'s tasks, with and without automatic control', () => {
  it('the biped\'s 0.5 Hz squat stays up for 30 s with balance, and falls without it', async () => {
    const on = await rig({ character: 'biped', objective: 'balance', script: squat, tempo: 1 });
    await on.advance({ seconds: 30 });
    expect(on.session.sim.failed()).toBe(false);
    // it really steers: the automatic u moves about, and mostly finds a bracket
    const us = on.session.timeline.recording().events.flatMap((e) => (e.kind === 'input' ? [e.u] : []));
    expect(Math.max(...us) - Math.min(...us)).toBeGreaterThan(0.1);

    const off = await rig({ character: 'biped', objective: null, script: squat, tempo: 1 });
    await expect(off.advance({ seconds: 30 })).resolves.toBeDefined();
    expect(off.session.sim.failed()).toBe(true);
  }, 120_000);

  // up to u ≈ 0.62: past it the landings, whose bounce now is the fine step's (docs/fidelity.md), outrun the balance
  for (const u of [0.55, 0.6]) {
    it(`Luxo pumping hops at u = ${u} keeps hopping for 30 s with balance, and falls without it`, async () => {
      const on = await rig({ character: 'luxo', objective: 'balance', script: pump(u), tempo: 1 });
      await on.advance({ seconds: 30 });
      expect(on.session.sim.failed()).toBe(false);
      const off = await rig({ character: 'luxo', objective: null, script: pump(u), tempo: 1 });
      await off.advance({ seconds: 30 });
      expect(off.session.sim.failed()).toBe(true);
    }, 120_000);
  }
});

describe('when the workers fail', () => {
  it('a crashed answer is asked again; the state is the same as without the crash', async () => {
    const clean = await rig({ character: 'biped', objective: 'balance', script: squat, tempo: 1 });
    await clean.advance({ steps: 300 });
    const crashed = await rig({ character: 'biped', objective: 'balance', script: squat, tempo: 1 });
    await crashed.advance({ steps: 150 });
    // the next answer comes back as a worker crash would leave it: not exact, so it is asked again
    const run = crashed.pool.run.bind(crashed.pool);
    let broken = 1;
    crashed.pool.run = (job) =>
      run(job).then((a) => (broken-- > 0 ? { ...a, answers: a.answers.map(() => ({ status: 'error' as const, message: 'worker error: boom' })) } : a));
    await crashed.advance({ steps: 150 });
    expect(crashed.session.sim.stateHash()).toBe(clean.session.sim.stateHash());
    expect(crashed.stopped).toEqual([]);
  });

  it('answers that keep failing switch control off, in words, and the performance goes on', async () => {
    const r = await rig({ character: 'biped', objective: 'balance', script: squat, tempo: 1 });
    await r.advance({ steps: 30 });
    const run = r.pool.run.bind(r.pool);
    r.pool.run = (job) => run(job).then((a) => ({ ...a, answers: a.answers.map(() => ({ status: 'timeout' as const })) }));
    await r.advance({ steps: 30 });
    expect(r.stopped).toHaveLength(1);
    expect(r.stopped[0]).toMatch(/Automatic control stopped: its predictions failed 3 times in a row \(a rollout worker missed its deadline\)/);
    expect(r.autopilot.choice).toBeNull();
    expect(r.session.sim.stepCount()).toBe(60);
  });
});
