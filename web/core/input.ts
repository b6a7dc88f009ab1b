// The input domain: a square in the play area whose points are the inputs (u, v) ∈ [0,1]².
// u grows to the right, v grows upwards (screen y grows downwards). Everything is in CSS pixels.

export interface Square {
  /** left edge */
  x: number;
  /** top edge */
  y: number;
  size: number;
}

export interface Input {
  u: number;
  v: number;
}

const clamp01 = (t: number) => (t < 0 ? 0 : t > 1 ? 1 : t);

/** The input at point (px, py); points outside the square clamp to its edge. */
export function pointToInput(px: number, py: number, sq: Square): Input {
  return { u: clamp01((px - sq.x) / sq.size), v: clamp01(1 - (py - sq.y) / sq.size) };
}

/** Where input (u, v) sits on screen: the inverse of pointToInput inside the square. */
export function inputToPoint(input: Input, sq: Square): { x: number; y: number } {
  return { x: sq.x + input.u * sq.size, y: sq.y + (1 - input.v) * sq.size };
}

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
