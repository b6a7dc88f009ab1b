// Tempo = simulated seconds per real second. The paper runs its main simulation at about one
// third real time so a performer can react to a small, quick character.

export const TEMPO_MIN = 1 / 8;
export const TEMPO_MAX = 1;
export const TEMPO_DEFAULT = 1 / 3;

/** The values `[` and `]` step through; the slider may hold anything in between. */
export const TEMPO_STOPS: readonly number[] = [1 / 8, 1 / 6, 1 / 4, 1 / 3, 1 / 2, 2 / 3, 1];

// stops compare with a tolerance so 0.3333 from a slider counts as 1/3
const SAME = 1e-3;

export function clampTempo(t: number): number {
  if (!Number.isFinite(t)) return TEMPO_DEFAULT;
  return Math.min(TEMPO_MAX, Math.max(TEMPO_MIN, t));
}

/** The next stop above `t` (or the top). */
export function tempoUp(t: number): number {
  return TEMPO_STOPS.find((s) => s > t + SAME) ?? TEMPO_MAX;
}

/** The next stop below `t` (or the bottom). */
export function tempoDown(t: number): number {
  for (let i = TEMPO_STOPS.length - 1; i >= 0; i--) if (TEMPO_STOPS[i] < t - SAME) return TEMPO_STOPS[i];
  return TEMPO_MIN;
}

/** "1/3×" for a stop, "0.41×" otherwise. */
export function formatTempo(t: number): string {
  if (Math.abs(t - 1) < SAME) return '1×';
  for (const d of [2, 3, 4, 6, 8, 12, 16, 24, 32]) {
    for (let n = 1; n < d; n++) if (Math.abs(t - n / d) < SAME) return `${n}/${d}×`;
  }
  return `${t.toFixed(2)}×`;
}
