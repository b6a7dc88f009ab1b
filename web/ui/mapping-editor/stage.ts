// The mapping editor on the page: its panel, its presses on the stage, its overlay layer, and
// opening and closing it around the session (core/mapping/on-session.ts): while it is open the
// Sim stands still and the stage shows the key pose being edited.
import { screenToWorld, type Camera } from '../../core/camera';
import type { Square } from '../../core/input';
import type { EditorOverlay, EditorSession } from '../../core/mapping/editing';
import { openEditor, sessionEditorHost } from '../../core/mapping/on-session';
import type { CustomMappings } from '../../core/mapping/store';
import type { Session } from '../../core/session';
import { simPhysics } from '../../core/sim-physics';
import type { OverlayLayer } from '../presenter';
import { routeEditorPointer } from './canvas';
import { drawMappingEditorOverlay } from './overlay';
import { mountMappingEditor } from './panel';

export interface EditorOnStage {
  readonly editor: EditorSession;
  /** E: open on the mapping being performed, or close (cancel) */
  toggle(): void;
  /** draws the editor over the scene while open */
  readonly layer: OverlayLayer;
  /** the overlay as last drawn, null when none */
  drawn(): EditorOverlay | null;
}

export function editorOnStage(o: {
  container: HTMLElement;
  canvas: HTMLCanvasElement;
  session: Session;
  mappings: CustomMappings;
  /** the camera of the last frame drawn */
  camera(): Camera | null;
  square(): Square;
}): EditorOnStage {
  const { session } = o;
  let drawn: EditorOverlay | null = null;
  let lastFrame: number | null = null;
  const { session: editor } = mountMappingEditor(
    o.container,
    sessionEditorHost(session, {
      store: o.mappings,
      canvasToWorld: (px, py) => ((cam) => (cam ? screenToWorld(cam, px, py) : null))(o.camera()),
      physics: simPhysics,
    }),
  );
  routeEditorPointer(o.canvas, editor, () => drawn, o.square);
  return {
    editor,
    toggle() {
      if (editor.isOpen) return editor.close();
      openEditor(session, editor);
    },
    layer(ctx, f) {
      // a try runs on the frames' real time, at the performer's tempo
      const now = performance.now();
      drawn = editor.overlay(lastFrame === null ? 0 : (now - lastFrame) / 1000);
      lastFrame = drawn ? now : null;
      if (drawn) drawMappingEditorOverlay(ctx, drawn, { camera: f.camera, square: f.square, drawing: session.drawing });
    },
    drawn: () => drawn,
  };
}
