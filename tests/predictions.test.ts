// The predictions model alone: which generation is displayed, how old it is, what state() shows.
import { beforeAll, describe, expect, it } from 'vitest';
import { PredictionScheduler, decodeRollout, type GenerationAnswer, type RolloutResult, type SampleAnswer } from '../web/core/predictions/predictions';
import { samplesFor } from '../web/core/sampling';
import { loadWasm } from './support/wasm';

// the rollout's layout is the physics' own (Sim.limits().rolloutHeader)
beforeAll(loadWasm);

const area = { x: 0, y: 0, width: 400, height: 400 };
const samples = samplesFor('line3h', { x: 200, y: 200 }, 75, area);

function result(over: Partial<RolloutResult> = {}): RolloutResult {
  const final = new Float64Array(12);
  return { stepsTaken: 84, failed: false, good: false, frames: 0, links: 4, strobe: new Float64Array(0), final, seconds: 0.35, simulated: 0.35, fallsAt: null, motion: null, hash: 'h', ms: 0.35, ...over };
}
const ok = (over?: Partial<RolloutResult>): SampleAnswer => ({ status: 'ok', result: result(over) });
const answer = (generation: number, answers: SampleAnswer[], superseded = false): GenerationAnswer => ({ generation, answers, superseded, wallMs: 2 });
const issue = (s: PredictionScheduler) => s.issue({ character: 'luxo', snapshot: new Uint8Array(4), samples, lookahead: 0.35 });

describe('PredictionScheduler', () => {
  it('issues one generation at a time and reports the displayed set\'s age in frames', () => {
    const s = new PredictionScheduler();
    s.tick();
    expect(s.canIssue).toBe(true);
    const j1 = issue(s);
    expect(j1).toMatchObject({ generation: 1, character: 'luxo', seconds: 0.35, strobeEvery: 12 });
    expect(j1.samples).toEqual(samples.map(({ u, v }) => ({ u, v })));
    expect(s.canIssue).toBe(false);
    expect(() => issue(s)).toThrow(/in flight/);
    s.tick();
    s.tick();
    expect(s.view()).toMatchObject({ generation: null, age: null, inFlight: true, issued: 1, predictions: [] });
    expect(s.receive(answer(1, [ok(), ok({ good: true }), ok({ failed: true })]))).toBe(true);
    const v = s.view();
    expect(v).toMatchObject({ generation: 1, age: 2, inFlight: false, lookahead: 0.35 });
    expect(v.predictions.map((p) => p.verdict)).toEqual(['ordinary', 'good', 'failed']);
    expect(v.predictions.map((p) => [p.dx, p.x, p.u])).toEqual(samples.map((p) => [p.dx, p.x, p.u]));
    expect(s.canIssue).toBe(true);
  });

  it('drops an answer older than the displayed set, so two generations never mix', () => {
    const s = new PredictionScheduler({ stallFrames: 2 });
    s.tick();
    issue(s); // generation 1 stalls…
    for (let i = 0; i < 3; i++) s.tick();
    expect(s.canIssue).toBe(true);
    issue(s); // …so generation 2 goes out
    expect(s.receive(answer(2, [ok({ hash: 'two' }), ok({ hash: 'two' }), ok({ hash: 'two' })]))).toBe(true);
    expect(s.receive(answer(1, [ok({ hash: 'one' }), ok({ hash: 'one' }), ok({ hash: 'one' })]))).toBe(false);
    const v = s.view();
    expect(v.generation).toBe(2);
    expect(v.predictions.every((p) => p.generation === 2 && p.result?.hash === 'two')).toBe(true);
  });

  it('accepts a late generation that is still newer than the display, and drops superseded and invalidated ones', () => {
    const s = new PredictionScheduler({ stallFrames: 0 });
    s.tick();
    issue(s);
    s.tick();
    issue(s); // generation 1 given up on, not forgotten
    expect(s.receive(answer(1, [ok(), ok(), ok()]))).toBe(true);
    expect(s.view()).toMatchObject({ generation: 1, inFlight: true });
    expect(s.receive(answer(2, [ok(), ok(), ok()], true))).toBe(false);
    expect(s.view().inFlight).toBe(false);
    s.tick();
    issue(s);
    s.invalidate();
    expect(s.receive(answer(3, [ok(), ok(), ok()]))).toBe(false);
    expect(s.view()).toMatchObject({ generation: null, predictions: [] });
    expect(s.canIssue).toBe(true);
  });

  it('culls errors, marks timeouts missing, and leaves the missing out of state()', () => {
    const s = new PredictionScheduler();
    s.tick();
    issue(s);
    s.receive(answer(1, [ok({ good: true }), { status: 'error', message: 'step: NaN' }, { status: 'timeout' }]));
    expect(s.view().predictions.map((p) => [p.verdict, p.failed, p.highlighted, p.message])).toEqual([
      ['good', false, true, undefined],
      ['failed', true, false, 'step: NaN'],
      ['missing', false, false, 'timed out'],
    ]);
    expect(s.stateEntries()).toEqual([
      { u: samples[0]!.u, v: samples[0]!.v, generation: 1, failed: false, falling: false, fallsAt: null, highlighted: true },
      { u: samples[1]!.u, v: samples[1]!.v, generation: 1, failed: true, falling: false, fallsAt: null, highlighted: false },
    ]);
  });

  it('asks for the verdict horizon (never less than the look-ahead); a pose falling before it is marked, never highlighted', () => {
    const s = new PredictionScheduler();
    s.tick();
    expect(s.issue({ character: 'luxo', snapshot: new Uint8Array(4), samples, lookahead: 0.35, verdictSeconds: 1 }).verdictSeconds).toBe(1);
    s.receive(answer(1, [ok({ good: true, fallsAt: 0.6, simulated: 0.6 }), ok({ good: true, simulated: 1 }), ok({ failed: true, simulated: 0.2 })]));
    expect(s.view().predictions.map((p) => [p.verdict, p.falling, p.highlighted])).toEqual([
      ['falling', true, false],
      ['good', false, true],
      ['failed', false, false],
    ]);
    expect(s.view().verdictSeconds).toBe(1);
    expect(s.stateEntries()[0]).toMatchObject({ falling: true, fallsAt: 0.6, highlighted: false });
    s.tick();
    expect(s.issue({ character: 'luxo', snapshot: new Uint8Array(4), samples, lookahead: 0.5, verdictSeconds: 0.3 }).verdictSeconds).toBe(0.5);
  });

  it('measures A from the workers\' timing and the refresh interval from the snapshots\' frames', () => {
    const s = new PredictionScheduler();
    for (const g of [1, 2, 3]) {
      s.tick();
      s.tick();
      s.tick();
      issue(s);
      s.receive(answer(g, [ok({ ms: 3.5, seconds: 0.35 }), ok({ ms: 3.5, seconds: 0.35 }), ok({ ms: 3.5, seconds: 0.35 })]));
    }
    expect(s.cost.A).toBeCloseTo(0.01, 12);
    expect(s.view().refreshFrames).toBe(3);
    expect(s.view().roundTripMs).toBe(2);
  });

  it('rejects an answer that does not answer every sample', () => {
    const s = new PredictionScheduler();
    s.tick();
    issue(s);
    expect(() => s.receive(answer(1, [ok()]))).toThrow(/1 answers for 3 samples/);
  });
});

describe('decodeRollout', () => {
  it('splits header, strobe and final pose as views', () => {
    // 2 frames of 1 link, then the final pose
    const raw = Float64Array.from([10, 1, 2, 1, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9]);
    const d = decodeRollout(raw);
    expect(d).toMatchObject({ stepsTaken: 10, failed: true, good: false, frames: 2, links: 1 });
    expect(Array.from(d.strobe)).toEqual([1, 2, 3, 4, 5, 6]);
    expect(Array.from(d.final)).toEqual([7, 8, 9]);
    expect(d.final.buffer).toBe(raw.buffer);
  });

  it('rejects layouts whose counts do not match the length', () => {
    expect(() => decodeRollout(Float64Array.from([10, 0, 2, 1, 0, 1, 2, 3]))).toThrow(/need 14 numbers, got 8/);
    expect(() => decodeRollout(Float64Array.from([10, 0.5, 0, 1, 0, 1, 2, 3]))).toThrow(/bad header/);
    expect(() => decodeRollout(Float64Array.from([1, 0]))).toThrow(/header/);
  });
});
