// The main simulation and the controls a performer has over it: pause, character and world, mapping,
// mirror, gains. No DOM: the browser feeds it timestamps and pointer inputs, tests a fake clock. What
// the Sim receives goes through the live take's timeline (takes/live-take.ts), which records it as it
// applies it; the steps, in segments ending at control points where automatic control and a scripted
// performer act, are the Stepper's (stepper.ts); the remembered choices are Preferences'. Custom
// mappings (the mapping editor's) are given to every main Sim by SessionOptions; while the editor is
// open the Sim stands still and nothing is recorded, and closing leaves the performance where it was.
import { characterExtent, type CharacterDrawing, type Extent } from './character';
import { sessionState, type SessionState, type ShownPose, type SimReads } from './session-state';
import { EditorHold } from './editor-hold';
import { CharacterCatalog } from './characters';
import type { Input } from './input';
import type { Physics } from './physics-port';
import { clampGainScale, type Preferences, type Settings } from './preferences';
import type { Hold } from './step-gate';
import { Stepper, type ScriptedPerformer, type SessionSim, type SessionTick } from './stepper';
import { LiveTake } from './takes/live-take';
import type { FinishedTake } from './takes/takes';
import { messageOf } from './text';

export type { ScriptedPerformer, SessionSim, SessionState, SessionTick, ShownPose, SimReads };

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

  private main!: SessionSim;
  /** the steps and the inputs at control points: its gate, a scripted performer, a step to pause at */
  readonly stepper: Stepper;
  /** the main Sim's custom mappings, name → JSON, in its order */
  private customs: ReadonlyMap<string, string> = new Map();
  /** the mapping editor's hold on the stage while it is open */
  private readonly editor = new EditorHold();
  private readonly listeners = new Set<() => void>();

  constructor(private readonly physics: Physics<SessionSim>, preferences: Preferences, private readonly options: SessionOptions = {}) {
    this.preferences = preferences;
    this.catalog = options.catalog ?? new CharacterCatalog((n) => physics.characterSpec(n));
    this.timeline = new LiveTake({ physics, takes: options.takes, now: options.now, onChange: () => this.changed() });
    this.stepper = new Stepper({
      sim: () => this.main,
      timeline: this.timeline,
      editing: () => this.editor.open,
      paused: () => this.paused,
      error: () => this.error,
      guard: (action) => this.guard(action),
      stopped: (error) => ((this.error = error ?? this.error), (this.paused = true), this.changed()),
    });
    preferences.fitTo(physics.characters(), physics.worlds?.() ?? ['flat']);
    this.install(preferences.settings.character, preferences.settings.world);
  }

  // ---- reading

  /**
   * The main simulation, to read (its step, time, hash, mapping, mirror, poses …). Everything that
   * changes it goes through the session, so that it is recorded.
   */
  get sim(): SimReads {
    return this.main;
  }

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
  /** The world the character is in (physics-wasm/worlds): flat unless a challenge chose another; setCharacter keeps it unless given one. */
  get world(): string {
    return this.main.world ?? 'flat';
  }
  /** The tempo the performer chose. */
  get tempo(): number {
    return this.settings.tempo;
  }
  /** The tempo the simulation runs at: the chosen one unless adaptive tempo asked for less (stepper.runAt). */
  get runningTempo(): number {
    return this.stepper.runningTempo(this.settings.tempo);
  }
  /** The main simulation itself, for the mapping editor (it reads where the character stands). */
  get liveSim(): SessionSim {
    return this.main;
  }
  /** The main Sim's custom mappings as JSON, in its order: what a worker adds to restore its snapshots. */
  get customMappings(): string[] {
    return [...this.customs.values()];
  }
  /** The mapping editor is open: the Sim stands still and nothing the performer does is recorded until it closes. */
  get editing(): boolean {
    return this.editor.open;
  }
  /** The input the Sim holds (automatic control's when it is on). */
  input(): Input {
    const i = this.main.input();
    return { u: i[0]!, v: i[1]! };
  }
  /** Current link poses and the desired pose, [x, y, angle] per link (fresh arrays). */
  poses(): ShownPose {
    return { poses: this.main.linkPoses(), target: this.main.targetPoses(), com: this.main.com() };
  }

  /** What the stage shows (fresh arrays): the Sim's poses, or while the mapping editor is open the pose it holds up. */
  shown(): ShownPose {
    return this.editor.shown() ?? this.poses();
  }

  /** Plain data for window.glimpse.state(), a fresh copy each call. */
  state(): SessionState {
    return sessionState(this, this.main);
  }

  /** Called after every change a panel should hear about (not on every frame). */
  onChange(listener: () => void): () => void {
    this.listeners.add(listener);
    return () => this.listeners.delete(listener);
  }

  // ---- the loop

  /** The performer's input; it reaches the simulation at the next frame (or single step). */
  setInput(u: number, v: number): void {
    this.stepper.setInput(u, v);
  }

  /** One animation frame at `nowMs`: applies the input, takes the steps the loop allows. */
  frame(nowMs: number): SessionTick {
    this.timeline.frame();
    return this.stepper.frame(nowMs, this.runningTempo);
  }

  /** Up to `n` steps now through the gate, whatever the loop's clock says (a manual clock's); none while paused or editing. */
  stepBy(n: number): { taken: number; held: Hold | null } {
    if (this.paused || this.editor.open || this.timeline.scrubbing || this.error || !(Number.isInteger(n) && n > 0)) return { taken: 0, held: null };
    return this.stepper.stepBy(n);
  }

  // ---- commands (while the mapping editor is open, none that would change the performance applies)

  setPaused(paused: boolean): void {
    if (paused === this.paused) return;
    // listeners hear of a refusal too, so a panel checkbox shows the state as it stays: nothing
    // changes while editing, and resuming after an error would only throw again (reset instead)
    if (this.editor.open || (!paused && this.error)) return this.changed();
    // resuming from a past moment re-takes from there
    if (!paused) this.retake();
    this.paused = paused;
    this.stepper.clearPending();
    if (!paused) this.stepper.restart();
    this.changed();
  }

  togglePause = (): void => this.setPaused(!this.paused);

  /** `.`: one display frame of simulated time, paused first; what the gate holds back the next frames take. */
  stepOnce(): void {
    if (this.error || this.editor.open) return;
    if (!this.paused) this.setPaused(true);
    this.retake();
    this.stepper.stepOnce(Math.max(1, Math.round(SINGLE_STEP_SECONDS / this.main.dt)));
    this.changed();
  }

  /**
   * Holds (u, v) for exactly `steps` steps now, paused or not (the oracle check: a performer keeping
   * the pointer on a sample), recorded like any other input so the take stays replayable.
   */
  stepHolding(u: number, v: number, steps: number): void {
    if (this.error || this.editor.open || !(Number.isInteger(steps) && steps >= 0)) return;
    this.retake();
    this.stepper.hold(u, v, steps);
    this.changed();
  }

  /** Back to the character's starting state; keeps mapping, tempo and gains, clears mirror and errors. */
  reset(): void {
    if (this.editor.open) return;
    const hadError = this.error !== null;
    this.guard(() => {
      this.install(this.character, this.world);
      if (hadError) this.paused = false;
    });
    this.changed();
  }

  setCharacter(name: string, world = this.world): void {
    if ((name === this.character && world === this.world) || !this.characters.includes(name)) return;
    if (this.editor.open) return this.changed();
    this.guard(() => this.install(name, world));
    this.changed();
  }

  nextCharacter = (): void => this.setCharacter(this.characters[(this.characters.indexOf(this.character) + 1) % this.characters.length]!);

  /** More → World: the character on `world`, kept for next time once it is there (a challenge's world is not). */
  chooseWorld(world: string): void {
    this.setCharacter(this.character, world);
    if (this.world === world) this.preferences.rememberWorld(world);
  }

  /** By name, or by 0-based index into `mappings` (keys 1–9). Unknown ones are ignored. */
  selectMapping(which: string | number): boolean {
    const names = this.main.mappings();
    const name = typeof which === 'number' ? names[which] : which;
    if (name === undefined || !names.includes(name) || this.editor.open) return false;
    if (name !== this.main.mapping()) {
      this.retake();
      this.guard(() => this.timeline.mapping(name));
      this.preferences.rememberMapping(this.character, name);
      this.changed();
    }
    return true;
  }

  setMirror(on: boolean): void {
    if (on === this.main.mirror() || this.editor.open) return;
    this.retake();
    this.guard(() => this.timeline.mirror(on));
    this.changed();
  }

  toggleMirror = (): void => this.setMirror(!this.main.mirror());

  setGainScale(s: number): void {
    const scale = clampGainScale(s);
    if (scale === this.settings.gainScale) return;
    if (this.editor.open) return this.changed();
    this.retake();
    this.preferences.rememberGainScale(scale);
    this.guard(() => this.timeline.gainScale(scale));
    this.changed();
  }

  // ---- the timeline's moments: each changes what the Sim shows

  /**
   * Shows the live take at `step` (0 … head), paused; nothing recorded changes until the performer
   * re-takes from here. Also the way out of a blow-up or a full take: every moment shown is good.
   */
  scrubTo(step: number): void {
    if (this.editor.open) return;
    this.paused = true;
    this.error = null;
    this.guard(() => this.timeline.show(step));
    this.generation++;
    this.changed();
  }

  /** Back to the head of the take, as it was before scrubbing. */
  endScrub(): void {
    if (!this.timeline.scrubbing || this.editor.open) return;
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
    if (this.editor.open || id === t.live || t.recording(id) === null) return;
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
   * The mapping editor opens: until endEditing the Sim takes no step and the live take stays as it
   * is (paused or not, scrubbed back or not); inputs, resets, pause, mapping, mirror, character and
   * gain changes, scrubbing and other takes are not applied. The stage shows `pose` (the key pose
   * being edited) instead of the Sim while it gives one.
   */
  beginEditing(pose?: () => ShownPose | null): void {
    if (this.editor.begin(pose)) this.changed();
  }

  /**
   * The editor closed. The performance goes on exactly where it was: the same Sim, the same take.
   * After a save or a delete (`mappingsChanged`) the Sim no longer holds exactly the stored
   * mappings, so it is reinstalled with them: a new take, the one before kept as any take is.
   */
  endEditing(mappingsChanged = false): void {
    if (!this.editor.end()) return;
    if (mappingsChanged) this.guard(() => this.install(this.character, this.world));
    this.changed();
  }

  /** Frees the simulation; the session is unusable afterwards. */
  dispose(): void {
    this.main.free();
    this.listeners.clear();
  }

  // ---- internals

  // the performer acts on a past moment: the timeline re-takes from there
  private retake(): void {
    if (!this.timeline.scrubbing) return;
    this.stepper.restart();
    // the Sim then holds whatever input the take had at that moment
    if (this.timeline.retake()) this.stepper.forgetApplied();
  }

  private install(name: string, world: string): void {
    // build the new one completely before letting go of the old, so a failure leaves a working session
    const sim = this.physics.create(name, world);
    let customs: ReadonlyMap<string, string>;
    try {
      customs = this.options.customMappings?.(sim) ?? new Map<string, string>();
      const wanted = this.settings.mappings[name];
      if (wanted && sim.mappings().includes(wanted)) sim.setMapping(wanted);
      sim.setGainScale(this.settings.gainScale);
      // the take starts here: the Sim's settings now are its start. It lists every custom mapping
      // the Sim holds, used or not, because the Sim's identity (and so every hash) covers them
      this.timeline.begin(sim, customs);
    } catch (e) {
      sim.free();
      throw e;
    }
    this.customs = customs;
    this.adopt(sim);
  }

  /** Makes `sim` the main simulation (the timeline already records it). */
  private adopt(sim: SessionSim): void {
    const old = this.main as SessionSim | undefined;
    this.main = sim;
    old?.free();
    const name = sim.character;
    this.preferences.rememberCharacter(name);
    this.drawing = this.catalog.get(name).drawing;
    this.standingExtent = characterExtent(this.drawing, sim.linkPoses());
    // the pointer's old position belongs to the old character; wait for it to move again
    this.stepper.adopt(sim);
    this.error = null;
    this.generation++;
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
