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
