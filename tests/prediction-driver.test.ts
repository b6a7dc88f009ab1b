// The per-frame prediction driver against a pool whose answers the test hands out by hand: when a
// generation is issued, when one is not (nothing changed), what invalidates, age and refresh.
import { describe, expect, it } from 'vitest';
import { quantise } from '../web/core/recording';
import { PredictionDriver, type FrameQuestion, type PoolLike } from '../web/core/predictions/prediction-driver';
import type { GenerationAnswer, RolloutJob, RolloutResult, SampleAnswer } from '../web/core/predictions/predictions';

function result(over: Partial<RolloutResult> = {}): RolloutResult {
  return { stepsTaken: 63, failed: false, good: false, frames: 0, links: 1, strobe: new Float64Array(0), final: new Float64Array(3), seconds: 0.35, simulated: 0.35, fallsAt: null, motion: null, hash: 'h', ms: 0.5, ...over };
}

/** A pool that keeps every job until the test answers it. */
class HandPool implements PoolLike {
  readonly size = 1;
  readonly jobs: RolloutJob[] = [];
  cancels = 0;
  private readonly pending = new Map<number, (a: GenerationAnswer) => void>();
  run(job: RolloutJob): Promise<GenerationAnswer> {
    this.jobs.push(job);
    return new Promise((resolve) => this.pending.set(job.generation, resolve));
  }
  cancel(): void {
    this.cancels++;
  }
  /** Answers the latest job; `each` decides every sample's answer. */
  async answer(each: (i: number) => SampleAnswer = () => ({ status: 'ok', result: result() }), superseded = false): Promise<void> {
    const job = this.jobs[this.jobs.length - 1]!;
    const resolve = this.pending.get(job.generation)!;
    this.pending.delete(job.generation);
    resolve({ generation: job.generation, answers: job.samples.map((_, i) => each(i)), superseded, wallMs: 3 });
    await Promise.resolve(); // let the driver's .then run
    await Promise.resolve();
  }
}

const square = { x: 100, y: 100, size: 400 };
function question(over: Partial<FrameQuestion> = {}): FrameQuestion {
  return {
    on: true,
    epoch: 'e1',
    character: 'luxo',
    stateHash: 'aaaa',
    steps: 10,
    snapshot: () => new Uint8Array([1, 2, 3]),
    cursor: { x: 300, y: 300 },
    square,
    pattern: 'cross5',
    spacing: 75,
    lookahead: 0.35,
    ...over,
  };
}

describe('PredictionDriver', () => {
  it('issues from the frame\'s question and shows the set once it is back, at age 1', async () => {
    const pool = new HandPool();
    const d = new PredictionDriver(pool);
    d.frame(question(), 0);
    expect(pool.jobs).toHaveLength(1);
    expect(pool.jobs[0]!.samples).toHaveLength(5);
    expect(pool.jobs[0]!.seconds).toBe(0.35);
    expect(d.displayed()).toBeNull();
    expect(d.issuedGeneration).toBe(1);
    await pool.answer();
    d.frame(question({ stateHash: 'bbbb', steps: 11 }), 16);
    const shown = d.displayed()!;
    expect(shown.generation).toBe(1);
    expect(shown.age).toBe(1);
    expect(shown.current).toBe(false); // the state moved on since
    expect(shown.source).toMatchObject({ stateHash: 'aaaa', steps: 10, pattern: 'cross5', spacing: 75 });
    expect(pool.jobs).toHaveLength(2); // and the next one is out
  });

  it('does not re-ask an unchanged question (paused, pointer still), and asks as soon as anything changes', async () => {
    const pool = new HandPool();
    const d = new PredictionDriver(pool);
    d.frame(question(), 0);
    await pool.answer();
    for (let k = 0; k < 30; k++) d.frame(question(), k);
    expect(pool.jobs).toHaveLength(1);
    // still exact, so as fresh as it gets however long it has been
    expect(d.displayed()).toMatchObject({ generation: 1, age: 1, current: true });

    const changes: Partial<FrameQuestion>[] = [
      { cursor: { x: 301, y: 300 } },
      { lookahead: 0.4 },
      { pattern: 'line3h' },
      { spacing: 80 },
      { stateHash: 'cccc' },
      { character: 'biped', epoch: 'e2' },
    ];
    let q = question();
    for (const change of changes) {
      q = { ...q, ...change };
      const before = pool.jobs.length;
      d.frame(q, 0);
      expect(pool.jobs.length, JSON.stringify(change)).toBe(before + 1);
      await pool.answer();
      d.frame(q, 0); // the same again: nothing new
      expect(pool.jobs.length, JSON.stringify(change)).toBe(before + 1);
    }
  });

  it('asks the same question again when a sample came back missing or errored (a worker died)', async () => {
    const pool = new HandPool();
    const d = new PredictionDriver(pool);
    d.frame(question(), 0);
    await pool.answer((i) => (i === 2 ? { status: 'timeout' } : { status: 'ok', result: result() }));
    d.frame(question(), 1);
    expect(pool.jobs).toHaveLength(2);
    await pool.answer((i) => (i === 0 ? { status: 'error', message: 'worker error' } : { status: 'ok', result: result() }));
    d.frame(question(), 2);
    expect(pool.jobs).toHaveLength(3);
    await pool.answer();
    d.frame(question(), 3);
    expect(pool.jobs).toHaveLength(3);
    expect(d.answers().map((a) => [a.generation, a.ok, a.errors, a.timeouts, a.accepted])).toEqual([
      [1, 4, 0, 1, true],
      [2, 4, 1, 0, true],
      [3, 5, 0, 0, true],
    ]);
  });

  it('a generation with no usable answer (the only worker died) leaves the last set on screen', async () => {
    const pool = new HandPool();
    const d = new PredictionDriver(pool);
    d.frame(question(), 0);
    await pool.answer();
    d.frame(question({ stateHash: 'b' }), 1);
    await pool.answer(() => ({ status: 'error', message: 'worker error: killed' }));
    d.frame(question({ stateHash: 'b' }), 2);
    expect(d.displayed()).toMatchObject({ generation: 1, age: 2 });
    expect(pool.jobs).toHaveLength(3); // asked again at once
    await pool.answer();
    d.frame(question({ stateHash: 'b' }), 3);
    expect(d.displayed()).toMatchObject({ generation: 3, current: true });
    expect(d.answers().map((a) => [a.generation, a.accepted])).toEqual([[1, true], [2, false], [3, true]]);
  });

  it('a new epoch (reset, character, mapping) drops the displayed set and cancels the running job', async () => {
    const pool = new HandPool();
    const d = new PredictionDriver(pool);
    d.frame(question(), 0);
    await pool.answer();
    d.frame(question({ stateHash: 'b' }), 1); // generation 2 out
    expect(d.displayed()?.generation).toBe(1);
    const cancels = pool.cancels;
    d.frame(question({ stateHash: 'c', epoch: 'e2' }), 2);
    expect(pool.cancels).toBe(cancels + 1);
    expect(d.displayed()).toBeNull();
    // generation 2 answered late: dropped, never shown
    expect(pool.jobs.map((j) => j.generation)).toEqual([1, 2, 3]);
  });

  it('turned off: nothing is shown or asked; turned on again it starts afresh', async () => {
    const pool = new HandPool();
    const d = new PredictionDriver(pool);
    d.frame(question(), 0);
    await pool.answer();
    d.frame(question({ on: false }), 1);
    expect(d.displayed()).toBeNull();
    expect(d.pattern).toBeNull();
    expect(d.samples).toEqual([]);
    for (let k = 0; k < 5; k++) d.frame(question({ on: false, stateHash: `x${k}` }), k);
    expect(pool.jobs).toHaveLength(1);
    d.frame(question(), 9);
    expect(pool.jobs).toHaveLength(2); // the same question as before, but the old answer is gone
  });

  it('the fixed grid ignores the cursor and has fixedSize² samples, its spacing the grid\'s own', () => {
    const pool = new HandPool();
    const d = new PredictionDriver(pool);
    d.frame(question({ pattern: 'fixed', fixedSize: 9 }), 0);
    expect(pool.jobs[0]!.samples).toHaveLength(81);
    expect(d.samples[0]).toMatchObject({ u: 0, v: 1 });
  });

  it('a pattern override wins over the performer\'s pattern', () => {
    const pool = new HandPool();
    const d = new PredictionDriver(pool);
    d.patternOverride = 'line3h';
    d.frame(question({ pattern: 'grid9' }), 0);
    expect(d.pattern).toBe('line3h');
    // quantised like every input the main simulation receives
    expect(pool.jobs[0]!.samples.map((s) => s.v)).toEqual([quantise(0.5), quantise(0.5), quantise(0.5)]);
  });

  it('measures the refresh period: a generation back after 3 frames refreshes every 3 frames', async () => {
    const pool = new HandPool();
    const d = new PredictionDriver(pool, { rest: 0 });
    let hash = 0;
    const next = () => d.frame(question({ stateHash: String(hash++) }), hash);
    for (let g = 0; g < 6; g++) {
      next(); // issues
      next();
      next();
      await pool.answer();
    }
    next();
    expect(d.refreshFrames).toBeCloseTo(3, 6);
    expect(d.displayed()?.age).toBe(3);
  });

  it('over budget, it rests between generations so the workers leave the cores some room', async () => {
    const pool = new HandPool();
    const d = new PredictionDriver(pool, { rest: 0.5 });
    let hash = 0;
    const issuedAt: number[] = [];
    for (let frame = 0; frame < 60; frame++) {
      const before = pool.jobs.length;
      d.frame(question({ stateHash: String(hash++) }), frame);
      if (pool.jobs.length > before) issuedAt.push(frame);
      // every generation takes 4 frames of work
      if (issuedAt.length && frame - issuedAt[issuedAt.length - 1]! === 3 && pool.jobs.length === issuedAt.length) await pool.answer();
    }
    const gaps = issuedAt.slice(1).map((f, i) => f - issuedAt[i]!);
    // 4 frames out, then 2 frames of rest (⌊0.5 · 4⌋): a new generation every 6 frames, workers busy 2/3 of the time
    expect(gaps.slice(1).every((g) => g === 6)).toBe(true);
    expect(d.refreshFrames).toBeCloseTo(6, 1);
  });

  it('one slow generation among fast ones is not followed by a rest', async () => {
    const pool = new HandPool();
    const d = new PredictionDriver(pool, { rest: 1 });
    let hash = 0;
    const next = () => d.frame(question({ stateHash: String(hash++) }), hash);
    for (let g = 0; g < 10; g++) {
      next();
      await pool.answer();
    }
    next(); // generation 11 out…
    next();
    next(); // …back after 3 frames: a hiccup
    await pool.answer();
    const before = pool.jobs.length;
    next();
    expect(pool.jobs.length).toBe(before + 1); // issued at once
  });

  it('reports the §3.4 budget from the measured A once a rollout has been timed', async () => {
    const pool = new HandPool();
    const d = new PredictionDriver(pool);
    d.frame(question(), 0);
    expect(d.budget(1 / 60, 1 / 3)).toBeNull();
    // 0.35 s of simulated time in 0.7 ms: A = 0.002
    await pool.answer(() => ({ status: 'ok', result: result({ ms: 0.7, seconds: 0.35 }) }));
    d.frame(question({ stateHash: 'b' }), 1);
    const b = d.budget(1 / 60, 1 / 3)!;
    expect(b.L).toBeCloseTo(0.002 * 0.35, 9);
    expect(b.perWorker).toBe(5);
    // round trip 3 ms of which 5 × 0.7 ms would be rollouts: overhead is not negative
    expect(b.generationWall).toBeGreaterThanOrEqual(5 * 0.0007);
    expect(b.exceeded).toBe(false);
  });
});

describe('PredictionDriver.ask (automatic control\'s questions)', () => {
  it('asks at once, in place of a generation in flight and whatever the rest; ready once the exact answer is back', async () => {
    const pool = new HandPool();
    const d = new PredictionDriver(pool);
    d.frame(question(), 0);
    expect(pool.jobs).toHaveLength(1);
    const q = question({ stateHash: 'cccc', steps: 12, pattern: 'line3h', clocked: true });
    expect(d.ask(q, 1)).toEqual({ status: 'pending' });
    expect(pool.jobs).toHaveLength(2);
    expect(pool.jobs[1]!.samples).toHaveLength(3);
    // asked again while out: nothing new is issued
    expect(d.ask(q, 2)).toEqual({ status: 'pending' });
    expect(pool.jobs).toHaveLength(2);
    // a clocked frame question issues nothing of its own
    d.frame(q, 3);
    expect(pool.jobs).toHaveLength(2);
    await pool.answer();
    const r = d.ask(q, 4);
    expect(r.status).toBe('ready');
    if (r.status === 'ready') expect(r.set.source).toMatchObject({ stateHash: 'cccc', steps: 12, exact: true });
  });

  it('an answer a worker failed is not exact: asked again, and said why; the physics\' own errors are exact', async () => {
    const pool = new HandPool();
    const d = new PredictionDriver(pool);
    const q = question({ pattern: 'line3h', clocked: true });
    d.ask(q, 0);
    await pool.answer((i) => (i === 1 ? { status: 'error', message: 'worker error: boom' } : { status: 'ok', result: result() }));
    expect(d.ask(q, 1)).toEqual({ status: 'retry', message: 'worker error: boom' });
    expect(pool.jobs).toHaveLength(2);
    await pool.answer((i) => (i === 1 ? { status: 'error', message: 'simulation blew up at step 40', rollout: true } : { status: 'ok', result: result() }));
    const r = d.ask(q, 2);
    expect(r.status).toBe('ready');
    if (r.status === 'ready') expect(r.set.predictions[1]).toMatchObject({ verdict: 'failed', message: 'simulation blew up at step 40' });
    // a timeout is the machine's too
    const q2 = question({ pattern: 'line3h', stateHash: 'dddd', clocked: true });
    d.ask(q2, 3);
    await pool.answer(() => ({ status: 'timeout' }));
    expect(d.ask(q2, 4)).toEqual({ status: 'retry', message: 'a rollout worker missed its deadline' });
  });
});
