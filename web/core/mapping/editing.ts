// One editing of a mapping, without the DOM (docs/mapping-editor.md): open on a draft, pick a key
// pose, pose the character by dragging its parts or typing angles, add and remove grid lines,
// name, save or delete. The panel (ui/mapping-editor/panel.ts) shows this and calls it.
//
// While open, the draft is on the live Sim (preview.ts), so the real character shows the pose being
// edited. That changes the Sim's mappings and so its identity: whatever it does meanwhile is not a
// performance to record or predict, and the app starts afresh when onClosed is called.
import { messageOf, utf8Bytes } from '../text';
import { MappingDraft } from './draft';
import { dragAngle, editorOverlay, grabOffset, keyPosePoses, pickJoint, type EditorOverlay } from './posing';
import { safe, SimPreview, type EditorSim } from './preview';
import { nameMaxBytes, PREVIEW_NAME, type EditorSpec } from './spec';

export type { EditorOverlay, EditorSim };
import type { CustomMappings } from './store';


export interface EditorHost {
  /** the character being performed */
  character(): string;
  /** what the editor needs of a character (the catalog's `editor`) */
  spec(name: string): EditorSpec;
  /** the live Sim; may be a new one after a reset (the preview is given to it again) */
  sim(): EditorSim;
  store: CustomMappings;
  /** canvas CSS px → world metres, null before the first frame has placed the camera */
  canvasToWorld(px: number, py: number): readonly [number, number] | null;
  /** after a save, once closed (after onClosed): select the mapping, refresh lists */
  onSaved(name: string): void;
  /**
   * After every close (saved, cancelled or deleted). The Sim holds the preview mapping by then:
   * reinstall it (a reset) so it holds exactly the built-in and stored mappings again.
   */
  onClosed?(saved: string | null): void;
}

/** `open(BLANK)`: a mapping whose every key pose is the character's starting pose. */
export const BLANK = '';

/** How close (CSS px) to a part of the character a press must be to grab it. */
export const PICK_PX = 14;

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
}

export class EditorSession {
  private draftNow: MappingDraft | null = null;
  private spec: EditorSpec | null = null;
  private character = '';
  private source = BLANK;
  /** the saved custom mapping the draft was opened from: saving it replaces it */
  private replacing: string | null = null;
  private readonly shown: SimPreview;
  private drag: { joint: number; offset: number } | null = null;
  private selectedJoint: number | null = null;
  private hoverJoint: number | null = null;
  private confirmDelete = false;
  private errorText = '';

  /** `changed` is called after every change the panel should show. */
  constructor(
    private readonly host: EditorHost,
    private readonly changed: () => void = () => {},
  ) {
    this.shown = new SimPreview(() => host.sim());
  }

  get isOpen(): boolean {
    return this.draftNow !== null;
  }

  /** The draft being edited, null when closed. */
  get draft(): MappingDraft | null {
    return this.draftNow;
  }

  /** The error line's text ('' when none). */
  get error(): string {
    return this.errorText;
  }

  /** What the panel shows, null when closed. */
  view(): EditorView | null {
    if (!this.draftNow || !this.spec) return null;
    return {
      character: this.character,
      spec: this.spec,
      draft: this.draftNow,
      source: this.source,
      saved: this.host.store.names(this.character),
      replacing: this.replacing,
      confirmDelete: this.confirmDelete,
    };
  }

  /**
   * Opens on a draft: a copy of a built-in mapping, a saved custom one to change (saving it
   * replaces it), or BLANK (every key pose the starting pose). By default, the mapping the
   * character is performing now. Opening again starts over.
   */
  open(from?: string): void {
    if (this.draftNow) this.finish(null, false);
    this.character = this.host.character();
    this.spec = this.host.spec(this.character);
    const now = safe(() => this.host.sim().mapping());
    this.start(from ?? (now && now !== PREVIEW_NAME ? now : BLANK));
    this.after();
    // say so once if stored mappings had to be left out: they are gone at the next save
    const problems = this.host.store.problems(this.character);
    if (problems.length > 0) this.fail(problems.join(' '));
  }

  /** Starts over from another source (the panel's "start from"): BLANK, a built-in or a saved name. */
  startFrom(from: string): void {
    if (!this.draftNow) return;
    this.start(from);
    this.after();
  }

  /** Cancels: nothing is saved. */
  close(): void {
    this.finish(null);
  }

  /** Picks the key pose at grid point (col, row) (ignored if there is none). */
  select(col: number, row: number): void {
    const d = this.draftNow;
    if (!d || !Number.isInteger(col) || !Number.isInteger(row) || col < 0 || row < 0 || col >= d.nu || row >= d.nv) return;
    d.select(col, row);
    this.after();
  }

  // a new grid line goes between the selected one and a neighbour, so it starts halfway between two key poses
  addColumn(): void {
    this.edit((d) => {
      const c = d.selected.col;
      d.select(d.addColumn(c + 1 < d.nu ? c + 1 : d.nu > 1 ? c : 1), d.selected.row);
    });
  }

  removeColumn(): void {
    this.edit((d) => d.removeColumn(d.selected.col));
  }

  addRow(): void {
    this.edit((d) => {
      const r = d.selected.row;
      d.select(d.selected.col, d.addRow(r + 1 < d.nv ? r + 1 : d.nv > 1 ? r : 1));
    });
  }

  removeRow(): void {
    this.edit((d) => d.removeRow(d.selected.row));
  }

  /** A typed angle (degrees) for joint `index`; `final` once the typing is done. */
  setAngle(index: number, deg: number, final: boolean): void {
    if (!this.draftNow || !Number.isFinite(deg)) return;
    this.draftNow.setAngle(index, deg);
    this.selectedJoint = index;
    this.preview();
    // rewriting the field while it is typed in would fight the typing: only once it is done
    if (final) this.changed();
  }

  /** The name field. */
  setName(name: string): void {
    if (this.draftNow) this.draftNow.name = name.trim();
  }

  /** Save: the saved name, or null with the reason in `error`. */
  save(): string | null {
    if (!this.draftNow) return null;
    let name: string;
    try {
      name = this.host.store.save(this.draftNow, { replacing: this.replacing });
    } catch (e) {
      this.fail(messageOf(e));
      return null;
    }
    this.finish(name);
    return name;
  }

  /** Delete: the first press asks, the second deletes the saved mapping being changed. */
  removeSaved(): void {
    if (!this.draftNow || this.replacing === null) return;
    if (!this.confirmDelete) {
      this.confirmDelete = true;
      this.changed();
      return;
    }
    try {
      this.host.store.remove(this.character, this.replacing);
    } catch (e) {
      this.fail(messageOf(e));
      return;
    }
    this.finish(null);
  }

  // ---- the canvas: canvas CSS px. True when the editor took the event (a part was grabbed)

  pointerDown(px: number, py: number): boolean {
    const hit = this.pickAt(px, py);
    if (!hit || !this.spec) return false;
    this.drag = { joint: hit.joint, offset: grabOffset(this.spec, hit.poses, hit.joint, hit.x, hit.y) };
    this.selectedJoint = hit.joint;
    return true;
  }

  /** True while dragging; a hover only updates the highlight and returns false. */
  pointerMove(px: number, py: number): boolean {
    if (!this.draftNow || !this.spec) return false;
    if (!this.drag) {
      this.hoverJoint = this.pickAt(px, py)?.joint ?? null;
      return false;
    }
    const w = this.worldAt(px, py);
    const poses = this.editedPoses();
    if (w && poses) {
      this.draftNow.setAngle(this.drag.joint, dragAngle(this.spec, poses, this.drag.joint, w[0], w[1], this.drag.offset));
      this.preview();
      this.changed();
    }
    return true;
  }

  pointerUp(px: number, py: number): boolean {
    if (!this.drag) return false;
    this.pointerMove(px, py);
    this.drag = null;
    return true;
  }

  /** What to draw this frame, or null when closed. Also re-asserts the preview on the Sim. */
  overlay(): EditorOverlay | null {
    const d = this.draftNow;
    const s = this.spec;
    if (!d || !s) return null;
    if (this.host.character() !== this.character) {
      // the character was switched under the editor: its draft means nothing for the new one
      this.close();
      return null;
    }
    this.preview();
    const poses = this.editedPoses();
    return poses ? editorOverlay(this.character, s, d, poses, this.selectedJoint, this.hoverJoint) : null;
  }

  // ---- internals

  private start(from: string): void {
    const spec = this.spec;
    if (!spec) return;
    const store = this.host.store;
    this.replacing = null;
    if (from === BLANK) {
      this.draftNow = MappingDraft.blank(spec, 2, 2, this.suggestName('pose'));
      this.source = BLANK;
    } else if (store.names(this.character).includes(from)) {
      this.draftNow = MappingDraft.fromJSON(spec, store.json(this.character, from)!);
      this.replacing = from;
      this.source = `c:${from}`;
    } else {
      const built = spec.builtIns.some((m) => m.name === from) ? from : spec.builtIns[0]!.name;
      this.draftNow = MappingDraft.copy(spec, built, this.suggestName(built));
      this.source = `b:${built}`;
    }
    this.drag = null;
    this.selectedJoint = null;
    this.hoverJoint = null;
    this.confirmDelete = false;
  }

  private suggestName(base: string): string {
    for (let k = 2; k < 100; k++) {
      let stem = base;
      const suffix = ` ${k}`;
      while (utf8Bytes(stem + suffix) > nameMaxBytes()) stem = [...stem].slice(0, -1).join('');
      const name = stem.trim() + suffix;
      if (this.host.store.nameProblem(this.character, name) === null) return name;
    }
    return '';
  }

  private edit(f: (d: MappingDraft) => void): void {
    if (!this.draftNow) return;
    try {
      f(this.draftNow);
    } catch (e) {
      this.fail(messageOf(e));
      return;
    }
    this.after();
  }

  /** After a change of selection or grid: show it, and the key pose on the character. */
  private after(): void {
    this.errorText = '';
    this.confirmDelete = false;
    this.preview();
    this.changed();
  }

  private fail(text: string): void {
    this.errorText = text;
    this.changed();
  }

  /** Gives the live Sim the draft and holds its input at the selected key pose. */
  private preview(): void {
    if (this.draftNow) this.say(this.shown.show(this.draftNow, this.character, this.replacing) ?? '');
  }

  // an error found while previewing (every frame): the panel hears of it once
  private say(text: string): void {
    if (text === this.errorText) return;
    this.errorText = text;
    this.changed();
  }

  /** The edited key pose's link poses, standing where the character's root is now. */
  private editedPoses(): Float64Array | null {
    if (!this.draftNow || !this.spec) return null;
    const root = safe(() => this.host.sim().targetPoses());
    if (!root || root.length < 3) return null;
    return keyPosePoses(this.spec, root, this.draftNow.pose());
  }

  private worldAt(px: number, py: number): readonly [number, number] | null {
    const w = this.host.canvasToWorld(px, py);
    return w && Number.isFinite(w[0]) && Number.isFinite(w[1]) ? w : null;
  }

  private pickAt(px: number, py: number): { joint: number; x: number; y: number; poses: Float64Array } | null {
    if (!this.draftNow || !this.spec) return null;
    const w = this.worldAt(px, py);
    const edge = this.worldAt(px + PICK_PX, py);
    const poses = this.editedPoses();
    if (!w || !edge || !poses) return null;
    const joint = pickJoint(this.spec, poses, w[0], w[1], Math.hypot(edge[0] - w[0], edge[1] - w[1]));
    return joint === null ? null : { joint, x: w[0], y: w[1], poses };
  }

  /** Closes; gives the Sim back its mapping (the app reinstalls it anyway) and tells the app. */
  private finish(saved: string | null, notify = true): void {
    if (!this.draftNow) return;
    this.shown.release();
    this.draftNow = null;
    this.spec = null;
    this.drag = null;
    this.errorText = '';
    this.changed();
    if (notify) {
      this.host.onClosed?.(saved);
      if (saved !== null) this.host.onSaved(saved);
    }
  }
}
