// The live take's timeline, along the bottom while performing: drag back to see any past moment
// (the session shows it from its keyframes), the in/out marks on the strip, the take list to switch
// between branches, and "now" to return to the head. Re-taking is done by resuming (Space) at a
// past moment; the bar says so while scrubbing.
import type { RecordingState } from '../core/takes/live-take';
import { takeLabel } from '../core/takes/takes';

export interface TimelineControls {
  scrubTo(step: number): void;
  backToNow(): void;
  switchTake(id: number): void;
}

const release = (e: Event) => (e.currentTarget as HTMLElement).blur();

export class TimelineBar {
  private readonly root: HTMLElement;
  private readonly takes: HTMLSelectElement;
  private readonly scrub: HTMLInputElement;
  private readonly track: HTMLElement;
  private readonly markIn: HTMLElement;
  private readonly markOut: HTMLElement;
  private readonly time: HTMLElement;
  private readonly now: HTMLButtonElement;
  private readonly hint: HTMLElement;
  private takesKey = '';
  private shown = '';
  private shownWhat = '';
  private shownAt = -Infinity;

  constructor(root: HTMLElement, controls: TimelineControls) {
    this.root = root;
    this.takes = document.createElement('select');
    this.takes.id = 'take-select';
    this.takes.title = 'Takes: the live one and the branches kept by re-takes and resets';
    this.takes.setAttribute('aria-label', 'Take');
    this.takes.addEventListener('change', (e) => {
      controls.switchTake(Number(this.takes.value));
      release(e);
    });
    this.track = document.createElement('div');
    this.track.className = 'timeline-track';
    this.scrub = document.createElement('input');
    this.scrub.id = 'timeline-scrub';
    this.scrub.className = 'scrub';
    this.scrub.type = 'range';
    this.scrub.min = '0';
    this.scrub.step = '1';
    this.scrub.setAttribute('aria-label', 'Moment of the take (drag back to rewind)');
    this.scrub.addEventListener('input', () => controls.scrubTo(Number(this.scrub.value)));
    this.scrub.addEventListener('change', release);
    this.markIn = document.createElement('span');
    this.markIn.className = 'timeline-mark mark-in';
    this.markIn.title = 'in mark (I)';
    this.markOut = document.createElement('span');
    this.markOut.className = 'timeline-mark mark-out';
    this.markOut.title = 'out mark (O)';
    this.track.append(this.scrub, this.markIn, this.markOut);
    this.time = document.createElement('span');
    this.time.id = 'timeline-time';
    this.time.className = 'bar-time';
    this.now = document.createElement('button');
    this.now.id = 'timeline-now';
    this.now.type = 'button';
    this.now.textContent = 'Now';
    this.now.title = 'Back to the end of the take, as it was';
    this.now.addEventListener('click', (e) => {
      controls.backToNow();
      release(e);
    });
    this.hint = document.createElement('span');
    this.hint.className = 'timeline-hint';
    root.append(this.takes, this.track, this.time, this.now, this.hint);
  }

  set visible(on: boolean) {
    this.root.hidden = !on;
  }

  /**
   * Every frame; while the take just grows (performing), the strip redraws a few times a second
   * only: a DOM change every frame costs the page a repaint, and rendering is what delays the
   * prediction workers' answers (docs/predictions.md). Anything the performer did shows at once.
   */
  update(r: RecordingState, dt: number, nowMs: number): void {
    const takesKey = r.takes.map((t) => `${t.id}:${t.name}:${t.character}:${t.live}:${t.live ? '' : t.steps}:${t.from}`).join('|');
    if (takesKey !== this.takesKey) {
      this.takesKey = takesKey;
      this.takes.replaceChildren(
        ...r.takes.map((t) => {
          const o = document.createElement('option');
          o.value = String(t.id);
          o.textContent = takeLabel(t, r.takes, dt);
          return o;
        }),
      );
    }
    this.takes.value = String(r.take);
    const at = r.scrub ?? r.steps;
    // what the performer did (switch, mark, scrub) shows at once; the growing head a few times a second
    const what = [r.take, r.marks.in, r.marks.out, r.scrub].join('|');
    const key = `${what}|${r.steps}`;
    if (key === this.shown) return;
    if (what === this.shownWhat && nowMs - this.shownAt < 250) return;
    this.shown = key;
    this.shownWhat = what;
    this.shownAt = nowMs;
    this.scrub.max = String(Math.max(1, r.steps));
    if (document.activeElement !== this.scrub) this.scrub.value = String(at);
    const place = (el: HTMLElement, step: number | null) => {
      el.hidden = step === null;
      if (step !== null) el.style.left = `${(100 * step) / Math.max(1, r.steps)}%`;
    };
    place(this.markIn, r.marks.in);
    place(this.markOut, r.marks.out);
    this.time.textContent = `${(at * dt).toFixed(2)} / ${(r.steps * dt).toFixed(2)} s`;
    this.now.hidden = r.scrub === null;
    this.hint.textContent = r.scrub === null ? '' : 'the past — Space re-takes from here';
  }
}
