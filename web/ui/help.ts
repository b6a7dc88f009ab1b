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
    const predictions = document.createElement('p');
    predictions.textContent = 'The small figures around the pointer are predictions: each stands where you would move the pointer to, showing the pose the character will reach if you hold it there for the look-ahead. Bright green ones do well (upright, balanced); ones that would fall are hidden. Pause to explore them from a frozen moment.';
    const recording = document.createElement('p');
    recording.textContent = 'Everything is recorded from the last reset. Share (S) copies a link that replays the take exactly, from the in mark (I) to the out mark (O); the panel saves it as a file, exports video and motion data, and opens the Gallery of performances. The red dot is automatic control (A) keeping the balance.';
    root.append(title, table, hint, predictions, recording);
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
