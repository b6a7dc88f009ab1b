// Keyboard shortcuts: one table (also rendered by the help overlay) and one window listener.
// Keys are matched by `code` where the physical position matters ([ ] . Space Tab) so they work
// on non-US layouts, and by `key` otherwise.
import { SPACING_MAX_PX, SPACING_MIN_PX } from '../core/predictions/prediction-settings';
import { LOOKAHEAD_MAX_S, LOOKAHEAD_MIN_S, patternLabel, PATTERNS } from '../core/sampling';

export type Action =
  | { type: 'pause' }
  | { type: 'reset' }
  | { type: 'tempoDown' }
  | { type: 'tempoUp' }
  | { type: 'character' }
  | { type: 'mapping'; index: number }
  | { type: 'mirror' }
  | { type: 'step' }
  | { type: 'pattern'; step: 1 | -1 }
  | { type: 'spacing'; step: 1 | -1 }
  | { type: 'auto' }
  | { type: 'markIn' }
  | { type: 'markOut' }
  | { type: 'share' }
  | { type: 'editor' }
  | { type: 'ghost' }
  | { type: 'help' }
  | { type: 'escape' }
  /** no key: a gamepad's button (core/gamepad.ts) */
  | { type: 'predictions' };

/** For the help overlay: what to press, what it does. */
export const SHORTCUTS: readonly { keys: string; does: string }[] = [
  { keys: 'move the pointer', does: 'the input (u, v): left/right is u, down/up is v' },
  { keys: 'Space', does: 'pause / resume' },
  { keys: '.', does: 'single step (1/60 s) while paused' },
  { keys: 'R', does: 'reset the character' },
  { keys: '[  ]', does: 'slower / faster tempo (1/8 … 1)' },
  { keys: 'C', does: 'next character' },
  { keys: '1 – 9', does: 'choose mapping' },
  { keys: 'Tab', does: 'mirror the legs (the Cossack switch); the dimmer violet miniatures beside the others show what switching now would give' },
  { keys: 'mouse wheel', does: `look-ahead of the predictions (${LOOKAHEAD_MIN_S} … ${LOOKAHEAD_MAX_S} s)` },
  { keys: 'P  Shift+P', does: `next / previous sample pattern (${PATTERNS.map(patternLabel).join(', ')})` },
  { keys: '-  =', does: `closer / wider sample spacing (${SPACING_MIN_PX} … ${SPACING_MAX_PX} px)` },
  { keys: 'A', does: 'automatic control on / off (the red dot: balance by default; choose the objective in the panel)' },
  { keys: 'I  O', does: 'mark the take\'s in / out point at this moment (what a shared link plays)' },
  { keys: 'S', does: 'share: copy a link to this take (it replays exactly)' },
  { keys: 'G', does: 'ghost of the last finished take, in step with this one, on / off (choose another take in the panel)' },
  { keys: 'E', does: 'mapping editor: make and change mappings (drag the character\'s parts, or type angles)' },
  { keys: 'timeline', does: 'drag back to see any moment of the take; Space there re-takes from it (the old take stays in the take list)' },
  { keys: 'player', does: 'a shared link opens paused at its start: Space plays / pauses, R goes back to the start, S shares it on, Esc returns to performing' },
  { keys: '?', does: 'this help' },
  { keys: 'Esc', does: 'close help' },
];

export interface KeyLike {
  key: string;
  code: string;
  ctrlKey: boolean;
  metaKey: boolean;
  altKey: boolean;
  /** absent counts as not held (then an upper-case key means Shift) */
  shiftKey?: boolean;
  repeat: boolean;
}

/** The action for a key press, or null (the browser keeps the key). */
export function actionFor(e: KeyLike): Action | null {
  // leave the browser's own shortcuts (reload, tabs, devtools) alone
  if (e.ctrlKey || e.metaKey || e.altKey) return null;
  if (e.key === '?') return { type: 'help' };
  if (e.key === 'Escape') return { type: 'escape' };
  // holding these down should not toggle them back and forth
  const once = <A extends Action>(a: A): A | null => (e.repeat ? null : a);
  switch (e.code) {
    case 'Space':
      return once({ type: 'pause' });
    case 'Tab':
      return once({ type: 'mirror' });
    case 'BracketLeft':
      return { type: 'tempoDown' };
    case 'BracketRight':
      return { type: 'tempoUp' };
    case 'Period':
    case 'NumpadDecimal':
      return { type: 'step' };
    case 'Minus':
    case 'NumpadSubtract':
      return { type: 'spacing', step: -1 };
    case 'Equal':
    case 'NumpadAdd':
      return { type: 'spacing', step: 1 };
  }
  const key = e.key.toLowerCase();
  if (key === 'r') return once({ type: 'reset' });
  if (key === 'c') return once({ type: 'character' });
  if (key === 'a') return once({ type: 'auto' });
  if (key === 'i') return once({ type: 'markIn' });
  if (key === 'o') return once({ type: 'markOut' });
  if (key === 's') return once({ type: 'share' });
  if (key === 'e') return once({ type: 'editor' });
  if (key === 'g') return once({ type: 'ghost' });
  if (key === 'p') return { type: 'pattern', step: (e.shiftKey ?? e.key === 'P') ? -1 : 1 };
  if (key === '-') return { type: 'spacing', step: -1 };
  if (key === '=' || key === '+') return { type: 'spacing', step: 1 };
  if (key === '[') return { type: 'tempoDown' };
  if (key === ']') return { type: 'tempoUp' };
  if (key === '.') return { type: 'step' };
  if (/^[1-9]$/.test(e.key)) return once({ type: 'mapping', index: Number(e.key) - 1 });
  return null;
}

/** Where the keys are the writer's, not the performer's: a text field. A button, a select, a slider or a box is not one. */
export function isTextEntry(target: EventTarget | null): boolean {
  if (!(target instanceof HTMLElement)) return false;
  if (target.isContentEditable || target instanceof HTMLTextAreaElement) return true;
  return target instanceof HTMLInputElement && !['checkbox', 'button', 'range', 'radio', 'submit', 'reset', 'file', 'color'].includes(target.type);
}

/**
 * Listens on `target` before anything on the page does (the capture phase), so a control that
 * has the focus after a click never gets the performer's keys: Space pauses instead of pressing
 * the focused button, P steps the pattern instead of searching a focused list. Returns the
 * function that stops listening.
 */
export function bindKeys(target: Window, run: (a: Action) => void): () => void {
  const onKey = (e: KeyboardEvent) => {
    const action = actionFor(e);
    const typing = isTextEntry(e.target);
    // Tab is the performer's mirror switch everywhere: it never moves focus
    if (e.code === 'Tab' || e.key === 'Tab') e.preventDefault();
    if (!action) return;
    // typing into a text field keeps its keys, except the two that must always work
    if (typing && action.type !== 'mirror' && action.type !== 'escape') return;
    e.preventDefault();
    e.stopPropagation();
    run(action);
  };
  // a button "clicks" on Space's release: that half of the press is the performer's too
  const onKeyUp = (e: KeyboardEvent) => {
    if ((e.code === 'Space' || e.key === ' ') && !isTextEntry(e.target)) e.preventDefault();
  };
  target.addEventListener('keydown', onKey, { capture: true });
  target.addEventListener('keyup', onKeyUp, { capture: true });
  return () => {
    target.removeEventListener('keydown', onKey, { capture: true });
    target.removeEventListener('keyup', onKeyUp, { capture: true });
  };
}
