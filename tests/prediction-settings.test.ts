// The performer's prediction choices: defaults from the paper, clamping, cycling, persistence.
import { beforeAll, describe, expect, test } from 'vitest';
import { clampSpacing, cyclePattern, defaultPredictionSettings, sanitisePredictions, SPACING_MAX_PX, SPACING_MIN_PX, stepSpacing } from '../web/core/predictions/prediction-settings';
import { PATTERNS } from '../web/core/sampling';
import { Session } from '../web/core/session';
import { defaultSettings, loadSettings, saveSettings, SETTINGS_KEY, type KeyValueStore, Preferences } from '../web/core/preferences';
import { simPhysics } from '../web/core/sim-physics';
import { loadWasm } from './support/wasm';

const memory = (): KeyValueStore & { data: Map<string, string> } => {
  const data = new Map<string, string>();
  return { data, getItem: (k) => data.get(k) ?? null, setItem: (k, v) => void data.set(k, v) };
};

describe('prediction settings', () => {
  test('defaults are the paper\'s: on, five-point cross, 75 px, 0.35 s; failed culled, no trails; falls warned of within 1 s, motion arrows on', () => {
    expect(defaultPredictionSettings()).toEqual({ on: true, pattern: 'cross5', spacing: 75, lookahead: 0.35, fixedSize: 5, warnWithin: 1, showFailed: false, motionCue: true, trails: false, modePreviews: true });
    expect(defaultSettings().predictions).toEqual(defaultPredictionSettings());
  });

  test('P cycles through every pattern and back; Shift+P goes the other way', () => {
    let p = defaultPredictionSettings().pattern;
    const seen = [p];
    for (let k = 1; k < PATTERNS.length; k++) seen.push((p = cyclePattern(p, 1)));
    expect(new Set(seen).size).toBe(PATTERNS.length);
    expect(cyclePattern(p, 1)).toBe('cross5');
    expect(cyclePattern('cross5', -1)).toBe(PATTERNS[PATTERNS.length - 1]);
  });

  test('spacing steps by 5 px within 30 … 200 px', () => {
    expect(stepSpacing(75, 1)).toBe(80);
    expect(stepSpacing(75, -1)).toBe(70);
    expect(stepSpacing(SPACING_MAX_PX, 1)).toBe(SPACING_MAX_PX);
    expect(stepSpacing(SPACING_MIN_PX, -1)).toBe(SPACING_MIN_PX);
    expect(clampSpacing(NaN)).toBe(75);
    expect(clampSpacing(5)).toBe(SPACING_MIN_PX);
  });

  test('stored values are read field by field; bad ones fall back', () => {
    expect(sanitisePredictions({ on: false, pattern: 'grid9', spacing: 120, lookahead: 0.8, fixedSize: 7, warnWithin: 1.5, showFailed: true, motionCue: false, trails: true, modePreviews: false })).toEqual({
      on: false, pattern: 'grid9', spacing: 120, lookahead: 0.8, fixedSize: 7, warnWithin: 1.5, showFailed: true, motionCue: false, trails: true, modePreviews: false,
    });
    // the verdict horizon is one of its choices or nothing: 0.9 s is not offered
    expect(sanitisePredictions({ warnWithin: 0.9 }).warnWithin).toBe(1);
    expect(sanitisePredictions({ warnWithin: 0 }).warnWithin).toBe(0);
    expect(sanitisePredictions({ on: 'yes', pattern: 'spiral', spacing: 9999, lookahead: -3, fixedSize: 40, trails: 1 })).toEqual({
      ...defaultPredictionSettings(), spacing: SPACING_MAX_PX, lookahead: 0.1, fixedSize: 9,
    });
    expect(sanitisePredictions(null)).toEqual(defaultPredictionSettings());
    expect(sanitisePredictions([1, 2])).toEqual(defaultPredictionSettings());
  });

  test('an old stored entry without predictions gets the defaults', () => {
    const store = memory();
    store.setItem(SETTINGS_KEY, JSON.stringify({ character: 'biped', tempo: 0.5 }));
    expect(loadSettings(store).predictions).toEqual(defaultPredictionSettings());
  });
});

describe('a session keeps its prediction choices', () => {
  beforeAll(loadWasm);

  test('pattern, spacing, look-ahead and display options are changed through the preferences and persist', () => {
    const store = memory();
    const first = new Session(simPhysics, new Preferences(loadSettings(store)));
    let changes = 0;
    first.preferences.onChange(() => (changes++, saveSettings(store, first.settings)));
    first.preferences.cyclePattern(1);
    first.preferences.stepSpacing(1);
    first.preferences.stepSpacing(1);
    first.preferences.stepLookahead(2); // two wheel notches up
    first.preferences.setPrediction('showFailed', true);
    first.preferences.setPrediction('on', false);
    first.preferences.setPrediction('pattern', 'nonsense' as never); // ignored
    expect(changes).toBe(6);
    first.dispose();
    const second = new Session(simPhysics, new Preferences(loadSettings(store)));
    expect(second.settings.predictions).toEqual({ on: false, pattern: 'grid9', spacing: 85, lookahead: 0.45, fixedSize: 5, warnWithin: 1, showFailed: true, motionCue: true, trails: false, modePreviews: true });
    second.preferences.stepLookahead(100);
    expect(second.settings.predictions.lookahead).toBe(1);
    second.preferences.stepLookahead(-100);
    expect(second.settings.predictions.lookahead).toBe(0.1);
    second.dispose();
  });

  test('stepHolding holds an input for an exact number of steps, paused or not', () => {
    const s = new Session(simPhysics, new Preferences(defaultSettings()));
    s.setPaused(true);
    s.stepHolding(0.2, 0.8, 37);
    expect(s.sim.stepCount()).toBe(37);
    expect(s.input()).toEqual({ u: 0.2, v: 0.8 });
    expect(s.paused).toBe(true);
    s.dispose();
  });
});
