// A study design (the paper's missing user study, §6): which challenges, which conditions, how
// many attempts per condition and how long each may take; and the order one participant meets
// the conditions in, counterbalanced by a Latin square on the participant number. A design
// travels as a link (#study=…), so every participant runs the same one. No DOM.
import { fromBase64url, toBase64url } from '../recording/link';
import { LOOKAHEAD_MAX_S, LOOKAHEAD_MIN_S, PATTERNS, type PatternName } from '../sampling';
import { TEMPO_STOPS } from '../tempo';

/** One condition: what the participant performs with. Unset options keep the page's defaults. */
export interface Condition {
  /** a short name, unique in the design: a column of the results */
  id: string;
  /** said plainly to the participant before its block, e.g. "Predictions on" */
  label: string;
  predictions: boolean;
  pattern?: PatternName;
  lookahead?: number;
  /** automatic control's objective id for the character, or off */
  auto?: string | null;
  tempo?: number;
}

export interface StudyDesign {
  version: 1;
  title: string;
  /** challenge ids (Judge.challenges()) */
  challenges: string[];
  conditions: Condition[];
  /** attempts at each challenge in each condition */
  attempts: number;
  /** each attempt's time limit, simulated s; the challenge's own limit when shorter */
  limit: number;
  /** one attempt at the first challenge before the study, not recorded */
  practice: boolean;
}

export const STUDY_PARAM = 'study';

export function exampleDesign(): StudyDesign {
  return {
    version: 1,
    title: 'Predictions on and off',
    challenges: ['luxo-high-hop', 'luxo-hop-forward'],
    conditions: [
      { id: 'off', label: 'Predictions off: no small figures', predictions: false },
      { id: 'on', label: 'Predictions on: the small figures show the near future', predictions: true },
    ],
    attempts: 2,
    limit: 20,
    practice: true,
  };
}

export class DesignError extends Error {}

const ID = /^[a-z0-9][a-z0-9-]{0,23}$/;

/** The design, checked field by field: a clear error for the first thing wrong. */
export function checkDesign(raw: unknown, known: readonly string[]): StudyDesign {
  const bad = (why: string): never => {
    throw new DesignError(`This study design cannot be used: ${why}.`);
  };
  if (typeof raw !== 'object' || raw === null || Array.isArray(raw)) bad('it is not an object');
  const d = raw as Record<string, unknown>;
  if (d.version !== 1) bad(`its version is ${JSON.stringify(d.version)}, this page reads version 1`);
  if (typeof d.title !== 'string' || d.title.length > 80) bad('its title must be text of at most 80 characters');
  if (!Array.isArray(d.challenges) || d.challenges.length < 1 || d.challenges.length > 8) bad('it needs 1 to 8 challenges');
  for (const c of d.challenges as unknown[]) if (typeof c !== 'string' || !known.includes(c)) bad(`${JSON.stringify(c)} is not a challenge; there are ${known.join(', ')}`);
  if (new Set(d.challenges as string[]).size !== (d.challenges as string[]).length) bad('a challenge is listed twice');
  if (!Array.isArray(d.conditions) || d.conditions.length < 1 || d.conditions.length > 6) bad('it needs 1 to 6 conditions');
  const conditions = (d.conditions as unknown[]).map((c, i) => checkCondition(c, i, bad));
  if (new Set(conditions.map((c) => c.id)).size !== conditions.length) bad('two conditions have the same id');
  const int = (x: unknown, lo: number, hi: number, what: string) => (Number.isInteger(x) && (x as number) >= lo && (x as number) <= hi ? (x as number) : bad(`${what} must be a whole number from ${lo} to ${hi}`));
  const attempts = int(d.attempts, 1, 10, 'attempts');
  if (typeof d.limit !== 'number' || !(d.limit >= 2 && d.limit <= 120)) bad('the time limit must be 2 to 120 s');
  if (typeof d.practice !== 'boolean') bad('practice must be true or false');
  return { version: 1, title: d.title as string, challenges: [...(d.challenges as string[])], conditions, attempts, limit: d.limit as number, practice: d.practice as boolean };
}

function checkCondition(raw: unknown, i: number, bad: (why: string) => never): Condition {
  if (typeof raw !== 'object' || raw === null) bad(`condition ${i + 1} is not an object`);
  const c = raw as Record<string, unknown>;
  if (typeof c.id !== 'string' || !ID.test(c.id)) bad(`condition ${i + 1}'s id must be lowercase letters, digits and dashes`);
  if (typeof c.label !== 'string' || c.label.length < 1 || c.label.length > 120) bad(`condition ${c.id}'s label must be 1 to 120 characters`);
  if (typeof c.predictions !== 'boolean') bad(`condition ${c.id}: predictions must be true or false`);
  const out: Condition = { id: c.id as string, label: c.label as string, predictions: c.predictions as boolean };
  if (c.pattern !== undefined) out.pattern = (PATTERNS as readonly unknown[]).includes(c.pattern) ? (c.pattern as PatternName) : bad(`condition ${c.id}: the pattern must be one of ${PATTERNS.join(', ')}`);
  if (c.lookahead !== undefined) out.lookahead = typeof c.lookahead === 'number' && c.lookahead >= LOOKAHEAD_MIN_S && c.lookahead <= LOOKAHEAD_MAX_S ? c.lookahead : bad(`condition ${c.id}: the look-ahead must be ${LOOKAHEAD_MIN_S} to ${LOOKAHEAD_MAX_S} s`);
  if (c.auto !== undefined) out.auto = c.auto === null || (typeof c.auto === 'string' && ID.test(c.auto)) ? (c.auto as string | null) : bad(`condition ${c.id}: automatic control must be an objective id or null`);
  if (c.tempo !== undefined) out.tempo = (TEMPO_STOPS as readonly unknown[]).includes(c.tempo) ? (c.tempo as number) : bad(`condition ${c.id}: the tempo must be one of ${TEMPO_STOPS.join(', ')}`);
  return out;
}

/** The design as a link fragment: #study=<base64url of its JSON>. */
export function designFragment(d: StudyDesign): string {
  return `#${STUDY_PARAM}=${toBase64url(new TextEncoder().encode(JSON.stringify(d)))}`;
}

/** The design a fragment carries, checked; throws DesignError saying what is wrong. */
export function designFromFragment(fragment: string, known: readonly string[]): StudyDesign {
  const m = /^#?study=([A-Za-z0-9_-]*)$/.exec(fragment.trim());
  if (!m) throw new DesignError('This is not a study link (it should end in #study=…).');
  let json: unknown;
  try {
    json = JSON.parse(new TextDecoder('utf-8', { fatal: true }).decode(fromBase64url(m[1]!)));
  } catch {
    throw new DesignError('This study link is damaged: it does not decode to a design. Ask for the link again.');
  }
  return checkDesign(json, known);
}

/**
 * The order participant `p` (1, 2, …) meets the conditions in: row p of a balanced Latin square
 * (Williams): each condition comes in each position equally often over k participants, and for
 * an even k each follows each other once.
 */
export function conditionOrder(k: number, p: number): number[] {
  if (!(Number.isInteger(k) && k >= 1) || !(Number.isInteger(p) && p >= 1)) throw new RangeError(`conditionOrder: k and p must be whole numbers ≥ 1, got ${k}, ${p}`);
  // the first row 0, 1, k−1, 2, k−2, …; row r adds r to each (mod k); odd k also uses the rows reversed
  const first: number[] = [];
  for (let i = 0, lo = 1, hi = k - 1; i < k; i++) first.push(i === 0 ? 0 : i % 2 === 1 ? lo++ : hi--);
  const rows = k % 2 === 0 ? k : 2 * k;
  const r = (p - 1) % rows;
  const row = first.map((c) => (c + r) % k);
  return k % 2 === 1 && r >= k ? row.reverse() : row;
}

/** One recorded attempt of the study. */
export interface Trial {
  /** 1-based position in the participant's sequence */
  index: number;
  /** 1-based block (one block per condition) */
  block: number;
  condition: Condition;
  challenge: string;
  /** 1-based attempt at this challenge in this condition */
  attempt: number;
}

/** Participant `p`'s trials in order: the conditions' blocks in their Latin-square order; in each, every challenge's attempts. */
export function trialsFor(d: StudyDesign, p: number): Trial[] {
  const out: Trial[] = [];
  conditionOrder(d.conditions.length, p).forEach((ci, b) => {
    for (const challenge of d.challenges) {
      for (let attempt = 1; attempt <= d.attempts; attempt++) out.push({ index: out.length + 1, block: b + 1, condition: d.conditions[ci]!, challenge, attempt });
    }
  });
  return out;
}
