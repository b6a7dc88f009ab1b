// Sharing a link: copied to the clipboard when the browser allows it, and always shown in a text
// field, selected, so it can be copied by hand when it does not (no clipboard API outside secure
// contexts, a refused permission, a headless browser). Never a silent failure: the box says which.

/** Links longer than this may be cut by chat apps and mailers: the box suggests the file instead. */
export const LONG_LINK_CHARS = 8000;

export type ShareOutcome = 'copied' | 'shown';

export class ShareBox {
  private readonly root: HTMLElement;
  private readonly field: HTMLInputElement;
  private readonly status: HTMLElement;
  private lastUrl: string | null = null;
  private lastOutcome: ShareOutcome | null = null;

  constructor(root: HTMLElement) {
    this.root = root;
    const label = document.createElement('label');
    label.textContent = 'Link to this performance';
    label.htmlFor = 'share-link';
    this.field = document.createElement('input');
    this.field.id = 'share-link';
    this.field.type = 'text';
    this.field.readOnly = true;
    this.field.spellcheck = false;
    this.status = document.createElement('p');
    this.status.className = 'share-status';
    const close = document.createElement('button');
    close.type = 'button';
    close.textContent = 'Close';
    close.addEventListener('click', () => this.hide());
    root.append(label, this.field, this.status, close);
    root.hidden = true;
  }

  get url(): string | null {
    return this.lastUrl;
  }

  get outcome(): ShareOutcome | null {
    return this.lastOutcome;
  }

  get open(): boolean {
    return !this.root.hidden;
  }

  /** Shows `url`, tries the clipboard, and says what happened. */
  async show(url: string): Promise<ShareOutcome> {
    this.lastUrl = url;
    this.field.value = url;
    this.root.hidden = false;
    this.field.focus();
    this.field.select();
    const long = url.length > LONG_LINK_CHARS ? ` It is ${url.length} characters long; if it gets cut, download the recording as a file instead.` : '';
    let outcome: ShareOutcome;
    try {
      if (!navigator.clipboard?.writeText) throw new Error('this browser offers no clipboard here');
      await navigator.clipboard.writeText(url);
      outcome = 'copied';
      this.status.textContent = `Copied to the clipboard.${long}`;
    } catch (e) {
      outcome = 'shown';
      const why = e instanceof Error && e.message ? e.message : 'the browser refused';
      this.status.textContent = `Could not copy to the clipboard (${why}): select the link above and copy it.${long}`;
    }
    this.root.dataset.outcome = outcome;
    this.lastOutcome = outcome;
    return outcome;
  }

  hide(): void {
    this.root.hidden = true;
    this.field.blur();
  }
}
