// Where to look and how far ahead (paper §3.1–3.2): input samples around the cursor on a 3×3 grid
// (Figure 3), or the fixed grid the paper rejected, and the look-ahead interval. Pure; no DOM.

type Offset = readonly [dx: number, dy: number];

/**
 * The sample patterns, in the order P steps through them: each one's name, what the panel and
 * the help call it, and its grid offsets, centre first, so a budget-limited caller that truncates
 * keeps the sample under the cursor. 'fixed' has no offsets: it ignores the cursor. A new pattern
 * is one row here.
 */
export const PATTERN_TABLE = [
  { id: 'cross5', label: 'five-point cross', offsets: [[0, 0], [-1, 0], [1, 0], [0, -1], [0, 1]] },
  { id: 'grid9', label: 'full 3×3', offsets: [[0, 0], [-1, 0], [1, 0], [0, -1], [0, 1], [-1, -1], [1, -1], [-1, 1], [1, 1]] },
  { id: 'line3h', label: 'three horizontal', offsets: [[0, 0], [-1, 0], [1, 0]] },
  { id: 'line3v', label: 'three vertical', offsets: [[0, 0], [0, -1], [0, 1]] },
  { id: 'x5', label: 'diagonal cross', offsets: [[0, 0], [-1, -1], [1, -1], [-1, 1], [1, 1]] },
  { id: 'single', label: 'single', offsets: [[0, 0]] },
  { id: 'fixed', label: 'fixed grid (baseline)', offsets: [] },
] as const satisfies readonly { id: string; label: string; offsets: readonly Offset[] }[];

export type PatternName = (typeof PATTERN_TABLE)[number]['id'];

export const PATTERNS: readonly PatternName[] = PATTERN_TABLE.map((p) => p.id);
export const DEFAULT_PATTERN: PatternName = 'cross5';
/** px; "75 pixels or about 2 cm is a good default" (§3.1) */
export const DEFAULT_SPACING_PX = 75;
/** points per side of the fixed grid: 5 × 5 = 25 samples, the cost the paper objects to */
export const DEFAULT_FIXED_SIZE = 5;

const ROWS = new Map<PatternName, (typeof PATTERN_TABLE)[number]>(PATTERN_TABLE.map((p) => [p.id, p]));

/** What the panel and the help call a pattern. */
export function patternLabel(pattern: PatternName): string {
  return ROWS.get(pattern)!.label;
}

/** The play area in the same pixel space as the cursor (CSS px, y down). */
export interface Rect {
  x: number;
  y: number;
  width: number;
  height: number;
}

export interface Point {
  x: number;
  y: number;
}

export interface Sample {
  /** grid offset, −1..1, right is +; for 'fixed', the position across the whole domain */
  dx: number;
  /** grid offset, −1..1, in screen order: −1 is the row above the cursor */
  dy: number;
  /** px, where the input is and so where its miniature is drawn */
  x: number;
  y: number;
  /** input ∈ [0,1]²: u = 0 at the left edge, v = 0 at the bottom edge */
  u: number;
  v: number;
}

export function isPatternName(name: string): name is PatternName {
  return (PATTERNS as readonly string[]).includes(name);
}

/** The pattern's grid offsets, centre first. 'fixed' has none: it ignores the cursor. */
export function patternOffsets(pattern: PatternName): readonly Offset[] {
  return ROWS.get(pattern)!.offsets;
}

export function pxToInput(p: Point, area: Rect): { u: number; v: number } {
  return { u: (p.x - area.x) / area.width, v: 1 - (p.y - area.y) / area.height };
}

export function inputToPx(u: number, v: number, area: Rect): Point {
  return { x: area.x + u * area.width, y: area.y + (1 - v) * area.height };
}

export interface SampleOptions {
  /** points per side of the 'fixed' grid, ≥ 2 */
  fixedSize?: number;
}

/**
 * The input samples for one frame.
 *
 * Edge rule: the centre is the cursor clamped into the play area — exactly the input the main
 * simulation receives, since `Sim.setInput` clamps too — and any other sample whose location falls
 * outside the play area is dropped, never clamped. Clamping a neighbour would draw its miniature at
 * a place whose input is not the one simulated, or pile several onto one edge point; dropping keeps
 * every miniature spatially coincident with its input (§3.3).
 */
export function samplesFor(pattern: PatternName, cursor: Point, spacingPx: number, area: Rect, options: SampleOptions = {}): Sample[] {
  if (!(area.width > 0 && area.height > 0)) return [];
  if (pattern === 'fixed') return fixedGrid(options.fixedSize ?? DEFAULT_FIXED_SIZE, area);
  if (!(Number.isFinite(spacingPx) && spacingPx > 0)) throw new RangeError(`samplesFor: spacing must be a positive number of px, got ${spacingPx}`);
  if (!Number.isFinite(cursor.x) || !Number.isFinite(cursor.y)) throw new RangeError(`samplesFor: cursor (${cursor.x}, ${cursor.y}) is not finite`);
  const cx = clamp(cursor.x, area.x, area.x + area.width);
  const cy = clamp(cursor.y, area.y, area.y + area.height);
  const out: Sample[] = [];
  for (const [dx, dy] of patternOffsets(pattern)) {
    const x = cx + dx * spacingPx;
    const y = cy + dy * spacingPx;
    const { u, v } = pxToInput({ x, y }, area);
    // the tolerance absorbs rounding of a sample that sits exactly on the edge
    if (u < -EDGE_EPS || u > 1 + EDGE_EPS || v < -EDGE_EPS || v > 1 + EDGE_EPS) continue;
    out.push({ dx, dy, x, y, u: clamp(u, 0, 1), v: clamp(v, 0, 1) });
  }
  return out;
}

const EDGE_EPS = 1e-9;

function fixedGrid(size: number, area: Rect): Sample[] {
  if (!Number.isInteger(size) || size < 2) throw new RangeError(`samplesFor: fixed grid size must be an integer ≥ 2, got ${size}`);
  const out: Sample[] = [];
  // rows top to bottom, like the relative patterns' screen order
  for (let j = 0; j < size; j++) {
    for (let i = 0; i < size; i++) {
      const u = i / (size - 1);
      const v = 1 - j / (size - 1);
      const { x, y } = inputToPx(u, v, area);
      out.push({ dx: 2 * u - 1, dy: 1 - 2 * v, x, y, u, v });
    }
  }
  return out;
}

function clamp(x: number, lo: number, hi: number): number {
  return x < lo ? lo : x > hi ? hi : x;
}

// ---- look-ahead (§3.2): 0.3–0.4 s default, about 1 s the useful maximum, 0.1 s for balance ----

export const LOOKAHEAD_MIN_S = 0.1;
export const LOOKAHEAD_MAX_S = 1.0;
export const LOOKAHEAD_DEFAULT_S = 0.35;
/** s per wheel notch */
export const LOOKAHEAD_STEP_S = 0.05;

export function clampLookahead(seconds: number): number {
  if (!Number.isFinite(seconds)) return LOOKAHEAD_DEFAULT_S;
  return roundUs(clamp(seconds, LOOKAHEAD_MIN_S, LOOKAHEAD_MAX_S));
}

/** Positive notches look further ahead. Rounded to the microsecond so 0.35 + 0.05 reads 0.4. */
export function stepLookahead(seconds: number, notches: number): number {
  return clampLookahead(clampLookahead(seconds) + notches * LOOKAHEAD_STEP_S);
}

/**
 * WheelEvent deltas → notches, positive for scrolling up (away from the user = further ahead).
 * deltaMode 0 is pixels (about 100 per notch in browsers), 1 lines (3 per notch), 2 pages.
 * Trackpads give fractions of a notch, which step the look-ahead finely.
 */
export function wheelNotches(deltaY: number, deltaMode: number): number {
  const perNotch = deltaMode === 1 ? 3 : deltaMode === 2 ? 1 : 100;
  return -deltaY / perNotch;
}

function roundUs(s: number): number {
  return Math.round(s * 1e6) / 1e6;
}
