// The help overlay: the shortcut table, shown with `?`, closed with `?`, Esc or a click.
import { SHORTCUTS } from './keys';

export class Help {
  private readonly root: HTMLElement;

  constructor(root: HTMLElement) {
    this.root = root;
    const title = document.createElement('h2');
    title.textContent = 'Glimpse — perform with a simulated character';
    const table = document.createElement('dl');
    for (const s of SHORTCUTS) {
      const dt = document.createElement('dt');
      dt.textContent = s.keys;
      const dd = document.createElement('dd');
      dd.textContent = s.does;
      table.append(dt, dd);
    }
    const hint = document.createElement('p');
    hint.textContent = 'Luxo: a quick crouch (bottom of the square) then extend (top) hops; left/right leans. Biped: the squat mapping stands at the top and crouches at the bottom; left/right leans on the ankles.';
    root.append(title, table, hint);
    root.addEventListener('click', () => this.close());
  }

  get open(): boolean {
    return !this.root.hidden;
  }

  toggle(): void {
    this.root.hidden = !this.root.hidden;
  }

  close(): void {
    this.root.hidden = true;
  }
}
