// The panel's building blocks: labelled controls that explain themselves (a tooltip on hover, on
// focus and on a long press, also given to screen readers) and give the keyboard back to the
// performer once used, so Space, Tab and the letters perform again at once.
//
// Every control is plain DOM with classes from style.css (no inline styles: the site's CSP).

let tipIds = 0;

/** One floating tooltip for the whole page, shown beside the control it explains. */
export class Tooltip {
  private timer: ReturnType<typeof setTimeout> | null = null;
  private shownFor: HTMLElement | null = null;

  constructor(private readonly el: HTMLElement) {
    el.setAttribute('role', 'tooltip');
    el.hidden = true;
  }

  /** Gives `target` the tip `text`: hover, keyboard focus and a long press show it. */
  attach(target: HTMLElement, text: string): void {
    // the words for screen readers, kept out of the control's own name
    const id = `tip-${++tipIds}`;
    const said = document.createElement('span');
    said.id = id;
    said.hidden = true;
    said.textContent = text;
    this.el.after(said);
    const controls = target.matches('input, select, button') ? [target] : [...target.querySelectorAll('input, select, button')];
    controls.forEach((c) => c.setAttribute('aria-describedby', id));
    target.addEventListener('pointerenter', (e) => e.pointerType === 'mouse' && this.later(target, text, 450));
    target.addEventListener('pointerleave', () => this.hide());
    target.addEventListener('pointerdown', (e) => {
      if (e.pointerType === 'mouse') this.hide();
      else this.later(target, text, 500);
    });
    target.addEventListener('pointerup', (e) => e.pointerType !== 'mouse' && this.cancel());
    target.addEventListener('focusin', () => target.matches(':focus-visible, :has(:focus-visible)') && this.show(target, text));
    target.addEventListener('focusout', () => this.hide());
  }

  hide(): void {
    this.cancel();
    this.el.hidden = true;
    this.shownFor = null;
  }

  private later(target: HTMLElement, text: string, ms: number): void {
    this.cancel();
    this.timer = setTimeout(() => this.show(target, text), ms);
  }

  private cancel(): void {
    if (this.timer !== null) clearTimeout(this.timer);
    this.timer = null;
  }

  private show(target: HTMLElement, text: string): void {
    this.cancel();
    this.shownFor = target;
    this.el.textContent = text;
    this.el.hidden = false;
    // beside the control, kept on screen: left of a panel on the right, above a drawer at the bottom
    const r = target.getBoundingClientRect();
    const tip = this.el.getBoundingClientRect();
    const vw = window.innerWidth, vh = window.innerHeight;
    let x = r.left - tip.width - 10;
    let y = r.top + (r.height - tip.height) / 2;
    if (x < 8) {
      x = Math.min(vw - tip.width - 8, Math.max(8, r.left));
      y = r.top - tip.height - 8;
      if (y < 8) y = r.bottom + 8;
    }
    this.el.style.setProperty('--x', `${Math.round(x)}px`);
    this.el.style.setProperty('--y', `${Math.round(Math.min(vh - tip.height - 8, Math.max(8, y)))}px`);
  }

  get target(): HTMLElement | null {
    return this.shownFor;
  }
}

/** A control used with the pointer keeps the focus; give it back to the page (text fields keep it). */
export function giveBackFocus(el: HTMLElement): void {
  if (document.activeElement === el || el.contains(document.activeElement)) (document.activeElement as HTMLElement).blur();
}

export interface Row {
  row: HTMLElement;
}

export class ControlKit {
  constructor(private readonly tips: Tooltip) {}

  /** A labelled row; `tip` says in plain words what it does. */
  row(parent: HTMLElement, label: string, tip: string, control: HTMLElement, key?: string): HTMLElement {
    const row = el('div', 'pn-row');
    const id = `pn-${++tipIds}`;
    control.id = id;
    const l = el('label', 'pn-label');
    l.htmlFor = id;
    l.textContent = label;
    if (key) l.append(keyCap(key));
    row.append(l, control);
    parent.append(row);
    this.tips.attach(row, tip);
    return row;
  }

  /** A list; `wide` puts it under its label, the panel's full width, for long choices. */
  select<T extends string>(parent: HTMLElement, label: string, tip: string, onChange: (v: T) => void, key?: string, wide = false): HTMLSelectElement {
    const s = el('select', 'pn-select');
    s.addEventListener('change', () => {
      onChange(s.value as T);
      giveBackFocus(s);
    });
    const row = this.row(parent, label, tip, s, key);
    if (wide) row.classList.add('pn-row-wide');
    return s;
  }

  /** A slider over `values` (by index, so uneven stops like the tempo's slide evenly), its value shown beside it. */
  stops(parent: HTMLElement, label: string, tip: string, values: readonly number[], show: (v: number) => string, onChange: (v: number) => void, key?: string): { set(v: number): void; input: HTMLInputElement } {
    const wrap = el('span', 'pn-slider');
    const input = el('input', 'pn-range');
    input.type = 'range';
    input.min = '0';
    input.max = String(values.length - 1);
    input.step = '1';
    const out = el('output', 'pn-value');
    wrap.append(input, out);
    const nearest = (v: number) => values.reduce((best, x, i) => (Math.abs(x - v) < Math.abs(values[best]! - v) ? i : best), 0);
    input.addEventListener('input', () => {
      const v = values[Number(input.value)]!;
      out.textContent = show(v);
      input.setAttribute('aria-valuetext', show(v));
      onChange(v);
    });
    input.addEventListener('change', () => giveBackFocus(input));
    this.row(parent, label, tip, wrap, key);
    const l = wrap.parentElement!.querySelector('label')!;
    l.htmlFor = input.id = wrap.id;
    wrap.removeAttribute('id');
    return {
      input,
      set: (v: number) => {
        input.value = String(nearest(v));
        out.textContent = show(v);
        input.setAttribute('aria-valuetext', show(v));
      },
    };
  }

  check(parent: HTMLElement, label: string, tip: string, onChange: (on: boolean) => void, key?: string): HTMLInputElement {
    const c = el('input', 'pn-check');
    c.type = 'checkbox';
    c.addEventListener('change', () => {
      onChange(c.checked);
      giveBackFocus(c);
    });
    const row = this.row(parent, label, tip, c, key);
    row.classList.add('pn-row-check');
    return c;
  }

  button(parent: HTMLElement, label: string, tip: string, onClick: () => void, key?: string): HTMLButtonElement {
    const b = el('button', 'pn-button');
    b.type = 'button';
    b.textContent = label;
    if (key) b.append(keyCap(key));
    b.addEventListener('click', () => {
      onClick();
      giveBackFocus(b);
    });
    parent.append(b);
    this.tips.attach(b, tip);
    return b;
  }

  text(parent: HTMLElement, label: string, tip: string, onCommit: (v: string) => void): HTMLInputElement {
    const t = el('input', 'pn-text');
    t.type = 'text';
    t.spellcheck = false;
    t.addEventListener('change', () => onCommit(t.value));
    t.addEventListener('keydown', (e) => {
      if (e.key === 'Enter' || e.key === 'Escape') t.blur();
    });
    this.row(parent, label, tip, t);
    return t;
  }

  /** A folding section, closed unless `open`. */
  section(parent: HTMLElement, title: string, open = false): HTMLElement {
    const d = el('details', 'pn-section');
    d.open = open;
    const s = el('summary', 'pn-summary');
    s.textContent = title;
    s.addEventListener('click', () => setTimeout(() => giveBackFocus(s)));
    const body = el('div', 'pn-body');
    d.append(s, body);
    parent.append(d);
    return body;
  }
}

/** Replaces a select's options; keeps the value if it is still there. */
export function setOptions(s: HTMLSelectElement, options: readonly { value: string; label: string }[], value: string): void {
  const key = options.map((o) => `${o.value}\u0000${o.label}`).join('\u0001');
  if (s.dataset.options !== key) {
    s.replaceChildren(...options.map((o) => Object.assign(document.createElement('option'), { value: o.value, textContent: o.label })));
    s.dataset.options = key;
  }
  s.value = value;
}

export function el<K extends keyof HTMLElementTagNameMap>(tag: K, className?: string): HTMLElementTagNameMap[K] {
  const e = document.createElement(tag);
  if (className) e.className = className;
  return e;
}

function keyCap(key: string): HTMLElement {
  const k = el('kbd', 'pn-key');
  k.textContent = key;
  k.setAttribute('aria-label', `key ${key}`);
  return k;
}
