// Automatic control's input on screen: the paper's red dot (Figure 6), at the (u, v) it chose in
// the input square, drawn over everything. Saturated — no pair of samples brackets the target, so
// the input is clamped to the best sample — it turns into a hollow orange ring: the performer
// should widen the spacing or move the pointer.
import type { AutoInput } from '../core/control/autocontrol';
import { inputToPoint } from '../core/input';
import type { OverlayLayer } from './presenter';

export const AUTO_DOT_RADIUS = 7;
export const AUTO_RED = '#ff2a2a';
export const AUTO_SATURATED = '#ff9f1a';

/** An overlay layer that draws `current()`'s input, if any. */
export function autoDotLayer(current: () => AutoInput | null): OverlayLayer {
  return (ctx, f) => {
    const a = current();
    if (!a) return;
    const p = inputToPoint(a, f.square);
    ctx.save();
    // a thin line from the performer's cursor along the controlled axis: which input is automatic
    ctx.strokeStyle = 'rgba(255, 80, 80, 0.45)';
    ctx.lineWidth = 1;
    ctx.setLineDash([3, 3]);
    ctx.beginPath();
    ctx.moveTo(f.cursor.x, f.cursor.y);
    ctx.lineTo(p.x, p.y);
    ctx.stroke();
    ctx.setLineDash([]);
    ctx.beginPath();
    ctx.arc(p.x, p.y, AUTO_DOT_RADIUS, 0, Math.PI * 2);
    if (a.saturated) {
      ctx.strokeStyle = AUTO_SATURATED;
      ctx.lineWidth = 3;
      ctx.stroke();
    } else {
      // a dark rim keeps it readable over the sky and over a miniature
      ctx.fillStyle = AUTO_RED;
      ctx.fill();
      ctx.strokeStyle = 'rgba(20, 0, 0, 0.8)';
      ctx.lineWidth = 1.5;
      ctx.stroke();
    }
    ctx.restore();
  };
}
