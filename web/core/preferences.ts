// The performer's preferences: what they expect to find again next time (character, mappings,
// tempo, gains, display and prediction options), normalised, announced when they change, and
// persisted as one versioned JSON value. Whatever is stored is read defensively: a missing,
// corrupt or out-of-range value falls back to its default, field by field, so an old or
// hand-edited entry never breaks the page. The session changes the choices that touch the
// simulation (character, world, mapping, tempo, gain) through `remember…`; the rest are set here.
import {
  cyclePattern,
  defaultPredictionSettings,
  normalisePrediction,
  sanitisePredictions,
  stepLookahead,
  stepSpacing,
  type PredictionSettings,
} from './predictions/prediction-settings';
import { physicsLimits } from '../physics';
import { clampTempo, TEMPO_DEFAULT, tempoDown, tempoUp } from './tempo';

export interface DisplaySettings {
  /** the desired pose drawn over the character (the paper's Figure 2) */
  wireframe: boolean;
  /** the input square's outline */
  inputSquare: boolean;
  /** the performer's HUD: character, mapping, tempo, look-ahead, recording */
  hud: boolean;
  /** the HUD's budget figures too: fps, frame time, the predictions' cost and freshness */
  details: boolean;
  /** the state hash in the HUD */
  hash: boolean;
  /** the mapping's key poses drawn faintly at their grid points on the square */
  keyPoses: boolean;
  /** what the miniatures' colours mean, under the HUD */
  legend: boolean;
}

export interface Settings {
  character: string;
  /**
   * the world chosen in More → World (physics-wasm/worlds); a challenge's world is the challenge's
   * and not kept here. Only its form is checked here: the session falls back to flat for a world
   * this version does not have
   */
  world: string;
  /** the mapping last chosen for each character */
  mappings: Record<string, string>;
  /** simulated seconds per real second */
  tempo: number;
  /**
   * run slower while the predictions fall behind (paper §3.4), never faster than `tempo`; off
   * keeps `tempo` and lets the predictions refresh less often instead
   */
  adaptiveTempo: boolean;
  /** multiplies every PD gain */
  gainScale: number;
  display: DisplaySettings;
  /** pattern, spacing, look-ahead and how predictions are drawn */
  predictions: PredictionSettings;
  /** the characters whose first-minute guide the performer has finished or dismissed */
  coached: string[];
}

/** The two methods of the Web Storage API that persistence needs (localStorage, or a fake). */
export interface KeyValueStore {
  getItem(key: string): string | null;
  setItem(key: string, value: string): void;
}

export const SETTINGS_KEY = 'glimpse.settings.v1';

export function defaultSettings(): Settings {
  return {
    character: 'luxo',
    world: 'flat',
    mappings: {},
    tempo: TEMPO_DEFAULT,
    adaptiveTempo: true,
    gainScale: 1,
    display: { wireframe: true, inputSquare: true, hud: true, details: false, hash: false, keyPoses: false, legend: true },
    coached: [],
    predictions: defaultPredictionSettings(),
  };
}

export function clampGainScale(s: number): number {
  if (!Number.isFinite(s)) return 1;
  const { gainScaleMin, gainScaleMax } = physicsLimits();
  return Math.min(gainScaleMax, Math.max(gainScaleMin, s));
}

/** A world's id as worlds/README.md allows it: 1 to 40 of a-z, 0-9 and -. */
const WORLD_ID = /^[a-z0-9-]{1,40}$/;

const isRecord = (x: unknown): x is Record<string, unknown> => typeof x === 'object' && x !== null && !Array.isArray(x);

/** Keeps the valid fields of `raw` over the defaults. */
export function sanitiseSettings(raw: unknown): Settings {
  const out = defaultSettings();
  if (!isRecord(raw)) return out;
  if (typeof raw.character === 'string' && raw.character) out.character = raw.character;
  if (typeof raw.world === 'string' && WORLD_ID.test(raw.world)) out.world = raw.world;
  if (isRecord(raw.mappings)) {
    for (const [k, v] of Object.entries(raw.mappings)) if (typeof v === 'string') out.mappings[k] = v;
  }
  if (typeof raw.tempo === 'number') out.tempo = clampTempo(raw.tempo);
  if (typeof raw.adaptiveTempo === 'boolean') out.adaptiveTempo = raw.adaptiveTempo;
  if (typeof raw.gainScale === 'number') out.gainScale = clampGainScale(raw.gainScale);
  if (isRecord(raw.display)) {
    for (const key of Object.keys(out.display) as (keyof DisplaySettings)[]) {
      const v = raw.display[key];
      if (typeof v === 'boolean') out.display[key] = v;
    }
  }
  if ('predictions' in raw) out.predictions = sanitisePredictions(raw.predictions);
  if (Array.isArray(raw.coached)) out.coached = [...new Set(raw.coached.filter((c): c is string => typeof c === 'string' && c.length > 0 && c.length <= 64))].slice(0, 64);
  return out;
}

/** Reads the stored settings; storage that throws (disabled, sandboxed) counts as empty. */
export function loadSettings(store: KeyValueStore | null, key = SETTINGS_KEY): Settings {
  let text: string | null = null;
  try {
    text = store?.getItem(key) ?? null;
  } catch {
    return defaultSettings();
  }
  if (text === null) return defaultSettings();
  try {
    return sanitiseSettings(JSON.parse(text));
  } catch {
    return defaultSettings();
  }
}

/** Writes the settings; returns false when the storage refused (quota, private mode). */
export function saveSettings(store: KeyValueStore | null, settings: Settings, key = SETTINGS_KEY): boolean {
  if (!store) return false;
  try {
    store.setItem(key, JSON.stringify(settings));
    return true;
  } catch {
    return false;
  }
}

export class Preferences {
  /** the settings now (read them here; change them through the methods, so listeners hear it) */
  readonly settings: Settings;
  private readonly listeners = new Set<() => void>();

  constructor(settings: Settings = defaultSettings()) {
    this.settings = sanitiseSettings(structuredClone(settings));
  }

  /**
   * Stored choices this version does not have (an old or hand-edited entry: a character or world
   * since removed) give way to the defaults, and the numbers to their ranges.
   */
  fitTo(characters: readonly string[], worlds: readonly string[]): void {
    const s = this.settings;
    if (!characters.includes(s.character)) this.rememberCharacter(characters.includes('luxo') ? 'luxo' : characters[0]!);
    if (!worlds.includes(s.world)) this.rememberWorld('flat');
    this.setTempo(s.tempo);
    this.rememberGainScale(clampGainScale(s.gainScale));
  }

  /** Called after every change (to persist it, or to bring a panel up to date). */
  onChange(listener: () => void): () => void {
    this.listeners.add(listener);
    return () => this.listeners.delete(listener);
  }

  // ---- the simulation's choices: the session applies them, then keeps them here

  rememberCharacter(name: string): void {
    if (this.settings.character === name) return;
    this.settings.character = name;
    this.changed();
  }

  rememberWorld(id: string): void {
    if (this.settings.world === id || !WORLD_ID.test(id)) return;
    this.settings.world = id;
    this.changed();
  }

  rememberMapping(character: string, name: string): void {
    if (this.settings.mappings[character] === name) return;
    this.settings.mappings[character] = name;
    this.changed();
  }

  /** The tempo the performer chose (clamped to 1/8 … 1); the simulation may run slower (adaptive tempo). */
  setTempo(t: number): void {
    const tempo = clampTempo(t);
    if (this.settings.tempo === tempo) return;
    this.settings.tempo = tempo;
    this.changed();
  }

  /** `[` and `]`: the next stop down or up. */
  tempoDown(): void {
    this.setTempo(tempoDown(this.settings.tempo));
  }

  tempoUp(): void {
    this.setTempo(tempoUp(this.settings.tempo));
  }

  rememberGainScale(scale: number): void {
    if (this.settings.gainScale === scale) return;
    this.settings.gainScale = scale;
    this.changed();
  }

  // ---- the performer's own options

  setDisplay<K extends keyof DisplaySettings>(key: K, value: DisplaySettings[K]): void {
    if (this.settings.display[key] === value) return;
    this.settings.display[key] = value;
    this.changed();
  }

  /** One prediction option, normalised (spacing and look-ahead clamp, unknown patterns are ignored). */
  setPrediction<K extends keyof PredictionSettings>(key: K, value: PredictionSettings[K]): void {
    const p = this.settings.predictions;
    const next = normalisePrediction(key, value, p[key]);
    if (next === p[key]) return;
    p[key] = next;
    this.changed();
  }

  /** `P` (+1) and `Shift+P` (−1). */
  cyclePattern(step: number): void {
    this.setPrediction('pattern', cyclePattern(this.settings.predictions.pattern, step));
  }

  /** `=` (+1) and `-` (−1). */
  stepSpacing(step: number): void {
    this.setPrediction('spacing', stepSpacing(this.settings.predictions.spacing, step));
  }

  /** The mouse wheel: positive notches look further ahead. */
  stepLookahead(notches: number): void {
    this.setPrediction('lookahead', stepLookahead(this.settings.predictions.lookahead, notches));
  }

  /** Adaptive tempo on or off (the option; the tempo it runs at is the session's). */
  setAdaptiveTempo(on: boolean): void {
    if (on === this.settings.adaptiveTempo) return;
    this.settings.adaptiveTempo = on;
    this.changed();
  }

  /** The first-minute guide for `character` is done (finished or dismissed): it does not come back. */
  coachedOn(character: string): void {
    if (this.settings.coached.includes(character)) return;
    this.settings.coached.push(character);
    this.changed();
  }

  /** Every character's guide shows again, from its first step. */
  coachAgain(): void {
    if (this.settings.coached.length === 0) return;
    this.settings.coached = [];
    this.changed();
  }

  private changed(): void {
    for (const l of this.listeners) l();
  }
}
