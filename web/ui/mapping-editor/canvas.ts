// The mapping editor's presses on the stage: they come before performing, so a press on the
// character poses it, and a press on a key pose's ring in the input square picks that key pose.
import type { Square } from '../../core/input';
import type { EditorOverlay, EditorSession } from '../../core/mapping/editing';
import { keyPoseAt } from './overlay';

export function routeEditorPointer(canvas: HTMLCanvasElement, editor: EditorSession, drawn: () => EditorOverlay | null, square: () => Square): void {
  const local = (e: PointerEvent) => {
    const r = canvas.getBoundingClientRect();
    return [e.clientX - r.left, e.clientY - r.top] as const;
  };
  canvas.addEventListener('pointerdown', (e) => {
    if (!editor.isOpen) return;
    const [x, y] = local(e);
    if (editor.pointerDown(x, y)) {
      canvas.setPointerCapture(e.pointerId);
      e.stopImmediatePropagation();
      return;
    }
    const o = drawn();
    const at = o ? keyPoseAt(o, square(), x, y) : null;
    if (at) {
      editor.select(at.col, at.row);
      e.stopImmediatePropagation();
    }
  });
  canvas.addEventListener('pointermove', (e) => {
    if (editor.isOpen && editor.pointerMove(...local(e))) e.stopImmediatePropagation();
  });
  for (const t of ['pointerup', 'pointercancel'] as const) canvas.addEventListener(t, (e) => void (editor.isOpen && editor.pointerUp(...local(e))));
}
