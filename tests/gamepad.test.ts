// The gamepad's mapping (core/gamepad.ts): the stick's absolute place in the square, its dead zone,
// its clutch (takes hold past the dead zone, glides instead of jumping, lets go at rest) and the
// buttons' edges.
import { describe, expect, test } from 'vitest';
import { DEAD_ZONE, GLIDE_PER_S, PAD_BUTTONS, PadButtons, PadStick, stickInput, type PadHost } from '../web/core/gamepad';
import type { Input } from '../web/core/input';

/** A session stand-in: the input as set, every set logged. */
function host(start: Input = { u: 0.5, v: 0.5 }) {
  const h = {
    input: { ...start },
    sets: [] as Input[],
    generation: 0,
    held: false,
  };
  const port: PadHost = {
    input: () => ({ ...h.input }),
    setInput: (u, v) => {
      h.input = { u, v };
      h.sets.push({ u, v });
    },
    generation: () => h.generation,
    held: () => h.held,
  };
  return { h, port };
}

const FRAME = 1 / 60;

describe('stickInput: where the stick points in the square', () => {
  test('at rest and inside the dead zone it points nowhere', () => {
    expect(stickInput(0, 0)).toBeNull();
    expect(stickInput(DEAD_ZONE * 0.99, 0)).toBeNull();
    expect(stickInput(0.1, -0.1)).toBeNull();
    expect(stickInput(NaN, 0)).toBeNull();
  });

  test('absolute: full tilt is the edge, up is v = 1, a diagonal reaches the corner', () => {
    expect(stickInput(1, 0)).toEqual({ u: 1, v: 0.5 });
    expect(stickInput(-1, 0)).toEqual({ u: 0, v: 0.5 });
    // the Gamepad API's y grows downwards; the square's v grows upwards
    expect(stickInput(0, -1)).toEqual({ u: 0.5, v: 1 });
    expect(stickInput(0, 1)).toEqual({ u: 0.5, v: 0 });
    const corner = stickInput(Math.SQRT1_2, -Math.SQRT1_2)!;
    expect(corner.u).toBeCloseTo(1, 9);
    expect(corner.v).toBeCloseTo(1, 9);
  });

  test('the dead zone is scaled out: just past it is the middle, not a step away', () => {
    const just = stickInput(DEAD_ZONE + 1e-6, 0)!;
    expect(just.u).toBeCloseTo(0.5, 5);
    const half = stickInput(DEAD_ZONE + (1 - DEAD_ZONE) / 2, 0)!;
    expect(half.u).toBeCloseTo(0.75, 9);
  });

  test('pads that report past the round gate clamp to the square', () => {
    const i = stickInput(1, -1)!;
    expect(i).toEqual({ u: 1, v: 1 });
  });
});

describe('PadStick: the stick’s clutch', () => {
  test('at rest it never touches the input (the mouse keeps it, springing back drags nothing)', () => {
    const { h, port } = host({ u: 0.2, v: 0.8 });
    const s = new PadStick(port);
    for (let k = 0; k < 30; k++) s.update(0.05, -0.1, FRAME);
    expect(s.holding).toBe(false);
    expect(h.sets).toEqual([]);
  });

  test('pushed past the dead zone it takes hold and glides to the stick, never jumping', () => {
    const { h, port } = host({ u: 0.2, v: 0.8 });
    const s = new PadStick(port);
    expect(s.update(1, 0, FRAME)).toBe(true);
    expect(s.holding).toBe(true);
    const step = GLIDE_PER_S * FRAME;
    let prev = { u: 0.2, v: 0.8 };
    let frames = 1;
    while (h.input.u !== 1 || h.input.v !== 0.5) {
      expect(s.update(1, 0, FRAME)).toBe(false);
      frames++;
      expect(frames).toBeLessThan(100);
    }
    for (const i of h.sets) {
      expect(Math.hypot(i.u - prev.u, i.v - prev.v)).toBeLessThanOrEqual(step + 1e-12);
      prev = i;
    }
    // the distance was hypot(0.8, 0.3) ≈ 0.854 of the square: that many glide steps
    expect(h.sets.length).toBe(Math.ceil(Math.hypot(0.8, 0.3) / step));
  });

  test('once there it follows the stick absolutely, and only sets what changed', () => {
    const { h, port } = host();
    const s = new PadStick(port);
    s.update(0.6, 0, FRAME);
    for (let k = 0; k < 10; k++) s.update(0.6, 0, FRAME);
    const n = h.sets.length;
    s.update(0.6, 0, FRAME);
    expect(h.sets.length).toBe(n);
    s.update(0, -1, FRAME);
    expect(h.input).toEqual({ u: 0.5, v: 1 });
  });

  test('back at rest it lets go, and the input stays where it was', () => {
    const { h, port } = host();
    const s = new PadStick(port);
    for (let k = 0; k < 20; k++) s.update(-1, 0, FRAME);
    expect(h.input).toEqual({ u: 0, v: 0.5 });
    s.update(0, 0, FRAME);
    expect(s.holding).toBe(false);
    expect(h.input).toEqual({ u: 0, v: 0.5 });
    // taking hold again glides once more, from where it was left
    const before = h.sets.length;
    s.update(1, 0, FRAME);
    expect(h.sets[before]!.u).toBeCloseTo(GLIDE_PER_S * FRAME, 12);
  });

  test('a reset moves the input: the stick glides from the new place rather than jumping back', () => {
    const { h, port } = host();
    const s = new PadStick(port);
    for (let k = 0; k < 20; k++) s.update(1, 0, FRAME);
    h.input = { u: 0.5, v: 0.5 };
    h.generation++;
    s.update(1, 0, FRAME);
    expect(h.input.u).toBeCloseTo(0.5 + GLIDE_PER_S * FRAME, 12);
  });

  test('while something else holds the input (the editor, the player) the stick only looks', () => {
    const { h, port } = host();
    const s = new PadStick(port);
    h.held = true;
    s.update(1, 0, FRAME);
    expect(s.holding).toBe(false);
    expect(h.sets).toEqual([]);
  });
});

describe('PadButtons: a press is one action', () => {
  test('each button gives its action once per press, held or not', () => {
    const b = new PadButtons();
    const pressed = (...i: number[]) => Array.from({ length: 16 }, (_, k) => i.includes(k));
    expect(b.update(pressed())).toEqual([]);
    expect(b.update(pressed(0))).toEqual([{ type: 'pause' }]);
    expect(b.update(pressed(0))).toEqual([]);
    expect(b.update(pressed())).toEqual([]);
    expect(b.update(pressed(0, 3))).toEqual([{ type: 'pause' }, { type: 'auto' }]);
    expect(b.update(pressed(1, 2, 5))).toEqual([{ type: 'reset' }, { type: 'mirror' }, { type: 'predictions' }]);
    // a pad with fewer buttons than the standard layout
    expect(b.update([true])).toEqual([{ type: 'pause' }]);
  });

  test('the table names what the help shows: mirror, pause, reset, automatic control, predictions', () => {
    expect(new Set(PAD_BUTTONS.map((x) => x.action.type))).toEqual(new Set(['mirror', 'pause', 'reset', 'auto', 'predictions']));
    expect(new Set(PAD_BUTTONS.map((x) => x.index)).size).toBe(PAD_BUTTONS.length);
  });
});
