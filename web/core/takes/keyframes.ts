// Keyframe snapshots along the main timeline, so the performer can scrub back to any moment of the
// take: restore the nearest keyframe at or before it, then replay the recorded events from there
// (at most one interval of steps). Memory is bounded: past `cap` keyframes, the older half is
// thinned to every other one, so recent moments stay dense and a long take costs at most
// cap × snapshot bytes (≈ 1200 × 0.4 kB for the biped).

export interface Keyframe {
  readonly step: number;
  /**
   * Sim.snapshot() taken right after the step that reached `step`, before any event of that
   * step was applied: restoring it and applying the events of `step` onwards replays the take.
   */
  readonly snapshot: Uint8Array;
}

export interface KeyframeOptions {
  /** steps between keyframes (90 = 0.5 s at 180 Hz) */
  every: number;
  /** most keyframes held; past it the older half is thinned */
  cap?: number;
}

export class Keyframes {
  readonly every: number;
  readonly cap: number;
  private frames: Keyframe[] = [];

  constructor({ every, cap = 1200 }: KeyframeOptions) {
    if (!(Number.isInteger(every) && every > 0)) throw new RangeError(`Keyframes: every must be a whole number of steps > 0, got ${every}`);
    if (!(Number.isInteger(cap) && cap >= 4)) throw new RangeError(`Keyframes: cap must be a whole number ≥ 4, got ${cap}`);
    this.every = every;
    this.cap = cap;
  }

  get count(): number {
    return this.frames.length;
  }

  get bytes(): number {
    let n = 0;
    for (const k of this.frames) n += k.snapshot.length;
    return n;
  }

  /** steps of every keyframe held, oldest first */
  steps(): number[] {
    return this.frames.map((k) => k.step);
  }

  /** Forget everything (a new take from reset). */
  clear(): void {
    this.frames = [];
  }

  /**
   * Called after every step the main simulation takes: keeps a keyframe when `every` steps have
   * passed since the last one (the first is always kept). `snapshot` is only called then.
   * Returns whether one was taken.
   */
  offer(step: number, snapshot: () => Uint8Array): boolean {
    const last = this.frames[this.frames.length - 1];
    if (last && (step < last.step + this.every)) return false;
    this.frames.push({ step, snapshot: snapshot() });
    if (this.frames.length > this.cap) this.thin();
    return true;
  }

  /** The latest keyframe at or before `step`, or null if there is none. */
  at(step: number): Keyframe | null {
    let lo = 0;
    let hi = this.frames.length;
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if (this.frames[mid].step <= step) lo = mid + 1;
      else hi = mid;
    }
    return lo === 0 ? null : this.frames[lo - 1];
  }

  /** Drops keyframes after `step` (a re-take from there replaces what followed). */
  truncate(step: number): void {
    let keep = this.frames.length;
    while (keep > 0 && this.frames[keep - 1].step > step) keep--;
    this.frames.length = keep;
  }

  // every other keyframe of the older half goes (the first, step 0, always stays)
  private thin(): void {
    const half = this.frames.length >> 1;
    const kept: Keyframe[] = [];
    for (let i = 0; i < this.frames.length; i++) if (i >= half || i % 2 === 0) kept.push(this.frames[i]);
    this.frames = kept;
  }
}
