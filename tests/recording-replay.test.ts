// Recordings against the real physics (wasm under Node): a performance driven live through the
// Recorder replays, after the link round trip, to the hash the live Sim had.
import { beforeAll, describe, expect, test } from 'vitest';
import { freedAfterEach } from './support/sims';
import { loadWasm } from './support/wasm';
import { Sim } from '../web/physics';
import { INPUT_SCALE, RecordingError, quantise, type RecEvent, type Recording } from '../web/core/recording/model';
import { fromFragment, toFragment } from '../web/core/recording/link';
import { Replayer, replay, trimToOut, type SimLike } from '../web/core/recording/replay';
import { Recorder } from '../web/core/recording/recorder';
import { mouseLinkBytes, mousePerformance, mulberry32, randomInt, randomPerformance } from '../web/core/recording/random';

beforeAll(loadWasm);

const { sim, freeNow } = freedAfterEach();

/** The live path: a fresh Sim driven by the generator through a Recorder. */
function live(character: string, seed: number, maxSeconds = 20): Recording {
  return randomPerformance(sim(character), seed, { maxSeconds });
}

async function viaLink(rec: Recording): Promise<Recording> {
  return fromFragment(await toFragment(rec), { characters: Sim.characters() });
}

describe('bit-exact replay of generated performances', () => {
  const cases = [...Array(26).keys()].flatMap((i) => [['luxo', 1000 + i] as const, ['biped', 2000 + i] as const]);

  test.each(cases)('%s, seed %i', async (character, seed) => {
    const rec = live(character, seed);
    const back = await viaLink(rec);
    expect(back).toStrictEqual(rec);
    const result = replay(back, sim(character));
    expect(result.hash).toBe(rec.finalHash);
    expect(result.matched).toBe(true);
    expect(result.steps).toBe(rec.endStep);
  });

  test('the generated set exercises every kind of event, at lengths up to ~20 s', () => {
    const seen = { longest: 0, input: 0, auto: 0, mapping: 0, mirror: 0, gain: 0, sameStep: 0, endEvents: 0 };
    for (const [character, seed] of cases) {
      const rec = live(character, seed);
      seen.longest = Math.max(seen.longest, rec.endStep);
      for (let i = 0; i < rec.events.length; i++) {
        const e = rec.events[i];
        if (e.kind === 'input') {
          seen.input++;
          if (e.auto) seen.auto++;
        } else seen[e.kind]++;
        if (i > 0 && rec.events[i - 1].step === e.step) seen.sameStep++;
        if (e.step === rec.endStep) seen.endEvents++;
      }
      freeNow();
    }
    expect(seen.longest).toBeGreaterThan(4000);
    expect(seen.input).toBeGreaterThan(5000);
    for (const kind of ['auto', 'mapping', 'mirror', 'gain', 'sameStep', 'endEvents'] as const) expect(seen[kind], kind).toBeGreaterThan(3);
  });
});

describe('a replay notices any change', () => {
  test('one input moved by one quantum, or applied one step later, changes the hash', async () => {
    const rec = live('biped', 77, 6);
    const i = rec.events.findIndex((e, j) => e.kind === 'input' && j > 10 && rec.events[j + 1]?.step > e.step + 1);
    const e = rec.events[i] as Extract<RecEvent, { kind: 'input' }>;
    const nudged = { ...e, u: e.u === 1 ? e.u - 1 / INPUT_SCALE : quantise(e.u + 1 / INPUT_SCALE) };
    const moved: Recording = { ...rec, events: rec.events.map((x, j) => (j === i ? nudged : x)) };
    const r1 = replay(moved, sim('biped'));
    expect(r1.matched).toBe(false);
    expect(r1.hash).not.toBe(rec.finalHash);
    // the same input applied one step later
    const later = { ...e, step: e.step + 1 };
    const j = i + 1;
    const late: Recording = { ...rec, events: [...rec.events.slice(0, i), ...rec.events.slice(i + 1, j), later, ...rec.events.slice(j)] };
    expect(rec.events[j].step).toBeGreaterThan(e.step + 1);
    expect(replay(late, sim('biped')).matched).toBe(false);
  });
  test('the gain scale is part of the physics', () => {
    const rec = live('luxo', 5, 4);
    expect(replay({ ...rec, gainScale: rec.gainScale === 2 ? 1 : 2 }, sim('luxo')).matched).toBe(false);
  });
});

describe('the incremental replayer', () => {
  test('any chunking of advance() passes through the states of one straight replay', () => {
    const rec = live('biped', 31, 8);
    const probes = [...new Set([1, 239, 240, 241, Math.floor(rec.endStep / 2), rec.endStep])].sort((a, b) => a - b);
    const straight = new Map<number, string>();
    const once = new Replayer(rec, sim('biped'), { keyframeEvery: 0 });
    for (const p of probes) {
      once.advance(p);
      straight.set(p, once.hash());
    }
    const r = new Replayer(rec, sim('biped'));
    const rand = mulberry32(9);
    let checked = 0;
    while (!r.done) {
      let to = r.step + randomInt(rand, 0, 300);
      const probe = probes.find((p) => p > r.step && p <= to);
      if (probe !== undefined) to = probe;
      r.advance(to);
      if (straight.has(r.step)) {
        expect(r.hash(), `step ${r.step}`).toBe(straight.get(r.step));
        checked++;
      }
    }
    expect(checked).toBe(probes.length);
    expect(r.hash()).toBe(rec.finalHash);
    r.advance(rec.endStep + 1000);
    expect(r.step).toBe(rec.endStep);
  });

  test('seek() backwards and forwards lands on the same state as a straight replay', () => {
    const rec = live('luxo', 42, 10);
    const straight = new Replayer(rec, sim('luxo'), { keyframeEvery: 0 });
    const targets = [rec.endStep, 0, Math.floor(rec.endStep / 3), 1, rec.endStep - 1, 240, 239, Math.floor(rec.endStep / 2)].filter((t) => t >= 0);
    const expected = new Map<number, string>();
    for (const t of [...new Set(targets)].sort((a, b) => a - b)) {
      straight.advance(t);
      expected.set(t, straight.hash());
    }
    const r = new Replayer(rec, sim('luxo'), { keyframeEvery: 120 });
    for (const t of targets) {
      r.seek(t);
      expect(r.step).toBe(t);
      expect(r.hash(), `seek(${t})`).toBe(expected.get(t));
    }
  });

  test('auto reports whether the input in force came from automatic control', () => {
    const s = sim('luxo');
    const rec = new Recorder(s);
    rec.input(0.2, 0.2);
    s.step(10);
    rec.input(0.3, 0.3, true);
    s.step(10);
    rec.input(0.4, 0.4);
    s.step(10);
    const r = new Replayer(rec.take(), sim('luxo'), { keyframeEvery: 5 });
    r.seek(15);
    expect(r.auto).toBe(true);
    r.seek(25);
    expect(r.auto).toBe(false);
    r.seek(12);
    expect(r.auto).toBe(true);
    r.seek(3);
    expect(r.auto).toBe(false);
  });
});

describe('the recorder', () => {
  test('the live Sim gets exactly the quantised input, and only changes are recorded', () => {
    const s = sim('biped');
    const rec = new Recorder(s);
    rec.input(0.123456789, 2);
    expect([...s.input()]).toEqual([quantise(0.123456789), 1]);
    rec.input(0.123456789, 1.5);
    s.step(3);
    rec.input(0.123456789, 1);
    rec.mapping('squat');
    rec.mirror(false);
    expect(rec.eventCount).toBe(1);
    rec.mapping('cossack');
    rec.mirror(true);
    rec.gainScale(1.5);
    expect(rec.eventCount).toBe(4);
    const take = rec.take({ name: 'x' });
    expect(take.mappings.map((m) => m.name)).toEqual(['squat', 'cossack']);
    expect(take.events.map((e) => e.kind)).toEqual(['input', 'mapping', 'mirror', 'gain']);
    expect(take.endStep).toBe(3);
    expect(take.finalHash).toBe(s.stateHash());
    expect(replay(take, sim('biped')).matched).toBe(true);
  });

  test('the start input is quantised in the live Sim as in the replay (biped starts at 0.5, 1)', () => {
    const s = sim('biped');
    const before = s.stateHash();
    const rec = new Recorder(s);
    expect(s.input()[0]).toBe(32768 / 65535);
    expect(s.stateHash()).not.toBe(before);
    s.step(100);
    expect(replay(rec.take(), sim('biped')).matched).toBe(true);
  });

  test('inputs within one step (paused) keep only the last', () => {
    const s = sim('luxo');
    const rec = new Recorder(s);
    for (let i = 0; i < 50; i++) rec.input(i / 50, 0.5);
    expect(rec.eventCount).toBe(1);
    s.step(1);
    const take = rec.take();
    expect(take.events).toStrictEqual([{ step: 0, kind: 'input', u: quantise(49 / 50), v: quantise(0.5), auto: false }]);
    expect(replay(take, sim('luxo')).matched).toBe(true);
  });

  test.each([
    ['a keyframe taken right after stepping', false],
    ['a keyframe taken after the events of its step', true],
  ])('re-taking from %s replays exactly', (_, afterEvents) => {
    const s = sim('biped');
    const rec = new Recorder(s);
    const r = mulberry32(afterEvents ? 2 : 1);
    let keyframe: Uint8Array | null = null;
    for (let f = 0; f < 300; f++) {
      if (f === 150 && !afterEvents) keyframe = s.snapshot();
      rec.input(r(), r());
      if (f % 40 === 0) rec.mirror(!s.mirror());
      if (f % 70 === 0) rec.mapping(f % 140 === 0 ? 'cossack' : 'squat');
      if (f === 100) rec.gainScale(0.75);
      if (f === 150 && afterEvents) keyframe = s.snapshot();
      s.step(4);
    }
    s.restore(keyframe!);
    rec.rewound();
    expect(rec.step).toBe(600);
    for (let f = 0; f < 200; f++) {
      rec.input(0.5 + 0.4 * Math.sin(f / 9), 0.6);
      if (f === 50) rec.gainScale(1.5);
      s.step(4);
    }
    const take = rec.take();
    expect(take.endStep).toBe(1400);
    expect(replay(take, sim('biped')).matched).toBe(true);
  });

  test('take() validates, and marks default to the whole recording', () => {
    const s = sim('luxo');
    const rec = new Recorder(s);
    s.step(10);
    expect(rec.take().marks).toEqual({ in: 0, out: 10 });
    expect(() => rec.take({ marks: { in: 5, out: 11 } })).toThrow(/out mark is 11/);
    expect(() => rec.take({ name: 'bad\u0000name' })).toThrow(RecordingError);
  });
});

describe('replaying what cannot be replayed', () => {
  test('a Sim of another character', async () => {
    const rec = live('luxo', 3, 1);
    expect(() => new Replayer(rec, sim('biped'))).toThrow(/of "luxo", but the simulation is of "biped"/);
  });
  test('a mapping the character does not have', () => {
    const rec: Recording = { ...live('luxo', 3, 1), mappings: [{ name: 'hop' }, { name: 'cossack' }] };
    expect(() => replay(rec, sim('luxo'))).toThrow(/the mapping "cossack", which luxo does not have \(it has hop\)/);
  });
  test('a Sim that has already run', () => {
    const s = sim('luxo');
    s.step(1);
    expect(() => replay(live('luxo', 3, 1), s)).toThrow(/fresh simulation; this one is at step 1/);
  });
  test('a custom mapping the physics refuses is a RecordingError naming it', () => {
    // the JSON lacks posesDeg: the real Sim.addMapping refuses it
    const rec: Recording = { ...live('luxo', 3, 1), mappings: [{ name: 'hop' }, { name: 'floppy', custom: '{"name":"floppy","nu":1,"nv":1}' }] };
    let error: unknown;
    try {
      replay(rec, sim('luxo'));
    } catch (e) {
      error = e;
    }
    expect(error).toBeInstanceOf(RecordingError);
    expect((error as RecordingError).message).toMatch(/custom mapping "floppy" could not be loaded/);
  });
  test('a real custom mapping loads through Sim.addMapping and replays exactly', () => {
    const custom = '{"name":"nod","nu":2,"nv":1,"posesDeg":[[[30,-70,-60],[30,-70,60]]]}';
    const a = sim('luxo');
    a.addMapping(custom);
    a.setMapping('nod');
    a.setInput(quantise(0.9), quantise(0.2));
    a.step(200);
    const expected = a.stateHash();
    const rec: Recording = {
      ...live('luxo', 3, 1),
      mappings: [{ name: 'hop' }, { name: 'nod', custom }],
      startMapping: 1,
      startMirror: false,
      startInput: { u: quantise(0.9), v: quantise(0.2) },
      gainScale: 1,
      events: [],
      endStep: 200,
      finalHash: expected,
    };
    const out = replay(rec, sim('luxo'));
    expect(out.hash).toBe(expected);
    expect(out.matched).toBe(true);
  });
  test('a custom mapping is added before the start', () => {
    // a stand-in whose added mapping plays as the built-in 'squat', so the replay can be checked
    // against one that uses it
    const inner = sim('biped');
    const added: string[] = [];
    const json = '{"name":"wide squat","nu":2,"nv":2}';
    const future: SimLike = Object.assign(Object.create(null) as object, {
      character: inner.character,
      mappings: () => [...inner.mappings(), ...added.map((j) => JSON.parse(j).name as string)],
      mapping: () => inner.mapping(),
      mirror: () => inner.mirror(),
      input: () => inner.input(),
      gainScale: () => inner.gainScale(),
      stepCount: () => inner.stepCount(),
      setMapping: (n: string) => inner.setMapping(n === 'wide squat' ? 'squat' : n),
      setMirror: (on: boolean) => inner.setMirror(on),
      setInput: (u: number, v: number) => inner.setInput(u, v),
      setGainScale: (g: number) => inner.setGainScale(g),
      step: (n: number) => inner.step(n),
      stateHash: () => inner.stateHash(),
      snapshot: () => inner.snapshot(),
      restore: (b: Uint8Array) => inner.restore(b),
      addMapping: (j: string) => (added.push(j), JSON.parse(j).name as string),
    });
    const base = live('biped', 8, 2);
    const rec: Recording = { ...base, mappings: [...base.mappings, { name: 'wide squat', custom: json }], events: [...base.events, { step: base.endStep, kind: 'mapping', index: base.mappings.length }] };
    const r = new Replayer(rec, future);
    expect(added).toEqual([json]);
    r.advance(rec.endStep);
    const plain = sim('biped');
    const expected = new Replayer({ ...rec, mappings: [...base.mappings, { name: 'squat' }] }, plain);
    expected.advance(rec.endStep);
    expect(r.hash()).toBe(expected.hash());
  });
  test('the physics failing mid-replay', () => {
    const inner = sim('luxo');
    let steps = 0;
    const failing = new Proxy(inner, {
      get(target, key) {
        if (key === 'step') {
          return (n: number) => {
            if ((steps += n) > 100) throw new Error('step 101: the state is not finite');
            target.step(n);
          };
        }
        const value = Reflect.get(target, key);
        return typeof value === 'function' ? value.bind(target) : value;
      },
    });
    const r = new Replayer(live('luxo', 3, 2), failing as unknown as SimLike);
    expect(() => r.advance(400)).toThrow(/The replay stopped between steps \d+ and \d+: step 101: the state is not finite/);
    expect(() => r.advance(400)).toThrow(RecordingError);
  });
});

test('trimToOut keeps the take and its own hash', async () => {
  const full = live('biped', 12, 6);
  const rec: Recording = { ...full, marks: { in: Math.floor(full.endStep / 4), out: Math.floor(full.endStep / 2) } };
  const cut = trimToOut(rec, sim('biped'));
  expect(cut.endStep).toBe(rec.marks.out);
  expect(cut.events.every((e) => e.step <= cut.endStep)).toBe(true);
  expect(cut.finalHash).not.toBe(full.finalHash);
  const r = new Replayer(rec, sim('biped'));
  r.advance(rec.marks.out);
  expect(cut.finalHash).toBe(r.hash());
  expect(replay(await viaLink(cut), sim('biped')).matched).toBe(true);
});

describe('URL size of a 60 s mouse performance (target ≤ 8 KB)', () => {
  test.each([
    ['biped', 1280, 720, 1],
    ['biped', 1280, 720, 2],
    ['luxo', 1920, 1080, 1],
    ['luxo', 900, 600, 1.5],
  ])('%s, %ix%i at %f device px / CSS px', async (character, width, height, dpr) => {
    const size = await mouseLinkBytes(sim(character), { seconds: 60, width, height, dpr });
    console.log(JSON.stringify({ character, width, height, dpr, ...size }));
    expect(size.endStep).toBe(14400);
    expect(size.events).toBeGreaterThan(3300); // the input changes on (nearly) every frame
    expect(size.bytes).toBeLessThanOrEqual(8192);
  });
  test('and it replays', async () => {
    const rec = mousePerformance(sim('biped'), { seconds: 60, dpr: 2, seed: 4 });
    expect(replay(await viaLink(rec), sim('biped')).matched).toBe(true);
  });
});
