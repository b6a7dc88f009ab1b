// The main simulation's steps: the fixed-step loop at the running tempo, taken in segments that end
// at control points (step-gate.ts). At a control point the performer's input applies (the
// pointer's latest, or a scripted performer's at that simulated time), or the gate's (automatic
// control), or the gate holds the simulation there until the predictions it needs are back; the
// gate's limit may hold it anywhere. What happens at a step never depends on the machine's
// speed. Every input reaches the Sim through the live take's timeline, which records it. No DOM.
import type { Input } from './input';
import { FixedStepLoop } from './loop';
import type { PhysicsSim } from './physics-port';
import { LIMITS, type SimLike } from './recording';
import { controlPeriod, type Hold, type StepGate } from './step-gate';
import type { LiveTake } from './takes/live-take';

/** What a session uses of its Sim: the replay's part (a take is replayed into it), and what it shows. */
export type SessionSim = SimLike & Pick<PhysicsSim, 'dt' | 'time' | 'linkPoses' | 'targetPoses' | 'jointAngles' | 'com' | 'failed' | 'good' | 'free'> & Partial<Pick<PhysicsSim, 'world' | 'worldOutline'>>;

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

/** What the stepper works on: the session's Sim and take, and its pause and error. */
export interface StepperHost {
  /** the main Sim now (a reset or another take replaces it) */
  sim(): SessionSim;
  readonly timeline: LiveTake;
  /** the mapping editor is open: no step is taken, no input applied */
  editing(): boolean;
  paused(): boolean;
  error(): string | null;
  /** runs a call that may throw: a throw pauses the session and says why */
  guard(action: () => void): void;
  /** the simulation stopped itself: a step asked to pause at, or a take full (`error` says so) */
  stopped(error: string | null): void;
}

export class Stepper {
  /** what may hold the simulation back, and chooses automatic inputs; null: nothing */
  gate: StepGate | null = null;
  /** shown the Sim after every single step (a challenge's judge); null: the steps go in batches */
  watch: ((sim: SessionSim) => void) | null = null;
  private loop = new FixedStepLoop({ dt: 1 / 180 });
  /** the performer's input (the pointer), and whether it changed since it was last applied */
  private performer: Input = { u: 0.5, v: 0.5 };
  private performerDirty = false;
  /** the Sim holds an automatic input (so the performer's applies again when control lets go) */
  private autoApplied = false;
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

  constructor(private readonly host: StepperHost) {}

  /** Fixed steps between control points. */
  get controlPeriod(): number {
    return this.period;
  }

  /** The performer's own input: where the pointer is (the samples centre on it). */
  performerInput(): Input {
    return { ...this.performer };
  }

  /** A new main Sim (installed, or a take taken up): its input is the performer's until the pointer moves. */
  adopt(sim: SessionSim): void {
    this.loop = new FixedStepLoop({ dt: sim.dt });
    const i = sim.input();
    this.performer = { u: i[0]!, v: i[1]! };
    this.performerDirty = false;
    this.autoApplied = false;
    this.pendingSteps = 0;
    this.period = controlPeriod(sim.dt);
    this.restart();
  }

  /** The performer's input; it reaches the simulation at the next frame (or single step). */
  setInput(u: number, v: number): void {
    // a scripted performer has the input; the pointer waits until it is done
    if (this.script) return;
    this.performer = { u, v };
    this.performerDirty = true;
  }

  /** A performer as a function of simulated time, applied at every control point; null gives the pointer back. */
  perform(script: ScriptedPerformer | null): void {
    this.script = script;
    this.pointAt = -1;
  }

  /**
   * Runs at `t` instead of the chosen tempo (never faster); null runs at the chosen one. Not a
   * setting: adaptive tempo calls it, frame by frame.
   */
  runAt(t: number | null): void {
    this.running = t === null || !(Number.isFinite(t) && t > 0) ? 0 : Math.min(1, t);
  }

  /** The tempo to run at, given the one chosen. */
  runningTempo(chosen: number): number {
    return Math.min(this.running || chosen, chosen);
  }

  /** Pauses when the simulation reaches `step` (null: never), exactly there whatever the frames. */
  pauseAtStep(step: number | null): void {
    this.stopAt = step;
  }

  /** The loop forgets its last timestamp: the next frame steps nothing for the time in between. */
  resyncClock(): void {
    this.loop.reset();
  }

  /** One animation frame at `nowMs`: applies the input, takes the steps the loop allows at `tempo`. */
  frame(nowMs: number, tempo: number): SessionTick {
    this.applyPending();
    const paused = this.host.paused() || this.host.editing();
    const loop = this.loop.frame(nowMs, tempo, paused);
    const owed = paused ? this.pendingSteps : loop.steps;
    const { taken, held } = owed > 0 ? this.advance(owed) : { taken: 0, held: null };
    // what a held frame owed is dropped: the performance slows down rather than catch up later
    // in a burst the performer never saw
    if (paused && !this.host.editing()) this.pendingSteps = held === null ? 0 : this.pendingSteps - taken;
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

  /** Takes up to `n` steps now, through the gate, whatever the loop's clock says. */
  stepBy(n: number): { taken: number; held: Hold | null } {
    this.applyPending();
    return this.advance(n);
  }

  /** `.`: one more frame of steps, with any the gate still holds back; the next frames take what it holds. */
  stepOnce(steps: number): void {
    if (this.pendingSteps === 0) this.restart();
    this.applyPending();
    const n = this.pendingSteps + steps;
    const { taken, held } = this.advance(n);
    this.pendingSteps = held === null ? 0 : n - taken;
  }

  /** Holds (u, v) for exactly `steps` steps now, past the gate (the oracle check's hold). */
  hold(u: number, v: number, steps: number): void {
    this.performerDirty = false;
    this.host.guard(() => {
      this.host.timeline.input(u, v, false);
      this.autoApplied = false;
    });
    this.step(steps);
  }

  /** The simulation goes on afresh (resumed, a re-take, a new Sim): control points are taken anew, the gate starts over. */
  restart(): void {
    this.pointDone = -1;
    this.pointAt = -1;
    this.gate?.restart();
  }

  /** Paused or resumed: what `.` presses held back is forgotten. */
  clearPending(): void {
    this.pendingSteps = 0;
  }

  /** The Sim now holds an input the performer did not give (a re-take): the performer's applies again. */
  forgetApplied(): void {
    this.autoApplied = false;
  }

  /**
   * Takes up to `n` steps in segments that end at control points. At each point a scripted
   * performer moves, then the gate chooses the input (or holds the simulation there); the gate's
   * limit holds it anywhere. Returns the steps taken and what held the rest.
   */
  private advance(n: number): { taken: number; held: Hold | null } {
    const { host } = this;
    let taken = 0;
    while (taken < n && !host.error() && !host.editing()) {
      const s = host.sim().stepCount();
      if (this.stopAt !== null && s >= this.stopAt) {
        this.stopAt = null;
        this.pendingSteps = 0;
        host.stopped(null);
        break;
      }
      if (s % this.period === 0 && s !== this.pointDone && !host.timeline.scrubbing && !host.editing() && this.controlPoint(s) === 'wait') {
        return { taken, held: 'control' };
      }
      const limit = this.gate?.limit() ?? Infinity;
      if (s >= limit) return { taken, held: 'predictions' };
      const k = Math.min(n - taken, this.period - (s % this.period), limit - s, this.stopAt === null ? Infinity : this.stopAt - s);
      const before = host.sim().stepCount();
      this.step(k);
      const moved = host.sim().stepCount() - before;
      taken += moved;
      if (moved < k) break;
    }
    return { taken, held: null };
  }

  // control point `s`: the performer at it (taken once, so a point asked again after a wait is the
  // same point), then the gate's choice, applied; 'wait' when the gate holds the simulation here
  private controlPoint(s: number): 'wait' | 'done' {
    const sim = this.host.sim();
    if (this.pointAt !== s) {
      this.pointAt = s;
      if (this.script) {
        this.performer = scriptAt(this.script, s * sim.dt);
        this.performerDirty = true;
      }
      this.pointPerformer = { ...this.performer };
    }
    const gate = this.gate;
    if (gate?.controls) {
      const chosen = gate.at({ step: s, stateHash: sim.stateHash(), snapshot: () => sim.snapshot(), performer: { ...this.pointPerformer } });
      if (chosen === 'wait') return 'wait';
      if (chosen) this.applyAuto(chosen);
      else this.applyInput();
    } else this.applyInput();
    this.pointDone = s;
    return 'done';
  }

  private applyAuto(input: Input): void {
    this.performerDirty = false;
    this.autoApplied = true;
    this.host.guard(() => this.host.timeline.input(input.u, input.v, true));
  }

  // the performer's input, when it changed or takes over again from automatic control
  private applyInput(): void {
    // showing a past moment: nothing is applied until the performer re-takes from it; while the
    // mapping editor is open nothing is
    if (this.host.timeline.scrubbing || this.host.editing()) return;
    if (!this.performerDirty && !this.autoApplied) return;
    this.performerDirty = false;
    this.autoApplied = false;
    const { u, v } = this.performer;
    this.host.guard(() => this.host.timeline.input(u, v, false));
  }

  private step(n: number): void {
    const { host } = this;
    // a recording holds at most LIMITS.steps: the take stops there rather than becoming unshareable
    const room = LIMITS.steps - host.sim().stepCount();
    if (room <= 0) {
      host.stopped(`This take has reached the ${Math.round((LIMITS.steps * host.sim().dt) / 60)}-minute limit of a recording. Share it, scrub back to re-take, or press R for a new take.`);
      return;
    }
    const watch = this.watch;
    host.guard(() => {
      const sim = host.sim();
      if (!watch) return sim.step(Math.min(n, room));
      // one step at a time, each shown to the watcher: n single steps are the same steps as one call of n
      for (let k = Math.min(n, room); k > 0; k--) {
        sim.step(1);
        watch(sim);
      }
    });
    host.timeline.stepped();
  }
}

// a script's input, clamped to the square as the pointer's is
function scriptAt(script: ScriptedPerformer, t: number): Input {
  const i = script(t);
  const c = (x: number) => (Number.isFinite(x) ? Math.min(1, Math.max(0, x)) : 0.5);
  return { u: c(i.u), v: c(i.v) };
}
