// Pointer Events on the play area, in its CSS pixels, handed to the clutch (core/clutch.ts): one
// code path for mouse, pen and touch. A finger is captured while down, so a drag that leaves the
// element keeps steering; the pointer leaving the stage (onto a control, out of the window) or
// the window losing focus lets go.
import { Clutch, type ClutchHost, type ClutchView } from '../core/clutch';
import type { LiveLoop } from '../core/live';
import type { Preferences } from '../core/preferences';
import { wheelNotches } from '../core/sampling';
import type { Session } from '../core/session';
import type { CursorLabel } from './cursor-label';

/**
 * The mouse wheel over the play area → notches, positive for scrolling up (further ahead). Ctrl+wheel
 * stays the browser's zoom; everything else is taken so the page never scrolls under the performer.
 */
export function trackWheel(el: HTMLElement, onNotches: (notches: number) => void): () => void {
  const wheel = (e: WheelEvent) => {
    if (e.ctrlKey || e.metaKey) return;
    e.preventDefault();
    const n = wheelNotches(e.deltaY, e.deltaMode);
    if (n !== 0) onNotches(n);
  };
  el.addEventListener('wheel', wheel, { passive: false });
  return () => el.removeEventListener('wheel', wheel);
}

/**
 * The performer's pointer on the stage, through the clutch: each move that steers becomes the
 * session's input; the samples centre on the pointer while it is the input, else on the input.
 */
export class PerformerPointer {
  readonly clutch: Clutch;
  private last: { x: number; y: number; type: string } | null = null;

  constructor(el: HTMLElement, host: ClutchHost, private readonly moved: (x: number, y: number) => void) {
    const clutch = (this.clutch = new Clutch(host));
    const at = (e: PointerEvent) => {
      const r = el.getBoundingClientRect();
      const p = { x: e.clientX - r.left, y: e.clientY - r.top };
      this.last = { ...p, type: e.pointerType };
      return p;
    };
    el.addEventListener('pointermove', (e) => {
      const p = at(e);
      clutch.move(p, e.pointerType);
      this.moved(p.x, p.y);
    });
    el.addEventListener('pointerdown', (e) => {
      if (e.pointerType === 'mouse' && e.button !== 0) return;
      if (e.pointerType !== 'mouse') el.setPointerCapture(e.pointerId);
      clutch.down(at(e), e.pointerType);
    });
    const up = (e: PointerEvent) => clutch.up(e.pointerType);
    el.addEventListener('pointerup', up);
    el.addEventListener('pointercancel', up);
    el.addEventListener('pointerleave', (e) => {
      // a captured finger keeps steering outside the element; a mouse that leaves lets go
      if (e.pointerType !== 'touch') clutch.leave(true, at(e));
    });
    window.addEventListener('blur', () => clutch.leave(false));
  }

  /** The samples' centre (the pointer while it steers, else null) and the pointer's kind. */
  now(): { at: { x: number; y: number } | null; type: string } {
    return { at: this.clutch.cursor(), type: this.last?.type ?? 'mouse' };
  }

  /** Where the input is held, and whether the pointer has it. */
  view(): ClutchView {
    return this.clutch.view();
  }

  /** The kind of the last pointer event, null before one. */
  get type(): string | null {
    return this.last?.type ?? null;
  }

  /** Where the input is held (the ring), null while the pointer has it. */
  heldAt(): { x: number; y: number } | null {
    const v = this.clutch.view();
    return v.grip === null ? v.at : null;
  }

  /** A finger performs: the last pointer was one, or before any, the screen is a touch screen. */
  touch(): boolean {
    return this.type === 'touch' || (this.type === null && matchMedia('(pointer: coarse)').matches);
  }
}

export interface StagePointerOptions {
  session: Pick<Session, 'stepper' | 'setInput' | 'generation'> & { readonly preferences: Pick<Preferences, 'stepLookahead' | 'settings'> };
  live: Pick<LiveLoop, 'square' | 'cursor'>;
  /** something else holds the input (the mapping editor, the player) */
  held(): boolean;
  label: Pick<CursorLabel, 'follow' | 'show'>;
}

/** The performer's pointer on the stage canvas, and its wheel: the look-ahead, shown beside it. */
export function stagePointer(canvas: HTMLElement, o: StagePointerOptions): PerformerPointer {
  const { session, live } = o;
  const pointer = new PerformerPointer(
    canvas,
    {
      input: () => session.stepper.performerInput(),
      setInput: (u, v) => session.setInput(u, v),
      generation: () => session.generation,
      square: () => live.square,
      held: o.held,
    },
    (x, y) => o.label.follow(x, y),
  );
  trackWheel(canvas, (notches) => {
    session.preferences.stepLookahead(notches);
    const at = live.cursor(pointer.now().at);
    o.label.show(`look-ahead ${session.preferences.settings.predictions.lookahead.toFixed(2)} s`, at.x, at.y);
  });
  return pointer;
}
