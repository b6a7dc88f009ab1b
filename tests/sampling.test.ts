// Sample patterns (paper Figure 3), the edge rule, look-ahead stepping and the touch callout.
import { describe, expect, it } from 'vitest';
import {
  DEFAULT_PATTERN, DEFAULT_SPACING_PX, LOOKAHEAD_DEFAULT_S, PATTERNS, clampLookahead, inputToPx, isPatternName, patternOffsets, pxToInput,
  samplesFor, stepLookahead, wheelNotches, type PatternName,
} from '../web/core/sampling';
import { calloutOffset } from '../web/core/callout';

// a play area not at the origin, wider than tall, so u and v scale differently
const area = { x: 100, y: 50, width: 800, height: 600 };
const centre = { x: 500, y: 350 };
const offsets = (p: PatternName) => samplesFor(p, centre, 75, area).map((s) => [s.dx, s.dy]);
const sorted = (xs: number[][]) => xs.map((x) => x.join(',')).sort();

describe('relative patterns', () => {
  it('have the offsets of Figure 3, centre first', () => {
    expect(DEFAULT_PATTERN).toBe('cross5');
    expect(DEFAULT_SPACING_PX).toBe(75);
    const expected: Record<Exclude<PatternName, 'fixed'>, number[][]> = {
      single: [[0, 0]],
      line3h: [[0, 0], [-1, 0], [1, 0]],
      line3v: [[0, 0], [0, -1], [0, 1]],
      cross5: [[0, 0], [-1, 0], [1, 0], [0, -1], [0, 1]],
      x5: [[0, 0], [-1, -1], [1, -1], [-1, 1], [1, 1]],
      grid9: [-1, 0, 1].flatMap((dx) => [-1, 0, 1].map((dy) => [dx, dy])),
    };
    for (const [p, want] of Object.entries(expected) as [Exclude<PatternName, 'fixed'>, number[][]][]) {
      expect(sorted(offsets(p)), p).toEqual(sorted(want));
      expect(offsets(p)[0], p).toEqual([0, 0]);
      expect(sorted(patternOffsets(p).map((o) => [...o])), p).toEqual(sorted(want));
    }
  });

  it('place samples at spacing px from the cursor, dy down the screen', () => {
    for (const spacing of [75, 40]) {
      for (const s of samplesFor('grid9', centre, spacing, area)) {
        expect(s.x).toBe(centre.x + s.dx * spacing);
        expect(s.y).toBe(centre.y + s.dy * spacing);
      }
    }
  });

  it('map px to input with u rightwards and v upwards over the play area', () => {
    const [c, left, right, up, down] = samplesFor('cross5', centre, 75, area);
    expect([c!.u, c!.v]).toEqual([0.5, 0.5]);
    expect(left!.u).toBeCloseTo(0.5 - 75 / 800, 12);
    expect(right!.u).toBeCloseTo(0.5 + 75 / 800, 12);
    expect(up!.dy).toBe(-1);
    expect(up!.v).toBeCloseTo(0.5 + 75 / 600, 12);
    expect(down!.v).toBeCloseTo(0.5 - 75 / 600, 12);
    expect(pxToInput({ x: 100, y: 650 }, area)).toEqual({ u: 0, v: 0 });
    expect(pxToInput({ x: 900, y: 50 }, area)).toEqual({ u: 1, v: 1 });
    expect(inputToPx(0.25, 0.75, area)).toEqual({ x: 300, y: 200 });
  });

  it('drop neighbours outside the input square, keep those exactly on its edge', () => {
    // 40 px from the left edge: the left column falls outside
    const nearLeft = samplesFor('grid9', { x: 140, y: 350 }, 75, area);
    expect(sorted(nearLeft.map((s) => [s.dx, s.dy]))).toEqual(sorted([[0, -1], [0, 0], [0, 1], [1, -1], [1, 0], [1, 1]]));
    // exactly 75 px from the top-right corner: every sample stays, the corner one at (1, 1)
    const corner = samplesFor('x5', { x: 825, y: 125 }, 75, area);
    expect(corner).toHaveLength(5);
    expect(corner.find((s) => s.dx === 1 && s.dy === -1)).toMatchObject({ u: 1, v: 1, x: 900, y: 50 });
    for (const s of samplesFor('grid9', { x: 110, y: 640 }, 75, area)) {
      expect(s.u).toBeGreaterThanOrEqual(0);
      expect(s.v).toBeGreaterThanOrEqual(0);
      // dropping, not clamping: the drawn location is still the sample's own input location
      expect(inputToPx(s.u, s.v, area).x).toBeCloseTo(s.x, 9);
      expect(inputToPx(s.u, s.v, area).y).toBeCloseTo(s.y, 9);
    }
  });

  it('clamp the centre into the play area, as Sim.setInput clamps the main input', () => {
    const out = samplesFor('cross5', { x: 20, y: 900 }, 75, area);
    expect(out[0]).toMatchObject({ dx: 0, dy: 0, x: 100, y: 650, u: 0, v: 0 });
    expect(sorted(out.map((s) => [s.dx, s.dy]))).toEqual(sorted([[0, 0], [1, 0], [0, -1]]));
  });

  it('reject nonsense spacing and return nothing for an unlaid-out area', () => {
    expect(() => samplesFor('cross5', centre, 0, area)).toThrow(/spacing/);
    expect(() => samplesFor('cross5', { x: NaN, y: 0 }, 75, area)).toThrow(/cursor/);
    expect(samplesFor('cross5', centre, 75, { x: 0, y: 0, width: 0, height: 0 })).toEqual([]);
  });
});

describe('fixed grid', () => {
  it('covers [0,1]² evenly, whatever the cursor', () => {
    const a = samplesFor('fixed', { x: 120, y: 60 }, 75, area);
    const b = samplesFor('fixed', { x: 880, y: 600 }, 10, area);
    expect(a).toEqual(b);
    expect(a).toHaveLength(25);
    expect(sorted(a.map((s) => [s.u, s.v]))).toEqual(sorted([0, 0.25, 0.5, 0.75, 1].flatMap((u) => [0, 0.25, 0.5, 0.75, 1].map((v) => [u, v]))));
    for (const s of a) expect(inputToPx(s.u, s.v, area)).toEqual({ x: s.x, y: s.y });
    expect(samplesFor('fixed', centre, 75, area, { fixedSize: 4 })).toHaveLength(16);
    expect(() => samplesFor('fixed', centre, 75, area, { fixedSize: 1 })).toThrow(/fixed grid/);
  });

  it('is one of the named patterns', () => {
    expect(PATTERNS).toEqual(['cross5', 'grid9', 'line3h', 'line3v', 'x5', 'single', 'fixed']);
    expect(isPatternName('x5')).toBe(true);
    expect(isPatternName('cross')).toBe(false);
  });
});

describe('look-ahead', () => {
  it('defaults to 0.35 s and stays within 0.1–1.0 s', () => {
    expect(LOOKAHEAD_DEFAULT_S).toBe(0.35);
    expect(clampLookahead(5)).toBe(1);
    expect(clampLookahead(0.01)).toBe(0.1);
    expect(clampLookahead(NaN)).toBe(0.35);
  });

  it('steps 0.05 s per wheel notch without drifting', () => {
    expect(stepLookahead(0.35, 1)).toBe(0.4);
    expect(stepLookahead(0.35, -2)).toBe(0.25);
    let s = 0.35;
    for (let i = 0; i < 13; i++) s = stepLookahead(s, 1);
    expect(s).toBe(1);
    for (let i = 0; i < 18; i++) s = stepLookahead(s, -1);
    expect(s).toBe(0.1);
  });

  it('reads wheel deltas as notches, up = further ahead', () => {
    expect(wheelNotches(-100, 0)).toBe(1);
    expect(wheelNotches(3, 1)).toBe(-1);
    expect(stepLookahead(0.35, wheelNotches(-4, 0))).toBe(0.352);
  });
});

describe('callout', () => {
  it('leaves the miniatures on their inputs for a finger (it drags from wherever it touched), a mouse and, by default, a pen', () => {
    expect(calloutOffset('touch')).toEqual({ dx: 0, dy: 0 });
    expect(calloutOffset('touch', { pen: true })).toEqual({ dx: 0, dy: 0 });
    expect(calloutOffset('mouse')).toEqual({ dx: 0, dy: 0 });
    expect(calloutOffset('mouse', { pen: true })).toEqual({ dx: 0, dy: 0 });
    expect(calloutOffset('pen')).toEqual({ dx: 0, dy: 0 });
  });

  it('lifts them above a pen when asked, by 40 px or the distance given', () => {
    expect(calloutOffset('pen', { pen: true })).toEqual({ dx: 0, dy: -40 });
    expect(calloutOffset('pen', { pen: true, penLiftPx: 64 })).toEqual({ dx: 0, dy: -64 });
  });
});
