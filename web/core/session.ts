// One performance: the main simulation, the controls a performer has over it (pause, tempo,
// character, mapping, mirror, gains), the fixed-step loop that advances it, and its recording.
// No DOM: the browser feeds it timestamps and pointer inputs, tests feed it a fake clock.
//
// Recording is always on from reset: every input, mapping switch, mirror switch and gain change
// reaches the Sim through the take's Recorder, which quantises, applies and records it, so what
// the Sim receives is by construction what a replay will apply. Keyframes along the take let the
// performer scrub back; re-taking from a past moment keeps the replaced take as a branch.
//
// Custom mappings (the mapping editor's) are given to every main Sim by SessionOptions, and every
// take starts by switching through them so its recording carries them all (startRecording). While
// the editor is open it drives the Sim directly: the take so far is kept, nothing more is recorded,
// and closing the editor reinstalls the Sim.
//
// The loop steps in segments that end at control points (step-gate.ts). Automatic control and a
// scripted performer act only there, and a gate may hold the simulation at one until the
// predictions it needs are back: what happens at a step never depends on the machine's speed.
import { characterExtent, parseCharacterDrawing, type CharacterDrawing, type Extent } from './character';
import type { Input } from './input';
import { Keyframes } from './takes/keyframes';
import type { Physics, PhysicsSim } from './physics-port';
import type { SimLike } from './recording';

/** What a session uses of its Sim: the replay's part (a take is replayed into it), and what it shows. */
export type SessionSim = SimLike & Pick<PhysicsSim, 'dt' | 'time' | 'linkPoses' | 'targetPoses' | 'jointAngles' | 'com' | 'failed' | 'free'>;
import { FixedStepLoop } from './loop';
import { cyclePattern, normalisePrediction, stepLookahead, stepSpacing, type PredictionSettings } from './prediction-settings';
import { startRecording } from './mapping-editor';
import { LIMITS, Recorder, RecordingError, trimToOut, type Recording } from './recording';
import { redrive, showPast } from './takes/rewind';
import { clampGainScale, type DisplaySettings, type Settings } from './settings';
import { Takes, type FinishedTake, type Marks, type TakeInfo } from './takes/takes';
import { controlPeriod, type Hold, type StepGate } from './step-gate';
import { clampTempo, tempoDown, tempoUp } from './tempo';
import { messageOf } from './text';

export interface SessionOptions {
  /**
   * Gives a freshly made main Sim the performer's custom mappings (after its built-in ones) and
   * returns them, name → mapping JSON, in the order the Sim now holds them. Replays (sharing,
   * taking up an earlier take) use a plain Sim instead: a recording carries its own.
   */
  customMappings?: (sim: SessionSim) => ReadonlyMap<string, string>;
  /** finished takes kept from before a reload (core/take-archive.ts), oldest first */
  takes?: readonly FinishedTake[];
}

/** What `window.glimpse.state()` reports about the session (plain data, a fresh copy each call). */
export interface SessionState {
  character: string;
  characters: string[];
  mapping: string;
  mappings: string[];
  mirror: boolean;
  paused: boolean;
  /** simulated seconds per real second: the tempo the performer chose */
  tempo: number;
  /** the tempo the simulation runs at now: the chosen one, or lower while adaptive tempo holds it back */
  runningTempo: number;
  /** simulated seconds since the last reset */
  time: number;
  /** fixed steps since the last reset */
  steps: number;
  /** 16 hex digits over the whole simulation state */
  hash: string;
  /** the input the current PD targets came from */
  input: Input;
  /** actuated joint angles, radians, in the character's joint order */
  jointAngles: number[];
  /** the root link's pose: world metres, y up, radians */
  root: { x: number; y: number; angle: number };
  /** centre of mass, world metres */
  com: { x: number; y: number };
  /** height of the character's lowest drawn point, metres: > 0 means it is in the air */
  lowest: number;
  gainScale: number;
  /** the character met its failure condition (fell) */
  failed: boolean;
  /** the message of a simulation error that paused the session, else null */
  error: string | null;
  /** the mapping editor holds the Sim (nothing is recorded) */
  editing: boolean;
  /** the live take: its recording, marks, keyframes, the scrub position and the other takes */
  recording: RecordingState;
}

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

/** What one frame of the session took. */
export interface SessionTick {
  /** fixed steps taken */
  steps: number;
  /** steps the frame owed but did not take, because of `held` */
  heldSteps: number;
  /** what held the simulation back this frame, null when nothing did */
  held: Hold | null;
  realSeconds: number;
}

/** A performer given as a function of simulated time (seconds since the reset) instead of the pointer. */
export type ScriptedPerformer = (t: number) => Input;

/** `.` advances this much simulated time: one display frame at 60 Hz. */
export const SINGLE_STEP_SECONDS = 1 / 60;

/** Simulated seconds between keyframes on the live timeline. */
export const KEYFRAME_SECONDS = 0.5;

/** Where the live take was when the performer started scrubbing back. */
interface Head {
  /** the whole take up to then: what a re-take keeps as a branch, and the events scrubbing replays */
  take: Recording;
  snapshot: Uint8Array;
  /** the step shown now */
  at: number;
}

export class Session {
  readonly settings: Settings;
  paused = false;
  error: string | null = null;
  /** the character's drawing data */
  drawing!: CharacterDrawing;
  /** the character's box in its starting pose, for framing the camera */
  standingExtent!: Extent;
  /**
   * Bumped whenever the state jumps (reset, character switch, scrubbing, another take): consumers
   * re-sync (the camera snaps, predictions from before are dropped).
   */
  generation = 0;
  readonly takes: Takes;

  private sim!: SessionSim;
  private recorder!: Recorder;
  private keyframes!: Keyframes;
  private loop!: FixedStepLoop;
  /** the performer's input (the pointer), and whether it changed since it was last applied */
  private performer: Input = { u: 0.5, v: 0.5 };
  private performerDirty = false;
  /** the Sim holds an automatic input (so the performer's applies again when control lets go) */
  private autoApplied = false;
  private head: Head | null = null;
  private readonly cost: RecordingCost = { frames: 0, recorderMs: 0, recorderCalls: 0, keyframeMs: 0, keyframes: 0 };
  private readonly physics: Physics<SessionSim>;
  private readonly options: SessionOptions;
  /** the main Sim's custom mappings, name → JSON, in its order */
  private customs: ReadonlyMap<string, string> = new Map();
  private editingNow = false;
  /** what may hold the simulation back, and chooses automatic inputs; null: nothing */
  private gate: StepGate | null = null;
  /** fixed steps between control points */
  private period = 1;
  /** the control point whose input was applied, so a held frame does not apply it twice */
  private pointDone = -1;
  /** the control point whose performer input was taken, and that input */
  private pointAt = -1;
  private pointPerformer: Input = { u: 0.5, v: 0.5 };
  /** `.` presses not yet stepped (a gate held them) */
  private pendingSteps = 0;
  private script: ScriptedPerformer | null = null;
  private stopAt: number | null = null;
  private running = 0;
  private readonly listeners = new Set<() => void>();
  private readonly drawings = new Map<string, CharacterDrawing>();

  constructor(physics: Physics<SessionSim>, settings: Settings, options: SessionOptions = {}) {
    this.physics = physics;
    this.options = options;
    this.takes = new Takes(options.takes);
    this.settings = structuredClone(settings);
    const names = physics.characters();
    if (!names.includes(this.settings.character)) this.settings.character = names.includes('luxo') ? 'luxo' : names[0];
    this.settings.tempo = clampTempo(this.settings.tempo);
    this.settings.gainScale = clampGainScale(this.settings.gainScale);
    this.install(this.settings.character);
  }

  // ---- reading

  get character(): string {
    return this.settings.character;
  }
  get characters(): string[] {
    return this.physics.characters();
  }
  get mapping(): string {
    return this.sim.mapping();
  }
  get mappings(): string[] {
    return this.sim.mappings();
  }
  get mirror(): boolean {
    return this.sim.mirror();
  }
  /** The tempo the performer chose. */
  get tempo(): number {
    return this.settings.tempo;
  }
  /** The tempo the simulation runs at: the chosen one unless a lower one was asked for (adaptive tempo). */
  get runningTempo(): number {
    return Math.min(this.running || this.settings.tempo, this.settings.tempo);
  }
  /**
   * Runs at `t` instead of the chosen tempo (never faster); null runs at the chosen one. Not a
   * setting: adaptive tempo calls it, frame by frame.
   */
  runAt(t: number | null): void {
    this.running = t === null ? 0 : clampTempoDown(t);
  }
  /** Fixed steps between control points. */
  get controlPeriod(): number {
    return this.period;
  }
  /**
   * The main simulation itself, for the mapping editor (it previews its draft on it). Everything
   * else goes through the session, so that it is recorded.
   */
  get liveSim(): SessionSim {
    return this.sim;
  }
  /** The main Sim's custom mappings as JSON, in its order: what a worker adds to restore its snapshots. */
  get customMappings(): string[] {
    return [...this.customs.values()];
  }
  /** The mapping editor holds the Sim: nothing the performer does is recorded until it closes. */
  get editing(): boolean {
    return this.editingNow;
  }
  get dt(): number {
    return this.sim.dt;
  }
  time(): number {
    return this.sim.time();
  }
  hash(): string {
    return this.sim.stateHash();
  }
  stepCount(): number {
    return this.sim.stepCount();
  }
  /** The main simulation's state as bytes, for the prediction workers. */
  snapshot(): Uint8Array {
    return this.sim.snapshot();
  }
  /** The input the Sim holds (automatic control's when it is on). */
  input(): Input {
    const i = this.sim.input();
    return { u: i[0], v: i[1] };
  }
  /** The performer's own input: where the pointer is (the samples centre on it). */
  performerInput(): Input {
    return { ...this.performer };
  }
  failed(): boolean {
    return this.sim.failed();
  }
  /** Current link poses and the desired pose, [x, y, angle] per link (fresh arrays). */
  poses(): { poses: Float64Array; target: Float64Array; com: Float64Array } {
    return { poses: this.sim.linkPoses(), target: this.sim.targetPoses(), com: this.sim.com() };
  }
  jointAngles(): Float64Array {
    return this.sim.jointAngles();
  }

  state(): SessionState {
    const p = this.sim.linkPoses();
    const c = this.sim.com();
    return {
      character: this.character,
      characters: this.characters,
      mapping: this.mapping,
      mappings: this.mappings,
      mirror: this.mirror,
      paused: this.paused,
      tempo: this.tempo,
      runningTempo: this.runningTempo,
      time: this.sim.time(),
      steps: this.sim.stepCount(),
      hash: this.sim.stateHash(),
      input: this.input(),
      jointAngles: Array.from(this.sim.jointAngles()),
      root: { x: p[0], y: p[1], angle: p[2] },
      com: { x: c[0], y: c[1] },
      lowest: characterExtent(this.drawing, p).minY,
      gainScale: this.settings.gainScale,
      failed: this.sim.failed(),
      error: this.error,
      editing: this.editingNow,
      recording: this.recordingState(),
    };
  }

  recordingState(): RecordingState {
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
  recordingCost(): RecordingCost {
    return { ...this.cost };
  }

  /** Called after every change a panel or the storage should hear about (not on every frame). */
  onChange(listener: () => void): () => void {
    this.listeners.add(listener);
    return () => this.listeners.delete(listener);
  }

  // ---- the loop

  /** The performer's input; it reaches the simulation at the next frame (or single step). */
  setInput(u: number, v: number): void {
    // a scripted performer has the input; the pointer waits until it is done
    if (this.script) return;
    this.performer = { u, v };
    this.performerDirty = true;
  }

  /**
   * What may hold the simulation back from now on, and choose its inputs at control points
   * (automatic control, adaptive tempo); null lets it run freely.
   */
  setGate(gate: StepGate | null): void {
    this.gate = gate;
  }

  /**
   * A performer as a function of simulated time, applied at every control point instead of the
   * pointer (the browser tests' performer); null gives the pointer back.
   */
  perform(script: ScriptedPerformer | null): void {
    this.script = script;
    this.pointAt = -1;
  }

  /**
   * Applies the performer's input now, as a frame would before its steps, without stepping (the
   * frames of a manual clock: a pointer move reaches the simulation before a test advances it).
   */
  applyPending(): void {
    if (!this.gate?.controls && !this.script) this.applyInput();
  }

  /**
   * Takes up to `n` steps now, through the gate, whatever the loop's clock says (a manual clock
   * drives the simulation with it); nothing while paused or showing a past moment.
   */
  stepBy(n: number): { taken: number; held: Hold | null } {
    if (this.paused || this.head || this.error || !(Number.isInteger(n) && n > 0)) return { taken: 0, held: null };
    if (!this.gate?.controls && !this.script) this.applyInput();
    return this.advance(n);
  }

  /** The loop forgets its last timestamp: the next frame steps nothing for the time in between. */
  resyncClock(): void {
    this.loop.reset();
  }

  /** Pauses when the simulation reaches `step` (null: never), exactly there whatever the frames. */
  pauseAtStep(step: number | null): void {
    this.stopAt = step;
  }

  /** One animation frame at `nowMs`: applies the input, takes the steps the loop allows. */
  frame(nowMs: number): SessionTick {
    this.cost.frames++;
    // with a gate that controls, inputs are applied at control points only
    if (!this.gate?.controls && !this.script) this.applyInput();
    const loop = this.loop.frame(nowMs, this.runningTempo, this.paused);
    const owed = this.paused ? this.pendingSteps : loop.steps;
    const { taken, held } = owed > 0 ? this.advance(owed) : { taken: 0, held: null };
    // what a held frame owed is dropped: the performance slows down rather than catch up later
    // in a burst the performer never saw
    if (this.paused) this.pendingSteps = held === null ? 0 : this.pendingSteps - taken;
    return { steps: taken, heldSteps: owed - taken, held, realSeconds: loop.realSeconds };
  }

  // ---- commands

  setPaused(paused: boolean): void {
    if (paused === this.paused) return;
    // resuming after an error would only throw again; the performer resets instead (listeners
    // still hear about it, so a panel checkbox that asked to resume shows paused again)
    if (!paused && this.error) return this.changed();
    // resuming from a past moment re-takes from there
    if (!paused) this.retake();
    this.paused = paused;
    this.pendingSteps = 0;
    if (!paused) this.restartPoints();
    this.changed();
  }

  togglePause(): void {
    this.setPaused(!this.paused);
  }

  /**
   * Advances one display frame of simulated time; pauses first if running. Through the gate like
   * any frame: what it holds back is stepped by the next frames, as soon as it lets go.
   */
  stepOnce(): void {
    if (this.error) return;
    if (!this.paused) this.setPaused(true);
    this.retake();
    if (this.pendingSteps === 0) this.restartPoints();
    if (!this.gate?.controls && !this.script) this.applyInput();
    const n = this.pendingSteps + Math.max(1, Math.round(SINGLE_STEP_SECONDS / this.sim.dt));
    const { taken, held } = this.advance(n);
    this.pendingSteps = held === null ? 0 : n - taken;
    this.changed();
  }

  /**
   * Holds (u, v) for exactly `steps` fixed steps now, whether paused or not: what the main loop does
   * when the performer keeps the pointer on a sample. The oracle check compares a prediction with it.
   * The input goes through the Recorder like any other (quantised), so the take stays replayable.
   */
  stepHolding(u: number, v: number, steps: number): void {
    if (this.error || this.editingNow || !(Number.isInteger(steps) && steps >= 0)) return;
    this.retake();
    this.performerDirty = false;
    this.guard(() => {
      this.record(() => this.recorder.input(u, v, false));
      this.autoApplied = false;
    });
    this.step(steps);
    this.changed();
  }

  /** Back to the character's starting state; keeps mapping, tempo and gains, clears mirror and errors. */
  reset(): void {
    const hadError = this.error !== null;
    this.guard(() => {
      this.install(this.character);
      if (hadError) this.paused = false;
    });
    this.changed();
  }

  setCharacter(name: string): void {
    if (name === this.character || !this.characters.includes(name)) return;
    this.guard(() => this.install(name));
    this.changed();
  }

  nextCharacter(): void {
    const names = this.characters;
    this.setCharacter(names[(names.indexOf(this.character) + 1) % names.length]);
  }

  /** By name, or by 0-based index into `mappings` (keys 1–9). Unknown ones are ignored. */
  selectMapping(which: string | number): boolean {
    const names = this.sim.mappings();
    const name = typeof which === 'number' ? names[which] : which;
    if (name === undefined || !names.includes(name) || this.editingNow) return false;
    if (name !== this.sim.mapping()) {
      this.retake();
      this.guard(() => this.record(() => this.recorder.mapping(name)));
      this.settings.mappings[this.character] = name;
      this.changed();
    }
    return true;
  }

  setMirror(on: boolean): void {
    if (on === this.sim.mirror() || this.editingNow) return;
    this.retake();
    this.guard(() => this.record(() => this.recorder.mirror(on)));
    this.changed();
  }

  toggleMirror(): void {
    this.setMirror(!this.sim.mirror());
  }

  setTempo(t: number): void {
    const tempo = clampTempo(t);
    if (tempo === this.settings.tempo) return;
    this.settings.tempo = tempo;
    this.changed();
  }

  /** Adaptive tempo on or off (the option; the tempo it runs at is runAt's). */
  setAdaptiveTempo(on: boolean): void {
    if (on === this.settings.adaptiveTempo) return;
    this.settings.adaptiveTempo = on;
    this.changed();
  }

  tempoUp(): void {
    this.setTempo(tempoUp(this.settings.tempo));
  }

  tempoDown(): void {
    this.setTempo(tempoDown(this.settings.tempo));
  }

  setGainScale(s: number): void {
    const scale = clampGainScale(s);
    if (scale === this.settings.gainScale) return;
    this.retake();
    this.settings.gainScale = scale;
    if (this.editingNow) this.guard(() => this.sim.setGainScale(scale));
    else this.guard(() => this.record(() => this.recorder.gainScale(scale)));
    this.changed();
  }

  setDisplay<K extends keyof DisplaySettings>(key: K, value: DisplaySettings[K]): void {
    if (this.settings.display[key] === value) return;
    this.settings.display[key] = value;
    this.changed();
  }

  /** One prediction option, normalised (spacing and look-ahead clamp, unknown patterns are ignored). */
  setPrediction<K extends keyof PredictionSettings>(key: K, value: PredictionSettings[K]): void {
    const p = this.settings.predictions;
    const next = normalisePrediction(key, value, p[key]);
    if (next === p[key]) return;
    p[key] = next;
    this.changed();
  }

  /** `P` (+1) and `Shift+P` (−1). */
  cyclePattern(step: number): void {
    this.setPrediction('pattern', cyclePattern(this.settings.predictions.pattern, step));
  }

  /** `=` (+1) and `-` (−1). */
  stepSpacing(step: number): void {
    this.setPrediction('spacing', stepSpacing(this.settings.predictions.spacing, step));
  }

  /** The mouse wheel: positive notches look further ahead. */
  stepLookahead(notches: number): void {
    this.setPrediction('lookahead', stepLookahead(this.settings.predictions.lookahead, notches));
  }

  // ---- the take: marks, name, scrubbing back, re-takes, other takes

  /** steps in the live take: its head, wherever scrubbing shows */
  get headStep(): number {
    return this.head ? this.head.take.endStep : this.sim.stepCount();
  }

  /** while scrubbing, the step shown; else null */
  get scrubStep(): number | null {
    return this.head ? this.head.at : null;
  }

  /** `I` / `O`: marks the take at the moment shown (while scrubbing, the past moment). */
  mark(which: 'in' | 'out'): void {
    this.takes.mark(which, this.sim.stepCount());
    this.changed();
  }

  clearMarks(): void {
    this.takes.clearMarks();
    this.changed();
  }

  nameTake(name: string): void {
    this.takes.rename(name);
    this.changed();
  }

  /**
   * The live take as a Recording, whole (0 … head), with its name and marks (an unset in mark is
   * the start, an unset out mark the head). Throws RecordingError when it cannot be one (over
   * the 10-minute limit).
   */
  take(): Recording {
    if (this.editingNow) {
      throw new RecordingError('invalid', 'The mapping editor is open: what the character does now is not a performance. Close the editor, then share.');
    }
    if (this.headStep > LIMITS.steps) {
      throw new RecordingError('size', `This take is ${Math.round(this.headStep * this.sim.dt)} s long; a recording holds at most ${Math.round(LIMITS.steps * this.sim.dt)} s. Press R to start a new take.`);
    }
    const base = this.head ? this.head.take : this.recorder.take();
    return this.withMarks(base, this.takes.name, this.takes.marks);
  }

  /** Take `id` (the live one or a finished one) as a Recording with its name and marks. */
  takeOf(id: number): Recording {
    if (id === this.takes.live) return this.take();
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
    const rec = this.takeOf(id);
    if (rec.marks.out === rec.endStep) return rec;
    const sim = this.physics.create(rec.character);
    try {
      return trimToOut(rec, sim);
    } finally {
      sim.free();
    }
  }

  /**
   * Shows the live take at `step` (0 … head): pauses, restores the nearest keyframe and replays
   * the recorded events from there. Nothing recorded changes until the performer re-takes from
   * here (resumes, steps, switches); scrubbing back to the head leaves the take as it was.
   */
  scrubTo(step: number): void {
    if (this.editingNow) return;
    if (!this.head) {
      const take = this.guardValue(() => this.recorder.take());
      if (!take) return;
      this.head = { take, snapshot: this.sim.snapshot(), at: take.endStep };
    }
    const head = this.head;
    const at = Math.min(Math.max(Math.round(step), 0), head.take.endStep);
    this.paused = true;
    // scrubbing back is also the way out of a blow-up or a full take: every moment shown is a
    // good state, and a re-take from it continues from there
    this.error = null;
    this.guard(() => {
      if (at === head.take.endStep) this.sim.restore(head.snapshot);
      else showPast(this.sim, this.keyframes, head.take.events, head.take.mappings.map((m) => m.name), at);
      head.at = at;
    });
    this.generation++;
    this.changed();
  }

  /** Back to the head of the take, as it was before scrubbing. */
  endScrub(): void {
    if (!this.head) return;
    this.scrubTo(this.head.take.endStep);
    this.head = null;
    this.changed();
  }

  /**
   * Takes up take `id` again: the live take is kept as it is now, the chosen one is replayed into a
   * fresh Sim through a new Recorder and continues live from its end, paused.
   */
  switchTake(id: number): void {
    if (this.editingNow || id === this.takes.live || this.takes.recording(id) === null) return;
    this.endScrub();
    this.guard(() => {
      const rec = this.takes.recording(id)!;
      const sim = this.physics.create(rec.character);
      const keyframes = new Keyframes({ every: this.keyframeEvery(sim) });
      let recorder: Recorder;
      try {
        recorder = redrive(rec, sim, keyframes);
      } catch (e) {
        sim.free();
        throw e;
      }
      // switching away keeps the live take however short it is: the performer chose to keep it
      this.takes.finishLive(this.liveTakeOrNull(), 1);
      this.takes.resume(id);
      // a replay gives the Sim the recording's custom mappings, in the recording's order
      this.customs = new Map(rec.mappings.filter((m) => m.custom !== undefined).map((m) => [m.name, m.custom!]));
      this.adopt(sim, recorder, keyframes);
      this.settings.gainScale = sim.gainScale();
      this.settings.mappings[sim.character] = sim.mapping();
      this.paused = true;
    });
    this.changed();
  }

  /**
   * The mapping editor takes the Sim: the take so far is kept as it is, and until endEditing the
   * performer's inputs, mapping and mirror switches are not applied (the editor holds them).
   */
  beginEditing(): void {
    if (this.editingNow) return;
    this.endScrub();
    this.takes.finishLive(this.liveTakeOrNull());
    // a stand-in live take: what the editor does to the Sim is dropped, not kept
    this.takes.startLive(this.character);
    this.editingNow = true;
    this.autoApplied = false;
    this.changed();
  }

  /** The editor closed: a fresh Sim (built-in and saved mappings, no preview) and a new take. */
  endEditing(): void {
    if (!this.editingNow) return;
    this.guard(() => this.install(this.character));
    this.editingNow = false;
    this.changed();
  }

  /**
   * The live take as it stands, with its name and marks, for keeping across a reload; null while
   * the editor holds the Sim or when it cannot be a recording (over the limit).
   */
  liveTake(): FinishedTake | null {
    if (this.editingNow) return null;
    const rec = this.liveTakeOrNull();
    return rec ? this.takes.liveAs(rec) : null;
  }

  /** Frees the simulation; the session is unusable afterwards. */
  dispose(): void {
    this.sim.free();
    this.listeners.clear();
  }

  // ---- internals

  private withMarks(rec: Recording, name: string, marks: Marks): Recording {
    const out = Math.min(marks.out ?? rec.endStep, rec.endStep);
    const inn = Math.min(marks.in ?? 0, out);
    return { ...rec, name, marks: { in: inn, out } };
  }

  /**
   * The performer acts on a past moment (resume, a step, a switch): the take from there on is
   * replaced. The whole take up to the head is kept as a branch, and the live take continues from
   * here: the Recorder forgets the events after it, the keyframes after it go.
   */
  private retake(): void {
    const head = this.head;
    if (!head) return;
    this.head = null;
    this.restartPoints();
    if (head.at === head.take.endStep) return;
    this.takes.branch(this.withMarks(head.take, this.takes.name, this.takes.marks), head.at);
    this.guard(() => {
      this.record(() => this.recorder.rewound());
      this.keyframes.truncate(head.at);
    });
    // the Sim now holds whatever input the take had at that moment
    this.autoApplied = false;
  }

  // a take past the 10-minute limit cannot be a Recording: it is not kept (the HUD said so)
  private liveTakeOrNull(): Recording | null {
    try {
      return this.withMarks(this.head ? this.head.take : this.recorder.take(), this.takes.name, this.takes.marks);
    } catch {
      return null;
    }
  }

  private keyframeEvery(sim: SessionSim): number {
    return Math.max(1, Math.round(KEYFRAME_SECONDS / sim.dt));
  }

  private install(name: string): void {
    // build the new one completely before letting go of the old, so a failure leaves a working session
    const sim = this.physics.create(name);
    let drawing = this.drawings.get(name);
    let recorder: Recorder;
    let customs: ReadonlyMap<string, string>;
    try {
      drawing ??= parseCharacterDrawing(this.physics.characterSpec(name));
      customs = this.options.customMappings?.(sim) ?? new Map<string, string>();
      const wanted = this.settings.mappings[name];
      if (wanted && sim.mappings().includes(wanted)) sim.setMapping(wanted);
      sim.setGainScale(this.settings.gainScale);
      // the take starts here: the Sim's settings now are its start. It lists every custom mapping
      // the Sim holds, used or not, because the Sim's identity (and so every hash) covers them
      recorder = startRecording(sim, customs);
    } catch (e) {
      sim.free();
      throw e;
    }
    this.drawings.set(name, drawing);
    // while editing, the live take is the editor's stand-in: dropped
    if (this.recorder) this.takes.finishLive(this.editingNow ? null : this.liveTakeOrNull());
    this.customs = customs;
    this.takes.startLive(name);
    const keyframes = new Keyframes({ every: this.keyframeEvery(sim) });
    keyframes.offer(0, () => sim.snapshot());
    this.adopt(sim, recorder, keyframes);
  }

  /** Makes `sim` (with its recorder and keyframes) the main simulation. */
  private adopt(sim: SessionSim, recorder: Recorder, keyframes: Keyframes): void {
    const old = this.sim as SessionSim | undefined;
    this.sim = sim;
    this.recorder = recorder;
    this.keyframes = keyframes;
    this.head = null;
    old?.free();
    const name = sim.character;
    const drawing = this.drawings.get(name) ?? parseCharacterDrawing(this.physics.characterSpec(name));
    this.drawings.set(name, drawing);
    this.settings.character = name;
    this.drawing = drawing;
    this.standingExtent = characterExtent(drawing, sim.linkPoses());
    this.loop = new FixedStepLoop({ dt: sim.dt });
    // the pointer's old position belongs to the old character; wait for it to move again
    const i = sim.input();
    this.performer = { u: i[0], v: i[1] };
    this.performerDirty = false;
    this.autoApplied = false;
    this.error = null;
    this.pendingSteps = 0;
    this.restartPoints();
    this.period = controlPeriod(sim.dt);
    this.generation++;
  }

  /**
   * Takes up to `n` steps in segments that end at control points. At each point a scripted
   * performer moves, then the gate chooses the input (or holds the simulation there); the gate's
   * limit holds it anywhere. Returns the steps taken and what held the rest.
   */
  private advance(n: number): { taken: number; held: Hold | null } {
    let taken = 0;
    while (taken < n && !this.error) {
      const s = this.sim.stepCount();
      if (this.stopAt !== null && s >= this.stopAt) {
        this.stopAt = null;
        this.paused = true;
        this.pendingSteps = 0;
        this.changed();
        break;
      }
      if (s % this.period === 0 && s !== this.pointDone && !this.head && !this.editingNow) {
        // the performer at this point: taken once, so a point asked again after a wait is the same point
        if (this.pointAt !== s) {
          this.pointAt = s;
          if (this.script) this.performer = scriptAt(this.script, s * this.sim.dt);
          this.pointPerformer = { ...this.performer };
          if (this.script) this.performerDirty = true;
        }
        const gate = this.gate;
        if (gate?.controls) {
          const chosen = gate.at({ step: s, stateHash: this.sim.stateHash(), snapshot: () => this.sim.snapshot(), performer: { ...this.pointPerformer } });
          if (chosen === 'wait') return { taken, held: 'control' };
          if (chosen) this.applyAuto(chosen);
          else this.applyInput();
        } else this.applyInput();
        this.pointDone = s;
      }
      const limit = this.gate?.limit() ?? Infinity;
      if (s >= limit) return { taken, held: 'predictions' };
      const k = Math.min(n - taken, this.period - (s % this.period), limit - s, this.stopAt === null ? Infinity : this.stopAt - s);
      const before = this.sim.stepCount();
      this.step(k);
      const moved = this.sim.stepCount() - before;
      taken += moved;
      if (moved < k) break;
    }
    return { taken, held: null };
  }

  // the simulation goes on afresh: control points are taken anew, and the gate starts over
  private restartPoints(): void {
    this.pointDone = -1;
    this.pointAt = -1;
    this.gate?.restart();
  }

  private applyAuto(input: Input): void {
    this.performerDirty = false;
    this.autoApplied = true;
    this.guard(() => this.record(() => this.recorder.input(input.u, input.v, true)));
  }

  // automatic control's input while it is on; the performer's when it changed or takes over again
  private applyInput(): void {
    // showing a past moment: nothing is applied until the performer re-takes from it; the mapping
    // editor holds the input at its key pose
    if (this.head || this.editingNow) return;
    if (!this.performerDirty && !this.autoApplied) return;
    this.performerDirty = false;
    this.autoApplied = false;
    const { u, v } = this.performer;
    this.guard(() => this.record(() => this.recorder.input(u, v, false)));
  }

  // times a Recorder call for the overhead figure
  private record(call: () => void): void {
    const t0 = performance.now();
    try {
      call();
    } finally {
      this.cost.recorderMs += performance.now() - t0;
      this.cost.recorderCalls++;
    }
  }

  private step(n: number): void {
    // a recording holds at most LIMITS.steps: the take stops there rather than becoming unshareable
    const room = LIMITS.steps - this.sim.stepCount();
    if (room <= 0) {
      this.error = `This take has reached the ${Math.round((LIMITS.steps * this.sim.dt) / 60)}-minute limit of a recording. Share it, scrub back to re-take, or press R for a new take.`;
      this.paused = true;
      this.changed();
      return;
    }
    this.guard(() => this.sim.step(Math.min(n, room)));
    const t0 = performance.now();
    if (this.keyframes.offer(this.sim.stepCount(), () => this.sim.snapshot())) {
      this.cost.keyframeMs += performance.now() - t0;
      this.cost.keyframes++;
    }
  }

  // a throwing simulation keeps its last good state (physics guarantees it), and a character that
  // fails to load leaves the old one installed: either way, stop and say why
  private guard(action: () => void): void {
    try {
      action();
    } catch (e) {
      this.error = messageOf(e);
      this.paused = true;
      this.changed();
    }
  }

  private guardValue<T>(f: () => T): T | null {
    let out: T | null = null;
    this.guard(() => {
      out = f();
    });
    return out;
  }

  private changed(): void {
    for (const l of this.listeners) l();
  }
}

function clampTempoDown(t: number): number {
  return Number.isFinite(t) && t > 0 ? Math.min(1, t) : 0;
}

// a script's input, clamped to the square as the pointer's is
function scriptAt(script: ScriptedPerformer, t: number): Input {
  const i = script(t);
  const c = (x: number) => (Number.isFinite(x) ? Math.min(1, Math.max(0, x)) : 0.5);
  return { u: c(i.u), v: c(i.v) };
}
