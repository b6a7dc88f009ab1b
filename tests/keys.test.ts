import { describe, expect, test } from 'vitest';
import { PATTERN_TABLE } from '../web/core/sampling';
import { challengeLine, type ChallengeState } from '../web/core/challenges/live-challenge';
import { bannerFor } from '../web/ui/hud';
import { actionFor, SHORTCUTS, type KeyLike } from '../web/ui/keys';

const key = (k: string, code: string, extra: Partial<KeyLike> = {}): KeyLike => ({
  key: k,
  code,
  ctrlKey: false,
  metaKey: false,
  altKey: false,
  repeat: false,
  ...extra,
});

describe('keyboard shortcuts', () => {
  test('each documented key does its job', () => {
    expect(actionFor(key(' ', 'Space'))).toEqual({ type: 'pause' });
    expect(actionFor(key('r', 'KeyR'))).toEqual({ type: 'reset' });
    expect(actionFor(key('R', 'KeyR'))).toEqual({ type: 'reset' });
    expect(actionFor(key('[', 'BracketLeft'))).toEqual({ type: 'tempoDown' });
    expect(actionFor(key(']', 'BracketRight'))).toEqual({ type: 'tempoUp' });
    expect(actionFor(key('c', 'KeyC'))).toEqual({ type: 'character' });
    expect(actionFor(key('1', 'Digit1'))).toEqual({ type: 'mapping', index: 0 });
    expect(actionFor(key('9', 'Digit9'))).toEqual({ type: 'mapping', index: 8 });
    expect(actionFor(key('Tab', 'Tab'))).toEqual({ type: 'mirror' });
    expect(actionFor(key('.', 'Period'))).toEqual({ type: 'step' });
    expect(actionFor(key('?', 'Slash'))).toEqual({ type: 'help' });
    expect(actionFor(key('Escape', 'Escape'))).toEqual({ type: 'escape' });
    expect(actionFor(key('a', 'KeyA'))).toEqual({ type: 'auto' });
    expect(actionFor(key('a', 'KeyA', { repeat: true }))).toBeNull();
    expect(actionFor(key('i', 'KeyI'))).toEqual({ type: 'markIn' });
    expect(actionFor(key('O', 'KeyO'))).toEqual({ type: 'markOut' });
    expect(actionFor(key('s', 'KeyS'))).toEqual({ type: 'share' });
    expect(actionFor(key('e', 'KeyE'))).toEqual({ type: 'editor' });
    expect(actionFor(key('e', 'KeyE', { repeat: true }))).toBeNull();
    expect(actionFor(key('g', 'KeyG'))).toEqual({ type: 'ghost' });
  });

  test('brackets and period go by position, so other keyboard layouts work', () => {
    // a German layout sends ü for the key where [ is on a US one
    expect(actionFor(key('ü', 'BracketLeft'))).toEqual({ type: 'tempoDown' });
    expect(actionFor(key(',', 'NumpadDecimal'))).toEqual({ type: 'step' });
  });

  test('held toggles do not flip back and forth; held steps and tempo repeat', () => {
    expect(actionFor(key(' ', 'Space', { repeat: true }))).toBeNull();
    expect(actionFor(key('Tab', 'Tab', { repeat: true }))).toBeNull();
    expect(actionFor(key('.', 'Period', { repeat: true }))).toEqual({ type: 'step' });
    expect(actionFor(key(']', 'BracketRight', { repeat: true }))).toEqual({ type: 'tempoUp' });
  });

  test("the browser's own shortcuts are left alone", () => {
    expect(actionFor(key('r', 'KeyR', { ctrlKey: true }))).toBeNull();
    expect(actionFor(key('r', 'KeyR', { metaKey: true }))).toBeNull();
    expect(actionFor(key('0', 'Digit0'))).toBeNull();
    expect(actionFor(key('x', 'KeyX'))).toBeNull();
  });

  test('P / Shift+P cycle the sample pattern; - and = change its spacing, held keys repeating', () => {
    expect(actionFor(key('p', 'KeyP'))).toEqual({ type: 'pattern', step: 1 });
    expect(actionFor(key('P', 'KeyP', { shiftKey: true }))).toEqual({ type: 'pattern', step: -1 });
    // Caps Lock sends 'P' without Shift: still forwards
    expect(actionFor(key('P', 'KeyP', { shiftKey: false }))).toEqual({ type: 'pattern', step: 1 });
    expect(actionFor(key('-', 'Minus'))).toEqual({ type: 'spacing', step: -1 });
    expect(actionFor(key('=', 'Equal'))).toEqual({ type: 'spacing', step: 1 });
    expect(actionFor(key('+', 'Equal', { shiftKey: true }))).toEqual({ type: 'spacing', step: 1 });
    expect(actionFor(key('-', 'NumpadSubtract'))).toEqual({ type: 'spacing', step: -1 });
    expect(actionFor(key('+', 'NumpadAdd'))).toEqual({ type: 'spacing', step: 1 });
    expect(actionFor(key('=', 'Equal', { repeat: true }))).toEqual({ type: 'spacing', step: 1 });
    // the digits stay the mappings'
    expect(actionFor(key('1', 'Digit1'))).toEqual({ type: 'mapping', index: 0 });
  });

  test('the help lists every shortcut', () => {
    const text = SHORTCUTS.map((s) => s.keys).join(' ');
    for (const k of ['Space', '.', 'R', '[', ']', 'C', '1 – 9', 'Tab', '?', 'P', 'Shift+P', '-', '=', 'wheel', 'A', 'I', 'O', 'S']) expect(text).toContain(k);
  });

  test("P's help names every pattern it steps through, in that order", () => {
    const p = SHORTCUTS.find((s) => s.keys.startsWith('P'))!.does;
    const at = PATTERN_TABLE.map((row) => p.indexOf(row.label));
    expect(at.every((i) => i >= 0)).toBe(true);
    expect([...at].sort((a, b) => a - b)).toEqual(at);
  });
});

describe('the banner on a touch screen', () => {
  test('names no key and offers the key\'s own action as a button; with a keyboard it names the key', () => {
    const at = (s: Partial<{ error: string | null; failed: boolean; paused: boolean }>, touch: boolean) => bannerFor({ error: null, failed: false, paused: false, touch, ...s });
    const r = actionFor(key('r', 'KeyR'))!.type;
    const space = actionFor(key(' ', 'Space'))!.type;
    expect(at({ failed: true }, true)).toEqual({ text: 'Fallen', kind: 'failed', action: { label: 'Start again', command: r } });
    expect(at({ paused: true }, true)).toMatchObject({ kind: 'paused', action: { label: 'Play', command: space } });
    expect(at({ error: 'NaN in the state', failed: true }, true)).toMatchObject({ kind: 'error', text: 'Simulation error: NaN in the state', action: { command: r } });
    for (const s of [{ failed: true }, { paused: true }, { error: 'x' }]) {
      expect(at(s, true).text).not.toMatch(/press|Space|\bR\b/);
      expect(at(s, false).action).toBeNull();
      expect(at(s, false).text).toMatch(/press R|Space plays/);
    }
    // the error wins over a fall, a fall over a pause; nothing to say, no banner
    expect(at({ failed: true, paused: true }, true).kind).toBe('failed');
    expect(at({}, true)).toEqual({ text: '', kind: '', action: null });
  });
});

describe('a challenge\'s line on a touch screen', () => {
  test('names the settings\' buttons where a keyboard\'s line names R and S, for every verdict', () => {
    const base: ChallengeState = { id: 'biped-box', title: 'Step up onto the box', goal: '', world: 'box', attempt: 2, elapsed: 3.5, limit: 20, verdict: 'running', progress: { done: 0, of: 1, unit: 's' }, stage: 0, stages: 1, best: null, finishX: null };
    for (const verdict of ['done', 'fell', 'timeUp', 'interrupted'] as const) {
      const keys = challengeLine({ ...base, verdict }).text;
      const touch = challengeLine({ ...base, verdict }, true).text;
      expect(keys, verdict).toMatch(/\bR (again|for a new attempt)/);
      expect(touch, verdict).not.toMatch(/\b[RS]\b/);
      expect(touch, verdict).toMatch(/Reset (again|for a new attempt)/);
      expect(touch.replace(/Share link/g, 'S').replace(/Reset/g, 'R'), verdict).toBe(keys);
    }
    expect(challengeLine({ ...base, verdict: 'done' }, true).text).toMatch(/Share link shares it/);
  });
});

