// What the colours on the stage mean, in a line under the status box: only the colours that are
// on screen now (a falling future only while those are shown, violet only while a mirror preview
// is, the red dot only while automatic control steers).

import type { OnScreen } from './live-view';

export interface LegendState {
  visible: boolean;
  predictions: boolean;
  /** a miniature about to fall is drawn */
  falling: boolean;
  /** falls are shown: faint miniatures, or the culled samples' ✕ */
  failed: 'faint' | 'marked' | null;
  /** the motion cue is drawn */
  motion: boolean;
  alternate: string | null;
  auto: boolean;
  /** the input is held: the ring, and what takes it back */
  held: 'pickup' | 'touch' | null;
}

const ITEMS: { key: keyof LegendState | 'ok'; swatch: string; text: (s: LegendState) => string }[] = [
  { key: 'predictions', swatch: 'good', text: () => 'stays up' },
  { key: 'ok', swatch: 'ok', text: () => 'other futures' },
  { key: 'falling', swatch: 'falling', text: () => 'about to fall' },
  { key: 'failed', swatch: 'fail', text: () => 'falls' },
  { key: 'motion', swatch: 'motion', text: () => 'heading' },
  { key: 'alternate', swatch: 'alt', text: (s) => `after ${s.alternate ?? 'Tab'}` },
  { key: 'auto', swatch: 'auto', text: () => 'automatic control' },
  { key: 'held', swatch: 'held', text: (s) => (s.held === 'touch' ? 'input held: touch and drag' : 'input held: move onto the ring') },
];

/** The legend's entries for the miniatures and marks as drawn (the live screen's or the player's). */
export function drawnLegend(o: OnScreen): Pick<LegendState, 'predictions' | 'falling' | 'failed' | 'motion'> {
  const drawn = [...o.drawn.values()];
  return {
    predictions: drawn.length > 0,
    falling: drawn.some((d) => d.look === 'falling'),
    failed: drawn.some((d) => d.failed) ? 'faint' : o.culled.length > 0 ? 'marked' : null,
    motion: drawn.some((d) => d.motion !== null),
  };
}

export class Legend {
  private key = '';

  // hidden until there is something to say (a link opens straight into the player, which has drawn
  // nothing yet): an empty legend is a bare dark bar under the status box
  constructor(private readonly root: HTMLElement) {
    root.hidden = true;
  }

  update(s: LegendState): void {
    const shown = ITEMS.filter((i) => (i.key === 'ok' ? s.predictions : Boolean(s[i.key])));
    const key = s.visible ? shown.map((i) => `${i.swatch}:${i.text(s)}`).join('|') : '';
    if (key === this.key) return;
    this.key = key;
    this.root.hidden = key === '';
    this.root.replaceChildren(
      ...shown.map((i) => {
        const item = document.createElement('span');
        item.className = 'legend-item';
        const sw = document.createElement('span');
        sw.className = `legend-swatch legend-${i.key === 'failed' && s.failed === 'marked' ? 'culled' : i.swatch}`;
        sw.setAttribute('aria-hidden', 'true');
        item.append(sw, i.text(s));
        return item;
      }),
    );
  }
}
