// The first-minute guide's card at the top of the stage (core/coach.ts decides what it says).
import type { CoachView } from '../core/coach';

export class CoachCard {
  private key = '';
  private readonly step: HTMLElement;
  private readonly text: HTMLElement;

  constructor(
    private readonly root: HTMLElement,
    skip: () => void,
  ) {
    this.step = document.createElement('p');
    this.step.className = 'coach-step';
    this.text = document.createElement('p');
    this.text.className = 'coach-text';
    const actions = document.createElement('div');
    actions.className = 'coach-actions';
    const skipButton = document.createElement('button');
    skipButton.type = 'button';
    skipButton.className = 'coach-skip';
    skipButton.textContent = 'Skip the guide';
    skipButton.addEventListener('click', () => {
      skip();
      skipButton.blur();
    });
    actions.append(skipButton);
    root.append(this.step, this.text, actions);
    root.hidden = true;
  }

  show(view: CoachView | null): void {
    const key = view ? `${view.character}|${view.step}|${view.parts.map((p) => p.text).join('')}` : '';
    if (key === this.key) return;
    this.key = key;
    this.root.hidden = view === null;
    if (!view) return;
    this.step.textContent = `First minute · ${view.step} of ${view.of}`;
    this.text.replaceChildren(
      ...view.parts.map((p) => {
        if (!p.strong) return document.createTextNode(p.text);
        const b = document.createElement('b');
        b.textContent = p.text;
        return b;
      }),
    );
  }

  get shown(): string | null {
    return this.key === '' ? null : this.text.textContent;
  }
}
