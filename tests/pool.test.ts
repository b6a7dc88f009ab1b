// The worker pool against fake Workers that run the real worker code (handleRequest, real wasm)
// asynchronously, through structuredClone with transfers as a browser would, and that can be told
// to hang, throw or post garbage.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { afterEach, beforeAll, describe, expect, it, vi } from 'vitest';
import { Sim } from '../web/physics';
import { PredictionScheduler, type GenerationAnswer, type RolloutJob, type SampleAnswer } from '../web/core/predictions/predictions';
import { samplesFor } from '../web/core/sampling';
import { RolloutPool, poolSize, type WorkerLike } from '../web/workers/pool';
import { createContext, handleRequest } from '../web/workers/rollout';
import type { Request, RolloutRequest } from '../web/workers/protocol';
import { loadWasm } from './support/wasm';

const wasm = new Uint8Array(readFileSync(fileURLToPath(new URL('../physics-wasm/pkg/physics_wasm_bg.wasm', import.meta.url))));
const sleep = (ms: number) => new Promise((r) => setTimeout(r, ms));

type Behaviour = 'ok' | 'hang' | 'throw' | 'garbage' | { delayMs: number };
/** decides how worker `w` (creation order) treats its `k`-th rollout request */
type Plan = (w: number, k: number, msg: RolloutRequest) => Behaviour;

class FakeWorker implements WorkerLike {
  onmessage: WorkerLike['onmessage'] = null;
  onerror: WorkerLike['onerror'] = null;
  onmessageerror: WorkerLike['onmessageerror'] = null;
  terminated = false;
  readonly rollouts: RolloutRequest[] = [];
  private readonly ctx = createContext();

  constructor(readonly n: number, private readonly plan: Plan) {}

  postMessage(message: unknown, transfer: Transferable[]): void {
    if (this.terminated) throw new Error('postMessage on a terminated worker');
    // as the browser does: a copy arrives, and the sender's transferred buffers are detached
    const msg = structuredClone(message, { transfer }) as Request;
    const behaviour: Behaviour = msg.type === 'rollout' ? this.plan(this.n, this.rollouts.push(msg) - 1, msg) : 'ok';
    setTimeout(async () => {
      if (this.terminated || behaviour === 'hang') return;
      if (behaviour === 'throw') return void this.onerror?.({ message: 'boom', preventDefault() {} } as unknown as ErrorEvent);
      if (behaviour === 'garbage') return void this.onmessage?.({ data: { id: 'nonsense', results: 7 } } as MessageEvent);
      const out = await handleRequest(msg, this.ctx);
      if (typeof behaviour === 'object') await sleep(behaviour.delayMs);
      if (this.terminated) return;
      this.onmessage?.({ data: structuredClone(out.reply, { transfer: out.transfer }) } as MessageEvent);
    }, 0);
  }

  terminate(): void {
    this.terminated = true;
  }
}

function fakes(plan: Plan = () => 'ok') {
  const workers: FakeWorker[] = [];
  return { workers, createWorker: () => (workers.push(new FakeWorker(workers.length, plan)), workers[workers.length - 1]!) };
}

const pools: RolloutPool[] = [];
function pool(size: number, plan?: Plan, minTimeoutMs = 250) {
  const f = fakes(plan);
  const p = new RolloutPool({ size, createWorker: f.createWorker, module: wasm, minTimeoutMs });
  pools.push(p);
  return { pool: p, workers: f.workers };
}
afterEach(() => {
  for (const p of pools.splice(0)) p.dispose();
});

let snapA: Uint8Array;
let snapB: Uint8Array;
beforeAll(async () => {
  await loadWasm();
  const s = new Sim('luxo');
  s.setInput(0.3, 0.6);
  s.step(50);
  snapA = s.snapshot();
  s.step(50);
  snapB = s.snapshot();
  s.free();
});

const UV: [number, number][] = [[0.5, 0.5], [0.3, 0.5], [0.7, 0.5], [0.5, 0.7], [0.5, 0.3]];
const job = (generation: number, snapshot: Uint8Array, uv = UV, seconds = 0.3): RolloutJob => ({
  generation, character: 'luxo', snapshot, samples: uv.map(([u, v]) => ({ u, v })), seconds, verdictSeconds: seconds, strobeEvery: 12,
});

/** the final-state hash the main simulation would reach: the oracle, computed here directly */
function truth(snapshot: Uint8Array, [u, v]: [number, number], seconds = 0.3): string {
  const s = new Sim('luxo');
  try {
    s.restore(snapshot);
    s.rollout(u, v, seconds, 0);
    return s.stateHash();
  } finally {
    s.free();
  }
}

const hashes = (a: GenerationAnswer) => a.answers.map((x) => (x.status === 'ok' ? x.result.hash : x.status));
const statuses = (a: GenerationAnswer) => a.answers.map((x: SampleAnswer) => x.status);

describe('RolloutPool', () => {
  it('sizes itself from hardwareConcurrency', () => {
    expect([undefined, 0, 1, 2, 3, 4, 8, 32, NaN].map(poolSize)).toEqual([2, 1, 1, 2, 2, 3, 7, 8, 2]);
  });

  it('splits a job round-robin across the workers and answers every sample exactly', async () => {
    const { pool: p, workers } = pool(3);
    await p.ready();
    const j = job(1, snapA);
    const a = await p.run(j);
    expect(a).toMatchObject({ generation: 1, superseded: false });
    expect(hashes(a)).toEqual(UV.map((uv) => truth(snapA, uv)));
    expect(workers.map((w) => w.rollouts.map((r) => r.samples.map((s) => s.index)))).toEqual([[[0, 3]], [[1, 4]], [[2]]]);
    // each worker got its own transferred copy; the caller's snapshot is intact
    expect(j.snapshot.byteLength).toBe(snapA.byteLength);
    expect(p.cost.A).toBeGreaterThan(0);
  });

  it('drops the answers of a superseded generation and never mixes them into the newer one', async () => {
    const { pool: p } = pool(2, (_w, _k, msg) => (msg.generation === 1 ? { delayMs: 40 } : 'ok'));
    await p.ready();
    const first = p.run(job(1, snapA));
    await sleep(5); // generation 1 is with the workers
    const second = p.run(job(2, snapB));
    const a1 = await first;
    expect(a1.superseded).toBe(true);
    const a2 = await second;
    expect(a2.superseded).toBe(false);
    expect(a2.generation).toBe(2);
    const expectedB = UV.map((uv) => truth(snapB, uv));
    expect(hashes(a2)).toEqual(expectedB);
    expect(expectedB.some((h, i) => h === truth(snapA, UV[i]!))).toBe(false);
    // generation 1's late answers arrive (one worker may finish generation 2 before the other's
    // late answer lands) and are counted as stale, all of them
    await vi.waitFor(() => expect(p.stats.stale).toBe(UV.length));
  });

  it('terminates a hanging worker, reports its samples as timed out, replaces it, and answers later jobs', async () => {
    const { pool: p, workers } = pool(2, (w, k) => (w === 0 && k === 0 ? 'hang' : 'ok'), 250);
    await p.ready();
    const t0 = performance.now();
    const a1 = await p.run(job(1, snapA));
    expect(performance.now() - t0).toBeGreaterThanOrEqual(249);
    expect(statuses(a1)).toEqual(['timeout', 'ok', 'timeout', 'ok', 'timeout']);
    expect(workers[0]!.terminated).toBe(true);
    expect(workers).toHaveLength(3);
    expect(p.stats).toMatchObject({ timeouts: 1, respawns: 1 });
    const a2 = await p.run(job(2, snapB));
    expect(hashes(a2)).toEqual(UV.map((uv) => truth(snapB, uv)));
    expect(workers[2]!.rollouts.length).toBeGreaterThan(0);
  });

  it('replaces a worker that throws or posts garbage; its samples are errors, the rest answer', async () => {
    const { pool: p, workers } = pool(3, (w, k) => (k > 0 ? 'ok' : w === 0 ? 'throw' : w === 1 ? 'garbage' : 'ok'));
    await p.ready();
    const a1 = await p.run(job(1, snapA));
    expect(statuses(a1)).toEqual(['error', 'error', 'ok', 'error', 'error']);
    expect(p.stats).toMatchObject({ crashes: 1, garbage: 1, respawns: 2 });
    expect(workers.slice(0, 2).every((w) => w.terminated)).toBe(true);
    const a2 = await p.run(job(2, snapB));
    expect(hashes(a2)).toEqual(UV.map((uv) => truth(snapB, uv)));
  });

  it('gives up on a slot whose worker never starts, and still answers (with errors) when none is left', async () => {
    const f = fakes();
    const broken = (): WorkerLike => {
      const w = f.createWorker();
      w.postMessage = () => setTimeout(() => w.onmessage?.({ data: { id: -5, type: 'ready' } } as MessageEvent), 0);
      return w;
    };
    const p = new RolloutPool({ size: 1, createWorker: broken, module: wasm, maxStartFailures: 3 });
    pools.push(p);
    await p.ready();
    expect(p.size).toBe(0);
    expect(f.workers).toHaveLength(3);
    const a = await p.run(job(1, snapA));
    expect(statuses(a)).toEqual(UV.map(() => 'error'));
  });

  it('survives a Worker constructor that throws', async () => {
    let calls = 0;
    const p = new RolloutPool({ size: 2, module: wasm, createWorker: () => { calls++; throw new Error('CSP'); } });
    pools.push(p);
    await p.ready();
    expect([p.size, calls, p.stats.crashes]).toEqual([0, 6, 6]);
    expect(statuses(await p.run(job(1, snapA)))).toEqual(UV.map(() => 'error'));
  });

  it('refuses generations that do not increase, answers an empty job at once, and cancels on request', async () => {
    const { pool: p, workers } = pool(1);
    await p.run(job(5, snapA));
    expect(() => p.run(job(5, snapA))).toThrow(/not newer/);
    expect(await p.run(job(6, snapA, []))).toMatchObject({ generation: 6, answers: [], superseded: false });
    const sent = workers[0]!.rollouts.length;
    const cancelled = p.run(job(7, snapA));
    p.cancel();
    expect(await cancelled).toMatchObject({ generation: 7, superseded: true });
    // the one batch already sent still runs; its answers are dropped
    await vi.waitFor(() => expect(p.stats.stale).toBe(UV.length));
    expect(workers[0]!.rollouts.length).toBe(sent + 1);
  });
});

describe('PredictionScheduler with the pool', () => {
  it('displays only whole generations, each exactly the oracle of its own snapshot', async () => {
    let seed = 7;
    const rnd = () => ((seed = (seed * 1103515245 + 12345) % 2 ** 31) / 2 ** 31);
    const { pool: p } = pool(2, () => (rnd() < 0.15 ? 'hang' : { delayMs: Math.floor(rnd() * 12) }), 30);
    await p.ready();
    const scheduler = new PredictionScheduler({ strobeEvery: 0 });
    const main = new Sim('luxo');
    const area = { x: 0, y: 0, width: 600, height: 400 };
    const issuedSnapshots = new Map<number, Uint8Array>();
    const shown: number[] = [];
    try {
      for (let frame = 0; frame < 60; frame++) {
        scheduler.tick();
        const cursor = { x: 300 + 120 * Math.sin(frame / 7), y: 200 + 80 * Math.cos(frame / 5) };
        const samples = samplesFor('cross5', cursor, 75, area);
        main.setInput(samples[0]!.u, samples[0]!.v);
        main.step(4);
        if (scheduler.canIssue) {
          const j = scheduler.issue({ character: 'luxo', snapshot: main.snapshot(), samples, lookahead: 0.2 });
          issuedSnapshots.set(j.generation, j.snapshot);
          void p.run(j).then((a) => scheduler.receive(a));
        }
        await sleep(4);
        const view = scheduler.view();
        if (view.generation === null) continue;
        if (shown.at(-1) !== view.generation) shown.push(view.generation);
        expect(view.age).toBeGreaterThanOrEqual(1);
        for (const pr of view.predictions) {
          expect(pr.generation).toBe(view.generation);
          if (pr.result) expect(pr.result.hash).toBe(truth(issuedSnapshots.get(view.generation)!, [pr.u, pr.v], 0.2));
        }
      }
    } finally {
      main.free();
    }
    // several generations went by, in order, and some samples timed out along the way
    expect(shown.length).toBeGreaterThan(5);
    expect([...shown].sort((a, b) => a - b)).toEqual(shown);
    expect(p.stats.timeouts).toBeGreaterThan(0);
  });
});
