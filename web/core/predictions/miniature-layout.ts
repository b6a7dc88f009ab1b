// Where and how big each prediction miniature is drawn (paper §3.3): at the input location that
// would produce it — spatially coincident — sized from the character's own extent so that no two
// miniatures, and no miniature and the character's body, cover each other; culled or highlighted
// by verdict. Pure; the painter (ui/miniatures.ts) only follows this layout.
//
// Cells. The samples of a pattern stand on a grid `spacing` px apart, so each input point owns the
// spacing × spacing cell above it (centred on it across, its bottom on it): the cells of a pattern
// tile without overlapping. Everything drawn for a sample — its miniature, and its mode-change
// preview when there is one — stays in that sample's cell, a small gap inside its edges, standing
// on a ground mark through the point. So a miniature is always on (or, for the pair's second
// figure, right next to) its input, and never over a neighbour's.
//
// Size. The character's standing box (width and height: the cat is long and low, the biped tall
// and narrow) is fitted into its slot of the cell with some headroom, whichever way it is
// limited. With previews the cell holds two slots: side by side for a tall character, one above
// the other for a long one — whichever gives the bigger miniature. A predicted pose bigger than
// its slot (the Cossack's kick, a lamp stretched out) shrinks the whole set, ordinary and previews
// alike, until the biggest fits: the set keeps one scale, so poses compare at a glance.
//
// Displacement. The world point (x of the main character's root link now — Luxo's base, the
// biped's pelvis — on the ground) maps to the slot's foot, so a prediction keeps its own
// horizontal displacement relative to the main character (a forward hop lands to the right) and
// its height above the ground (an airborne one floats), as far as its slot allows: beyond that it
// is held at the slot's edge.
//
// Away from the body. The input square stands beside the character (core/stage-layout.ts), but a
// cell reaches a spacing above its point: on a phone, where the square is under the ground, the
// top row would stand on the character's feet. When any miniature would enter the body's box, the
// whole set moves (as one, so every pair and row stays as it is) by the least distance that
// clears it, and a leader line joins each input point to where its miniatures stand.
import type { CharacterDrawing, Extent } from '../character';
import { characterExtent } from '../character';
import { inputToPoint, type Square } from '../input';
import type { Point } from '../sampling';
import { characterPpm, type StageLayout } from '../stage-layout';
import type { Prediction } from './predictions';
import { clearOf, grow, type Box } from './screen-box';
import { CELL_GAP, planCell, PREVIEW_SHARE, type Arrangement, type CellPlan, type Slot } from './miniature-cells';

export type { Arrangement, Box };
export { CELL_GAP, HEADROOM, HEIGHT_ONLY_SHARE, miniatureScale, PAIR_GAP, planCell, PREVIEW_SHARE } from './miniature-cells';

/** px kept between any miniature and the character's body box. */
export const BODY_MARGIN = 4;

export type MiniatureLook = 'ordinary' | 'good' | 'falling' | 'failed';

export interface MiniatureItem {
  prediction: Prediction;
  /** the sample's input location on screen now, CSS px */
  input: Point;
  /** where the input's miniatures stand: the input point, moved with the set (a pen's lift, clear of the body) */
  at: Point;
  /** where the world point (originX, originY) is drawn */
  anchor: Point;
  /** the miniature's own bit of ground, through `at` for the ordinary one */
  ground: { x0: number; x1: number; y: number };
  /** the drawn pose's box; without a drawing to measure, the standing box's */
  box: Box;
  /** px per metre: the set's, or less for a failed one too big for its slot */
  scale: number;
  look: MiniatureLook;
  /**
   * the motion cue: from the pose's centre of mass to where it would be MOTION_CUE_S later at the
   * velocity it has at the look-ahead (capped); null without a measured motion
   */
  motion: { from: Point; to: Point } | null;
}

/** A culled prediction's mark: where its miniature would have stood, so the performer sees which way falls. */
export interface CulledMark {
  u: number;
  v: number;
  /** the mark's centre, CSS px */
  at: Point;
}

export interface MiniatureLayout {
  /** px per metre of the ordinary set (a failed miniature may be drawn smaller: its own `scale`) */
  scale: number;
  /** px per metre of the previews */
  altScale: number;
  /** the world x that lands on each anchor: the main character's root link now */
  originX: number;
  /** the world y that lands on each anchor: the height the main view draws on its ground line */
  originY: number;
  arrangement: Arrangement;
  /** the set was moved away from its inputs by `shift` (draw leader lines) */
  lifted: boolean;
  shift: { dx: number; dy: number };
  /** drawing order: failed (faint) first, then ordinary, the highlighted ones on top */
  items: MiniatureItem[];
  /** the mode-change previews, each in the cell of its input beside (or above) the ordinary one */
  alternates: MiniatureItem[];
  /**
   * with previews, one box per input around its ordinary miniature and its preview: the pair's
   * backing, so each reads as one input's two futures
   */
  groups: Box[];
  /** the box around everything drawn and every input point; null when nothing is */
  footprint: Box | null;
  /** the ordinary set's culled samples (not drawn as faint miniatures), each marked in its cell */
  culled: CulledMark[];
}

export interface LayoutOptions {
  square: Square;
  /** px between neighbouring samples of the set */
  spacing: number;
  /** height of the character's standing pose, metres */
  standingHeight: number;
  /** width of the character's standing pose, metres; without it the miniatures are sized by height alone */
  standingWidth?: number;
  /** the character's shapes, to measure each predicted pose (the fit, the boxes); without it the standing box stands in */
  drawing?: CharacterDrawing;
  /** the main character's root link now, world x */
  mainRootX: number;
  /**
   * the world height the main view stands on its ground line (Camera.y: the surface it follows),
   * so on a step a standing prediction stands on its mark as the character stands on the step; 0 by default
   */
  originY?: number;
  /** calloutOffset() for the pointer in use */
  offset: { dx: number; dy: number };
  /** draw failed predictions faint instead of culling them */
  showFailed: boolean;
  /**
   * the cells keep room for a preview beside each miniature (a mode switch is one key away), even
   * before the previews arrive, so the ordinary set does not jump when they do
   */
  paired?: boolean;
  /** the mode-change previews' set, laid out with the ordinary one */
  alternates?: readonly Prediction[];
  /** the character's body on screen: nothing is drawn over it */
  keepOut?: Box | null;
}

const ORDER: Record<MiniatureLook, number> = { failed: 0, ordinary: 1, falling: 2, good: 3 };

/** The motion cue's arrow reaches where the centre of mass would be this much later, s. */
export const MOTION_CUE_S = 0.2;
/** The arrow is at most this share of the spacing long: a pose flying off still points, within its cell. */
export const MOTION_CUE_MAX_SHARE = 0.45;
/** A culled mark stands this share of the spacing above its input point: in the middle of its cell's figure. */
export const CULLED_MARK_RISE = 0.4;

/** The box a pose's extent takes when (originX, originY) is drawn at `anchor`, `scale` px per metre. */
function boxAt(e: Extent, originX: number, originY: number, anchor: Point, scale: number): Box {
  return { x: anchor.x + (e.minX - originX) * scale, y: anchor.y - (e.maxY - originY) * scale, w: (e.maxX - e.minX) * scale, h: (e.maxY - e.minY) * scale };
}

/** How far to move `lo..hi` so it lies within `min..max` (it fits: the fit saw to that). */
function into(lo: number, hi: number, min: number, max: number): number {
  if (lo < min) return min - lo;
  if (hi > max) return max - hi;
  return 0;
}

interface Placed {
  prediction: Prediction;
  look: MiniatureLook;
  input: Point;
  extent: Extent;
}

/** How much a pose must shrink from `scale` to fit `slot` (1: it fits). */
function sizeOf(q: Placed, slot: Slot, scale: number): number {
  const w = (q.extent.maxX - q.extent.minX) * scale, h = (q.extent.maxY - q.extent.minY) * scale;
  return Math.min(1, w > 0 ? slot.w / w : 1, h > 0 ? slot.h / h : 1);
}

/** Each placed pose of a set drawn in its `slot` of its input's cell, `setScale` px per metre. */
function itemsIn(list: Placed[], plan: CellPlan, slot: Slot, setScale: number, preview: boolean, o: LayoutOptions): MiniatureItem[] {
  return list.map((q) => {
    const sc = q.prediction.failed ? setScale * sizeOf(q, slot, setScale) : setScale;
    // side by side, each standing figure leans on the gap at its input: the pair hugs the point
    const halfStanding = ((o.standingWidth ?? 0) * sc) / 2;
    const home = plan.arrangement !== 'beside' ? slot.x + slot.w / 2 : preview ? slot.x + halfStanding : slot.x + slot.w - halfStanding;
    const feet = { x: q.input.x + home, y: q.input.y + slot.y + slot.h };
    const raw = boxAt(q.extent, o.mainRootX, o.originY ?? 0, feet, sc);
    const dx = into(raw.x, raw.x + raw.w, q.input.x + slot.x, q.input.x + slot.x + slot.w);
    const dy = into(raw.y, raw.y + raw.h, q.input.y + slot.y, q.input.y + slot.y + slot.h);
    const box = { ...raw, x: raw.x + dx, y: raw.y + dy };
    // the ordinary figure's ground runs through its input point; beside it, the preview's carries
    // that line on, so the pair stands on one ground with the input between their feet
    const through = !preview || plan.arrangement === 'beside';
    const x0 = Math.min(box.x - 2, through ? q.input.x : Infinity), x1 = Math.max(box.x + box.w + 2, through ? q.input.x : -Infinity);
    return {
      prediction: q.prediction,
      input: q.input,
      at: { ...q.input },
      anchor: { x: feet.x + dx, y: feet.y + dy },
      ground: { x0, x1, y: feet.y },
      box,
      scale: sc,
      look: q.look,
      motion: motionArrow(q.prediction, { x: feet.x + dx, y: feet.y + dy }, [o.mainRootX, o.originY ?? 0], sc, o.spacing),
    };
  });
}

/** Moves every item by the pen's lift, then clear of the body; the move made. */
function moveClear(all: MiniatureItem[], o: LayoutOptions): { dx: number; dy: number } {
  // the pen's lift first, then clear of the body
  let shift = { dx: o.offset.dx, dy: o.offset.dy };
  if (o.keepOut) {
    const moved = all.map((i) => ({ ...i.box, x: i.box.x + shift.dx, y: i.box.y + shift.dy }));
    const away = clearOf(moved, grow(o.keepOut, BODY_MARGIN));
    shift = { dx: shift.dx + away.dx, dy: shift.dy + away.dy };
  }
  if (shift.dx === 0 && shift.dy === 0) return shift;
  for (const i of all) {
    i.at = { x: i.input.x + shift.dx, y: i.input.y + shift.dy };
    i.anchor = { x: i.anchor.x + shift.dx, y: i.anchor.y + shift.dy };
    i.box = { ...i.box, x: i.box.x + shift.dx, y: i.box.y + shift.dy };
    i.ground = { x0: i.ground.x0 + shift.dx, x1: i.ground.x1 + shift.dx, y: i.ground.y + shift.dy };
    const m = i.motion;
    if (m) i.motion = { from: { x: m.from.x + shift.dx, y: m.from.y + shift.dy }, to: { x: m.to.x + shift.dx, y: m.to.y + shift.dy } };
  }
  return shift;
}

function motionArrow(p: Prediction, anchor: Point, [originX, originY]: [number, number], scale: number, spacing: number): MiniatureItem['motion'] {
  const m = p.result?.motion;
  if (!m) return null;
  const from = { x: anchor.x + (m.com[0] - originX) * scale, y: anchor.y - (m.com[1] - originY) * scale };
  let dx = m.velocity[0] * MOTION_CUE_S * scale, dy = -m.velocity[1] * MOTION_CUE_S * scale;
  const len = Math.hypot(dx, dy), most = MOTION_CUE_MAX_SHARE * spacing;
  if (len > most) (dx *= most / len), (dy *= most / len);
  return { from, to: { x: from.x + dx, y: from.y + dy } };
}

/** Marks for the culled samples of the ordinary set that are not drawn, in their cells, moved with the set. */
function culledMarks(predictions: readonly Prediction[], o: LayoutOptions, shift: { dx: number; dy: number }): CulledMark[] {
  if (o.showFailed) return [];
  return predictions
    .filter((p) => p.failed)
    .map((p) => {
      const at = inputToPoint({ u: p.u, v: p.v }, o.square);
      return { u: p.u, v: p.v, at: { x: at.x + shift.dx, y: at.y + shift.dy - CULLED_MARK_RISE * o.spacing } };
    });
}

export function layoutMiniatures(predictions: readonly Prediction[], o: LayoutOptions): MiniatureLayout {
  const alts = o.alternates ?? [];
  const paired = (o.paired ?? false) || alts.length > 0;
  const originY = o.originY ?? 0;
  const standing: Extent = { minX: -(o.standingWidth ?? 0) / 2, maxX: (o.standingWidth ?? 0) / 2, minY: originY, maxY: o.standingHeight + originY };
  const plan = planCell(o.spacing, o.standingWidth ?? 0, o.standingHeight, paired);
  const place = (set: readonly Prediction[]): Placed[] => {
    const out: Placed[] = [];
    for (const p of set) {
      // a timed-out sample has nothing to draw; a failed one only if asked to (culling, §3.3)
      if (p.verdict === 'missing' || !p.result) continue;
      if (p.failed && !o.showFailed) continue;
      const look: MiniatureLook = p.failed ? 'failed' : p.falling ? 'falling' : p.highlighted ? 'good' : 'ordinary';
      // measured around the main character's root, so a pose keeps where it went
      const e = o.drawing ? characterExtent(o.drawing, p.result.final) : { ...standing, minX: standing.minX + o.mainRootX, maxX: standing.maxX + o.mainRootX };
      // through the current square, so a resize keeps every miniature on its input
      out.push({ prediction: p, look, input: inputToPoint({ u: p.u, v: p.v }, o.square), extent: e });
    }
    return out;
  };
  const ordinary = place(predictions);
  const previews = plan.preview ? place(alts) : [];

  // one scale for the set: the biggest pose that did not fail fits its slot (a fallen one, drawn
  // faint, may lie far wider than anyone standing: it is shrunk on its own instead)
  let fit = 1;
  const altBase = plan.scale * PREVIEW_SHARE;
  for (const q of ordinary) if (!q.prediction.failed) fit = Math.min(fit, sizeOf(q, plan.ordinary, plan.scale));
  if (plan.preview) for (const q of previews) if (!q.prediction.failed) fit = Math.min(fit, sizeOf(q, plan.preview, altBase));
  const scale = plan.scale * fit, altScale = altBase * fit;

  const items = itemsIn(ordinary, plan, plan.ordinary, scale, false, o);
  const alternates = plan.preview ? itemsIn(previews, plan, plan.preview, altScale, true, o) : [];

  const all = [...items, ...alternates];
  const shift = moveClear(all, o);
  const byLook = (a: MiniatureItem, b: MiniatureItem) => ORDER[a.look] - ORDER[b.look];
  items.sort(byLook);
  alternates.sort(byLook);
  return {
    scale,
    altScale,
    originX: o.mainRootX,
    originY,
    arrangement: plan.arrangement,
    lifted: shift.dx !== 0 || shift.dy !== 0,
    shift,
    items,
    alternates,
    groups: alternates.length > 0 ? groupsOf(all, o.spacing) : [],
    footprint: footprintOf(all),
    culled: culledMarks(predictions, o, shift),
  };
}

/** px of backing around each input's figures, within its cell. */
const PAD = 3;

function groupsOf(all: readonly MiniatureItem[], spacing: number): Box[] {
  const byInput = new Map<string, MiniatureItem[]>();
  for (const i of all) {
    const key = `${i.at.x}|${i.at.y}`;
    byInput.set(key, [...(byInput.get(key) ?? []), i]);
  }
  const half = (spacing * (1 - CELL_GAP / 2)) / 2;
  return [...byInput.values()].map((list) => {
    const at = list[0]!.at;
    const x0 = Math.max(at.x - half, Math.min(...list.map((i) => i.box.x)) - PAD);
    const x1 = Math.min(at.x + half, Math.max(...list.map((i) => i.box.x + i.box.w)) + PAD);
    const y0 = Math.max(at.y - 2 * half, Math.min(...list.map((i) => i.box.y)) - PAD);
    const y1 = at.y + PAD;
    return { x: x0, y: y0, w: x1 - x0, h: y1 - y0 };
  });
}

function footprintOf(all: readonly MiniatureItem[]): Box | null {
  if (all.length === 0) return null;
  let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
  for (const i of all) {
    for (const [x, y] of [[i.box.x, i.box.y], [i.box.x + i.box.w, i.box.y + i.box.h], [i.input.x, i.input.y], [i.ground.x0, i.ground.y], [i.ground.x1, i.ground.y]] as const) {
      x0 = Math.min(x0, x);
      y0 = Math.min(y0, y);
      x1 = Math.max(x1, x);
      y1 = Math.max(y1, y);
    }
  }
  return { x: x0, y: y0, w: x1 - x0, h: y1 - y0 };
}

/**
 * The character's body on the stage: its standing box at the scale and place the stage gives it
 * (core/stage-layout.ts), as wide as the room the stage keeps for it, so a centre of mass a little
 * off the box's middle is still inside.
 */
export function bodyBox(stage: StageLayout, standing: Extent): Box {
  const ppm = characterPpm(stage, standing);
  const half = 0.6 * (standing.maxX - standing.minX) * ppm;
  const top = stage.groundY - standing.maxY * ppm;
  return { x: stage.characterX - half, y: top, w: 2 * half, h: stage.groundY - Math.min(0, standing.minY) * ppm - top };
}
