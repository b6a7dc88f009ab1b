// Sharing a link: copied to the clipboard when the browser allows it, and always shown in a text
// field, selected, so it can be copied by hand when it does not (no clipboard API outside secure
// contexts, a refused permission, a headless browser). Never a silent failure: the box says which.
// Under the link, the <iframe> code that embeds the same performance in another page (the
// embeddable player, core/embed.ts), with a button of its own to copy it.
import { iframeSnippet } from '../core/embed';

/** Links longer than this may be cut by chat apps and mailers: the box suggests the file instead. */
export const LONG_LINK_CHARS = 8000;

export type ShareOutcome = 'copied' | 'shown';

export class ShareBox {
  private readonly root: HTMLElement;
  private readonly field: HTMLInputElement;
  private readonly status: HTMLElement;
  private lastUrl: string | null = null;
  private lastOutcome: ShareOutcome | null = null;
  private readonly snippet: HTMLTextAreaElement;
  private readonly snippetStatus: HTMLElement;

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
    const embed = this.embedRow();
    this.snippet = embed.field;
    this.snippetStatus = embed.status;
    root.append(label, this.field, this.status, embed.row, this.snippet, close);
    root.hidden = true;
  }

  private embedRow() {
    const row = document.createElement('div');
    row.className = 'share-embed-row';
    const label = document.createElement('label');
    label.textContent = 'Embed in a page';
    label.htmlFor = 'share-embed';
    const copy = document.createElement('button');
    copy.type = 'button';
    copy.id = 'share-embed-copy';
    copy.textContent = 'Copy code';
    const status = document.createElement('span');
    status.className = 'share-embed-status';
    const field = document.createElement('textarea');
    field.id = 'share-embed';
    field.readOnly = true;
    field.spellcheck = false;
    copy.addEventListener('click', () => {
      field.focus();
      field.select();
      void copyText(field.value).then((e) => (status.textContent = e === null ? 'Copied.' : `Could not copy (${e}): select the code and copy it.`));
    });
    row.append(label, copy, status);
    return { row, field, status };
  }

  /** The embed code shown under the link. */
  get embedCode(): string {
    return this.snippet.value;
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
    this.snippet.value = iframeSnippet(url);
    this.snippetStatus.textContent = '';
    this.root.hidden = false;
    this.field.focus();
    this.field.select();
    const long = url.length > LONG_LINK_CHARS ? ` It is ${url.length} characters long; if it gets cut, download the recording as a file instead.` : '';
    const why = await copyText(url);
    const outcome: ShareOutcome = why === null ? 'copied' : 'shown';
    this.status.textContent = why === null ? `Copied to the clipboard.${long}` : `Could not copy to the clipboard (${why}): select the link above and copy it.${long}`;
    this.root.dataset.outcome = outcome;
    this.lastOutcome = outcome;
    return outcome;
  }

  hide(): void {
    this.root.hidden = true;
    this.field.blur();
  }
}

/** Copies `text`; null when it was copied, else why not, in words. */
async function copyText(text: string): Promise<string | null> {
  try {
    if (!navigator.clipboard?.writeText) throw new Error('this browser offers no clipboard here');
    await navigator.clipboard.writeText(text);
    return null;
  } catch (e) {
    return e instanceof Error && e.message ? e.message : 'the browser refused';
  }
}
