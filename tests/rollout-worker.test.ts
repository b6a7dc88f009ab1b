// The worker's message handling (handleRequest), with the real wasm and with physics that misbehave.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { beforeAll, describe, expect, it } from 'vitest';
import { Sim } from '../web/physics';
import { createContext, handleRequest, wasmPhysics, type RolloutPhysics, type RolloutSim } from '../web/workers/rollout';
import { parseReply, parseRequest, transfersOf, type ErrorReply, type ResultsReply } from '../web/workers/protocol';
import { loadWasm } from './support/wasm';

const wasmBytes = () => readFileSync(fileURLToPath(new URL('../physics-wasm/pkg/physics_wasm_bg.wasm', import.meta.url)));
let snapshot: Uint8Array;

beforeAll(async () => {
  await loadWasm();
  const s = new Sim('luxo');
  s.step(10);
  snapshot = s.snapshot();
  s.free();
});

/** Real physics, counting what it is asked to do; `rollout` can be replaced per test. */
function counting(rollout?: (sim: RolloutSim, u: number, v: number, s: number, e: number) => Float64Array) {
  const calls = { init: 0, createSim: [] as string[] };
  const physics: RolloutPhysics = {
    init: (src) => (calls.init++, wasmPhysics.init(src)),
    createSim: (c) => {
      calls.createSim.push(c);
      const sim = wasmPhysics.createSim(c);
      if (!rollout) return sim;
      return { restore: (b) => sim.restore(b), stateHash: () => sim.stateHash(), com: () => sim.com(), setMapping: (m) => sim.setMapping(m), setMirror: (on) => sim.setMirror(on), addMapping: (j) => sim.addMapping(j), free: () => sim.free(), get dt() { return sim.dt; }, rollout: (u, v, s, e) => rollout(sim, u, v, s, e) };
    },
  };
  return { physics, calls };
}

const rolloutMsg = (id: number, samples: { index: number; u: number; v: number }[], extra: Record<string, unknown> = {}) => ({
  id, type: 'rollout', generation: 3, character: 'luxo', snapshot: snapshot.slice(), seconds: 0.2, strobeEvery: 12, samples, ...extra,
});

async function initialised(physics: RolloutPhysics = wasmPhysics) {
  const ctx = createContext(physics);
  const r = await handleRequest({ id: 1, type: 'init', module: wasmBytes() }, ctx);
  expect(r.reply).toEqual({ id: 1, type: 'ready' });
  return ctx;
}

describe('handleRequest', () => {
  it('answers an unknown message type with an error naming it, echoing the id', async () => {
    const ctx = await initialised();
    const r = await handleRequest({ id: 42, type: 'explode' }, ctx);
    expect(r.reply).toMatchObject({ id: 42, type: 'error', fatal: false });
    expect((r.reply as ErrorReply).message).toMatch(/unknown message type 'explode'/);
    expect((await handleRequest('hello', ctx)).reply).toMatchObject({ id: -1, type: 'error' });
  });

  it('initialises once however many inits arrive, and refuses rollouts before init', async () => {
    const { physics, calls } = counting();
    const ctx = createContext(physics);
    expect((await handleRequest(rolloutMsg(1, [{ index: 0, u: 0.5, v: 0.5 }]), ctx)).reply).toMatchObject({ type: 'error', fatal: true, message: 'rollout before init' });
    const [a, b] = await Promise.all([
      handleRequest({ id: 2, type: 'init', module: wasmBytes() }, ctx),
      handleRequest({ id: 3, type: 'init', module: wasmBytes() }, ctx),
    ]);
    expect([a.reply, b.reply]).toEqual([{ id: 2, type: 'ready' }, { id: 3, type: 'ready' }]);
    expect(calls.init).toBe(1);
  });

  it('keeps one Sim per character across requests and transfers every result buffer', async () => {
    const { physics, calls } = counting();
    const ctx = await initialised(physics);
    for (const id of [5, 6]) {
      const out = await handleRequest(rolloutMsg(id, [{ index: 2, u: 0.1, v: 0.9 }, { index: 0, u: 0.9, v: 0.1 }]), ctx);
      const reply = out.reply as ResultsReply;
      expect(reply).toMatchObject({ id, type: 'results', generation: 3 });
      expect(reply.results.map((r) => r.index)).toEqual([2, 0]);
      const raws = reply.results.map((r) => ('raw' in r ? r.raw : null));
      expect(raws.every((r) => r instanceof Float64Array)).toBe(true);
      expect(out.transfer).toEqual(raws.map((r) => r!.buffer));
    }
    expect(calls.createSim).toEqual(['luxo']);
  });

  it('rejects a corrupt snapshot with restore\'s own message, and stays usable', async () => {
    const ctx = await initialised();
    const bad = snapshot.slice();
    bad[bad.length - 3] ^= 0xff;
    const r = await handleRequest(rolloutMsg(7, [{ index: 0, u: 0.5, v: 0.5 }], { snapshot: bad }), ctx);
    expect(r.reply).toMatchObject({ id: 7, type: 'error', fatal: false });
    expect((r.reply as ErrorReply).message).toMatch(/restore/);
    expect((await handleRequest(rolloutMsg(8, [{ index: 0, u: 0.5, v: 0.5 }]), ctx)).reply.type).toBe('results');
    const wrongCharacter = await handleRequest(rolloutMsg(9, [{ index: 0, u: 0.5, v: 0.5 }], { character: 'biped' }), ctx);
    expect(wrongCharacter.reply).toMatchObject({ id: 9, type: 'error', fatal: false });
  });

  it('reports one rollout that throws as that sample\'s error, the others still answered', async () => {
    const { physics } = counting((sim, u, v, s, e) => {
      if (u === 0.25) throw new Error('step: NaN in q');
      return sim.rollout(u, v, s, e);
    });
    const ctx = await initialised(physics);
    const reply = (await handleRequest(rolloutMsg(4, [{ index: 0, u: 0.5, v: 0.5 }, { index: 1, u: 0.25, v: 0.5 }, { index: 2, u: 0.75, v: 0.5 }]), ctx)).reply as ResultsReply;
    expect(reply.results[1]).toEqual({ index: 1, error: 'step: NaN in q' });
    expect('raw' in reply.results[0]! && 'raw' in reply.results[2]!).toBe(true);
  });

  it('treats a wasm trap as fatal, then refuses everything', async () => {
    const { physics } = counting(() => {
      throw new WebAssembly.RuntimeError('unreachable');
    });
    const ctx = await initialised(physics);
    const first = await handleRequest(rolloutMsg(11, [{ index: 0, u: 0.5, v: 0.5 }]), ctx);
    expect(first.reply).toMatchObject({ id: 11, type: 'error', fatal: true });
    expect((first.reply as ErrorReply).message).toMatch(/trap.*unreachable/);
    expect((await handleRequest({ id: 12, type: 'init', module: wasmBytes() }, ctx)).reply).toMatchObject({ id: 12, type: 'error', fatal: true });
  });
});

describe('protocol', () => {
  it('validates requests field by field', () => {
    const good = rolloutMsg(1, [{ index: 0, u: 0.5, v: 0.5 }]);
    // a request comes back as the checked fields only: what the sender added beyond them stays behind
    expect(parseRequest({ ...good, extra: 'ignored', mode: { mirror: true, junk: 1 } })).toStrictEqual({ ...good, mode: { mirror: true } });
    expect(parseRequest({ ...good, snapshot: [1, 2, 3] })).toMatch(/snapshot must be a Uint8Array/);
    expect(parseRequest({ ...good, samples: [{ index: 0, u: NaN, v: 0 }] })).toMatch(/samples/);
    expect(parseRequest({ ...good, id: 1.5 })).toMatch(/integer id/);
    expect(parseRequest({ id: 1, type: 'init', module: 'x' })).toMatch(/module/);
    expect(parseRequest({ ...good, verdictSeconds: 1 })).toStrictEqual({ ...good, verdictSeconds: 1 });
    // the verdict horizon is never before the look-ahead
    expect(parseRequest({ ...good, verdictSeconds: 0.1 })).toMatch(/verdictSeconds must be a finite number ≥ seconds/);
    expect(parseRequest({ ...good, verdictSeconds: 'far' })).toMatch(/verdictSeconds/);
  });

  it('recognises only well-formed replies', () => {
    const raw = new Float64Array(8);
    expect(parseReply({ id: 1, type: 'ready' })).not.toBeNull();
    const results = { id: 1, type: 'results', generation: 2, results: [{ index: 0, raw, hash: 'ab', dt: 0.004, ms: 1 }, { index: 1, error: 'fell' }] };
    expect(parseReply({ ...results, extra: true })).toStrictEqual(results);
    expect(parseReply({ id: 1, type: 'results', generation: 2, results: [{ index: 0, raw: [1, 2], hash: 'ab', dt: 0.004, ms: 1 }] })).toBeNull();
    expect(parseReply({ id: 1, type: 'results', generation: 2 })).toBeNull();
    expect(parseReply({ id: 1, type: 'error', message: 'x' })).toBeNull();
    expect(parseReply({ type: 'ready' })).toBeNull();
    expect(parseReply(null)).toBeNull();
    expect(parseReply({ id: 1, type: 'nonsense' })).toBeNull();
    const beyond = { com: [0.1, 0.4], velocity: [-0.2, 1.5], steps: 117, failed: true };
    const withBeyond = { ...results, results: [{ index: 0, raw, hash: 'ab', dt: 0.004, ms: 1, beyond }] };
    expect(parseReply(withBeyond)).toStrictEqual(withBeyond);
    for (const bad of [{ ...beyond, com: [0.1] }, { ...beyond, velocity: [NaN, 0] }, { ...beyond, steps: -1 }, { ...beyond, failed: 'yes' }, null]) {
      expect(parseReply({ ...results, results: [{ index: 0, raw, hash: 'ab', dt: 0.004, ms: 1, beyond: bad }] })).toBeNull();
    }
  });

  it('transfers the snapshot of a request and the results of a reply', () => {
    const snap = new Uint8Array(16);
    expect(transfersOf({ id: 1, type: 'rollout', generation: 1, character: 'luxo', snapshot: snap, seconds: 1, strobeEvery: 0, samples: [] })).toEqual([snap.buffer]);
    expect(transfersOf({ id: 1, type: 'init', module: new Uint8Array(4) })).toEqual([]);
  });
});
