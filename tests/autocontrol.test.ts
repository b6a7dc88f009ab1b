// Automatic control (paper §4), headless: the real wasm, the browser's core code (sampling,
// scheduler, pool running the worker's own handler, solve), one frame of prediction latency.
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { Sim } from '../web/physics';
import { parseControlBody, patternFor, solve, type AutoInput, type ControlBody, type Objective } from '../web/core/autocontrol';
import { PredictionScheduler } from '../web/core/predictions';
import { samplesFor, inputToPx, type Rect } from '../web/core/sampling';
import { RolloutPool, type WorkerLike } from '../web/workers/pool';
import { createContext, handleRequest } from '../web/workers/rollout';
import type { Request } from '../web/workers/protocol';
import { loadWasm } from './wasm';

const wasm = new Uint8Array(readFileSync(fileURLToPath(new URL('../physics-wasm/pkg/physics_wasm_bg.wasm', import.meta.url))));

/** A Worker in this process: the real handler, answered on the next task as a browser would. */
class LocalWorker implements WorkerLike {
  onmessage: WorkerLike['onmessage'] = null;
  onerror: WorkerLike['onerror'] = null;
  onmessageerror: WorkerLike['onmessageerror'] = null;
  private readonly ctx = createContext();
  postMessage(message: unknown, transfer: Transferable[]): void {
    const msg = structuredClone(message, { transfer }) as Request;
    setTimeout(async () => {
      const out = await handleRequest(msg, this.ctx);
      this.onmessage?.({ data: structuredClone(out.reply, { transfer: out.transfer }) } as MessageEvent);
    }, 0);
  }
  terminate(): void {}
}

const AREA: Rect = { x: 0, y: 0, width: 450, height: 450 };
const SPACING = 75;
const TEMPO = 1 / 3;
const FRAME = 1 / 60;

beforeAll(loadWasm);
const pools: RolloutPool[] = [];
afterAll(() => pools.forEach((p) => p.dispose()));

interface Run {
  failedAt: number | null;
  saturatedFrames: number;
  frames: number;
  autoU: number[];
}

/**
 * Performs for `seconds` of simulated time: the performer's cursor holds u and moves v as
 * `v(t)`; with an objective on, each frame's u comes from the previous frame's predictions.
 */
async function perform(character: string, objective: Objective | null, body: ControlBody, v: (t: number) => number, seconds: number, u = 0.5): Promise<Run> {
  const sim = new Sim(character);
  // a pool per performance, as the app makes one per session: generations start again at 1
  const pool = new RolloutPool({ size: 2, createWorker: () => new LocalWorker(), module: wasm });
  pools.push(pool);
  await pool.ready();
  const scheduler = new PredictionScheduler();
  const run: Run = { failedAt: null, saturatedFrames: 0, frames: 0, autoU: [] };
  const stepsPerFrame = Math.round((TEMPO * FRAME) / sim.dt);
  let pending: Promise<boolean> | null = null;
  let auto: AutoInput | null = null;
  try {
    while (sim.time() < seconds) {
      const cursor = { u, v: v(sim.time()) };
      if (objective) {
        // the previous frame's generation has answered by now (the pool answers within a task)
        if (pending) await pending;
        scheduler.tick();
        const view = scheduler.view();
        if (view.generation !== null) {
          const samples = view.predictions.map((p) => ({ u: p.u, v: p.v, failed: p.failed, pose: p.result?.final ?? null }));
          auto = solve(objective, body, samples, cursor);
          if (auto.saturated) run.saturatedFrames++;
          run.autoU.push(auto.u);
        }
        const at = inputToPx(cursor.u, cursor.v, AREA);
        const samples = samplesFor(patternFor(objective), at, SPACING, AREA);
        pending = pool.run(scheduler.issue({ character, snapshot: sim.snapshot(), samples, lookahead: 0.35 })).then((a) => scheduler.receive(a));
      }
      sim.setInput(auto ? auto.u : cursor.u, cursor.v);
      sim.step(stepsPerFrame);
      run.frames++;
      if (sim.failed()) {
        run.failedAt = sim.time();
        break;
      }
    }
    if (pending) await pending;
    return run;
  } finally {
    sim.free();
  }
}

/** the character's control data; read once the wasm is loaded */
function control(character: string): { body: ControlBody; balance: Objective } {
  const body = parseControlBody(Sim.characterSpec(character));
  const balance = body.objectives.find((o) => o.id === 'balance');
  if (!balance) throw new Error(`${character} has no balance objective`);
  return { body, balance };
}

describe('automatic balance, biped (COM over the feet on the ankle axis)', () => {
  // the paper's task: the performer moves only vertically, crouch ↔ stand at 0.5 Hz
  const squat = (t: number) => 0.5 + 0.5 * Math.cos(2 * Math.PI * 0.5 * t);

  it('without it, the 0.5 Hz squat falls within 30 s', async () => {
    const { body } = control('biped');
    const run = await perform('biped', null, body, squat, 30);
    expect(run.failedAt).not.toBeNull();
    expect(run.failedAt!).toBeLessThan(30);
  });

  it('with it, the same squat never falls in 30 s', async () => {
    const { body, balance } = control('biped');
    const run = await perform('biped', balance, body, squat, 30);
    expect(run.failedAt).toBeNull();
    expect(run.frames).toBeGreaterThanOrEqual(30 / (TEMPO * FRAME) - 1);
    // it really steers: the automatic u moves about, and mostly finds a bracket
    const spread = Math.max(...run.autoU) - Math.min(...run.autoU);
    expect(spread).toBeGreaterThan(0.1);
    expect(run.saturatedFrames / run.frames).toBeLessThan(0.5);
  }, 120_000);
});

describe('automatic balance, Luxo (COM over the base while the performer pumps hops)', () => {
  // The task: hop in place. The performer pumps the vertical axis at 0.6 Hz, crouching for 60 %
  // of each cycle and extending for the rest (each extension is a hop), and holds the cursor a
  // little off centre, as a hand does. Left alone, the lean makes every hop land off balance and
  // the lamp falls on its shade within a few hops; with the lean axis driven to keep the COM over
  // the base at the look-ahead, it keeps hopping in place.
  const pump = (t: number) => ((t * 0.6) % 1 < 0.6 ? 0 : 1);

  for (const u of [0.6, 0.4]) {
    it(`cursor at u = ${u}: without it, the hops fall within 30 s`, async () => {
      const { body } = control('luxo');
      const run = await perform('luxo', null, body, pump, 30, u);
      expect(run.failedAt).not.toBeNull();
    });

    it(`cursor at u = ${u}: with it, the lamp hops for 30 s without falling`, async () => {
      const { body, balance } = control('luxo');
      const run = await perform('luxo', balance, body, pump, 30, u);
      expect(run.failedAt).toBeNull();
      expect(Math.max(...run.autoU) - Math.min(...run.autoU)).toBeGreaterThan(0.05);
    }, 120_000);
  }
});

describe('solve', () => {
  const body: ControlBody = { masses: [1], objectives: [] };
  const upright: Objective = { id: 'upright', label: '', axis: 'u', target: 0, measure: { kind: 'linkAngle', link: 0 } };
  const at = (u: number, angle: number, failed = false) => ({ u, v: 0.3, failed, pose: [0, 0, angle] });

  it('interpolates linearly between the bracketing samples', () => {
    const r = solve(upright, body, [at(0.4, 0.2), at(0.5, 0.1), at(0.6, -0.3)], { u: 0.5, v: 0.3 });
    expect(r.saturated).toBe(false);
    expect(r.u).toBeCloseTo(0.5 + 0.1 * (0.1 / 0.4), 12);
    expect(r.v).toBe(0.3);
  });

  it('ignores failed samples, and saturates at the best sample without a bracket', () => {
    const r = solve(upright, body, [at(0.4, 0.2), at(0.5, 0.1), at(0.6, -0.3, true)], { u: 0.5, v: 0.3 });
    expect(r).toEqual({ objective: 'upright', u: 0.5, v: 0.3, saturated: true });
    const none = solve(upright, body, [at(0.4, 0.2, true)], { u: 0.45, v: 0.3 });
    expect(none).toEqual({ objective: 'upright', u: 0.45, v: 0.3, saturated: true });
  });

  it('picks the bracket nearest the cursor when the objective crosses twice', () => {
    const r = solve(upright, body, [at(0.2, -0.1), at(0.4, 0.1), at(0.6, 0.1), at(0.8, -0.1)], { u: 0.7, v: 0.3 });
    expect(r.u).toBeCloseTo(0.7, 12);
  });
});
