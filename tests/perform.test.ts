// Performing by hand, scripted: the same Session the page runs, driven by a fake 60 Hz clock at the
// default tempo (1/3) and pointer inputs the way a performer would move the mouse.
import { afterEach, beforeAll, describe, expect, test } from 'vitest';
import { toWorld } from '../web/core/character';
import { Session } from '../web/core/session';
import { defaultSettings, Preferences } from '../web/core/preferences';
import { simPhysics as physics } from '../web/core/sim-physics';
import { Sim } from '../web/physics';
import { loadWasm } from './support/wasm';

const FRAME_MS = 1000 / 60;

/** Plays `seconds` of real time, moving the input from `from` to `to` evenly; calls `watch` each frame. */
function gesture(
  s: Session,
  clock: { ms: number },
  seconds: number,
  from: [number, number],
  to: [number, number],
  watch: (poses: Float64Array) => void = () => {},
) {
  const n = Math.max(1, Math.round((seconds * 1000) / FRAME_MS));
  for (let k = 1; k <= n; k++) {
    const t = k / n;
    s.setInput(from[0] + (to[0] - from[0]) * t, from[1] + (to[1] - from[1]) * t);
    s.frame(clock.ms);
    clock.ms += FRAME_MS;
    watch(s.poses().poses);
  }
}

let session: Session | null = null;
afterEach(() => {
  session?.dispose();
  session = null;
});
beforeAll(loadWasm);

describe('performing', () => {
  test('luxo hops: crouch at the bottom of the square, then a quick extend to the top lifts the base off the ground', () => {
    session = new Session(physics, new Preferences(defaultSettings()));
    expect(session.tempo).toBeCloseTo(1 / 3, 12);
    const clock = { ms: 0 };
    session.frame(clock.ms);
    const spec = JSON.parse(Sim.characterSpec('luxo')) as { contacts: { link: string; point: [number, number] }[] };
    const baseCorners = spec.contacts.filter((c) => c.link === 'base').map((c) => c.point);
    const baseLowest = (p: Float64Array) => Math.min(...baseCorners.map((c) => toWorld(p, 0, c)[1]));

    // sink into the crouch and settle (1.5 s real = 0.5 s simulated)
    let restLowest = Infinity;
    gesture(session, clock, 0.3, [0.5, 0.5], [0.5, 0]);
    gesture(session, clock, 1.2, [0.5, 0], [0.5, 0], (p) => (restLowest = baseLowest(p)));
    expect(restLowest).toBeLessThan(0.005);

    // a flick of the mouse to the top of the square in a tenth of a second, then hold
    let highest = -Infinity;
    const watch = (p: Float64Array) => (highest = Math.max(highest, baseLowest(p)));
    gesture(session, clock, 0.1, [0.5, 0], [0.5, 1], watch);
    gesture(session, clock, 1.5, [0.5, 1], [0.5, 1], watch);
    expect(session.error).toBeNull();
    // the whole base, every corner of it, clears the ground by more than a centimetre
    expect(highest).toBeGreaterThan(0.01);
  });

  test('the biped squats and rises in its squat mapping: the hip goes down and comes back up', () => {
    session = new Session(physics, new Preferences({ ...defaultSettings(), character: 'biped' }));
    expect(session.sim.mapping()).toBe('squat');
    const clock = { ms: 0 };
    session.frame(clock.ms);
    const spec = JSON.parse(Sim.characterSpec('biped')) as { joints: { name: string; parentAnchor: [number, number] }[] };
    const hipAnchor = spec.joints.find((j) => j.name === 'hipL')!.parentAnchor;
    const hipY = (p: Float64Array) => toWorld(p, 0, hipAnchor)[1];
    const standing = hipY(session.poses().poses);

    let lowest = Infinity;
    const watch = (p: Float64Array) => (lowest = Math.min(lowest, hipY(p)));
    // down over 6 s real (2 s simulated at tempo 1/3), hold, and back up as slowly
    gesture(session, clock, 6, [0.5, 1], [0.5, 0], watch);
    gesture(session, clock, 1.5, [0.5, 0], [0.5, 0], watch);
    const squatting = hipY(session.poses().poses);
    gesture(session, clock, 6, [0.5, 0], [0.5, 1]);
    gesture(session, clock, 3, [0.5, 1], [0.5, 1]);
    const risen = hipY(session.poses().poses);

    expect(session.error).toBeNull();
    expect(standing - lowest).toBeGreaterThan(0.25); // a deep crouch, not a nod
    expect(standing - squatting).toBeGreaterThan(0.25);
    expect(risen).toBeGreaterThan(standing - 0.05); // back up
    expect(session.sim.failed()).toBe(false);
    expect(Math.abs(session.state().root.angle)).toBeLessThan(0.3); // upright, not fallen over
  });
});
