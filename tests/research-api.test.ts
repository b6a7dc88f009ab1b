// The research API on the wasm boundary: initial rates (setRates, placeCom) in, angular momentum
// about the COM, COM velocity and coordinate rates out. Checked against answers that are exact:
// free flight keeps angular momentum and puts the COM velocity on gravity's line, and a rigid
// swing of the double pendulum has the kinetic energy of one rod of length 1 about its end.
import { beforeAll, describe, expect, it } from 'vitest';
import { Sim } from '../web/physics';
import { loadWasm } from './support/wasm';

/** Two 1 kg, 0.5 m rods on a fixed pivot, passive (as physics-wasm/tests/fidelity.rs builds it). */
function doublePendulum(deg: [number, number]): string {
  const rod = (name: string) => ({ name, mass: 1, inertia: 1 / 48 });
  const joint = (name: string, parent: string, child: string, y: number) => ({
    name, parent, child, parentAnchor: [0, y], childAnchor: [0, 0.25], minDeg: -1e5, maxDeg: 1e5, ks: 0, kd: 0, torqueLimit: 1,
  });
  return JSON.stringify({
    name: 'double-pendulum', dt: 1 / 180, gravity: [0, -9.81],
    root: { link: 'pivot', position: [0, 2], angleDeg: 0, floating: false },
    links: [{ name: 'pivot', mass: 1, inertia: 0.01 }, rod('upper'), rod('lower')],
    joints: [joint('a', 'pivot', 'upper', 0), joint('b', 'upper', 'lower', -0.25)],
    contacts: [], ground: { kn: 1000, cn: 0, kt: 1000, ct: 0, mu: 1 }, jointLimits: { ks: 0, kd: 0 },
    initialDeg: deg, mappings: [{ name: 'hold', nu: 1, nv: 1, posesDeg: [[[0, 0]]] }],
  });
}

beforeAll(loadWasm);

describe('research API', () => {
  it('free flight: the angular momentum set stays, the COM velocity follows gravity exactly', () => {
    const sim = new Sim('biped');
    try {
      sim.placeCom(0, 50); // far above the ground: nothing touches for the whole second
      const rates = [2, 5, -4, 6, -3, 7, -5];
      sim.setRates([0.3, 0.2], rates);
      const back = sim.coordinateRates();
      rates.forEach((r, k) => expect(back[k]).toBeCloseTo(r, 12));
      expect([...sim.comVelocity()]).toEqual([0.3, 0.2]);
      const l0 = sim.angularMomentum();
      expect(Math.abs(l0)).toBeGreaterThan(1); // the rates spin the body: a real test of conservation
      const n = Math.round(1 / sim.dt);
      sim.step(n);
      expect(Math.abs(sim.angularMomentum() - l0)).toBeLessThan(1e-9);
      const [vx, vy] = sim.comVelocity();
      expect(vx).toBeCloseTo(0.3, 12);
      expect(vy!).toBeCloseTo(0.2 - 9.81 * n * sim.dt, 10);
    } finally {
      sim.free();
    }
  });

  it('a rigid swing of the hanging double pendulum has ½·(⅔ kg·m²)·ω² of kinetic energy', () => {
    const sim = Sim.fromJson(doublePendulum([0, 0]));
    try {
      const rest = sim.energy();
      sim.setRates([0, 0], [3, 0]); // both rods as one 1 m rod about the pivot: I = ⅓·2 kg·(1 m)²
      expect(sim.energy() - rest).toBeCloseTo(0.5 * (2 / 3) * 9, 10);
      expect([...sim.comVelocity()]).toEqual([0, 0]); // a fixed root reports no COM velocity of its own
    } finally {
      sim.free();
    }
  });

  it('refuses what it cannot set, in words, and leaves the state as it was', () => {
    const sim = new Sim('biped');
    const pendulum = Sim.fromJson(doublePendulum([60, 30]));
    try {
      const before = sim.stateHash();
      expect(() => sim.setRates([0, 0], [1, 2])).toThrow(/needs 7 rates \(the root's angular rate then one per joint\), got 2/);
      expect(() => sim.setRates([0], [0, 0, 0, 0, 0, 0, 0])).toThrow(/\[vx, vy\], got 1/);
      expect(() => sim.setRates([0, 0], [0, NaN, 0, 0, 0, 0, 0])).toThrow(/rate 1 is NaN/);
      expect(() => sim.setRates([2e3, 0], [0, 0, 0, 0, 0, 0, 0])).toThrow(/COM velocity/);
      expect(() => sim.placeCom(Infinity, 1)).toThrow(/placeCom/);
      expect(sim.stateHash()).toBe(before);
      expect(() => pendulum.setRates([1, 0], [0, 0])).toThrow(/fixed root/);
      expect(() => pendulum.placeCom(0, 1)).toThrow(/placeCom: 'double-pendulum' has a fixed root/);
    } finally {
      sim.free();
      pendulum.free();
    }
  });
});
