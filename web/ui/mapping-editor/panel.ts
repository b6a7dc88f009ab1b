// The mapping editor's panel: the DOM of core/mapping/editing.ts's EditorSession — where to start
// from, the grid of key poses, the joint angles, the grid tools, the name, Save / Cancel / Delete
// and the error line. It renders the session after every change and passes the performer's
// clicks and typing to it. Everything shown is set with textContent; the styles are classes of
// style.css (the site's CSP forbids inline styles).
import { BLANK, EditorSession, type EditorHost, type EditorView } from '../../core/mapping/editing';
import { MAX_GRID, NAME_MAX_BYTES } from '../../core/mapping/spec';

export interface MappingEditorPanel {
  readonly session: EditorSession;
  /** Removes the panel from the page. */
  destroy(): void;
}

/** Mounts the (closed) editor panel in `container`, with its session. */
export function mountMappingEditor(container: HTMLElement, host: EditorHost): MappingEditorPanel {
  const doc = container.ownerDocument;
  const el = <K extends keyof HTMLElementTagNameMap>(tag: K, cls: string, text?: string): HTMLElementTagNameMap[K] => {
    const e = doc.createElement(tag);
    if (cls) e.className = cls;
    if (text !== undefined) e.textContent = text;
    return e;
  };
  // a clicked button keeps focus, and Space or Tab would then press it instead of reaching the app
  const button = (text: string, role: string, onClick: () => void, title?: string): HTMLButtonElement => {
    const b = el('button', 'me-button', text);
    b.type = 'button';
    b.setAttribute('data-role', role);
    if (title) b.title = title;
    b.addEventListener('click', () => {
      onClick();
      b.blur();
    });
    return b;
  };

  let angleInputs: HTMLInputElement[] = [];
  let jointsFor: unknown = null;
  let nameFor: unknown = null;
  const render = () => {
    const v = session.view();
    root.hidden = v === null;
    errorLine.textContent = session.error;
    if (!v) return;
    heading.textContent = `Mapping editor · ${v.character}`;
    renderSources(v);
    if (jointsFor !== v.spec) renderJoints(v);
    renderGrid(v);
    renderAngles(v, true);
    renderTools(v);
  };
  const session = new EditorSession(host, render);

  const root = el('section', 'mapping-editor');
  root.setAttribute('role', 'dialog');
  root.setAttribute('aria-label', 'Mapping editor');
  root.setAttribute('data-role', 'mapping-editor');
  root.hidden = true;

  const title = el('div', 'me-row me-title');
  const heading = el('strong', '');
  title.append(heading, button('×', 'cancel-x', () => session.close(), 'Close without saving (Esc)'));

  const sourceRow = el('label', 'me-row', 'Start from ');
  const source = el('select', 'me-input');
  source.setAttribute('data-role', 'source');
  sourceRow.append(source);

  const gridLabel = el('div', 'me-label', 'Key poses (v up, u right)');
  const grid = el('div', 'me-grid');
  grid.setAttribute('data-role', 'grid');
  const gridTools = el('div', 'me-row');
  const tools = {
    addColumn: button('+ column', 'add-column', () => session.addColumn(), 'Insert a column next to the selected key pose, halfway between its neighbours'),
    removeColumn: button('− column', 'remove-column', () => session.removeColumn(), 'Remove the selected column'),
    addRow: button('+ row', 'add-row', () => session.addRow(), 'Insert a row next to the selected key pose, halfway between its neighbours'),
    removeRow: button('− row', 'remove-row', () => session.removeRow(), 'Remove the selected row'),
  };
  gridTools.append(tools.addColumn, tools.removeColumn, tools.addRow, tools.removeRow);
  const where = el('div', 'me-note');
  where.setAttribute('data-role', 'where');

  const joints = el('div', 'me-joints');
  joints.setAttribute('data-role', 'joints');
  const hint = el('div', 'me-note', 'Drag a part of the character to turn it at its joint, or type angles (degrees).');

  const nameRow = el('label', 'me-row', 'Name ');
  const nameInput = el('input', 'me-input me-name');
  nameInput.type = 'text';
  nameInput.maxLength = NAME_MAX_BYTES;
  nameInput.spellcheck = false;
  nameInput.setAttribute('data-role', 'name');
  nameRow.append(nameInput);

  const save = () => {
    session.setName(nameInput.value);
    session.save();
  };
  const actions = el('div', 'me-row');
  const deleteButton = button('Delete', 'delete', () => session.removeSaved(), 'Delete this saved mapping');
  actions.append(button('Save', 'save', save, 'Save the mapping (Enter in the name)'), button('Cancel', 'cancel', () => session.close(), 'Close without saving (Esc)'), deleteButton);

  const errorLine = el('p', 'me-error');
  errorLine.setAttribute('role', 'alert');
  errorLine.setAttribute('data-role', 'error');

  root.append(title, sourceRow, gridLabel, grid, gridTools, where, joints, hint, nameRow, actions, errorLine);
  container.append(root);

  const renderSources = (v: EditorView) => {
    const options: [string, string][] = [[BLANK, 'blank (the starting pose)'], ...v.spec.builtIns.map((m): [string, string] => [`b:${m.name}`, `${m.name} (built in)`]), ...v.saved.map((n): [string, string] => [`c:${n}`, `${n} (saved)`])];
    const key = options.map((o) => o[0]).join('\u0000');
    if (source.dataset.options !== key) {
      source.replaceChildren(...options.map(([value, text]) => Object.assign(el('option', '', text), { value })));
      source.dataset.options = key;
    }
    source.value = v.source;
    if (nameFor !== v.draft) {
      nameInput.value = v.draft.name;
      nameFor = v.draft;
    }
  };

  const renderGrid = (v: EditorView) => {
    const d = v.draft;
    grid.replaceChildren();
    // top row first: v grows upwards, as in the input square
    for (let row = d.nv - 1; row >= 0; row--) {
      const line = el('div', 'me-grid-row');
      for (let col = 0; col < d.nu; col++) {
        const [u, vv] = d.inputOf(col, row);
        const on = col === d.selected.col && row === d.selected.row;
        const b = button(on ? '●' : '○', 'grid-point', () => session.select(col, row), `key pose at u ${u.toFixed(2)}, v ${vv.toFixed(2)}`);
        b.classList.add('me-point');
        b.setAttribute('data-col', String(col));
        b.setAttribute('data-row', String(row));
        b.setAttribute('aria-pressed', String(on));
        line.append(b);
      }
      grid.append(line);
    }
    const [u, vv] = d.inputOf();
    where.textContent = `Editing the key pose at u ${u.toFixed(2)}, v ${vv.toFixed(2)} (column ${d.selected.col + 1} of ${d.nu}, row ${d.selected.row + 1} of ${d.nv}).`;
  };

  const renderJoints = (v: EditorView) => {
    jointsFor = v.spec;
    joints.replaceChildren();
    angleInputs = v.spec.joints.map((j) => {
      const label = el('label', '', j.name);
      const input = el('input', 'me-input me-angle');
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
        if (input.value.trim() !== '' && Number.isFinite(x)) session.setAngle(j.index, x, final);
        // once the typing is done the field shows the angle as kept (clamped to the joint's limits)
        if (final) renderAngles(session.view(), false);
      };
      input.addEventListener('input', () => commit(false));
      input.addEventListener('change', () => commit(true));
      joints.append(label, input, el('span', 'me-range', `${j.minDeg}…${j.maxDeg}°`));
      return input;
    });
  };

  // the field being typed in is left alone while it is typed in
  const renderAngles = (v: EditorView | null, skipFocused: boolean) => {
    if (!v) return;
    const pose = v.draft.pose();
    angleInputs.forEach((input, i) => {
      if (skipFocused && doc.activeElement === input) return;
      input.value = String(pose[i]);
    });
  };

  const renderTools = (v: EditorView) => {
    tools.addColumn.disabled = v.draft.nu >= MAX_GRID;
    tools.removeColumn.disabled = v.draft.nu <= 1;
    tools.addRow.disabled = v.draft.nv >= MAX_GRID;
    tools.removeRow.disabled = v.draft.nv <= 1;
    deleteButton.hidden = v.replacing === null;
    deleteButton.textContent = v.confirmDelete ? 'Really delete?' : 'Delete';
  };

  source.addEventListener('change', () => {
    const v = source.value;
    session.startFrom(v === BLANK ? BLANK : v.slice(2));
    source.blur();
  });
  nameInput.addEventListener('input', () => session.setName(nameInput.value));
  root.addEventListener('keydown', (e: KeyboardEvent) => {
    if (e.key === 'Enter' && e.target === nameInput) {
      e.preventDefault();
      save();
    } else if (e.key === 'Escape') {
      e.preventDefault();
      e.stopPropagation();
      session.close();
    }
  });

  return {
    session,
    destroy() {
      session.close();
      root.remove();
    },
  };
}
