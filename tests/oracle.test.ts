// The perfect oracle (paper §3.4), through the code the worker runs: a prediction for a sample is
// exactly what the main simulation does when the performer then holds that input.
import { describe, expect, it } from 'vitest';
import { Sim } from '../web/physics';
import { decodeRollout } from '../web/core/predictions/predictions';
import { handleRequest, MOTION_STEPS } from '../web/workers/rollout';
import type { ResultsReply, WireResult } from '../web/workers/protocol';
import { rolloutHarness } from './support/rollout-harness';

// steps per display frame, as the main loop takes them (the exact number does not matter: the input is held)
const STEPS_PER_FRAME = 4;

const { ctx, track } = rolloutHarness();

let nextId = 10;
async function predict(character: string, snapshot: Uint8Array, samples: [number, number][], seconds: number, strobeEvery = 12, verdictSeconds?: number): Promise<WireResult[]> {
  const out = await handleRequest(
    { id: nextId++, type: 'rollout', generation: 7, character, snapshot, seconds, strobeEvery, samples: samples.map(([u, v], index) => ({ index, u, v })), ...(verdictSeconds !== undefined && { verdictSeconds }) },
    ctx(),
  );
  expect(out.reply.type).toBe('results');
  const reply = out.reply as ResultsReply;
  expect(reply.generation).toBe(7);
  return reply.results;
}

function ok(r: WireResult | undefined): Extract<WireResult, { raw: Float64Array }> {
  if (!r || 'error' in r) throw new Error(`rollout failed: ${r && 'error' in r ? r.error : 'missing'}`);
  return r;
}

/** What the main loop does while the performer holds (u, v): set the input each frame, step the frame's steps. */
function holdOnMain(sim: Sim, u: number, v: number, steps: number, each?: (stepsDone: number) => void): void {
  let done = 0;
  while (done < steps) {
    sim.setInput(u, v);
    const n = each ? 1 : Math.min(STEPS_PER_FRAME, steps - done);
    sim.step(n);
    done += n;
    each?.(done);
  }
}

function started(character: string, warmup: (s: Sim) => void): { main: Sim; snapshot: Uint8Array } {
  const main = track(new Sim(character));
  warmup(main);
  return { main, snapshot: main.snapshot() };
}

/** Candidates near the middle of the input square; the tests pick among them by what the physics does. */
const CANDIDATES: [number, number][] = [
  [0.8, 0.2],
  [0.5, 0.5],
  [0.3, 0.7],
  [0.6, 0.4],
  [0.5, 0.8],
];

/** Luxo part-way into a hop, and a sample that it survives for the whole look-ahead. */
async function luxoMidMotion(seconds: number) {
  const { main, snapshot } = started('luxo', (s) => {
    s.setInput(0.5, 0.5);
    s.step(60);
  });
  const results = await predict('luxo', snapshot, CANDIDATES, seconds);
  const full = Math.round(seconds / main.dt);
  const i = results.findIndex((r) => !('error' in r) && decodeRollout(r.raw).stepsTaken === full);
  expect(i, 'some candidate survives the whole look-ahead').toBeGreaterThanOrEqual(0);
  return { main, snapshot, sample: CANDIDATES[i]!, r: ok(results[i]) };
}

describe('perfect oracle through handleRequest', () => {
  it('luxo: the predicted final state is the state the main simulation reaches', async () => {
    const { main, sample: [u, v], r } = await luxoMidMotion(0.35);
    const poses = decodeRollout(r.raw);
    expect(poses.failed).toBe(false);

    const strobes: Float64Array[] = [];
    holdOnMain(main, u, v, poses.stepsTaken, (n) => {
      if (n % 12 === 0) strobes.push(main.linkPoses());
    });
    expect(main.stateHash()).toBe(r.hash);
    expect(Array.from(main.linkPoses())).toEqual(Array.from(poses.final));
    // every strobe pose is the main simulation's pose at that step, bit for bit
    expect(poses.frames).toBe(strobes.length);
    expect(poses.frames).toBeGreaterThan(0);
    const L3 = 3 * poses.links;
    strobes.forEach((p, k) => expect(Array.from(poses.strobe.subarray(k * L3, (k + 1) * L3))).toEqual(Array.from(p)));
  });

  it('luxo: a neighbouring input reaches a different state (the equality above is not vacuous)', async () => {
    const { main, sample: [u, v], r } = await luxoMidMotion(0.35);
    holdOnMain(main, u + 0.01, v, decodeRollout(r.raw).stepsTaken);
    expect(main.stateHash()).not.toBe(r.hash);
  });

  it('biped: mapping, mirror and gain scale travel in the snapshot, and every sample of a batch is exact', async () => {
    const { main, snapshot } = started('biped', (s) => {
      s.setMapping('cossack');
      s.setMirror(true);
      s.setGainScale(1.5);
      s.setInput(0.55, 0.6);
      s.step(90);
    });
    const samples: [number, number][] = [
      [0.55, 0.6],
      [0.4, 0.6],
      [0.7, 0.6],
      [0.55, 0.45],
      [0.55, 0.75],
    ];
    const results = await predict('biped', snapshot, samples, 0.35);
    expect(results.map((r) => r.index)).toEqual([0, 1, 2, 3, 4]);
    const hashes = new Set<string>();
    for (const [i, [u, v]] of samples.entries()) {
      const r = ok(results[i]);
      hashes.add(r.hash);
      main.restore(snapshot);
      holdOnMain(main, u, v, decodeRollout(r.raw).stepsTaken);
      expect(main.mapping()).toBe('cossack');
      expect(main.stateHash(), `sample ${i} (${u}, ${v})`).toBe(r.hash);
    }
    expect(hashes.size).toBe(samples.length);
  });

  it('biped: a sample that falls fails early, at the very step the main simulation fails', async () => {
    const { main, snapshot } = started('biped', (s) => {
      s.setInput(0.6, 0.4);
      s.step(60);
    });
    // a long look-ahead, so that a falling candidate fails well before its end
    const steps = Math.round(2.0 / main.dt);
    const candidates: [number, number][] = [
      [0, 0.5],
      [1, 0.2],
      [0, 0.3],
      [1, 0.5],
    ];
    const results = await predict('biped', snapshot, candidates, 2.0, 0);
    const i = results.findIndex((r) => !('error' in r) && decodeRollout(r.raw).failed && decodeRollout(r.raw).stepsTaken < steps);
    expect(i, 'one of the candidates falls within 2 s').toBeGreaterThanOrEqual(0);
    const r = ok(results[i]);
    const poses = decodeRollout(r.raw);
    expect(poses.stepsTaken).toBeLessThan(steps);
    expect(poses.frames).toBe(0);

    const [u, v] = candidates[i]!;
    let firstFailure = -1;
    holdOnMain(main, u, v, poses.stepsTaken, (n) => {
      if (firstFailure < 0 && main.failed()) firstFailure = n;
    });
    expect(firstFailure).toBe(poses.stepsTaken);
    expect(main.stateHash()).toBe(r.hash);
  });
});

describe('the verdict past the look-ahead is exact too', () => {
  const LOOK = 0.35, VERDICT = 1;
  /** Luxo standing still, and the inputs of a coarse grid over the square. */
  const grid: [number, number][] = [];
  for (let u = 0; u <= 1; u += 0.125) for (let v = 0; v <= 1; v += 0.25) grid.push([u, v]);

  it('luxo from standing: an input upright at 0.35 s that falls by 1 s is marked, and holding it falls at that very step; one marked standing stands', async () => {
    const { main, snapshot } = started('luxo', (s) => s.step(30));
    const look = Math.round(LOOK / main.dt), verdict = Math.round(VERDICT / main.dt);
    const results = (await predict('luxo', snapshot, grid, LOOK, 12, VERDICT)).map(ok);
    const plain = (await predict('luxo', snapshot, grid, LOOK, 12)).map(ok);
    const soon = results.findIndex((r) => !decodeRollout(r.raw).failed && r.beyond?.failed === true);
    const stands = results.findIndex((r) => !decodeRollout(r.raw).failed && r.beyond?.failed === false);
    expect(soon, 'some input of the grid topples Luxo between the look-ahead and the verdict').toBeGreaterThanOrEqual(0);
    expect(stands, 'some input of the grid keeps Luxo up to the verdict').toBeGreaterThanOrEqual(0);
    results.forEach((r, i) => {
      // going on past the look-ahead changes nothing of the look-ahead's answer
      expect(r.hash).toBe(plain[i]!.hash);
      expect(Array.from(r.raw)).toEqual(Array.from(plain[i]!.raw));
      const failedEarly = decodeRollout(r.raw).failed;
      expect(r.beyond === undefined).toBe(failedEarly);
      if (r.beyond && !r.beyond.failed) expect(decodeRollout(r.raw).stepsTaken + r.beyond.steps).toBe(verdict);
    });

    const r = results[soon]!;
    const [u, v] = grid[soon]!;
    const fallsAt = look + r.beyond!.steps;
    expect(fallsAt).toBeGreaterThan(look);
    expect(fallsAt).toBeLessThanOrEqual(verdict);
    let firstFailure = -1;
    holdOnMain(main, u, v, fallsAt, (n) => {
      if (n === look) expect(main.stateHash()).toBe(r.hash);
      if (firstFailure < 0 && main.failed()) firstFailure = n;
    });
    expect(firstFailure).toBe(fallsAt);

    main.restore(snapshot);
    const [su, sv] = grid[stands]!;
    let fell = false;
    holdOnMain(main, su, sv, verdict, () => (fell ||= main.failed()));
    expect(fell).toBe(false);
  });

  it('the motion is the centre of mass at the look-ahead and its mean velocity over the next steps, as the main simulation moves', async () => {
    // crouched, then a flick up: a tenth of a second later Luxo is rising
    const { main, snapshot } = started('luxo', (s) => {
      s.setInput(0.5, 0);
      s.step(90);
    });
    const [r] = (await predict('luxo', snapshot, [[0.5, 1]], 0.1, 0, VERDICT)).map(ok);
    const look = decodeRollout(r!.raw).stepsTaken;
    holdOnMain(main, 0.5, 1, look);
    const at = main.com();
    holdOnMain(main, 0.5, 1, MOTION_STEPS);
    const after = main.com();
    expect(r!.beyond!.com).toEqual([at[0], at[1]]);
    const span = MOTION_STEPS * main.dt;
    expect(r!.beyond!.velocity[0]).toBeCloseTo((after[0]! - at[0]!) / span, 12);
    expect(r!.beyond!.velocity[1]).toBeCloseTo((after[1]! - at[1]!) / span, 12);
    // rising fast: the cue has something to show
    expect(r!.beyond!.velocity[1]).toBeGreaterThan(0.1);
  });
});
