// Where the miniatures go: on their inputs (through the current square), lifted for touch, scaled
// from the spacing, culled or ordered by verdict.
import { describe, expect, test } from 'vitest';
import { layoutMiniatures, MINIATURE_HEIGHT_SHARE, miniatureScale } from '../web/core/predictions/miniature-layout';
import type { Prediction, RolloutResult, Verdict } from '../web/core/predictions/predictions';

const square = { x: 100, y: 50, size: 400 };
const result: RolloutResult = { stepsTaken: 1, failed: false, good: false, frames: 0, links: 1, strobe: new Float64Array(0), final: new Float64Array(3), seconds: 0.35, hash: 'h', ms: 1 };

function prediction(u: number, v: number, verdict: Verdict): Prediction {
  const failed = verdict === 'failed';
  return { dx: 0, dy: 0, x: 0, y: 0, u, v, generation: 4, verdict, failed, highlighted: verdict === 'good', result: verdict === 'missing' ? null : result };
}

const base = { square, spacing: 75, standingHeight: 0.4, mainRootX: 1.5, offset: { dx: 0, dy: 0 }, showFailed: false };

describe('miniature layout', () => {
  test('a standing miniature is 0.65 × spacing tall: under 0.8 × spacing, neighbours clear', () => {
    expect(MINIATURE_HEIGHT_SHARE).toBeLessThanOrEqual(0.8);
    expect(miniatureScale(75, 0.4) * 0.4).toBeCloseTo(0.65 * 75, 9);
    expect(layoutMiniatures([], { ...base, spacing: 150 }).scale * 0.4).toBeCloseTo(0.65 * 150, 9);
  });

  test('each stands on its input point in the current square; the main character\'s root x maps there', () => {
    const l = layoutMiniatures([prediction(0.25, 0.75, 'ordinary'), prediction(1, 0, 'good')], base);
    expect(l.originX).toBe(1.5);
    expect(l.lifted).toBe(false);
    expect(l.items.map((i) => [i.input, i.anchor])).toEqual([
      [{ x: 200, y: 150 }, { x: 200, y: 150 }],
      [{ x: 500, y: 450 }, { x: 500, y: 450 }],
    ]);
  });

  test('failed ones are culled unless shown faint; timed-out ones are never drawn; good ones on top', () => {
    const set = [prediction(0.5, 0.5, 'good'), prediction(0.3, 0.5, 'failed'), prediction(0.7, 0.5, 'ordinary'), prediction(0.5, 0.7, 'missing')];
    expect(layoutMiniatures(set, base).items.map((i) => i.look)).toEqual(['ordinary', 'good']);
    expect(layoutMiniatures(set, { ...base, showFailed: true }).items.map((i) => i.look)).toEqual(['failed', 'ordinary', 'good']);
  });

  test('for touch the miniatures are lifted while the inputs stay under the finger', () => {
    const l = layoutMiniatures([prediction(0.5, 0.5, 'ordinary')], { ...base, offset: { dx: 0, dy: -90 } });
    expect(l.lifted).toBe(true);
    expect(l.items[0]!.input).toEqual({ x: 300, y: 250 });
    expect(l.items[0]!.anchor).toEqual({ x: 300, y: 160 });
  });

  test('a second set (the mode-change previews) is smaller and stands beside its inputs; not "lifted"', () => {
    const set = [prediction(0.5, 0.5, 'ordinary')];
    const main = layoutMiniatures(set, base);
    const alt = layoutMiniatures(set, { ...base, shrink: 0.55, beside: { dx: 31.5, dy: 0 } });
    expect(alt.scale).toBeCloseTo(main.scale * 0.55, 12);
    expect(alt.lifted).toBe(false);
    expect(alt.items[0]!.input).toEqual({ x: 300, y: 250 });
    expect(alt.items[0]!.anchor).toEqual({ x: 331.5, y: 250 });
    // on a touch screen both moves add up, and the set counts as lifted
    const touch = layoutMiniatures(set, { ...base, offset: { dx: 0, dy: -90 }, shrink: 0.55, beside: { dx: 31.5, dy: 0 } });
    expect(touch.lifted).toBe(true);
    expect(touch.items[0]!.anchor).toEqual({ x: 331.5, y: 160 });
  });
});
