// Automatic control's solver (paper §4): linear interpolation between the bracketing predictions.
// The control loop around it, on the simulation's clock, is tests/live-control.test.ts.
import { describe, expect, it } from 'vitest';
import { solve, type ControlBody, type Objective } from '../web/core/control/autocontrol';

describe('solve', () => {
  const body: ControlBody = { masses: [1], objectives: [] };
  const upright: Objective = { id: 'upright', label: '', axis: 'u', target: 0, measure: { kind: 'linkAngle', link: 0 } };
  const at = (u: number, angle: number, failed = false) => ({ u, v: 0.3, failed, pose: [0, 0, angle] });

  it('interpolates linearly between the bracketing samples', () => {
    const r = solve(upright, body, [at(0.4, 0.2), at(0.5, 0.1), at(0.6, -0.3)], { u: 0.5, v: 0.3 });
    expect(r.saturated).toBe(false);
    expect(r.u).toBeCloseTo(0.5 + 0.1 * (0.1 / 0.4), 12);
    expect(r.v).toBe(0.3);
  });

  it('ignores failed samples, and saturates at the best sample without a bracket', () => {
    const r = solve(upright, body, [at(0.4, 0.2), at(0.5, 0.1), at(0.6, -0.3, true)], { u: 0.5, v: 0.3 });
    expect(r).toEqual({ objective: 'upright', u: 0.5, v: 0.3, saturated: true });
    const none = solve(upright, body, [at(0.4, 0.2, true)], { u: 0.45, v: 0.3 });
    expect(none).toEqual({ objective: 'upright', u: 0.45, v: 0.3, saturated: true });
  });

  it('picks the bracket nearest the cursor when the objective crosses twice', () => {
    const r = solve(upright, body, [at(0.2, -0.1), at(0.4, 0.1), at(0.6, 0.1), at(0.8, -0.1)], { u: 0.7, v: 0.3 });
    expect(r.u).toBeCloseTo(0.7, 12);
  });
});
