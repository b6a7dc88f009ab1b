// The ghost of an earlier take: a reference replay of the take, moved to the live take's step —
// forward step by step, back through keyframes — so at every step it is the take exactly.
import { beforeAll, describe, expect, test } from 'vitest';
import { Ghost, type GhostSim } from '../web/core/takes/ghost';
import { Recorder, RecordingError, Replayer, type Recording } from '../web/core/recording';
import { Sim } from '../web/physics';
import { freedAfterEach } from './support/sims';
import { loadWasm } from './support/wasm';

beforeAll(loadWasm);

const { track } = freedAfterEach();

/** A biped take of 600 steps: a squat, a mirror switch, a gain change. */
function take(): Recording {
  const sim = new Sim('biped');
  try {
    const rec = new Recorder(sim);
    for (let k = 0; k < 20; k++) {
      rec.input(0.5 + 0.1 * Math.sin(k), 0.3 + 0.6 * ((k % 4) / 3), false);
      if (k === 8) rec.mirror(true);
      if (k === 12) rec.gainScale(1.2);
      sim.step(30);
    }
    return rec.take();
  } finally {
    sim.free();
  }
}

/** The reference replay's hash and poses at `step`. */
function reference(rec: Recording, step: number): { hash: string; poses: number[] } {
  const sim = new Sim(rec.character);
  try {
    const r = new Replayer(rec, sim, { keyframeEvery: 0 });
    r.advance(step);
    return { hash: r.hash(), poses: Array.from(sim.linkPoses()) };
  } finally {
    sim.free();
  }
}

describe('Ghost', () => {
  let rec: Recording;
  beforeAll(() => {
    rec = take();
  });

  test('at every live step, forward and back, the ghost is the take at that step', () => {
    const g = new Ghost(7, rec, new Sim(rec.character));
    track(g);
    expect(g.character).toBe('biped');
    // forward a few steps per frame, as the live loop goes; then back (a scrub); then forward again
    const steps = [0, 3, 6, 9, 250, 251, 599, 600, 120, 10, 0, 455, 300, 600];
    for (const step of steps) {
      const pose = g.at(step);
      const want = reference(rec, step);
      expect(pose.step).toBe(step);
      expect(pose.ended).toBe(false);
      expect(g.hash(), `step ${step}`).toBe(want.hash);
      expect(Array.from(pose.poses)).toEqual(want.poses);
    }
    expect(g.hash()).toBe(rec.finalHash);
  });

  test('past the end it stands at its last pose, marked ended; before the start it is at step 0', () => {
    const g = new Ghost(1, rec, new Sim(rec.character));
    track(g);
    const end = g.at(rec.endStep + 500);
    expect(end).toMatchObject({ step: rec.endStep, ended: true });
    expect(g.hash()).toBe(rec.finalHash);
    expect(g.at(-3).step).toBe(0);
    expect(g.hash()).toBe(reference(rec, 0).hash);
  });

  test('a take the Sim cannot replay is refused with a RecordingError, and its Sim is freed', () => {
    let freed = 0;
    const sim = new Sim('luxo');
    const spy = new Proxy(sim, {
      get: (t, k) => (k === 'free' ? () => (freed++, t.free()) : (Reflect.get(t, k) as unknown as (...a: unknown[]) => unknown)?.bind?.(t) ?? Reflect.get(t, k)),
    }) as unknown as GhostSim;
    expect(() => new Ghost(1, rec, spy)).toThrow(RecordingError);
    expect(freed).toBe(1);
  });

  test('a take that does not replay to its recorded end (another physics) is refused there, in words', () => {
    const other = { ...rec, finalHash: '0123456789abcdef' };
    const g = new Ghost(2, other, new Sim(other.character));
    track(g);
    expect(g.at(300).step).toBe(300);
    expect(() => g.at(other.endStep)).toThrow(/not the recorded 0123456789abcdef.*another version/);
  });
});
