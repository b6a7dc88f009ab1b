// Paints the prediction miniatures of a layout (core/predictions/miniature-layout.ts) with the
// same painter as the main character: each predicted final pose, tinted by verdict, on its bit of
// ground through its input point; optionally the rollout's strobe as fading wireframes; when the
// set had to move off its inputs, a leader line from each input point to where its miniatures
// stand. The mode-change previews are painted in violet in the same cells, and the set gets one
// label saying which key makes them. A pose that falls before the verdict horizon is amber on a
// dashed ground ("about to fall"); each miniature carries the motion cue, an arrow from its centre
// of mass along its velocity; a culled sample leaves a small ✕ in its cell. Returns what it drew,
// for window.glimpse.
import type { CharacterDrawing } from '../core/character';
import type { CulledMark, MiniatureItem, MiniatureLayout, MiniatureLook } from '../core/predictions/miniature-layout';
import { labelPlace, type Box } from '../core/predictions/screen-box';
import { drawCharacter, drawWireframe, mapAround, tintStyle, type CharacterStyle } from './character-painter';

export interface DrawnMiniature {
  u: number;
  v: number;
  generation: number;
  failed: boolean;
  highlighted: boolean;
  look: MiniatureLook;
  /** the motion cue's arrow as drawn, CSS px; null when none was */
  motion: { from: { x: number; y: number }; to: { x: number; y: number } } | null;
  /** where it stands: its input point, or where the set moved it to, CSS px */
  x: number;
  y: number;
  /** the drawn figure's box, CSS px */
  box: Box;
}

// a pale blue that reads on the dark sky and against the cream lamp; good ones a bright mint (§3.3
// "shown using a brighter colour"); about to fall an amber that reads as a warning, not as failure;
// failed ones, when shown at all, a faint red
export const TINT: Record<MiniatureLook, { color: string; alpha: number }> = {
  ordinary: { color: '#a9bddb', alpha: 0.9 },
  good: { color: '#8cffb4', alpha: 1 },
  falling: { color: '#ffb454', alpha: 0.95 },
  failed: { color: '#ff7b6e', alpha: 0.32 },
};

const STYLES: Record<MiniatureLook, CharacterStyle> = {
  ordinary: { ...tintStyle(TINT.ordinary.color, TINT.ordinary.alpha), outline: '#11151d', outlinePx: 1 },
  good: { ...tintStyle(TINT.good.color, TINT.good.alpha), outline: '#0d2a18', outlinePx: 1 },
  falling: { ...tintStyle(TINT.falling.color, TINT.falling.alpha), outline: '#2e1c05', outlinePx: 1 },
  failed: { ...tintStyle(TINT.failed.color, TINT.failed.alpha), outline: 'rgba(0,0,0,0.4)', outlinePx: 1 },
};

const HALO: CharacterStyle = { ...tintStyle('#0b0e14', 0.55), outline: '#0b0e14', outlinePx: 3.5 };

// the mode-change previews: violet and a little see-through, so they read as "another
// possibility", never as the set the pointer drives now; a good one a lighter violet
const ALT_TINT: Record<MiniatureLook, { color: string; alpha: number }> = {
  ordinary: { color: '#b89cff', alpha: 0.72 },
  good: { color: '#e2b8ff', alpha: 0.9 },
  falling: { color: '#ffb454', alpha: 0.7 },
  failed: { color: '#ff7b6e', alpha: 0.24 },
};
const ALT_STYLES: Record<MiniatureLook, CharacterStyle> = {
  ordinary: { ...tintStyle(ALT_TINT.ordinary.color, ALT_TINT.ordinary.alpha), outline: '#1a1330', outlinePx: 1 },
  good: { ...tintStyle(ALT_TINT.good.color, ALT_TINT.good.alpha), outline: '#1a1330', outlinePx: 1 },
  falling: { ...tintStyle(ALT_TINT.falling.color, ALT_TINT.falling.alpha), outline: '#1a1330', outlinePx: 1 },
  failed: { ...tintStyle(ALT_TINT.failed.color, ALT_TINT.failed.alpha), outline: 'rgba(0,0,0,0.3)', outlinePx: 1 },
};
// the previews' rim is lighter than the ordinary set's: enough to read over the sky and the square
const ALT_HALO: CharacterStyle = { ...tintStyle('#0b0e14', 0.35), outline: '#0b0e14', outlinePx: 2.5 };

const ALT_COLOR = ALT_TINT.good.color;

export interface MiniatureOptions {
  /** draw each rollout's strobe, older poses fainter */
  trails: boolean;
  /** draw the motion cue on each miniature */
  motion: boolean;
}

/** The motion cue's colour: a near-white that reads on every tint, with a dark rim under it. */
export const MOTION_COLOR = '#fff6e0';
/** The culled mark's colour: the failed tint, stronger. */
export const CULLED_COLOR = '#ff7b6e';

// an arrow from the centre of mass along its velocity; a pose at rest gets a dot: "still"
function drawMotion(ctx: CanvasRenderingContext2D, m: NonNullable<MiniatureItem['motion']>): void {
  const dx = m.to.x - m.from.x, dy = m.to.y - m.from.y, len = Math.hypot(dx, dy);
  ctx.lineCap = 'round';
  ctx.lineJoin = 'round';
  for (const [color, width] of [['rgba(11, 14, 20, 0.85)', 4], [MOTION_COLOR, 1.75]] as const) {
    ctx.strokeStyle = color;
    ctx.fillStyle = color;
    ctx.lineWidth = width;
    ctx.globalAlpha = 1;
    ctx.beginPath();
    if (len < 3) {
      ctx.arc(m.from.x, m.from.y, width / 2 + 0.75, 0, Math.PI * 2);
      ctx.fill();
      continue;
    }
    const ux = dx / len, uy = dy / len, head = Math.min(5, 0.45 * len);
    ctx.moveTo(m.from.x, m.from.y);
    ctx.lineTo(m.to.x, m.to.y);
    ctx.moveTo(m.to.x - head * (ux - 0.6 * uy), m.to.y - head * (uy + 0.6 * ux));
    ctx.lineTo(m.to.x, m.to.y);
    ctx.lineTo(m.to.x - head * (ux + 0.6 * uy), m.to.y - head * (uy - 0.6 * ux));
    ctx.stroke();
  }
}

/** A small ✕ where each culled sample's miniature would have stood. */
export function drawCulled(ctx: CanvasRenderingContext2D, marks: readonly CulledMark[]): void {
  const r = 4;
  ctx.save();
  ctx.lineCap = 'round';
  for (const { at } of marks) {
    for (const [color, width, alpha] of [['#0b0e14', 4, 0.6], [CULLED_COLOR, 1.75, 0.9]] as const) {
      ctx.strokeStyle = color;
      ctx.lineWidth = width;
      ctx.globalAlpha = alpha;
      ctx.beginPath();
      ctx.moveTo(at.x - r, at.y - r);
      ctx.lineTo(at.x + r, at.y + r);
      ctx.moveTo(at.x + r, at.y - r);
      ctx.lineTo(at.x - r, at.y + r);
      ctx.stroke();
    }
  }
  ctx.restore();
}

function drawTrail(ctx: CanvasRenderingContext2D, drawing: CharacterDrawing, item: MiniatureItem, layout: MiniatureLayout): void {
  const r = item.prediction.result!;
  if (r.frames === 0) return;
  const map = mapAround([layout.originX, layout.originY], item.anchor, item.scale);
  const per = 3 * r.links;
  const color = TINT[item.look].color;
  for (let f = 0; f < r.frames; f++) {
    // faded by time: the first strobe pose barely there, the last nearly as strong as the miniature
    const alpha = 0.08 + 0.32 * ((f + 1) / r.frames) * TINT[item.look].alpha;
    drawWireframe(ctx, drawing, r.strobe.subarray(f * per, (f + 1) * per), map, { color, widthPx: 1, alpha });
  }
}

// the input point, and a leader to where the set stands when it was moved off it
function drawInput(ctx: CanvasRenderingContext2D, item: MiniatureItem, lifted: boolean, tint: { color: string; alpha: number }): void {
  const { input, at } = item;
  ctx.strokeStyle = tint.color;
  ctx.fillStyle = tint.color;
  ctx.lineWidth = 1;
  if (lifted) {
    ctx.globalAlpha = 0.55 * tint.alpha;
    ctx.beginPath();
    ctx.moveTo(input.x, input.y);
    ctx.lineTo(at.x, at.y);
    ctx.stroke();
    ctx.beginPath();
    ctx.arc(input.x, input.y, 2.5, 0, Math.PI * 2);
    ctx.fill();
  }
  // a tick across the ground where the input stands: between the feet of a pair
  ctx.globalAlpha = 0.8 * tint.alpha;
  ctx.beginPath();
  ctx.moveTo(Math.round(at.x) + 0.5, at.y - 3);
  ctx.lineTo(Math.round(at.x) + 0.5, at.y + 3.5);
  ctx.stroke();
}

function drawGround(ctx: CanvasRenderingContext2D, item: MiniatureItem, tint: { color: string; alpha: number }): void {
  // its own bit of ground: an airborne prediction visibly floats above it; under a pose about to
  // fall the ground breaks up, the warning in a second channel besides the colour
  ctx.globalAlpha = 0.6 * tint.alpha;
  ctx.strokeStyle = tint.color;
  ctx.lineWidth = item.look === 'falling' ? 1.5 : 1;
  ctx.setLineDash(item.look === 'falling' ? [3, 3] : []);
  ctx.beginPath();
  ctx.moveTo(item.ground.x0, Math.round(item.ground.y) + 0.5);
  ctx.lineTo(item.ground.x1, Math.round(item.ground.y) + 0.5);
  ctx.stroke();
  ctx.setLineDash([]);
}

function record(item: MiniatureItem, motion: boolean): DrawnMiniature {
  const p = item.prediction;
  const m = motion && item.motion ? { from: { ...item.motion.from }, to: { ...item.motion.to } } : null;
  return { u: p.u, v: p.v, generation: p.generation, failed: p.failed, highlighted: p.highlighted, look: item.look, motion: m, x: item.at.x, y: item.at.y, box: { ...item.box } };
}

/** The ordinary set of `layout`, in its drawing order; one entry per item. */
export function drawMiniatures(ctx: CanvasRenderingContext2D, drawing: CharacterDrawing, layout: MiniatureLayout, o: MiniatureOptions): DrawnMiniature[] {
  const drawn: DrawnMiniature[] = [];
  ctx.save();
  for (const item of layout.items) {
    const tint = TINT[item.look];
    drawInput(ctx, item, layout.lifted, tint);
    drawGround(ctx, item, tint);
    ctx.globalAlpha = 1;
    if (o.trails) drawTrail(ctx, drawing, item, layout);
    const map = mapAround([layout.originX, layout.originY], item.anchor, item.scale);
    const final = item.prediction.result!.final;
    // a dark rim first: the miniature stays readable over the sky, the ground and the main character
    if (item.look !== 'failed') drawCharacter(ctx, drawing, final, map, HALO);
    drawCharacter(ctx, drawing, final, map, STYLES[item.look]);
    if (o.motion && item.motion) drawMotion(ctx, item.motion);
    drawn.push(record(item, o.motion));
  }
  ctx.restore();
  drawCulled(ctx, layout.culled);
  return drawn;
}

/**
 * The mode-change previews of `layout`, in violet, each in its input's cell beside (or above) the
 * ordinary miniature; drawn before the ordinary set so that one stays on top. One entry per item.
 */
export function drawAlternates(ctx: CanvasRenderingContext2D, drawing: CharacterDrawing, layout: MiniatureLayout, o: Pick<MiniatureOptions, 'motion'>): DrawnMiniature[] {
  const drawn: DrawnMiniature[] = [];
  ctx.save();
  // each input's pair on a faint backing of its own: two futures of one input, apart from the next
  ctx.fillStyle = 'rgba(12, 10, 24, 0.42)';
  for (const g of layout.groups) {
    ctx.beginPath();
    ctx.roundRect(g.x, g.y, g.w, g.h, 5);
    ctx.fill();
  }
  for (const item of layout.alternates) {
    const tint = ALT_TINT[item.look];
    if (layout.lifted) drawInput(ctx, item, true, tint);
    drawGround(ctx, item, tint);
    ctx.globalAlpha = 1;
    const map = mapAround([layout.originX, layout.originY], item.anchor, item.scale);
    const final = item.prediction.result!.final;
    if (item.look !== 'failed') drawCharacter(ctx, drawing, final, map, ALT_HALO);
    drawCharacter(ctx, drawing, final, map, ALT_STYLES[item.look]);
    if (o.motion && item.motion) drawMotion(ctx, item.motion);
    drawn.push(record(item, o.motion));
  }
  ctx.restore();
  return drawn;
}

const LABEL_FONT = '11px system-ui, sans-serif';
const LABEL_H = 19;

/** The previews' one marker, placed: its box, the key and what it does, and the key cap's width. */
export interface AltMarker {
  box: Box;
  key: string;
  what: string;
  capW: number;
}

/**
 * Where the previews' one marker goes: next to the set (under it, else over it, never on
 * automatic control's dot), sized to the key as a violet key cap and what it does, e.g.
 * [Tab] swap legs. Null when there is nothing to label.
 */
export function placeAltLabel(
  ctx: CanvasRenderingContext2D,
  mode: { key: string; label: string },
  layout: MiniatureLayout,
  bounds: Box,
  avoid: readonly { x: number; y: number; r: number }[] = [],
): AltMarker | null {
  if (!layout.footprint || layout.alternates.length === 0) return null;
  const prefix = `${mode.key}: `;
  const what = mode.label.startsWith(prefix) ? mode.label.slice(prefix.length) : mode.label;
  ctx.save();
  ctx.font = LABEL_FONT;
  const capW = Math.ceil(ctx.measureText(mode.key).width) + 8;
  const textW = Math.ceil(ctx.measureText(what).width);
  ctx.restore();
  const box = labelPlace(layout.footprint, { w: 4 + capW + 5 + textW + 6, h: LABEL_H }, bounds, avoid);
  return { box, key: mode.key, what, capW };
}

/** Draws the previews' marker where `placeAltLabel` put it. */
export function drawAltLabel(ctx: CanvasRenderingContext2D, m: AltMarker): void {
  const { box: b, capW } = m;
  ctx.save();
  ctx.font = LABEL_FONT;
  const x = Math.round(b.x) + 0.5, y = Math.round(b.y) + 0.5;
  ctx.globalAlpha = 0.92;
  ctx.fillStyle = '#1a1330';
  ctx.strokeStyle = ALT_COLOR;
  ctx.lineWidth = 1;
  ctx.beginPath();
  ctx.roundRect(x, y, b.w, b.h, 4);
  ctx.fill();
  ctx.stroke();
  // the key cap: filled violet, dark letters, as a key reads
  ctx.globalAlpha = 1;
  ctx.fillStyle = ALT_COLOR;
  ctx.beginPath();
  ctx.roundRect(x + 3, y + 3, capW, b.h - 6, 3);
  ctx.fill();
  ctx.textAlign = 'left';
  ctx.textBaseline = 'middle';
  ctx.fillStyle = '#1a1330';
  ctx.fillText(m.key, x + 7, y + b.h / 2 + 0.5);
  ctx.fillStyle = ALT_COLOR;
  ctx.fillText(m.what, x + 4 + capW + 5, y + b.h / 2 + 0.5);
  ctx.restore();
}
