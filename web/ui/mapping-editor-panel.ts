// The mapping editor's panel (issue 7): pick a key pose on the grid, pose the character by
// dragging its parts on the main canvas or typing angles, add grid lines, name and save. The
// model is core/mapping-editor.ts; this file is only its DOM and its pointer handling. It owns
// no canvas and no keys: the app routes pointer events here first, draws overlay() with
// drawMappingEditorOverlay, and reinstalls its Sim when the editor closes (docs/mapping-editor.md).
//
// While open, the draft is given to the live Sim under PREVIEW_NAME and the Sim's input is held
// at the selected key pose, so the real character shows the pose being edited. That changes the
// Sim's mappings and so its identity: whatever it does meanwhile is not a performance to record
// or predict, and the app starts afresh when onClosed is called.
//
// Everything the performer reads is set with textContent, and styles are set through the CSSOM
// (the site's CSP forbids inline style attributes and <style> elements, not element.style).
import type { Camera } from '../core/camera';
import type { CharacterDrawing } from '../core/character';
import { inputToPoint, type Square } from '../core/input';
import { MappingDraft } from '../core/mapping/draft';
import { dragAngle, grabOffset, jointPivot, keyPosePoses, pickJoint } from '../core/mapping/posing';
import { MAX_GRID, MAX_MAPPINGS, NAME_MAX_BYTES, PREVIEW_NAME, editorSpec, type EditorSpec } from '../core/mapping/spec';
import { CustomMappings } from '../core/mapping/store';
import { drawWireframe, mapAround, type WireStyle } from './character-painter';
import { messageOf, utf8Bytes } from '../core/text';

/** What the editor needs of the live Sim (physics.ts `Sim` has it all). */
export interface EditorSim {
  mappings(): string[];
  mapping(): string;
  addMapping(json: string): string;
  setMapping(name: string): void;
  setInput(u: number, v: number): void;
  /** [x, y, angle] per link; only the root's pose is read, to place the edited pose on the character */
  targetPoses(): ArrayLike<number>;
  /** turned off while editing, so the character shows the key pose as drawn, not mirrored */
  setMirror?(on: boolean): void;
}

export interface MappingEditorDeps {
  /** the character being performed */
  character(): string;
  /** Sim.characterSpec */
  spec(name: string): string;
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
  /** the overlay changed (a paused app does not redraw on its own) */
  requestRedraw(): void;
}

/** Plain data for drawing the editor over the scene. */
export interface EditorOverlay {
  readonly character: string;
  /** the edited key pose, [x, y, angle] per link, world metres, standing where the character is */
  readonly poses: Float64Array;
  /** each joint's hinge, world metres, in joint order */
  readonly pivots: readonly (readonly [number, number])[];
  /** the joint being dragged or last dragged, and the one under the pointer */
  readonly selectedJoint: number | null;
  readonly hoverJoint: number | null;
  readonly grid: {
    readonly nu: number;
    readonly nv: number;
    readonly points: readonly { readonly col: number; readonly row: number; readonly u: number; readonly v: number; readonly selected: boolean }[];
  };
  /** the selected key pose and the input the Sim is held at */
  readonly selected: { readonly col: number; readonly row: number; readonly u: number; readonly v: number };
}

export interface MappingEditor {
  /**
   * Opens on a draft: a copy of a built-in mapping, a saved custom one to change (saving it
   * replaces it), or BLANK (every key pose the starting pose). By default, the mapping the
   * character is performing now. Opening again starts over.
   */
  open(from?: string): void;
  /** Cancels: nothing is saved. */
  close(): void;
  readonly isOpen: boolean;
  /** Canvas CSS px. True when the editor took the event (a part of the character was grabbed). */
  pointerDown(px: number, py: number): boolean;
  /** True while dragging; a hover only updates the highlight and returns false. */
  pointerMove(px: number, py: number): boolean;
  pointerUp(px: number, py: number): boolean;
  /** What to draw this frame, or null when closed. Also re-asserts the preview on the Sim. */
  overlay(): EditorOverlay | null;
  /** Picks the key pose at grid point (col, row), as its button does (ignored if there is none). */
  selectKeyPose(col: number, row: number): void;
  /** The draft being edited (for tests and automation), null when closed. */
  readonly draft: MappingDraft | null;
  /** The Save button: the saved name, or null with the reason on the error line. */
  save(): string | null;
  /** The error line's text ('' when none). */
  readonly error: string;
  /** Removes the panel from the page. */
  destroy(): void;
}

/** `open(BLANK)`: a mapping whose every key pose is the character's starting pose. */
export const BLANK = '';

/** How close (CSS px) to a part of the character a press must be to grab it. */
export const PICK_PX = 14;

export const EDIT_WIRE: WireStyle = { color: '#ffb454', widthPx: 2, alpha: 0.95 };

/** The inverse of core/camera.ts worldToScreen: canvas CSS px → world metres. */
export function screenToWorld(cam: Camera, px: number, py: number): [number, number] {
  return [cam.x + (px - cam.width / 2) / cam.ppm, (cam.groundY - py) / cam.ppm];
}

/** How close (CSS px) to a key pose's ring in the input square a press must be to pick it. */
export const KEY_POSE_PX = 12;

/**
 * The grid point whose ring in the input square is under (px, py), within `maxPx`, nearest first;
 * null if none. A press there picks that key pose, as its button in the panel does.
 */
export function keyPoseAt(o: EditorOverlay, square: Square, px: number, py: number, maxPx = KEY_POSE_PX): { col: number; row: number } | null {
  let best: { col: number; row: number } | null = null;
  let bestD = maxPx;
  for (const p of o.grid.points) {
    const at = inputToPoint({ u: p.u, v: p.v }, square);
    const d = Math.hypot(at.x - px, at.y - py);
    if (d <= bestD) {
      bestD = d;
      best = { col: p.col, row: p.row };
    }
  }
  return best;
}

/** Draws an overlay: the edited pose as a wireframe with its hinges, and the grid points in the input square. */
export function drawMappingEditorOverlay(
  ctx: CanvasRenderingContext2D,
  o: EditorOverlay,
  f: { readonly camera: Camera; readonly square: Square; readonly drawing: CharacterDrawing },
): void {
  const cam = f.camera;
  const map = mapAround([cam.x, 0], { x: cam.width / 2, y: cam.groundY }, cam.ppm);
  ctx.save();
  if (f.drawing.name === o.character) drawWireframe(ctx, f.drawing, o.poses, map, EDIT_WIRE);
  o.pivots.forEach(([x, y], i) => {
    const sx = map.ox + x * map.scale;
    const sy = map.oy - y * map.scale;
    const on = i === o.selectedJoint;
    ctx.beginPath();
    ctx.arc(sx, sy, on ? 6 : 4, 0, Math.PI * 2);
    ctx.fillStyle = on ? EDIT_WIRE.color : 'rgba(255, 180, 84, 0.35)';
    ctx.fill();
    if (i === o.hoverJoint || on) {
      ctx.lineWidth = 1.5;
      ctx.strokeStyle = '#fff';
      ctx.stroke();
    }
  });
  for (const p of o.grid.points) {
    const at = inputToPoint({ u: p.u, v: p.v }, f.square);
    ctx.beginPath();
    ctx.arc(at.x, at.y, p.selected ? 7 : 4, 0, Math.PI * 2);
    ctx.lineWidth = p.selected ? 2.5 : 1.5;
    ctx.strokeStyle = p.selected ? EDIT_WIRE.color : 'rgba(255, 180, 84, 0.6)';
    ctx.stroke();
  }
  ctx.restore();
}

// ---- the panel -------------------------------------------------------------------------------

type Css = Partial<CSSStyleDeclaration>;

// on the left under the HUD: the settings panel holds the right, the timeline the bottom
const PANEL_CSS: Css = {
  position: 'fixed',
  left: '12px',
  top: '160px',
  width: '270px',
  maxHeight: 'calc(100vh - 230px)',
  overflow: 'auto',
  padding: '10px 12px',
  borderRadius: '8px',
  background: 'rgba(10, 13, 19, 0.88)',
  color: '#e8ebf0',
  font: '12px/1.45 system-ui, -apple-system, "Segoe UI", sans-serif',
  zIndex: '20',
  boxSizing: 'border-box',
};
const ROW_CSS: Css = { display: 'flex', gap: '6px', alignItems: 'center', margin: '6px 0', flexWrap: 'wrap' };
const BUTTON_CSS: Css = { padding: '2px 8px', borderRadius: '4px', border: '1px solid rgba(255,255,255,0.3)', background: 'rgba(255,255,255,0.06)', color: '#e8ebf0', font: 'inherit', cursor: 'pointer' };
const INPUT_CSS: Css = { padding: '1px 4px', borderRadius: '3px', border: '1px solid rgba(255,255,255,0.3)', background: 'rgba(0,0,0,0.35)', color: '#e8ebf0', font: 'inherit', userSelect: 'text', boxSizing: 'border-box' };


/** Mounts the (closed) editor panel in `container`. */
export function mountMappingEditor(container: HTMLElement, deps: MappingEditorDeps): MappingEditor {
  const doc = container.ownerDocument;
  const el = <K extends keyof HTMLElementTagNameMap>(tag: K, css: Css = {}, text?: string): HTMLElementTagNameMap[K] => {
    const e = doc.createElement(tag);
    Object.assign(e.style, css);
    if (text !== undefined) e.textContent = text;
    return e;
  };
  // a clicked button keeps focus, and Space or Tab would then press it instead of reaching the app
  const button = (text: string, role: string, onClick: () => void, title?: string): HTMLButtonElement => {
    const b = el('button', BUTTON_CSS, text);
    b.type = 'button';
    b.setAttribute('data-role', role);
    if (title) b.title = title;
    b.addEventListener('click', () => {
      onClick();
      b.blur();
    });
    return b;
  };

  const root = el('section', PANEL_CSS);
  root.setAttribute('role', 'dialog');
  root.setAttribute('aria-label', 'Mapping editor');
  root.setAttribute('data-role', 'mapping-editor');
  root.hidden = true;

  const title = el('div', { ...ROW_CSS, justifyContent: 'space-between', margin: '0 0 4px' });
  const heading = el('strong', { fontWeight: '600' });
  title.append(heading, button('×', 'cancel-x', () => cancel(), 'Close without saving (Esc)'));

  const sourceRow = el('label', ROW_CSS, 'Start from ');
  const source = el('select', INPUT_CSS);
  source.setAttribute('data-role', 'source');
  sourceRow.append(source);

  const gridLabel = el('div', { margin: '8px 0 2px' }, 'Key poses (v up, u right)');
  const grid = el('div', { display: 'grid', gap: '3px', margin: '2px 0' });
  grid.setAttribute('data-role', 'grid');
  const gridTools = el('div', ROW_CSS);
  const tools = {
    addColumn: button('+ column', 'add-column', () => edit(addColumn), 'Insert a column next to the selected key pose, halfway between its neighbours'),
    removeColumn: button('− column', 'remove-column', () => edit((d) => d.removeColumn(d.selected.col)), 'Remove the selected column'),
    addRow: button('+ row', 'add-row', () => edit(addRow), 'Insert a row next to the selected key pose, halfway between its neighbours'),
    removeRow: button('− row', 'remove-row', () => edit((d) => d.removeRow(d.selected.row)), 'Remove the selected row'),
  };
  gridTools.append(tools.addColumn, tools.removeColumn, tools.addRow, tools.removeRow);
  const where = el('div', { margin: '4px 0', color: '#aab2bf' });
  where.setAttribute('data-role', 'where');

  const joints = el('div', { display: 'grid', gridTemplateColumns: 'auto 80px auto', gap: '3px 6px', alignItems: 'center', margin: '4px 0' });
  joints.setAttribute('data-role', 'joints');
  const hint = el('div', { margin: '4px 0', color: '#aab2bf' }, 'Drag a part of the character to turn it at its joint, or type angles (degrees).');

  const nameRow = el('label', ROW_CSS, 'Name ');
  const nameInput = el('input', { ...INPUT_CSS, width: '170px' });
  nameInput.type = 'text';
  nameInput.maxLength = NAME_MAX_BYTES;
  nameInput.spellcheck = false;
  nameInput.setAttribute('data-role', 'name');
  nameRow.append(nameInput);

  const actions = el('div', ROW_CSS);
  const deleteButton = button('Delete', 'delete', () => removeSaved(), 'Delete this saved mapping');
  actions.append(button('Save', 'save', () => void save(), 'Save the mapping (Enter in the name)'), button('Cancel', 'cancel', () => cancel(), 'Close without saving (Esc)'), deleteButton);

  const errorLine = el('p', { margin: '6px 0 0', color: '#ff9a8a' });
  errorLine.setAttribute('role', 'alert');
  errorLine.setAttribute('data-role', 'error');

  root.append(title, sourceRow, gridLabel, grid, gridTools, where, joints, hint, nameRow, actions, errorLine);
  container.append(root);

  // ---- state

  let draft: MappingDraft | null = null;
  let spec: EditorSpec | null = null;
  let character = '';
  /** the saved custom mapping the draft was opened from: saving it replaces it */
  let replacing: string | null = null;
  let previewSim: EditorSim | null = null;
  let previewAs: string | null = null;
  /** what the Sim was last given, so the per-frame re-assertion costs no parse when nothing changed */
  let previewed = '';
  let performing: string | null = null;
  let drag: { joint: number; offset: number } | null = null;
  let selectedJoint: number | null = null;
  let hoverJoint: number | null = null;
  let confirmDelete = false;
  const angleInputs: HTMLInputElement[] = [];

  const showError = (text: string) => {
    errorLine.textContent = text;
  };

  // ---- the Sim

  /** Gives the live Sim the draft and holds its input at the selected key pose. */
  const preview = () => {
    if (!draft) return;
    const sim = deps.sim();
    if (sim !== previewSim) {
      previewSim = sim;
      previewAs = null;
      previewed = '';
      performing = safe(() => sim.mapping());
      sim.setMirror?.(false);
    }
    const have = sim.mappings();
    // the editor's slot needs room; when there is none, a saved mapping being changed previews as itself
    previewAs = have.includes(PREVIEW_NAME) || have.length < MAX_MAPPINGS ? PREVIEW_NAME : replacing && have.includes(replacing) ? replacing : null;
    if (previewAs === null) {
      showError(`${character} holds ${MAX_MAPPINGS} mappings already, so the character cannot show this one; delete a custom mapping to make room.`);
      return;
    }
    try {
      const json = draft.jsonAs(previewAs);
      if (json !== previewed || sim.mapping() !== previewAs) {
        sim.addMapping(json);
        previewed = json;
      }
      sim.setMapping(previewAs);
      const [u, v] = draft.inputOf();
      sim.setInput(u, v);
    } catch (e) {
      showError(`The character cannot show this pose: ${messageOf(e)}`);
    }
  };

  const safe = <T,>(f: () => T): T | null => {
    try {
      return f();
    } catch {
      return null;
    }
  };

  /** The edited key pose's link poses, standing where the character's root is now. */
  const editedPoses = (): Float64Array | null => {
    if (!draft || !spec) return null;
    const root = safe(() => deps.sim().targetPoses());
    if (!root || root.length < 3) return null;
    return keyPosePoses(spec, root, draft.pose());
  };

  // ---- rendering

  const renderSources = () => {
    if (!spec) return;
    source.replaceChildren();
    const option = (value: string, text: string) => {
      const o = el('option', {}, text);
      o.value = value;
      source.append(o);
    };
    option(BLANK, 'blank (the starting pose)');
    for (const m of spec.builtIns) option(`b:${m.name}`, `${m.name} (built in)`);
    for (const name of deps.store.names(character)) option(`c:${name}`, `${name} (saved)`);
  };

  const renderGrid = () => {
    if (!draft) return;
    const d = draft;
    grid.style.gridTemplateColumns = `repeat(${d.nu}, 22px)`;
    grid.replaceChildren();
    // top row first: v grows upwards, as in the input square
    for (let row = d.nv - 1; row >= 0; row--) {
      for (let col = 0; col < d.nu; col++) {
        const [u, v] = d.inputOf(col, row);
        const on = col === d.selected.col && row === d.selected.row;
        const b = button(on ? '●' : '○', 'grid-point', () => {
          d.select(col, row);
          changed();
        }, `key pose at u ${u.toFixed(2)}, v ${v.toFixed(2)}`);
        Object.assign(b.style, { padding: '0', width: '22px', height: '22px', background: on ? 'rgba(255, 180, 84, 0.45)' : BUTTON_CSS.background });
        b.setAttribute('data-col', String(col));
        b.setAttribute('data-row', String(row));
        b.setAttribute('aria-pressed', String(on));
        grid.append(b);
      }
    }
    const [u, v] = d.inputOf();
    where.textContent = `Editing the key pose at u ${u.toFixed(2)}, v ${v.toFixed(2)} (column ${d.selected.col + 1} of ${d.nu}, row ${d.selected.row + 1} of ${d.nv}).`;
  };

  const renderJoints = () => {
    if (!spec) return;
    joints.replaceChildren();
    angleInputs.length = 0;
    for (const j of spec.joints) {
      const label = el('label', {}, j.name);
      const input = el('input', { ...INPUT_CSS, width: '80px', textAlign: 'right' });
      input.type = 'number';
      input.min = String(j.minDeg);
      input.max = String(j.maxDeg);
      input.step = 'any';
      input.setAttribute('data-role', 'angle');
      input.setAttribute('data-joint', j.name);
      input.setAttribute('aria-label', `${j.name} angle, degrees`);
      label.htmlFor = input.id = `mapping-editor-${j.name}`;
      const commit = (final: boolean) => {
        const x = Number(input.value);
        if (!draft || input.value.trim() === '' || !Number.isFinite(x)) {
          if (final) renderAngles();
          return;
        }
        draft.setAngle(j.index, x);
        selectedJoint = j.index;
        // rewriting the field while it is typed in would fight the typing: only once it is done
        if (final) renderAngles();
        preview();
        deps.requestRedraw();
      };
      input.addEventListener('input', () => commit(false));
      input.addEventListener('change', () => commit(true));
      joints.append(label, input, el('span', { color: '#7f8896' }, `${j.minDeg}…${j.maxDeg}°`));
      angleInputs.push(input);
    }
  };

  const renderAngles = (skipFocused = false) => {
    if (!draft) return;
    const pose = draft.pose();
    angleInputs.forEach((input, i) => {
      if (skipFocused && doc.activeElement === input) return;
      input.value = String(pose[i]);
    });
  };

  const renderTools = () => {
    if (!draft) return;
    tools.addColumn.disabled = draft.nu >= MAX_GRID;
    tools.removeColumn.disabled = draft.nu <= 1;
    tools.addRow.disabled = draft.nv >= MAX_GRID;
    tools.removeRow.disabled = draft.nv <= 1;
    deleteButton.hidden = replacing === null;
    deleteButton.textContent = confirmDelete ? 'Really delete?' : 'Delete';
  };

  const render = () => {
    renderGrid();
    renderAngles();
    renderTools();
  };

  /** After a change of selection or grid: redraw the panel, show the key pose on the character. */
  const changed = () => {
    showError('');
    confirmDelete = false;
    render();
    preview();
    deps.requestRedraw();
  };

  const edit = (f: (d: MappingDraft) => void) => {
    if (!draft) return;
    try {
      f(draft);
    } catch (e) {
      showError(messageOf(e));
      return;
    }
    changed();
  };

  // a new grid line goes between the selected one and a neighbour, so it starts halfway between two key poses
  const addColumn = (d: MappingDraft) => {
    const c = d.selected.col;
    const at = c + 1 < d.nu ? c + 1 : d.nu > 1 ? c : 1;
    d.select(d.addColumn(at), d.selected.row);
  };
  const addRow = (d: MappingDraft) => {
    const r = d.selected.row;
    const at = r + 1 < d.nv ? r + 1 : d.nv > 1 ? r : 1;
    d.select(d.selected.col, d.addRow(at));
  };

  // ---- opening and closing

  const suggestName = (base: string): string => {
    for (let k = 2; k < 100; k++) {
      let stem = base;
      const suffix = ` ${k}`;
      while (utf8Bytes(stem + suffix) > NAME_MAX_BYTES) stem = [...stem].slice(0, -1).join('');
      const name = stem.trim() + suffix;
      if (deps.store.nameProblem(character, name) === null) return name;
    }
    return '';
  };

  const start = (from: string) => {
    if (!spec) return;
    const customs = deps.store.names(character);
    replacing = null;
    if (from === BLANK) {
      draft = MappingDraft.blank(spec, 2, 2, suggestName('pose'));
      source.value = BLANK;
    } else if (customs.includes(from)) {
      draft = MappingDraft.fromJSON(spec, deps.store.json(character, from)!);
      replacing = from;
      source.value = `c:${from}`;
    } else if (spec.builtIns.some((m) => m.name === from)) {
      draft = MappingDraft.copy(spec, from, suggestName(from));
      source.value = `b:${from}`;
    } else {
      draft = MappingDraft.copy(spec, spec.builtIns[0].name, suggestName(spec.builtIns[0].name));
      source.value = `b:${spec.builtIns[0].name}`;
    }
    nameInput.value = draft.name;
    drag = null;
    selectedJoint = null;
    hoverJoint = null;
    confirmDelete = false;
  };

  const open = (from?: string) => {
    if (draft) finish(null, false);
    character = deps.character();
    spec = editorSpec(deps.spec(character));
    heading.textContent = `Mapping editor · ${character}`;
    renderSources();
    renderJoints();
    const now = safe(() => deps.sim().mapping());
    start(from ?? (now && now !== PREVIEW_NAME ? now : BLANK));
    root.hidden = false;
    changed();
    // say so once if stored mappings had to be left out: they are gone at the next save
    const problems = deps.store.problems(character);
    if (problems.length > 0) showError(problems.join(' '));
  };

  /** Closes; gives the Sim back its mapping (the app reinstalls it anyway) and tells the app. */
  const finish = (saved: string | null, notify = true) => {
    if (!draft) return;
    const sim = previewSim;
    if (sim && sim === safe(() => deps.sim()) && performing && performing !== PREVIEW_NAME) safe(() => sim.setMapping(performing!));
    draft = null;
    spec = null;
    previewSim = null;
    previewAs = null;
    previewed = '';
    drag = null;
    root.hidden = true;
    showError('');
    if (notify) {
      deps.onClosed?.(saved);
      if (saved !== null) deps.onSaved(saved);
    }
    deps.requestRedraw();
  };

  const cancel = () => finish(null);

  const save = (): string | null => {
    if (!draft) return null;
    draft.name = nameInput.value.trim();
    nameInput.value = draft.name;
    let name: string;
    try {
      name = deps.store.save(draft, { replacing });
    } catch (e) {
      showError(messageOf(e));
      return null;
    }
    finish(name);
    return name;
  };

  const removeSaved = () => {
    if (!draft || replacing === null) return;
    if (!confirmDelete) {
      confirmDelete = true;
      renderTools();
      return;
    }
    try {
      deps.store.remove(character, replacing);
    } catch (e) {
      showError(messageOf(e));
      return;
    }
    finish(null);
  };

  source.addEventListener('change', () => {
    const v = source.value;
    start(v === BLANK ? BLANK : v.slice(2));
    changed();
    source.blur();
  });
  nameInput.addEventListener('input', () => {
    if (draft) draft.name = nameInput.value.trim();
  });
  root.addEventListener('keydown', (e: KeyboardEvent) => {
    if (e.key === 'Enter' && e.target === nameInput) {
      e.preventDefault();
      save();
    } else if (e.key === 'Escape') {
      e.preventDefault();
      e.stopPropagation();
      cancel();
    }
  });

  // ---- the canvas

  const worldAt = (px: number, py: number) => {
    const w = deps.canvasToWorld(px, py);
    return w && Number.isFinite(w[0]) && Number.isFinite(w[1]) ? w : null;
  };

  const pickAt = (px: number, py: number): { joint: number; x: number; y: number; poses: Float64Array } | null => {
    if (!draft || !spec) return null;
    const w = worldAt(px, py);
    const edge = worldAt(px + PICK_PX, py);
    const poses = editedPoses();
    if (!w || !edge || !poses) return null;
    const joint = pickJoint(spec, poses, w[0], w[1], Math.hypot(edge[0] - w[0], edge[1] - w[1]));
    return joint === null ? null : { joint, x: w[0], y: w[1], poses };
  };

  const pointerDown = (px: number, py: number): boolean => {
    const hit = pickAt(px, py);
    if (!hit || !spec) return false;
    drag = { joint: hit.joint, offset: grabOffset(spec, hit.poses, hit.joint, hit.x, hit.y) };
    selectedJoint = hit.joint;
    deps.requestRedraw();
    return true;
  };

  const pointerMove = (px: number, py: number): boolean => {
    if (!draft || !spec) return false;
    if (!drag) {
      const hover = pickAt(px, py)?.joint ?? null;
      if (hover !== hoverJoint) {
        hoverJoint = hover;
        deps.requestRedraw();
      }
      return false;
    }
    const w = worldAt(px, py);
    const poses = editedPoses();
    if (w && poses) {
      draft.setAngle(drag.joint, dragAngle(spec, poses, drag.joint, w[0], w[1], drag.offset));
      renderAngles(true);
      preview();
      deps.requestRedraw();
    }
    return true;
  };

  const pointerUp = (px: number, py: number): boolean => {
    if (!drag) return false;
    pointerMove(px, py);
    drag = null;
    return true;
  };

  const overlay = (): EditorOverlay | null => {
    if (!draft || !spec) return null;
    if (deps.character() !== character) {
      // the character was switched under the editor: its draft means nothing for the new one
      cancel();
      return null;
    }
    preview();
    const poses = editedPoses();
    if (!poses) return null;
    const d = draft;
    const points = [];
    for (let row = 0; row < d.nv; row++) {
      for (let col = 0; col < d.nu; col++) {
        const [u, v] = d.inputOf(col, row);
        points.push({ col, row, u, v, selected: col === d.selected.col && row === d.selected.row });
      }
    }
    const [u, v] = d.inputOf();
    const s = spec;
    return {
      character,
      poses,
      pivots: s.joints.map((j) => jointPivot(s, poses, j.index)),
      selectedJoint,
      hoverJoint,
      grid: { nu: d.nu, nv: d.nv, points },
      selected: { col: d.selected.col, row: d.selected.row, u, v },
    };
  };

  return {
    open,
    close: cancel,
    get isOpen() {
      return draft !== null;
    },
    pointerDown,
    pointerMove,
    pointerUp,
    overlay,
    selectKeyPose(col: number, row: number) {
      if (!draft || !Number.isInteger(col) || !Number.isInteger(row) || col < 0 || row < 0 || col >= draft.nu || row >= draft.nv) return;
      draft.select(col, row);
      changed();
    },
    get draft() {
      return draft;
    },
    save,
    get error() {
      return errorLine.textContent ?? '';
    },
    destroy() {
      if (draft) finish(null);
      root.remove();
    },
  };
}
