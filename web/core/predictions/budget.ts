// The paper's cost model (§3.4), measured live. Capitals are wall time, small letters simulated
// time: K frame period, T_p main simulation per frame, L one prediction, A wall s per simulated s,
// t_p simulated s per frame, l look-ahead, n samples, R = t_p / K the tempo.
//   single processor:  K = T_p + n·L,  T_p = A·t_p,  L = A·l   ⇒   n·l = K(1/A − R)
//   W workers beside the main thread: the main thread pays T_p, and a generation's critical path is
//   ⌈n/W⌉·L (each worker runs its batch one rollout after another), so it fits a frame when
//   ⌈n/W⌉·A·l + overhead ≤ K.
// When it does not fit, predictions refresh less often — a new generation is issued only when the
// last one has completed — and the main animation never waits (see docs/predictions.md).

/** Exponential moving average; `null` until the first sample. */
export class Ema {
  private v: number | null = null;
  /** alpha: weight of each new sample, (0, 1] */
  constructor(private readonly alpha = 0.2) {
    if (!(alpha > 0 && alpha <= 1)) throw new RangeError(`Ema: alpha must be in (0, 1], got ${alpha}`);
  }
  add(x: number): void {
    if (!Number.isFinite(x)) return;
    this.v = this.v === null ? x : this.v + this.alpha * (x - this.v);
  }
  get value(): number | null {
    return this.v;
  }
}

/**
 * A from the workers' own timing of their rollouts. The ratio of averaged wall time to averaged
 * simulated time, so a rollout that fails after 10 steps weighs less than a full one, as it costs less.
 */
export class CostMeter {
  private readonly wall: Ema;
  private readonly sim: Ema;
  constructor(alpha = 0.1) {
    this.wall = new Ema(alpha);
    this.sim = new Ema(alpha);
  }
  /** one rollout: wall ms it took, simulated seconds it covered */
  record(wallMs: number, simSeconds: number): void {
    if (!(wallMs >= 0 && simSeconds > 0)) return;
    this.wall.add(wallMs / 1000);
    this.sim.add(simSeconds);
  }
  /** wall s per simulated s, or null before the first rollout */
  get A(): number | null {
    const w = this.wall.value;
    const s = this.sim.value;
    return w === null || s === null || s <= 0 ? null : w / s;
  }
}

export interface BudgetInput {
  /** wall s per simulated s, from the workers (CostMeter.A) */
  A: number;
  /** samples per generation */
  n: number;
  /** look-ahead, simulated s */
  l: number;
  /** frame period, wall s (1/60 at 60 Hz) */
  K: number;
  /** tempo: simulated s per wall s of the main simulation (1/3 … 1) */
  R: number;
  /** workers running predictions in parallel; 0 means the paper's single processor */
  workers: number;
  /** wall s per generation beyond the rollouts: messages, restore, scheduling (measured round trip − A·work) */
  overhead?: number;
  /** A of the main thread if measured apart; defaults to A (same wasm) */
  mainA?: number;
}

export interface Budget {
  /** simulated s the main simulation advances per frame, R·K */
  tp: number;
  /** wall s the main thread spends simulating per frame */
  Tp: number;
  /** wall s per prediction, A·l */
  L: number;
  /** predictions the busiest worker runs per generation */
  perWorker: number;
  /** wall s from issuing a generation to its last answer */
  generationWall: number;
  /** the main simulation alone does not fit a frame: the tempo itself is too high */
  mainExceeded: boolean;
  /** a generation does not fit one frame: predictions refresh every `refreshEveryFrames` frames */
  exceeded: boolean;
  refreshEveryFrames: number;
  /** n·l that fits a frame on a single processor, K(1/A − R) — the paper's relation */
  singleProcessorNL: number;
  /** most samples of look-ahead l that fit a frame with this many workers */
  maxSamples: number;
  /** longest look-ahead for n samples that fits a frame with this many workers, s */
  maxLookahead: number;
}

export function budget(m: BudgetInput): Budget {
  for (const [k, x] of [['A', m.A], ['n', m.n], ['l', m.l], ['K', m.K], ['R', m.R], ['workers', m.workers]] as const) {
    if (!(Number.isFinite(x) && x >= 0)) throw new RangeError(`budget: ${k} must be a finite number ≥ 0, got ${x}`);
  }
  if (!(m.K > 0)) throw new RangeError(`budget: K must be > 0, got ${m.K}`);
  const overhead = m.overhead ?? 0;
  const tp = m.R * m.K;
  const Tp = (m.mainA ?? m.A) * tp;
  const L = m.A * m.l;
  const parallel = m.workers >= 1;
  const perWorker = parallel ? Math.ceil(m.n / m.workers) : m.n;
  // on a single processor the main simulation shares the frame with the predictions
  const generationWall = (parallel ? 0 : Tp) + perWorker * L + (m.n > 0 ? overhead : 0);
  const exceeded = generationWall > m.K;
  const room = parallel ? m.K - overhead : m.K - Tp - overhead;
  const perWorkerFit = L > 0 ? Math.max(0, Math.floor(room / L)) : Infinity;
  return {
    tp,
    Tp,
    L,
    perWorker,
    generationWall,
    mainExceeded: Tp > m.K,
    exceeded,
    refreshEveryFrames: Math.max(1, Math.ceil(generationWall / m.K)),
    singleProcessorNL: m.A > 0 ? m.K * (1 / m.A - m.R) : Infinity,
    maxSamples: parallel ? perWorkerFit * m.workers : perWorkerFit,
    maxLookahead: perWorker > 0 && m.A > 0 ? Math.max(0, room) / (m.A * perWorker) : Infinity,
  };
}
