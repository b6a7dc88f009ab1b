// What the performer chooses about the predictions (paper §3.1–3.3): on/off, the sample pattern,
// its spacing, the look-ahead, and two display options. Pure; persisted inside Settings.
import { clampLookahead, DEFAULT_FIXED_SIZE, DEFAULT_PATTERN, DEFAULT_SPACING_PX, isPatternName, LOOKAHEAD_DEFAULT_S, PATTERNS, stepLookahead, type PatternName } from '../sampling';

export interface PredictionSettings {
  /** predictions computed and drawn at all */
  on: boolean;
  pattern: PatternName;
  /** px between neighbouring samples of a relative pattern */
  spacing: number;
  /** simulated s each rollout looks ahead */
  lookahead: number;
  /** points per side of the 'fixed' baseline grid (5 → 25 samples, the paper's objection: many samples) */
  fixedSize: number;
  /**
   * the verdict horizon, simulated s (0: none): each rollout goes on past the look-ahead to here,
   * and a miniature whose future falls by then is marked "about to fall"; never less than the look-ahead
   */
  warnWithin: number;
  /** failed predictions drawn faint instead of culled */
  showFailed: boolean;
  /** an arrow on each miniature: where its centre of mass is heading at the look-ahead */
  motionCue: boolean;
  /** each rollout's strobe drawn behind its miniature, older poses fainter */
  trails: boolean;
  /**
   * a second, dimmer set: what switching mode now (Tab's mirror, else the next mapping) would give
   * (paper §5.2's open problem of feedback on mode changes)
   */
  modePreviews: boolean;
}

/** Below 30 px a miniature (≲ 0.8 × spacing tall) is too small to read; above 200 px the pattern leaves the square. */
export const SPACING_MIN_PX = 30;
export const SPACING_MAX_PX = 200;
/** px per `-` / `=` press */
export const SPACING_STEP_PX = 5;
/**
 * The verdict horizon's choices, s (0: no verdict past the look-ahead). The default 1 s: from
 * standing, holding an input topples Luxo mostly 0.35–0.9 s later and the biped 0.7–3 s later
 * (most by 1.5 s), so at the default look-ahead of 0.35 s almost none of those falls shows yet;
 * over an 11 × 11 grid 1 s catches 60 of Luxo's 63 falls and 65 of the biped's 114, at under
 * three times the rollout work.
 */
export const WARN_WITHIN_CHOICES = [0, 0.75, 1, 1.5, 2] as const;
export const WARN_WITHIN_DEFAULT_S = 1;

/** The verdict horizon a generation asks for: the look-ahead when none is chosen or it is shorter. */
export function verdictSeconds(p: Pick<PredictionSettings, 'lookahead' | 'warnWithin'>): number {
  return Math.max(p.lookahead, p.warnWithin);
}

/** the fixed grid: 3 × 3 … 9 × 9 points */
export const FIXED_SIZE_MIN = 3;
export const FIXED_SIZE_MAX = 9;

export function defaultPredictionSettings(): PredictionSettings {
  return { on: true, pattern: DEFAULT_PATTERN, spacing: DEFAULT_SPACING_PX, lookahead: LOOKAHEAD_DEFAULT_S, fixedSize: DEFAULT_FIXED_SIZE, warnWithin: WARN_WITHIN_DEFAULT_S, showFailed: false, motionCue: true, trails: false, modePreviews: true };
}

export function clampFixedSize(n: number): number {
  if (!Number.isFinite(n)) return DEFAULT_FIXED_SIZE;
  return Math.min(FIXED_SIZE_MAX, Math.max(FIXED_SIZE_MIN, Math.round(n)));
}

export function clampSpacing(px: number): number {
  if (!Number.isFinite(px)) return DEFAULT_SPACING_PX;
  return Math.min(SPACING_MAX_PX, Math.max(SPACING_MIN_PX, Math.round(px)));
}

/** One `-` (−1) or `=` (+1) press. */
export function stepSpacing(px: number, step: number): number {
  return clampSpacing(clampSpacing(px) + Math.sign(step) * SPACING_STEP_PX);
}

/** The pattern after (step = +1) or before (−1) `pattern` in PATTERNS, wrapping around. */
export function cyclePattern(pattern: PatternName, step: number): PatternName {
  const i = PATTERNS.indexOf(pattern);
  const n = PATTERNS.length;
  return PATTERNS[(((i < 0 ? 0 : i) + Math.sign(step)) % n + n) % n]!;
}

export { stepLookahead };

/** One field, normalised: out-of-range numbers clamp, anything of the wrong kind keeps `current`. */
export function normalisePrediction<K extends keyof PredictionSettings>(key: K, value: unknown, current: PredictionSettings[K]): PredictionSettings[K] {
  switch (key) {
    case 'pattern':
      return (typeof value === 'string' && isPatternName(value) ? value : current) as PredictionSettings[K];
    case 'spacing':
      return (typeof value === 'number' ? clampSpacing(value) : current) as PredictionSettings[K];
    case 'lookahead':
      return (typeof value === 'number' ? clampLookahead(value) : current) as PredictionSettings[K];
    case 'fixedSize':
      return (typeof value === 'number' ? clampFixedSize(value) : current) as PredictionSettings[K];
    case 'warnWithin':
      return (typeof value === 'number' && (WARN_WITHIN_CHOICES as readonly number[]).includes(value) ? value : current) as PredictionSettings[K];
    default:
      return (typeof value === 'boolean' ? value : current) as PredictionSettings[K];
  }
}

/** Keeps the valid fields of a stored value over the defaults. */
export function sanitisePredictions(raw: unknown): PredictionSettings {
  const out = defaultPredictionSettings();
  if (typeof raw !== 'object' || raw === null || Array.isArray(raw)) return out;
  const r = raw as Record<string, unknown>;
  const keep = <K extends keyof PredictionSettings>(key: K) => {
    if (key in r) out[key] = normalisePrediction(key, r[key], out[key]);
  };
  for (const key of Object.keys(out) as (keyof PredictionSettings)[]) keep(key);
  return out;
}
