// Draws a replay's predictions (core/predictions/replay-predictions.ts) over the player's frame
// with the live screen's own code — layoutMiniatures, then drawMiniatures — and marks the recorded
// input's point: where the performer's pointer was. Returns what it drew, for window.glimpse.
import type { CharacterDrawing, Extent } from '../core/character';
import { inputToPoint, type Input } from '../core/input';
import { bodyBox, layoutMiniatures, type MiniatureItem, type MiniatureLayout } from '../core/predictions/miniature-layout';
import type { DisplayedSet } from '../core/predictions/prediction-driver';
import type { Point } from '../core/sampling';
import type { StageLayout } from '../core/stage-layout';
import type { OnScreen } from './live-view';
import { drawMiniatures } from './miniatures';

export interface ReplayDrawOptions {
  /** where the character and the input square stand */
  stage: StageLayout;
  /** the character's standing box: the miniatures' size, and the body they keep clear of */
  extent: Extent;
  /** the replay's root link now, world x: the point every miniature's displacement is measured from */
  rootX: number;
  /** the world height the player's camera draws on its ground line (Camera.y), 0 on the flat ground */
  originY?: number;
  /** the recorded input in force */
  input: Input;
  showFailed: boolean;
  trails: boolean;
  motion: boolean;
}

/** Where the miniatures of `set` stand, with the options the live screen lays its set out with, less the previews (none in the player). */
export function layoutReplayPredictions(drawing: CharacterDrawing, set: DisplayedSet, o: ReplayDrawOptions): MiniatureLayout {
  const e = o.extent;
  return layoutMiniatures(set.predictions, {
    square: o.stage.square,
    spacing: set.source.spacing,
    standingHeight: e.maxY - Math.min(0, e.minY),
    standingWidth: e.maxX - e.minX,
    drawing,
    mainRootX: o.rootX,
    originY: o.originY ?? 0,
    offset: { dx: 0, dy: 0 },
    showFailed: o.showFailed,
    keepOut: bodyBox(o.stage, e),
  });
}

/**
 * The miniatures of `set`, as `layout` (its `layoutReplayPredictions`) places them, and the marker.
 * The miniatures stand on their points, as on the live screen; the marker is drawn last, over
 * them, because it is the reference they are read from.
 */
export function drawReplayPredictions(ctx: CanvasRenderingContext2D, drawing: CharacterDrawing, set: DisplayedSet | null, layout: MiniatureLayout | null, o: ReplayDrawOptions): { onScreen: OnScreen; marker: Point } {
  const onScreen: OnScreen = { shown: set, drawn: new Map(), culled: [] };
  if (set && layout) {
    const drawn = drawMiniatures(ctx, drawing, layout, { trails: o.trails, motion: o.motion });
    onScreen.culled = layout.culled;
    layout.items.forEach((item: MiniatureItem, k) => onScreen.drawn.set(item.prediction, drawn[k]!));
  }
  const marker = inputToPoint(o.input, o.stage.square);
  drawPointerMarker(ctx, marker);
  return { onScreen, marker };
}

/**
 * An arrow pointer with its tip on the point, as a mouse pointer looks: "the performer's pointer
 * was here". Amber, not white, so it is never taken for the viewer's own pointer; a dark rim keeps
 * it readable on the sky, the square and a miniature alike. It points up-left, so its body covers
 * the ground below the point, not the miniature standing on it.
 */
function drawPointerMarker(ctx: CanvasRenderingContext2D, p: Point): void {
  const x = Math.round(p.x) + 0.5, y = Math.round(p.y) + 0.5;
  ctx.save();
  ctx.beginPath();
  ctx.moveTo(x, y);
  ctx.lineTo(x, y + 17);
  ctx.lineTo(x + 4.5, y + 13);
  ctx.lineTo(x + 7.5, y + 19.5);
  ctx.lineTo(x + 10, y + 18.3);
  ctx.lineTo(x + 7, y + 12);
  ctx.lineTo(x + 12.5, y + 12);
  ctx.closePath();
  ctx.fillStyle = '#ffd35c';
  ctx.strokeStyle = '#0b0e14';
  ctx.lineWidth = 1.5;
  ctx.lineJoin = 'round';
  ctx.fill();
  ctx.stroke();
  ctx.restore();
}
