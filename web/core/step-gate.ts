// What may hold the main simulation back, on its own clock. The session steps in segments that
// end at control points (every CONTROL_PERIOD_SECONDS of simulated time, at steps that are a
// multiple of the period since the reset); before each segment it asks its gate. Automatic control
// answers at each control point with the input to apply there, or asks the simulation to wait for
// the predictions of exactly that state; adaptive tempo may hold a frame until the predictions on
// screen catch up. Neither ever looks at a clock, so what the simulation does at a step depends
// only on the performance, never on how fast the machine answered. No DOM.
import type { Input } from './input';

/** Simulated seconds between control points: one 60 Hz frame (3 steps of 1/180 s). */
export const CONTROL_PERIOD_SECONDS = 1 / 60;

/** Control points every this many fixed steps of `dt`. */
export function controlPeriod(dt: number): number {
  return Math.max(1, Math.round(CONTROL_PERIOD_SECONDS / dt));
}

/** The main simulation at a control point, before the step is taken. */
export interface ControlPoint {
  /** fixed steps since the reset; a multiple of the period */
  step: number;
  stateHash: string;
  /** everything that affects the future, for the prediction workers */
  snapshot(): Uint8Array;
  /** the performer's own input now (the pointer, or a scripted performer at this step) */
  performer: Input;
}

/** Why a frame's steps were not all taken. */
export type Hold = 'control' | 'predictions';

export interface StepGate {
  /**
   * The gate chooses the input at control points (automatic control is on): the performer's
   * input is not applied at frame starts, only at control points, through `at`.
   */
  readonly controls: boolean;
  /**
   * At control point `point`: the input to apply from this step on; 'wait' holds the simulation
   * here until a later frame asks again; null applies the performer's input as usual. Asked again
   * at the same point after a 'wait', with the same point.
   */
  at(point: ControlPoint): Input | 'wait' | null;
  /**
   * The simulation goes on after standing still (resumed, a single step) or after a jump: what
   * the gate chose before is no guide to the next control point.
   */
  restart(): void;
  /**
   * The furthest step the simulation may reach now (adaptive tempo: the predictions on screen
   * must not fall further behind); Infinity when nothing limits it.
   */
  limit(): number;
}
