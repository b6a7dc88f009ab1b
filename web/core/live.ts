// The live screen's frame, without the DOM: the session steps through its gate (automatic control
// at its control points, adaptive tempo's limit), adaptive tempo hears what held it, the frame's
// questions go to the predictions and the mode-change previews, the ghost follows the live step,
// and what there is to draw comes back as plain data (FrameData). The view draws it; the browser
// tests drive the same object through the manual clock; Node tests drive it directly.
import { AdaptiveTempo } from './adaptive-tempo';
import type { CharacterDrawing } from './character';
import type { AutoInput } from './control/autocontrol';
import type { AutoPilot } from './control/auto-pilot';
import { LiveGate } from './control/live-gate';
import { inputToPoint, type Square } from './input';
import { ManualClock, type Advanced, type AdvanceRequest } from './manual-clock';
import { alternateMode, mirroredMappings, type ModeSwitch } from './predictions/mode-previews';
import type { DisplayedSet, FrameQuestion, PredictionDriver } from './predictions/prediction-driver';
import { verdictSeconds } from './predictions/prediction-settings';
import type { Point } from './sampling';
import type { Session, SessionTick } from './session';
import type { Hold } from './step-gate';
import { GhostTrack, type GhostHost } from './takes/ghost';
import { messageOf } from './text';

export interface LiveOptions {
  session: Session;
  predictions: PredictionDriver;
  /** the mode-change previews' driver (a pool of its own); none: no previews */
  alternates?: PredictionDriver;
  autopilot: AutoPilot;
  /** the ghost's Sims (a replay of its own); none: no ghost */
  ghostSims?: GhostHost['sim'];
  /** automatic control gave up, or the ghost could not be shown: say so */
  onProblem(message: string): void;
  /** ms clock for the answer times; performance.now in the page */
  now(): number;
  /** lets the workers' answers in, between manual frames */
  yieldToEvents(): Promise<void>;
}

/** How far the state on screen has moved on since the drawn set's state. */
export interface Lag {
  steps: number;
  /** frames of 1/60 s at the tempo chosen */
  frames: number;
}

/** What one live frame leaves to draw and to report. */
export interface FrameData {
  tick: SessionTick;
  /** [x, y, angle] per link now, the desired pose, and the centre of mass */
  poses: Float64Array;
  target: Float64Array;
  com: Float64Array;
  /** the frame's question to the predictions */
  question: FrameQuestion;
  /** the ordinary set to draw (null: none yet, or predictions off) */
  shown: DisplayedSet | null;
  /** the mode-change previews: the switch one key away and its set; null while none */
  alternates: { modeSwitch: ModeSwitch; shown: DisplayedSet | null } | null;
  /** the ghost of an earlier take, at this step; null while off */
  ghost: { drawing: CharacterDrawing; poses: Float64Array } | null;
  /** automatic control's input for the dot, null while off */
  auto: AutoInput | null;
  lag: Lag | null;
}

export class LiveLoop {
  readonly gate: LiveGate;
  readonly adaptive = new AdaptiveTempo();
  /** the browser tests' clock: simulated time moves only when they say */
  readonly manual = new ManualClock();
  readonly ghost: GhostTrack;
  /** the input square on screen, CSS px (the view sets it every frame) */
  square: Square = { x: 0, y: 0, size: 1 };
  /** automatic control's input for the dot: the one applied at its last point; paused, the one it would apply */
  autoNow: AutoInput | null = null;
  private readonly o: LiveOptions;
  private mirroredFor = '';
  private mirrored: ReadonlySet<string> = new Set();

  constructor(o: LiveOptions) {
    this.o = o;
    const { session } = o;
    this.gate = new LiveGate(
      o.autopilot,
      o.predictions,
      {
        character: () => session.character,
        controlAllowed: () => !session.editing,
        question: (point) => this.questionFor(inputToPoint(point.performer, this.square), { stateHash: point.stateHash, steps: point.step, snapshot: point.snapshot }, true),
        // not for a single step while paused: that is one frame the performer asked for, exactly
        limitOn: () => session.settings.adaptiveTempo && !this.manual.on && !session.paused && session.settings.predictions.on && !session.editing,
        stepsPerFrame: () => this.stepsPerFrame(),
        displayed: () => o.predictions.displayed(),
        stopped: (m) => o.onProblem(m),
        now: () => o.now(),
      },
      () => session.stepper.controlPeriod,
    );
    session.stepper.gate = this.gate;
    const t = session.timeline;
    this.ghost = new GhostTrack({
      finished: () => t.state().takes.filter((x) => !x.live),
      recording: (id) => (id === t.takes.live ? null : t.takes.recording(id)),
      sim: (c, w) => {
        if (!o.ghostSims) throw new Error('this page shows no ghosts');
        return o.ghostSims(c, w);
      },
      dt: () => session.sim.dt,
    });
  }

  /** One live frame at `nowMs`: the steps, the questions, the ghost; `pointer` in CSS px, null when not placed. */
  frame(nowMs: number, pointer: Point | null): FrameData {
    const { session } = this.o;
    const tick = this.step(nowMs);
    const question = this.ask(this.cursor(pointer), nowMs);
    const { poses, target, com } = session.shown();
    const modeSwitch = this.modeSwitch();
    return {
      tick,
      poses,
      target,
      com,
      question,
      shown: this.o.predictions.displayed(),
      alternates: modeSwitch ? { modeSwitch, shown: this.o.alternates?.displayed() ?? null } : null,
      ghost: this.ghostPose(),
      auto: this.autoNow,
      lag: this.lag(),
    };
  }

  /** Fixed steps of one 60 Hz frame at the tempo chosen (a control period is one such frame at tempo 1). */
  stepsPerFrame(): number {
    return this.o.session.tempo * this.o.session.stepper.controlPeriod;
  }

  /** The predictions' question about a state, its samples centred at `at` (CSS px). */
  questionFor(at: Point, from: { stateHash: string; steps: number; snapshot(): Uint8Array }, on: boolean): FrameQuestion {
    const { session } = this.o;
    const p = session.settings.predictions;
    return {
      on,
      // a reset, another character, mapping or mirror makes every earlier prediction wrong
      epoch: `${session.generation}|${session.sim.mapping()}|${session.sim.mirror()}`,
      character: session.character,
      world: session.world,
      stateHash: from.stateHash,
      steps: from.steps,
      snapshot: from.snapshot,
      cursor: at,
      square: this.square,
      pattern: p.pattern,
      spacing: p.spacing,
      lookahead: p.lookahead,
      verdictSeconds: verdictSeconds(p),
      fixedSize: p.fixedSize,
      customMappings: session.customMappings,
    };
  }

  /**
   * Where the samples centre: the pointer (CSS px) once it moved since the state last jumped, else
   * the input the character holds. While automatic control runs, the performer's input exactly as
   * its control points see it, so its questions and the frame's are one question.
   */
  cursor(pointer: Point | null): Point {
    return pointer && !this.gate.controls ? pointer : inputToPoint(this.o.session.stepper.performerInput(), this.square);
  }

  /** The frame's steps at the running tempo, through the gate (none under the manual clock). */
  step(nowMs: number): SessionTick {
    const { session, predictions, autopilot } = this.o;
    // while an objective is on, it picks the pattern (three samples along its axis), and the
    // predictions run even when the performer has hidden them
    predictions.patternOverride = autopilot.pattern(session.character);
    if (this.manual.on) session.stepper.applyPending();
    const tick = this.manual.on ? { steps: 0, heldSteps: 0, held: null, realSeconds: 0 } : session.frame(nowMs);
    this.afterSteps(tick.held);
    return tick;
  }

  /**
   * After the frame's steps: the frame's questions to the predictions and the previews (from the
   * state now, centred on `cursor`). While control runs its own questions, at its points, are
   * the ones asked.
   */
  ask(cursor: Point, nowMs: number): FrameQuestion {
    const { session, predictions, alternates } = this.o;
    const p = session.settings.predictions;
    // while the editor is open the Sim stands still and the stage shows the key pose being edited
    const on = (p.on || predictions.patternOverride !== null) && !session.editing;
    const q = { ...this.questionFor(cursor, { stateHash: session.sim.stateHash(), steps: session.sim.stepCount(), snapshot: () => session.sim.snapshot() }, on), clocked: this.gate.controls && !session.paused };
    predictions.frame(q, nowMs);
    if (alternates) {
      // the same question with the switch one key away made first
      const alt = this.modeSwitch();
      alternates.patternOverride = predictions.patternOverride;
      alternates.frame({ ...q, clocked: false, on: q.on && alt !== null, epoch: `${q.epoch}|${alt?.key}`, mode: alt?.mode }, nowMs);
    }
    return q;
  }

  /** The drawn set's lag behind the state on screen, null when none is drawn. */
  lag(): Lag | null {
    const shown = this.o.predictions.displayed();
    if (!shown) return null;
    const steps = this.o.session.sim.stepCount() - shown.source.steps;
    return { steps, frames: steps / Math.max(1e-9, this.stepsPerFrame()) };
  }

  /** Forget what was computed for the live state (the player takes the stage). */
  invalidate(): void {
    this.o.predictions.invalidate();
    this.o.alternates?.invalidate();
    this.autoNow = null;
  }

  /**
   * Under the manual clock: frames of 1/60 s at the tempo chosen until the request is met; a frame
   * held by automatic control waits for its predictions. `present` draws each frame.
   */
  advance(req: AdvanceRequest, present: (held: Hold | null) => void, blocked: () => string | null): Promise<Advanced> {
    const { session } = this.o;
    return this.manual.advance(
      {
        stepBy: (n) => {
          this.o.predictions.patternOverride = this.o.autopilot.pattern(session.character);
          return session.stepBy(n);
        },
        tempo: () => session.tempo,
        dt: () => session.sim.dt,
        // frames may still be presented while the mapping editor is open; steps are not taken
        blocked: () => (session.error ? `simulation error: ${session.error}` : session.paused ? 'paused' : session.editing && req.frames === undefined ? 'the mapping editor is open: nothing is simulated while posing' : blocked()),
        present: (held) => {
          this.afterSteps(held);
          present(held);
        },
        yield: () => this.o.yieldToEvents(),
      },
      req,
    );
  }

  /** The manual clock on or off; the live loop does not count the time it stood still. */
  setClock(mode: 'manual' | 'real'): void {
    this.manual.on = mode === 'manual';
    this.manual.reset();
    this.o.session.stepper.resyncClock();
  }

  // the switch one key away now (mode-change previews), null while none is to be shown
  private modeSwitch(): ModeSwitch | null {
    const { session } = this.o;
    const p = session.settings.predictions;
    if (!this.o.alternates || !p.on || !p.modePreviews || session.editing) return null;
    return alternateMode(session.sim.mappings(), session.sim.mapping(), session.sim.mirror(), this.mirroredNow());
  }

  // the mappings that mirror (Tab previews), built in and custom, for the mappings the Sim holds now
  private mirroredNow(): ReadonlySet<string> {
    const { session } = this.o;
    const customs = session.customMappings;
    const key = `${session.character}|${customs.join('\u0000')}`;
    if (key !== this.mirroredFor) {
      this.mirroredFor = key;
      const all = new Set(session.catalog.get(session.character).mirrored);
      for (const name of mirroredMappings(JSON.stringify({ mappings: customs.map((j) => JSON.parse(j) as unknown) }))) all.add(name);
      this.mirrored = all;
    }
    return this.mirrored;
  }

  private ghostPose(): FrameData['ghost'] {
    const { session } = this.o;
    if (session.editing) return null;
    try {
      const pose = this.ghost.at(session.sim.stepCount());
      return pose ? { drawing: session.catalog.get(this.ghost.shown()!.ghost.character).drawing, poses: pose.poses } : null;
    } catch (e) {
      this.o.onProblem(`The ghost of that take could not be shown: ${messageOf(e)}`);
      return null;
    }
  }

  // what held the frame goes to the gate and to adaptive tempo; the dot follows the control
  private afterSteps(held: Hold | null): void {
    const { session, autopilot, predictions } = this.o;
    this.gate.frame(held);
    this.adaptive.setEnabled(session.settings.adaptiveTempo && !this.manual.on);
    const load = this.gate.load(session.sim.stepCount(), session.runningTempo, session.stepper.controlPeriod, session.sim.dt);
    const running = !session.paused && session.error === null;
    session.stepper.runAt(this.adaptive.frame({ chosen: session.tempo, running, held, load: load?.load ?? null, loadOf: load?.of, epoch: session.generation }));
    const objective = autopilot.objective(session.character);
    this.autoNow = session.editing || !objective ? null : session.paused ? autopilot.solve(session.character, predictions.displayed(), session.stepper.performerInput()) : this.gate.chosen;
  }
}
