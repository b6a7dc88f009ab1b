// The session records everything the main simulation receives: its takes replay to the bit, scrubbing
// back shows exactly the past, a re-take keeps what it replaced as a branch that can be taken up
// again. Real wasm, a fake 60 Hz clock.
import { afterEach, beforeAll, describe, expect, test } from 'vitest';
import { Keyframes } from '../web/core/takes/keyframes';
import { decode, encode, LIMITS, replay, Replayer, type Recording } from '../web/core/recording';
import { MappingDraft } from '../web/core/mapping/draft';
import { editorSpec } from '../web/core/mapping/spec';
import { CustomMappings } from '../web/core/mapping/store';
import { Session } from '../web/core/session';
import { KEYFRAME_SECONDS } from '../web/core/takes/live-take';
import { defaultSettings, type KeyValueStore, Preferences } from '../web/core/preferences';
import { simPhysics } from '../web/core/sim-physics';
import { KEEP_MIN_STEPS, takeLabel } from '../web/core/takes/takes';
import { Sim } from '../web/physics';
import { loadWasm } from './support/wasm';

beforeAll(loadWasm);

const FRAME_MS = 1000 / 60;
let session: Session | null = null;
afterEach(() => {
  session?.dispose();
  session = null;
});

function replays(rec: Recording): { hash: string; matched: boolean } {
  const sim = new Sim(rec.character);
  try {
    return replay(rec, sim);
  } finally {
    sim.free();
  }
}

/** The state at step `at` of a recording by the reference replayer: every event of a step ≤ at applied. */
function replayedAt(rec: Recording, at: number): { hash: string; poses: number[] } {
  const sim = new Sim(rec.character);
  try {
    const r = new Replayer(rec, sim);
    r.seek(at);
    return { hash: r.hash(), poses: Array.from(sim.linkPoses()) };
  } finally {
    sim.free();
  }
}

/**
 * A biped session at tempo 1 and a clock; `perform(n)` plays n frames of a wandering pointer,
 * logging the link poses at every step a frame ends on. (Poses, not hashes: the hash at a step
 * also covers the input the next frame applies at that step.)
 */
function bipedSession() {
  const s = new Session(simPhysics, new Preferences({ ...defaultSettings(), character: 'biped', tempo: 1 }));
  session = s;
  const clock = { ms: 0, frame: 0 };
  const seen = new Map<number, number[]>();
  seen.set(0, Array.from(s.poses().poses));
  const perform = (frames: number, phase = 0) => {
    for (let k = 0; k < frames; k++) {
      const f = clock.frame++;
      s.setInput(0.5 + 0.04 * Math.sin(f / 9 + phase), 0.75 + 0.2 * Math.sin(f / 23 + phase));
      s.frame(clock.ms);
      clock.ms += FRAME_MS;
      seen.set(s.sim.stepCount(), Array.from(s.poses().poses));
    }
  };
  return { s, perform, seen, clock };
}

const posesNow = (s: Session) => Array.from(s.poses().poses);

describe('the session records what the Sim receives', () => {
  test('a take with inputs, switches and a gain change replays to its final hash, also through the codec', async () => {
    const { s, perform } = bipedSession();
    perform(40);
    s.selectMapping('cossack');
    perform(20);
    s.toggleMirror();
    perform(20);
    s.setGainScale(1.5);
    perform(20);
    const rec = s.timeline.recording();
    expect(rec.endStep).toBe(s.sim.stepCount());
    expect(rec.finalHash).toBe(s.sim.stateHash());
    expect(rec.events.some((e) => e.kind === 'mapping')).toBe(true);
    expect(rec.events.some((e) => e.kind === 'mirror')).toBe(true);
    expect(rec.events.some((e) => e.kind === 'gain')).toBe(true);
    expect(replays(rec)).toMatchObject({ matched: true });
    const back = await decode(await encode(rec));
    expect(replays(back)).toMatchObject({ matched: true, hash: s.sim.stateHash() });
  });

  test('automatic input is recorded as automatic, and the performer\'s input takes over when it stops', () => {
    const { s, perform } = bipedSession();
    perform(10);
    // a gate that controls: its input applies at the control points instead of the performer's
    s.stepper.gate = { controls: true, at: () => ({ u: 0.42, v: 0.8 }), limit: () => Infinity, restart: () => {} };
    perform(10);
    const auto = s.timeline.recording().events.filter((e) => e.kind === 'input' && e.auto);
    expect(auto.length).toBeGreaterThan(0);
    expect(s.input().u).toBeCloseTo(0.42, 4);
    expect(s.stepper.performerInput().u).not.toBeCloseTo(0.42, 3);
    s.stepper.gate = null;
    s.frame(1e9);
    const last = s.timeline.recording().events.at(-1)!;
    expect(last).toMatchObject({ kind: 'input', auto: false });
    expect(s.input().u).toBeCloseTo(s.stepper.performerInput().u, 4);
    expect(replays(s.timeline.recording()).matched).toBe(true);
  });

  test('in and out marks: the shared take is cut at the out mark and replays to the state there', () => {
    const { s, perform, seen } = bipedSession();
    perform(30);
    s.timeline.mark('in');
    const inStep = s.sim.stepCount();
    perform(30);
    s.timeline.mark('out');
    const outStep = s.sim.stepCount();
    perform(30);
    const whole = s.timeline.recording();
    expect(whole.marks).toEqual({ in: inStep, out: outStep });
    const cut = s.timeline.shareable();
    expect(cut.endStep).toBe(outStep);
    expect(cut.finalHash).toBe(replayedAt(whole, outStep).hash);
    expect(replayedAt(whole, outStep).poses).toEqual(seen.get(outStep));
    expect(replays(cut).matched).toBe(true);
    s.timeline.rename('squats\u0007 at dusk');
    expect(s.timeline.recording().name).toBe('squats at dusk');
  });
});

describe('scrubbing back and re-taking', () => {
  test('scrubbing shows exactly the past state, and back at the head nothing changed', () => {
    const { s, perform, seen } = bipedSession();
    perform(200);
    const head = { step: s.sim.stepCount(), hash: s.sim.stateHash(), take: s.timeline.recording() };
    for (const at of [0, 3, 91, 95, 180, 301, head.step - 3]) {
      if (!seen.has(at)) continue;
      s.scrubTo(at);
      expect(s.paused).toBe(true);
      expect(s.sim.stepCount()).toBe(at);
      expect(posesNow(s), `step ${at}`).toEqual(seen.get(at));
      expect(s.sim.stateHash(), `step ${at}`).toBe(replayedAt(head.take, at).hash);
      expect(s.timeline.state()).toMatchObject({ scrub: at, steps: head.step });
    }
    // scrubbing does not record, even with the pointer moving and frames going by
    s.setInput(0.1, 0.1);
    s.frame(1e6);
    s.endScrub();
    expect(s.sim.stepCount()).toBe(head.step);
    expect(s.sim.stateHash()).toBe(head.hash);
    expect(s.timeline.recording().events).toEqual(head.take.events);
  });

  test('resuming from a past moment re-takes from there; the replaced take stays reachable', () => {
    const { s, perform, seen } = bipedSession();
    perform(150);
    const first = { id: s.timeline.takes.live, step: s.sim.stepCount(), hash: s.sim.stateHash(), take: s.timeline.recording() };
    const at = [...seen.keys()].find((k) => k > 200)!;
    s.scrubTo(at);
    s.setPaused(false);
    perform(60, 2); // a different gesture from there
    const second = s.timeline.recording();
    expect(s.timeline.takes.live).not.toBe(first.id);
    expect(second.events.every((e) => e.step <= second.endStep)).toBe(true);
    expect(replays(second).matched).toBe(true);
    const takes = s.timeline.state().takes;
    expect(takes.map((t) => t.live)).toEqual([false, true]);
    expect(takes[1]).toMatchObject({ parent: first.id, from: at });
    // the first take, taken up again: exactly where it was left, and still replayable
    s.switchTake(first.id);
    expect(s.timeline.takes.live).toBe(first.id);
    expect(s.sim.stepCount()).toBe(first.step);
    expect(s.sim.stateHash()).toBe(first.hash);
    expect(s.paused).toBe(true);
    expect(replays(s.timeline.recording()).matched).toBe(true);
    // and it can be scrubbed: its keyframes were rebuilt
    s.scrubTo(at);
    expect(posesNow(s)).toEqual(seen.get(at));
    expect(s.sim.stateHash()).toBe(replayedAt(first.take, at).hash);
    s.endScrub();
    // the second one is still there
    s.switchTake(takes[1]!.id);
    expect(s.sim.stateHash()).toBe(second.finalHash);
  });

  test('a reset keeps the take before it (unless it is a stray moment)', () => {
    const { s, perform } = bipedSession();
    perform(KEEP_MIN_STEPS / 3 + 2); // 3 steps a frame at tempo 1
    s.reset();
    expect(s.timeline.state().takes).toHaveLength(2);
    perform(5);
    s.reset();
    expect(s.timeline.state().takes).toHaveLength(2);
  });

  test('resets with no performance make no take, fragments are not kept, and the takes kept are numbered without gaps', () => {
    const { s, perform, clock } = bipedSession();
    const idle = (frames: number) => {
      for (let k = 0; k < frames; k++) s.frame((clock.ms += FRAME_MS));
    };
    // standing there for 5 s, five times over: nothing performed
    for (let i = 0; i < 5; i++) {
      idle(300);
      s.reset();
    }
    expect(s.timeline.state().takes.map((t) => t.name)).toEqual(['take 1']);
    // a second of performing is a fragment
    perform(60);
    s.reset();
    expect(s.timeline.state().takes.map((t) => t.name)).toEqual(['take 1']);
    // three seconds is a take; the next live one is take 2
    perform(180);
    s.reset();
    expect(s.timeline.state().takes.map((t) => [t.name, t.live])).toEqual([['take 1', false], ['take 2', true]]);
    expect(s.timeline.takes.finished()[0]!.recording.endStep).toBeGreaterThanOrEqual(KEEP_MIN_STEPS);
  });

  test('the bar\'s list names a take\'s character only once the takes are of more than one', () => {
    const { s, perform } = bipedSession();
    perform(180);
    s.reset();
    const label = () => s.timeline.state().takes.map((t, _, all) => takeLabel(t, all, s.sim.dt));
    expect(label()).toEqual(['take 1 · 3.0 s', '● take 2']);
    perform(180);
    s.setCharacter('luxo');
    expect(label()).toEqual(['take 1 · biped · 3.0 s', 'take 2 · biped · 3.0 s', '● take 3 · luxo']);
  });

  test('a take stops at the longest a recording holds; scrubbing back re-takes from a good moment', () => {
    const s = new Session(simPhysics, new Preferences({ ...defaultSettings(), character: 'luxo', tempo: 1 }));
    session = s;
    s.stepHolding(0.5, 0.5, LIMITS.steps + 500);
    expect(s.sim.stepCount()).toBe(LIMITS.steps);
    s.frame(0);
    s.frame(100);
    expect(s.sim.stepCount()).toBe(LIMITS.steps);
    expect(s.paused).toBe(true);
    expect(s.error).toMatch(/limit of a recording/);
    // still a valid recording, and sharable
    expect(s.timeline.recording().endStep).toBe(LIMITS.steps);
    s.scrubTo(LIMITS.steps - 1000);
    expect(s.error).toBeNull();
    s.setPaused(false);
    expect(s.paused).toBe(false);
    expect(s.timeline.recording().endStep).toBe(LIMITS.steps - 1000);
    // the thinned keyframes still cover it: scrub into the first minute
    s.setPaused(true);
    s.scrubTo(1000);
    expect(s.sim.stepCount()).toBe(1000);
  });

  test('keyframes are taken every half second of simulated time', () => {
    const { s, perform } = bipedSession();
    perform(120); // 2 s
    const every = Math.round(KEYFRAME_SECONDS / s.sim.dt);
    expect(s.timeline.state().keyframes).toBe(Math.floor(s.sim.stepCount() / every) + 1);
    expect(s.timeline.costs().keyframes).toBe(s.timeline.state().keyframes - 1);
  });
});

describe('custom mappings and the mapping editor', () => {
  /** A luxo session whose store holds "nod" (the neck to 60° at the bottom-right corner), wired as main.ts does. */
  function nodSession() {
    const data = new Map<string, string>();
    const storage: KeyValueStore = { getItem: (k) => data.get(k) ?? null, setItem: (k, v) => void data.set(k, v) };
    const store = new CustomMappings(storage, (c) => Sim.characterSpec(c));
    const d = MappingDraft.blank(editorSpec(Sim.characterSpec('luxo')));
    d.select(1, 0);
    d.setAngle('neck', 60);
    d.name = 'nod';
    store.save(d);
    const s = new Session(simPhysics, new Preferences({ ...defaultSettings(), character: 'luxo', tempo: 1 }), {
      customMappings: (sim) => new Map(store.applyTo(sim as Sim).map((n) => [n, store.json(sim.character, n)!])),
    });
    session = s;
    const clock = { ms: 0 };
    const perform = (frames: number, u = 0.5, v = 0.5) => {
      for (let k = 0; k < frames; k++) {
        s.setInput(u + 0.03 * Math.sin(k / 7), v);
        s.frame(clock.ms);
        clock.ms += FRAME_MS;
      }
    };
    return { s, store, perform };
  }

  test('every main Sim holds the saved mappings; takes with and without them replay in a plain Sim', () => {
    const { s, store, perform } = nodSession();
    expect(s.sim.mappings()).toEqual(['hop', 'nod']);
    expect(s.customMappings).toEqual([store.json('luxo', 'nod')]);
    perform(40);
    // never used, still listed: the Sim's identity covers it, so the replay must hold it too
    const unused = s.timeline.recording();
    expect(unused.mappings.map((m) => [m.name, m.custom !== undefined])).toEqual([['hop', false], ['nod', true]]);
    expect(replays(unused)).toMatchObject({ matched: true, hash: s.sim.stateHash() });
    expect(s.selectMapping('nod')).toBe(true);
    perform(120, 1, 0);
    // the mapping drives the character: the neck is near 60°
    // (the pointer wobbles 0.03 in u about the corner: the target is 58.5–60°)
    expect(Math.abs(s.state().jointAngles[2]! - Math.PI / 3)).toBeLessThan(0.1);
    expect(replays(s.timeline.recording())).toMatchObject({ matched: true, hash: s.sim.stateHash() });
    s.timeline.mark('out');
    perform(10);
    const cut = s.timeline.shareable();
    expect(replays(cut).matched).toBe(true);
    // a reset keeps the mapping chosen; taking the earlier take up again keeps its mappings
    const first = s.timeline.state().take;
    s.reset();
    expect(s.sim.mapping()).toBe('nod');
    perform(5);
    s.switchTake(first);
    expect(s.timeline.state().take).toBe(first);
    expect(s.customMappings).toEqual([store.json('luxo', 'nod')]);
    s.setPaused(false);
    perform(20, 1, 0);
    expect(replays(s.timeline.recording()).matched).toBe(true);
  });

  test('while the editor is open the Sim stands still and nothing is recorded; closing goes on in the same take', () => {
    const { s, perform } = nodSession();
    perform(120);
    const before = { take: s.timeline.state(), hash: s.sim.stateHash(), steps: s.sim.stepCount() };
    s.beginEditing();
    expect(s.editing).toBe(true);
    expect(s.state().editing).toBe(true);
    // the performer's pointer, switches, a reset, scrubbing and the oracle hook do nothing; the Sim takes no step
    perform(30, 0.2, 0.9);
    expect(s.selectMapping('nod')).toBe(false);
    s.stepHolding(0.5, 0.5, 10);
    s.scrubTo(10);
    expect(s.timeline.scrubStep).toBeNull();
    s.reset();
    perform(120);
    expect({ take: s.timeline.state(), hash: s.sim.stateHash(), steps: s.sim.stepCount() }).toEqual(before);
    // the take so far can be shared while the editor is open: it is the performance before it
    expect(replays(s.timeline.recording())).toMatchObject({ matched: true, hash: before.hash });
    s.endEditing();
    expect(s.editing).toBe(false);
    expect({ take: s.timeline.state(), hash: s.sim.stateHash(), steps: s.sim.stepCount() }).toEqual(before);
    perform(30);
    expect(s.sim.stepCount()).toBeGreaterThan(before.steps);
    expect(s.timeline.state().take).toBe(before.take.take);
    expect(replays(s.timeline.recording()).matched).toBe(true);
    // closed after a save or a delete: a fresh Sim with the stored mappings, the take before kept
    s.beginEditing();
    s.endEditing(true);
    expect(s.sim.stepCount()).toBe(0);
    const after = s.timeline.state().takes;
    expect(after.map((t) => t.live)).toEqual([false, true]);
    expect(after[0]!.id).toBe(before.take.take);
  });
});

describe('Keyframes', () => {
  const snap = (step: number) => () => new Uint8Array([step & 255]);

  test('one per interval, the latest at or before a step, truncation', () => {
    const k = new Keyframes({ every: 10 });
    for (let s = 0; s <= 100; s += 3) k.offer(s, snap(s));
    expect(k.steps()).toEqual([0, 12, 24, 36, 48, 60, 72, 84, 96]);
    expect(k.at(35)!.step).toBe(24);
    expect(k.at(36)!.step).toBe(36);
    expect(k.at(-1)).toBeNull();
    k.truncate(50);
    expect(k.steps()).toEqual([0, 12, 24, 36, 48]);
  });

  test('past the cap the older half thins, the first and the recent ones stay', () => {
    const k = new Keyframes({ every: 1, cap: 8 });
    for (let s = 0; s < 1000; s++) k.offer(s, snap(s));
    expect(k.count).toBeLessThanOrEqual(8);
    const steps = k.steps();
    expect(steps[0]).toBe(0);
    expect(steps.at(-1)).toBe(999);
    // spacing grows towards the past
    const gaps = steps.slice(1).map((x, i) => x - steps[i]!);
    expect(gaps.at(-1)).toBe(1);
    expect(Math.max(...gaps)).toBeGreaterThan(100);
  });
});
