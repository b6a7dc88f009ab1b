// What the presenter draws from the predictions, and when a new set of them is asked for.
//
// A generation is one frame's question: one snapshot of the main simulation, one set of input
// samples, one look-ahead. The displayed set is always exactly one generation — the most recent
// one that completed (every sample answered, failed or timed out) — so miniatures from two
// different states are never drawn together. An answer older than the displayed set is dropped.
// A new generation is issued only when the last one has completed: when predictions cost more than
// a frame they refresh less often, and the main animation never waits for them.
import { physicsLimits } from '../../physics';
import { CostMeter, Ema } from './budget';
import type { Sample } from '../sampling';

/** One request to the worker pool. */
export interface RolloutJob {
  /** increases with every job; answers carry it back */
  generation: number;
  character: string;
  /** the main simulation's world (absent: flat): a snapshot restores only into a Sim in its world */
  world?: string;
  /** `Sim.snapshot()` of the main simulation; mapping, mirror and gain scale are in it */
  snapshot: Uint8Array;
  samples: readonly { u: number; v: number }[];
  /** look-ahead, simulated s */
  seconds: number;
  /** the verdict horizon, simulated s ≥ seconds: how far each rollout goes on to see whether it falls */
  verdictSeconds: number;
  /** a strobe pose every this many steps (0: none) */
  strobeEvery: number;
  /** custom mappings the main Sim holds, in the order it was given them */
  customMappings?: readonly string[];
  /** predict what switching mode now would give (paper §5.2): applied after the restore */
  mode?: { mirror?: boolean; mapping?: string };
}

/** A rollout as `Sim.rollout` lays it out, decoded into views (no copies). */
export interface RolloutPoses {
  stepsTaken: number;
  failed: boolean;
  good: boolean;
  /** strobe frames F and links L */
  frames: number;
  links: number;
  /** F × L × (x, y, angle), world metres, y up */
  strobe: Float64Array;
  /** L × (x, y, angle) at the end: the look-ahead or the step it failed */
  final: Float64Array;
}

/** How a pose that stood at the look-ahead moves on: its centre of mass there and its velocity, world m and m/s. */
export interface Motion {
  com: readonly [number, number];
  velocity: readonly [number, number];
}

export interface RolloutResult extends RolloutPoses {
  /** simulated seconds of the look-ahead covered, stepsTaken · dt */
  seconds: number;
  /** simulated seconds the rollout ran in all, the steps past the look-ahead included: what it cost */
  simulated: number;
  /** simulated s from the state at which it fell past the look-ahead (by the verdict horizon); null if it did not */
  fallsAt: number | null;
  /** null when it failed within the look-ahead */
  motion: Motion | null;
  /** `stateHash()` of the rollout's final state: what the main simulation will reach */
  hash: string;
  /** wall ms the worker spent on this rollout (restore included) */
  ms: number;
}

export type SampleAnswer =
  | { status: 'ok'; result: RolloutResult }
  /**
   * `rollout`: the physics itself failed for this sample (a blow-up, a rejected snapshot): the same
   * question gives the same error on any machine. Without it the machine failed (a crash, a trap, a
   * reply that could not be read, no workers): asking again may well succeed.
   */
  | { status: 'error'; message: string; rollout?: boolean }
  | { status: 'timeout' };

/** The pool's answer to one job: one answer per sample, in the job's order. */
export interface GenerationAnswer {
  generation: number;
  answers: SampleAnswer[];
  /** a newer job replaced this one before it completed; its answers are incomplete */
  superseded: boolean;
  /** wall ms from the job reaching the pool to its last answer */
  wallMs: number;
}


/** Decodes `Sim.rollout`'s Float64Array, checking every count against the length. */
export function decodeRollout(raw: Float64Array): RolloutPoses {
  const HEADER = physicsLimits().rolloutHeader;
  if (raw.length < HEADER) throw new RangeError(`decodeRollout: ${raw.length} numbers, the header alone is ${HEADER}`);
  const [steps, failed, frames, links, good] = [raw[0]!, raw[1]!, raw[2]!, raw[3]!, raw[4]!];
  const flag = (x: number) => x === 0 || x === 1;
  if (!Number.isInteger(steps) || steps < 0 || !Number.isInteger(frames) || frames < 0 || !Number.isInteger(links) || links < 1 || !flag(failed) || !flag(good)) {
    throw new RangeError(`decodeRollout: bad header [${Array.from(raw.subarray(0, HEADER)).join(', ')}]`);
  }
  const expected = HEADER + 3 * links * (frames + 1);
  if (raw.length !== expected) throw new RangeError(`decodeRollout: ${frames} frames of ${links} links need ${expected} numbers, got ${raw.length}`);
  const strobeEnd = HEADER + 3 * links * frames;
  return {
    stepsTaken: steps,
    failed: failed === 1,
    good: good === 1,
    frames,
    links,
    strobe: raw.subarray(HEADER, strobeEnd),
    final: raw.subarray(strobeEnd),
  };
}

/**
 * culled, drawn, drawn brighter (§3.3); 'falling': standing at the look-ahead but falling before
 * the verdict horizon, drawn with a warning and never highlighted; 'missing' has nothing to draw
 * (timed out)
 */
export type Verdict = 'failed' | 'falling' | 'ordinary' | 'good' | 'missing';

export interface Prediction extends Sample {
  generation: number;
  verdict: Verdict;
  failed: boolean;
  /** stands at the look-ahead, falls before the verdict horizon */
  falling: boolean;
  highlighted: boolean;
  /** null unless the rollout answered */
  result: RolloutResult | null;
  /** why a rollout has no result */
  message?: string;
}

/** The entries `window.glimpse.state().predictions` shows; timed-out samples are left out. */
export interface PredictionEntry {
  u: number;
  v: number;
  generation: number;
  failed: boolean;
  falling: boolean;
  /** simulated s from the state at which a falling one falls */
  fallsAt: number | null;
  highlighted: boolean;
}

export interface PredictionView {
  /** generation of the displayed set, null before the first completes */
  generation: number | null;
  /** the latest generation issued */
  issued: number;
  /** frames since the displayed set's snapshot was taken; 1 is as fresh as it gets */
  age: number | null;
  /** a generation is out with the workers */
  inFlight: boolean;
  /** look-ahead of the displayed set, s */
  lookahead: number | null;
  /** verdict horizon of the displayed set, s: what each of its rollouts ran for at most */
  verdictSeconds: number | null;
  /** frames between the snapshots of the last displayed sets, averaged */
  refreshFrames: number | null;
  /** wall ms from issue to completion of a generation, averaged; minus the rollouts, the overhead */
  roundTripMs: number | null;
  predictions: readonly Prediction[];
}

export interface SchedulerOptions {
  /** strobe pose every this many steps; 12 steps of 1/180 s is every 1/15 s */
  strobeEvery?: number;
  /** frames after which an unanswered generation is given up on (the pool's timeouts come first) */
  stallFrames?: number;
}

interface Issued {
  generation: number;
  frame: number;
  samples: readonly Sample[];
  lookahead: number;
  verdictSeconds: number;
}

interface Displayed extends Issued {
  predictions: Prediction[];
}

/** What a generation is asked from. */
export interface IssueFrom {
  character: string;
  world?: string;
  snapshot: Uint8Array;
  samples: readonly Sample[];
  lookahead: number;
  /** the verdict horizon, s; the look-ahead (no verdict beyond it) when absent or shorter */
  verdictSeconds?: number;
  customMappings?: readonly string[];
  mode?: RolloutJob['mode'];
}

export class PredictionScheduler {
  /** A: wall s per simulated s, from the workers' own timing */
  readonly cost = new CostMeter();
  private frameNo = 0;
  private nextGeneration = 1;
  private inFlight: Issued | null = null;
  /** issued and not yet answered, including given-up ones (still accepted if newer than the display) */
  private readonly outstanding = new Map<number, Issued>();
  private displayed: Displayed | null = null;
  private readonly refresh = new Ema(0.2);
  private readonly roundTrip = new Ema(0.2);
  private readonly strobeEvery: number;
  private readonly stallFrames: number;

  constructor(options: SchedulerOptions = {}) {
    this.strobeEvery = options.strobeEvery ?? 12;
    this.stallFrames = options.stallFrames ?? 240;
  }

  /** Once per animation frame, before issuing. */
  tick(): void {
    this.frameNo++;
  }

  /** The previous generation has completed (or stalled), so a new one may be issued. */
  get canIssue(): boolean {
    return this.inFlight === null || this.frameNo - this.inFlight.frame > this.stallFrames;
  }

  /** the generation out with the workers, null when none */
  get inFlightGeneration(): number | null {
    return this.inFlight?.generation ?? null;
  }

  /**
   * A new generation from the main simulation's current snapshot. Throws while one is in flight,
   * unless `replace`: then the one in flight is given up (the pool supersedes it) and this one is
   * the question that matters (automatic control's, which the simulation waits for).
   */
  issue(from: IssueFrom, replace = false): RolloutJob {
    if (!this.canIssue && !replace) throw new Error(`issue: generation ${this.inFlight?.generation} is still in flight; check canIssue first`);
    const verdictSeconds = Math.max(from.lookahead, from.verdictSeconds ?? from.lookahead);
    const issued: Issued = { generation: this.nextGeneration++, frame: this.frameNo, samples: from.samples.slice(), lookahead: from.lookahead, verdictSeconds };
    this.inFlight = issued;
    this.outstanding.set(issued.generation, issued);
    return {
      generation: issued.generation,
      character: from.character,
      ...(from.world !== undefined && from.world !== 'flat' && { world: from.world }),
      snapshot: from.snapshot,
      samples: issued.samples.map(({ u, v }) => ({ u, v })),
      seconds: from.lookahead,
      verdictSeconds,
      strobeEvery: this.strobeEvery,
      ...(from.customMappings?.length ? { customMappings: from.customMappings } : {}),
      ...(from.mode ? { mode: from.mode } : {}),
    };
  }

  /** An answer from the pool. True when it became the displayed set; false when dropped as stale. */
  receive(answer: GenerationAnswer): boolean {
    const issued = this.outstanding.get(answer.generation);
    if (this.inFlight?.generation === answer.generation) this.inFlight = null;
    if (!issued) return false;
    this.outstanding.delete(answer.generation);
    if (answer.superseded) return false;
    if (this.displayed && answer.generation <= this.displayed.generation) return false;
    if (answer.answers.length !== issued.samples.length) {
      throw new Error(`receive: generation ${answer.generation} has ${answer.answers.length} answers for ${issued.samples.length} samples`);
    }
    for (const a of answer.answers) if (a.status === 'ok') this.cost.record(a.result.ms, a.result.simulated);
    this.roundTrip.add(answer.wallMs);
    // anything older than what is now displayed would only be dropped later: forget it now
    for (const g of this.outstanding.keys()) if (g < answer.generation) this.outstanding.delete(g);
    if (this.displayed) this.refresh.add(issued.frame - this.displayed.frame);
    this.displayed = { ...issued, predictions: issued.samples.map((s, i) => predictionOf(s, issued.generation, answer.answers[i]!)) };
    return true;
  }

  /** The main state jumped (rewind, character or mapping switched, reset): nothing issued so far is valid. */
  invalidate(): void {
    this.inFlight = null;
    this.outstanding.clear();
    this.displayed = null;
  }

  view(): PredictionView {
    const d = this.displayed;
    return {
      generation: d?.generation ?? null,
      issued: this.nextGeneration - 1,
      age: d ? this.frameNo - d.frame : null,
      inFlight: this.inFlight !== null,
      lookahead: d?.lookahead ?? null,
      verdictSeconds: d?.verdictSeconds ?? null,
      refreshFrames: this.refresh.value,
      roundTripMs: this.roundTrip.value,
      predictions: d?.predictions ?? [],
    };
  }

  stateEntries(): PredictionEntry[] {
    return (this.displayed?.predictions ?? [])
      .filter((p) => p.verdict !== 'missing')
      .map(({ u, v, generation, failed, falling, highlighted, result }) => ({ u, v, generation, failed, falling, fallsAt: result?.fallsAt ?? null, highlighted }));
  }
}

function predictionOf(s: Sample, generation: number, a: SampleAnswer): Prediction {
  const base = { dx: s.dx, dy: s.dy, x: s.x, y: s.y, u: s.u, v: s.v, generation };
  switch (a.status) {
    case 'ok': {
      const r = a.result;
      // a highlight is a promise: never on a pose that falls right after the look-ahead
      const falling = !r.failed && r.fallsAt !== null;
      const verdict: Verdict = r.failed ? 'failed' : falling ? 'falling' : r.good ? 'good' : 'ordinary';
      return { ...base, verdict, failed: r.failed, falling, highlighted: verdict === 'good', result: r };
    }
    // a rollout that errored (a blow-up, a rejected snapshot) has no future worth drawing: culled
    case 'error':
      return { ...base, verdict: 'failed', failed: true, falling: false, highlighted: false, result: null, message: a.message };
    case 'timeout':
      return { ...base, verdict: 'missing', failed: false, falling: false, highlighted: false, result: null, message: 'timed out' };
  }
}
