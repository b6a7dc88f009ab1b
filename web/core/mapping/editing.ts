// One editing of a mapping, without the DOM (docs/mapping-editor.md): open on a draft, pick a key
// pose, pose the character by dragging its parts or typing angles, add and remove grid lines,
// name, save or delete. The panel (ui/mapping-editor/panel.ts) shows this and calls it.
//
// Posing is kinematic: the character is shown in the key pose computed from its joint angles,
// standing on the ground where the character stands (posing.ts standingPoses), and the live Sim is
// only read, never changed or stepped. So nothing launches or topples while a key pose is chosen,
// a dragged part follows the pointer exactly, and closing leaves the performance as it was. What
// the character would do with a key pose under physics is Try's (trial.ts), on a Sim of its own.
import type { ShownPose } from '../session';
import { messageOf } from '../text';
import type { MappingDraft } from './draft';
import { BLANK, draftFrom } from './draft-source';
import type { EditorHost, EditorSim, EditorView } from './editor-host';
import { editorOverlay, type EditorOverlay } from './posing';
import { PICK_PX, PosingSession } from './posing-session';
import { PREVIEW_NAME, type EditorSpec } from './spec';
import { Trying, type TrialSim, type TrialState } from './trial';

export { BLANK, PICK_PX };
export type { EditorHost, EditorOverlay, EditorSim, EditorView, ShownPose, TrialSim, TrialState };

export class EditorSession {
  private draftNow: MappingDraft | null = null;
  private spec: EditorSpec | null = null;
  private character = '';
  private source = BLANK;
  /** the saved custom mapping the draft was opened from: saving it replaces it */
  private replacing: string | null = null;
  /** the key pose on the canvas, standing where the character stood when opened */
  private posing: PosingSession | null = null;
  /** the selected key pose as it was when picked, for R */
  private picked: { col: number; row: number; pose: number[] } | null = null;
  private readonly trying = new Trying();
  private confirmDelete = false;
  private errorText = '';

  /** `changed` is called after every change the panel should show. */
  constructor(
    private readonly host: EditorHost,
    private readonly changed: () => void = () => {},
  ) {}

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
      changedSincePicked: this.changedSincePicked(),
      canTry: this.host.trialSim !== undefined,
      trying: this.trying.now?.state() ?? null,
    };
  }

  /**
   * What the stage shows of the character while open (fresh arrays): the key pose being edited,
   * standing where the character stands, or a try's moment; the centre of mass is the live one, so
   * the camera stays where it was. Null when closed.
   */
  shown(): ShownPose | null {
    const p = this.posing;
    if (!this.draftNow || !p) return null;
    const t = this.trying.now;
    if (t) return { poses: t.poses(), target: t.target(), com: p.stand.com.slice() };
    const poses = p.poses(this.draftNow);
    return { poses, target: poses.slice(), com: p.stand.com.slice() };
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
    const sim = this.host.sim();
    const at = safe(() => sim.linkPoses());
    const x = at && Number.isFinite(at[0]) ? at[0]! : 0;
    const com = safe(() => sim.com());
    const stand = { x, com: com && com.length >= 2 ? Float64Array.from(com) : new Float64Array([x, 0]) };
    this.posing = new PosingSession(this.spec, stand, (px, py) => this.host.canvasToWorld(px, py));
    const now = safe(() => sim.mapping());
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
    const again = d.selected.col === col && d.selected.row === row;
    d.select(col, row);
    if (!again) this.pick();
    this.after();
  }

  /**
   * R in the editor: the selected key pose goes back to how it was when it was picked (its edits
   * since are dropped). Nothing else changes: the performance is not reset while the editor is open.
   */
  putBack(): void {
    const d = this.draftNow;
    const p = this.picked;
    if (!d || !p || p.col !== d.selected.col || p.row !== d.selected.row) return;
    this.posing?.letGo();
    d.restorePose(p.pose);
    this.after();
  }

  /** Try: the selected key pose held with physics on a Sim of its own, or back to posing when one is on. */
  tryIt(): void {
    const d = this.draftNow;
    const p = this.posing;
    if (!d || !p) return;
    if (this.trying.stop()) {
      this.changed();
      return;
    }
    const make = this.host.trialSim;
    if (!make) return;
    p.letGo();
    try {
      this.trying.start(make(this.character), d, p.stand.x);
    } catch (e) {
      this.fail(`The character cannot try this pose: ${messageOf(e)}`);
      return;
    }
    this.errorText = '';
    this.changed();
  }

  // a new grid line goes between the selected one and a neighbour, so it starts halfway between two key poses;
  // after any grid change the selected key pose counts as picked afresh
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
    this.posing?.selectJoint(index);
    const wasTrying = this.trying.stop();
    // rewriting the field while it is typed in would fight the typing: only once it is done
    if (final || wasTrying) this.changed();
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
    this.finish(name, true, true);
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
    this.finish(null, true, true);
  }

  // ---- the canvas: canvas CSS px. True when the editor took the event (a part was grabbed)

  pointerDown(px: number, py: number): boolean {
    // a press during a try is back to posing: the pose on screen is not the one a drag would turn
    if (this.trying.stop()) {
      this.changed();
      return true;
    }
    return this.draftNow !== null && this.posing !== null && this.posing.grab(this.draftNow, px, py);
  }

  /** True while dragging; a hover only updates the highlight and returns false. */
  pointerMove(px: number, py: number): boolean {
    const d = this.draftNow;
    const p = this.posing;
    if (!d || !p) return false;
    if (!p.dragging) {
      p.hover(d, px, py);
      return false;
    }
    if (p.dragTo(d, px, py)) this.changed();
    return true;
  }

  /** The end of a drag: the key pose stands on the ground again (its lowest point may have changed). */
  pointerUp(px: number, py: number): boolean {
    const p = this.posing;
    if (!p?.dragging) return false;
    this.pointerMove(px, py);
    p.letGo();
    this.changed();
    return true;
  }

  /**
   * What to draw this frame, or null when closed; `realSeconds` since the last frame runs a try
   * on (at the host's tempo).
   */
  overlay(realSeconds = 0): EditorOverlay | null {
    const d = this.draftNow;
    const s = this.spec;
    const p = this.posing;
    if (!d || !s || !p) return null;
    if (this.host.character() !== this.character) {
      // the character was switched under the editor: its draft means nothing for the new one
      this.close();
      return null;
    }
    if (this.trying.now) this.runTrial(realSeconds);
    const t = this.trying.now;
    return t ? editorOverlay(this.character, s, d, t.poses(), null, null, t.state()) : p.overlay(this.character, d);
  }

  // ---- internals

  private start(from: string): void {
    const spec = this.spec;
    if (!spec) return;
    // a source that cannot be read leaves the draft as it was, no longer replacing anything
    this.replacing = null;
    const started = draftFrom(spec, this.host.store, this.character, from);
    this.draftNow = started.draft;
    this.source = started.source;
    this.replacing = started.replacing;
    this.posing?.reset();
    this.confirmDelete = false;
    this.trying.stop();
    this.pick();
  }

  private edit(f: (d: MappingDraft) => void): void {
    if (!this.draftNow) return;
    try {
      f(this.draftNow);
    } catch (e) {
      this.fail(messageOf(e));
      return;
    }
    this.pick();
    this.after();
  }

  /** The selected key pose as it is now is what R puts back. */
  private pick(): void {
    const d = this.draftNow;
    this.picked = d ? { ...d.selected, pose: d.pose() } : null;
  }

  private changedSincePicked(): boolean {
    const d = this.draftNow;
    const p = this.picked;
    if (!d || !p || p.col !== d.selected.col || p.row !== d.selected.row) return false;
    const now = d.pose();
    return p.pose.some((a, i) => a !== now[i]);
  }

  /** After a change of selection, grid or pose: back to posing, and the panel shows it. */
  private after(): void {
    this.errorText = '';
    this.confirmDelete = false;
    this.trying.stop();
    this.changed();
  }

  // a try runs on by a frame; the panel hears when it falls or ends, not every frame
  private runTrial(realSeconds: number): void {
    try {
      this.trying.now!.advance(realSeconds, this.host.tempo?.() ?? 1);
    } catch (e) {
      this.trying.stop();
      this.fail(`The try stopped: ${messageOf(e)}`);
      return;
    }
    if (this.trying.news()) this.changed();
  }

  private fail(text: string): void {
    this.errorText = text;
    this.changed();
  }

  /** Closes and tells the app; `storeChanged` after a save or a delete. */
  private finish(saved: string | null, notify = true, storeChanged = false): void {
    if (!this.draftNow) return;
    this.trying.stop();
    this.draftNow = null;
    this.spec = null;
    this.posing = null;
    this.picked = null;
    this.errorText = '';
    this.changed();
    if (notify) {
      this.host.onClosed?.(saved, storeChanged);
      if (saved !== null) this.host.onSaved(saved);
    }
  }
}

export function safe<T>(f: () => T): T | null {
  try {
    return f();
  } catch {
    return null;
  }
}
