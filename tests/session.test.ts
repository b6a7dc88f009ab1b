import { afterEach, beforeAll, describe, expect, test } from 'vitest';
import type { Physics } from '../web/core/physics-port';
import { Session, SINGLE_STEP_SECONDS, type SessionSim } from '../web/core/session';
import { quantise } from '../web/core/recording';
import { defaultSettings, Preferences } from '../web/core/preferences';
import { simPhysics } from '../web/core/sim-physics';
import { Sim } from '../web/physics';
import { loadWasm } from './support/wasm';

const FRAME_MS = 1000 / 60;

/** The real physics, counting live Sims so leaks show. */
function countingPhysics() {
  const live = new Set<Sim>();
  const physics: Physics = {
    characters: () => simPhysics.characters(),
    characterSpec: (n) => simPhysics.characterSpec(n),
    create: (n) => {
      const sim = simPhysics.create(n) as Sim;
      live.add(sim);
      const free = sim.free.bind(sim);
      sim.free = () => {
        live.delete(sim);
        free();
      };
      return sim;
    },
  };
  return { physics, live };
}

/** Drives a session with a fake 60 Hz clock. */
function frames(s: Session, n: number, clock: { ms: number }) {
  for (let k = 0; k < n; k++) {
    s.frame(clock.ms);
    clock.ms += FRAME_MS;
  }
}

let session: Session | null = null;
afterEach(() => {
  session?.dispose();
  session = null;
});

beforeAll(loadWasm);

describe('Session with the real physics', () => {
  test('tempo sets how much simulated time a real second buys', () => {
    const { physics } = countingPhysics();
    session = new Session(physics, new Preferences(defaultSettings()));
    const clock = { ms: 0 };
    frames(session, 61, clock); // 1 s of frames after the first
    expect(session.sim.time()).toBeCloseTo(1 / 3, 2);
    session.preferences.setTempo(1);
    const t0 = session.sim.time();
    frames(session, 60, clock);
    expect(session.sim.time() - t0).toBeCloseTo(1, 2);
  });

  test('pause stops time; single step advances one 1/60 s frame; resume goes on', () => {
    const { physics } = countingPhysics();
    session = new Session(physics, new Preferences(defaultSettings()));
    const clock = { ms: 0 };
    frames(session, 30, clock);
    session.togglePause();
    const t = session.sim.time();
    frames(session, 60, clock);
    expect(session.sim.time()).toBe(t);
    session.stepOnce();
    const oneFrame = Math.round(SINGLE_STEP_SECONDS / session.sim.dt) * session.sim.dt;
    expect(session.sim.time()).toBeCloseTo(t + oneFrame, 9);
    expect(session.paused).toBe(true);
    session.togglePause();
    frames(session, 30, clock);
    expect(session.sim.time()).toBeGreaterThan(t + SINGLE_STEP_SECONDS);
  });

  test('the pointer input reaches the simulation at the next frame', () => {
    const { physics } = countingPhysics();
    session = new Session(physics, new Preferences(defaultSettings()));
    session.setInput(0.2, 0.9);
    // luxo's neutral input, untouched yet (quantised: the take starts from what a replay applies)
    expect(session.input()).toEqual({ u: quantise(0.5), v: quantise(0.5) });
    session.frame(0);
    // quantised on its way in, as the recording keeps it (k / 65535)
    expect(session.input()).toEqual({ u: quantise(0.2), v: quantise(0.9) });
    expect(session.input().v).not.toBe(0.9);
  });

  test('C cycles the characters and frees the old simulation', () => {
    const { physics, live } = countingPhysics();
    session = new Session(physics, new Preferences(defaultSettings()));
    const names = Sim.characters();
    const seen = [session.character];
    for (let k = 0; k < names.length; k++) {
      session.nextCharacter();
      seen.push(session.character);
      expect(live.size).toBe(1);
    }
    expect(new Set(seen)).toEqual(new Set(names));
    expect(seen.at(-1)).toBe(seen[0]);
  });

  test('mapping keys select by index and ignore numbers past the end', () => {
    const { physics } = countingPhysics();
    session = new Session(physics, new Preferences(defaultSettings()));
    session.setCharacter('biped');
    expect(session.sim.mappings()).toEqual(['squat', 'cossack', 'step']);
    expect(session.selectMapping(2)).toBe(true);
    expect(session.sim.mapping()).toBe('step');
    expect(session.selectMapping(1)).toBe(true);
    expect(session.sim.mapping()).toBe('cossack');
    expect(session.selectMapping(8)).toBe(false);
    expect(session.sim.mapping()).toBe('cossack');
    expect(session.settings.mappings.biped).toBe('cossack');
  });

  test('mirror swaps the legs of the desired pose', () => {
    const { physics } = countingPhysics();
    session = new Session(physics, new Preferences(defaultSettings()));
    session.setCharacter('biped');
    session.selectMapping('cossack');
    session.setInput(0.5, 0);
    session.frame(0);
    const before = session.poses().target;
    session.toggleMirror();
    expect(session.sim.mirror()).toBe(true);
    const after = session.poses().target;
    // link order: torso, thighL, shinL, footL, thighR, shinR, footR — thighL's angle moves to thighR
    expect(after[3 * 4 + 2]).toBeCloseTo(before[3 * 1 + 2], 9);
    expect(after[3 * 1 + 2]).toBeCloseTo(before[3 * 4 + 2], 9);
    expect(after[3 * 1 + 2]).not.toBeCloseTo(before[3 * 1 + 2], 3);
  });

  test('reset returns to the starting state but keeps mapping and gains', () => {
    const { physics, live } = countingPhysics();
    session = new Session(physics, new Preferences(defaultSettings()));
    session.setCharacter('biped');
    const fresh = session.sim.stateHash();
    session.selectMapping('cossack');
    session.setGainScale(2);
    session.setMirror(true);
    session.setInput(0.3, 0.2);
    frames(session, 40, { ms: 0 });
    expect(session.sim.stateHash()).not.toBe(fresh);
    session.reset();
    expect(live.size).toBe(1);
    expect(session.sim.time()).toBe(0);
    expect(session.sim.mapping()).toBe('cossack');
    expect(session.settings.gainScale).toBe(2);
    expect(session.sim.mirror()).toBe(false);
    // same as a fresh sim with the same choices, its start input quantised as a replay applies it
    const ref = new Sim('biped');
    ref.setMapping('cossack');
    ref.setGainScale(2);
    const neutral = ref.input();
    ref.setInput(quantise(neutral[0]), quantise(neutral[1]));
    expect(session.sim.stateHash()).toBe(ref.stateHash());
    ref.free();
  });

  test('state() is plain data with everything the automation handle promises', () => {
    const { physics } = countingPhysics();
    session = new Session(physics, new Preferences(defaultSettings()));
    const s = session.state();
    expect(JSON.parse(JSON.stringify(s))).toEqual(s);
    expect(s).toMatchObject({ character: 'luxo', mapping: 'hop', mirror: false, paused: false, time: 0, input: { u: quantise(0.5), v: quantise(0.5) } });
    expect(s.hash).toMatch(/^[0-9a-f]{16}$/);
    expect(s.jointAngles).toHaveLength(3);
    expect(s.tempo).toBeCloseTo(1 / 3, 12);
  });
});

describe('Session when the simulation throws', () => {
  /** A stand-in whose step() blows up after `okSteps`, keeping its last state like the real one. */
  function brittle(okSteps: number): Physics<SessionSim> {
    const make = (): SessionSim => {
      let steps = 0;
      const poses = new Float64Array([0, 0.015, 0, 0, 0.1, 0, 0, 0.3, 0, 0, 0.35, 0]);
      return {
        character: 'luxo',
        dt: 1 / 240,
        time: () => steps / 240,
        stepCount: () => steps,
        step(n: number) {
          if (steps + n > okSteps) throw new Error(`blow-up at step ${okSteps + 1}`);
          steps += n;
        },
        mappings: () => ['hop'],
        mapping: () => 'hop',
        setMapping() {},
        addMapping: () => 'hop',
        mirror: () => false,
        setMirror() {},
        input: () => new Float64Array([0.5, 0.5]),
        setInput() {},
        gainScale: () => 1,
        setGainScale() {},
        restore() {},
        linkPoses: () => poses.slice(),
        targetPoses: () => poses.slice(),
        jointAngles: () => new Float64Array(3),
        com: () => new Float64Array([0, 0.1]),
        failed: () => false,
        good: () => false,
        stateHash: () => steps.toString(16).padStart(16, '0'),
        snapshot: () => new Uint8Array(8),
        free() {},
      };
    };
    return { characters: () => ['luxo'], characterSpec: (n) => Sim.characterSpec(n), create: make };
  }

  test('shows the error, pauses, keeps the last good state, refuses to resume; reset recovers', () => {
    session = new Session(brittle(40), new Preferences({ ...defaultSettings(), tempo: 1 }));
    let changes = 0;
    session.onChange(() => changes++);
    const clock = { ms: 0 };
    expect(() => frames(session!, 30, clock)).not.toThrow();
    expect(session.error).toMatch(/blow-up/);
    expect(session.paused).toBe(true);
    expect(session.state().steps).toBe(40);
    expect(changes).toBeGreaterThan(0);
    const heard = changes;
    session.setPaused(false);
    expect(session.paused).toBe(true);
    expect(changes).toBe(heard + 1); // so a panel checkbox that asked to resume shows paused again
    session.reset();
    expect(session.error).toBeNull();
    expect(session.paused).toBe(false);
    expect(session.state().steps).toBe(0);
  });

  test('a character that fails to load leaves the current one running and says why', () => {
    const { physics } = countingPhysics();
    const picky: Physics = {
      ...physics,
      create: (n) => {
        if (n === 'biped') throw new Error('biped: no such character data');
        return physics.create(n);
      },
    };
    session = new Session(picky, new Preferences(defaultSettings()));
    expect(() => session!.setCharacter('biped')).not.toThrow();
    expect(session.character).toBe('luxo');
    expect(session.error).toMatch(/no such character/);
    expect(session.sim.time()).toBe(0);
    session.reset();
    expect(session.error).toBeNull();
  });
});
