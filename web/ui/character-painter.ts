// Draws a character — solid, or as the wireframe of a pose — from plain data: its drawing
// (core/character.ts), poses ([x, y, angle] per link, world metres) and a world → screen map.
// The same function draws the main character and, later, the prediction miniatures.
import { toWorld, type CharacterDrawing, type CharacterStyleName, type Shape, type Vec2 } from '../core/character';

/** World (metres, y up) → screen (CSS px, y down): sx = ox + x·scale, sy = oy − y·scale. */
export interface ScreenMap {
  ox: number;
  oy: number;
  scale: number;
}

/**
 * A map that puts world point `origin` (metres) at screen point `at` (CSS px), `scale` px per metre:
 * how a prediction miniature is drawn at its sample's input location.
 */
export function mapAround(origin: readonly [number, number], at: { x: number; y: number }, scale: number): ScreenMap {
  return { ox: at.x - origin[0] * scale, oy: at.y + origin[1] * scale, scale };
}

export interface CharacterStyle {
  /** near-side links */
  body: string;
  /** far-side links (the biped's far leg) */
  far: string;
  outline: string;
  /** outline width, CSS px (not scaled: stays legible on miniatures) */
  outlinePx: number;
  /** joint pins */
  pin: string;
  /** a lamp bulb's colour and halo; null draws it like the body */
  bulb: string | null;
  halo: string | null;
  alpha: number;
}

export interface WireStyle {
  color: string;
  widthPx: number;
  alpha: number;
}

const PAPER_STYLE: CharacterStyle = {
  body: '#e7e3da',
  far: '#9c978c',
  outline: '#2a2d33',
  outlinePx: 1.5,
  pin: '#4a4f59',
  bulb: '#fff4c2',
  halo: 'rgba(255, 226, 140, 0.35)',
  alpha: 1,
};

const SKIN_STYLE: CharacterStyle = {
  body: '#e2b48f',
  far: '#9a765c',
  outline: '#2a2d33',
  outlinePx: 1.5,
  pin: '#4a4f59',
  bulb: null,
  halo: null,
  alpha: 1,
};

export const WIRE_STYLE: WireStyle = { color: '#64e0ff', widthPx: 1.5, alpha: 0.9 };

/** One palette per style a character's JSON may name (display.style). */
const STYLES: Readonly<Record<CharacterStyleName, CharacterStyle>> = { paper: PAPER_STYLE, skin: SKIN_STYLE };

/** The character's own palette, by the style its data names. */
export function styleFor(drawing: Pick<CharacterDrawing, 'style'>): CharacterStyle {
  return STYLES[drawing.style];
}

/** A single-colour translucent style (prediction miniatures, ghosts). */
export function tintStyle(color: string, alpha: number): CharacterStyle {
  return { body: color, far: color, outline: 'rgba(0,0,0,0.5)', outlinePx: 1, pin: color, bulb: null, halo: null, alpha };
}

function screen(map: ScreenMap, poses: ArrayLike<number>, link: number, p: Vec2): [number, number] {
  const [x, y] = toWorld(poses, link, p);
  return [map.ox + x * map.scale, map.oy - y * map.scale];
}

function polyPath(ctx: CanvasRenderingContext2D, map: ScreenMap, poses: ArrayLike<number>, link: number, points: readonly Vec2[]): void {
  ctx.beginPath();
  points.forEach((p, k) => {
    const [x, y] = screen(map, poses, link, p);
    if (k === 0) ctx.moveTo(x, y);
    else ctx.lineTo(x, y);
  });
  ctx.closePath();
}

function segment(ctx: CanvasRenderingContext2D, a: [number, number], b: [number, number]): void {
  ctx.beginPath();
  ctx.moveTo(a[0], a[1]);
  ctx.lineTo(b[0], b[1]);
}

// bulbs first, so the shade that holds them covers their back half
const byLayer = (shapes: readonly Shape[]) => [...shapes].sort((a, b) => Number(b.kind === 'bulb') - Number(a.kind === 'bulb'));

/** The character, solid, at `poses`. */
export function drawCharacter(
  ctx: CanvasRenderingContext2D,
  drawing: CharacterDrawing,
  poses: ArrayLike<number>,
  map: ScreenMap,
  style: CharacterStyle,
): void {
  ctx.save();
  ctx.globalAlpha = style.alpha;
  ctx.lineJoin = 'round';
  ctx.lineCap = 'round';
  for (const i of drawing.order) {
    const link = drawing.links[i]!;
    const fill = link.far ? style.far : style.body;
    for (const s of byLayer(link.shapes)) drawShape(ctx, s, { map, poses, link: i, fill, style });
  }
  for (const pin of drawing.pins) {
    const [x, y] = screen(map, poses, pin.link, pin.at);
    const r = Math.max(1.5, 0.006 * map.scale);
    ctx.beginPath();
    ctx.arc(x, y, r, 0, Math.PI * 2);
    ctx.fillStyle = style.pin;
    ctx.fill();
  }
  ctx.restore();
}

interface ShapeFrame {
  map: ScreenMap;
  poses: ArrayLike<number>;
  link: number;
  fill: string;
  style: CharacterStyle;
}

function drawShape(ctx: CanvasRenderingContext2D, s: Shape, f: ShapeFrame): void {
  const { map, poses, link: i, fill, style } = f;
  switch (s.kind) {
    case 'poly':
      polyPath(ctx, map, poses, i, s.points);
      ctx.fillStyle = fill;
      ctx.fill();
      ctx.strokeStyle = style.outline;
      ctx.lineWidth = style.outlinePx;
      ctx.stroke();
      return;
    case 'capsule': {
      // a capsule is a fat round-capped segment: outline first, body over it
      const a = screen(map, poses, i, s.a), b = screen(map, poses, i, s.b);
      const w = 2 * s.r * map.scale;
      segment(ctx, a, b);
      ctx.strokeStyle = style.outline;
      ctx.lineWidth = w + 2 * style.outlinePx;
      ctx.stroke();
      segment(ctx, a, b);
      ctx.strokeStyle = fill;
      ctx.lineWidth = Math.max(1, w);
      ctx.stroke();
      return;
    }
    case 'head':
    case 'bulb':
      return drawRound(ctx, s, f);
  }
}

// a head (with an eye: characters face +x, which a side view otherwise cannot say) or a lamp's bulb (with its halo)
function drawRound(ctx: CanvasRenderingContext2D, s: Extract<Shape, { kind: 'head' | 'bulb' }>, f: ShapeFrame): void {
  const { map, poses, link: i, fill, style } = f;
  const [x, y] = screen(map, poses, i, s.c);
  const r = s.r * map.scale;
  if (s.kind === 'bulb' && style.halo) {
    const g = ctx.createRadialGradient(x, y, r * 0.5, x, y, r * 3.2);
    g.addColorStop(0, style.halo);
    g.addColorStop(1, 'rgba(255, 226, 140, 0)');
    ctx.fillStyle = g;
    ctx.beginPath();
    ctx.arc(x, y, r * 3.2, 0, Math.PI * 2);
    ctx.fill();
  }
  ctx.beginPath();
  ctx.arc(x, y, r, 0, Math.PI * 2);
  ctx.fillStyle = s.kind === 'bulb' && style.bulb ? style.bulb : fill;
  ctx.fill();
  ctx.strokeStyle = style.outline;
  ctx.lineWidth = style.outlinePx;
  ctx.stroke();
  if (s.kind === 'head' && r > 6) {
    const [ex, ey] = screen(map, poses, i, [s.c[0] + s.r * 0.45, s.c[1] + s.r * 0.15]);
    ctx.beginPath();
    ctx.arc(ex, ey, Math.max(1.2, r * 0.11), 0, Math.PI * 2);
    ctx.fillStyle = style.outline;
    ctx.fill();
  }
}

/** The character's outline at `poses`, in thin lines: the desired pose, attached to the character. */
export function drawWireframe(
  ctx: CanvasRenderingContext2D,
  drawing: CharacterDrawing,
  poses: ArrayLike<number>,
  map: ScreenMap,
  style: WireStyle,
): void {
  ctx.save();
  ctx.globalAlpha = style.alpha;
  ctx.strokeStyle = style.color;
  ctx.fillStyle = style.color;
  ctx.lineWidth = style.widthPx;
  ctx.lineJoin = 'round';
  ctx.lineCap = 'round';
  const dot = (p: [number, number], r: number) => {
    ctx.beginPath();
    ctx.arc(p[0], p[1], r, 0, Math.PI * 2);
    ctx.fill();
  };
  for (const i of drawing.order) {
    for (const s of drawing.links[i].shapes) {
      switch (s.kind) {
        case 'poly':
          polyPath(ctx, map, poses, i, s.points);
          ctx.stroke();
          break;
        case 'capsule': {
          // the bone, with its ends marked: reads as a skeleton, hides little of the body under it
          const a = screen(map, poses, i, s.a), b = screen(map, poses, i, s.b);
          segment(ctx, a, b);
          ctx.stroke();
          dot(a, style.widthPx * 1.6);
          dot(b, style.widthPx * 1.6);
          break;
        }
        case 'head':
        case 'bulb': {
          const [x, y] = screen(map, poses, i, s.c);
          ctx.beginPath();
          ctx.arc(x, y, s.r * map.scale, 0, Math.PI * 2);
          ctx.stroke();
          break;
        }
      }
    }
  }
  ctx.restore();
}
