// Boxes on screen and the few questions the stage's layouts ask of them: how much two share, how
// far a group must move to clear one, where a label fits without covering a marker.

/** An axis-aligned box on screen, CSS px. */
export interface Box {
  x: number;
  y: number;
  w: number;
  h: number;
}

export function grow(b: Box, by: number): Box {
  return { x: b.x - by, y: b.y - by, w: b.w + 2 * by, h: b.h + 2 * by };
}

/** Area two boxes share, px². */
export function overlapArea(a: Box, b: Box): number {
  const w = Math.min(a.x + a.w, b.x + b.w) - Math.max(a.x, b.x);
  const h = Math.min(a.y + a.h, b.y + b.h) - Math.max(a.y, b.y);
  return w > 0 && h > 0 ? w * h : 0;
}

/**
 * The least move of all `boxes` together (along one axis) after which none overlaps `k`. Each box
 * that crosses k's band forbids the moves that would leave it over k; the answer is the smallest
 * move, either way along either axis, that no box forbids.
 */
export function clearOf(boxes: readonly Box[], k: Box): { dx: number; dy: number } {
  if (!boxes.some((b) => overlapArea(b, k) > 0)) return { dx: 0, dy: 0 };
  const along = (lo: (b: Box) => number, size: (b: Box) => number, crossLo: (b: Box) => number, crossSize: (b: Box) => number, kLo: number, kSize: number, kCross: number, kCrossSize: number) => {
    // moves t for which box b overlaps k: kLo - (lo + size) < t < kLo + kSize - lo
    const forbidden = boxes
      .filter((b) => crossLo(b) < kCross + kCrossSize && crossLo(b) + crossSize(b) > kCross)
      .map((b) => [kLo - (lo(b) + size(b)), kLo + kSize - lo(b)] as const);
    const free = (t: number) => forbidden.every(([a, z]) => t <= a || t >= z);
    // the least free move each way is an end of some forbidden interval
    const ends = forbidden.flatMap(([a, z]) => [a, z]);
    const up = ends.filter((t) => t >= 0 && free(t)).reduce((m, t) => Math.min(m, t), Infinity);
    const down = ends.filter((t) => t <= 0 && free(t)).reduce((m, t) => Math.max(m, t), -Infinity);
    return Math.abs(down) < up ? down : up;
  };
  const dx = along((b) => b.x, (b) => b.w, (b) => b.y, (b) => b.h, k.x, k.w, k.y, k.h);
  const dy = along((b) => b.y, (b) => b.h, (b) => b.x, (b) => b.w, k.y, k.h, k.x, k.w);
  return Math.abs(dx) < Math.abs(dy) ? { dx, dy: 0 } : { dx: 0, dy };
}

/**
 * Where a label of `size` goes for the set: centred under the footprint, else over it, inside
 * `bounds`, and never on any of the `avoid` discs (automatic control's dot).
 */
export function labelPlace(footprint: Box, size: { w: number; h: number }, bounds: Box, avoid: readonly { x: number; y: number; r: number }[] = [], gap = 8): Box {
  const cx = footprint.x + footprint.w / 2;
  const x = Math.max(bounds.x + 2, Math.min(bounds.x + bounds.w - size.w - 2, cx - size.w / 2));
  const below = { x, y: footprint.y + footprint.h + gap, ...size };
  const over = { x, y: footprint.y - gap - size.h, ...size };
  const hits = (b: Box) => avoid.some((d) => overlapArea(b, { x: d.x - d.r, y: d.y - d.r, w: 2 * d.r, h: 2 * d.r }) > 0);
  const inside = (b: Box) => b.y >= bounds.y && b.y + b.h <= bounds.y + bounds.h;
  for (const b of [below, over]) if (inside(b) && !hits(b)) return b;
  // neither side is free of the dot: beside the footprint, to its right, at its middle
  const side = { x: footprint.x + footprint.w + gap, y: footprint.y + footprint.h / 2 - size.h / 2, ...size };
  if (!hits(side)) return side;
  return inside(below) ? below : over;
}
