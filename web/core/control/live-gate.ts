// The live screen's step gate (step-gate.ts): automatic control at its control points, and the
// limit adaptive tempo puts on how far the drawn predictions may lag. No DOM.
//
// Automatic control (paper §4) acts on predictions of a state exactly one control period (3 steps,
// 1/60 s) before the step it acts on. At each control point it applies the input interpolated from
// the predictions of the previous point's state, and asks the predictions of this one; if the
// previous answer is not back yet, the simulation waits for it there. The first point after a
// start, a pause or a jump has no previous one: it waits for its own. So the input at every step
// is a function of the performance alone, whatever the machine: a slow one runs slower (adaptive
// tempo makes that smooth), never otherwise. The period gives the workers a whole period of the
// simulation to answer in, more wall time the lower the tempo. An answer a worker failed (a crash,
// a timeout) is asked again; three in a row switch the control off, in words.
import type { AutoInput } from './autocontrol';
import type { AutoPilot } from './auto-pilot';
import type { Behind } from '../adaptive-tempo';
import type { Input } from '../input';
import type { AnswerRecord, DisplayedSet, FrameQuestion, PredictionDriver } from '../predictions/prediction-driver';
import type { ControlPoint, Hold, StepGate } from '../step-gate';

/** Answers a worker failed, in a row, before automatic control gives up. */
export const CONTROL_RETRIES = 3;

/** Frames the limit may hold the simulation in a row before it lets go (the workers are gone). */
export const LIMIT_GIVE_UP_FRAMES = 120;

/** The drawn predictions may lag the state on screen by this many frames at the chosen tempo. */
export const LAG_FRAMES = 2;

export interface LiveGateHost {
  character(): string;
  /** automatic control may act (not while the mapping editor holds the Sim) */
  controlAllowed(): boolean;
  /** the question at a control point, its samples centred on the performer's input there */
  question(point: ControlPoint): FrameQuestion;
  /** adaptive tempo is on and the ordinary predictions are showing: the lag limit applies */
  limitOn(): boolean;
  /** fixed steps of one 60 Hz frame at the tempo the performer chose */
  stepsPerFrame(): number;
  /** the ordinary set on screen */
  displayed(): DisplayedSet | null;
  /** automatic control gave up: say so */
  stopped(message: string): void;
  now(): number;
}

export class LiveGate implements StepGate {
  /** the input control chose at its last point, null before one (or while off) */
  chosen: AutoInput | null = null;
  private retries = 0;
  private heldFrames = 0;
  private releasedAt: number | null = null;
  /** ms from asking to the answer, for the control's last few points */
  private latencies: number[] = [];
  /** the questions of this point and the one before it, by step */
  private readonly points = new Map<number, { step: number; performer: Input; question: FrameQuestion }>();
  /** when the simulation started waiting for a point's answer, by step */
  private readonly waitingSince = new Map<number, number>();

  constructor(
    private readonly pilot: AutoPilot,
    private readonly driver: PredictionDriver,
    private readonly host: LiveGateHost,
    /** fixed steps between control points */
    private readonly periodOf: () => number,
  ) {}

  private get period(): number {
    return this.periodOf();
  }

  get controls(): boolean {
    return this.host.controlAllowed() && this.pilot.objective(this.host.character()) !== null;
  }

  at(point: ControlPoint): Input | 'wait' | null {
    const character = this.host.character();
    if (!this.pilot.objective(character)) return null;
    // this point's question, built once (its snapshot kept: it may have to be asked again later)
    let mine = this.points.get(point.step);
    if (!mine) {
      const bytes = point.snapshot();
      mine = { step: point.step, performer: point.performer, question: { ...this.host.question({ ...point, snapshot: () => bytes }), snapshot: () => bytes } };
      this.points.set(point.step, mine);
    }
    const before = this.points.get(point.step - this.period);
    const from = before && before.question.epoch === mine.question.epoch ? before : mine;
    const asked = this.driver.ask(from.question, this.host.now());
    if (asked.status === 'pending') {
      if (!this.waitingSince.has(from.step)) this.waitingSince.set(from.step, this.host.now());
      return 'wait';
    }
    if (asked.status === 'retry') {
      if (++this.retries >= CONTROL_RETRIES) {
        this.retries = 0;
        this.pilot.choose(null);
        this.reset();
        this.host.stopped(`Automatic control stopped: its predictions failed ${CONTROL_RETRIES} times in a row (${asked.message}). Press A to try again.`);
        return null;
      }
      return 'wait';
    }
    this.retries = 0;
    const since = this.waitingSince.get(from.step);
    if (since !== undefined) this.latencies.push(answerMs(this.driver.answers(), asked.set.generation) ?? this.host.now() - since);
    if (this.latencies.length > 60) this.latencies.shift();
    this.waitingSince.clear();
    // the interpolated input on the controlled axis; the other is the performer's at this point
    this.chosen = this.pilot.solve(character, asked.set, mine.performer);
    // and the next point's input will come from this point's state
    if (from !== mine) void this.driver.ask(mine.question, this.host.now());
    for (const step of this.points.keys()) if (step < point.step) this.points.delete(step);
    return this.chosen;
  }

  restart(): void {
    this.points.clear();
    this.waitingSince.clear();
  }

  limit(): number {
    if (this.controls || !this.host.limitOn() || this.releasedAt !== null) return Infinity;
    const shown = this.host.displayed();
    if (!shown) return Infinity;
    // at least one step, or a set of the state on screen could never be asked for
    return shown.source.steps + Math.max(1, Math.floor(LAG_FRAMES * this.host.stepsPerFrame() + 1e-9));
  }

  /**
   * After each frame: what held it. A limit that held for LIMIT_GIVE_UP_FRAMES frames in a row
   * lets go until the next set arrives (the workers are gone, or far behind): the animation does
   * not freeze on them.
   */
  frame(held: Hold | null): void {
    const shown = this.host.displayed()?.generation ?? null;
    if (this.releasedAt !== null && shown !== this.releasedAt) this.releasedAt = null;
    this.heldFrames = held === 'predictions' ? this.heldFrames + 1 : 0;
    if (this.heldFrames >= LIMIT_GIVE_UP_FRAMES) {
      this.releasedAt = shown;
      this.heldFrames = 0;
    }
    if (!this.controls) this.chosen = null;
  }

  /**
   * How much of its allowance the predictions use now, at this tempo (1: at the limit), for
   * adaptive tempo; null while nothing is measured.
   * - control: the slowest of its recent answers over the wall time between control points;
   * - the drawn set: its lag in steps over the lag allowed.
   */
  load(currentStep: number, tempo: number, periodSteps: number, dt: number): { load: number; of: Behind } | null {
    if (this.controls) {
      if (this.latencies.length === 0 || !(tempo > 0)) return null;
      const periodMs = (1000 * periodSteps * dt) / tempo;
      return { load: Math.max(...this.latencies) / periodMs, of: 'control' };
    }
    const shown = this.host.displayed();
    if (!this.host.limitOn() || !shown) return null;
    const allowed = Math.max(1, Math.floor(LAG_FRAMES * this.host.stepsPerFrame() + 1e-9));
    return { load: (currentStep - shown.source.steps) / allowed, of: 'predictions' };
  }

  /** Forget the control's questions and measurements (switched off or on again). */
  reset(): void {
    this.restart();
    this.latencies = [];
    this.retries = 0;
    this.chosen = null;
  }
}

// the pool's own timing of a generation, when the driver logged it
function answerMs(log: readonly AnswerRecord[], generation: number): number | null {
  for (let i = log.length - 1; i >= 0 && i >= log.length - 8; i--) {
    const r = log[i]!;
    if (r.generation === generation) return r.answeredAt - r.issuedAt;
  }
  return null;
}
