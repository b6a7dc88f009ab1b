// The first-minute guide: every shipped character has its words for every mapping, and the steps
// are done by performing (holding the input, crossing the square, a few seconds of it), not clicks.
import { beforeAll, describe, expect, test } from 'vitest';
import { AXES_SPAN, Coach, parsePerform, TRY_SECONDS, type CoachHost } from '../web/core/coach';
import { Sim } from '../web/physics';
import { loadWasm } from './support/wasm';

beforeAll(loadWasm);

function guide(character = 'luxo', mapping = 'hop') {
  const done: string[] = [];
  const host: CoachHost = {
    character: () => character,
    mapping: () => mapping,
    words: (c) => parsePerform(Sim.characterSpec(c)),
    coached: (c) => done.includes(c),
    done: (c) => done.push(c),
    lookahead: () => 0.35,
  };
  return { coach: new Coach(host), done };
}

describe('the guide', () => {
  test('every shipped character has words for each of its mappings', () => {
    for (const c of Sim.characters()) {
      const w = parsePerform(Sim.characterSpec(c));
      expect(w, c).not.toBeNull();
      const sim = new Sim(c);
      try {
        for (const m of sim.mappings()) expect(Object.keys(w!.mappings), `${c} ${m}`).toContain(m);
      } finally {
        sim.free();
      }
    }
  });

  test('each step says its piece in at most 160 characters, for every character and mapping', () => {
    // a laptop's card takes two lines of about 90 (at 1280 × 720 a third would reach up over the
    // square's bottom labels; the first-minute browser test measures the card), a phone's four of 45
    const still = { u: 0.5, v: 0.5 };
    for (const c of Sim.characters()) {
      const words = parsePerform(Sim.characterSpec(c))!;
      for (const m of Object.keys(words.mappings)) {
        const { coach } = guide(c, m);
        const steps = [coach.frame(still, false, 1 / 60, false)!, coach.frame(still, true, 1 / 60, false)!];
        for (const [du, dv] of [[0, -1], [0, 1], [-1, 0], [1, 0]]) coach.frame({ u: 0.5 + (du! * AXES_SPAN.u) / 2, v: 0.5 + (dv! * AXES_SPAN.v) / 2 }, true, 1 / 60, false);
        steps.push(coach.frame(still, true, 1 / 60, false)!);
        expect(steps.map((v) => v.kind), `${c} ${m}`).toEqual(['take', 'axes', 'try']);
        for (const v of steps) {
          const text = v.parts.map((p) => p.text).join('');
          expect(text.length, `${c} ${m} ${v.kind}: ${text}`).toBeLessThanOrEqual(160);
        }
      }
    }
  });

  test('on a touch screen the move to try names the Mirror button, not the Tab key', () => {
    const { coach } = guide('biped', 'cossack');
    const still = { u: 0.5, v: 0.5 };
    coach.frame(still, true, 1 / 60, true);
    for (const [du, dv] of [[0, -1], [0, 1], [-1, 0], [1, 0]]) coach.frame({ u: 0.5 + (du! * AXES_SPAN.u) / 2, v: 0.5 + (dv! * AXES_SPAN.v) / 2 }, true, 1 / 60, true);
    const touch = coach.frame(still, true, 1 / 60, true)!;
    expect(touch.kind).toBe('try');
    const text = touch.parts.map((p) => p.text).join('');
    expect(text).toMatch(/Mirror swaps the legs/);
    expect(text).not.toMatch(/Tab/);
    expect(coach.frame(still, true, 1 / 60, false)!.parts.map((p) => p.text).join('')).toMatch(/Tab swaps the legs/);
  });

  test('words that are not there are refused, naming the field', () => {
    expect(() => parsePerform(JSON.stringify({ perform: { who: 'x', mappings: { hop: { left: 'a', right: 'b', down: 'c', up: '' } } } }))).toThrow(/perform\.mappings\.hop\.up/);
    expect(parsePerform(JSON.stringify({ name: 'plain' }))).toBeNull();
  });

  test('take hold, cross the square, perform a while: three steps, then done for good', () => {
    const { coach, done } = guide();
    const still = { u: 0.5, v: 0.5 };
    expect(coach.frame(still, false, 1 / 60, false)!.kind).toBe('take');
    // waiting does nothing: only taking hold moves on
    for (let k = 0; k < 600; k++) coach.frame(still, false, 1 / 60, false);
    expect(coach.frame(still, false, 1 / 60, false)!.kind).toBe('take');
    const axes = coach.frame(still, true, 1 / 60, false)!;
    expect(axes.kind).toBe('axes');
    expect(axes.parts.map((p) => p.text).join('')).toMatch(/crouch ↔ stretch.*lean back ↔ lean forward/);
    // up and down alone is not enough; then left and right too
    coach.frame({ u: 0.5, v: 0.5 - AXES_SPAN.v / 2 }, true, 1 / 60, false);
    expect(coach.frame({ u: 0.5, v: 0.5 + AXES_SPAN.v / 2 }, true, 1 / 60, false)!.kind).toBe('axes');
    coach.frame({ u: 0.5 - AXES_SPAN.u / 2, v: 0.5 }, true, 1 / 60, false);
    const tryIt = coach.frame({ u: 0.5 + AXES_SPAN.u / 2, v: 0.5 }, true, 1 / 60, false)!;
    expect(tryIt.kind).toBe('try');
    expect(tryIt.parts[0]!.text).toMatch(/^Hop/);
    // seconds not holding the input do not count
    for (let k = 0; k < 60 * TRY_SECONDS; k++) coach.frame(still, false, 1 / 60, false);
    expect(done).toEqual([]);
    let last = tryIt as ReturnType<Coach['frame']>;
    for (let k = 0; k < 60 * TRY_SECONDS + 2; k++) last = coach.frame(still, true, 1 / 60, false);
    expect(last).toBeNull();
    expect(done).toEqual(['luxo']);
    expect(coach.frame(still, true, 1 / 60, false)).toBeNull();
  });

  test('a finger is told to touch and drag; skip ends it; restart shows it from the start', () => {
    const { coach, done } = guide();
    expect(coach.frame({ u: 0.5, v: 0.5 }, false, 0, true)!.parts[0]!.text).toMatch(/Touch the square and drag/);
    coach.skip();
    expect(done).toEqual(['luxo']);
    expect(coach.frame({ u: 0.5, v: 0.5 }, false, 0, true)).toBeNull();
    done.length = 0;
    coach.restart();
    expect(coach.frame({ u: 0.5, v: 0.5 }, false, 0, false)!.step).toBe(1);
  });
});
