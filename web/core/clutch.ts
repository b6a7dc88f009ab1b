// The clutch between the performer's pointer and the character's input. The input square is the
// only place the pointer steers; everywhere else (reaching for the panel, crossing the HUD,
// leaving the window) the input holds where it was, and coming back never jolts the character:
//
// - a mouse (or a hovering pen) takes the input back by passing over the held input (a pick-up,
//   like a motorised fader's soft takeover), or by a click in the square (a deliberate jump);
// - a mouse that leaves the square on its way to something else has crossed part of the square
//   first: once it is clearly reaching away (well past the edge, or off the stage), the input goes
//   back to where it was when that straight run began, so the reach itself leaves no trace;
// - a finger is the clutch: touching down anywhere takes hold, the input then moves with the
//   finger from where it was held (a drag, so touching down never moves it), lifting lets go.
//
// Pure: the page feeds it pointer events in the stage's CSS px and it sets the session's input.
import { inputToPoint, pointToInput, type Input, type Square } from './input';
import type { Point } from './sampling';

/** How close (px) a mouse must pass to the held input to pick it up: a cursor's width or two. */
export const PICKUP_PX = 14;
/**
 * How far (px) outside the square a mouse may go and still steer: the edges stay reachable with a
 * flick (the input clamps there), while a move towards a control lets go before it gets there.
 */
export const LETGO_PX = 36;
/**
 * Past the edge by this much (px), a mouse is reaching for something, not overshooting a flick:
 * the straight run that took it there is undone.
 */
export const REACH_PX = 110;
/** A run that bends by more than this (radians) was two moves: the reach began at the bend. */
const RUN_BEND = (25 * Math.PI) / 180;
/** Points of the mouse's path kept while it steers, for finding where a reach began. */
const TRAIL = 48;

export interface ClutchHost {
  /** the performer's input as it stands (what holding keeps) */
  input(): Input;
  setInput(u: number, v: number): void;
  /** the session's generation: a reset or another character lets go */
  generation(): number;
  square(): Square;
  /** something else holds the input (the mapping editor, a scripted performer): the pointer only looks */
  held(): boolean;
}

export type Grip =
  /** the pointer is the input (mouse, hovering pen) */
  | 'pointer'
  /** the input follows a finger's displacement from where it touched down */
  | 'drag';

export interface ClutchView {
  /** null: the input is held */
  grip: Grip | null;
  /** where the input is on screen: the ring drawn on the square */
  at: Point;
  /** what would take it: 'pickup' (move onto the ring or click) for a mouse, 'touch' for a finger */
  takeBy: 'pickup' | 'touch';
}

export class Clutch {
  private grip: Grip | null = null;
  private generation = -1;
  /** the mouse's last point on the stage, for the pick-up test along its path; null after it left */
  private last: Point | null = null;
  private drag: { from: Point; base: Input } | null = null;
  private kind = 'mouse';
  /** while the pointer steers: its recent points and the input each gave */
  private trail: { p: Point; input: Input }[] = [];
  /** where the pointer went since it passed the margin (it may still come back) */
  private beyond: Point[] = [];


  constructor(private readonly host: ClutchHost) {}

  /** The pointer moved over the stage, at `p`. */
  move(p: Point, kind: string): void {
    this.kind = kind;
    this.expire();
    const sq = this.host.square();
    if (this.grip === 'drag') {
      if (kind === 'touch') this.follow(p, sq);
      return;
    }
    const from = this.last;
    this.last = p;
    if (kind === 'touch') return;
    if (this.grip === 'pointer') {
      // inside, or back from an overshoot: it steers; past the margin the input holds, and
      // further out it was a reach
      if (!outside(p, sq, LETGO_PX)) {
        this.beyond = [];
        return this.steer(p, sq);
      }
      this.beyond.push(p);
      if (outside(p, sq, REACH_PX)) this.reached();
      return;
    }
    if (this.host.held()) return;
    // a pick-up: the path since the last move passed over the held input
    const ring = inputToPoint(this.host.input(), sq);
    if (!outside(p, sq, LETGO_PX) && segmentDistance(ring, from ?? p, p) <= PICKUP_PX) {
      this.take('pointer');
      this.steer(p, sq);
    }
  }

  /** A press on the stage at `p`: a mouse click in the square jumps there; a finger takes hold. */
  down(p: Point, kind: string): void {
    this.kind = kind;
    this.expire();
    if (this.host.held()) return;
    const sq = this.host.square();
    if (kind === 'touch') {
      this.grip = 'drag';
      this.generation = this.host.generation();
      this.drag = { from: p, base: this.host.input() };
      return;
    }
    this.last = p;
    if (!outside(p, sq, 0)) {
      this.take('pointer');
      this.steer(p, sq);
    }
  }

  /** A finger lifted (or the browser cancelled it): the input holds where it is. */
  up(kind: string): void {
    if (kind === 'touch' && this.grip === 'drag') this.letGo();
  }

  /**
   * The pointer left the stage (onto a control, out of the window: a reach, undone like one), or
   * the window lost focus (`reach` false: the input holds where it is).
   */
  leave(reach = true, at?: Point): void {
    this.last = null;
    if (this.grip === 'pointer' && reach) this.reached(at);
    else if (this.grip !== null) this.letGo();
  }

  /** The samples' centre: the pointer while it is the input, else null (they centre on the input). */
  cursor(): Point | null {
    this.expire();
    return this.grip === 'pointer' ? this.last : null;
  }

  view(): ClutchView {
    this.expire();
    return { grip: this.grip, at: inputToPoint(this.host.input(), this.host.square()), takeBy: this.kind === 'touch' ? 'touch' : 'pickup' };
  }

  get engaged(): boolean {
    this.expire();
    return this.grip !== null;
  }

  private take(grip: Grip): void {
    this.grip = grip;
    this.generation = this.host.generation();
    this.trail = [];
    this.beyond = [];
  }

  private steer(p: Point, sq: Square): void {
    const input = pointToInput(p.x, p.y, sq);
    this.apply(input);
    this.trail.push({ p, input });
    if (this.trail.length > TRAIL) this.trail.shift();
  }

  // a reach away from the square: back to the input where its straight run began (found on the
  // whole way out, past the edge too), then hold
  private reached(exit?: Point): void {
    const path = [...this.trail.map((t) => t.p), ...this.beyond, ...(exit ? [exit] : [])];
    const start = Math.min(runStart(path), this.trail.length - 1);
    const at = this.trail[start];
    if (at) this.apply(at.input);
    this.letGo();
  }

  private follow(p: Point, sq: Square): void {
    const d = this.drag!;
    const u = clamp01(d.base.u + (p.x - d.from.x) / sq.size);
    const v = clamp01(d.base.v - (p.y - d.from.y) / sq.size);
    this.apply({ u, v });
  }

  private apply(i: Input): void {
    const now = this.host.input();
    if (!this.host.held() && (now.u !== i.u || now.v !== i.v)) this.host.setInput(i.u, i.v);
  }

  private letGo(): void {
    this.grip = null;
    this.drag = null;
    this.trail = [];
    this.beyond = [];
  }

  // a reset or another character put the input somewhere new: the old grip is not on it
  private expire(): void {
    if (this.grip !== null && this.generation !== this.host.generation()) this.letGo();
  }
}

const clamp01 = (t: number) => (t < 0 ? 0 : t > 1 ? 1 : t);

function outside(p: Point, sq: Square, margin: number): boolean {
  return p.x < sq.x - margin || p.x > sq.x + sq.size + margin || p.y < sq.y - margin || p.y > sq.y + sq.size + margin;
}

/**
 * Where the last straight run of `path` began (an index): walking back from its end, the first
 * point from which the way to the end bends by more than RUN_BEND from the run's own direction.
 */
export function runStart(path: readonly Point[]): number {
  const n = path.length;
  if (n < 2) return n - 1;
  const end = path[n - 1]!;
  let i = n - 2;
  // the run's direction: from the last point that is not the end itself
  while (i > 0 && path[i]!.x === end.x && path[i]!.y === end.y) i--;
  const dir = Math.atan2(end.y - path[i]!.y, end.x - path[i]!.x);
  for (; i > 0; i--) {
    const a = path[i - 1]!, b = path[i]!;
    if (a.x === b.x && a.y === b.y) continue;
    const seg = Math.atan2(b.y - a.y, b.x - a.x);
    const bend = Math.abs(Math.atan2(Math.sin(seg - dir), Math.cos(seg - dir)));
    if (bend > RUN_BEND) return i;
  }
  return 0;
}

/** Distance from `c` to the segment a–b. */
export function segmentDistance(c: Point, a: Point, b: Point): number {
  const dx = b.x - a.x, dy = b.y - a.y;
  const len2 = dx * dx + dy * dy;
  const t = len2 === 0 ? 0 : Math.max(0, Math.min(1, ((c.x - a.x) * dx + (c.y - a.y) * dy) / len2));
  return Math.hypot(a.x + t * dx - c.x, a.y + t * dy - c.y);
}
