// The session's steps through its gate (step-gate.ts), on the real wasm: control points every
// 1/60 s of simulated time, a held point holds the simulation exactly there, the limit holds it
// anywhere, a scripted performer moves only at control points, and the manual clock's frames.
import { afterEach, beforeAll, describe, expect, it } from 'vitest';
import { ManualClock, type ManualHost } from '../web/core/manual-clock';
import { Session } from '../web/core/session';
import { defaultSettings, Preferences } from '../web/core/preferences';
import { simPhysics } from '../web/core/sim-physics';
import type { ControlPoint, Hold, StepGate } from '../web/core/step-gate';
import { loadWasm } from './support/wasm';

const FRAME_MS = 1000 / 60;
let sessions: Session[] = [];
beforeAll(loadWasm);
afterEach(() => {
  sessions.forEach((s) => s.dispose());
  sessions = [];
});

function session(tempo = 1, character = 'biped'): Session {
  const s = new Session(simPhysics, new Preferences({ ...defaultSettings(), character, tempo }));
  sessions.push(s);
  return s;
}

/** A gate that controls, answering from `decide` and recording every point it is asked. */
function gate(decide: (p: ControlPoint) => { u: number; v: number } | 'wait' | null, limit = () => Infinity) {
  const asked: ControlPoint[] = [];
  let restarts = 0;
  const g: StepGate = {
    controls: true,
    at: (p) => (asked.push(p), decide(p)),
    limit,
    restart: () => void restarts++,
  };
  return { g, asked, restarts: () => restarts };
}

describe('the session steps through its gate', () => {
  it('control points every 3 steps (1/60 s at 1/180 s); each point\'s input is applied and recorded there', () => {
    const s = session(1);
    expect(s.stepper.controlPeriod).toBe(3);
    const { g, asked } = gate((p) => ({ u: 0.4 + (p.step % 9) / 90, v: 0.7 }));
    s.stepper.gate = g;
    let ms = 0;
    for (let f = 0; f < 20; f++) s.frame((ms += FRAME_MS));
    expect(asked.map((p) => p.step)).toEqual(Array.from({ length: asked.length }, (_, i) => 3 * i));
    const inputs = s.timeline.recording().events.filter((e) => e.kind === 'input');
    expect(inputs.every((e) => e.kind === 'input' && e.auto && e.step % 3 === 0)).toBe(true);
    // the snapshot a point offers is the state at that step
    const p = asked.at(-1)!;
    expect(p.stateHash).not.toBe(asked[0]!.stateHash);
  });

  it('a point that waits holds the simulation exactly there and drops the frame\'s steps; asked again, the same point', () => {
    const s = session(1);
    let ready = true;
    const { g, asked } = gate(() => (ready ? { u: 0.5, v: 0.5 } : 'wait'));
    s.stepper.gate = g;
    let ms = 0;
    s.frame(ms);
    for (let f = 0; f < 4; f++) s.frame((ms += FRAME_MS));
    const at = s.sim.stepCount();
    expect(at % 3).toBe(0);
    ready = false;
    const held = s.frame((ms += FRAME_MS));
    expect(held).toMatchObject({ steps: 0, held: 'control', heldSteps: 3 });
    expect(s.sim.stepCount()).toBe(at);
    // a slow machine: ten frames later it is still there, and nothing was owed meanwhile
    for (let f = 0; f < 10; f++) s.frame((ms += FRAME_MS));
    expect(s.sim.stepCount()).toBe(at);
    const again = asked.filter((p) => p.step === at);
    expect(new Set(again.map((p) => JSON.stringify([p.stateHash, p.performer]))).size).toBe(1);
    ready = true;
    expect(s.frame((ms += FRAME_MS))).toMatchObject({ steps: 3, held: null });
  });

  it('the limit holds the simulation at its step, wherever that is', () => {
    const s = session(1);
    const { g } = gate(() => null, () => 7);
    s.stepper.gate = g;
    let ms = 0;
    s.frame(ms);
    const ticks = Array.from({ length: 5 }, () => s.frame((ms += FRAME_MS)));
    expect(s.sim.stepCount()).toBe(7);
    expect(ticks.at(-1)).toMatchObject({ steps: 0, held: 'predictions' });
  });

  it('a scripted performer acts at control points only, on simulated time', () => {
    const s = session(1 / 3);
    s.stepper.perform((t) => ({ u: 0.25, v: t }));
    let ms = 0;
    s.frame(ms);
    for (let f = 0; f < 30; f++) s.frame((ms += FRAME_MS));
    const inputs = s.timeline.recording().events.filter((e) => e.kind === 'input');
    expect(inputs.length).toBeGreaterThan(5);
    for (const e of inputs) {
      if (e.kind !== 'input') continue;
      expect(e.step % 3).toBe(0);
      expect(e.v).toBeCloseTo((e.step * s.sim.dt), 4);
    }
    // the pointer waits while the script performs
    s.setInput(0.9, 0.9);
    expect(s.stepper.performerInput().u).toBe(0.25);
  });

  it('pauses exactly at the step asked for; resuming restarts the gate', () => {
    const s = session(1);
    const { g, restarts } = gate(() => ({ u: 0.5, v: 0.5 }));
    s.stepper.gate = g;
    s.stepper.pauseAtStep(10);
    let ms = 0;
    s.frame(ms);
    for (let f = 0; f < 10; f++) s.frame((ms += FRAME_MS));
    expect(s.sim.stepCount()).toBe(10);
    expect(s.paused).toBe(true);
    const before = restarts();
    s.setPaused(false);
    expect(restarts()).toBe(before + 1);
  });

  it('a single step held by the gate is taken by the next frames, once the gate lets go', () => {
    const s = session(1);
    let ready = false;
    const { g } = gate(() => (ready ? { u: 0.5, v: 0.5 } : 'wait'));
    s.stepper.gate = g;
    s.setPaused(true);
    s.stepOnce();
    expect(s.sim.stepCount()).toBe(0);
    let ms = 0;
    s.frame(ms);
    s.frame((ms += FRAME_MS));
    expect(s.sim.stepCount()).toBe(0);
    ready = true;
    s.frame((ms += FRAME_MS));
    expect(s.sim.stepCount()).toBe(3);
    s.frame((ms += FRAME_MS));
    expect(s.sim.stepCount()).toBe(3);
  });
});

describe('the manual clock', () => {
  function host(tempo: number, held: (step: number) => Hold | null = () => null) {
    let step = 0;
    const presented: (Hold | null)[] = [];
    let yields = 0;
    const h: ManualHost = {
      stepBy: (n) => {
        let taken = 0;
        while (taken < n) {
          const why = held(step);
          if (why) return { taken, held: why };
          step++;
          taken++;
        }
        return { taken, held: null };
      },
      tempo: () => tempo,
      dt: () => 1 / 180,
      blocked: () => null,
      present: (x) => void presented.push(x),
      yield: async () => void yields++,
    };
    return { h, step: () => step, presented, yields: () => yields };
  }

  it('frames of 1/60 s at the tempo chosen: exactly the steps asked for, whatever the tempo', async () => {
    for (const tempo of [1, 1 / 3, 1 / 8]) {
      const c = new ManualClock();
      c.on = true;
      const t = host(tempo);
      const r = await c.advance(t.h, { seconds: 1 });
      expect(t.step()).toBe(180);
      expect(r.steps).toBe(180);
      expect(r.frames).toBe(Math.ceil(60 / tempo - 1e-9));
      expect(t.presented.length).toBe(r.frames);
    }
    const c = new ManualClock();
    c.on = true;
    const t = host(1 / 3);
    expect(await c.advance(t.h, { frames: 30 })).toMatchObject({ frames: 30, steps: 30 });
  });

  it('a held frame waits (yields) until the gate lets go, and still takes all its steps', async () => {
    const c = new ManualClock();
    c.on = true;
    let waits = 0;
    const t = host(1, (step) => (step === 6 && waits++ < 5 ? 'control' : null));
    const r = await c.advance(t.h, { steps: 12 });
    expect(t.step()).toBe(12);
    expect(r.waits).toBe(1);
    expect(t.yields()).toBeGreaterThanOrEqual(5);
  });

  it('says what is wrong instead of advancing: off, both amounts, paused', async () => {
    const c = new ManualClock();
    const t = host(1);
    await expect(c.advance(t.h, { steps: 3 })).rejects.toThrow(/manual clock is off/);
    c.on = true;
    await expect(c.advance(t.h, { steps: 3, frames: 1 })).rejects.toThrow(/exactly one of/);
    await expect(c.advance(t.h, { steps: 2.5 })).rejects.toThrow(/whole, non-negative/);
    await expect(c.advance({ ...t.h, blocked: () => 'paused' }, { steps: 3 })).rejects.toThrow(/stopped after 0 steps: paused/);
  });
});
