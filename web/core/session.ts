// The main simulation and the controls a performer has over it: input, pause, tempo, character,
// mapping, mirror, gains, and the fixed-step loop that advances it. No DOM: the browser feeds it
// timestamps and pointer inputs, tests feed it a fake clock.
//
// What the Sim receives goes through the live take's timeline (takes/live-take.ts), which records
// it as it applies it; scrubbing back, re-takes and the other takes are the timeline's too. The
// performer's remembered choices are kept in the Preferences.
//
// Custom mappings (the mapping editor's) are given to every main Sim by SessionOptions, and every
// take starts by switching through them so its recording carries them all (startRecording). While
// the editor is open it drives the Sim directly: the take so far is kept, nothing more is recorded,
// and closing the editor reinstalls the Sim.
//
// The loop steps in segments that end at control points (step-gate.ts). Automatic control and a
// scripted performer act only there, and a gate may hold the simulation at one until the
// predictions it needs are back: what happens at a step never depends on the machine's speed.
import { characterExtent, type CharacterDrawing, type Extent } from './character';
import { CharacterCatalog } from './characters';
import type { Input } from './input';
import { FixedStepLoop } from './loop';
import type { Physics, PhysicsSim } from './physics-port';
import { clampGainScale, type Preferences, type Settings } from './preferences';
import { LIMITS, type SimLike } from './recording';
import { controlPeriod, type Hold, type StepGate } from './step-gate';
import { LiveTake, type RecordingState } from './takes/live-take';
import type { FinishedTake } from './takes/takes';
import { clampTempo, tempoDown, tempoUp } from './tempo';
import { messageOf } from './text';

/** What a session uses of its Sim: the replay's part (a take is replayed into it), and what it shows. */
export type SessionSim = SimLike & Pick<PhysicsSim, 'dt' | 'time' | 'linkPoses' | 'targetPoses' | 'jointAngles' | 'com' | 'failed' | 'free'>;

export interface SessionOptions {
  /**
   * Gives a freshly made main Sim the performer's custom mappings (after its built-in ones) and
   * returns them, name → mapping JSON, in the order the Sim now holds them. Replays (sharing,
   * taking up an earlier take) use a plain Sim instead: a recording carries its own.
   */
  customMappings?: (sim: SessionSim) => ReadonlyMap<string, string>;
  /** finished takes kept from before a reload (takes/take-archive.ts), oldest first */
  takes?: readonly FinishedTake[];
  /** the characters' data, parsed once; one over `physics` by default */
  catalog?: CharacterCatalog;
  /** ms clock for the recording's cost figure; performance.now by default */
  now?: () => number;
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

export class Session {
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
  /** the live take: recording, scrubbing back, re-takes, the other takes */
  readonly timeline: LiveTake;
  readonly preferences: Preferences;
  readonly catalog: CharacterCatalog;

  private sim!: SessionSim;
  private loop!: FixedStepLoop;
  /** the performer's input (the pointer), and whether it changed since it was last applied */
  private performer: Input = { u: 0.5, v: 0.5 };
  private performerDirty = false;
  /** the Sim holds an automatic input (so the performer's applies again when control lets go) */
  private autoApplied = false;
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

  constructor(physics: Physics<SessionSim>, preferences: Preferences, options: SessionOptions = {}) {
    this.physics = physics;
    this.options = options;
    this.preferences = preferences;
    this.catalog = options.catalog ?? new CharacterCatalog((n) => physics.characterSpec(n));
    this.timeline = new LiveTake({ physics, takes: options.takes, now: options.now, onChange: () => this.changed() });
    const s = preferences.settings;
    const names = physics.characters();
    if (!names.includes(s.character)) preferences.rememberCharacter(names.includes('luxo') ? 'luxo' : names[0]!);
    preferences.rememberTempo(clampTempo(s.tempo));
    preferences.rememberGainScale(clampGainScale(s.gainScale));
    this.install(s.character);
  }

  // ---- reading

  /** The performer's preferences as they stand (change them through `preferences`). */
  get settings(): Readonly<Settings> {
    return this.preferences.settings;
  }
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
    return { u: i[0]!, v: i[1]! };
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
      root: { x: p[0]!, y: p[1]!, angle: p[2]! },
      com: { x: c[0]!, y: c[1]! },
      lowest: characterExtent(this.drawing, p).minY,
      gainScale: this.settings.gainScale,
      failed: this.sim.failed(),
      error: this.error,
      editing: this.editingNow,
      recording: this.timeline.state(),
    };
  }

  /** Called after every change a panel should hear about (not on every frame). */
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
   * Runs at `t` instead of the chosen tempo (never faster); null runs at the chosen one. Not a
   * setting: adaptive tempo calls it, frame by frame.
   */
  runAt(t: number | null): void {
    this.running = t === null || !(Number.isFinite(t) && t > 0) ? 0 : Math.min(1, t);
  }

  /**
   * A performer as a function of simulated time, applied at every control point instead of the
   * pointer (the browser tests' performer); null gives the pointer back.
   */
  perform(script: ScriptedPerformer | null): void {
    this.script = script;
    this.pointAt = -1;
  }

  /** Pauses when the simulation reaches `step` (null: never), exactly there whatever the frames. */
  pauseAtStep(step: number | null): void {
    this.stopAt = step;
  }

  /** One animation frame at `nowMs`: applies the input, takes the steps the loop allows. */
  frame(nowMs: number): SessionTick {
    this.timeline.frame();
    this.applyPending();
    const loop = this.loop.frame(nowMs, this.runningTempo, this.paused);
    const owed = this.paused ? this.pendingSteps : loop.steps;
    const { taken, held } = owed > 0 ? this.advance(owed) : { taken: 0, held: null };
    // what a held frame owed is dropped: the performance slows down rather than catch up later
    // in a burst the performer never saw
    if (this.paused) this.pendingSteps = held === null ? 0 : this.pendingSteps - taken;
    return { steps: taken, heldSteps: owed - taken, held, realSeconds: loop.realSeconds };
  }

  /**
   * Applies the performer's input now, as a frame does before its steps (the frames of a manual
   * clock: a pointer move reaches the simulation before a test advances it). With a gate that
   * controls, or a scripted performer, inputs are applied at control points only.
   */
  applyPending(): void {
    if (!this.gate?.controls && !this.script) this.applyInput();
  }

  /**
   * Takes up to `n` steps now, through the gate, whatever the loop's clock says (a manual clock
   * drives the simulation with it); nothing while paused or showing a past moment.
   */
  stepBy(n: number): { taken: number; held: Hold | null } {
    if (this.paused || this.timeline.scrubbing || this.error || !(Number.isInteger(n) && n > 0)) return { taken: 0, held: null };
    this.applyPending();
    return this.advance(n);
  }

  /** The loop forgets its last timestamp: the next frame steps nothing for the time in between. */
  resyncClock(): void {
    this.loop.reset();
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
    this.applyPending();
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
      this.timeline.input(u, v, false);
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
    this.setCharacter(names[(names.indexOf(this.character) + 1) % names.length]!);
  }

  /** By name, or by 0-based index into `mappings` (keys 1–9). Unknown ones are ignored. */
  selectMapping(which: string | number): boolean {
    const names = this.sim.mappings();
    const name = typeof which === 'number' ? names[which] : which;
    if (name === undefined || !names.includes(name) || this.editingNow) return false;
    if (name !== this.sim.mapping()) {
      this.retake();
      this.guard(() => this.timeline.mapping(name));
      this.preferences.rememberMapping(this.character, name);
      this.changed();
    }
    return true;
  }

  setMirror(on: boolean): void {
    if (on === this.sim.mirror() || this.editingNow) return;
    this.retake();
    this.guard(() => this.timeline.mirror(on));
    this.changed();
  }

  toggleMirror(): void {
    this.setMirror(!this.sim.mirror());
  }

  setTempo(t: number): void {
    const tempo = clampTempo(t);
    if (tempo === this.settings.tempo) return;
    this.preferences.rememberTempo(tempo);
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
    this.preferences.rememberGainScale(scale);
    if (this.editingNow) this.guard(() => this.sim.setGainScale(scale));
    else this.guard(() => this.timeline.gainScale(scale));
    this.changed();
  }

  // ---- the timeline's moments: each changes what the Sim shows

  /**
   * Shows the live take at `step` (0 … head), paused. Nothing recorded changes until the performer
   * re-takes from here (resumes, steps, switches); scrubbing back to the head leaves the take as
   * it was. Scrubbing back is also the way out of a blow-up or a full take: every moment shown is a
   * good state, and a re-take from it continues from there.
   */
  scrubTo(step: number): void {
    if (this.editingNow) return;
    this.paused = true;
    this.error = null;
    this.guard(() => this.timeline.show(step));
    this.generation++;
    this.changed();
  }

  /** Back to the head of the take, as it was before scrubbing. */
  endScrub(): void {
    if (!this.timeline.scrubbing) return;
    this.guard(() => this.timeline.back());
    this.generation++;
    this.changed();
  }

  /**
   * Takes up take `id` again: the live take is kept as it is now, the chosen one is replayed into a
   * fresh Sim and continues live from its end, paused.
   */
  switchTake(id: number): void {
    const t = this.timeline.takes;
    if (this.editingNow || id === t.live || t.recording(id) === null) return;
    this.endScrub();
    this.guard(() => {
      const { sim, customs } = this.timeline.resume(id, this.physics);
      this.customs = customs;
      this.adopt(sim);
      this.preferences.rememberGainScale(sim.gainScale());
      this.preferences.rememberMapping(sim.character, sim.mapping());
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
    this.timeline.standIn(this.character);
    this.editingNow = true;
    this.autoApplied = false;
    this.changed();
  }

  /** The editor closed: a fresh Sim (built-in and saved mappings, no preview) and a new take. */
  endEditing(): void {
    if (!this.editingNow) return;
    this.editingNow = false;
    this.guard(() => this.install(this.character));
    this.changed();
  }

  /** Frees the simulation; the session is unusable afterwards. */
  dispose(): void {
    this.sim.free();
    this.listeners.clear();
  }

  // ---- internals

  // the performer acts on a past moment: the timeline re-takes from there
  private retake(): void {
    if (!this.timeline.scrubbing) return;
    this.restartPoints();
    // the Sim then holds whatever input the take had at that moment
    if (this.timeline.retake()) this.autoApplied = false;
  }

  private install(name: string): void {
    // build the new one completely before letting go of the old, so a failure leaves a working session
    const sim = this.physics.create(name);
    let customs: ReadonlyMap<string, string>;
    try {
      customs = this.options.customMappings?.(sim) ?? new Map<string, string>();
      const wanted = this.settings.mappings[name];
      if (wanted && sim.mappings().includes(wanted)) sim.setMapping(wanted);
      sim.setGainScale(this.settings.gainScale);
      // the take starts here: the Sim's settings now are its start. It lists every custom mapping
      // the Sim holds, used or not, because the Sim's identity (and so every hash) covers them
      this.timeline.begin(sim, customs, this.editingNow);
    } catch (e) {
      sim.free();
      throw e;
    }
    this.customs = customs;
    this.adopt(sim);
  }

  /** Makes `sim` the main simulation (the timeline already records it). */
  private adopt(sim: SessionSim): void {
    const old = this.sim as SessionSim | undefined;
    this.sim = sim;
    old?.free();
    const name = sim.character;
    this.preferences.rememberCharacter(name);
    this.drawing = this.catalog.get(name).drawing;
    this.standingExtent = characterExtent(this.drawing, sim.linkPoses());
    this.loop = new FixedStepLoop({ dt: sim.dt });
    // the pointer's old position belongs to the old character; wait for it to move again
    const i = sim.input();
    this.performer = { u: i[0]!, v: i[1]! };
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
      if (s % this.period === 0 && s !== this.pointDone && !this.timeline.scrubbing && !this.editingNow) {
        const chosen = this.controlPoint(s);
        if (chosen === 'wait') return { taken, held: 'control' };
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

  // control point `s`: the performer at it (taken once, so a point asked again after a wait is the
  // same point), then the gate's choice, applied; 'wait' when the gate holds the simulation here
  private controlPoint(s: number): 'wait' | 'done' {
    if (this.pointAt !== s) {
      this.pointAt = s;
      if (this.script) {
        this.performer = scriptAt(this.script, s * this.sim.dt);
        this.performerDirty = true;
      }
      this.pointPerformer = { ...this.performer };
    }
    const gate = this.gate;
    if (gate?.controls) {
      const chosen = gate.at({ step: s, stateHash: this.sim.stateHash(), snapshot: () => this.sim.snapshot(), performer: { ...this.pointPerformer } });
      if (chosen === 'wait') return 'wait';
      if (chosen) this.applyAuto(chosen);
      else this.applyInput();
    } else this.applyInput();
    this.pointDone = s;
    return 'done';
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
    this.guard(() => this.timeline.input(input.u, input.v, true));
  }

  // the performer's input, when it changed or takes over again from automatic control
  private applyInput(): void {
    // showing a past moment: nothing is applied until the performer re-takes from it; the mapping
    // editor holds the input at its key pose
    if (this.timeline.scrubbing || this.editingNow) return;
    if (!this.performerDirty && !this.autoApplied) return;
    this.performerDirty = false;
    this.autoApplied = false;
    const { u, v } = this.performer;
    this.guard(() => this.timeline.input(u, v, false));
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
    this.timeline.stepped();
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

  private changed(): void {
    for (const l of this.listeners) l();
  }
}

// a script's input, clamped to the square as the pointer's is
function scriptAt(script: ScriptedPerformer, t: number): Input {
  const i = script(t);
  const c = (x: number) => (Number.isFinite(x) ? Math.min(1, Math.max(0, x)) : 0.5);
  return { u: c(i.u), v: c(i.v) };
}
