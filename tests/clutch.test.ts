// The clutch: the pointer steers only in the input square; anywhere else the input holds, and
// taking it back (a pick-up, a click, a finger's drag) never jumps it.
import { describe, expect, test } from 'vitest';
import { Clutch, LETGO_PX, PICKUP_PX, REACH_PX, runStart, segmentDistance } from '../web/core/clutch';
import type { Input } from '../web/core/input';

const SQ = { x: 600, y: 100, size: 400 };

function rig(start: Input = { u: 0.5, v: 0.5 }) {
  const s = { input: { ...start }, generation: 1, held: false, sets: 0 };
  const clutch = new Clutch({
    input: () => ({ ...s.input }),
    setInput: (u, v) => ((s.input = { u, v }), s.sets++),
    generation: () => s.generation,
    square: () => SQ,
    held: () => s.held,
  });
  return { s, clutch };
}

const px = (u: number, v: number) => ({ x: SQ.x + u * SQ.size, y: SQ.y + (1 - v) * SQ.size });

describe('clutch, mouse', () => {
  test('entering the square away from the held input moves nothing', () => {
    const { s, clutch } = rig();
    // from the left edge of the window into the square's lower left, as a newcomer arrives
    for (let x = 0; x <= SQ.x + 80; x += 20) clutch.move({ x, y: SQ.y + 350 }, 'mouse');
    expect(s.sets).toBe(0);
    expect(s.input).toEqual({ u: 0.5, v: 0.5 });
    expect(clutch.view().grip).toBeNull();
  });

  test('passing over the held input picks it up, even in one fast move; then the pointer steers', () => {
    const { s, clutch } = rig();
    clutch.move(px(0.1, 0.5), 'mouse');
    // one event from left of the ring to right of it: the path crossed it
    clutch.move(px(0.52, 0.5), 'mouse');
    expect(clutch.view().grip).toBe('pointer');
    expect(s.input.u).toBeCloseTo(0.52, 9);
    // the jump on pick-up is the pick-up radius at most
    expect(Math.abs(s.input.u - 0.5) * SQ.size).toBeLessThanOrEqual(PICKUP_PX);
    clutch.move(px(0.8, 0.9), 'mouse');
    expect(s.input).toEqual({ u: expect.closeTo(0.8, 9), v: expect.closeTo(0.9, 9) });
    expect(clutch.cursor()).toEqual(px(0.8, 0.9));
  });

  test('a reach for a control is undone: the input goes back to where the straight run towards it began, and holds', () => {
    const { s, clutch } = rig();
    clutch.down(px(0.3, 0.5), 'mouse');
    // a little performing, then a turn and a straight run out of the right edge towards the panel
    clutch.move(px(0.35, 0.55), 'mouse');
    clutch.move(px(0.4, 0.5), 'mouse');
    for (let k = 1; k <= 20; k++) clutch.move({ x: px(0.4, 0.5).x + k * 40, y: px(0.4, 0.5).y - k * 12 }, 'mouse');
    expect(clutch.view().grip).toBeNull();
    expect(s.input).toEqual({ u: expect.closeTo(0.4, 9), v: expect.closeTo(0.5, 9) });
    expect(clutch.cursor()).toBeNull();
  });

  test('an overshoot past the edge holds there, and steers again on the way back; it is not a reach', () => {
    const { s, clutch } = rig();
    clutch.down(px(0.5, 0.2), 'mouse');
    // a flick up, past the top by less than a reach
    for (let k = 1; k <= 6; k++) clutch.move({ x: px(0.5, 0).x, y: px(0.5, 0.2).y - k * ((0.8 * SQ.size + LETGO_PX + 30) / 6) }, 'mouse');
    expect(clutch.view().grip).toBe('pointer');
    expect(s.input.v).toBe(1);
    // and back in: it steers from there
    clutch.move(px(0.5, 0.7), 'mouse');
    expect(s.input).toEqual({ u: expect.closeTo(0.5, 9), v: expect.closeTo(0.7, 9) });
    expect(REACH_PX).toBeGreaterThan(LETGO_PX + 30);
  });

  test('runStart finds where the last straight run began', () => {
    const path = [{ x: 0, y: 0 }, { x: 10, y: 10 }, { x: 20, y: 10 }, { x: 30, y: 10 }, { x: 40, y: 10 }];
    expect(runStart(path)).toBe(1);
    expect(runStart([{ x: 0, y: 0 }, { x: 10, y: 0 }, { x: 20, y: 0 }])).toBe(0);
    expect(runStart([{ x: 0, y: 0 }])).toBe(0);
  });

  test('a click in the square jumps there; a click outside does nothing', () => {
    const { s, clutch } = rig();
    clutch.down({ x: 20, y: 20 }, 'mouse');
    expect(s.sets).toBe(0);
    clutch.down(px(0.25, 0.75), 'mouse');
    expect(clutch.view().grip).toBe('pointer');
    expect(s.input).toEqual({ u: expect.closeTo(0.25, 9), v: expect.closeTo(0.75, 9) });
  });

  test('the pointer leaving the stage or the window losing focus lets go', () => {
    const { clutch } = rig();
    clutch.down(px(0.5, 0.5), 'mouse');
    clutch.leave();
    expect(clutch.view().grip).toBeNull();
  });

  test('a reset (a new generation) lets go, and the ring is where the input now is', () => {
    const { s, clutch } = rig();
    clutch.down(px(0.2, 0.2), 'mouse');
    s.generation++;
    s.input = { u: 0.5, v: 1 };
    expect(clutch.view()).toEqual({ grip: null, at: px(0.5, 1), takeBy: 'pickup' });
    const sets = s.sets;
    clutch.move(px(0.3, 0.3), 'mouse');
    expect(s.sets).toBe(sets);
  });

  test('while something else holds the input, the pointer only looks', () => {
    const { s, clutch } = rig();
    s.held = true;
    clutch.down(px(0.3, 0.3), 'mouse');
    clutch.move(px(0.5, 0.5), 'mouse');
    expect(s.sets).toBe(0);
  });
});

describe('clutch, touch', () => {
  test('touching down anywhere takes hold without moving the input; the input follows the finger from there', () => {
    const { s, clutch } = rig({ u: 0.5, v: 1 });
    clutch.down(px(0.1, 0.2), 'touch');
    expect(clutch.view().grip).toBe('drag');
    expect(s.sets).toBe(0);
    clutch.move({ x: px(0.1, 0.2).x + 0.1 * SQ.size, y: px(0.1, 0.2).y + 0.3 * SQ.size }, 'touch');
    expect(s.input).toEqual({ u: expect.closeTo(0.6, 9), v: expect.closeTo(0.7, 9) });
    // dragging past the edge clamps
    clutch.move({ x: 5000, y: -5000 }, 'touch');
    expect(s.input).toEqual({ u: 1, v: 1 });
    // the samples centre on the input, not under the finger
    expect(clutch.cursor()).toBeNull();
  });

  test('lifting the finger lets go; the next touch carries on from the held input', () => {
    const { s, clutch } = rig({ u: 0.5, v: 0.5 });
    clutch.down({ x: 700, y: 300 }, 'touch');
    clutch.move({ x: 740, y: 300 }, 'touch');
    clutch.up('touch');
    expect(clutch.view().grip).toBeNull();
    const held = { ...s.input };
    clutch.down({ x: 100, y: 100 }, 'touch');
    clutch.move({ x: 100, y: 140 }, 'touch');
    expect(s.input.u).toBeCloseTo(held.u, 9);
    expect(s.input.v).toBeCloseTo(held.v - 40 / SQ.size, 9);
  });
});

test('segmentDistance', () => {
  expect(segmentDistance({ x: 5, y: 3 }, { x: 0, y: 0 }, { x: 10, y: 0 })).toBe(3);
  expect(segmentDistance({ x: -4, y: 3 }, { x: 0, y: 0 }, { x: 10, y: 0 })).toBe(5);
  expect(segmentDistance({ x: 1, y: 1 }, { x: 1, y: 1 }, { x: 1, y: 1 })).toBe(0);
});

describe('clutch, reaching', () => {
  test('a jump straight off the stage from a still pointer changes nothing', () => {
    const { s, clutch } = rig();
    clutch.down(px(0.5, 0.9), 'mouse');
    for (let k = 1; k <= 5; k++) clutch.move(px(0.5, 0.9 - k * 0.1), 'mouse');
    const sets = s.sets;
    // the mouse's next event is already over the panel: the element reports it leaving there
    clutch.leave(true, { x: 1200, y: 300 });
    expect(s.sets).toBe(sets);
    expect(s.input).toEqual({ u: expect.closeTo(0.5, 9), v: expect.closeTo(0.4, 9) });
  });

  test('a flick past the edge that then turns away keeps the flick: only the turn was the reach', () => {
    const { s, clutch } = rig();
    clutch.down(px(0.85, 0.15), 'mouse');
    clutch.move({ x: SQ.x + SQ.size + 20, y: px(0, 0.15).y }, 'mouse');
    expect(s.input.u).toBe(1);
    for (let k = 1; k <= 4; k++) clutch.move({ x: SQ.x + SQ.size + 20 + k * 50, y: px(0, 0.15).y - k * 90 }, 'mouse');
    expect(clutch.view().grip).toBeNull();
    expect(s.input).toEqual({ u: 1, v: expect.closeTo(0.15, 9) });
  });
});
