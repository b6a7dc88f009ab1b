// A challenge on the stage: a distance goal's finish line, chequered, standing on the ground (or the
// terrain there) where the centre of mass has to reach, with the distance left written over it.
import { worldToScreen } from '../core/camera';
import { surfaceAt } from '../core/world';
import type { ChallengeState } from '../core/challenges/live-challenge';
import type { OverlayLayer } from './presenter';

/** Height of the finish line's post, m. */
const POST_M = 1.1;

export function finishLine(current: () => ChallengeState | null): OverlayLayer {
  return (ctx, f) => {
    const c = current();
    if (!c || c.finishX === null) return;
    const foot = surfaceAt(f.world ?? null, c.finishX);
    const [x, ground] = worldToScreen(f.camera, c.finishX, foot);
    const [, top] = worldToScreen(f.camera, c.finishX, foot + POST_M);
    const cell = 6;
    ctx.save();
    // a chequered band: reads as "finish" over the sky and the ground alike
    for (let y = top, k = 0; y < ground; y += cell, k++) {
      ctx.fillStyle = k % 2 === 0 ? '#f4f1e8' : '#1b1f27';
      ctx.fillRect(Math.round(x) - cell, y, cell, Math.min(cell, ground - y));
      ctx.fillStyle = k % 2 === 0 ? '#1b1f27' : '#f4f1e8';
      ctx.fillRect(Math.round(x), y, cell, Math.min(cell, ground - y));
    }
    ctx.font = '600 12px system-ui, sans-serif';
    ctx.textAlign = 'center';
    ctx.textBaseline = 'bottom';
    ctx.fillStyle = c.verdict === 'done' ? '#8cffb4' : '#f4f1e8';
    ctx.fillText(c.verdict === 'done' ? 'finish ✓' : 'finish', x, top - 4);
    ctx.restore();
  };
}
