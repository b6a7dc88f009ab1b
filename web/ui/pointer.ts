// Pointer Events on the play area → points in its CSS pixels. One code path for mouse, pen and
// touch: a mouse reports moves while hovering; pen and touch report while down, and are captured
// so a drag that leaves the element keeps steering. The pointer type goes along, so the
// miniatures can be lifted clear of a finger (core/callout.ts).
import { wheelNotches } from '../core/sampling';

export function trackPointer(el: HTMLElement, onPoint: (x: number, y: number, pointerType: string) => void): () => void {
  const report = (e: PointerEvent) => {
    const r = el.getBoundingClientRect();
    onPoint(e.clientX - r.left, e.clientY - r.top, e.pointerType);
  };
  const down = (e: PointerEvent) => {
    if (e.pointerType !== 'mouse') el.setPointerCapture(e.pointerId);
    report(e);
  };
  el.addEventListener('pointermove', report);
  el.addEventListener('pointerdown', down);
  return () => {
    el.removeEventListener('pointermove', report);
    el.removeEventListener('pointerdown', down);
  };
}

/**
 * The mouse wheel over the play area → notches, positive for scrolling up (further ahead). Ctrl+wheel
 * stays the browser's zoom; everything else is taken so the page never scrolls under the performer.
 */
export function trackWheel(el: HTMLElement, onNotches: (notches: number) => void): () => void {
  const wheel = (e: WheelEvent) => {
    if (e.ctrlKey || e.metaKey) return;
    e.preventDefault();
    const n = wheelNotches(e.deltaY, e.deltaMode);
    if (n !== 0) onNotches(n);
  };
  el.addEventListener('wheel', wheel, { passive: false });
  return () => el.removeEventListener('wheel', wheel);
}

/**
 * The performer's pointer on the stage: the last point and kind, and the state generation it was
 * seen in (after a reset or a character switch the old position is not applied until it moves).
 * Each move becomes the session's input, unless the mapping editor holds it.
 */
export class PerformerPointer {
  private last: { x: number; y: number; type: string; generation: number } | null = null;

  constructor(
    el: HTMLElement,
    private readonly o: { generation(): number; held(): boolean; input(x: number, y: number): void; moved(x: number, y: number): void },
  ) {
    trackPointer(el, (x, y, type) => {
      this.last = { x, y, type, generation: o.generation() };
      if (!o.held()) o.input(x, y);
      o.moved(x, y);
    });
  }

  /** Where it is, once it moved since the state last jumped, else null; and its kind. */
  now(): { at: { x: number; y: number } | null; type: string } {
    const p = this.last;
    return { at: p && p.generation === this.o.generation() ? { x: p.x, y: p.y } : null, type: p?.type ?? 'mouse' };
  }

  /** The kind of the last pointer event, null before one. */
  get type(): string | null {
    return this.last?.type ?? null;
  }
}
