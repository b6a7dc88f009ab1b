// A gamepad performs like the pointer (ui/gamepad.ts reads the Gamepad API and feeds this): the
// left stick is the input square, absolutely (centre is its middle, full tilt its edges), with a
// dead zone, and through a clutch of its own, the stick's counterpart of core/clutch.ts:
//
// - at rest (inside the dead zone) the stick does not hold the input: it stays where it was, so
//   the mouse can take it, and letting the stick spring back never drags the character to the
//   middle of the square;
// - pushed past the dead zone it takes hold, but its point may be far from where the input is
//   held: the input glides there (GLIDE_PER_S) instead of jumping, then follows the stick. A
//   jump would ask for a new pose in one frame, which is what throws a character.
//
// Buttons are edges: a press is one action (the same actions the keys give, ui/commands.ts).
// Pure: no DOM, so Node tests drive it with made-up pads.
import type { Input } from './input';

/** Stick tilt (0 … 1 of full) below which it is at rest: worn sticks rest off centre by up to ~0.15. */
export const DEAD_ZONE = 0.2;
/** How fast (square widths per second) the input glides to the stick after it takes hold. */
export const GLIDE_PER_S = 4;

/** What one poll of a pad says: axes −1 … 1 (y down), buttons pressed or not. */
export interface PadReading {
  id: string;
  axes: readonly number[];
  pressed: readonly boolean[];
}

export type PadAction = { type: 'pause' } | { type: 'reset' } | { type: 'mirror' } | { type: 'auto' } | { type: 'predictions' };

/** The buttons, in the standard mapping's numbering (w3.org/TR/gamepad, "standard" layout). */
export const PAD_BUTTONS: readonly { index: number; name: string; action: PadAction; does: string }[] = [
  { index: 0, name: 'A (bottom)', action: { type: 'pause' }, does: 'pause / resume' },
  { index: 1, name: 'B (right)', action: { type: 'reset' }, does: 'reset the character (in the player: back to the start)' },
  { index: 2, name: 'X (left)', action: { type: 'mirror' }, does: 'mirror the legs (the Cossack switch)' },
  { index: 3, name: 'Y (top)', action: { type: 'auto' }, does: 'automatic control on / off' },
  { index: 5, name: 'right bumper', action: { type: 'predictions' }, does: 'predictions on / off' },
];

const clamp01 = (t: number) => (t < 0 ? 0 : t > 1 ? 1 : t);

/**
 * Where the stick points in the square, or null at rest. The round gate is stretched onto the
 * square (so full tilt on a diagonal reaches the corner), and the dead zone is scaled out (just
 * past it is the middle of the square, not a step away from it).
 */
export function stickInput(x: number, y: number): Input | null {
  const r = Math.hypot(x, y);
  if (!(r > DEAD_ZONE)) return null;
  const reach = Math.min(1, (r - DEAD_ZONE) / (1 - DEAD_ZONE));
  const scale = reach / Math.max(Math.abs(x), Math.abs(y));
  return { u: clamp01(0.5 + (x * scale) / 2), v: clamp01(0.5 - (y * scale) / 2) };
}

export interface PadHost {
  /** the performer's input as it stands */
  input(): Input;
  setInput(u: number, v: number): void;
  /** a reset or another character moves the input: a glide starts again from there */
  generation(): number;
  /** something else holds the input (the mapping editor, the player): the stick only looks */
  held(): boolean;
}

export class PadStick {
  private grip: 'glide' | 'follow' | null = null;
  private generation = -1;

  constructor(private readonly host: PadHost) {}

  /** The stick holds the input. */
  get holding(): boolean {
    return this.grip !== null;
  }

  /** One poll: the stick at (x, y), `dt` seconds after the last. True when it took hold just now. */
  update(x: number, y: number, dt: number): boolean {
    const target = this.host.held() ? null : stickInput(x, y);
    if (!target) {
      this.grip = null;
      return false;
    }
    const took = this.grip === null;
    if (took || this.generation !== this.host.generation()) this.grip = 'glide';
    this.generation = this.host.generation();
    const now = this.host.input();
    const next = this.grip === 'glide' ? glide(now, target, GLIDE_PER_S * Math.max(0, dt)) : target;
    if (next.u === target.u && next.v === target.v) this.grip = 'follow';
    if (next.u !== now.u || next.v !== now.v) this.host.setInput(next.u, next.v);
    return took;
  }
}

/** `from` moved towards `to` by at most `step` (straight, so both axes arrive together). */
function glide(from: Input, to: Input, step: number): Input {
  const du = to.u - from.u, dv = to.v - from.v;
  const d = Math.hypot(du, dv);
  if (d <= step) return to;
  return { u: from.u + (du * step) / d, v: from.v + (dv * step) / d };
}

/** Button edges: what was pressed since the last poll, as actions. */
export class PadButtons {
  private down = new Set<number>();

  update(pressed: readonly boolean[]): PadAction[] {
    const out: PadAction[] = [];
    for (const b of PAD_BUTTONS) {
      const on = pressed[b.index] === true;
      if (on && !this.down.has(b.index)) out.push(b.action);
      if (on) this.down.add(b.index);
      else this.down.delete(b.index);
    }
    return out;
  }
}
