// The mapping editor over the scene: the edited key pose as an orange wireframe with its hinges
// (the character under it is drawn in that pose too), and the grid of key poses as rings in the
// input square; and which ring a press lands on.
import type { Camera } from '../../core/camera';
import type { CharacterDrawing } from '../../core/character';
import { inputToPoint, type Square } from '../../core/input';
import type { EditorOverlay } from '../../core/mapping/editing';
import { drawWireframe, mapAround, type WireStyle } from '../character-painter';

export const EDIT_WIRE: WireStyle = { color: '#ffb454', widthPx: 2, alpha: 0.95 };

/** How close (CSS px) to a key pose's ring in the input square a press must be to pick it. */
export const KEY_POSE_PX = 12;

/**
 * The grid point whose ring in the input square is under (px, py), within `maxPx`, nearest first;
 * null if none. A press there picks that key pose, as its button in the panel does.
 */
export function keyPoseAt(o: EditorOverlay, square: Square, px: number, py: number, maxPx = KEY_POSE_PX): { col: number; row: number } | null {
  let best: { col: number; row: number } | null = null;
  let bestD = maxPx;
  for (const p of o.grid.points) {
    const at = inputToPoint({ u: p.u, v: p.v }, square);
    const d = Math.hypot(at.x - px, at.y - py);
    if (d <= bestD) {
      bestD = d;
      best = { col: p.col, row: p.row };
    }
  }
  return best;
}

/** Draws an overlay: the edited pose as a wireframe with its hinges, and the grid points in the input square. */
export function drawMappingEditorOverlay(
  ctx: CanvasRenderingContext2D,
  o: EditorOverlay,
  f: { readonly camera: Camera; readonly square: Square; readonly drawing: CharacterDrawing },
): void {
  const cam = f.camera;
  const map = mapAround([cam.x, cam.y], { x: cam.centerX, y: cam.groundY }, cam.ppm);
  ctx.save();
  // a try's moment is the physics' pose, not the key pose: no edit wireframe on it
  if (f.drawing.name === o.character && !o.trying) drawWireframe(ctx, f.drawing, o.poses, map, EDIT_WIRE);
  o.pivots.forEach(([x, y], i) => {
    const sx = map.ox + x * map.scale;
    const sy = map.oy - y * map.scale;
    const on = i === o.selectedJoint;
    ctx.beginPath();
    ctx.arc(sx, sy, on ? 6 : 4, 0, Math.PI * 2);
    ctx.fillStyle = on ? EDIT_WIRE.color : 'rgba(255, 180, 84, 0.35)';
    ctx.fill();
    if (i === o.hoverJoint || on) {
      ctx.lineWidth = 1.5;
      ctx.strokeStyle = '#fff';
      ctx.stroke();
    }
  });
  for (const p of o.grid.points) {
    const at = inputToPoint({ u: p.u, v: p.v }, f.square);
    ctx.beginPath();
    ctx.arc(at.x, at.y, p.selected ? 7 : 4, 0, Math.PI * 2);
    ctx.lineWidth = p.selected ? 2.5 : 1.5;
    ctx.strokeStyle = p.selected ? EDIT_WIRE.color : 'rgba(255, 180, 84, 0.6)';
    ctx.stroke();
  }
  ctx.restore();
}
