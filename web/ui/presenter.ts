// Draws one frame of the play area from plain frame data: sky, ground, the world's pieces, the character and its
// shadow, the desired pose as a wireframe, and the input square with the current input.
// Pure with respect to the simulation: everything it shows is in `SceneFrame`. Layers above it,
// in order: the prediction miniatures (ui/miniatures.ts), then any overlay layers (drawOverlays).
import { worldToScreen, type Camera } from '../core/camera';
import { characterExtent, type CharacterDrawing } from '../core/character';
import { inputToPoint, type Input, type Square } from '../core/input';
import type { Box } from '../core/predictions/screen-box';
import type { LabelName, SquareLabels } from '../core/square-labels';
import type { DisplayedSet } from '../core/predictions/prediction-driver';
import type { Point } from '../core/sampling';
import { surfaceAt, type WorldShape } from '../core/world';
import { drawWorld } from './world-painter';
import { drawCharacter, drawWireframe, mapAround, styleFor, tintStyle, WIRE_STYLE, type ScreenMap } from './character-painter';

export interface SceneFrame {
  /** CSS px */
  width: number;
  height: number;
  camera: Camera;
  drawing: CharacterDrawing;
  /** [x, y, angle] per link, world metres */
  poses: ArrayLike<number>;
  /** the desired pose, same layout; null hides the wireframe */
  target: ArrayLike<number> | null;
  /** null hides the input square */
  inputSquare: Square | null;
  /** the input the targets came from, marked in the square */
  input: Input | null;
  /** the performer's input while the clutch holds it (the ring to take it back at); null while the pointer has it */
  held?: Point | null;
  /** what each direction of the square does, in the character's words, which `drawSquareLabels` draws over the layers under the miniatures; null: the square's u and v, drawn here */
  axes?: { left: string; right: string; down: string; up: string } | null;
  /** an earlier take in step with this one, drawn faint behind the character; null: none */
  ghost?: { drawing: CharacterDrawing; poses: ArrayLike<number> } | null;
  /** the world's pieces (core/world.ts); null or absent: the flat ground alone */
  world?: WorldShape | null;
}

/** The ghost of an earlier take: pale and see-through, so it never reads as the character. */
export const GHOST_STYLE = tintStyle('#d8e4ff', 0.28);

const SKY_TOP = '#1b2230';
const SKY_BOTTOM = '#2f3a4d';
const GROUND = '#262a31';
const GROUND_LINE = '#8b93a1';

/** The camera's world → screen as a ScreenMap for the character painter. */
export function cameraMap(cam: Camera): ScreenMap {
  return mapAround([cam.x, cam.y], { x: cam.centerX, y: cam.groundY }, cam.ppm);
}

// ground marks at a round spacing that lands 60–150 px apart, so following the character shows motion
function tickSpacing(ppm: number): number {
  for (const s of [0.05, 0.1, 0.2, 0.25, 0.5, 1, 2, 5]) if (s * ppm >= 60) return s;
  return 10;
}

function drawBackdrop(ctx: CanvasRenderingContext2D, f: SceneFrame): void {
  const { width: w, height: h, camera: cam } = f;
  // the ground (world y = 0) is on the ground line unless the camera follows terrain above or below it
  const [, gy] = worldToScreen(cam, 0, 0);
  const sky = ctx.createLinearGradient(0, 0, 0, Math.max(1, gy));
  sky.addColorStop(0, SKY_TOP);
  sky.addColorStop(1, SKY_BOTTOM);
  ctx.fillStyle = sky;
  ctx.fillRect(0, 0, w, h);
  ctx.fillStyle = GROUND;
  ctx.fillRect(0, gy, w, h - gy);

  const step = tickSpacing(cam.ppm);
  const left = cam.x - cam.centerX / cam.ppm;
  ctx.strokeStyle = 'rgba(139, 147, 161, 0.45)';
  ctx.lineWidth = 1;
  ctx.beginPath();
  for (let k = Math.floor(left / step); k * step <= left + w / cam.ppm; k++) {
    const [x] = worldToScreen(cam, k * step, 0);
    const major = Math.abs(Math.round(k * step) - k * step) < 1e-9;
    const px = Math.round(x) + 0.5;
    ctx.moveTo(px, gy);
    ctx.lineTo(px, gy + (major ? 12 : 6));
  }
  ctx.stroke();

  ctx.strokeStyle = GROUND_LINE;
  ctx.lineWidth = 2;
  ctx.beginPath();
  ctx.moveTo(0, gy);
  ctx.lineTo(w, gy);
  ctx.stroke();
}

// a soft shadow that shrinks and fades as the character leaves the ground: hops read at a glance
function drawShadow(ctx: CanvasRenderingContext2D, f: SceneFrame): void {
  const e = characterExtent(f.drawing, f.poses);
  if (!Number.isFinite(e.minX)) return;
  // on the surface under the character: a step's top, a pit's floor, else the ground
  const under = surfaceAt(f.world ?? null, (e.minX + e.maxX) / 2);
  const lift = Math.max(0, e.minY - under);
  const fade = Math.max(0, 1 - lift / Math.max(0.05, e.maxY - e.minY));
  const [cx, gy] = worldToScreen(f.camera, (e.minX + e.maxX) / 2, under);
  const rx = ((e.maxX - e.minX) / 2) * f.camera.ppm * (0.6 + 0.4 * fade);
  if (rx < 1) return;
  ctx.save();
  ctx.globalAlpha = 0.45 * fade + 0.1;
  ctx.fillStyle = '#0b0d11';
  ctx.beginPath();
  ctx.ellipse(cx, gy + 1, rx, Math.max(2, rx * 0.12), 0, 0, Math.PI * 2);
  ctx.fill();
  ctx.restore();
}

function drawInputSquare(ctx: CanvasRenderingContext2D, sq: Square, input: Input | null, axes: SceneFrame['axes']): void {
  ctx.save();
  ctx.fillStyle = 'rgba(255, 255, 255, 0.025)';
  ctx.fillRect(sq.x, sq.y, sq.size, sq.size);
  ctx.strokeStyle = 'rgba(255, 255, 255, 0.16)';
  ctx.lineWidth = 1;
  ctx.setLineDash([6, 6]);
  ctx.strokeRect(Math.round(sq.x) + 0.5, Math.round(sq.y) + 0.5, Math.round(sq.size), Math.round(sq.size));
  ctx.setLineDash([]);
  ctx.fillStyle = 'rgba(255, 255, 255, 0.42)';
  ctx.font = '11px system-ui, sans-serif';
  if (!axes) {
    ctx.textBaseline = 'top';
    ctx.textAlign = 'right';
    ctx.fillText('u →', sq.x + sq.size - 4, sq.y + sq.size + 4);
    ctx.fillText('v ↑', sq.x - 6, sq.y + 2);
  }
  if (input) {
    const p = inputToPoint(input, sq);
    ctx.strokeStyle = 'rgba(100, 224, 255, 0.8)';
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    ctx.arc(p.x, p.y, 7, 0, Math.PI * 2);
    ctx.moveTo(p.x - 11, p.y);
    ctx.lineTo(p.x - 4, p.y);
    ctx.moveTo(p.x + 4, p.y);
    ctx.lineTo(p.x + 11, p.y);
    ctx.moveTo(p.x, p.y - 11);
    ctx.lineTo(p.x, p.y - 4);
    ctx.moveTo(p.x, p.y + 4);
    ctx.lineTo(p.x, p.y + 11);
    ctx.stroke();
  }
  ctx.restore();
}

/**
 * Each direction's meaning inside the input square, where `labels` places it: up at the top
 * edge's middle, the rest along the bottom edge, each slid along its edge off `avoid` (what the
 * predictions draw; core/square-labels.ts says why). Drawn over the layers under the miniatures,
 * so the key poses standing in the bottom corners do not hide them, and with a halo of the
 * backdrop's colour that keeps them legible over those poses' lines.
 */
export function drawSquareLabels(ctx: CanvasRenderingContext2D, sq: Square, axes: NonNullable<SceneFrame['axes']>, labels: SquareLabels, avoid: readonly Box[]): void {
  ctx.save();
  ctx.font = '11px system-ui, sans-serif';
  ctx.fillStyle = 'rgba(255, 255, 255, 0.5)';
  ctx.strokeStyle = 'rgba(26, 30, 38, 0.85)';
  ctx.lineWidth = 3;
  ctx.lineJoin = 'round';
  const words: Record<LabelName, string> = { up: `↑ ${axes.up}`, left: `← ${axes.left}`, right: `${axes.right} →`, down: `↓ ${axes.down}` };
  const width = (t: string) => ctx.measureText(t).width;
  const at = labels.place(sq, { up: width(words.up), left: width(words.left), right: width(words.right), down: width(words.down) }, avoid);
  ctx.textAlign = 'left';
  for (const name of ['up', 'left', 'right', 'down'] as const) {
    const b = at[name];
    // the up label hangs from its top, the others stand on their bottom line
    ctx.textBaseline = name === 'up' ? 'top' : 'bottom';
    const y = name === 'up' ? b.y : b.y + b.h;
    ctx.strokeText(words[name], b.x, y);
    ctx.fillText(words[name], b.x, y);
  }
  ctx.restore();
}

// the held input: a ring big enough to aim at, in the warm colour of "waiting for you"
function drawHeld(ctx: CanvasRenderingContext2D, p: Point): void {
  ctx.save();
  ctx.strokeStyle = 'rgba(255, 196, 92, 0.95)';
  ctx.lineWidth = 2;
  ctx.beginPath();
  ctx.arc(p.x, p.y, 13, 0, Math.PI * 2);
  ctx.stroke();
  ctx.fillStyle = 'rgba(255, 196, 92, 0.16)';
  ctx.fill();
  ctx.restore();
}

export function drawScene(ctx: CanvasRenderingContext2D, f: SceneFrame): void {
  drawBackdrop(ctx, f);
  if (f.world) drawWorld(ctx, f.camera, f.world);
  if (f.inputSquare) drawInputSquare(ctx, f.inputSquare, f.input, f.axes ?? null);
  if (f.held) drawHeld(ctx, f.held);
  drawShadow(ctx, f);
  const map = cameraMap(f.camera);
  if (f.ghost) drawCharacter(ctx, f.ghost.drawing, f.ghost.poses, map, GHOST_STYLE);
  drawCharacter(ctx, f.drawing, f.poses, map, styleFor(f.drawing));
  if (f.target) drawWireframe(ctx, f.drawing, f.target, map, WIRE_STYLE);
}

/** What an overlay layer may read: the frame's geometry and the predictions on screen. */
export interface OverlayFrame {
  camera: Camera;
  /** the input square (even when its outline is hidden) */
  square: Square;
  /** where the samples are centred, CSS px */
  cursor: Point;
  /** the displayed predictions, null when none */
  predictions: DisplayedSet | null;
  /** the world's pieces, for a layer that stands something on them; null or absent: the flat ground */
  world?: WorldShape | null;
}

/**
 * A layer drawn over everything else, e.g. automatic control's dot at the input it chose. Each
 * gets the context in CSS px and must leave its state as it found it (save/restore).
 */
export type OverlayLayer = (ctx: CanvasRenderingContext2D, f: OverlayFrame) => void;

export function drawOverlays(ctx: CanvasRenderingContext2D, layers: readonly OverlayLayer[], f: OverlayFrame): void {
  for (const layer of layers) layer(ctx, f);
}
