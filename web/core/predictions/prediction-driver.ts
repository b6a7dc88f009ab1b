// Runs the predictions from the main loop, one call per animation frame: turns the frame's
// question (state, cursor, pattern, spacing, look-ahead) into a generation for the worker pool
// when it may and should, and keeps what the presenter, the HUD and window.glimpse read back.
// No DOM: the pool is anything with run/cancel/size, the clock is passed in.
//
// "Should": a generation is only asked for when the question changed since the last one that came
// back whole — otherwise a paused performer holding the pointer still would re-run identical
// rollouts every frame. Anything that changes the answer (the state hash, a sample's input, the
// look-ahead, the character) changes the question; so does a generation that came back with a
// sample missing (a worker crashed or timed out), which is asked again. A generation with no
// answer at all is not shown: the last set stays on screen until a usable one arrives.
//
// Automatic control asks differently (ask): at each of its control points the simulation waits
// for the set answering exactly that point's question, so the question is issued at once, in
// place of anything in flight, and the per-frame questions stand back (`clocked`) while it runs.
import { budget, Ema, type Budget } from './budget';
import type { Square } from '../input';
import { PredictionScheduler, type GenerationAnswer, type Prediction, type PredictionEntry, type RolloutJob } from './predictions';
import { quantise } from '../recording/model';
import { DEFAULT_FIXED_SIZE, samplesFor, type PatternName, type Point, type Sample } from '../sampling';

/** What the driver needs of the worker pool (RolloutPool fits; tests pass a fake). */
export interface PoolLike {
  run(job: RolloutJob): Promise<GenerationAnswer>;
  cancel(): void;
  readonly size: number;
}

/** One frame's question. */
export interface FrameQuestion {
  /** predictions wanted at all */
  on: boolean;
  /**
   * Changes whenever the main state jumps (reset, character, mapping or mirror switched):
   * everything issued under another epoch is dropped, displayed or not.
   */
  epoch: string;
  character: string;
  /** the world the main simulation is in (absent: flat); the rollouts' Sims are made in it */
  world?: string;
  /** the main simulation's state hash now; equal hashes have equal futures */
  stateHash: string;
  /** the main simulation's step count now (for the oracle check) */
  steps: number;
  /** the main simulation's snapshot; only called when a generation is issued */
  snapshot(): Uint8Array;
  /** where the samples are centred, CSS px */
  cursor: Point;
  square: Square;
  pattern: PatternName;
  /** px */
  spacing: number;
  /** simulated s */
  lookahead: number;
  /** the verdict horizon, simulated s: each rollout goes on to here to see whether it falls soon after the look-ahead; the look-ahead when absent */
  verdictSeconds?: number;
  /** points per side of the 'fixed' grid */
  fixedSize?: number;
  /** custom mappings the main Sim holds, in order: the workers need them to restore its snapshots */
  customMappings?: readonly string[];
  /** predict with this mode switched (a mode-change preview, paper §5.2); part of the question */
  mode?: RolloutJob['mode'];
  /**
   * automatic control asks its own questions on the simulation's clock (ask): this frame's
   * question only keeps the books (age, pattern, samples) and issues nothing
   */
  clocked?: boolean;
}

/** What a generation was asked from. */
export interface GenerationSource {
  generation: number;
  /** the effective pattern (after any override) and spacing its samples came from */
  pattern: PatternName;
  /** px between neighbours; for 'fixed', the grid's own spacing in px */
  spacing: number;
  stateHash: string;
  steps: number;
  /** performance.now() at issue */
  issuedAt: number;
  key: string;
  /**
   * every sample was answered by a rollout (ok, or the physics' own error): what any machine gives
   * for this question. Crashes, timeouts and missing workers leave it false until the answer
   * arrives and after one that had them.
   */
  exact: boolean;
}

/** What ask() has for a question. */
export type Asked =
  | { status: 'ready'; set: DisplayedSet }
  | { status: 'pending' }
  /** the last answer to this question was not exact (a worker failed); asked again */
  | { status: 'retry'; message: string };

/** Every answer the pool gave, for the browser tests' no-stale-draw check. */
export interface AnswerRecord {
  generation: number;
  issuedAt: number;
  answeredAt: number;
  superseded: boolean;
  /** became the displayed set */
  accepted: boolean;
  ok: number;
  errors: number;
  timeouts: number;
}

export interface DisplayedSet {
  generation: number;
  source: GenerationSource;
  predictions: readonly Prediction[];
  /** frames the set lags behind the current question (1 is as fresh as a running simulation gets) */
  age: number;
  /** the set answers exactly this frame's question (paused with the pointer still) */
  current: boolean;
}

export interface DriverOptions {
  /**
   * Over budget (generations take ≥ 1.5 frames on average), after one that took L ≥ 2 frames wait
   * ⌊rest · L⌋ frames before the next: the workers
   * then run at most 1/(1 + rest) of the time. Over budget, predictions refresh less often anyway;
   * the rest keeps them from taking the cores the main thread needs to draw at full rate (measured
   * on 2 cores, biped, 81 × 1 s: 37 fps back to back, 47 fps at rest 0.5, 60 fps at rest 1).
   * Within budget (L = 1) it never applies. Default 1; 0 issues back to back.
   */
  rest?: number;
  /** answers kept for answers(); older ones are forgotten */
  answerLog?: number;
  /** ms clock for the answer log; performance.now by default */
  now?: () => number;
}

/** Generations taking this many frames on average are over budget (the rest applies). */
const OVER_BUDGET_FRAMES = 1.5;

const fmt = (x: number) => x.toPrecision(17);

function questionKey(q: FrameQuestion, pattern: PatternName, samples: readonly Sample[]): string {
  return [q.character, q.stateHash, pattern, fmt(q.lookahead), fmt(q.verdictSeconds ?? q.lookahead), ...samples.map((s) => `${fmt(s.u)},${fmt(s.v)}`)].join('|');
}

export class PredictionDriver {
  readonly scheduler = new PredictionScheduler();
  /**
   * Forces the pattern whatever the performer chose (automatic control samples line3h while on);
   * null leaves the performer's choice.
   */
  patternOverride: PatternName | null = null;

  private readonly pool: PoolLike;
  private readonly sources = new Map<number, GenerationSource>();
  private readonly log: AnswerRecord[] = [];
  private readonly logSize: number;
  private readonly now: () => number;
  private epoch: string | null = null;
  private on = false;
  /** key of this frame's question, and of the last generation issued */
  private frameKey: string | null = null;
  private issuedKey: string | null = null;
  /** the last generation issued came back with every sample answered */
  private issuedWhole = false;
  private lastIssued = 0;
  private frameSamples: readonly Sample[] = [];
  private framePattern: PatternName | null = null;
  /** frames from issue to first display of each displayed set: how often predictions refresh */
  private readonly latency = new Ema(0.2);
  /** the same without the rests: how long generations take, in frames */
  private readonly rawLatency = new Ema(0.2);
  private seenGeneration: number | null = null;
  /** why the last answer to the issued question was not exact, null if it was (or none came yet) */
  private lastFailure: string | null = null;
  private readonly rest: number;
  private frameNo = 0;
  /** no generation is issued before this frame (the rest after an over-budget one) */
  private restUntil = 0;

  constructor(pool: PoolLike, options: DriverOptions = {}) {
    this.pool = pool;
    this.logSize = options.answerLog ?? 2000;
    this.rest = options.rest ?? 1;
    this.now = options.now ?? (() => performance.now());
  }

  /** Once per animation frame, after the main simulation stepped and before drawing. */
  frame(q: FrameQuestion, nowMs: number): void {
    this.books();
    if (!q.on) {
      if (this.on) this.invalidate();
      this.on = false;
      this.frameKey = null;
      this.frameSamples = [];
      this.framePattern = null;
      return;
    }
    this.on = true;
    this.enter(q.epoch);
    const asked = this.prepare(q);
    this.frameKey = asked.key;
    this.frameSamples = asked.samples;
    this.framePattern = asked.pattern;
    if (q.clocked || asked.samples.length === 0 || !this.scheduler.canIssue || this.frameNo < this.restUntil) return;
    if (asked.key === this.issuedKey && this.issuedWhole) return;
    this.issue(q, asked, nowMs, false);
  }

  /**
   * The set answering exactly `q`, for automatic control at a control point: ready when it is
   * here and exact; otherwise it is asked now (replacing whatever is in flight, rests ignored) or
   * is already out, and the caller waits. Nothing here depends on how fast the workers are, only
   * on when their answer is ready.
   */
  ask(q: FrameQuestion, nowMs: number): Asked {
    this.on = true;
    this.enter(q.epoch);
    const asked = this.prepare(q);
    const view = this.scheduler.view();
    const shown = view.generation === null ? undefined : this.sources.get(view.generation);
    if (shown && shown.key === asked.key && shown.exact) {
      return { status: 'ready', set: { generation: shown.generation, source: shown, predictions: view.predictions, age: view.age ?? 0, current: shown.key === this.frameKey } };
    }
    const out = this.scheduler.inFlightGeneration;
    if (out !== null && this.issuedKey === asked.key && this.sources.get(out)?.key === asked.key) return { status: 'pending' };
    const failed = this.issuedKey === asked.key ? this.lastFailure : null;
    if (asked.samples.length === 0) return { status: 'retry', message: 'no sample of the pattern lies inside the input square' };
    this.issue(q, asked, nowMs, true);
    return failed ? { status: 'retry', message: failed } : { status: 'pending' };
  }

  // the frame count and the refresh period's books, once per animation frame
  private books(): void {
    this.scheduler.tick();
    this.frameNo++;
    const view = this.scheduler.view();
    if (view.generation !== null && view.generation !== this.seenGeneration && view.age !== null) {
      // the next generation goes out only once this one is back, so its latency (plus any rest) is
      // the refresh period. Rest only when over budget on average: one slow generation (a GC, the
      // OS) must not cost the frames after it
      this.rawLatency.add(view.age);
      const rest = view.age >= 2 && (this.rawLatency.value ?? 1) >= OVER_BUDGET_FRAMES ? Math.floor(this.rest * view.age) : 0;
      this.latency.add(view.age + rest);
      this.restUntil = this.frameNo + rest;
    }
    this.seenGeneration = view.generation;
  }

  private enter(epoch: string): void {
    if (epoch === this.epoch) return;
    this.epoch = epoch;
    this.invalidate();
  }

  // the question's samples (in the input grid the simulation receives) and its key
  private prepare(q: FrameQuestion): { pattern: PatternName; samples: Sample[]; key: string; fixedSize: number } {
    const pattern = this.patternOverride ?? q.pattern;
    const fixedSize = q.fixedSize ?? DEFAULT_FIXED_SIZE;
    // quantised as the main simulation receives inputs (the Recorder's k / 65535): a performer who
    // holds the pointer on a sample then gets exactly its prediction, and automatic control's
    // inputs are on the same grid as what it interpolates between
    const samples = samplesFor(pattern, q.cursor, q.spacing, { x: q.square.x, y: q.square.y, width: q.square.size, height: q.square.size }, { fixedSize }).map(
      (s): Sample => ({ ...s, u: quantise(s.u), v: quantise(s.v) }),
    );
    const key = `${questionKey(q, pattern, samples)}|${JSON.stringify(q.mode ?? null)}|${q.customMappings?.length ?? 0}`;
    return { pattern, samples, key, fixedSize };
  }

  private issue(q: FrameQuestion, asked: ReturnType<PredictionDriver['prepare']>, nowMs: number, replace: boolean): void {
    const { pattern, samples, key, fixedSize } = asked;
    const job = this.scheduler.issue({ character: q.character, ...(q.world !== undefined && { world: q.world }), snapshot: q.snapshot(), samples, lookahead: q.lookahead, verdictSeconds: q.verdictSeconds, customMappings: q.customMappings, mode: q.mode }, replace);
    const spacing = pattern === 'fixed' ? q.square.size / (fixedSize - 1) : q.spacing;
    const source: GenerationSource = { generation: job.generation, pattern, spacing, stateHash: q.stateHash, steps: q.steps, issuedAt: nowMs, key, exact: false };
    this.sources.set(job.generation, source);
    if (key !== this.issuedKey) this.lastFailure = null;
    this.issuedKey = key;
    this.issuedWhole = false;
    this.lastIssued = job.generation;
    void this.pool.run(job).then((answer) => this.onAnswer(answer, source));
  }

  /** The main state jumped: nothing issued so far is valid, and the running job is cancelled. */
  invalidate(): void {
    this.restUntil = 0;
    this.scheduler.invalidate();
    this.pool.cancel();
    this.sources.clear();
    this.issuedKey = null;
    this.issuedWhole = false;
    this.lastFailure = null;
  }

  /** The set to draw, or null (none completed yet, or predictions off). */
  displayed(): DisplayedSet | null {
    const view = this.scheduler.view();
    if (view.generation === null || view.age === null) return null;
    const source = this.sources.get(view.generation);
    if (!source) return null;
    const current = source.key === this.frameKey;
    return { generation: view.generation, source, predictions: view.predictions, age: current ? Math.min(view.age, 1) : view.age, current };
  }

  /** The pattern this frame's samples came from (the override if set), null while off. */
  get pattern(): PatternName | null {
    return this.framePattern;
  }

  /** This frame's samples (what the next generation will ask). */
  get samples(): readonly Sample[] {
    return this.frameSamples;
  }

  /**
   * Frames between refreshes while the question keeps changing, averaged: 1 when a generation comes
   * back within a frame; more when the budget is exceeded and predictions refresh less often.
   */
  get refreshFrames(): number | null {
    return this.latency.value;
  }

  /** The latest generation issued (0 before the first). */
  get issuedGeneration(): number {
    return this.lastIssued;
  }

  entries(): PredictionEntry[] {
    return this.scheduler.stateEntries();
  }

  /** The pool's answers, oldest first (the last `answerLog` of them). */
  answers(): readonly AnswerRecord[] {
    return this.log;
  }

  /**
   * The paper's budget (§3.4) for this frame's question, measured: A from the workers' timing,
   * overhead from the round trip. Null until a rollout has been timed or while off.
   */
  budget(frameSeconds: number, tempo: number): Budget | null {
    const A = this.scheduler.cost.A;
    const n = this.frameSamples.length;
    const view = this.scheduler.view();
    // what one rollout costs is its whole run: to the verdict horizon
    const l = view.verdictSeconds;
    if (A === null || l === null || n === 0 || !(frameSeconds > 0)) return null;
    const workers = Math.max(1, this.pool.size);
    const perWorker = Math.ceil(n / workers);
    const overhead = view.roundTripMs === null ? 0 : Math.max(0, view.roundTripMs / 1000 - perWorker * A * l);
    return budget({ A, n, l, K: frameSeconds, R: tempo, workers, overhead });
  }

  private onAnswer(answer: GenerationAnswer, source: GenerationSource): void {
    let ok = 0, errors = 0, timeouts = 0, byRollout = 0;
    let failure: string | null = null;
    for (const a of answer.answers) {
      if (a.status === 'ok') ok++;
      else if (a.status === 'error') {
        errors++;
        if (a.rollout) byRollout++;
        else failure ??= a.message;
      } else {
        timeouts++;
        failure ??= 'a rollout worker missed its deadline';
      }
    }
    source.exact = !answer.superseded && ok + byRollout === answer.answers.length;
    if (answer.generation === this.lastIssued && !answer.superseded) this.lastFailure = source.exact ? null : failure;
    // Nothing came back at all (the only worker crashed or hung mid-generation): showing that set
    // would blank every miniature for a frame. Keep the last set on screen instead — it ages, and
    // the same question goes out again at once.
    const empty = ok === 0 && answer.answers.length > 0;
    const accepted = this.scheduler.receive(empty ? { ...answer, superseded: true } : answer);
    this.log.push({ generation: answer.generation, issuedAt: source.issuedAt, answeredAt: this.now(), superseded: answer.superseded, accepted, ok, errors, timeouts });
    if (this.log.length > this.logSize) this.log.splice(0, this.log.length - this.logSize);
    if (answer.generation === this.lastIssued) this.issuedWhole = !answer.superseded && ok === answer.answers.length;
    // only the displayed set and what is still out can be asked about again
    const shown = this.scheduler.view().generation ?? Infinity;
    for (const g of this.sources.keys()) if (g < shown && g !== this.lastIssued) this.sources.delete(g);
  }
}
