// A message for the performer that stays until dismissed: why a link or a file could not be
// opened, what an export produced. Always text (textContent): a message may quote a hostile link.

export type NoticeKind = 'error' | 'info';

export class Notice {
  private readonly root: HTMLElement;
  private readonly text: HTMLElement;
  private current: { kind: NoticeKind; text: string } | null = null;

  constructor(root: HTMLElement) {
    this.root = root;
    this.text = document.createElement('span');
    this.text.className = 'notice-text';
    const close = document.createElement('button');
    close.type = 'button';
    close.className = 'notice-close';
    close.title = 'Dismiss';
    close.textContent = '×';
    close.addEventListener('click', () => this.clear());
    root.append(this.text, close);
    root.hidden = true;
  }

  show(kind: NoticeKind, text: string): void {
    this.current = { kind, text };
    this.text.textContent = text;
    this.root.dataset.kind = kind;
    this.root.hidden = false;
  }

  clear(): void {
    this.current = null;
    this.root.hidden = true;
  }

  /** Takes back this message if it is still the one shown: it described a state that has since changed. */
  withdraw(text: string): void {
    if (this.current?.text === text) this.clear();
  }

  get shown(): { kind: NoticeKind; text: string } | null {
    return this.current ? { ...this.current } : null;
  }
}
