// Automatic control in the real page (paper §4, Figure 6): A turns on the character's balance
// objective, the predictions switch to three samples along the lean axis, and the input chosen from
// them is drawn as a red dot and is what the biped receives — so the 0.5 Hz squat the test performs,
// moving the mouse only up and down, stays up, and the same squat without it falls.
import { describe, expect, test } from 'vitest';
import type { GlimpseState } from '../../web/ui/automation';
import { browserSuite, moveToInput, screenshotPath, tempoOne, until as untilState, type App } from './browser';

const until = (a: App, ok: (s: GlimpseState) => boolean, what: string, ms = 5000) => untilState(a, ok, what, ms, (s) => ({ auto: s.auto, pattern: s.pattern }));

const suite = browserSuite();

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

/** Until state() satisfies `ok` (polled on animation frames). */
/**
 * The paper's task at tempo 1: the mouse moves only vertically, crouch ↔ stand at 0.5 Hz, in step
 * with simulated time. Returns when the biped falls or after `seconds` of simulated time.
 */
async function squat(a: App, seconds: number): Promise<{ failed: boolean; time: number; autoU: number[]; inputs: { input: number; auto: number }[] }> {
  const sq = (await a.state()).inputSquare;
  const x = sq.x + 0.5 * sq.size;
  const autoU: number[] = [];
  const inputs: { input: number; auto: number }[] = [];
  for (;;) {
    const s = await a.state();
    if (s.failed || s.time >= seconds) return { failed: s.failed, time: s.time, autoU, inputs };
    if (s.auto) {
      autoU.push(s.auto.u);
      inputs.push({ input: s.input.u, auto: s.auto.u });
    }
    const v = 0.5 + 0.5 * Math.cos(Math.PI * s.time);
    await a.page.mouse.move(x, sq.y + (1 - v) * sq.size);
  }
}

describe('automatic control', () => {
  test('A shows the red dot at the chosen input and the HUD line; the pattern follows the objective', async () => {
    const a = await suite.open();
    await chooseCharacter(a, 'biped');
    expect((await a.state()).auto).toBeNull();
    await a.page.keyboard.press('a');
    const s = await until(a, (x) => x.auto !== null, 'the first automatic input');
    expect(s.auto!.objective).toBe('balance');
    expect(s.pattern).toBe('line3h');
    expect(await a.page.textContent('#hud')).toContain('auto balance');
    // Paused with the pointer still, the set (and so the dot) stops changing. Where the balance
    // needs more lean than the outer sample it is saturated, drawn as an orange ring instead: check
    // that too when it happens, and try again from a later moment until a filled dot shows.
    let red = false;
    await moveToInput(a, 0.55, 0.9, 3);
    for (let attempt = 0; attempt < 8 && !red; attempt++) {
      await a.page.keyboard.press('Space');
      const still = await until(a, (x) => x.paused && x.predictionsCurrent && x.auto !== null, 'a still dot');
      const sq = still.inputSquare;
      const at = { x: sq.x + still.auto!.u * sq.size, y: sq.y + (1 - still.auto!.v) * sq.size };
      const { rgb, state } = await pixelAt(a, at.x, at.y);
      expect(state.auto).toEqual(still.auto);
      // the input the simulation holds is the dot's on the lean axis, with the performer's v
      expect(state.input.u).toBe(state.auto!.u);
      if (!still.auto!.saturated) {
        // red: the dot, drawn over everything
        expect(rgb[0]).toBeGreaterThan(200);
        expect(rgb[1]).toBeLessThan(90);
        expect(rgb[2]).toBeLessThan(90);
        red = true;
      } else {
        // hollow and orange: the centre is not red, the ring (radius 7 px) is orange
        expect(rgb[0] > 200 && rgb[1] < 90).toBe(false);
        const ring = (await pixelAt(a, at.x + 7, at.y)).rgb;
        expect(ring[0]).toBeGreaterThan(200);
        expect(ring[1]).toBeGreaterThan(110);
        expect(ring[2]).toBeLessThan(90);
        expect(await a.page.textContent('.hud-auto')).toContain('saturated');
        await a.page.keyboard.press('Space');
        await a.page.waitForTimeout(250);
      }
    }
    expect(red, 'never saw an unsaturated dot').toBe(true);
    await a.page.screenshot({ path: screenshotPath('glimpse-auto-biped.png') });
    // the same objective in the panel, and A again turns it off
    await a.page.keyboard.press('a');
    const off = await until(a, (x) => x.auto === null && x.pattern === 'cross5', 'automatic control off');
    expect(off.pattern).toBe('cross5');
    expect(await a.page.isVisible('.hud-auto')).toBe(false);
    await a.page.getByLabel('objective (A)').selectOption({ label: 'upright — torso upright' });
    const upright = await until(a, (x) => x.auto?.objective === 'upright', 'the upright objective');
    expect(upright.pattern).toBe('line3h');
    expect(await a.page.textContent('#hud')).toContain('auto upright');
  });

  test('the biped\'s 0.5 Hz squat stays up with automatic balance and falls without it', async () => {
    const a = await suite.open();
    await chooseCharacter(a, 'biped');
    await tempoOne(a);
    await moveToInput(a, 0.5, 1);
    await a.page.keyboard.press('a');
    await a.page.keyboard.press('r');
    const on = await squat(a, 10);
    expect(on.failed, `fell at ${on.time.toFixed(2)} s with automatic balance`).toBe(false);
    expect(on.time).toBeGreaterThanOrEqual(10);
    // it really steered: the chosen lean moved about, and the simulation received it
    expect(Math.max(...on.autoU) - Math.min(...on.autoU)).toBeGreaterThan(0.05);
    expect(on.inputs.filter((i) => i.input === i.auto).length / on.inputs.length).toBeGreaterThan(0.8);
    // what was performed is in the take, as automatic inputs
    const rec = (await a.state()).recording;
    expect(rec.events).toBeGreaterThan(100);
    // the recording's cost in the live app, with an input to record nearly every frame
    const cost = await a.page.evaluate(() => window.glimpse!.debug.recordingCost());
    const us = (ms: number) => ((1000 * ms) / cost.frames).toFixed(2);
    console.log(
      `[e2e] recording overhead over ${cost.frames} frames: Recorder ${us(cost.recorderMs)} µs/frame (${cost.recorderCalls} calls), keyframes ${us(cost.keyframeMs)} µs/frame (${cost.keyframes} snapshots); ` +
        'performance.now() here is coarsened to 0.1 ms with jitter, so these are means of coarse samples',
    );
    const bench = await a.page.evaluate(() => window.glimpse!.debug.recordingBench(20000));
    console.log(`[e2e] recording bench in the page (biped, a new input every frame, 3 steps a frame): ${bench.directUs.toFixed(2)} µs/frame direct, ${bench.recordedUs.toFixed(2)} µs/frame through the Recorder: +${bench.overheadUs.toFixed(2)} µs/frame`);
    expect(bench.overheadUs).toBeLessThan(50);

    // the control: the same squat by hand, the lean held where the mouse is
    await a.page.keyboard.press('a');
    await a.page.keyboard.press('r');
    expect((await a.state()).auto).toBeNull();
    const off = await squat(a, 10);
    expect(off.failed, 'the squat without automatic balance should fall').toBe(true);
    expect(off.time).toBeLessThan(10);
  }, 60_000);
});
