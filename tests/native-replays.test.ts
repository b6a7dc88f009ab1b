// 50 generated random performances, compacted into one fixture that the native Rust test
// (physics-wasm/tests/replays.rs) replays too, so every one reaches its recorded hash natively
// and in wasm. Regenerate deliberately with UPDATE_GOLDEN=1 after a physics change.
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { beforeAll, describe, expect, it } from 'vitest';
import { Sim } from '../web/physics';
import { randomPerformance } from '../web/core/recording/random';
import { inputIndex, type Recording } from '../web/core/recording/model';
import { replay } from '../web/core/recording/replay';
import { loadWasm } from './support/wasm';

const FILE = fileURLToPath(new URL('./fixtures/recordings/random-50.replays.json', import.meta.url));

type Row = [number, 'i', number, number] | [number, 'm', string] | [number, 'r', boolean] | [number, 'g', string];
interface Compact {
  character: string;
  gainScaleBits: string;
  mappings: string[];
  start: { mapping: string; mirror: boolean; ku: number; kv: number };
  endStep: number;
  expectedHash: string;
  events: Row[];
}

const bits = (x: number) => {
  const b = new DataView(new ArrayBuffer(8));
  b.setFloat64(0, x);
  return b.getBigUint64(0).toString(16).padStart(16, '0');
};
const fromBits = (hex: string) => {
  const b = new DataView(new ArrayBuffer(8));
  b.setBigUint64(0, BigInt(`0x${hex}`));
  return b.getFloat64(0);
};

function compact(rec: Recording): Compact {
  const names = rec.mappings.map((m) => m.name);
  return {
    character: rec.character,
    gainScaleBits: bits(rec.gainScale),
    mappings: names,
    start: { mapping: names[rec.startMapping]!, mirror: rec.startMirror, ku: inputIndex(rec.startInput.u), kv: inputIndex(rec.startInput.v) },
    endStep: rec.endStep,
    expectedHash: rec.finalHash,
    events: rec.events.map((e): Row => {
      switch (e.kind) {
        case 'input':
          return [e.step, 'i', inputIndex(e.u), inputIndex(e.v)];
        case 'mapping':
          return [e.step, 'm', names[e.index]!];
        case 'mirror':
          return [e.step, 'r', e.on];
        case 'gain':
          return [e.step, 'g', bits(e.scale)];
      }
    }),
  };
}

/** The replay semantics of docs/recording-format.md, written out again on the compact form. */
function play(c: Compact): string {
  const sim = new Sim(c.character);
  try {
    sim.setGainScale(fromBits(c.gainScaleBits));
    sim.setMapping(c.start.mapping);
    sim.setMirror(c.start.mirror);
    sim.setInput(c.start.ku / 65535, c.start.kv / 65535);
    let next = 0;
    for (let s = 0; s <= c.endStep; s++) {
      while (next < c.events.length && c.events[next]![0] === s) {
        const e = c.events[next++]!;
        if (e[1] === 'i') sim.setInput(e[2] / 65535, e[3] / 65535);
        else if (e[1] === 'm') sim.setMapping(e[2]);
        else if (e[1] === 'r') sim.setMirror(e[2]);
        else sim.setGainScale(fromBits(e[2]));
      }
      if (s < c.endStep) sim.step(1);
    }
    return sim.stateHash();
  } finally {
    sim.free();
  }
}

beforeAll(loadWasm);

describe('random performances shared with the native replay test', () => {
  it('the fixture holds 50 performances that replay to their hash in wasm', () => {
    if (process.env.UPDATE_GOLDEN || !existsSync(FILE)) {
      const all: Compact[] = [];
      for (let i = 0; i < 50; i++) {
        const sim = new Sim(i % 2 ? 'biped' : 'luxo');
        try {
          all.push(compact(randomPerformance(sim, 5000 + i, { maxSeconds: 6 })));
        } finally {
          sim.free();
        }
      }
      writeFileSync(FILE, `${JSON.stringify({ about: 'see tests/native-replays.test.ts', performances: all })}\n`);
    }
    const { performances } = JSON.parse(readFileSync(FILE, 'utf8')) as { performances: Compact[] };
    expect(performances.length).toBe(50);
    const events = performances.reduce((n, p) => n + p.events.length, 0);
    expect(events).toBeGreaterThan(50 * 100);
    for (const p of performances) expect(play(p), `${p.character} ending at step ${p.endStep}`).toBe(p.expectedHash);
  });

  it('the compact replay agrees with the recording replayer', () => {
    const sim = new Sim('biped');
    const rec = randomPerformance(sim, 77, { maxSeconds: 3 });
    sim.free();
    const fresh = new Sim('biped');
    try {
      expect(replay(rec, fresh).hash).toBe(play(compact(rec)));
    } finally {
      fresh.free();
    }
  });
});
