// A small label beside the pointer that says what the wheel just set (the look-ahead), then fades:
// the performer sees the number where they are looking, and it is gone again in about a second.
// Positioned through the CSSOM (el.style), which the site's CSP allows; no inline styles.

/** ms at full opacity, then the CSS fade (.cursor-label.fading, 300 ms) runs before it hides. */
export const LABEL_HOLD_MS = 700;
export const LABEL_FADE_MS = 300;

export class CursorLabel {
  private readonly el: HTMLElement;
  private fadeTimer: ReturnType<typeof setTimeout> | null = null;
  private hideTimer: ReturnType<typeof setTimeout> | null = null;

  constructor(el: HTMLElement) {
    this.el = el;
    el.hidden = true;
  }

  /** The text now showing, or null. */
  get text(): string | null {
    return this.el.hidden ? null : this.el.textContent;
  }

  show(text: string, x: number, y: number): void {
    const el = this.el;
    el.textContent = text;
    this.place(x, y);
    el.classList.remove('fading');
    el.hidden = false;
    if (this.fadeTimer !== null) clearTimeout(this.fadeTimer);
    if (this.hideTimer !== null) clearTimeout(this.hideTimer);
    this.fadeTimer = setTimeout(() => el.classList.add('fading'), LABEL_HOLD_MS);
    this.hideTimer = setTimeout(() => {
      el.hidden = true;
      el.classList.remove('fading');
    }, LABEL_HOLD_MS + LABEL_FADE_MS);
  }

  /** The pointer moved: a showing label stays beside it. */
  follow(x: number, y: number): void {
    if (!this.el.hidden) this.place(x, y);
  }

  private place(x: number, y: number): void {
    // below-right of the hotspot: the miniatures stand above their points, so this corner is the clearest
    this.el.style.transform = `translate(${Math.round(x + 16)}px, ${Math.round(y + 14)}px)`;
  }
}
