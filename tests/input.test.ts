import { describe, expect, test } from 'vitest';
import { inputToPoint, pointToInput } from '../web/core/input';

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
