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
