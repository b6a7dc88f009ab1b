// Adaptive tempo (paper §3.4: K = T_p + n·L, R = t_p / K): when the predictions cannot keep up
// with the main simulation, run it slower, as the paper's single processor did by construction,
// and speed it up again when they can; never faster than the tempo the performer chose.
//
// What "keep up" means is held by the step gate (step-gate.ts), not guessed here: automatic
// control holds the simulation at a control point until its predictions of that state are back,
// and with this option on the drawn predictions may not lag the state on screen by more than two
// frames. Each frame says whether the simulation was held, and how much of its allowance the
// predictions used (load: 1 means at the limit). Held too often → one stop down; no hold for a
// while and room to spare at the next stop up → one stop up. One stop at a time, never two
// changes within half a second, so a performer can follow it. No DOM, no clock: frames are counted.
import { TEMPO_STOPS } from './tempo';

/** The stops adaptive tempo moves between: the performer's, and slower ones it may need. */
export const ADAPTIVE_STOPS: readonly number[] = [1 / 32, 1 / 24, 1 / 16, 1 / 12, ...TEMPO_STOPS];

/** Lowest tempo adaptive tempo goes to; below it the gates hold the simulation as needed. */
export const ADAPTIVE_MIN = ADAPTIVE_STOPS[0]!;

/** What held the simulation back, in the HUD's words. */
export type Behind = 'predictions' | 'control';

export interface AdaptiveFrame {
  /** the tempo the performer chose */
  chosen: number;
  /** the simulation is running (not paused, no error): frames while stopped count for nothing */
  running: boolean;
  /** what held the simulation back this frame, null if nothing */
  held: Behind | null;
  /**
   * share of their allowance the predictions used this frame, at the tempo now: the drawn set's
   * lag over its limit, or the control's answer time over its period; null when nothing is measured
   */
  load: number | null;
  /** which of them `load` is */
  loadOf?: Behind;
  /**
   * changes when the state jumps (a reset, another character): the first frames after it are
   * warm-up (new Sims in the workers, first rollouts) and decide nothing
   */
  epoch?: number;
}

export interface AdaptiveOptions {
  /** frames looked back on to decide a step down (30: half a second at 60 Hz) */
  downWindow?: number;
  /** share of those frames held that steps down */
  downShare?: number;
  /** frames with no hold before a step up is considered (120: 2 s) */
  upWindow?: number;
  /** the load the next stop up may reach, at most (scaled from now's) */
  upLoad?: number;
  /** frames between two changes, at least */
  dwell?: number;
  /** frames after a start or a jump that decide nothing (60: a second) */
  warmup?: number;
}

export class AdaptiveTempo {
  private readonly downWindow: number;
  private readonly downShare: number;
  private readonly upWindow: number;
  private readonly upLoad: number;
  private readonly dwell: number;
  private readonly warmup: number;
  private epoch: number | undefined;
  private on = true;
  private chosen = 0;
  private current = 0;
  /** recent frames: held or not, and the load, newest last */
  private readonly held: boolean[] = [];
  private readonly loads: number[] = [];
  private sinceChange = Infinity;
  private why: Behind | null = null;
  private lastBehind: Behind = 'predictions';

  constructor(options: AdaptiveOptions = {}) {
    this.downWindow = options.downWindow ?? 30;
    this.downShare = options.downShare ?? 0.2;
    this.upWindow = options.upWindow ?? 120;
    this.upLoad = options.upLoad ?? 0.75;
    this.dwell = options.dwell ?? 30;
    this.warmup = options.warmup ?? 60;
  }

  /** Off: the simulation runs at the chosen tempo, whatever the predictions do. */
  setEnabled(on: boolean): void {
    if (on === this.on) return;
    this.on = on;
    this.restart(this.chosen);
  }

  get enabled(): boolean {
    return this.on;
  }

  /** The tempo to run at (the chosen one until frames say otherwise). */
  get tempo(): number {
    return this.current || this.chosen;
  }

  /** What brought it below the chosen tempo, null while it runs at the chosen one. */
  get reason(): Behind | null {
    return this.tempo < this.chosen ? this.why : null;
  }

  /** One frame; returns the tempo to run the next one at. */
  frame(f: AdaptiveFrame): number {
    // the performer chose another tempo: theirs applies at once, and the measuring starts over
    if (f.chosen !== this.chosen) this.restart(f.chosen);
    if (f.epoch !== this.epoch) {
      this.epoch = f.epoch;
      this.forget();
      this.sinceChange = this.dwell - this.warmup;
    }
    if (!this.on || !f.running) return this.tempo;
    push(this.held, f.held !== null, this.upWindow);
    push(this.loads, f.load ?? 0, this.upWindow);
    if (f.held) this.lastBehind = f.held;
    else if (f.load !== null && f.load >= 1 && f.loadOf) this.lastBehind = f.loadOf;
    this.sinceChange++;
    if (this.sinceChange < this.dwell) return this.tempo;
    const recent = this.held.slice(-this.downWindow);
    const heldShare = recent.filter(Boolean).length / this.downWindow;
    const down = below(this.tempo);
    if (heldShare >= this.downShare && down !== null) {
      this.change(down, this.lastBehind);
      return this.tempo;
    }
    if (this.tempo < this.chosen && this.held.length >= this.upWindow && !this.held.includes(true)) {
      const up = Math.min(this.chosen, above(this.tempo) ?? this.chosen);
      const worst = Math.max(...this.loads);
      if (worst * (up / this.tempo) <= this.upLoad) this.change(up, this.why);
    }
    return this.tempo;
  }

  private change(to: number, why: Behind | null): void {
    this.current = to;
    this.why = why;
    this.sinceChange = 0;
    // what was measured at the old tempo says little about the new one
    this.forget();
  }

  private restart(chosen: number): void {
    this.chosen = chosen;
    this.current = chosen;
    this.why = null;
    this.sinceChange = this.dwell - this.warmup;
    this.forget();
  }

  private forget(): void {
    this.held.length = 0;
    this.loads.length = 0;
  }
}

function push<T>(xs: T[], x: T, max: number): void {
  xs.push(x);
  if (xs.length > max) xs.shift();
}

const SAME = 1e-9;

// the next stop below `t` and above it (a chosen tempo between stops steps to its neighbours)
function below(t: number): number | null {
  for (let i = ADAPTIVE_STOPS.length - 1; i >= 0; i--) if (ADAPTIVE_STOPS[i]! < t - SAME) return ADAPTIVE_STOPS[i]!;
  return null;
}

function above(t: number): number | null {
  return ADAPTIVE_STOPS.find((s) => s > t + SAME) ?? null;
}
