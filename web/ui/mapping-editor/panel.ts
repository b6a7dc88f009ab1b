// The mapping editor's panel: the DOM of core/mapping/editing.ts's EditorSession — where to start
// from, the grid of key poses, the grid tools, putting a key pose back and trying it, the joint
// angles, the name, Save / Cancel / Delete and the error line. It renders the session after every
// change and passes the performer's clicks and typing to it. Everything shown is set with
// textContent; the styles are classes of style.css (the site's CSP forbids inline styles).
import { BLANK, EditorSession, type EditorHost, type EditorView } from '../../core/mapping/editing';
import { maxGrid, nameMaxBytes } from '../../core/mapping/spec';
import { TRIAL_SECONDS, type TrialState } from '../../core/mapping/trial';

export interface MappingEditorPanel {
  readonly session: EditorSession;
  /** Removes the panel from the page. */
  destroy(): void;
}

/** Mounts the (closed) editor panel in `container`, with its session. */
export function mountMappingEditor(container: HTMLElement, host: EditorHost): MappingEditorPanel {
  const panel = new Panel(container, host);
  return { session: panel.session, destroy: () => panel.destroy() };
}

class Panel {
  readonly session: EditorSession;
  private readonly doc: Document;
  private readonly root: HTMLElement;
  private readonly heading: HTMLElement;
  private readonly source: HTMLSelectElement;
  private readonly grid: HTMLElement;
  private readonly where: HTMLElement;
  private readonly joints: HTMLElement;
  private readonly nameInput: HTMLInputElement;
  private readonly errorLine: HTMLElement;
  private readonly trialNote: HTMLElement;
  private readonly tools: Record<'addColumn' | 'removeColumn' | 'addRow' | 'removeRow' | 'putBack' | 'tryIt' | 'remove', HTMLButtonElement>;
  private angleInputs: HTMLInputElement[] = [];
  private jointsFor: unknown = null;
  private nameFor: unknown = null;

  constructor(container: HTMLElement, host: EditorHost) {
    this.doc = container.ownerDocument;
    this.session = new EditorSession(host, () => this.render());
    const s = this.session;
    this.root = this.el('section', 'mapping-editor');
    this.root.setAttribute('role', 'dialog');
    this.root.setAttribute('aria-label', 'Mapping editor');
    this.root.setAttribute('data-role', 'mapping-editor');
    this.root.hidden = true;
    this.heading = this.el('strong', '');
    this.source = this.roled(this.el('select', 'me-input'), 'source');
    this.grid = this.roled(this.el('div', 'me-grid'), 'grid');
    this.where = this.roled(this.el('div', 'me-note'), 'where');
    this.joints = this.roled(this.el('div', 'me-joints'), 'joints');
    this.nameInput = this.roled(this.el('input', 'me-input me-name'), 'name');
    this.nameInput.type = 'text';
    this.nameInput.maxLength = nameMaxBytes();
    this.nameInput.spellcheck = false;
    this.errorLine = this.roled(this.el('p', 'me-error'), 'error');
    this.errorLine.setAttribute('role', 'alert');
    this.trialNote = this.roled(this.el('div', 'me-note me-trial'), 'trial');
    this.trialNote.setAttribute('aria-live', 'polite');
    this.tools = {
      addColumn: this.button('+ column', 'add-column', () => s.addColumn(), 'Insert a column next to the selected key pose, halfway between its neighbours'),
      removeColumn: this.button('− column', 'remove-column', () => s.removeColumn(), 'Remove the selected column'),
      addRow: this.button('+ row', 'add-row', () => s.addRow(), 'Insert a row next to the selected key pose, halfway between its neighbours'),
      removeRow: this.button('− row', 'remove-row', () => s.removeRow(), 'Remove the selected row'),
      putBack: this.button('↺ put back (R)', 'put-back', () => s.putBack(), 'Put this key pose back as it was when you picked it (R)'),
      tryIt: this.button('Try ▸', 'try', () => s.tryIt(), `Hold this key pose with physics for ${TRIAL_SECONDS} s, from a standing start, on a copy of the character: nothing is recorded`),
      remove: this.button('Delete', 'delete', () => s.removeSaved(), 'Delete this saved mapping'),
    };
    this.layOut();
    container.append(this.root);
    this.listen();
  }

  destroy(): void {
    this.session.close();
    this.root.remove();
  }

  private layOut(): void {
    const row = (cls = 'me-row') => this.el('div', cls);
    const title = row('me-row me-title');
    title.append(this.heading, this.button('×', 'cancel-x', () => this.session.close(), 'Close without saving (Esc)'));
    const sourceRow = this.el('label', 'me-row', 'Start from ');
    sourceRow.append(this.source);
    const gridTools = row();
    gridTools.append(this.tools.addColumn, this.tools.removeColumn, this.tools.addRow, this.tools.removeRow);
    const poseTools = row();
    poseTools.append(this.tools.putBack, this.tools.tryIt);
    const nameRow = this.el('label', 'me-row', 'Name ');
    nameRow.append(this.nameInput);
    const actions = row();
    actions.append(this.button('Save', 'save', () => this.save(), 'Save the mapping (Enter in the name)'), this.button('Cancel', 'cancel', () => this.session.close(), 'Close without saving (Esc)'), this.tools.remove);
    const hint = this.roled(
      this.el(
        'div',
        'me-note me-hint',
        'Drag a part of the character to turn it at its joint, or type angles (degrees). The character is posed, not simulated: it holds still, and nothing is recorded while the editor is open. R puts the key pose back as it was when you picked it; Try ▸ runs it with physics on a copy.',
      ),
      'hint',
    );
    this.root.append(title, sourceRow, this.el('div', 'me-label', 'Key poses (v up, u right)'), this.grid, gridTools, this.where, poseTools, this.trialNote, this.joints, hint, nameRow, actions, this.errorLine);
  }

  private listen(): void {
    this.source.addEventListener('change', () => {
      const v = this.source.value;
      this.session.startFrom(v === BLANK ? BLANK : v.slice(2));
      this.source.blur();
    });
    this.nameInput.addEventListener('input', () => this.session.setName(this.nameInput.value));
    this.root.addEventListener('keydown', (e: KeyboardEvent) => {
      if (e.key === 'Enter' && e.target === this.nameInput) {
        e.preventDefault();
        this.save();
      } else if (e.key === 'Escape') {
        e.preventDefault();
        e.stopPropagation();
        this.session.close();
      }
    });
  }

  private save(): void {
    this.session.setName(this.nameInput.value);
    this.session.save();
  }

  private render(): void {
    const v = this.session.view();
    this.root.hidden = v === null;
    this.errorLine.textContent = this.session.error;
    if (!v) return;
    this.heading.textContent = `Mapping editor · ${v.character}`;
    this.renderSources(v);
    if (this.jointsFor !== v.spec) this.renderJoints(v);
    this.renderGrid(v);
    this.renderAngles(v, true);
    this.renderTools(v);
  }

  private renderSources(v: EditorView): void {
    const options: [string, string][] = [[BLANK, 'blank (the starting pose)'], ...v.spec.builtIns.map((m): [string, string] => [`b:${m.name}`, `${m.name} (built in)`]), ...v.saved.map((n): [string, string] => [`c:${n}`, `${n} (saved)`])];
    const key = options.map((o) => o[0]).join('\u0000');
    if (this.source.dataset.options !== key) {
      this.source.replaceChildren(...options.map(([value, text]) => Object.assign(this.el('option', '', text), { value })));
      this.source.dataset.options = key;
    }
    this.source.value = v.source;
    if (this.nameFor !== v.draft) {
      this.nameInput.value = v.draft.name;
      this.nameFor = v.draft;
    }
  }

  private renderGrid(v: EditorView): void {
    const d = v.draft;
    this.grid.replaceChildren();
    // top row first: v grows upwards, as in the input square
    for (let row = d.nv - 1; row >= 0; row--) {
      const line = this.el('div', 'me-grid-row');
      for (let col = 0; col < d.nu; col++) {
        const [u, vv] = d.inputOf(col, row);
        const on = col === d.selected.col && row === d.selected.row;
        const b = this.button(on ? '●' : '○', 'grid-point', () => this.session.select(col, row), `key pose at u ${u.toFixed(2)}, v ${vv.toFixed(2)}`);
        b.classList.add('me-point');
        b.setAttribute('data-col', String(col));
        b.setAttribute('data-row', String(row));
        b.setAttribute('aria-pressed', String(on));
        line.append(b);
      }
      this.grid.append(line);
    }
    const [u, vv] = d.inputOf();
    this.where.textContent = `Editing the key pose at u ${u.toFixed(2)}, v ${vv.toFixed(2)} (column ${d.selected.col + 1} of ${d.nu}, row ${d.selected.row + 1} of ${d.nv}).`;
  }

  private renderJoints(v: EditorView): void {
    this.jointsFor = v.spec;
    this.joints.replaceChildren();
    this.angleInputs = v.spec.joints.map((j) => {
      const label = this.el('label', '', j.name);
      const input = this.roled(this.el('input', 'me-input me-angle'), 'angle');
      input.type = 'number';
      input.min = String(j.minDeg);
      input.max = String(j.maxDeg);
      input.step = 'any';
      input.setAttribute('data-joint', j.name);
      input.setAttribute('aria-label', `${j.name} angle, degrees`);
      label.htmlFor = input.id = `mapping-editor-${j.name}`;
      const commit = (final: boolean) => {
        const x = Number(input.value);
        if (input.value.trim() !== '' && Number.isFinite(x)) this.session.setAngle(j.index, x, final);
        // once the typing is done the field shows the angle as kept (clamped to the joint's limits)
        if (final) this.renderAngles(this.session.view(), false);
      };
      input.addEventListener('input', () => commit(false));
      input.addEventListener('change', () => commit(true));
      this.joints.append(label, input, this.el('span', 'me-range', `${j.minDeg}…${j.maxDeg}°`));
      return input;
    });
  }

  // the field being typed in is left alone while it is typed in
  private renderAngles(v: EditorView | null, skipFocused: boolean): void {
    if (!v) return;
    const pose = v.draft.pose();
    this.angleInputs.forEach((input, i) => {
      if (skipFocused && this.doc.activeElement === input) return;
      input.value = String(pose[i]);
    });
  }

  private renderTools(v: EditorView): void {
    const t = this.tools;
    t.addColumn.disabled = v.draft.nu >= maxGrid();
    t.removeColumn.disabled = v.draft.nu <= 1;
    t.addRow.disabled = v.draft.nv >= maxGrid();
    t.removeRow.disabled = v.draft.nv <= 1;
    t.putBack.disabled = !v.changedSincePicked;
    t.tryIt.hidden = !v.canTry;
    t.tryIt.textContent = v.trying ? 'Back to posing' : 'Try ▸';
    t.tryIt.setAttribute('aria-pressed', String(v.trying !== null));
    this.trialNote.hidden = v.trying === null;
    this.trialNote.textContent = v.trying ? trialText(v.trying) : '';
    t.remove.hidden = v.replacing === null;
    t.remove.textContent = v.confirmDelete ? 'Really delete?' : 'Delete';
  }

  private el<K extends keyof HTMLElementTagNameMap>(tag: K, cls: string, text?: string): HTMLElementTagNameMap[K] {
    const e = this.doc.createElement(tag);
    if (cls) e.className = cls;
    if (text !== undefined) e.textContent = text;
    return e;
  }

  private roled<E extends HTMLElement>(e: E, role: string): E {
    e.setAttribute('data-role', role);
    return e;
  }

  // a clicked button keeps focus, and Space or Tab would then press it instead of reaching the app
  private button(text: string, role: string, onClick: () => void, title?: string): HTMLButtonElement {
    const b = this.roled(this.el('button', 'me-button', text), role);
    b.type = 'button';
    if (title) b.title = title;
    b.addEventListener('click', () => {
      onClick();
      b.blur();
    });
    return b;
  }
}

/** How a try went, in words: it says what it shows and that the performance is untouched. */
export function trialText(t: TrialState): string {
  const fell = t.fellAt === null ? '' : ` It fell after ${t.fellAt.toFixed(1)} s.`;
  if (!t.done) return `Trying: a copy of the character holds this key pose from a standing start for ${TRIAL_SECONDS} s; the performance is untouched.${fell}`;
  return `Tried for ${TRIAL_SECONDS} s:${fell || ' it stayed up.'} Press the character or “Back to posing” to pose again.`;
}
