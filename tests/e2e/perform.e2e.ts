// Performing with the real mouse in the real page: Luxo hops from a crouch-then-extend flick,
// the biped squats and stands up again. Simulated time moves under the manual clock, a frame at a
// time, and every frame is sampled, so the outcome is the same on a quiet machine and a busy one.
import { describe, expect, test } from 'vitest';
import { advance, browserSuite, inputReaches, manualClock, moveToInput, type App } from './browser';

const suite = browserSuite();

interface Sampled {
  maxLowest: number;
  minRootY: number;
  maxRootY: number;
  frames: number;
}

/** Advances `frames` frames of 1/60 s (at the tempo chosen), sampling the lowest point and the root height after each. */
function sampled(a: App, frames: number): Promise<Sampled> {
  return a.page.evaluate(async (n) => {
    const g = window.glimpse!;
    const rec = { maxLowest: -Infinity, minRootY: Infinity, maxRootY: -Infinity, frames: 0 };
    for (let k = 0; k < n; k++) {
      await g.debug.advance({ frames: 1 });
      const s = g.state();
      rec.maxLowest = Math.max(rec.maxLowest, s.lowest);
      rec.minRootY = Math.min(rec.minRootY, s.root.y);
      rec.maxRootY = Math.max(rec.maxRootY, s.root.y);
      rec.frames++;
    }
    return rec;
  }, frames);
}

const merge = (a: Sampled, b: Sampled): Sampled => ({
  maxLowest: Math.max(a.maxLowest, b.maxLowest),
  minRootY: Math.min(a.minRootY, b.minRootY),
  maxRootY: Math.max(a.maxRootY, b.maxRootY),
  frames: a.frames + b.frames,
});

describe('performing with the mouse', () => {
  test('Luxo hops: crouch at the bottom of the square, flick to the top', async () => {
    const a = await suite.open();
    await manualClock(a);
    await moveToInput(a, 0.5, 0, 4);
    await inputReaches(a, 0.5, 0);
    const crouched = await advance(a, { seconds: 0.5 }); // settled in the crouch
    expect(crouched.lowest).toBeLessThan(0.005);
    await moveToInput(a, 0.5, 1, 2);
    await inputReaches(a, 0.5, 1);
    // 1.5 s at tempo 1/3: half a second simulated
    const r = await sampled(a, 90);
    expect((await a.state()).error).toBeNull();
    // every part of the lamp was off the ground at once
    expect(r.maxLowest).toBeGreaterThan(0.01);
  });

  test('the biped squats (v = 0) and rises (v = 1) in its squat mapping', async () => {
    const a = await suite.open();
    await manualClock(a);
    await a.page.keyboard.press('c');
    for (let k = 0; k < 4; k++) await a.page.keyboard.press(']'); // real time: a shorter test
    const s0 = await a.state();
    expect(s0.character).toBe('biped');
    expect(s0.mapping).toBe('squat');
    expect(s0.tempo).toBe(1);
    const standing = s0.root.y;
    // down over 2 s, hold, up over 2 s, settle: slowly enough to stay balanced, leaning a little
    // forward (u = 0.55). u = 0.5 is the edge of what stands: run in Node, the figure topples
    // backwards there (the deep squat's COM behind the heels), in the converged model (dt/8) too,
    // and stands from u = 0.52 to 0.58; before issue 15 stable PD's numerical damping held it up.
    const U = 0.55;
    let r: Sampled = { maxLowest: -Infinity, minRootY: Infinity, maxRootY: -Infinity, frames: 0 };
    for (let k = 0; k <= 20; k++) {
      await moveToInput(a, U, 1 - k / 20);
      await inputReaches(a, U, 1 - k / 20);
      r = merge(r, await sampled(a, 6));
    }
    r = merge(r, await sampled(a, 30));
    const squat = await a.state();
    for (let k = 0; k <= 20; k++) {
      await moveToInput(a, U, k / 20);
      await inputReaches(a, U, k / 20);
      r = merge(r, await sampled(a, 6));
    }
    r = merge(r, await sampled(a, 60));
    const risen = await a.state();
    expect(standing - squat.root.y).toBeGreaterThan(0.25);
    expect(standing - r.minRootY).toBeGreaterThan(0.25);
    expect(risen.root.y).toBeGreaterThan(standing - 0.05);
    expect(risen.failed).toBe(false);
    expect(risen.error).toBeNull();
  });
});
