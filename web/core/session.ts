// One performance: the main simulation, the controls a performer has over it (pause, tempo,
// character, mapping, mirror, gains) and the fixed-step loop that advances it. No DOM: the browser
// feeds it timestamps and pointer inputs, tests feed it a fake clock.
import { characterExtent, parseCharacterDrawing, type CharacterDrawing, type Extent } from './character';
import type { Input } from './input';
import { FixedStepLoop } from './loop';
import { cyclePattern, normalisePrediction, stepLookahead, stepSpacing, type PredictionSettings } from './prediction-settings';
import { clampGainScale, type DisplaySettings, type Settings } from './settings';
import { clampTempo, tempoDown, tempoUp } from './tempo';

/** The part of physics.ts's Sim a session uses (a fake can stand in for it in tests). */
export interface PhysicsSim {
  readonly dt: number;
  time(): number;
  stepCount(): number;
  step(n: number): void;
  mappings(): string[];
  mapping(): string;
  setMapping(name: string): void;
  mirror(): boolean;
  setMirror(on: boolean): void;
  input(): Float64Array;
  setInput(u: number, v: number): void;
  setGainScale(scale: number): void;
  linkPoses(): Float64Array;
  targetPoses(): Float64Array;
  jointAngles(): Float64Array;
  com(): Float64Array;
  failed(): boolean;
  stateHash(): string;
  /** everything that affects the future, as bytes a rollout worker restores */
  snapshot(): Uint8Array;
  free(): void;
}

/** The physics module as a session needs it: the character list, their data, a constructor. */
export interface Physics {
  characters(): string[];
  characterSpec(name: string): string;
  create(name: string): PhysicsSim;
}

/** What `window.glimpse.state()` reports about the session (plain data, a fresh copy each call). */
export interface SessionState {
  character: string;
  characters: string[];
  mapping: string;
  mappings: string[];
  mirror: boolean;
  paused: boolean;
  /** simulated seconds per real second */
  tempo: number;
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
}

/** What one frame of the session took. */
export interface SessionTick {
  steps: number;
  realSeconds: number;
}

/** `.` advances this much simulated time: one display frame at 60 Hz. */
export const SINGLE_STEP_SECONDS = 1 / 60;

const message = (e: unknown) => (e instanceof Error ? e.message : String(e));

export class Session {
  readonly settings: Settings;
  paused = false;
  error: string | null = null;
  /** the character's drawing data */
  drawing!: CharacterDrawing;
  /** the character's box in its starting pose, for framing the camera */
  standingExtent!: Extent;
  /** bumped whenever the simulation is replaced (reset, character switch): consumers re-sync */
  generation = 0;

  private sim!: PhysicsSim;
  private loop!: FixedStepLoop;
  private pending: Input | null = null;
  private readonly physics: Physics;
  private readonly listeners = new Set<() => void>();
  private readonly drawings = new Map<string, CharacterDrawing>();

  constructor(physics: Physics, settings: Settings) {
    this.physics = physics;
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
  get tempo(): number {
    return this.settings.tempo;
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
  input(): Input {
    const i = this.sim.input();
    return { u: i[0], v: i[1] };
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
    };
  }

  /** Called after every change a panel or the storage should hear about (not on every frame). */
  onChange(listener: () => void): () => void {
    this.listeners.add(listener);
    return () => this.listeners.delete(listener);
  }

  // ---- the loop

  /** The performer's input; it reaches the simulation at the next frame (or single step). */
  setInput(u: number, v: number): void {
    this.pending = { u, v };
  }

  /** One animation frame at `nowMs`: applies the input, takes the steps the loop allows. */
  frame(nowMs: number): SessionTick {
    this.applyInput();
    const tick = this.loop.frame(nowMs, this.settings.tempo, this.paused);
    if (tick.steps > 0) this.step(tick.steps);
    return tick;
  }

  // ---- commands

  setPaused(paused: boolean): void {
    if (paused === this.paused) return;
    // resuming after an error would only throw again; the performer resets instead (listeners
    // still hear about it, so a panel checkbox that asked to resume shows paused again)
    if (!paused && this.error) return this.changed();
    this.paused = paused;
    this.changed();
  }

  togglePause(): void {
    this.setPaused(!this.paused);
  }

  /** Advances one display frame of simulated time; pauses first if running. */
  stepOnce(): void {
    if (this.error) return;
    if (!this.paused) this.setPaused(true);
    this.applyInput();
    this.step(Math.max(1, Math.round(SINGLE_STEP_SECONDS / this.sim.dt)));
    this.changed();
  }

  /**
   * Holds (u, v) for exactly `steps` fixed steps now, whether paused or not: what the main loop does
   * when the performer keeps the pointer on a sample. The oracle check compares a prediction with it.
   */
  stepHolding(u: number, v: number, steps: number): void {
    if (this.error || !(Number.isInteger(steps) && steps >= 0)) return;
    this.pending = null;
    this.guard(() => {
      this.sim.setInput(u, v);
      this.sim.step(steps);
    });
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
    if (name === undefined || !names.includes(name)) return false;
    if (name !== this.sim.mapping()) {
      this.sim.setMapping(name);
      this.settings.mappings[this.character] = name;
      this.changed();
    }
    return true;
  }

  setMirror(on: boolean): void {
    if (on === this.sim.mirror()) return;
    this.sim.setMirror(on);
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

  tempoUp(): void {
    this.setTempo(tempoUp(this.settings.tempo));
  }

  tempoDown(): void {
    this.setTempo(tempoDown(this.settings.tempo));
  }

  setGainScale(s: number): void {
    const scale = clampGainScale(s);
    if (scale === this.settings.gainScale) return;
    this.settings.gainScale = scale;
    this.guard(() => this.sim.setGainScale(scale));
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

  /** Frees the simulation; the session is unusable afterwards. */
  dispose(): void {
    this.sim.free();
    this.listeners.clear();
  }

  // ---- internals

  private install(name: string): void {
    // build the new one completely before letting go of the old, so a failure leaves a working session
    const sim = this.physics.create(name);
    let drawing = this.drawings.get(name);
    try {
      drawing ??= parseCharacterDrawing(this.physics.characterSpec(name));
      const wanted = this.settings.mappings[name];
      if (wanted && sim.mappings().includes(wanted)) sim.setMapping(wanted);
      sim.setGainScale(this.settings.gainScale);
    } catch (e) {
      sim.free();
      throw e;
    }
    this.drawings.set(name, drawing);
    const old = this.sim as PhysicsSim | undefined;
    this.sim = sim;
    old?.free();
    this.settings.character = name;
    this.drawing = drawing;
    this.standingExtent = characterExtent(drawing, sim.linkPoses());
    this.loop = new FixedStepLoop({ dt: sim.dt });
    // the pointer's old position belongs to the old character; wait for it to move again
    this.pending = null;
    this.error = null;
    this.generation++;
  }

  private applyInput(): void {
    if (!this.pending) return;
    const { u, v } = this.pending;
    this.pending = null;
    this.guard(() => this.sim.setInput(u, v));
  }

  private step(n: number): void {
    this.guard(() => this.sim.step(n));
  }

  // a throwing simulation keeps its last good state (physics guarantees it), and a character that
  // fails to load leaves the old one installed: either way, stop and say why
  private guard(action: () => void): void {
    try {
      action();
    } catch (e) {
      this.error = message(e);
      this.paused = true;
      this.changed();
    }
  }

  private changed(): void {
    for (const l of this.listeners) l();
  }
}
