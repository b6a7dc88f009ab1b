// Where the settings panel is: docked beside the stage on a wide screen (open at first, unless the
// screen is short too: a phone held sideways), a drawer under the stage on a narrow one (closed at
// first, so the character has the whole screen). The button at the top right opens and closes it;
// Escape closes the drawer.

import type { Tooltip } from './controls';

/** Narrower than this (CSS px) the panel is a drawer: style.css says the same in its @media rule. */
export const DRAWER_BELOW_PX = 640;
/** Lower than this (CSS px) a docked panel starts closed: beside it the stage would leave the
 * character, the square and the guide's card no room (844 × 390, a phone held sideways). */
export const SHORT_BELOW_PX = 560;

export class PanelDock {
  private narrow: boolean;

  constructor(
    private readonly app: HTMLElement,
    private readonly button: HTMLButtonElement,
    panel: HTMLElement,
    tips: Tooltip,
  ) {
    this.narrow = window.innerWidth <= DRAWER_BELOW_PX;
    // the open panel closes from its own header; the button on the stage opens it
    const head = document.createElement('div');
    head.className = 'pn-head';
    const title = document.createElement('h2');
    title.textContent = 'Settings';
    const close = document.createElement('button');
    close.type = 'button';
    close.className = 'pn-close';
    close.textContent = 'Hide';
    close.setAttribute('aria-label', 'Hide the settings');
    close.addEventListener('click', () => this.set(false));
    head.append(title, close);
    panel.prepend(head);
    tips.attach(close, 'Put the settings away; the button at the top right brings them back.');
    this.set(!this.narrow && window.innerHeight >= SHORT_BELOW_PX);
    button.addEventListener('click', () => {
      this.toggle();
      button.blur();
    });
    window.addEventListener('resize', () => {
      const narrow = window.innerWidth <= DRAWER_BELOW_PX;
      // crossing into the other layout takes its default; within one, the performer's choice stays
      if (narrow !== this.narrow) this.set(!narrow);
      this.narrow = narrow;
    });
  }

  get open(): boolean {
    return this.app.dataset.panel !== 'closed';
  }

  /** A drawer: the panel lies under the stage (a narrow screen). */
  get drawer(): boolean {
    return this.narrow;
  }

  toggle(): void {
    this.set(!this.open);
  }

  close(): void {
    this.set(false);
  }

  private set(open: boolean): void {
    this.app.dataset.panel = open ? 'open' : 'closed';
    this.button.setAttribute('aria-expanded', String(open));
    this.button.hidden = open;
  }
}
