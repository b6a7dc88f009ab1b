// Golden recordings of format version 1, committed under tests/fixtures/recordings/: they must
// decode and replay to their hash forever. A failure here means the format or the physics
// changed; the new values are printed, and after a deliberate change
//   UPDATE_GOLDEN=1 npx vitest run tests/recording-golden
// rewrites the fixtures (links, hashes and the replay scripts for the native Rust test).
import { beforeAll, describe, expect, test } from 'vitest';
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { loadWasm } from './support/wasm';
import { Sim } from '../web/physics';
import { FORMAT_VERSION, inputIndex, type Recording } from '../web/core/recording/model';
import { inputGrid, unpack, writeBody } from '../web/core/recording/codec';
import { fromBase64url, fromFragment, recordingParam, toFragment } from '../web/core/recording/link';
import { replay, type SimLike } from '../web/core/recording/replay';
import { Recorder } from '../web/core/recording/recorder';
import { formatReplayScript, toReplayScript, type ReplayScript } from '../web/core/recording/script';
import { mousePerformance, randomPerformance } from '../web/core/recording/random';

const DIR = fileURLToPath(new URL('./fixtures/recordings/', import.meta.url));
const UPDATE = process.env.UPDATE_GOLDEN === '1';

/** every kind of event, the edge cases of the semantics, at a fixed, readable script */
function handmade(sim: SimLike): Recording {
  sim.setGainScale(0.5);
  sim.setMapping('cossack');
  sim.setMirror(true);
  const r = new Recorder(sim);
  for (let f = 0; f < 600; f++) {
    const auto = f >= 200 && f < 300;
    r.input(0.5 + 0.35 * Math.sin(f / 23), 0.55 + 0.3 * Math.cos(f / 31), auto);
    if (f === 150) r.mapping('squat');
    if (f === 400) r.mapping('cossack');
    if (f === 250 || f === 260) r.mirror(!sim.mirror());
    if (f === 300) r.gainScale(1.25);
    if (f === 500) r.gainScale(0.75);
    // paused for a while (several inputs land on one step), then slow tempo, then real time
    sim.step(f >= 100 && f < 110 ? 0 : f >= 450 && f < 500 ? 1 + (f % 2) : 4);
  }
  // events at the end step are applied before the final hash
  r.input(0.1, 0.9);
  r.mirror(!sim.mirror());
  return r.take({ name: 'handmade: every kind of event', marks: { in: 240, out: 2000 } });
}

interface Spec {
  readonly name: string;
  readonly about: string;
  readonly character: string;
  readonly make: (sim: SimLike) => Recording;
}

const SPECS: Spec[] = [
  { name: 'luxo-random', about: 'randomPerformance(luxo, seed 1113, ≤ 8 s): random walk, jumps, auto runs, mirror and gain changes', character: 'luxo', make: (s) => randomPerformance(s, 1113, { maxSeconds: 8 }) },
  { name: 'biped-random', about: 'randomPerformance(biped, seed 2203, ≤ 12 s): as above with mapping switches', character: 'biped', make: (s) => randomPerformance(s, 2203, { maxSeconds: 12 }) },
  { name: 'biped-mouse', about: 'mousePerformance(biped, 10 s, 1280×720 at 1×): input on every frame, on the pixel lattice', character: 'biped', make: (s) => mousePerformance(s, { seconds: 10, seed: 3 }) },
  { name: 'luxo-mouse-hidpi', about: 'mousePerformance(luxo, 6 s, 1000×700 at 2×): half-pixel lattice', character: 'luxo', make: (s) => mousePerformance(s, { seconds: 6, seed: 5, width: 1000, height: 700, dpr: 2 }) },
  { name: 'biped-handmade', about: 'start gain 0.5, cossack, mirrored; pause, slow tempo, auto, switches, gain changes, events at the end step', character: 'biped', make: handmade },
  {
    name: 'luxo-still',
    about: 'no events: two seconds of the lamp settling under its start input',
    character: 'luxo',
    make: (s) => {
      const r = new Recorder(s);
      s.step(480);
      return r.take({ name: 'still' });
    },
  },
];

interface Golden {
  readonly about: string;
  readonly format: number;
  readonly link: string;
  readonly finalHash: string;
  readonly endStep: number;
  readonly events: number;
}

function withSim<T>(character: string, f: (sim: Sim) => T): T {
  const sim = new Sim(character);
  try {
    return f(sim);
  } finally {
    sim.free();
  }
}

/** The replay script interpreted on its own, as a native test would, without the codec. */
function runScript(s: ReplayScript): string {
  return withSim(s.character, (sim) => {
    const bits = (hex: string) => {
      const v = new DataView(new ArrayBuffer(8));
      v.setBigUint64(0, BigInt(`0x${hex}`));
      return v.getFloat64(0);
    };
    sim.setGainScale(bits(s.gainScaleBits));
    sim.setMapping(s.start.mapping);
    sim.setMirror(s.start.mirror);
    sim.setInput(s.start.ku / 65535, s.start.kv / 65535);
    let next = 0;
    for (let step = 0; step <= s.endStep; step++) {
      for (; next < s.events.length && s.events[next].step === step; next++) {
        const e = s.events[next];
        if (e.kind === 'input') sim.setInput(e.ku / 65535, e.kv / 65535);
        else if (e.kind === 'mapping') sim.setMapping(e.mapping);
        else if (e.kind === 'mirror') sim.setMirror(e.mirror);
        else sim.setGainScale(bits(e.gainScaleBits));
      }
      if (step < s.endStep) sim.step(1);
    }
    expect(next).toBe(s.events.length);
    return sim.stateHash();
  });
}

beforeAll(async () => {
  await loadWasm();
  if (!UPDATE) return;
  mkdirSync(DIR, { recursive: true });
  for (const spec of SPECS) {
    const rec = withSim(spec.character, (sim) => spec.make(sim));
    const golden: Golden = { about: spec.about, format: FORMAT_VERSION, link: await toFragment(rec), finalHash: rec.finalHash, endStep: rec.endStep, events: rec.events.length };
    writeFileSync(`${DIR}${spec.name}.golden.json`, `${JSON.stringify(golden, null, 2)}\n`);
    writeFileSync(`${DIR}${spec.name}.replay.json`, formatReplayScript(toReplayScript(rec)));
    console.log(`wrote ${spec.name}: ${rec.endStep} steps, ${rec.events.length} events, ${golden.link.length} bytes, hash ${rec.finalHash}`);
  }
});

describe('golden recordings, format version 1', () => {
  test('there are at least five, one pair of files each', () => {
    expect(SPECS.length).toBeGreaterThanOrEqual(5);
    for (const s of SPECS) {
      expect(existsSync(`${DIR}${s.name}.golden.json`), `${s.name}.golden.json`).toBe(true);
      expect(existsSync(`${DIR}${s.name}.replay.json`), `${s.name}.replay.json`).toBe(true);
    }
  });

  test.each(SPECS.map((s) => [s.name, s] as const))('%s decodes and replays to its hash', async (name, spec) => {
    const golden = JSON.parse(readFileSync(`${DIR}${name}.golden.json`, 'utf8')) as Golden;
    const rec = await fromFragment(golden.link, { characters: Sim.characters() });
    const body = await unpack(fromBase64url(recordingParam(golden.link)));
    const rewritten = writeBody(rec);
    const sameBody = Buffer.from(rewritten).equals(Buffer.from(body));
    const result = withSim(rec.character, (sim) => replay(rec, sim));
    // say everything that changed before the first assertion stops the test
    if (!sameBody) console.error(`golden ${name}: the encoder now writes a different body for the same recording (${rewritten.length} bytes, was ${body.length}); new link ${await toFragment(rec)}`);
    if (result.hash !== golden.finalHash || rec.finalHash !== golden.finalHash) {
      console.error(`golden ${name}: replay hash ${result.hash}, link says ${rec.finalHash}, fixture expects ${golden.finalHash}. If the physics changed deliberately: UPDATE_GOLDEN=1 npx vitest run tests/recording-golden`);
    }
    expect(golden.format).toBe(1);
    expect(rec.character).toBe(spec.character);
    expect(rec.endStep).toBe(golden.endStep);
    expect(rec.events.length).toBe(golden.events);
    // the format, pinned: today's encoder writes exactly the body that the link holds
    expect(sameBody).toBe(true);
    // the physics, pinned
    expect(result.hash).toBe(golden.finalHash);
    expect(rec.finalHash).toBe(golden.finalHash);
    expect(result.matched).toBe(true);

    // the plain script agrees with the link, and replays on its own to the same hash
    const script = JSON.parse(readFileSync(`${DIR}${name}.replay.json`, 'utf8')) as ReplayScript;
    expect(script).toStrictEqual(toReplayScript(rec));
    expect(script.expectedHash).toBe(golden.finalHash);
    const scripted = runScript(script);
    if (scripted !== golden.finalHash) console.error(`golden ${name}: the replay script gives ${scripted}, expected ${golden.finalHash}`);
    expect(scripted).toBe(golden.finalHash);
  });

  test('the set covers what the format can say', async () => {
    const kinds = new Set<string>();
    let auto = false;
    let atEnd = false;
    let sameStep = false;
    const grids = new Set<number>();
    for (const s of SPECS) {
      const golden = JSON.parse(readFileSync(`${DIR}${s.name}.golden.json`, 'utf8')) as Golden;
      const rec = await fromFragment(golden.link);
      rec.events.forEach((e, i) => {
        kinds.add(e.kind);
        if (e.kind === 'input' && e.auto) auto = true;
        if (e.step === rec.endStep) atEnd = true;
        if (i > 0 && rec.events[i - 1].step === e.step) sameStep = true;
      });
      const us = rec.events.flatMap((e) => (e.kind === 'input' ? [inputIndex(e.u)] : []));
      grids.add(inputGrid(us));
    }
    expect([...kinds].sort()).toEqual(['gain', 'input', 'mapping', 'mirror']);
    expect(auto && atEnd && sameStep).toBe(true);
    // both input codings: on a pixel lattice (mouse) and free (random walks)
    expect(grids.has(65535)).toBe(true);
    expect([...grids].some((n) => n < 65535)).toBe(true);
  });
});
