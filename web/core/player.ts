// The player for a recording someone shared (or the gallery, or a file): play/pause, speed, scrub,
// loop, over an incremental Replayer, and the verdict when the replay reaches the end — the
// recording's final hash reproduced ("exact replay") or not. No DOM: the page feeds it real
// seconds per frame, tests feed it whatever they like.
import { RecordingError, Replayer, type Recording, type SimLike } from './recording';
import { messageOf } from './text';
import type { PhysicsSim } from './physics-port';

/** Playback speeds offered, in simulated seconds per real second. */
export const PLAYER_SPEEDS = [0.25, 0.5, 1, 2, 4] as const;

/** Longest real interval one frame may account for (a hidden tab does not fast-forward). */
const MAX_FRAME_SECONDS = 0.1;

export type ReplayVerdict = 'exact' | 'mismatch';

/** What the player needs of its Sim: the replay's needs and what is drawn. */
export type PlayerSim = SimLike & Pick<PhysicsSim, 'dt' | 'linkPoses' | 'targetPoses' | 'com' | 'free'>;

export interface PlayerState {
  name: string;
  character: string;
  step: number;
  /** the in mark: where playing starts (and loops back to) */
  inStep: number;
  endStep: number;
  /** simulated seconds, step × dt */
  time: number;
  duration: number;
  playing: boolean;
  speed: number;
  loop: boolean;
  /** set once the replay has reached the end: the final hash reproduced, or not */
  verdict: ReplayVerdict | null;
  /** the Sim's hash at the end when it was reached, and the recorded one */
  endHash: string | null;
  finalHash: string;
  /** the input in force came from automatic control (the red dot) */
  auto: boolean;
  /** the replay stopped (the physics refused it) */
  error: string | null;
}

export class Player {
  readonly recording: Recording;
  readonly sim: PlayerSim;
  playing = false;
  speed = 1;
  loop = false;
  verdict: ReplayVerdict | null = null;
  endHash: string | null = null;
  error: string | null = null;
  /**
   * The custom mappings' JSON in the order the Sim was given them: a rollout worker needs them to
   * restore the Sim's snapshots (the replay's predictions).
   */
  readonly customMappings: readonly string[];
  private readonly replayer: Replayer;
  /** steps owed to the replay (fractional) */
  private owed = 0;
  private jumpCount = 0;

  /**
   * Opens `rec` on a fresh `sim` (the player owns it from here: dispose() frees it), paused at
   * the in mark. Throws RecordingError if the Sim cannot play it.
   */
  constructor(rec: Recording, sim: PlayerSim) {
    this.recording = rec;
    this.sim = sim;
    // applyStart gives a fresh Sim the recording's custom mappings, in its order, after the built-in ones
    const builtIn = sim.mappings();
    this.customMappings = rec.mappings.filter((m) => m.custom !== undefined && !builtIn.includes(m.name)).map((m) => m.custom!);
    try {
      this.replayer = new Replayer(rec, sim);
      this.replayer.seek(rec.marks.in);
    } catch (e) {
      sim.free();
      throw e;
    }
    this.check();
  }

  get step(): number {
    return this.replayer.step;
  }

  get atEnd(): boolean {
    return this.replayer.done;
  }

  get auto(): boolean {
    return this.replayer.auto;
  }

  /**
   * Counts the jumps (every seek, a loop back, playing again from the end): what was computed for
   * the state before a jump says nothing about the state after it.
   */
  get jumps(): number {
    return this.jumpCount;
  }

  play(): void {
    if (this.error) return;
    // from the end, playing again starts over at the in mark
    if (this.replayer.done) this.seek(this.recording.marks.in);
    this.playing = true;
  }

  pause(): void {
    this.playing = false;
  }

  toggle(): void {
    if (this.playing) this.pause();
    else this.play();
  }

  setSpeed(speed: number): void {
    if (Number.isFinite(speed) && speed > 0) this.speed = speed;
  }

  /** Goes to `step` (clamped to 0 … end); seeking back restores the nearest keyframe. */
  seek(step: number): void {
    this.owed = 0;
    this.jumpCount++;
    this.guard(() => this.replayer.seek(step));
    this.check();
  }

  /** One animation frame of `realSeconds`: plays `speed` simulated seconds per real second. */
  frame(realSeconds: number): void {
    if (!this.playing || this.error) return;
    this.owed += (Math.min(Math.max(realSeconds, 0), MAX_FRAME_SECONDS) * this.speed) / this.sim.dt;
    const n = Math.floor(this.owed + 1e-9);
    if (n <= 0) return;
    this.owed -= n;
    this.stepBy(n);
  }

  /**
   * Plays exactly `n` steps, as far as the end (the browser tests' manual clock counts steps, not
   * seconds); at the end it loops or pauses. Paused, nothing. Returns the steps taken.
   */
  stepBy(n: number): number {
    if (!this.playing || this.error || !(n > 0)) return 0;
    const from = this.replayer.step;
    this.guard(() => this.replayer.advance(from + Math.floor(n)));
    const taken = this.replayer.step - from;
    this.check();
    if (this.replayer.done) {
      if (this.loop) this.seek(this.recording.marks.in);
      else this.pause();
    }
    return taken;
  }

  state(): PlayerState {
    const dt = this.sim.dt;
    return {
      name: this.recording.name,
      character: this.recording.character,
      step: this.replayer.step,
      inStep: this.recording.marks.in,
      endStep: this.recording.endStep,
      time: this.replayer.step * dt,
      duration: this.recording.endStep * dt,
      playing: this.playing,
      speed: this.speed,
      loop: this.loop,
      verdict: this.verdict,
      endHash: this.endHash,
      finalHash: this.recording.finalHash,
      auto: this.replayer.auto,
      error: this.error,
    };
  }

  /** Frees the Sim. */
  dispose(): void {
    this.playing = false;
    this.sim.free();
  }

  // at the end, the replay's hash against the recorded one: the "reproduced" verdict
  private check(): void {
    if (!this.replayer.done || this.error) return;
    this.endHash = this.replayer.hash();
    this.verdict = this.endHash === this.recording.finalHash ? 'exact' : 'mismatch';
  }

  private guard(f: () => void): void {
    try {
      f();
    } catch (e) {
      this.playing = false;
      this.error = e instanceof RecordingError ? e.message : `The replay stopped: ${messageOf(e)}`;
    }
  }
}
