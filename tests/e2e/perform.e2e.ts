// Performing with the real mouse in the real page: Luxo hops from a crouch-then-extend flick,
// the biped squats and stands up again. A sampler in the page records every frame, so nothing
// between two test polls is missed.
import { describe, expect, test } from 'vitest';
import { browserSuite, moveToInput, sleep, type App } from './browser';

const suite = browserSuite();

/** Starts recording the lowest point and the root height on every animation frame. */
async function sample(a: App): Promise<() => Promise<{ maxLowest: number; minRootY: number; maxRootY: number; frames: number }>> {
  await a.page.evaluate(() => {
    const rec = { maxLowest: -Infinity, minRootY: Infinity, maxRootY: -Infinity, frames: 0, on: true };
    (window as unknown as { __rec: typeof rec }).__rec = rec;
    const tick = () => {
      const s = window.glimpse!.state();
      rec.maxLowest = Math.max(rec.maxLowest, s.lowest);
      rec.minRootY = Math.min(rec.minRootY, s.root.y);
      rec.maxRootY = Math.max(rec.maxRootY, s.root.y);
      rec.frames++;
      if (rec.on) requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  });
  return () =>
    a.page.evaluate(() => {
      const rec = (window as unknown as { __rec: { maxLowest: number; minRootY: number; maxRootY: number; frames: number; on: boolean } }).__rec;
      rec.on = false;
      return { maxLowest: rec.maxLowest, minRootY: rec.minRootY, maxRootY: rec.maxRootY, frames: rec.frames };
    });
}

describe('performing with the mouse', () => {
  test('Luxo hops: crouch at the bottom of the square, flick to the top', async () => {
    const a = await suite.open();
    await moveToInput(a, 0.5, 0, 4);
    await sleep(1500); // 0.5 s simulated at tempo 1/3: settled in the crouch
    const crouched = await a.state();
    expect(crouched.lowest).toBeLessThan(0.005);
    const stop = await sample(a);
    await moveToInput(a, 0.5, 1, 2);
    await sleep(1500);
    const r = await stop();
    expect(r.frames).toBeGreaterThan(30);
    expect((await a.state()).error).toBeNull();
    // every part of the lamp was off the ground at once
    expect(r.maxLowest).toBeGreaterThan(0.01);
  });

  test('the biped squats (v = 0) and rises (v = 1) in its squat mapping', async () => {
    const a = await suite.open();
    await a.page.keyboard.press('c');
    for (let k = 0; k < 4; k++) await a.page.keyboard.press(']'); // real time: a shorter test
    const s0 = await a.state();
    expect(s0.character).toBe('biped');
    expect(s0.mapping).toBe('squat');
    expect(s0.tempo).toBe(1);
    const standing = s0.root.y;
    const stop = await sample(a);
    // down over 2 s, hold, up over 2 s, settle: slowly enough to stay balanced
    for (let k = 0; k <= 20; k++) {
      await moveToInput(a, 0.5, 1 - k / 20);
      await sleep(100);
    }
    await sleep(500);
    const squat = await a.state();
    for (let k = 0; k <= 20; k++) {
      await moveToInput(a, 0.5, k / 20);
      await sleep(100);
    }
    await sleep(1000);
    const r = await stop();
    const risen = await a.state();
    expect(standing - squat.root.y).toBeGreaterThan(0.25);
    expect(standing - r.minRootY).toBeGreaterThan(0.25);
    expect(risen.root.y).toBeGreaterThan(standing - 0.05);
    expect(risen.failed).toBe(false);
    expect(risen.error).toBeNull();
  });
});
