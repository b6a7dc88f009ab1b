// Keeps a canvas's backing store at its CSS size × devicePixelRatio, so lines stay crisp on
// high-DPI screens, and hands out a context that draws in CSS pixels.

export interface Surface {
  ctx: CanvasRenderingContext2D;
  /** CSS px */
  width: number;
  height: number;
  dpr: number;
}

export function surface(canvas: HTMLCanvasElement): Surface {
  const ctx = canvas.getContext('2d', { alpha: false });
  if (!ctx) throw new Error('canvas 2D is not available in this browser');
  return { ctx, width: 1, height: 1, dpr: 1 };
}

/** Call once per frame: resizes only when the layout or the pixel ratio changed. */
export function fit(canvas: HTMLCanvasElement, s: Surface): Surface {
  const dpr = Math.min(4, window.devicePixelRatio || 1);
  const width = Math.max(1, canvas.clientWidth);
  const height = Math.max(1, canvas.clientHeight);
  const pw = Math.round(width * dpr), ph = Math.round(height * dpr);
  if (canvas.width !== pw || canvas.height !== ph) {
    canvas.width = pw;
    canvas.height = ph;
  }
  s.width = width;
  s.height = height;
  s.dpr = dpr;
  s.ctx.setTransform(pw / width, 0, 0, ph / height, 0, 0);
  return s;
}
