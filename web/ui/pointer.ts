// Pointer Events on the play area → points in its CSS pixels. One code path for mouse, pen and
// touch: a mouse reports moves while hovering; pen and touch report while down, and are captured
// so a drag that leaves the element keeps steering.

export function trackPointer(el: HTMLElement, onPoint: (x: number, y: number) => void): () => void {
  const report = (e: PointerEvent) => {
    const r = el.getBoundingClientRect();
    onPoint(e.clientX - r.left, e.clientY - r.top);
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
