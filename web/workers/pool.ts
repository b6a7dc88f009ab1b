// The main thread's side of the rollout workers (Squoosh's WorkerBridge, ffmpeg.wasm's typed
// messages). One job at a time is collected: its samples are split round-robin into one batch per
// worker, every worker has at most one request out (so its timeout measures its own work, not a
// queue), and the job resolves when every sample is answered, failed or timed out. A worker that
// throws, traps, posts something unreadable or misses its deadline is terminated and replaced, and
// its samples are reported as such — the job still completes. Answers to a job that a newer one
// replaced are dropped.
import { CostMeter } from '../core/predictions/budget';
import { decodeRollout, type GenerationAnswer, type RolloutJob, type SampleAnswer } from '../core/predictions/predictions';
import { MessageType, parseReply, transfersOf, type InitRequest, type ResultsReply, type RolloutRequest } from './protocol';
import { messageOf } from '../core/text';

/** What the pool needs of a Worker; `Worker` itself fits, and tests pass a fake. */
export interface WorkerLike {
  postMessage(message: unknown, transfer: Transferable[]): void;
  terminate(): void;
  onmessage: ((ev: MessageEvent) => unknown) | null;
  onerror: ((ev: ErrorEvent) => unknown) | null;
  onmessageerror: ((ev: MessageEvent) => unknown) | null;
}

/** The browser's rollout worker; Vite bundles it from this exact `new Worker(new URL(…))` form. */
export function createRolloutWorker(): WorkerLike {
  return new Worker(new URL('./rollout.worker.ts', import.meta.url), { type: 'module' });
}

/** clamp(hc − 1, 2, 8), 1 on one core: the main thread's frame is 1–2 ms of 16.7 (bench:browser), so on two cores a core of its own would idle. */
export function poolSize(hardwareConcurrency: number | undefined): number {
  const hc = hardwareConcurrency !== undefined && Number.isFinite(hardwareConcurrency) ? Math.floor(hardwareConcurrency) : 2;
  return hc <= 1 ? 1 : Math.min(8, Math.max(2, hc - 1));
}

export interface PoolOptions {
  size: number;
  createWorker: () => WorkerLike;
  /** the compiled physics (browser), or its bytes (tests); posted to every worker, never transferred */
  module: WebAssembly.Module | ArrayBuffer | Uint8Array;
  /** a batch's deadline is max(minTimeoutMs, timeoutFactor × its expected wall time) */
  minTimeoutMs?: number;
  timeoutFactor?: number;
  /** instantiating wasm in a fresh worker */
  initTimeoutMs?: number;
  /** a slot whose worker fails this many starts in a row is given up */
  maxStartFailures?: number;
  /** wall s per simulated s assumed before any rollout has been timed */
  initialA?: number;
  /** a character opened from a file: its JSON, which every request for it carries */
  characterJson?: (character: string) => string | undefined;
}

export interface PoolStats {
  /** workers started to replace one that failed */
  respawns: number;
  timeouts: number;
  /** onerror, a failed postMessage, or a fatal error reply (wasm trap) */
  crashes: number;
  /** replies that were not a valid answer to what was asked */
  garbage: number;
  /** sample answers dropped because a newer job had replaced theirs */
  stale: number;
}

type SlotState = 'starting' | 'idle' | 'busy' | 'dead';

interface Run {
  job: RolloutJob;
  answers: (SampleAnswer | undefined)[];
  remaining: number;
  queue: Batch[];
  done: boolean;
  startedAt: number;
  resolve: (a: GenerationAnswer) => void;
}

interface Batch {
  run: Run;
  indices: number[];
}

interface Slot {
  worker: WorkerLike | null;
  state: SlotState;
  /** id of the message this slot's worker owes an answer to */
  awaiting: number;
  batch: Batch | null;
  timer: ReturnType<typeof setTimeout> | null;
  startFailures: number;
}

export class RolloutPool {
  readonly stats: PoolStats = { respawns: 0, timeouts: 0, crashes: 0, garbage: 0, stale: 0 };
  /** A as this pool has timed it, for deadlines */
  readonly cost = new CostMeter();
  private readonly slots: Slot[] = [];
  private readonly opts: Required<Omit<PoolOptions, 'characterJson'>> & Pick<PoolOptions, 'characterJson'>;
  private current: Run | null = null;
  private lastGeneration = -Infinity;
  private nextId = 1;
  private disposed = false;
  private readyWaiters: (() => void)[] = [];

  constructor(options: PoolOptions) {
    if (!Number.isInteger(options.size) || options.size < 1) throw new RangeError(`RolloutPool: size must be an integer ≥ 1, got ${options.size}`);
    this.opts = { minTimeoutMs: 250, timeoutFactor: 4, initTimeoutMs: 10_000, maxStartFailures: 3, initialA: 0.02, ...options };
    for (let i = 0; i < options.size; i++) {
      const slot: Slot = { worker: null, state: 'starting', awaiting: -1, batch: null, timer: null, startFailures: 0 };
      this.slots.push(slot);
      this.start(slot);
    }
  }

  /** Workers able to take work (started or starting). */
  get size(): number {
    return this.slots.filter((s) => s.state !== 'dead').length;
  }

  /** Resolves once no worker is still starting. */
  ready(): Promise<void> {
    if (!this.slots.some((s) => s.state === 'starting')) return Promise.resolve();
    return new Promise((resolve) => this.readyWaiters.push(resolve));
  }

  /**
   * Rolls out every sample of `job` from its snapshot. Resolves when all are answered, failed or
   * timed out; never rejects. A job still running is superseded: it resolves at once with
   * `superseded: true` and its late answers are dropped.
   */
  run(job: RolloutJob): Promise<GenerationAnswer> {
    if (!(job.generation > this.lastGeneration)) throw new RangeError(`run: generation ${job.generation} is not newer than ${this.lastGeneration}`);
    this.lastGeneration = job.generation;
    this.cancel();
    return new Promise((resolve) => {
      const n = job.samples.length;
      const run: Run = { job, answers: new Array(n).fill(undefined), remaining: n, queue: [], done: false, startedAt: now(), resolve };
      this.current = run;
      const live = this.size;
      if (this.disposed || live === 0) {
        this.answerAll(run, { status: 'error', message: this.disposed ? 'pool disposed' : 'no rollout workers' });
        return;
      }
      const k = Math.min(live, n);
      for (let b = 0; b < k; b++) run.queue.push({ run, indices: [] });
      for (let i = 0; i < n; i++) run.queue[i % k]!.indices.push(i);
      this.finishIfDone(run);
      this.pump();
    });
  }

  /** Supersedes the running job, if any (the main state jumped): it resolves now, its queue is dropped. */
  cancel(): void {
    const run = this.current;
    this.current = null;
    if (!run || run.done) return;
    run.done = true;
    run.queue = [];
    run.resolve(this.answerOf(run, true));
  }

  dispose(): void {
    this.cancel();
    this.disposed = true;
    for (const slot of this.slots) this.retire(slot, 'dead');
    this.notifyReady();
  }

  // ---- slots ----

  private start(slot: Slot): void {
    let worker: WorkerLike;
    try {
      worker = this.opts.createWorker();
    } catch {
      // the worker script cannot even be constructed (CSP, missing file): count it as a failed start
      this.stats.crashes++;
      slot.startFailures++;
      if (slot.startFailures >= this.opts.maxStartFailures) {
        slot.state = 'dead';
        this.notifyReady();
      } else {
        this.start(slot);
      }
      return;
    }
    slot.worker = worker;
    slot.state = 'starting';
    worker.onmessage = (ev) => this.onMessage(slot, worker, ev.data);
    worker.onerror = (ev) => {
      ev.preventDefault?.();
      if (slot.worker === worker) this.fail(slot, 'crash', `worker error: ${ev.message ?? 'unknown'}`);
    };
    worker.onmessageerror = () => {
      if (slot.worker === worker) this.fail(slot, 'garbage', 'worker reply could not be deserialised');
    };
    const msg: InitRequest = { id: this.nextId++, type: MessageType.Init, module: this.opts.module };
    this.send(slot, msg, this.opts.initTimeoutMs);
  }

  private send(slot: Slot, msg: InitRequest | RolloutRequest, timeoutMs: number): void {
    slot.awaiting = msg.id;
    slot.timer = setTimeout(() => this.fail(slot, 'timeout', `no answer within ${Math.round(timeoutMs)} ms`), timeoutMs);
    try {
      slot.worker!.postMessage(msg, transfersOf(msg));
    } catch (e) {
      this.fail(slot, 'crash', `postMessage: ${messageOf(e)}`);
    }
  }

  private pump(): void {
    const run = this.current;
    if (!run || run.done) return;
    for (const slot of this.slots) {
      if (run.queue.length === 0) break;
      if (slot.state !== 'idle') continue;
      const batch = run.queue.shift()!;
      slot.state = 'busy';
      slot.batch = batch;
      const { job } = batch.run;
      const characterJson = this.opts.characterJson?.(job.character);
      const msg: RolloutRequest = {
        id: this.nextId++,
        type: MessageType.Rollout,
        generation: job.generation,
        character: job.character,
        ...(job.world !== undefined && { world: job.world }),
        // one copy per worker, transferred: the caller's snapshot stays usable
        snapshot: job.snapshot.slice(),
        seconds: job.seconds,
        ...(job.verdictSeconds > job.seconds ? { verdictSeconds: job.verdictSeconds } : {}),
        strobeEvery: job.strobeEvery,
        samples: batch.indices.map((index) => ({ index, u: job.samples[index]!.u, v: job.samples[index]!.v })),
        ...(job.customMappings?.length ? { customMappings: [...job.customMappings] } : {}),
        ...(characterJson !== undefined && { characterJson }),
        ...(job.mode ? { mode: { ...job.mode } } : {}),
      };
      this.send(slot, msg, this.deadline(batch));
    }
    // nobody left to take the rest: answer it rather than wait forever
    if (run.queue.length > 0 && this.size === 0) {
      for (const b of run.queue) this.answer(run, b.indices, { status: 'error', message: 'no rollout workers' });
      run.queue = [];
    }
  }

  private deadline(batch: Batch): number {
    const A = this.cost.A ?? this.opts.initialA;
    // each rollout runs to its verdict horizon, plus the motion cue's few steps (well under 0.1 s)
    const expectedMs = batch.indices.length * (Math.max(batch.run.job.seconds, batch.run.job.verdictSeconds) + 0.1) * A * 1000;
    return Math.max(this.opts.minTimeoutMs, this.opts.timeoutFactor * expectedMs);
  }

  private onMessage(slot: Slot, worker: WorkerLike, data: unknown): void {
    // a terminated worker's last words
    if (slot.worker !== worker) return;
    const reply = parseReply(data);
    if (!reply || reply.id !== slot.awaiting) return this.fail(slot, 'garbage', 'unexpected reply');
    if (slot.state === 'starting') {
      if (reply.type === MessageType.Ready) {
        this.clearTimer(slot);
        slot.state = 'idle';
        slot.startFailures = 0;
        this.notifyReady();
        return this.pump();
      }
      return this.fail(slot, reply.type === MessageType.Error ? 'crash' : 'garbage', reply.type === MessageType.Error ? reply.message : 'expected ready');
    }
    const batch = slot.batch;
    if (slot.state !== 'busy' || !batch) return this.fail(slot, 'garbage', 'reply while idle');
    if (reply.type === MessageType.Error) {
      if (reply.fatal) return this.fail(slot, 'crash', reply.message);
      this.clearTimer(slot);
      this.answer(batch.run, batch.indices, { status: 'error', message: reply.message });
      return this.idle(slot);
    }
    if (reply.type !== MessageType.Results) return this.fail(slot, 'garbage', 'expected results');
    const answers = this.decode(reply, batch);
    if (!answers) return this.fail(slot, 'garbage', 'results do not answer the batch');
    this.clearTimer(slot);
    for (const [index, a] of answers) this.answer(batch.run, [index], a);
    this.idle(slot);
  }

  /** The reply's answers by sample index, or null unless it answers exactly this batch. */
  private decode(reply: ResultsReply, batch: Batch): Map<number, SampleAnswer> | null {
    if (reply.generation !== batch.run.job.generation || reply.results.length !== batch.indices.length) return null;
    const want = new Set(batch.indices);
    const out = new Map<number, SampleAnswer>();
    for (const r of reply.results) {
      if (!want.has(r.index) || out.has(r.index)) return null;
      if ('error' in r) {
        out.set(r.index, { status: 'error', message: r.error, rollout: true });
        continue;
      }
      try {
        const poses = decodeRollout(r.raw);
        const seconds = poses.stepsTaken * r.dt;
        const b = r.beyond;
        const simulated = (poses.stepsTaken + (b?.steps ?? 0)) * r.dt;
        this.cost.record(r.ms, simulated);
        const fallsAt = b?.failed ? simulated : null;
        const motion = b ? { com: b.com, velocity: b.velocity } : null;
        out.set(r.index, { status: 'ok', result: { ...poses, seconds, simulated, fallsAt, motion, hash: r.hash, ms: r.ms } });
      } catch {
        return null;
      }
    }
    return out;
  }

  private idle(slot: Slot): void {
    slot.state = 'idle';
    slot.batch = null;
    this.pump();
  }

  private fail(slot: Slot, kind: 'timeout' | 'crash' | 'garbage', message: string): void {
    if (slot.state === 'dead') return;
    if (kind === 'timeout') this.stats.timeouts++;
    else if (kind === 'crash') this.stats.crashes++;
    else this.stats.garbage++;
    const batch = slot.batch;
    const wasStarting = slot.state === 'starting';
    this.retire(slot, 'starting');
    if (batch) this.answer(batch.run, batch.indices, kind === 'timeout' ? { status: 'timeout' } : { status: 'error', message });
    if (wasStarting) slot.startFailures++;
    if (this.disposed || slot.startFailures >= this.opts.maxStartFailures) {
      slot.state = 'dead';
      this.notifyReady();
    } else {
      this.stats.respawns++;
      this.start(slot);
    }
    this.pump();
  }

  private retire(slot: Slot, state: SlotState): void {
    this.clearTimer(slot);
    const w = slot.worker;
    if (w) {
      w.onmessage = null;
      w.onerror = null;
      w.onmessageerror = null;
      w.terminate();
    }
    slot.worker = null;
    slot.batch = null;
    slot.state = state;
  }

  private clearTimer(slot: Slot): void {
    if (slot.timer !== null) clearTimeout(slot.timer);
    slot.timer = null;
  }

  private notifyReady(): void {
    if (this.slots.some((s) => s.state === 'starting')) return;
    const waiters = this.readyWaiters;
    this.readyWaiters = [];
    for (const w of waiters) w();
  }

  // ---- answers ----

  private answer(run: Run, indices: readonly number[], a: SampleAnswer): void {
    if (run.done) {
      this.stats.stale += indices.length;
      return;
    }
    for (const i of indices) {
      if (run.answers[i] !== undefined) continue;
      run.answers[i] = a;
      run.remaining--;
    }
    this.finishIfDone(run);
  }

  private answerAll(run: Run, a: SampleAnswer): void {
    this.answer(run, run.answers.map((_, i) => i), a);
  }

  private finishIfDone(run: Run): void {
    if (run.done || run.remaining > 0) return;
    run.done = true;
    if (this.current === run) this.current = null;
    run.resolve(this.answerOf(run, false));
  }

  private answerOf(run: Run, superseded: boolean): GenerationAnswer {
    return {
      generation: run.job.generation,
      answers: run.answers.map((a) => a ?? { status: 'error', message: 'superseded' }),
      superseded,
      wallMs: now() - run.startedAt,
    };
  }
}

function now(): number {
  return performance.now();
}

