import { beforeAll, describe, expect, test } from 'vitest';
import { Session } from '../web/core/session';
import { defaultSettings, loadSettings, saveSettings, SETTINGS_KEY, Preferences } from '../web/core/preferences';
import { simPhysics as physics } from '../web/core/sim-physics';
import { MemoryStorage, refusingStorage } from './support/storage';
import { loadWasm } from './support/wasm';

// the gain range is the physics' own (Sim.limits())
beforeAll(loadWasm);



describe('settings persistence', () => {
  test('empty storage gives the defaults (luxo, tempo 1/3, gains ×1, wireframe on)', () => {
    const s = loadSettings(new MemoryStorage());
    expect(s).toEqual(defaultSettings());
    expect(s.character).toBe('luxo');
    expect(s.tempo).toBeCloseTo(1 / 3, 12);
    expect(s.display.wireframe).toBe(true);
  });

  test('what is saved is loaded', () => {
    const store = new MemoryStorage();
    const s = defaultSettings();
    s.character = 'biped';
    s.mappings = { biped: 'cossack' };
    s.tempo = 0.5;
    s.gainScale = 2.5;
    s.display.hash = true;
    s.display.inputSquare = false;
    expect(saveSettings(store, s)).toBe(true);
    expect([...store.data.keys()]).toEqual([SETTINGS_KEY]);
    expect(loadSettings(store)).toEqual(s);
  });

  test('corrupt JSON falls back to the defaults', () => {
    const store = new MemoryStorage();
    store.setItem(SETTINGS_KEY, '{"tempo": 0.5,');
    expect(loadSettings(store)).toEqual(defaultSettings());
  });

  test('bad fields fall back one by one; good ones survive', () => {
    const store = new MemoryStorage();
    store.setItem(
      SETTINGS_KEY,
      JSON.stringify({ character: 42, tempo: 99, gainScale: 0.01, mappings: { luxo: 'hop', biped: 7 }, display: { hud: false, hash: 'yes' }, extra: 1 }),
    );
    const s = loadSettings(store);
    expect(s.character).toBe('luxo');
    expect(s.tempo).toBe(1); // clamped to the top
    expect(s.gainScale).toBe(0.1); // clamped to the bottom
    expect(s.mappings).toEqual({ luxo: 'hop' });
    expect(s.display).toEqual({ ...defaultSettings().display, hud: false });
  });

  test('storage that throws counts as empty and refuses writes without throwing', () => {
    expect(loadSettings(refusingStorage)).toEqual(defaultSettings());
    expect(saveSettings(refusingStorage, defaultSettings())).toBe(false);
    expect(loadSettings(null)).toEqual(defaultSettings());
  });
});

describe('a session keeps its settings across page loads', () => {

  test('character, mapping, tempo, gains and display options come back', () => {
    const store = new MemoryStorage();
    const first = new Session(physics, new Preferences(loadSettings(store)));
    first.preferences.onChange(() => saveSettings(store, first.settings));
    first.setCharacter('biped');
    expect(first.selectMapping('cossack')).toBe(true);
    first.preferences.tempoUp();
    first.setGainScale(1.5);
    first.preferences.setDisplay('hash', true);
    expect(store.writes).toBeGreaterThan(0);
    first.dispose();

    const second = new Session(physics, new Preferences(loadSettings(store)));
    expect(second.character).toBe('biped');
    expect(second.sim.mapping()).toBe('cossack');
    expect(second.tempo).toBeCloseTo(1 / 2, 12);
    expect(second.settings.gainScale).toBe(1.5);
    expect(second.settings.display.hash).toBe(true);
    second.dispose();
  });

  test('a stored character that no longer exists falls back to luxo', () => {
    const store = new MemoryStorage();
    store.setItem(SETTINGS_KEY, JSON.stringify({ character: 'dragon', mappings: { luxo: 'nope' } }));
    const s = new Session(physics, new Preferences(loadSettings(store)));
    expect(s.character).toBe('luxo');
    expect(s.sim.mapping()).toBe('hop');
    s.dispose();
  });

  test('the world chosen in More → World comes back; a challenge\'s world is not kept', () => {
    const store = new MemoryStorage();
    const first = new Session(physics, new Preferences(loadSettings(store)));
    first.preferences.onChange(() => saveSettings(store, first.settings));
    expect(first.world).toBe('flat');
    first.chooseWorld('ramp-gap');
    expect(first.world).toBe('ramp-gap');
    // a challenge puts the character in its own world (as LiveChallenge does): the choice stays
    first.setCharacter('luxo', 'steps');
    expect(first.world).toBe('steps');
    first.dispose();
    const second = new Session(physics, new Preferences(loadSettings(store)));
    expect(second.world).toBe('ramp-gap');
    expect(second.liveSim.world).toBe('ramp-gap');
    // a world that does not exist is not chosen, and the choice before it stays
    second.chooseWorld('moon');
    expect(second.world).toBe('ramp-gap');
    expect(second.settings.world).toBe('ramp-gap');
    second.dispose();
  });

  test('a damaged stored world is ignored: the flat ground, and the page goes on', () => {
    for (const world of [42, '', 'Ramp Gap', 'x'.repeat(41), '../steps', null]) {
      const store = new MemoryStorage();
      store.setItem(SETTINGS_KEY, JSON.stringify({ character: 'biped', world }));
      const settings = loadSettings(store);
      expect(settings).toMatchObject({ character: 'biped', world: 'flat' });
      const s = new Session(physics, new Preferences(settings));
      expect(s.world).toBe('flat');
      s.dispose();
    }
    // well formed, but a world this version does not have (one since removed)
    const store = new MemoryStorage();
    store.setItem(SETTINGS_KEY, JSON.stringify({ character: 'biped', world: 'moon' }));
    const s = new Session(physics, new Preferences(loadSettings(store)));
    expect(s.state()).toMatchObject({ character: 'biped', world: 'flat' });
    expect(s.settings.world).toBe('flat');
    s.dispose();
  });
});
