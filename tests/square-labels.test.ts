import fc from 'fast-check';
import { describe, expect, test } from 'vitest';
import type { Box } from '../web/core/predictions/screen-box';
import { axisLabelLines, LABEL_LINE, LABEL_MARGIN, slideClear, SquareLabels, type AxisLabelLines, type LabelName } from '../web/core/square-labels';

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

const meets = (a: Box, b: Box, by = 0) => a.x < b.x + b.w + by && a.x + a.w + by > b.x && a.y < b.y + b.h + by && a.y + a.h + by > b.y;
const NAMES: readonly LabelName[] = ['up', 'left', 'right', 'down'];

describe('slideClear: a label slid along its line to the nearest free place', () => {
  test('a free place stays; a blocked one moves to the nearer end of what blocks it; nothing free is null', () => {
    expect(slideClear(40, 20, 0, 80, [[70, 90]], 0)).toEqual({ x: 40, side: 0 });
    expect(slideClear(40, 20, 0, 80, [[45, 70]], 0)).toEqual({ x: 25, side: -1 });
    expect(slideClear(40, 20, 0, 80, [[30, 50]], 0)).toEqual({ x: 50, side: 1 });
    expect(slideClear(40, 20, 0, 80, [[0, 35], [38, 100]], 0)).toBeNull();
    // lo and hi bound its left edge: the free place left of the block is too narrow
    expect(slideClear(10, 20, 0, 80, [[15, 40]], 0)).toEqual({ x: 40, side: 1 });
  });

  test('pushed aside, it keeps to its side while that side has room, so it does not jump across the block', () => {
    // the block's left end is nearer, but the label was pushed right last frame
    expect(slideClear(40, 20, 0, 80, [[45, 70]], 1)).toEqual({ x: 70, side: 1 });
    // no room on its side any more: the other side
    expect(slideClear(40, 20, 0, 80, [[30, 95]], 1)).toEqual({ x: 10, side: -1 });
  });

  test('over random blocks: the answer is free, and no free place on the line is nearer (on the same side first)', () => {
    fc.assert(
      fc.property(
        fc.double({ min: 0, max: 80, noNaN: true }),
        fc.array(fc.tuple(fc.double({ min: -10, max: 110, noNaN: true }), fc.double({ min: 1, max: 40, noNaN: true })), { maxLength: 5 }),
        fc.constantFrom<-1 | 0 | 1>(-1, 0, 1),
        (want, raw, side) => {
          const blocked = raw.map(([a, w]) => [a, a + w] as const);
          const free = (x: number) => x >= 0 && x <= 80 && blocked.every(([a, b]) => x + 20 <= a || x >= b);
          const got = slideClear(want, 20, 0, 80, blocked, side);
          const frees: number[] = [];
          for (let x = 0; x <= 80; x += 0.25) if (free(x)) frees.push(x);
          if (got === null) return frees.length === 0;
          if (!free(got.x)) return false;
          if (free(want)) return got.x === want && got.side === 0;
          const onSide = side === 0 ? frees : frees.filter((x) => Math.sign(x - want) === side);
          const pool = onSide.length > 0 ? onSide : frees;
          return pool.every((x) => Math.abs(x - want) >= Math.abs(got.x - want) - 1e-9);
        },
      ),
    );
  });
});

describe('SquareLabels: the direction labels slide off the predictions on their edge', () => {
  const widths = { up: 62, left: 66, right: 88, down: 52 };

  test('with nothing in the way, up hangs from the top edge\'s middle and the rest stand along the bottom edge', () => {
    const sq = { x: 100, y: 50, size: 400 };
    const at = new SquareLabels().place(sq, widths, []);
    const bottom = sq.y + sq.size - LABEL_MARGIN;
    expect(at.up.x + at.up.w / 2).toBeCloseTo(sq.x + sq.size / 2, 9);
    expect(at.up.y).toBe(sq.y + LABEL_MARGIN);
    expect(at.left.x).toBe(sq.x + LABEL_MARGIN);
    expect(at.right.x + at.right.w).toBe(sq.x + sq.size - LABEL_MARGIN);
    expect(at.down.x + at.down.w / 2).toBeCloseTo(sq.x + sq.size / 2, 9);
    for (const name of ['left', 'right', 'down'] as const) expect(at[name].y + at[name].h, name).toBe(bottom);
  });

  test('a phone\'s 176 px square with the cross at rest mid-square: up and down slide off the top and bottom figures, inside the square, on their lines', () => {
    const sq = { x: 72, y: 300, size: 176 };
    const c = { x: sq.x + sq.size / 2, y: sq.y + sq.size / 2 };
    // each sample's figure at the paper's 75 px spacing, standing on its point
    const figure = (dx: number, dy: number): Box => ({ x: c.x + dx * 75 - 22, y: c.y + dy * 75 - 60, w: 44, h: 60 });
    const figures = [figure(0, 0), figure(-1, 0), figure(1, 0), figure(0, -1), figure(0, 1)];
    const words = { up: 50, left: 58, right: 74, down: 46 };
    const free = new SquareLabels().place(sq, words, []);
    expect(figures.some((b) => meets(b, free.up)) && figures.some((b) => meets(b, free.down)), 'the figures cover both where nothing is avoided').toBe(true);
    const at = new SquareLabels().place(sq, words, figures);
    for (const name of ['up', 'down'] as const) {
      expect(figures.filter((b) => meets(b, at[name])), name).toEqual([]);
      expect(at[name].x, name).toBeGreaterThanOrEqual(sq.x + LABEL_MARGIN);
      expect(at[name].x + at[name].w, name).toBeLessThanOrEqual(sq.x + sq.size - LABEL_MARGIN + 1e-9);
      expect(at[name].y, `${name} keeps its line`).toBe(free[name].y);
    }
  });

  test('with no free place on its line, a label takes the next line inwards; with none on any, it stays', () => {
    const sq = { x: 0, y: 0, size: 300 };
    const free = new SquareLabels().place(sq, widths, []);
    // a band across the top edge's line, and one across the bottom line
    const at = new SquareLabels().place(sq, widths, [{ x: 0, y: 0, w: 300, h: 12 }, { x: 0, y: 288, w: 300, h: 12 }]);
    expect(at.up).toEqual({ ...free.up, y: free.up.y + LABEL_LINE });
    expect(at.down).toEqual({ ...free.down, y: free.down.y - LABEL_LINE });
    const none = new SquareLabels().place(sq, widths, [{ x: 0, y: 0, w: 300, h: 300 }]);
    expect(none).toEqual(free);
  });

  test('a side\'s label slides only within its half of the square, where it still reads as that side\'s', () => {
    const sq = { x: 0, y: 0, size: 400 };
    const free = new SquareLabels().place(sq, widths, []);
    // two figures on the bottom line from the left corner: the label slides right of them, short of the middle
    const row = [0, 60].map((x): Box => ({ x: x + 10, y: 330, w: 44, h: 60 }));
    const at = new SquareLabels().place(sq, widths, row);
    expect(at.left.x + at.left.w).toBeLessThanOrEqual(200);
    expect(row.filter((b) => meets(b, at.left))).toEqual([]);
    // one more figure and the left half has no room on any line: the label stays in its corner
    const full = new SquareLabels().place(sq, widths, [...row, { x: 130, y: 330, w: 44, h: 60 }]);
    expect(full.left).toEqual(free.left);
    expect(full.down.x).toBeGreaterThan(200 - widths.down / 2);
  });

  test('as the top cell moves across the top edge, the up label it pushed stays on one side of it until that side runs out', () => {
    const sq = { x: 0, y: 0, size: 300 };
    const labels = new SquareLabels();
    const xs: number[] = [];
    for (let cx = 150; cx <= 260; cx += 5) {
      const at = labels.place(sq, widths, [{ x: cx - 33, y: -20, w: 66, h: 40 }]);
      xs.push(at.up.x);
      if (at.up.x < cx) expect(at.up.x + at.up.w).toBeLessThanOrEqual(cx - 33);
    }
    // pushed left from the first frame (the cell's centre on the label's), it never jumps to the right
    expect(xs.every((x) => x < 150)).toBe(true);
  });

  test('pushed aside, a label keeps still while its spot stays clear, though the figure beside it changes a little each frame; it goes home once home is clear', () => {
    const sq = { x: 0, y: 0, size: 300 };
    const labels = new SquareLabels();
    const home = labels.place(sq, widths, []).up;
    const figure = (x: number): Box => ({ x, y: -20, w: 50, h: 40 });
    const first = labels.place(sq, widths, [figure(140)]).up;
    expect(first.x).not.toBe(home.x);
    for (const x of [141, 143, 145, 142, 140]) expect(labels.place(sq, widths, [figure(x)]).up).toEqual(first);
    // the figure moves onto its spot: pushed on, to the same side
    const pushed = labels.place(sq, widths, [figure(first.x + 10)]).up;
    expect(Math.sign(pushed.x - home.x)).toBe(Math.sign(first.x - home.x));
    expect(labels.place(sq, widths, [figure(260)]).up).toEqual(home);
  });

  test('over random obstacles: no two labels meet, and each stays put only where none of its lines has a free place', () => {
    const sq = { x: 20, y: 40, size: 240 };
    const box = fc.record({ x: fc.double({ min: 0, max: 280, noNaN: true }), y: fc.double({ min: 20, max: 300, noNaN: true }), w: fc.double({ min: 4, max: 80, noNaN: true }), h: fc.double({ min: 4, max: 80, noNaN: true }) });
    fc.assert(
      fc.property(fc.array(box, { maxLength: 6 }), (avoid) => {
        const want = new SquareLabels().place(sq, widths, []);
        const at = new SquareLabels().place(sq, widths, avoid);
        for (const a of NAMES) for (const b of NAMES) if (a < b && meets(at[a], at[b])) return false;
        const mid = sq.x + sq.size / 2;
        if (at.left.x > Math.max(sq.x + LABEL_MARGIN, mid - at.left.w) || at.right.x < Math.min(sq.x + sq.size - LABEL_MARGIN - at.right.w, mid)) return false;
        return NAMES.every((name) => {
          const l = at[name];
          if (!avoid.some((o) => meets(o, l, 3 - 1e-6))) return true;
          // still on something: it is where it would stand, and no place on its line or the two inwards is clear of the obstacles
          if (l.x !== want[name].x || l.y !== want[name].y) return false;
          // a side's label within its half
          const [lo, hi, mid] = [sq.x + LABEL_MARGIN, sq.x + sq.size - LABEL_MARGIN - l.w, sq.x + sq.size / 2];
          const [from, to] = name === 'left' ? [lo, Math.max(lo, mid - l.w)] : name === 'right' ? [Math.min(hi, mid), hi] : [lo, hi];
          for (const k of [0, 1, 2]) {
            const y = l.y + k * (name === 'up' ? LABEL_LINE : -LABEL_LINE);
            for (let x = from; x <= to; x += 0.5) if (!avoid.some((o) => meets(o, { ...l, x, y }, 3 + 1e-6))) return false;
          }
          return true;
        });
      }),
    );
  });
});
