// A study's results: one row per attempt, as CSV and JSON for download, read back from CSV (one
// participant's file or several dropped together) and summarised per challenge and condition for
// the plot. No DOM.

export interface ResultRow {
  study: string;
  participant: number;
  /** position in the participant's sequence, block and condition */
  trial: number;
  block: number;
  condition: string;
  challenge: string;
  attempt: number;
  success: boolean;
  /** simulated s to success, or to the end of the attempt */
  seconds: number;
  /** R presses within the attempt (each starts it again) */
  resets: number;
  /** the verdict the judge gave: done, fell, timeUp */
  verdict: string;
  /** a link that replays the attempt (its last take), judged again where it is opened */
  link: string;
}

export const COLUMNS: readonly (keyof ResultRow)[] = ['study', 'participant', 'trial', 'block', 'condition', 'challenge', 'attempt', 'success', 'seconds', 'resets', 'verdict', 'link'];

const quote = (v: string) => (/[",\n\r]/.test(v) ? `"${v.replace(/"/g, '""')}"` : v);

export function toCsv(rows: readonly ResultRow[]): string {
  // numbers as JavaScript writes them: the shortest text that reads back to the same double
  const line = (r: ResultRow) => COLUMNS.map((c) => quote(String(r[c]))).join(',');
  return [COLUMNS.join(','), ...rows.map(line)].join('\n') + '\n';
}

export function toJson(rows: readonly ResultRow[]): string {
  return `${JSON.stringify(rows, null, 2)}\n`;
}

export class ResultsError extends Error {}

/** Splits CSV text into records (RFC 4180 quoting). */
function records(text: string): string[][] {
  const out: string[][] = [];
  let row: string[] = [], cell = '', quoted = false;
  for (let i = 0; i < text.length; i++) {
    const ch = text[i]!;
    if (quoted) {
      if (ch === '"' && text[i + 1] === '"') (cell += '"'), i++;
      else if (ch === '"') quoted = false;
      else cell += ch;
    } else if (ch === '"') quoted = true;
    else if (ch === ',') row.push(cell), (cell = '');
    else if (ch === '\n' || ch === '\r') {
      if (ch === '\r' && text[i + 1] === '\n') i++;
      row.push(cell);
      if (row.some((c) => c !== '')) out.push(row);
      (row = []), (cell = '');
    } else cell += ch;
  }
  row.push(cell);
  if (row.some((c) => c !== '')) out.push(row);
  return out;
}

/** The rows of a results CSV, checked; throws ResultsError naming the file's first problem. */
export function fromCsv(text: string, name = 'the file'): ResultRow[] {
  const [head, ...body] = records(text);
  if (!head || head.join(',') !== COLUMNS.join(',')) throw new ResultsError(`${name} is not a Glimpse study results file: its first line should be ${COLUMNS.join(',')}.`);
  return body.map((cells, i) => {
    const at = `${name}, row ${i + 2}`;
    if (cells.length !== COLUMNS.length) throw new ResultsError(`${at} has ${cells.length} fields, not ${COLUMNS.length}.`);
    const get = (c: keyof ResultRow) => cells[COLUMNS.indexOf(c)]!;
    const num = (c: keyof ResultRow, int: boolean) => {
      const x = Number(get(c));
      if (get(c) === '' || !Number.isFinite(x) || x < 0 || (int && !Number.isInteger(x))) throw new ResultsError(`${at}: ${c} is ${JSON.stringify(get(c))}, not a number.`);
      return x;
    };
    const success = get('success');
    if (success !== 'true' && success !== 'false') throw new ResultsError(`${at}: success is ${JSON.stringify(success)}, not true or false.`);
    return {
      study: get('study'), participant: num('participant', true), trial: num('trial', true), block: num('block', true), condition: get('condition'),
      challenge: get('challenge'), attempt: num('attempt', true), success: success === 'true', seconds: num('seconds', false), resets: num('resets', true),
      verdict: get('verdict'), link: get('link'),
    };
  });
}

/** Several participants' rows as one: a participant who appears in two files is refused (a file dropped twice). */
export function pool(files: readonly { name: string; rows: readonly ResultRow[] }[]): ResultRow[] {
  const from = new Map<number, string>();
  const out: ResultRow[] = [];
  for (const f of files) {
    for (const p of new Set(f.rows.map((r) => r.participant))) {
      const seen = from.get(p);
      if (seen !== undefined && seen !== f.name) throw new ResultsError(`Participant ${p} is in both ${seen} and ${f.name}: was one file dropped twice?`);
      from.set(p, f.name);
    }
    out.push(...f.rows);
  }
  return out;
}

/** Per challenge and condition: the success rate and the times, overall and per participant. */
export interface Cell {
  challenge: string;
  condition: string;
  attempts: number;
  successRate: number;
  /** mean seconds of the successful attempts, null when none succeeded */
  meanSeconds: number | null;
  participants: { participant: number; successRate: number; meanSeconds: number | null }[];
}

export function summarise(rows: readonly ResultRow[]): { challenges: string[]; conditions: string[]; cells: Cell[] } {
  const challenges = [...new Set(rows.map((r) => r.challenge))];
  const conditions = [...new Set(rows.map((r) => r.condition))];
  const stats = (rs: readonly ResultRow[]) => {
    const ok = rs.filter((r) => r.success);
    return { successRate: rs.length ? ok.length / rs.length : 0, meanSeconds: ok.length ? ok.reduce((s, r) => s + r.seconds, 0) / ok.length : null };
  };
  const cells: Cell[] = [];
  for (const challenge of challenges) {
    for (const condition of conditions) {
      const rs = rows.filter((r) => r.challenge === challenge && r.condition === condition);
      const people = [...new Set(rs.map((r) => r.participant))].sort((a, b) => a - b);
      cells.push({ challenge, condition, attempts: rs.length, ...stats(rs), participants: people.map((p) => ({ participant: p, ...stats(rs.filter((r) => r.participant === p)) })) });
    }
  }
  return { challenges, conditions, cells };
}
