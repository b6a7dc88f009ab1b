// The live take's timeline: its Recorder (every change the performer makes reaches the Sim
// through it, so what is recorded is what the Sim got), its keyframes, the moment shown while
// scrubbing back (the head), re-takes that keep what they replace as a branch, and the list of
// takes. The session owns the Sim and decides when; this owns what was performed. No DOM; the
// clock for the recording's cost figure is given.
import { LIMITS, Recorder, RecordingError, startRecording, trimToOut, worldOf, type Recording, type SimLike } from '../recording';
import type { Physics, PhysicsSim } from '../physics-port';
import { Keyframes } from './keyframes';
import { redrive, showPast } from './rewind';
import { Takes, type FinishedTake, type Marks, type TakeInfo } from './takes';

/** Simulated seconds between keyframes on the live timeline. */
export const KEYFRAME_SECONDS = 0.5;

/** What the timeline uses of the main Sim: a replay's part, and its clock. */
export type TakeSim = SimLike & Pick<PhysicsSim, 'dt'>;

/** What state() reports about the recording. */
export interface RecordingState {
  /** id of the live take */
  take: number;
  name: string;
  /** steps recorded in the live take (its head; while scrubbing, where it was left) */
  steps: number;
  /** events the Recorder holds (inputs, switches, gain changes) */
  events: number;
  marks: Marks;
  /** while scrubbing, the step shown; else null */
  scrub: number | null;
  keyframes: number;
  /** every take, oldest first, the live one included */
  takes: TakeInfo[];
}

/** Time spent recording, for the overhead figure: Recorder calls and keyframe snapshots. */
export interface RecordingCost {
  frames: number;
  /** ms in Recorder calls (input, mapping, mirror, gain) */
  recorderMs: number;
  recorderCalls: number;
  /** ms taking keyframe snapshots */
  keyframeMs: number;
  keyframes: number;
}

/** Where the live take was when the performer started scrubbing back. */
interface Head {
  /** the whole take up to then: what a re-take keeps as a branch, and the events scrubbing replays */
  take: Recording;
  snapshot: Uint8Array;
  /** the step shown now */
  at: number;
}

/** What the timeline makes its own Sims with: to replay a take it resumes, to cut a shared one. */
export type TakePhysics = Physics<TakeSim & Pick<PhysicsSim, 'free'>>;

export interface LiveTakeOptions {
  physics: TakePhysics;
  /** finished takes kept from before a reload (take-archive.ts), oldest first */
  takes?: readonly FinishedTake[];
  /** ms clock for the cost figure; performance.now by default */
  now?: () => number;
  /** called after every change a panel should show (marks, name, takes) */
  onChange?: () => void;
}

export function keyframeEvery(dt: number): number {
  return Math.max(1, Math.round(KEYFRAME_SECONDS / dt));
}

export class LiveTake {
  /**
   * The challenge this take is an attempt at (from its step 0), carried by its recording; null for
   * a free performance. A new take starts with none.
   */
  challenge: string | null = null;
  readonly takes: Takes;
  private sim!: TakeSim;
  private recorder!: Recorder;
  private keyframes!: Keyframes;
  private head: Head | null = null;
  private readonly cost: RecordingCost = { frames: 0, recorderMs: 0, recorderCalls: 0, keyframeMs: 0, keyframes: 0 };
  private readonly now: () => number;
  private readonly physics: TakePhysics;
  private readonly changed: () => void;

  constructor(options: LiveTakeOptions) {
    this.physics = options.physics;
    this.takes = new Takes(options.takes);
    this.now = options.now ?? (() => performance.now());
    this.changed = options.onChange ?? (() => {});
  }

  // ---- a take begins

  /**
   * A new take on a Sim just made (step 0), with the custom mappings it holds (name → JSON, in its
   * order): the Sim's settings now are the take's start. Throws, leaving the old take, if the
   * recording cannot start.
   */
  begin(sim: TakeSim, customs: ReadonlyMap<string, string>): void {
    const recorder = startRecording(sim, customs, this.physics.fileJson?.(sim.character));
    const keyframes = new Keyframes({ every: keyframeEvery(sim.dt) });
    keyframes.offer(0, () => sim.snapshot());
    // the take before ends here, an attempt at whatever challenge it was; the new one is none yet
    if (this.recorder) this.takes.finishLive(this.recordingOrNull());
    this.challenge = null;
    this.takes.startLive(sim.character);
    this.adopt(sim, recorder, keyframes);
  }

  /**
   * Take `id` replayed into a fresh Sim, ready to continue live from its end; the live take is
   * kept as it is now (however short: the performer chose to keep it). Returns the Sim and the
   * custom mappings the replay gave it; throws, changing nothing, if the take does not replay.
   */
  resume<S extends TakeSim & Pick<PhysicsSim, 'free'>>(id: number, physics: Physics<S>): { sim: S; customs: ReadonlyMap<string, string> } {
    const rec = this.takes.recording(id);
    if (!rec) throw new RecordingError('invalid', `There is no take ${id}.`);
    const sim = physics.create(rec.character, worldOf(rec));
    let recorder: Recorder;
    const keyframes = new Keyframes({ every: keyframeEvery(sim.dt) });
    try {
      recorder = redrive(rec, sim, keyframes);
    } catch (e) {
      sim.free();
      throw e;
    }
    this.takes.finishLive(this.recordingOrNull(), 'any');
    this.takes.resume(id);
    this.adopt(sim, recorder, keyframes);
    // a replay gives the Sim the recording's custom mappings, in the recording's order
    return { sim, customs: new Map(rec.mappings.filter((m) => m.custom !== undefined).map((m) => [m.name, m.custom!])) };
  }

  // ---- what the performer does, recorded as the Sim receives it

  input(u: number, v: number, auto: boolean): void {
    this.timed(() => this.recorder.input(u, v, auto));
  }

  mapping(name: string): void {
    this.timed(() => this.recorder.mapping(name));
  }

  mirror(on: boolean): void {
    this.timed(() => this.recorder.mirror(on));
  }

  gainScale(scale: number): void {
    this.timed(() => this.recorder.gainScale(scale));
  }

  /** After the Sim stepped: a keyframe when one is due. */
  stepped(): void {
    const t0 = this.now();
    if (this.keyframes.offer(this.sim.stepCount(), () => this.sim.snapshot())) {
      this.cost.keyframeMs += this.now() - t0;
      this.cost.keyframes++;
    }
  }

  /** One frame went by (the cost figure is per frame). */
  frame(): void {
    this.cost.frames++;
  }

  // ---- scrubbing back and re-taking

  /** A past moment is showing: nothing the performer does applies until a re-take. */
  get scrubbing(): boolean {
    return this.head !== null;
  }

  /** steps in the live take: its head, wherever scrubbing shows */
  get headStep(): number {
    return this.head ? this.head.take.endStep : this.sim.stepCount();
  }

  /** while scrubbing, the step shown; else null */
  get scrubStep(): number | null {
    return this.head ? this.head.at : null;
  }

  /**
   * Shows the live take at `step` (0 … head) on the Sim: the nearest keyframe restored and the
   * recorded events replayed from there. Nothing recorded changes until a re-take from here;
   * showing the head again leaves the take as it was. Throws (the Sim keeps a good state) if the
   * physics fails.
   */
  show(step: number): void {
    if (!this.head) {
      const take = this.recorder.take();
      this.head = { take, snapshot: this.sim.snapshot(), at: take.endStep };
    }
    const head = this.head;
    const at = Math.min(Math.max(Math.round(step), 0), head.take.endStep);
    if (at === head.take.endStep) this.sim.restore(head.snapshot);
    else showPast(this.sim, this.keyframes, head.take.events, head.take.mappings.map((m) => m.name), at);
    head.at = at;
  }

  /** Back to the head of the take, as it was before scrubbing. */
  back(): void {
    if (!this.head) return;
    this.show(this.head.take.endStep);
    this.head = null;
  }

  /**
   * The performer acts on a past moment (resume, a step, a switch): the take from there on is
   * replaced. The whole take up to the head is kept as a branch, and the live take continues from
   * here: the Recorder forgets the events after it, the keyframes after it go. True when it did
   * (the Sim then holds whatever input the take had at that moment).
   */
  retake(): boolean {
    const head = this.head;
    if (!head) return false;
    this.head = null;
    if (head.at === head.take.endStep) return false;
    this.takes.branch(this.withMarks(head.take, this.takes.name, this.takes.marks), head.at);
    this.timed(() => this.recorder.rewound());
    this.keyframes.truncate(head.at);
    return true;
  }

  // ---- the take as a recording

  /** `I` / `O`: marks the take at the moment shown (while scrubbing, the past moment). */
  mark(which: 'in' | 'out'): void {
    this.takes.mark(which, this.sim.stepCount());
    this.changed();
  }

  clearMarks(): void {
    this.takes.clearMarks();
    this.changed();
  }

  rename(name: string): void {
    this.takes.rename(name);
    this.changed();
  }

  /**
   * The live take as a Recording, whole (0 … head), with its name and marks (an unset in mark is
   * the start, an unset out mark the head). Throws RecordingError when it cannot be one (over
   * the 10-minute limit).
   */
  recording(): Recording {
    if (this.headStep > LIMITS.steps) {
      throw new RecordingError('size', `This take is ${Math.round(this.headStep * this.sim.dt)} s long; a recording holds at most ${Math.round(LIMITS.steps * this.sim.dt)} s. Press R to start a new take.`);
    }
    const base = this.head ? this.head.take : this.recorder.take();
    const rec = this.withMarks(base, this.takes.name, this.takes.marks);
    return this.challenge === null ? rec : { ...rec, challenge: this.challenge };
  }

  /** Take `id` (the live one or a finished one) as a Recording with its name and marks. */
  recordingOf(id: number): Recording {
    if (id === this.takes.live) return this.recording();
    const rec = this.takes.recording(id);
    const info = this.takes.info(0).find((t) => t.id === id);
    if (!rec || !info) throw new RecordingError('invalid', `There is no take ${id}.`);
    return this.withMarks(rec, info.name, info.marks);
  }

  /**
   * What a link carries: the take cut at its out mark (the in mark stays; a player starts there),
   * the final hash recomputed by replaying into a fresh Sim.
   */
  shareable(id = this.takes.live): Recording {
    const rec = this.recordingOf(id);
    if (rec.marks.out === rec.endStep) return rec;
    const sim = this.physics.create(rec.character, worldOf(rec));
    try {
      return trimToOut(rec, sim);
    } finally {
      sim.free();
    }
  }

  /** The live take as it stands, with its name and marks, for keeping across a reload; null when it cannot be a recording. */
  kept(): FinishedTake | null {
    const rec = this.recordingOrNull();
    return rec ? this.takes.liveAs(rec) : null;
  }

  state(): RecordingState {
    const steps = this.headStep;
    return {
      take: this.takes.live,
      name: this.takes.name,
      steps,
      events: this.head ? this.head.take.events.length : this.recorder.eventCount,
      marks: this.takes.marks,
      scrub: this.head ? this.head.at : null,
      keyframes: this.keyframes.count,
      takes: this.takes.info(steps),
    };
  }

  /** Time spent recording so far (the overhead figure). */
  costs(): RecordingCost {
    return { ...this.cost };
  }

  // ---- internals

  private adopt(sim: TakeSim, recorder: Recorder, keyframes: Keyframes): void {
    this.sim = sim;
    this.recorder = recorder;
    this.keyframes = keyframes;
    this.head = null;
  }

  private withMarks(rec: Recording, name: string, marks: Marks): Recording {
    const out = Math.min(marks.out ?? rec.endStep, rec.endStep);
    const inn = Math.min(marks.in ?? 0, out);
    return { ...rec, name, marks: { in: inn, out } };
  }

  // a take past the 10-minute limit cannot be a Recording: it is not kept (the HUD said so)
  private recordingOrNull(): Recording | null {
    if (!this.recorder) return null;
    try {
      return this.recording();
    } catch {
      return null;
    }
  }

  // times a Recorder call for the overhead figure
  private timed(call: () => void): void {
    const t0 = this.now();
    try {
      call();
    } finally {
      this.cost.recorderMs += this.now() - t0;
      this.cost.recorderCalls++;
    }
  }
}
