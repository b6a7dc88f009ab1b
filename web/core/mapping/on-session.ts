// The mapping editor on the performer's session, without the DOM: what the editor reads of the
// session, opening it (the Sim stands still and the stage shows the key pose being edited) and
// closing it (the performance goes on where it was; after a save or a delete, with the stored
// mappings). The page (ui/mapping-editor/stage.ts) and the tests wire the two the same way.
import type { Physics } from '../physics-port';
import type { Session } from '../session';
import type { EditorHost, EditorSession, TrialSim } from './editing';
import type { CustomMappings } from './store';

export interface SessionEditorParts {
  store: CustomMappings;
  /** canvas CSS px → world metres, null before the first frame has placed the camera */
  canvasToWorld: EditorHost['canvasToWorld'];
  /** Sims for Try, each a fresh one of its own; absent: no Try */
  physics?: Pick<Physics<TrialSim>, 'create'>;
}

/** The editor's host on `session`. */
export function sessionEditorHost(session: Session, parts: SessionEditorParts): EditorHost {
  const { physics } = parts;
  return {
    character: () => session.character,
    spec: (name) => session.catalog.get(name).editor,
    sim: () => session.liveSim,
    store: parts.store,
    canvasToWorld: parts.canvasToWorld,
    ...(physics ? { trialSim: (character: string) => physics.create(character) } : {}),
    tempo: () => session.tempo,
    onClosed: (_saved, storeChanged) => session.endEditing(storeChanged),
    onSaved: (name) => void session.selectMapping(name),
  };
}

/** Opens `editor` (on `from`, by default the mapping being performed) with `session` standing still under it. */
export function openEditor(session: Session, editor: EditorSession, from?: string): void {
  if (editor.isOpen) return;
  session.beginEditing(() => editor.shown());
  editor.open(from);
}
