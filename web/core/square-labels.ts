// Where the input square's direction labels stand ("↑ stretch", "← lean back", …): up at the top
// edge's middle, the rest along the bottom edge, each slid along its edge off what the predictions
// drew. The miniatures are drawn over the labels, and at the paper's 75 px spacing a phone's
// 170–270 px square puts the cross's top and bottom cells on the up and down labels whenever the
// input rests mid-square: a first-time performer then read no word of what up does. Pure; the
// presenter measures the words and draws them where this says.
import type { Square } from './input';
import type { MiniatureLayout } from './predictions/miniature-layout';
import { grow, type Box } from './predictions/screen-box';

/** px between a label and the square's edge */
export const LABEL_MARGIN = 6;
/** px from one bottom line of labels to the next */
export const LABEL_LINE = 14;
/** the height of a label's line of text at 11 px, px */
const LABEL_H = 13;
/** px kept between two labels on one line */
const LABEL_GAP = 12;
/** lines inwards from its edge a label may move to when its own line has no free place */
const INWARD_LINES = 2;
/** px kept between a label and anything it slides off (its halo is 1.5 px) */
const CLEARANCE = 3;

/** Where the left and right meanings' labels go, in lines above the square's bottom line. */
export interface AxisLabelLines {
  left: number;
  right: number;
}

/**
 * The left and right meanings' labels run along the bottom edge, like a chart's x axis, with
 * the down meaning centred between them: at the side edges' middles they sat in line with the
 * cross's side samples whenever the input rested mid-height, and a phone's narrow square let the
 * miniatures cover them. All three on the bottom line where they fit with `gap` between them, else
 * the sides a line above it, else (a narrow square, long words) the left one above the right one.
 * Widths and `room` (the square's inner width) in px.
 */
export function axisLabelLines(widths: { left: number; right: number; down: number }, room: number, gap: number): AxisLabelLines {
  const half = room / 2;
  if (Math.max(widths.left, widths.right) + gap + widths.down / 2 <= half) return { left: 0, right: 0 };
  if (widths.left + gap + widths.right <= room) return { left: 1, right: 1 };
  return { left: 2, right: 1 };
}

export type LabelName = 'up' | 'left' | 'right' | 'down';
/** which way a label last slid off its place: −1 left, 0 not at all, 1 right */
export type Side = -1 | 0 | 1;

/**
 * The left edge x in [lo, hi] nearest `want` at which a span `w` wide meets none of the `blocked`
 * x-intervals, null when there is none. Off `want`, a candidate on `side` wins over a nearer one
 * on the other, so a label pushed aside stays on its side while the cell that pushed it moves
 * past its place, instead of jumping across it; with side 0, the nearer. The free places' ends
 * are the blocked intervals' ends, so those and `want` are the only candidates.
 */
export function slideClear(want: number, w: number, lo: number, hi: number, blocked: readonly (readonly [number, number])[], side: Side): { x: number; side: Side } | null {
  const free = (x: number) => x >= lo - 1e-9 && x <= hi + 1e-9 && blocked.every(([a, b]) => x + w <= a || x >= b);
  const at = Math.min(Math.max(want, lo), hi);
  if (free(at)) return { x: at, side: 0 };
  const candidates = blocked.flatMap(([a, b]) => [a - w, b]).filter(free);
  if (candidates.length === 0) return null;
  const rank = (x: number) => Math.abs(x - at) + (side !== 0 && Math.sign(x - at) !== side ? 1e6 : 0);
  const x = candidates.reduce((best, c) => (rank(c) < rank(best) ? c : best));
  return { x, side: x < at ? -1 : 1 };
}

/** What the labels keep clear of in a set's layout: every figure, its bit of ground, each pair's backing and each culled ✕. */
export function layoutObstacles(l: MiniatureLayout): Box[] {
  const ground = (i: MiniatureLayout['items'][number]) => ({ x: i.ground.x0, y: i.ground.y - 1, w: i.ground.x1 - i.ground.x0, h: 2 });
  return [
    ...[...l.items, ...l.alternates].flatMap((i) => [i.box, ground(i)]),
    ...l.groups,
    ...l.culled.map((c) => ({ x: c.at.x - 5, y: c.at.y - 5, w: 10, h: 10 })),
  ];
}

/** px each way from an input's point that its mark reaches: the crosshair, the held ring (r 13), automatic control's dot */
const MARK_REACH = 14;

/** What the labels keep clear of around the input's marks at these points. */
export function markBoxes(points: readonly { x: number; y: number }[]): Box[] {
  return points.map((c) => ({ x: c.x - MARK_REACH, y: c.y - MARK_REACH, w: 2 * MARK_REACH, h: 2 * MARK_REACH }));
}

/**
 * Places the four labels, remembering for each where it stood last and which way it last slid
 * (see `slideClear`). One instance per view, as that memory is the view's.
 */
export class SquareLabels {
  private readonly sides: Record<LabelName, Side> = { up: 0, left: 0, right: 0, down: 0 };
  /** where each label stood off its home last time: its line inwards, and x from the square's left edge */
  private readonly last: Record<LabelName, { k: number; dx: number } | null> = { up: null, left: null, right: null, down: null };

  /**
   * Each label's box, from its widths (px at the drawn font) and what it must keep clear of. The
   * up label first, then the sides at their corners, then down between them, each kept clear of
   * those placed before it, a side's label within its half. A label off its home stays where it
   * stood last while that is clear; else it slides along its line; with no free place there,
   * along the next line inwards (a line under the top edge, a line over the bottom one: a cell
   * standing on the point nearest the edge covers the edge's line with its feet only), then the
   * one after. A label with no free place on any of them stays where it would stand.
   */
  place(sq: Square, widths: Record<LabelName, number>, avoid: readonly Box[]): Record<LabelName, Box> {
    const m = LABEL_MARGIN;
    const [lo, hi] = [sq.x + m, sq.x + sq.size - m];
    const bottom = sq.y + sq.size - m;
    const lines = axisLabelLines(widths, sq.size - 2 * m, LABEL_GAP);
    const line = (n: number) => bottom - n * LABEL_LINE - LABEL_H;
    const wanted: Record<LabelName, Box> = {
      up: { x: sq.x + sq.size / 2 - widths.up / 2, y: sq.y + m, w: widths.up, h: LABEL_H },
      left: { x: lo, y: line(lines.left), w: widths.left, h: LABEL_H },
      right: { x: hi - widths.right, y: line(lines.right), w: widths.right, h: LABEL_H },
      down: { x: sq.x + sq.size / 2 - widths.down / 2, y: line(0), w: widths.down, h: LABEL_H },
    };
    // where each label's left edge may go: a side's label stays in its half of the square (past
    // the middle it would read as the other side's), up and down anywhere along their edge
    const mid = sq.x + sq.size / 2;
    const range: Record<LabelName, readonly [number, number]> = {
      up: [lo, hi - widths.up],
      left: [lo, Math.max(lo, mid - widths.left)],
      right: [Math.min(hi - widths.right, mid), hi - widths.right],
      down: [lo, hi - widths.down],
    };
    const obstacles = avoid.map((b) => grow(b, CLEARANCE));
    const placed: Box[] = [];
    const out = {} as Record<LabelName, Box>;
    for (const name of ['up', 'left', 'right', 'down'] as const) {
      const b = wanted[name];
      const inwards = name === 'up' ? LABEL_LINE : -LABEL_LINE;
      // the labels placed so far keep a gap to either side, not above and below: the lines are a line apart
      const others = [...obstacles, ...placed.map((p) => ({ ...p, x: p.x - LABEL_GAP / 2, w: p.w + LABEL_GAP }))];
      const [from, to] = range[name];
      const blockedOn = (y: number) => others.filter((o) => o.y < y + b.h && o.y + o.h > y).map((o) => [o.x, o.x + o.w] as const);
      const clear = (x: number, y: number) => x >= from - 1e-9 && x <= to + 1e-9 && slideClear(x, b.w, x, x, blockedOn(y), 0) !== null;
      // home when it is clear; else where it stood last frame while that is clear, so a label
      // beside a figure whose box changes a little each frame keeps still; else the nearest place
      let at: { k: number; x: number; side: Side } | null = clear(b.x, b.y) ? { k: 0, x: b.x, side: 0 } : null;
      const last = this.last[name];
      if (!at && last && clear(sq.x + last.dx, b.y + last.k * inwards)) at = { k: last.k, x: sq.x + last.dx, side: this.sides[name] };
      for (let k = 0; !at && k <= INWARD_LINES; k++) {
        const slid = slideClear(b.x, b.w, from, to, blockedOn(b.y + k * inwards), k === 0 ? this.sides[name] : 0);
        if (slid) at = { k, x: slid.x, side: k === 0 ? slid.side : 0 };
      }
      const box = at ? { ...b, x: at.x, y: b.y + at.k * inwards } : b;
      this.sides[name] = at?.side ?? 0;
      this.last[name] = at && (at.k !== 0 || at.x !== b.x) ? { k: at.k, dx: at.x - sq.x } : null;
      out[name] = box;
      placed.push(box);
    }
    return out;
  }
}
