// Automatic control in the real page (paper §4, Figure 6): A turns on the character's balance
// objective, the predictions switch to three samples along the lean axis, and the input chosen
// from them is drawn as a red dot and is what the biped receives at the next control point. The
// performances are scripted in simulated time (the manual clock, a performer as a function of t),
// so they reach the same state as the same code in Node, whatever the machine is doing; and a run
// on the real clock, its frames dropped and its tempo lowered as the machine allows, reaches it too.
import { afterAll, beforeAll, describe, expect, test } from 'vitest';
import type { GlimpseState } from '../../web/ui/automation';
import { compiledPhysics } from '../support/delayed-workers';
import { liveRig } from '../support/live-harness';
import { loadWasm } from '../support/wasm';
import { advance, browserSuite, frames, manualClock, moveToInput, panelControl, screenshotPath, tempoOne, until as untilState, type App, shows } from './browser';

const until = (a: App, ok: (s: GlimpseState) => boolean, what: string, ms = 10_000) => untilState(a, ok, what, ms, (s) => ({ auto: s.auto, pattern: s.pattern, steps: s.steps, paused: s.paused }));

const suite = browserSuite();
let module: WebAssembly.Module;
const disposers: (() => void)[] = [];
beforeAll(async () => {
  await loadWasm();
  module = await compiledPhysics();
});
afterAll(() => disposers.forEach((d) => d()));

/** Presses C until the character is `name`. */
async function chooseCharacter(a: App, name: string): Promise<void> {
  for (let k = 0; k < 6 && (await a.state()).character !== name; k++) await a.page.keyboard.press('c');
  expect((await a.state()).character).toBe(name);
}

/** The canvas pixel (device px) at CSS point (x, y), with the state of the same frame. */
function pixelAt(a: App, x: number, y: number): Promise<{ rgb: number[]; state: GlimpseState }> {
  return a.page.evaluate(([x, y]) => {
    const c = document.getElementById('stage') as HTMLCanvasElement;
    const k = c.width / c.clientWidth;
    const d = c.getContext('2d')!.getImageData(Math.round(x! * k), Math.round(y! * k), 1, 1).data;
    return { rgb: [d[0]!, d[1]!, d[2]!], state: window.glimpse!.state() };
  }, [x, y]);
}

/** The paper's task: the performer moves only vertically, crouch ↔ stand at 0.5 Hz (u at the middle). */
const squat = (t: number) => ({ u: 0.5, v: 0.5 + 0.5 * Math.cos(Math.PI * t) });
/** Luxo hopping in place off centre: crouch for 60 % of each 0.6 Hz cycle, extend for the rest. */
const pump = (u: number) => (t: number) => ({ u, v: (t * 0.6) % 1 < 0.6 ? 0 : 1 });

/** Gives the page a scripted performer: `kind` and `u` pick one of the two above (functions do not cross into the page). */
async function perform(a: App, kind: 'squat' | 'pump', u = 0.5): Promise<void> {
  await a.page.evaluate(
    ([kind, u]) =>
      window.glimpse!.debug.perform(kind === 'squat' ? (t) => ({ u: 0.5, v: 0.5 + 0.5 * Math.cos(Math.PI * t) }) : (t) => ({ u: u as number, v: (t * 0.6) % 1 < 0.6 ? 0 : 1 })),
    [kind, u] as const,
  );
}

/** The same performance by the same code in Node: its hash at `steps`. */
async function nodeHash(o: { character: string; objective: string | null; script: (t: number) => { u: number; v: number }; square: GlimpseState['inputSquare']; steps: number }): Promise<{ hash: string; failed: boolean }> {
  const r = await liveRig(module, { character: o.character, objective: o.objective, script: o.script, tempo: 1, square: o.square });
  disposers.push(() => r.dispose());
  await r.advance({ steps: o.steps });
  return { hash: r.session.sim.stateHash(), failed: r.session.sim.failed() };
}

describe('automatic control', () => {
  test('A shows the red dot at the chosen input and the HUD line; the next control point applies exactly it', async () => {
    const a = await suite.open();
    await chooseCharacter(a, 'biped');
    expect((await a.state()).auto).toBeNull();
    await a.page.keyboard.press('a');
    const s = await until(a, (x) => x.auto !== null, 'the first automatic input');
    expect(s.auto!.objective).toBe('balance');
    expect(s.pattern).toBe('line3h');
    await shows(a, '#hud', 'auto balance');
    await manualClock(a);
    await moveToInput(a, 0.55, 0.9, 3);
    // on to a control point (every 3 steps), where the performer's v is taken up
    const at = await a.state();
    await advance(a, { steps: 3 + ((3 - (at.steps % 3)) % 3) });
    // Paused with the pointer still, the set (and so the dot) stops changing. Where the balance
    // needs more lean than the outer sample it is saturated, drawn as an orange ring instead: check
    // that too when it happens, and try again from a later moment until a filled dot shows.
    let red = false;
    for (let attempt = 0; attempt < 8 && !red; attempt++) {
      await a.page.keyboard.press('Space');
      const still = await until(a, (x) => x.paused && x.predictionsCurrent && x.auto !== null && x.steps % 3 === 0, 'a still dot');
      await frames(a, 2);
      const sq = still.inputSquare;
      const dot = { x: sq.x + still.auto!.u * sq.size, y: sq.y + (1 - still.auto!.v) * sq.size };
      const { rgb, state } = await pixelAt(a, dot.x, dot.y);
      expect(state.auto).toEqual(still.auto);
      if (!still.auto!.saturated) {
        // red: the dot, drawn over everything
        expect(rgb[0]).toBeGreaterThan(200);
        expect(rgb[1]).toBeLessThan(90);
        expect(rgb[2]).toBeLessThan(90);
        red = true;
      } else {
        // hollow and orange: the centre is not red, the ring (radius 7 px) is orange
        expect(rgb[0] > 200 && rgb[1] < 90).toBe(false);
        const ring = (await pixelAt(a, dot.x + 7, dot.y)).rgb;
        expect(ring[0]).toBeGreaterThan(200);
        expect(ring[1]).toBeGreaterThan(110);
        expect(ring[2]).toBeLessThan(90);
        await shows(a, '.hud-auto', 'saturated');
      }
      // `.` takes the control point: the input the simulation then holds is the dot's
      await a.page.keyboard.press('.');
      const stepped = await until(a, (x) => x.steps === still.steps + 3, 'the single step');
      expect(stepped.input).toEqual({ u: still.auto!.u, v: still.auto!.v });
      if (!red) {
        await a.page.keyboard.press('Space');
        await advance(a, { steps: 30 });
      }
    }
    expect(red, 'never saw an unsaturated dot').toBe(true);
    await a.page.screenshot({ path: screenshotPath('glimpse-auto-biped.png') });
    // the same objective in the panel, and A again turns it off
    await a.page.keyboard.press('a');
    const off = await until(a, (x) => x.auto === null && x.pattern === 'cross5', 'automatic control off');
    expect(off.pattern).toBe('cross5');
    expect(await a.page.isVisible('.hud-auto')).toBe(false);
    await (await panelControl(a, 'Automatic control')).selectOption({ label: 'torso upright' });
    const upright = await until(a, (x) => x.auto?.objective === 'upright', 'the upright objective');
    expect(upright.pattern).toBe('line3h');
    await shows(a, '#hud', 'auto upright');
  });

  test('the biped\'s 0.5 Hz squat stays up for 30 s with automatic balance, exactly as in Node, and falls without it', async () => {
    const a = await suite.open();
    await chooseCharacter(a, 'biped');
    await tempoOne(a);
    await manualClock(a);
    await a.page.keyboard.press('a');
    await perform(a, 'squat');
    await a.page.keyboard.press('r');
    const at10 = await advance(a, { seconds: 10 });
    expect(at10.steps).toBe(1800);
    expect(at10.failed).toBe(false);
    const node = await nodeHash({ character: 'biped', objective: 'balance', script: squat, square: at10.inputSquare, steps: 1800 });
    expect(at10.hash).toBe(node.hash);
    const at30 = await advance(a, { seconds: 20 });
    expect(at30.failed, `fell at ${at30.time.toFixed(2)} s with automatic balance`).toBe(false);
    // it really steered, and what it did is in the take as automatic inputs
    expect(at30.recording.events).toBeGreaterThan(1000);

    // the control: the same squat by hand, the lean held where the script holds it
    await a.page.keyboard.press('a');
    await a.page.keyboard.press('r');
    expect((await a.state()).auto).toBeNull();
    const off = await advance(a, { seconds: 30 });
    expect(off.failed, 'the squat without automatic balance should fall').toBe(true);
  }, 180_000);

  test('on the real clock, the same squat reaches the same state at 10 s, however the machine paced it', async () => {
    const a = await suite.open();
    await chooseCharacter(a, 'biped');
    await tempoOne(a);
    await a.page.keyboard.press('a');
    // the script performs from the reset on, as in Node
    await perform(a, 'squat');
    await a.page.keyboard.press('r');
    await a.page.evaluate(() => window.glimpse!.debug.pauseAt(1800));
    // frames drop what the gate held; adaptive tempo lowers the tempo if the machine is busy
    let slowest = 1;
    const done = await untilState(
      a,
      (s) => {
        slowest = Math.min(slowest, s.adaptiveTempo.running);
        return s.paused || s.failed;
      },
      'step 1800',
      170_000,
    );
    expect(done.steps).toBe(1800);
    const node = await nodeHash({ character: 'biped', objective: 'balance', script: squat, square: done.inputSquare, steps: 1800 });
    expect(done.hash).toBe(node.hash);
    console.log(`[e2e] real-clock squat: slowest running tempo ${slowest.toFixed(3)}`);
  }, 180_000);

  test('Luxo\'s pumped hops off centre keep going for 30 s with automatic balance, exactly as in Node, and fall without it', async () => {
    const a = await suite.open();
    await tempoOne(a);
    await manualClock(a);
    await a.page.keyboard.press('a');
    await perform(a, 'pump', 0.6);
    await a.page.keyboard.press('r');
    const on = await advance(a, { seconds: 30 });
    expect(on.failed, `fell at ${on.time.toFixed(2)} s with automatic balance`).toBe(false);
    const node = await nodeHash({ character: 'luxo', objective: 'balance', script: pump(0.6), square: on.inputSquare, steps: 5400 });
    expect(on.hash).toBe(node.hash);
    await a.page.keyboard.press('a');
    await a.page.keyboard.press('r');
    const off = await advance(a, { seconds: 30 });
    expect(off.failed, 'the hops without automatic balance should fall').toBe(true);
  }, 180_000);
});
