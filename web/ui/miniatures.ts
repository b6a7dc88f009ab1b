// Paints the prediction miniatures of a layout (core/miniature-layout.ts) with the same painter as
// the main character: each predicted final pose, tinted by verdict, on a short ground mark at its
// input point; optionally the rollout's strobe as fading wireframes; for touch, a leader line from
// each input point to its lifted miniature. Returns what it drew, for window.glimpse.
import type { CharacterDrawing } from '../core/character';
import type { MiniatureItem, MiniatureLayout, MiniatureLook } from '../core/predictions/miniature-layout';
import { drawCharacter, drawWireframe, mapAround, tintStyle, type CharacterStyle } from './character-painter';

export interface DrawnMiniature {
  u: number;
  v: number;
  generation: number;
  failed: boolean;
  highlighted: boolean;
  /** where it stands, CSS px */
  x: number;
  y: number;
}

// a pale blue that reads on the dark sky and against the cream lamp; good ones a bright mint (§3.3
// "shown using a brighter colour"); failed ones, when shown at all, a faint red
const TINT: Record<MiniatureLook, { color: string; alpha: number }> = {
  ordinary: { color: '#a9bddb', alpha: 0.9 },
  good: { color: '#8cffb4', alpha: 1 },
  failed: { color: '#ff7b6e', alpha: 0.32 },
};

const STYLES: Record<MiniatureLook, CharacterStyle> = {
  ordinary: { ...tintStyle(TINT.ordinary.color, TINT.ordinary.alpha), outline: '#11151d', outlinePx: 1 },
  good: { ...tintStyle(TINT.good.color, TINT.good.alpha), outline: '#0d2a18', outlinePx: 1 },
  failed: { ...tintStyle(TINT.failed.color, TINT.failed.alpha), outline: 'rgba(0,0,0,0.4)', outlinePx: 1 },
};

const HALO: CharacterStyle = { ...tintStyle('#0b0e14', 0.55), outline: '#0b0e14', outlinePx: 3.5 };

// the mode-change previews: violet and see-through, so they read as "another possibility", never
// as the set the pointer drives now
const ALT_TINT: Record<MiniatureLook, { color: string; alpha: number }> = {
  ordinary: { color: '#b89cff', alpha: 0.55 },
  good: { color: '#e2a8ff', alpha: 0.75 },
  failed: { color: '#ff7b6e', alpha: 0.2 },
};
const ALT_STYLES: Record<MiniatureLook, CharacterStyle> = {
  ordinary: { ...tintStyle(ALT_TINT.ordinary.color, ALT_TINT.ordinary.alpha), outline: '#1a1330', outlinePx: 1 },
  good: { ...tintStyle(ALT_TINT.good.color, ALT_TINT.good.alpha), outline: '#1a1330', outlinePx: 1 },
  failed: { ...tintStyle(ALT_TINT.failed.color, ALT_TINT.failed.alpha), outline: 'rgba(0,0,0,0.3)', outlinePx: 1 },
};

export interface MiniatureOptions {
  /** draw each rollout's strobe, older poses fainter */
  trails: boolean;
  /**
   * the mode-change previews: the dimmer violet set, each miniature marked with the key that makes
   * the switch (`marker`, e.g. "Tab"), no leader lines (the ordinary set has them)
   */
  alternate?: { marker: string };
}

// a little key cap on the miniature's bit of ground: this one needs that key pressed
function drawMarker(ctx: CanvasRenderingContext2D, text: string, x: number, y: number, color: string): void {
  ctx.font = '9px system-ui, sans-serif';
  const w = Math.ceil(ctx.measureText(text).width) + 6;
  ctx.globalAlpha = 0.85;
  ctx.fillStyle = '#1a1330';
  ctx.strokeStyle = color;
  ctx.lineWidth = 1;
  ctx.beginPath();
  ctx.roundRect(Math.round(x) + 0.5, Math.round(y) + 2.5, w, 12, 3);
  ctx.fill();
  ctx.stroke();
  ctx.fillStyle = color;
  ctx.textAlign = 'left';
  ctx.textBaseline = 'middle';
  ctx.fillText(text, Math.round(x) + 3.5, Math.round(y) + 8.5);
  ctx.globalAlpha = 1;
}

function drawTrail(ctx: CanvasRenderingContext2D, drawing: CharacterDrawing, item: MiniatureItem, layout: MiniatureLayout): void {
  const r = item.prediction.result!;
  if (r.frames === 0) return;
  const map = mapAround([layout.originX, 0], item.anchor, layout.scale);
  const per = 3 * r.links;
  const color = TINT[item.look].color;
  for (let f = 0; f < r.frames; f++) {
    // faded by time: the first strobe pose barely there, the last nearly as strong as the miniature
    const alpha = 0.08 + 0.32 * ((f + 1) / r.frames) * TINT[item.look].alpha;
    drawWireframe(ctx, drawing, r.strobe.subarray(f * per, (f + 1) * per), map, { color, widthPx: 1, alpha });
  }
}

export function drawMiniatures(ctx: CanvasRenderingContext2D, drawing: CharacterDrawing, layout: MiniatureLayout, o: MiniatureOptions): DrawnMiniature[] {
  const drawn: DrawnMiniature[] = [];
  const groundHalf = Math.max(6, layout.scale * 0.12);
  ctx.save();
  const alt = o.alternate;
  for (const item of layout.items) {
    const { anchor, input } = item;
    const tint = (alt ? ALT_TINT : TINT)[item.look];
    if (layout.lifted && !alt) {
      // the input stays under the finger; a thin leader says which miniature it produces
      ctx.globalAlpha = 0.55 * tint.alpha;
      ctx.strokeStyle = tint.color;
      ctx.lineWidth = 1;
      ctx.beginPath();
      ctx.moveTo(input.x, input.y);
      ctx.lineTo(anchor.x, anchor.y);
      ctx.stroke();
      ctx.beginPath();
      ctx.arc(input.x, input.y, 2.5, 0, Math.PI * 2);
      ctx.fillStyle = tint.color;
      ctx.fill();
    }
    // its own bit of ground: an airborne prediction visibly floats above it
    ctx.globalAlpha = 0.6 * tint.alpha;
    ctx.strokeStyle = tint.color;
    ctx.lineWidth = 1;
    ctx.beginPath();
    ctx.moveTo(anchor.x - groundHalf, anchor.y + 0.5);
    ctx.lineTo(anchor.x + groundHalf, anchor.y + 0.5);
    ctx.stroke();
    ctx.globalAlpha = 1;
    if (o.trails && !alt) drawTrail(ctx, drawing, item, layout);
    const map = mapAround([layout.originX, 0], anchor, layout.scale);
    const final = item.prediction.result!.final;
    // a dark rim first: the miniature stays readable over the sky, the ground and the main character
    if (item.look !== 'failed' && !alt) drawCharacter(ctx, drawing, final, map, HALO);
    drawCharacter(ctx, drawing, final, map, (alt ? ALT_STYLES : STYLES)[item.look]);
    if (alt) drawMarker(ctx, alt.marker, anchor.x + groundHalf + 2, anchor.y - 7, tint.color);
    const p = item.prediction;
    drawn.push({ u: p.u, v: p.v, generation: p.generation, failed: p.failed, highlighted: p.highlighted, x: anchor.x, y: anchor.y });
  }
  ctx.restore();
  return drawn;
}

/**
 * The mode-change previews' legend, below the pattern (the miniatures stand above their inputs,
 * so that is free): a violet key cap with what the switch is, e.g. "Tab: swap legs".
 */
export function drawAltLabel(ctx: CanvasRenderingContext2D, label: string, cursor: { x: number; y: number }, spacing: number): void {
  ctx.save();
  const color = ALT_TINT.good.color;
  ctx.font = '11px system-ui, sans-serif';
  const text = `${label} ▸ violet`;
  const w = Math.ceil(ctx.measureText(text).width) + 10;
  const x = Math.round(cursor.x - w / 2) + 0.5, y = Math.round(cursor.y + spacing + 12) + 0.5;
  ctx.globalAlpha = 0.9;
  ctx.fillStyle = '#1a1330';
  ctx.strokeStyle = color;
  ctx.lineWidth = 1;
  ctx.beginPath();
  ctx.roundRect(x, y, w, 17, 4);
  ctx.fill();
  ctx.stroke();
  ctx.fillStyle = color;
  ctx.textAlign = 'left';
  ctx.textBaseline = 'middle';
  ctx.fillText(text, x + 5, y + 9);
  ctx.restore();
}
