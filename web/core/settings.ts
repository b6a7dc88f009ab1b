// Settings the performer expects to find again next time, persisted as one versioned JSON value.
// Whatever is stored is read defensively: a missing, corrupt or out-of-range value falls back to
// its default, field by field, so an old or hand-edited entry never breaks the page.
import { defaultPredictionSettings, sanitisePredictions, type PredictionSettings } from './prediction-settings';
import { clampTempo, TEMPO_DEFAULT } from './tempo';

export interface DisplaySettings {
  /** the desired pose drawn over the character (the paper's Figure 2) */
  wireframe: boolean;
  /** the input square's outline */
  inputSquare: boolean;
  /** fps, frame time, simulated time, tempo */
  hud: boolean;
  /** the state hash in the HUD */
  hash: boolean;
}

export interface Settings {
  character: string;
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
}

/** The two methods of the Web Storage API that persistence needs (localStorage, or a fake). */
export interface KeyValueStore {
  getItem(key: string): string | null;
  setItem(key: string, value: string): void;
}

export const SETTINGS_KEY = 'glimpse.settings.v1';
export const GAIN_SCALE_MIN = 0.1;
export const GAIN_SCALE_MAX = 4;

export function defaultSettings(): Settings {
  return {
    character: 'luxo',
    mappings: {},
    tempo: TEMPO_DEFAULT,
    adaptiveTempo: true,
    gainScale: 1,
    display: { wireframe: true, inputSquare: true, hud: true, hash: false },
    predictions: defaultPredictionSettings(),
  };
}

export function clampGainScale(s: number): number {
  if (!Number.isFinite(s)) return 1;
  return Math.min(GAIN_SCALE_MAX, Math.max(GAIN_SCALE_MIN, s));
}

const isRecord = (x: unknown): x is Record<string, unknown> => typeof x === 'object' && x !== null && !Array.isArray(x);

/** Keeps the valid fields of `raw` over the defaults. */
export function sanitiseSettings(raw: unknown): Settings {
  const out = defaultSettings();
  if (!isRecord(raw)) return out;
  if (typeof raw.character === 'string' && raw.character) out.character = raw.character;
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
