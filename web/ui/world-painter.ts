// Draws the world's pieces over the stage's ground: a gap's pit cut into it, each box, step and
// ramp as a block of lighter stone with its top edge lit like the ground line, and a piece with
// friction of its own labelled with its μ, so a slippery ramp is known before it is tried.
import { worldToScreen, type Camera } from '../core/camera';
import type { WorldShape } from '../core/world';

const PIT = '#11141a';
const STONE = '#57606e';
const STONE_EDGE = '#d5dbe4';
const SLIPPERY = '#9fd4ff';

export function drawWorld(ctx: CanvasRenderingContext2D, cam: Camera, shape: WorldShape): void {
  ctx.save();
  for (const [a, b, depth] of shape.pits) {
    const [x0, y0] = worldToScreen(cam, a, 0);
    const [x1, y1] = worldToScreen(cam, b, -depth);
    ctx.fillStyle = PIT;
    ctx.fillRect(x0, y0 - 1, x1 - x0, y1 - y0 + 1);
    ctx.strokeStyle = STONE_EDGE;
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(x0, y0);
    ctx.lineTo(x0, y1);
    ctx.lineTo(x1, y1);
    ctx.lineTo(x1, y0);
    ctx.stroke();
  }
  for (const p of shape.polygons) {
    if (p.points.length < 3) continue;
    const pts = p.points.map(([x, y]) => worldToScreen(cam, x, y));
    ctx.fillStyle = STONE;
    ctx.beginPath();
    pts.forEach(([x, y], i) => (i === 0 ? ctx.moveTo(x, y) : ctx.lineTo(x, y)));
    ctx.closePath();
    ctx.fill();
    ctx.strokeStyle = 'rgba(20, 23, 29, 0.6)';
    ctx.lineWidth = 1;
    ctx.stroke();
    // the surfaces a character stands on: every edge but the bottom, lit
    ctx.strokeStyle = p.mu === null ? STONE_EDGE : SLIPPERY;
    ctx.lineWidth = 2;
    ctx.beginPath();
    for (let i = 0; i < pts.length; i++) {
      const [ax, ay] = pts[i]!;
      const [bx, by] = pts[(i + 1) % pts.length]!;
      if (p.points[i]![1] === 0 && p.points[(i + 1) % pts.length]![1] === 0) continue;
      ctx.moveTo(ax, ay);
      ctx.lineTo(bx, by);
    }
    ctx.stroke();
    if (p.mu !== null) {
      const [cx, cy] = pts.reduce(([sx, sy], [x, y]) => [sx + x / pts.length, sy + y / pts.length], [0, 0]);
      ctx.fillStyle = SLIPPERY;
      ctx.font = '11px system-ui, sans-serif';
      ctx.textAlign = 'center';
      ctx.textBaseline = 'middle';
      ctx.fillText(`μ ${p.mu}`, cx, cy);
    }
  }
  ctx.restore();
}
