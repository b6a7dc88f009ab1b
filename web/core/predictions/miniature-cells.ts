// The cell each sample's miniatures stand in (see miniature-layout.ts "Cells" and "Size"): its
// slots — one, or the ordinary miniature and its mode-change preview side by side or one above
// the other — and the scale a character's standing box gets in them.

/** Share of the spacing kept free between neighbouring cells. */
export const CELL_GAP = 0.08;
/** Share of the spacing between a miniature and its preview in the same cell. */
export const PAIR_GAP = 0.04;
/** A preview is this much smaller than the ordinary miniature beside it: the set the pointer drives now leads. */
export const PREVIEW_SHARE = 0.85;
/** The standing box fills this share of its slot, leaving room for poses bigger than standing. */
export const HEADROOM = 0.88;

/**
 * How a cell holds its miniatures: 'alone' (no previews), or with the preview 'beside' the ordinary
 * one (to its right) or 'above' it.
 */
export type Arrangement = 'alone' | 'beside' | 'above';

/** A slot of a cell, relative to the cell's input point (y down, the point at 0, 0). */
export interface Slot {
  x: number;
  y: number;
  w: number;
  h: number;
}

export interface CellPlan {
  arrangement: Arrangement;
  ordinary: Slot;
  preview: Slot | null;
  /** px per metre of the ordinary miniature before the fit */
  scale: number;
}

function fitScale(slot: Slot, width: number, height: number): number {
  return HEADROOM * Math.min(slot.h / height, slot.w / width);
}

/**
 * Without the width (a caller that knows only the height), a standing miniature is this share of
 * the spacing tall: a character no wider than it is tall then stays clear of its neighbours.
 */
export const HEIGHT_ONLY_SHARE = 0.65;

/** The cell's slots and the ordinary scale, for a standing box of `width` × `height` metres. */
export function planCell(spacing: number, width: number, height: number, paired: boolean): CellPlan {
  const plan = planFor(spacing, width, height, paired);
  if (!(width > 0)) plan.scale = Math.min(plan.scale, (HEIGHT_ONLY_SHARE * Math.max(1, spacing)) / Math.max(0.05, height));
  return plan;
}

function planFor(spacing: number, width: number, height: number, paired: boolean): CellPlan {
  const s = Math.max(1, spacing);
  const W = Math.max(0.02, width), H = Math.max(0.05, height);
  const inner = s * (1 - CELL_GAP), gap = s * PAIR_GAP;
  const left = -inner / 2, top = -inner;
  const alone: Slot = { x: left, y: top, w: inner, h: inner };
  if (!paired) return { arrangement: 'alone', ordinary: alone, preview: null, scale: fitScale(alone, W, H) };
  // side by side the input point is the middle of the gap between the two: the pair stands either
  // side of it; one above the other, the ordinary one takes the larger share of the height
  const halfW = (inner - gap) / 2;
  const beside: CellPlan = {
    arrangement: 'beside',
    ordinary: { x: left, y: top, w: halfW, h: inner },
    preview: { x: gap / 2, y: top, w: halfW, h: inner },
    scale: 0,
  };
  const first = (inner - gap) / (1 + PREVIEW_SHARE), second = PREVIEW_SHARE * first;
  beside.scale = fitScale(beside.ordinary, W, H);
  const above: CellPlan = {
    arrangement: 'above',
    ordinary: { x: left, y: -first, w: inner, h: first },
    preview: { x: left, y: top, w: inner, h: second },
    scale: 0,
  };
  above.scale = fitScale(above.ordinary, W, H);
  return above.scale > beside.scale ? above : beside;
}

/** px per metre of an ordinary miniature of a character standing `width` × `height` metres, before any fit. */
export function miniatureScale(spacing: number, standingHeight: number, standingWidth?: number, paired = false): number {
  return planCell(spacing, standingWidth ?? 0, standingHeight, paired).scale;
}
