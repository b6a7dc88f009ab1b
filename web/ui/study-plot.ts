// The study's plot on a canvas: one panel per challenge, two rows — success rate and time to
// success — with a bar (the mean) per condition and a dot per participant over it, so a pooled
// file shows both the effect and its spread.
import type { Cell, summarise } from '../core/study/results';

const COLORS = ['#8cffb4', '#a9bddb', '#ffb454', '#c9b2ff', '#ff8f84', '#fff6e0'];
const INK = '#e8ecf3', DIM = '#7d889c', BG = '#121722';

export function drawStudyPlot(canvas: HTMLCanvasElement, s: ReturnType<typeof summarise>): void {
  const dpr = window.devicePixelRatio || 1;
  const w = canvas.clientWidth || 640;
  const panelH = 260;
  const h = Math.max(1, s.challenges.length) * panelH;
  canvas.width = Math.round(w * dpr);
  canvas.height = Math.round(h * dpr);
  canvas.style.height = `${h}px`;
  const ctx = canvas.getContext('2d')!;
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.fillStyle = BG;
  ctx.fillRect(0, 0, w, h);
  ctx.font = '12px system-ui, sans-serif';
  if (s.challenges.length === 0) {
    ctx.fillStyle = DIM;
    ctx.fillText('No attempts yet.', 16, 24);
    return;
  }
  const maxTime = Math.max(1, ...s.cells.flatMap((c) => [c.meanSeconds ?? 0, ...c.participants.map((p) => p.meanSeconds ?? 0)]));
  s.challenges.forEach((challenge, i) => {
    const top = i * panelH;
    ctx.fillStyle = INK;
    ctx.font = '600 13px system-ui, sans-serif';
    ctx.fillText(challenge, 16, top + 20);
    ctx.font = '12px system-ui, sans-serif';
    const cells = s.conditions.map((c) => s.cells.find((x) => x.challenge === challenge && x.condition === c)!);
    const half = (w - 48) / 2;
    row(ctx, cells, s.conditions, { x: 32, y: top + 60, w: half - 16, h: panelH - 100 }, 'success rate', (c) => c.successRate, 1, (v) => `${Math.round(v * 100)} %`);
    row(ctx, cells, s.conditions, { x: 48 + half, y: top + 60, w: half - 16, h: panelH - 100 }, 'time to success, s', (c) => c.meanSeconds, maxTime, (v) => v.toFixed(1));
  });
}

type Box = { x: number; y: number; w: number; h: number };

function row(ctx: CanvasRenderingContext2D, cells: Cell[], conditions: string[], b: Box, title: string, value: (c: Cell | Cell['participants'][number]) => number | null, max: number, label: (v: number) => string): void {
  ctx.fillStyle = DIM;
  ctx.fillText(title, b.x, b.y - 22);
  ctx.strokeStyle = '#2b3342';
  ctx.beginPath();
  ctx.moveTo(b.x, b.y + b.h + 0.5);
  ctx.lineTo(b.x + b.w, b.y + b.h + 0.5);
  ctx.stroke();
  const slot = b.w / Math.max(1, conditions.length);
  cells.forEach((c, k) => {
    const color = COLORS[k % COLORS.length]!;
    const cx = b.x + slot * (k + 0.5);
    const v = value(c);
    if (v !== null) {
      const bh = (v / max) * b.h;
      ctx.globalAlpha = 0.35;
      ctx.fillStyle = color;
      ctx.fillRect(cx - slot * 0.3, b.y + b.h - bh, slot * 0.6, bh);
      ctx.globalAlpha = 1;
      ctx.fillStyle = INK;
      ctx.textAlign = 'center';
      ctx.fillText(label(v), cx, b.y + b.h - bh - 4);
    }
    // each participant's own figure, spread a little across so equal values stay apart
    c.participants.forEach((p, j) => {
      const pv = value(p);
      if (pv === null) return;
      const dx = (j - (c.participants.length - 1) / 2) * Math.min(8, (slot * 0.5) / Math.max(1, c.participants.length));
      ctx.fillStyle = color;
      ctx.beginPath();
      ctx.arc(cx + dx, b.y + b.h - (pv / max) * b.h, 3.5, 0, Math.PI * 2);
      ctx.fill();
    });
    ctx.fillStyle = INK;
    ctx.textAlign = 'center';
    ctx.fillText(`${conditions[k]} (${c.attempts})`, cx, b.y + b.h + 16);
    ctx.textAlign = 'left';
  });
}
