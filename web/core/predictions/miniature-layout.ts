// Where and how big each prediction miniature is drawn (paper §3.3): at the input location that
// would produce it — spatially coincident — scaled so neighbours do not overlap, culled or
// highlighted by verdict. Pure; the painter (ui/miniatures.ts) only follows this layout.
//
// Placement: a miniature stands on its sample's point. The world point (x of the main character's
// root link now — Luxo's base, the biped's pelvis — on the ground) maps to the point, so the
// predicted pose keeps its own horizontal displacement relative to the main character (a forward
// hop lands to the right of the point, a lamp that stays put stands centred on it) and its height
// above the ground (an airborne prediction floats above the point). Standing on the
// point, rather than centred on it, leaves the point itself — where the pointer sits — uncovered,
// and lines a vertical pattern up as a stack of little stages.
import { inputToPoint, type Square } from '../input';
import type { Prediction } from './predictions';
import type { Point } from '../sampling';

/**
 * A standing character is this share of the spacing tall. Measured over the mappings' corner poses:
 * Luxo reaches 1.19× its standing height and 1.3× it in width, the biped never exceeds its standing
 * height and is narrow — so at 0.65 the tallest miniature is ≤ 0.78 × spacing and the widest
 * ≤ 0.85 × spacing: neighbours do not overlap unless a predicted pose travels sideways.
 */
export const MINIATURE_HEIGHT_SHARE = 0.65;

export type MiniatureLook = 'ordinary' | 'good' | 'failed';

export interface MiniatureItem {
  prediction: Prediction;
  /** the sample's input location on screen now, CSS px */
  input: Point;
  /** where the miniature stands: the input point, lifted by the callout offset for touch */
  anchor: Point;
  look: MiniatureLook;
}

export interface MiniatureLayout {
  /** px per metre, the same for every miniature of the set */
  scale: number;
  /** the world x that lands on each anchor: the main character's root link now */
  originX: number;
  /** the callout moved the miniatures away from their inputs (draw leader lines) */
  lifted: boolean;
  /** drawing order: failed (faint) first, then ordinary, the highlighted ones on top */
  items: MiniatureItem[];
}

export interface LayoutOptions {
  square: Square;
  /** px between neighbouring samples of the set */
  spacing: number;
  /** height of the character's standing pose, metres */
  standingHeight: number;
  /** the main character's root link now, world x */
  mainRootX: number;
  /** calloutOffset() for the pointer in use */
  offset: { dx: number; dy: number };
  /** draw failed predictions faint instead of culling them */
  showFailed: boolean;
  /**
   * a second set beside the first (the mode-change previews): drawn this much smaller, its
   * miniatures moved by `beside` px from their inputs so the two sets do not stand on each other
   */
  shrink?: number;
  beside?: { dx: number; dy: number };
}

const ORDER: Record<MiniatureLook, number> = { failed: 0, ordinary: 1, good: 2 };

/** px per metre so a standing character is MINIATURE_HEIGHT_SHARE × spacing tall. */
export function miniatureScale(spacing: number, standingHeight: number): number {
  return (MINIATURE_HEIGHT_SHARE * Math.max(1, spacing)) / Math.max(0.05, standingHeight);
}

export function layoutMiniatures(predictions: readonly Prediction[], o: LayoutOptions): MiniatureLayout {
  const items: MiniatureItem[] = [];
  for (const p of predictions) {
    // a timed-out sample has nothing to draw; a failed one only if asked to (culling, §3.3)
    if (p.verdict === 'missing' || !p.result) continue;
    if (p.failed && !o.showFailed) continue;
    // through the current square, so a resize keeps every miniature on its input
    const input = inputToPoint({ u: p.u, v: p.v }, o.square);
    const look: MiniatureLook = p.failed ? 'failed' : p.highlighted ? 'good' : 'ordinary';
    const dx = o.offset.dx + (o.beside?.dx ?? 0), dy = o.offset.dy + (o.beside?.dy ?? 0);
    items.push({ prediction: p, input, anchor: { x: input.x + dx, y: input.y + dy }, look });
  }
  items.sort((a, b) => ORDER[a.look] - ORDER[b.look]);
  return {
    scale: miniatureScale(o.spacing, o.standingHeight) * (o.shrink ?? 1),
    originX: o.mainRootX,
    lifted: o.offset.dx !== 0 || o.offset.dy !== 0,
    items,
  };
}
