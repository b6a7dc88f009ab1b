// The cues that tell a performer more than a pose: a miniature about to fall (upright at the
// look-ahead, fallen by the verdict horizon), the ✕ a culled sample leaves, and the motion arrow.
// Real workers, the real painter, the main simulation held on the same input to check each claim.
import { describe, expect, test } from 'vitest';
import type { GlimpseState } from '../../web/ui/automation';
import { browserSuite, manualClock, moveToInput, inputReaches, advance, panelControl, pause, screenshotPath, type App, settled } from './browser';

const suite = browserSuite();

/** Canvas pixels within `r` CSS px of each point whose colour `match` accepts. */
function pixelsNear(a: App, points: { x: number; y: number }[], r: number, match: 'amber' | 'white' | 'red'): Promise<number> {
  return a.page.evaluate(
    ([pts, r, m]) => {
      const c = document.getElementById('stage') as HTMLCanvasElement;
      const k = c.width / c.clientWidth;
      const ctx = c.getContext('2d')!;
      const ok = (R: number, G: number, B: number) =>
        m === 'amber' ? R > 200 && G > 130 && G < 210 && B < 120 : m === 'white' ? R > 225 && G > 215 && B > 185 : R > 200 && G < 150 && B < 140;
      let n = 0;
      for (const p of pts) {
        const x0 = Math.round((p.x - r) * k), y0 = Math.round((p.y - r) * k), w = Math.max(1, Math.round(2 * r * k));
        const px = ctx.getImageData(x0, y0, w, w).data;
        for (let i = 0; i < px.length; i += 4) if (ok(px[i]!, px[i + 1]!, px[i + 2]!)) n++;
      }
      return n;
    },
    [points, r, match] as const,
  );
}

describe('predictions that warn and show motion', () => {
  test('Luxo standing: a sample upright at the look-ahead but falling by the verdict horizon is drawn "about to fall", and holding it falls at that very step', async () => {
    const a = await suite.open();
    await manualClock(a);
    await pause(a);
    const s0 = await a.state();
    expect(s0.lookahead).toBe(0.35);
    expect(s0.verdictSeconds).toBe(1);
    // lean back and forward across the square until one of the cross's samples falls soon after 0.35 s
    let s: GlimpseState | null = null;
    for (const u of [0.3, 0.7, 0.2, 0.8, 0.1, 0.9]) {
      await moveToInput(a, u, 0.5, 2);
      const got = await settled(a);
      if (got.predictions.some((p) => p.falling && p.drawn)) {
        s = got;
        break;
      }
    }
    expect(s, 'some sample of the cross topples Luxo between 0.35 s and 1 s').not.toBeNull();
    const k = s!.predictions.findIndex((p) => p.falling && p.drawn);
    const p = s!.predictions[k]!;
    expect(p.failed).toBe(false);
    expect(p.highlighted).toBe(false);
    expect(p.fallsAt!).toBeGreaterThan(0.35);
    expect(p.fallsAt!).toBeLessThanOrEqual(1);
    // drawn amber
    expect(await pixelsNear(a, [{ x: p.box!.x + p.box!.w / 2, y: p.box!.y + p.box!.h / 2 }], Math.min(p.box!.w, p.box!.h) / 2, 'amber')).toBeGreaterThan(10);
    await a.page.screenshot({ path: screenshotPath('glimpse-verdict-luxo.png') });

    const d = (await a.page.evaluate((i) => window.glimpse!.debug.prediction(i), k))!;
    expect(d.verdict).toBe('falling');
    expect(d.sourceHash).toBe((await a.state()).hash);
    const fallsAt = d.fallsAtSteps!;
    expect(fallsAt).toBeGreaterThan(d.stepsTaken);
    // hold its input on the main simulation: still up at the look-ahead (its hash), and one step before the fall
    await a.page.evaluate(([u, v, n]) => window.glimpse!.debug.holdInput(u!, v!, n!), [d.u, d.v, d.stepsTaken]);
    let after = await a.state();
    expect(after.hash).toBe(d.hash);
    expect(after.failed).toBe(false);
    await a.page.evaluate(([u, v, n]) => window.glimpse!.debug.holdInput(u!, v!, n!), [d.u, d.v, fallsAt - d.stepsTaken - 1]);
    expect((await a.state()).failed).toBe(false);
    await a.page.evaluate(([u, v]) => window.glimpse!.debug.holdInput(u!, v!, 1), [d.u, d.v]);
    after = await a.state();
    expect(after.failed).toBe(true);
    expect(after.steps).toBe(d.sourceSteps + fallsAt);
  });

  test('with the warning off, the same sample is an ordinary miniature again', async () => {
    const a = await suite.open();
    await pause(a);
    let found: { u: number; v: number } | null = null;
    for (const u of [0.3, 0.7, 0.2, 0.8, 0.1, 0.9]) {
      await moveToInput(a, u, 0.5, 2);
      const got = await settled(a);
      const f = got.predictions.find((p) => p.falling);
      if (f) {
        found = { u: f.u, v: f.v };
        break;
      }
    }
    expect(found).not.toBeNull();
    await (await panelControl(a, 'Warn of falls within')).fill('0');
    const s = await settled(a, (x) => x.verdictSeconds === 0.35);
    const same = s.predictions.find((p) => p.u === found!.u && p.v === found!.v)!;
    expect(same.falling).toBe(false);
    expect(same.failed).toBe(false);
    expect(same.drawn).toBe(true);
  });

  test('a culled sample leaves a red ✕ where its miniature would stand', async () => {
    const a = await suite.open();
    await a.page.keyboard.press('c');
    await pause(a);
    // the biped leaning far back: with a 1 s look-ahead its left neighbours fall within it
    await moveToInput(a, 0.25, 0.75, 3);
    for (let k = 0; k < 13; k++) await a.page.mouse.wheel(0, -100);
    const s = await settled(a, (x) => x.character === 'biped' && x.lookahead === 1 && x.predictions.some((p) => p.failed));
    const culled = s.predictions.filter((p) => p.failed);
    expect(culled.length).toBeGreaterThan(0);
    for (const p of culled) {
      expect(p.drawn).toBe(false);
      expect(p.culledMark).not.toBeNull();
      expect(await pixelsNear(a, [p.culledMark!], 4, 'red')).toBeGreaterThan(4);
    }
    // the samples that stand have no mark
    expect(s.predictions.filter((p) => !p.failed).every((p) => p.culledMark === null)).toBe(true);
    await a.page.screenshot({ path: screenshotPath('glimpse-verdict-culled.png') });
  });

  test('each miniature carries its motion arrow: near-white pixels along it, gone when the cue is off', async () => {
    const a = await suite.open();
    // Luxo crouched, then flicked up: a tenth of a second ahead every future is moving
    await manualClock(a);
    await moveToInput(a, 0.5, 0.1, 6);
    await inputReaches(a, 0.5, 0.1);
    await advance(a, { seconds: 0.5 });
    await moveToInput(a, 0.5, 0.85, 2);
    await inputReaches(a, 0.5, 0.85);
    await advance(a, { seconds: 0.03 });
    await pause(a);
    for (let k = 0; k < 5; k++) await a.page.mouse.wheel(0, 100);
    const s = await settled(a, (x) => x.lookahead === 0.1);
    const moving = s.predictions.filter((p) => p.drawn && p.motion && Math.hypot(p.motion.to.x - p.motion.from.x, p.motion.to.y - p.motion.from.y) > 10);
    expect(moving.length).toBeGreaterThan(0);
    // points along the shaft, clear of the figure's centre where the arrow starts
    const along = moving.flatMap((p) => [0.55, 0.7, 0.85].map((t) => ({ x: p.motion!.from.x + t * (p.motion!.to.x - p.motion!.from.x), y: p.motion!.from.y + t * (p.motion!.to.y - p.motion!.from.y) })));
    const on = await pixelsNear(a, along, 1.5, 'white');
    expect(on).toBeGreaterThan(along.length);
    await a.page.screenshot({ path: screenshotPath('glimpse-verdict-motion.png') });
    await (await panelControl(a, 'Motion arrows')).click();
    const off = await settled(a, (x) => x.predictions.every((p) => p.motion === null));
    expect(off.generation).toBe(s.generation);
    expect(await pixelsNear(a, along, 1.5, 'white')).toBe(0);
  });
});
