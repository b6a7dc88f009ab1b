// The draft on the live Sim: while the editor is open the draft is given to the main Sim under
// PREVIEW_NAME and its input held at the selected key pose, so the real character shows the pose
// being edited; closing gives the Sim back the mapping it was performing. No DOM.
import type { PhysicsSim } from '../physics-port';
import { messageOf } from '../text';
import type { MappingDraft } from './draft';
import { maxMappings, PREVIEW_NAME } from './spec';

/** What the editor needs of the live Sim. */
export type EditorSim = Pick<PhysicsSim, 'mappings' | 'mapping' | 'addMapping' | 'setMapping' | 'setInput' | 'targetPoses' | 'setMirror'>;

export class SimPreview {
  private sim: EditorSim | null = null;
  /** what the Sim was last given, so the per-frame re-assertion costs no parse when nothing changed */
  private given = '';
  private performing: string | null = null;

  /** `live` gives the live Sim; a reset may replace it, and the preview is given to the new one. */
  constructor(private readonly live: () => EditorSim) {}

  /**
   * Shows `draft` on the live Sim; `replacing` is the saved mapping it changes (it previews as
   * itself when the Sim has no room for the editor's own). Null, or why the character cannot show it.
   */
  show(draft: MappingDraft, character: string, replacing: string | null): string | null {
    const sim = this.live();
    if (sim !== this.sim) {
      this.sim = sim;
      this.given = '';
      this.performing = safe(() => sim.mapping());
      sim.setMirror(false);
    }
    const have = sim.mappings();
    const as = have.includes(PREVIEW_NAME) || have.length < maxMappings() ? PREVIEW_NAME : replacing && have.includes(replacing) ? replacing : null;
    if (as === null) return `${character} holds ${maxMappings()} mappings already, so the character cannot show this one; delete a custom mapping to make room.`;
    try {
      const json = draft.jsonAs(as);
      if (json !== this.given || sim.mapping() !== as) {
        sim.addMapping(json);
        this.given = json;
      }
      sim.setMapping(as);
      const [u, v] = draft.inputOf();
      sim.setInput(u, v);
      return null;
    } catch (e) {
      return `The character cannot show this pose: ${messageOf(e)}`;
    }
  }

  /** The editor closes: the Sim performs its own mapping again (the app reinstalls it anyway). */
  release(): void {
    const sim = this.sim;
    const performing = this.performing;
    if (sim && sim === safe(() => this.live()) && performing && performing !== PREVIEW_NAME) safe(() => sim.setMapping(performing));
    this.sim = null;
    this.given = '';
  }
}

export function safe<T>(f: () => T): T | null {
  try {
    return f();
  } catch {
    return null;
  }
}
