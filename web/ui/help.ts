// The help: how to perform first (the first minute, then this character's square), then sharing,
// then every key. Opaque, always inside the window, its body scrolls (a finger's swipe too);
// closed with ?, Esc, its button or a click outside it. While a gamepad is connected it also says
// what the pad's stick and buttons do.
import type { MappingWords } from '../core/coach';
import { DEAD_ZONE, PAD_BUTTONS } from '../core/gamepad';
import { SHORTCUTS } from './keys';

export interface HelpHost {
  /** the character and mapping being performed, in the guide's words (null: it has none) */
  words(): { who: string; mapping: string; m: MappingWords | null };
  /** show the first-minute guide again */
  coachAgain(): void;
  /** the gamepad connected (its name), null while none is */
  pad(): string | null;
}

const el = <K extends keyof HTMLElementTagNameMap>(tag: K, text?: string): HTMLElementTagNameMap[K] => {
  const e = document.createElement(tag);
  if (text !== undefined) e.textContent = text;
  return e;
};

export class Help {
  private readonly root: HTMLElement;
  private readonly character: HTMLElement;
  private readonly padPart: HTMLElement;
  private readonly backdrop: HTMLElement;
  private readonly body: HTMLElement;

  constructor(root: HTMLElement, private readonly host: HelpHost) {
    this.root = root;
    const head = el('div');
    head.className = 'help-head';
    const title = el('h2', 'How to perform');
    title.id = 'help-title';
    const close = el('button', 'Close');
    close.type = 'button';
    close.className = 'help-close';
    close.addEventListener('click', () => this.close());
    head.append(title, close);

    const body = (this.body = el('div'));
    body.className = 'help-body';
    body.tabIndex = 0;
    body.setAttribute('aria-label', 'Help text');
    const first = el('ol');
    for (const text of [
      'The square beside the character (under it on a phone) is your input: every place in it is a pose. Move the pointer onto the ring to take hold. Off the square the input holds still, so you can reach for the settings without moving the character. A click in the square jumps there. On a touch screen, touch anywhere and drag.',
      'The small figures around the input are predictions. Each one stands where you could move to, and shows the pose the character reaches if you move there and hold for the look-ahead (the mouse wheel sets it). Move towards the future you want.',
      'Fallen? R starts again. Space pauses; the predictions keep answering, so you can look ahead from a still moment. [ and ] change the tempo. On a touch screen the banner\'s button starts again or plays; Settings has Pause and Reset too.',
      'A turns on automatic control: it steers one direction of the square to keep the balance (the red dot) while you steer the other.',
    ])
      first.append(el('li', text));
    const cues = el('dl');
    cues.className = 'help-cues';
    for (const [cue, what, means] of [
      ['good', 'Green', 'stays up, and keeps standing well past the look-ahead: a safe move.'],
      ['ok', 'Pale blue', 'another future that stays up.'],
      ['falling', 'Amber, on a broken ground line', 'about to fall: upright at the look-ahead, but holding that input topples it soon after (within 1 s by default, "Warn of falls within" in Settings).'],
      ['culled', 'Red ✕', 'that way falls within the look-ahead; its figure is not drawn.'],
      ['motion', 'White arrow', 'where each figure is heading at that moment: from its centre of mass, longer when faster. An upright pose with a long arrow sideways or down is on its way over.'],
      ['alt', 'Violet', 'what pressing Tab (or the next mapping) now would give.'],
    ] as const) {
      const dt = el('dt', what);
      dt.className = `cue-${cue}`;
      cues.append(dt, el('dd', means));
    }
    this.character = el('div');
    this.padPart = el('div');
    this.padPart.className = 'help-pad';
    const sharing = el('p', 'Everything since the last reset is recorded. S copies a link that replays the take exactly, from the in mark (I) to the out mark (O); the timeline goes back to any moment, and Space there re-takes from it. The panel saves takes as files, exports video and motion data, and opens the gallery of performances.');
    const keys = el('dl');
    for (const s of SHORTCUTS) keys.append(el('dt', s.keys), el('dd', s.does));
    const again = el('button', 'Show the first-minute guide again');
    again.type = 'button';
    again.className = 'help-close';
    again.addEventListener('click', () => {
      host.coachAgain();
      this.close();
    });
    body.append(el('h3', 'The first minute'), first, el('h3', 'Reading the small figures'), cues, this.character, el('h3', 'Takes and sharing'), sharing, el('h3', 'Keys'), keys, el('p'), again);
    root.append(head, body);

    this.backdrop = el('div');
    this.backdrop.className = 'help-backdrop';
    this.backdrop.hidden = true;
    this.backdrop.addEventListener('click', () => this.close());
    root.before(this.backdrop);
  }

  get open(): boolean {
    return !this.root.hidden;
  }

  toggle(): void {
    if (this.open) this.close();
    else this.show();
  }

  close(): void {
    this.root.hidden = true;
    this.backdrop.hidden = true;
  }

  /** A gamepad came or went: the open help says so at once. */
  padChanged(): void {
    this.fillPad();
  }

  private fillPad(): void {
    // under this character's words, wherever the body puts those
    if (!this.padPart.isConnected) this.character.after(this.padPart);
    const id = this.host.pad();
    if (id === null) return this.padPart.replaceChildren();
    const keys = el('dl');
    keys.append(el('dt', 'left stick'), el('dd', `the input: the stick's position is the place in the square (the middle at rest). Push it past the small dead zone (${Math.round(DEAD_ZONE * 100)} % tilt) to take hold; the input glides to the stick, then follows it. Let go and the input stays where it was.`));
    for (const b of PAD_BUTTONS) keys.append(el('dt', b.name), el('dd', b.does));
    this.padPart.replaceChildren(el('h3', 'With the gamepad'), el('p', `Connected: ${id}.`), keys);
  }

  private show(): void {
    this.fillPad();
    const { who, mapping, m } = this.host.words();
    const parts: HTMLElement[] = [el('h3', `With ${who} (${mapping})`)];
    if (m) {
      const p = el('p');
      p.append(el('b', 'Up and down'), ` ${m.down} ↔ ${m.up}; `, el('b', 'left and right'), ` ${m.left} ↔ ${m.right}. `, m.try);
      parts.push(p);
    } else {
      parts.push(el('p', 'The mapping editor (E) shows this mapping’s key poses at the corners of the square.'));
    }
    this.character.replaceChildren(...parts);
    this.root.hidden = false;
    this.backdrop.hidden = false;
    this.body.scrollTop = 0;
  }
}
