// What an editing of a mapping needs from the page (EditorHost) and what it gives its panel to
// show (EditorView): the contract between core/mapping/editing.ts and ui/mapping-editor/.
import type { PhysicsSim } from '../physics-port';
import type { MappingDraft } from './draft';
import type { EditorSpec } from './spec';
import type { CustomMappings } from './store';
import type { TrialSim, TrialState } from './trial';

/** What the editor reads of the live Sim (it never changes it). */
export type EditorSim = Pick<PhysicsSim, 'mapping' | 'linkPoses' | 'com'>;

export interface EditorHost {
  /** the character being performed */
  character(): string;
  /** what the editor needs of a character (the catalog's `editor`) */
  spec(name: string): EditorSpec;
  /** the live Sim, only read: where the character stands, and the mapping it performs */
  sim(): EditorSim;
  store: CustomMappings;
  /** canvas CSS px → world metres, null before the first frame has placed the camera */
  canvasToWorld(px: number, py: number): readonly [number, number] | null;
  /** a fresh Sim of the character for Try (the editor frees it); absent: no Try */
  trialSim?(character: string): TrialSim;
  /** simulated seconds per real second a try runs at: the performer's tempo; 1 when absent */
  tempo?(): number;
  /** after a save, once closed (after onClosed): select the mapping, refresh lists */
  onSaved(name: string): void;
  /**
   * After every close (saved, cancelled or deleted). `storeChanged`: a save or a delete changed the
   * stored mappings, which the live Sim holds, so it should be reinstalled; otherwise nothing of the
   * performance changed while the editor was open.
   */
  onClosed?(saved: string | null, storeChanged: boolean): void;
}

/** What the panel shows: it renders this after every change. */
export interface EditorView {
  character: string;
  spec: EditorSpec;
  draft: MappingDraft;
  /** the source the draft came from: BLANK, `b:name` (built in) or `c:name` (saved) */
  source: string;
  /** the saved mappings it may start from */
  saved: readonly string[];
  /** a saved mapping being changed (Delete applies to it), else null */
  replacing: string | null;
  /** Delete was pressed once: the next press deletes */
  confirmDelete: boolean;
  /** the selected key pose differs from how it was when picked: R (put back) would change it */
  changedSincePicked: boolean;
  /** Try is possible (the page gives it Sims) */
  canTry: boolean;
  /** a try on screen: how it went so far; null while posing */
  trying: TrialState | null;
}
