// Study mode on the page: a design made in a form (challenges, conditions, attempts, time limit)
// and shared as a link; a participant's calm sequence of screens over the stage (ui for
// core/study/run.ts), the settings out of reach meanwhile; and the results — downloads, and a
// plot of one run or of several participants' files dropped together. Nothing leaves the browser
// unless someone downloads or shares it.
import { challenges } from '../core/challenges/challenge';
import { checkDesign, designFragment, designFromFragment, exampleDesign, STUDY_PARAM, type Condition, type StudyDesign } from '../core/study/design';
import { fromCsv, pool, summarise, toCsv, toJson, ResultsError, type ResultRow } from '../core/study/results';
import { StudyRun, type Screen, type StudyHost } from '../core/study/run';
import { download } from './files';
import { drawStudyPlot } from './study-plot';

const el = <K extends keyof HTMLElementTagNameMap>(tag: K, text?: string, cls?: string): HTMLElementTagNameMap[K] => {
  const e = document.createElement(tag);
  if (text !== undefined) e.textContent = text;
  if (cls) e.className = cls;
  return e;
};

const button = (text: string, act: () => void, cls = 'study-button'): HTMLButtonElement => {
  const b = el('button', text, cls);
  b.type = 'button';
  b.addEventListener('click', act);
  return b;
};

/** Keys a participant may use during an attempt: R starts it again, ? opens the help. */
const ALLOWED = new Set(['r', 'R', '?']);

export class StudyView {
  private run: StudyRun | null = null;
  private shown = '';
  private locked = false;
  private readonly host: StudyHost;

  constructor(
    private readonly root: HTMLElement,
    host: StudyHost,
    private readonly problem: (message: string) => void,
  ) {
    // while the run holds the settings, the keys are held too
    this.host = { ...host, lock: (on) => ((this.locked = on), host.lock(on)) };
    const loop = () => (this.tick(), requestAnimationFrame(loop));
    requestAnimationFrame(loop);
    // registered before the page's own keys (capture, on window): during a study only R and ? act
    window.addEventListener('keydown', (e) => {
      if (!this.locked || ALLOWED.has(e.key) || (e.target instanceof HTMLElement && this.root.contains(e.target))) return;
      e.stopImmediatePropagation();
      e.preventDefault();
    }, { capture: true });
  }

  get active(): boolean {
    return !this.root.hidden;
  }

  /** What state() reports: the screen and the rows so far, null without a study. */
  state(): { screen: Screen['kind']; participant: number; trial: number | null; of: number; condition: string | null; rows: ResultRow[] } | null {
    const r = this.run;
    if (!r) return null;
    const s = r.screen;
    return { screen: s.kind, participant: r.participant, trial: s.kind === 'trial' ? s.trial.index : null, of: r.trials.length, condition: s.kind === 'trial' || s.kind === 'block' ? (s.kind === 'trial' ? s.trial.condition.id : s.condition.id) : null, rows: r.rows.slice() };
  }

  /** Opens the link's design (#study=…) for a participant; a damaged link says why. */
  openFragment(fragment: string): boolean {
    if (!fragment.startsWith(`#${STUDY_PARAM}=`)) return false;
    try {
      this.showIntro(designFromFragment(fragment, challenges().map((c) => c.id)));
    } catch (e) {
      this.problem(e instanceof Error ? e.message : String(e));
    }
    return true;
  }

  /** The design form: make a study and copy its link, or run it here. */
  openDesigner(design: StudyDesign = exampleDesign()): void {
    this.root.hidden = false;
    const form = this.card('Design a study', 'Choose what every participant performs. The link carries the design: send it to each participant with their number.');
    const list = el('fieldset', undefined, 'study-challenges');
    list.append(el('legend', 'Challenges'));
    for (const c of challenges()) {
      const label = el('label');
      const box = el('input');
      box.type = 'checkbox';
      box.value = c.id;
      box.checked = design.challenges.includes(c.id);
      label.append(box, ` ${c.title} (${c.character})`);
      list.append(label);
    }
    const conds = el('fieldset', undefined, 'study-conditions');
    conds.append(el('legend', 'Conditions (one block each, counterbalanced)'));
    const presets: Condition[] = [
      { id: 'off', label: 'Predictions off: no small figures', predictions: false },
      { id: 'on', label: 'Predictions on: the small figures show the near future', predictions: true },
      { id: 'on-far', label: 'Predictions on, looking 0.7 s ahead', predictions: true, lookahead: 0.7 },
      { id: 'on-grid', label: 'Predictions on, nine of them', predictions: true, pattern: 'grid9' },
    ];
    for (const c of presets) {
      const label = el('label');
      const box = el('input');
      box.type = 'checkbox';
      box.value = c.id;
      box.checked = design.conditions.some((d) => d.id === c.id);
      label.append(box, ` ${c.label}`);
      conds.append(label);
    }
    const num = (name: string, value: number, min: number, max: number) => {
      const label = el('label', `${name} `);
      const input = el('input');
      input.type = 'number';
      input.min = String(min);
      input.max = String(max);
      input.value = String(value);
      label.append(input);
      return { label, input };
    };
    const attempts = num('Attempts per challenge and condition', design.attempts, 1, 10);
    const limit = num('Time limit per attempt, s', design.limit, 2, 120);
    const link = el('input', undefined, 'study-link');
    link.readOnly = true;
    link.setAttribute('aria-label', 'The study link');
    const read = (): StudyDesign | null => {
      try {
        return checkDesign({
          version: 1, title: 'Glimpse study', practice: true,
          challenges: [...list.querySelectorAll<HTMLInputElement>('input:checked')].map((b) => b.value),
          conditions: presets.filter((c) => conds.querySelector<HTMLInputElement>(`input[value="${c.id}"]`)!.checked),
          attempts: Number(attempts.input.value), limit: Number(limit.input.value),
        }, challenges().map((c) => c.id));
      } catch (e) {
        this.problem(e instanceof Error ? e.message : String(e));
        return null;
      }
    };
    const actions = el('div', undefined, 'study-actions');
    actions.append(
      button('Make the link', () => {
        const d = read();
        if (d) link.value = `${location.origin}${location.pathname}${designFragment(d)}`;
      }),
      button('Run it here', () => {
        const d = read();
        if (d) this.showIntro(d);
      }),
      button('Results…', () => this.showResults([])),
      button('Close', () => this.close(), 'study-button study-quiet'),
    );
    form.append(list, conds, attempts.label, limit.label, actions, link);
  }

  /** Every frame: the run's clock, and the screen redrawn when it changed. */
  tick(): void {
    const r = this.run;
    if (!r) return;
    r.tick();
    const s = r.screen;
    const key = `${s.kind}|${s.kind === 'trial' ? s.trial.index : ''}|${r.rows.length}`;
    if (key !== this.shown) this.render(r, s, key);
  }

  // a screen of its own: a title, a sentence, and what the caller adds
  private card(title: string, text: string): HTMLElement {
    this.shown = '';
    this.root.replaceChildren();
    const card = el('div', undefined, 'study-card');
    card.append(el('h2', title), el('p', text));
    this.root.append(card);
    return card;
  }

  private showIntro(design: StudyDesign): void {
    this.root.hidden = false;
    const card = this.card(design.title, 'This study measures how well people perform with the character, with and without the help the app gives. Nothing leaves this browser: the results stay here until you download them, and only you choose to share them.');
    const label = el('label', 'Your participant number ');
    const input = el('input');
    input.type = 'number';
    input.min = '1';
    input.id = 'study-participant';
    input.value = new URLSearchParams(location.search).get('p') ?? '';
    label.append(input);
    const plan = el('p', `${design.challenges.length} challenge${design.challenges.length === 1 ? '' : 's'}, ${design.conditions.length} conditions, ${design.attempts} attempt${design.attempts === 1 ? '' : 's'} each, at most ${design.limit} s per attempt${design.practice ? ', after one practice attempt' : ''}.`);
    card.append(plan, label, el('div', undefined, 'study-actions'));
    card.lastElementChild!.append(button('Begin', () => {
      const p = Number(input.value);
      try {
        this.run = new StudyRun(design, p, this.host);
        this.run.next();
      } catch (e) {
        this.problem(e instanceof Error ? e.message : String(e));
      }
    }));
  }

  private render(r: StudyRun, s: Screen, key: string): void {
    const next = (text: string) => button(text, () => r.next());
    this.root.dataset.screen = s.kind;
    this.show(r, s, next);
    this.shown = key;
  }

  private show(r: StudyRun, s: Screen, next: (text: string) => HTMLButtonElement): void {
    switch (s.kind) {
      case 'practice':
        return void this.card('Practice', 'One attempt to get to know the task. It is not counted.').append(next('Start the practice'));
      case 'block':
        return void this.card(`Part ${s.block} of ${s.of}`, s.condition.label).append(next('Start'));
      case 'trial': {
        // the stage is the participant's: a thin strip says where they are and what counts
        const where = s.practice ? 'Practice' : `Attempt ${s.trial.index} of ${s.of} · ${s.trial.condition.label}`;
        this.root.replaceChildren(el('div', `${where} · R starts again`, 'study-strip'));
        return;
      }
      case 'result': {
        const row = s.row;
        const text = !row ? '' : row.success ? `Done in ${row.seconds.toFixed(2)} s.` : `Not completed (${row.verdict === 'fell' ? 'fell' : 'time up'}).`;
        return void this.card(s.practice ? 'Practice done' : 'Attempt over', text).append(next('Next'));
      }
      case 'break':
        return void this.card('A break', `${s.done} of ${s.of} parts done. Rest as long as you like.`).append(next('Go on'));
      case 'end':
        return this.showResults([{ name: `participant ${r.participant}`, rows: r.rows }], r);
    }
  }

  private showResults(files: { name: string; rows: readonly ResultRow[] }[], run?: StudyRun): void {
    this.root.hidden = false;
    const card = this.card('Results', 'Success rate and time per condition, for each challenge; a dot is one participant. Drop several participants’ CSV files here to pool them.');
    const canvas = el('canvas', undefined, 'study-plot');
    canvas.setAttribute('aria-label', 'Plot of success rate and time per condition');
    const drop = el('label', 'Add results files (CSV) ', 'study-drop');
    const picker = el('input');
    picker.type = 'file';
    picker.accept = '.csv,text/csv';
    picker.multiple = true;
    picker.id = 'study-files';
    drop.append(picker);
    let all = files;
    const redraw = () => {
      try {
        drawStudyPlot(canvas, summarise(pool(all)));
      } catch (e) {
        this.problem(e instanceof ResultsError ? e.message : String(e));
      }
    };
    const add = async (list: FileList | null) => {
      try {
        const read = await Promise.all([...(list ?? [])].map(async (f) => ({ name: f.name, rows: fromCsv(await f.text(), f.name) })));
        all = [...all, ...read];
        redraw();
      } catch (e) {
        this.problem(e instanceof Error ? e.message : String(e));
      }
    };
    picker.addEventListener('change', () => void add(picker.files));
    card.addEventListener('dragover', (e) => e.preventDefault());
    card.addEventListener('drop', (e) => (e.preventDefault(), void add(e.dataTransfer?.files ?? null)));
    const actions = el('div', undefined, 'study-actions');
    const rows = () => pool(all);
    const stem = run ? `glimpse-study-p${run.participant}` : 'glimpse-study';
    actions.append(
      button('Download CSV', () => download(toCsv(rows()), `${stem}.csv`, 'text/csv')),
      button('Download JSON', () => download(toJson(rows()), `${stem}.json`, 'application/json')),
      button('Close', () => this.close(), 'study-button study-quiet'),
    );
    card.append(actions, drop, canvas);
    requestAnimationFrame(redraw);
  }

  private close(): void {
    this.root.hidden = true;
    this.root.replaceChildren();
    this.locked = false;
    this.host.lock(false);
  }
}
