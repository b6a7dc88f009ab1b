// window.glimpse: a small, read-only handle for end-to-end tests and for performers poking at
// the console. It only reads; everything that changes the performance goes through the same
// pointer and keys a person uses, so a test exercises what a person would.
import type { Square } from '../core/input';
import type { SessionState } from '../core/session';

export interface GlimpseState extends SessionState {
  /** the input square on screen, CSS px relative to the page */
  inputSquare: Square;
  /** the help overlay is showing */
  help: boolean;
}

export interface GlimpseHandle {
  /** bumped when state() changes incompatibly; fields are only ever added */
  readonly version: 1;
  /** A fresh plain-data snapshot of the performance. */
  state(): GlimpseState;
}

declare global {
  interface Window {
    glimpse?: GlimpseHandle;
  }
}

export function installHandle(state: () => GlimpseState): GlimpseHandle {
  const handle: GlimpseHandle = Object.freeze({ version: 1 as const, state });
  Object.defineProperty(window, 'glimpse', { value: handle, configurable: true, enumerable: true, writable: false });
  return handle;
}
