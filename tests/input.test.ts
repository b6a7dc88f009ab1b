import { describe, expect, test } from 'vitest';
import { axisLabelLines, inputToPoint, pointToInput, type AxisLabelLines } from '../web/core/input';

describe('pointToInput', () => {
  const sq = { x: 100, y: 50, size: 400 };

  test('bottom-left is (0, 0), top-right is (1, 1): v grows upwards', () => {
    expect(pointToInput(100, 450, sq)).toEqual({ u: 0, v: 0 });
    expect(pointToInput(500, 50, sq)).toEqual({ u: 1, v: 1 });
    expect(pointToInput(300, 250, sq)).toEqual({ u: 0.5, v: 0.5 });
    expect(pointToInput(200, 350, sq)).toEqual({ u: 0.25, v: 0.25 });
  });

  test('points outside the square clamp to its edge', () => {
    expect(pointToInput(-1000, 2000, sq)).toEqual({ u: 0, v: 0 });
    expect(pointToInput(9000, -9000, sq)).toEqual({ u: 1, v: 1 });
    expect(pointToInput(300, -5, sq)).toEqual({ u: 0.5, v: 1 });
  });

  test('inputToPoint is its inverse inside the square', () => {
    for (const u of [0, 0.1, 0.5, 0.93, 1]) {
      for (const v of [0, 0.27, 0.5, 1]) {
        const p = inputToPoint({ u, v }, sq);
        const back = pointToInput(p.x, p.y, sq);
        expect(back.u).toBeCloseTo(u, 12);
        expect(back.v).toBeCloseTo(v, 12);
      }
    }
  });
});

describe('axisLabelLines: the left and right meanings along the bottom edge, never on each other', () => {
  const gap = 12;
  /** each label's span on its line, the left one from 0, the right one to `room`, down centred */
  const spans = (w: { left: number; right: number; down: number }, room: number, at: AxisLabelLines) => [
    { line: at.left, from: 0, to: w.left },
    { line: at.right, from: room - w.right, to: room },
    { line: 0, from: room / 2 - w.down / 2, to: room / 2 + w.down / 2 },
  ];
  const clear = (w: { left: number; right: number; down: number }, room: number, at: AxisLabelLines) => {
    const s = spans(w, room, at);
    return s.every((a, i) => s.every((b, j) => i === j || a.line !== b.line || a.to + gap <= b.from || b.to + gap <= a.from));
  };
  const lines = (at: AxisLabelLines) => at.left + at.right;

  test('a phone-wide square keeps the short words on the bottom line, beside the down meaning', () => {
    // "← lean back", "lean forward →", "↓ crouch" at 11 px in a 330 px square
    expect(axisLabelLines({ left: 62, right: 80, down: 45 }, 318, gap)).toEqual({ left: 0, right: 0 });
  });

  test('longer words lift both sides a line; words too long to share a line stack, the left one above', () => {
    expect(axisLabelLines({ left: 100, right: 115, down: 80 }, 318, gap)).toEqual({ left: 1, right: 1 });
    expect(axisLabelLines({ left: 100, right: 115, down: 80 }, 199, gap)).toEqual({ left: 2, right: 1 });
  });

  test('over a range of widths and squares: no two labels on one line meet, and none sits higher than it must', () => {
    const options: AxisLabelLines[] = [{ left: 0, right: 0 }, { left: 1, right: 1 }, { left: 2, right: 1 }];
    for (const room of [120, 199, 260, 318, 420]) {
      for (const left of [20, 60, 100, 140]) {
        for (const right of [20, 80, 115, 160]) {
          for (const down of [30, 80, 120]) {
            const w = { left, right, down };
            const at = axisLabelLines(w, room, gap);
            expect(clear(w, room, at), JSON.stringify({ w, room, at })).toBe(true);
            const lower = options.filter((o) => lines(o) < lines(at) && clear(w, room, o));
            expect(lower, JSON.stringify({ w, room, at })).toEqual([]);
          }
        }
      }
    }
  });
});
