// The live screen's simulation side, one call per frame and no DOM: the session steps through
// its gate (automatic control at its control points, adaptive tempo's limit), adaptive tempo hears
// what held it, and the frame's prediction question goes out. The view draws what this leaves; the
// browser tests drive the same object through the manual clock; Node tests drive it directly.
import { AdaptiveTempo } from './adaptive-tempo';
import type { AutoInput } from './control/autocontrol';
import type { AutoPilot } from './control/auto-pilot';
import { inputToPoint, type Square } from './input';
import { LiveGate } from './control/live-gate';
import { ManualClock, type Advanced, type AdvanceRequest } from './manual-clock';
import type { FrameQuestion, PredictionDriver } from './predictions/prediction-driver';
import type { Point } from './sampling';
import type { Session, SessionTick } from './session';
import type { Hold } from './step-gate';

export interface LiveOptions {
  session: Session;
  predictions: PredictionDriver;
  autopilot: AutoPilot;
  /** automatic control gave up (its predictions kept failing): say so */
  onControlStopped(message: string): void;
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

export class LiveLoop {
  readonly gate: LiveGate;
  readonly adaptive = new AdaptiveTempo();
  /** the browser tests' clock: simulated time moves only when they say */
  readonly manual = new ManualClock();
  /** the input square on screen, CSS px (the view sets it every frame) */
  square: Square = { x: 0, y: 0, size: 1 };
  /** automatic control's input for the dot: the one applied at its last point; paused, the one it would apply */
  autoNow: AutoInput | null = null;
  private readonly o: LiveOptions;

  constructor(o: LiveOptions) {
    this.o = o;
    const { session } = o;
    this.gate = new LiveGate(o.autopilot, o.predictions, {
      character: () => session.character,
      controlAllowed: () => !session.editing,
      question: (point) => this.questionFor(inputToPoint(point.performer, this.square), { stateHash: point.stateHash, steps: point.step, snapshot: point.snapshot }, true),
      // not for a single step while paused: that is one frame the performer asked for, exactly
      limitOn: () => session.settings.adaptiveTempo && !this.manual.on && !session.paused && session.settings.predictions.on && !session.editing,
      stepsPerFrame: () => this.stepsPerFrame(),
      displayed: () => o.predictions.displayed(),
      stopped: (m) => o.onControlStopped(m),
      now: () => o.now(),
    }, () => session.controlPeriod);
    session.setGate(this.gate);
  }

  /** Fixed steps of one 60 Hz frame at the tempo chosen (a control period is one such frame at tempo 1). */
  stepsPerFrame(): number {
    return this.o.session.tempo * this.o.session.controlPeriod;
  }

  /** The predictions' question about a state, its samples centred at `at` (CSS px). */
  questionFor(at: Point, from: { stateHash: string; steps: number; snapshot(): Uint8Array }, on: boolean): FrameQuestion {
    const { session } = this.o;
    const p = session.settings.predictions;
    return {
      on,
      // a reset, another character, mapping or mirror makes every earlier prediction wrong
      epoch: `${session.generation}|${session.mapping}|${session.mirror}`,
      character: session.character,
      stateHash: from.stateHash,
      steps: from.steps,
      snapshot: from.snapshot,
      cursor: at,
      square: this.square,
      pattern: p.pattern,
      spacing: p.spacing,
      lookahead: p.lookahead,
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
    return pointer && !this.gate.controls ? pointer : inputToPoint(this.o.session.performerInput(), this.square);
  }

  /** The frame's steps at the running tempo, through the gate (none under the manual clock). */
  step(nowMs: number): SessionTick {
    const { session, predictions, autopilot } = this.o;
    // while an objective is on, it picks the pattern (three samples along its axis), and the
    // predictions run even when the performer has hidden them
    predictions.patternOverride = autopilot.pattern(session.character);
    if (this.manual.on) session.applyPending();
    const tick = this.manual.on ? { steps: 0, heldSteps: 0, held: null, realSeconds: 0 } : session.frame(nowMs);
    this.afterSteps(tick.held);
    return tick;
  }

  /**
   * After the frame's steps: the frame's question to the predictions (from the state now, centred
   * on `cursor`). While control runs its own questions, at its points, are the ones asked.
   */
  ask(cursor: Point, nowMs: number): FrameQuestion {
    const { session, predictions } = this.o;
    const p = session.settings.predictions;
    // while the editor is open the live Sim holds its preview mapping, which no worker has
    const on = (p.on || predictions.patternOverride !== null) && !session.editing;
    const q = { ...this.questionFor(cursor, { stateHash: session.hash(), steps: session.stepCount(), snapshot: () => session.snapshot() }, on), clocked: this.gate.controls && !session.paused };
    predictions.frame(q, nowMs);
    return q;
  }

  /** The drawn set's lag behind the state on screen, null when none is drawn. */
  lag(): Lag | null {
    const shown = this.o.predictions.displayed();
    if (!shown) return null;
    const steps = this.o.session.stepCount() - shown.source.steps;
    return { steps, frames: steps / Math.max(1e-9, this.stepsPerFrame()) };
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
        dt: () => session.dt,
        blocked: () => (session.error ? `simulation error: ${session.error}` : session.paused ? 'paused' : blocked()),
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
    this.o.session.resyncClock();
  }

  // what held the frame goes to the gate and to adaptive tempo; the dot follows the control
  private afterSteps(held: Hold | null): void {
    const { session, autopilot, predictions } = this.o;
    this.gate.frame(held);
    this.adaptive.setEnabled(session.settings.adaptiveTempo && !this.manual.on);
    const load = this.gate.load(session.stepCount(), session.runningTempo, session.controlPeriod, session.dt);
    const running = !session.paused && session.error === null;
    session.runAt(this.adaptive.frame({ chosen: session.tempo, running, held, load: load?.load ?? null, loadOf: load?.of, epoch: session.generation }));
    const objective = autopilot.objective(session.character);
    this.autoNow = session.editing || !objective ? null : session.paused ? autopilot.solve(session.character, predictions.displayed(), session.performerInput()) : this.gate.chosen;
  }
}
