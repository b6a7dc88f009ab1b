// The page around the app: its elements by id, its storage, and the last word when it cannot start.
import type { KeyValueStore } from '../core/preferences';
import { messageOf } from '../core/text';

export const byId = <T extends HTMLElement>(id: string): T => {
  const el = document.getElementById(id);
  if (!el) throw new Error(`index.html lacks #${id}`);
  return el as T;
};

/** localStorage, or null where touching it throws (sandboxed and privacy modes: nothing persists then). */
export function storage(): KeyValueStore | null {
  try {
    return window.localStorage;
  } catch {
    return null;
  }
}

export function showFatal(e: unknown): void {
  const el = document.getElementById('fatal');
  if (!el) return;
  el.textContent = `Glimpse could not start: ${messageOf(e)}`;
  el.hidden = false;
}
