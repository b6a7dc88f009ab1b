// The mapping editor on the page: its panel, its presses on the stage, its overlay layer, and
// opening and closing it around the session (the editor holds the Sim while open; closing
// reinstalls it).
import { screenToWorld, type Camera } from '../../core/camera';
import type { CharacterCatalog } from '../../core/characters';
import type { Square } from '../../core/input';
import type { EditorOverlay, EditorSession } from '../../core/mapping/editing';
import type { CustomMappings } from '../../core/mapping/store';
import type { Session } from '../../core/session';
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
  catalog: CharacterCatalog;
  mappings: CustomMappings;
  /** the camera of the last frame drawn */
  camera(): Camera | null;
  square(): Square;
  /** automatic control lets go while the editor holds the Sim */
  stopControl(): void;
}): EditorOnStage {
  const { session } = o;
  let drawn: EditorOverlay | null = null;
  const { session: editor } = mountMappingEditor(o.container, {
    character: () => session.character,
    spec: (n) => o.catalog.get(n).editor,
    sim: () => session.liveSim,
    store: o.mappings,
    canvasToWorld: (px, py) => ((cam) => (cam ? screenToWorld(cam, px, py) : null))(o.camera()),
    onClosed: () => session.endEditing(),
    onSaved: (name) => session.selectMapping(name),
  });
  routeEditorPointer(o.canvas, editor, () => drawn, o.square);
  return {
    editor,
    toggle() {
      if (editor.isOpen) return editor.close();
      session.beginEditing();
      o.stopControl();
      editor.open();
    },
    layer(ctx, f) {
      drawn = editor.overlay();
      if (drawn) drawMappingEditorOverlay(ctx, drawn, { camera: f.camera, square: f.square, drawing: session.drawing });
    },
    drawn: () => drawn,
  };
}
