// The player's controls, along the bottom while a shared recording plays: play/pause, speed,
// a timeline slider to scrub, loop, the predictions on or off, the time, the verdict when the end is
// reached ("exact replay" or a mismatch warning), and the way back to performing. Updated every
// frame from PlayerState; it only touches the DOM when something it shows changed.
import { PLAYER_SPEEDS, type PlayerState } from '../core/player';
import './player.css';

export interface PlayerControls {
  toggle(): void;
  seek(step: number): void;
  setSpeed(speed: number): void;
  setLoop(on: boolean): void;
  /** the predictions the performer saw, recomputed from the replay, shown or not */
  setPredictions(on: boolean): void;
  /** saves the recording's custom mappings as the viewer's own */
  keepMappings(): void;
  close(): void;
}

const speedLabel = (s: number) => (s === 0.25 ? '¼×' : s === 0.5 ? '½×' : `${s}×`);

// give focus back to the page after a click, so Space and the other keys keep working
const release = (e: Event) => (e.currentTarget as HTMLElement).blur();

export class PlayerBar {
  private readonly root: HTMLElement;
  private readonly title: HTMLElement;
  /** a challenge attempt's verdict, judged again from the replay */
  private readonly challenge: HTMLElement;
  private readonly play: HTMLButtonElement;
  private readonly speed: HTMLSelectElement;
  private readonly scrub: HTMLInputElement;
  private readonly time: HTMLElement;
  private readonly loop: HTMLInputElement;
  private readonly predictionsLabel: HTMLElement;
  private readonly predictions: HTMLInputElement;
  private readonly verdict: HTMLElement;
  private readonly keep: HTMLButtonElement;
  private shown = '';

  constructor(root: HTMLElement, controls: PlayerControls) {
    this.root = root;
    const el = <K extends keyof HTMLElementTagNameMap>(tag: K, id: string, cls?: string) => {
      const e = document.createElement(tag);
      e.id = id;
      if (cls) e.className = cls;
      return e;
    };
    this.title = el('span', 'player-title');
    this.challenge = el('span', 'player-challenge');
    this.challenge.hidden = true;
    this.play = el('button', 'player-play');
    this.play.type = 'button';
    this.play.addEventListener('click', (e) => {
      controls.toggle();
      release(e);
    });
    this.speed = el('select', 'player-speed');
    this.speed.title = 'Speed (simulated seconds per real second)';
    this.speed.setAttribute('aria-label', 'Speed');
    for (const s of PLAYER_SPEEDS) {
      const o = document.createElement('option');
      o.value = String(s);
      o.textContent = speedLabel(s);
      this.speed.append(o);
    }
    this.speed.addEventListener('change', (e) => {
      controls.setSpeed(Number(this.speed.value));
      release(e);
    });
    this.scrub = el('input', 'player-scrub', 'scrub');
    this.scrub.type = 'range';
    this.scrub.min = '0';
    this.scrub.step = '1';
    this.scrub.setAttribute('aria-label', 'Position in the recording');
    this.scrub.addEventListener('input', () => controls.seek(Number(this.scrub.value)));
    this.scrub.addEventListener('change', release);
    this.time = el('span', 'player-time', 'bar-time');
    const loopLabel = el('label', 'player-loop-label', 'player-toggle');
    this.loop = el('input', 'player-loop');
    this.loop.type = 'checkbox';
    this.loop.addEventListener('change', (e) => {
      controls.setLoop(this.loop.checked);
      release(e);
    });
    loopLabel.append(this.loop, ' loop');
    this.predictionsLabel = el('label', 'player-predictions-label', 'player-toggle');
    this.predictionsLabel.title = 'The predictions the performer saw, recomputed from the replay with your prediction settings';
    this.predictions = el('input', 'player-predictions');
    this.predictions.type = 'checkbox';
    this.predictions.addEventListener('change', (e) => {
      controls.setPredictions(this.predictions.checked);
      release(e);
    });
    this.predictionsLabel.append(this.predictions, ' predictions');
    this.verdict = el('span', 'player-verdict', 'player-verdict');
    this.verdict.setAttribute('role', 'status');
    // a recording performed with someone's own mappings carries them: the viewer can keep them
    this.keep = el('button', 'player-keep');
    this.keep.type = 'button';
    this.keep.textContent = 'Keep its mappings';
    this.keep.title = 'Save the mappings this recording was performed with, to perform with them yourself';
    this.keep.hidden = true;
    this.keep.addEventListener('click', (e) => {
      release(e);
      controls.keepMappings();
    });
    const close = el('button', 'player-close');
    close.type = 'button';
    close.textContent = 'Back to performing';
    close.title = 'Close the player (Esc)';
    close.addEventListener('click', (e) => {
      release(e);
      controls.close();
    });
    root.append(this.title, this.challenge, this.play, this.speed, this.scrub, this.time, loopLabel, this.predictionsLabel, this.verdict, this.keep, close);
    root.hidden = true;
  }

  /**
   * Shows the bar for a state, or hides it (null); `custom` names the recording's own mappings;
   * `predictions` is the toggle's state (null: this player shows none, and the toggle is hidden).
   */
  update(s: PlayerState | null, custom: readonly string[] = [], predictions: boolean | null = null, challenge: { text: string; verified: boolean } | null = null): void {
    if (!s) {
      this.root.hidden = true;
      this.shown = '';
      return;
    }
    const key = [s.name, s.character, s.step, s.endStep, s.playing, s.speed, s.loop, s.verdict, s.error, custom.join(','), predictions, challenge?.text].join('|');
    if (key === this.shown) return;
    this.shown = key;
    this.root.hidden = false;
    this.title.textContent = `${s.name || 'untitled'} · ${s.character}`;
    this.play.textContent = s.playing ? '❚❚ pause' : '▶ play';
    this.play.title = s.playing ? 'Pause (Space)' : 'Play (Space)';
    this.speed.value = String(s.speed);
    this.scrub.max = String(s.endStep);
    // not while the performer drags it: the value follows the pointer
    if (document.activeElement !== this.scrub) this.scrub.value = String(s.step);
    this.time.textContent = `${s.time.toFixed(2)} / ${s.duration.toFixed(2)} s`;
    this.loop.checked = s.loop;
    this.predictionsLabel.hidden = predictions === null;
    this.predictions.checked = predictions === true;
    let verdict = '';
    let kind = '';
    if (s.error) {
      verdict = s.error;
      kind = 'error';
    } else if (s.verdict === 'exact') {
      verdict = '✓ exact replay';
      kind = 'exact';
    } else if (s.verdict === 'mismatch') {
      verdict = `⚠ the replay did not reproduce the recording (state ${s.endHash}, recorded ${s.finalHash}): this version of Glimpse simulates differently`;
      kind = 'mismatch';
    }
    this.verdict.textContent = verdict;
    this.verdict.dataset.kind = kind;
    this.challenge.hidden = challenge === null;
    this.challenge.textContent = challenge?.text ?? '';
    this.challenge.dataset.kind = challenge?.verified ? 'verified' : 'refused';
    this.keep.hidden = custom.length === 0;
    this.keep.textContent = custom.length === 1 ? `Keep its mapping “${custom[0]}”` : 'Keep its mappings';
  }
}
