// Study mode's logic: the counterbalanced order (a balanced Latin square), the design as a link
// and its refusals, the results as CSV and back, pooling files, the summary the plot draws, and a
// participant's run through its screens against a stand-in page.
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { checkDesign, conditionOrder, designFragment, designFromFragment, DesignError, exampleDesign, trialsFor, type StudyDesign } from '../web/core/study/design';
import { fromCsv, pool, ResultsError, summarise, toCsv, type ResultRow } from '../web/core/study/results';
import { StudyRun, type StudyHost } from '../web/core/study/run';
import type { ChallengeState } from '../web/core/challenges/live-challenge';

const KNOWN = ['luxo-high-hop', 'luxo-hop-forward', 'cat-bound'];

describe('counterbalancing', () => {
  it('two conditions: participant 1 meets them in order, participant 2 the other way round', () => {
    expect(conditionOrder(2, 1)).toEqual([0, 1]);
    expect(conditionOrder(2, 2)).toEqual([1, 0]);
    expect(conditionOrder(2, 3)).toEqual([0, 1]);
  });

  for (const k of [3, 4, 5, 6]) {
    it(`${k} conditions: over a full square every condition is in every position equally often, and (even k) each follows each other once`, () => {
      const rows = k % 2 === 0 ? k : 2 * k;
      const orders = Array.from({ length: rows }, (_, p) => conditionOrder(k, p + 1));
      for (const o of orders) expect([...o].sort()).toEqual([...Array(k).keys()]);
      for (let pos = 0; pos < k; pos++) {
        const counts = new Array(k).fill(0);
        for (const o of orders) counts[o[pos]!]++;
        expect(new Set(counts).size, `position ${pos}`).toBe(1);
      }
      const pairs = new Map<string, number>();
      for (const o of orders) for (let i = 0; i + 1 < k; i++) pairs.set(`${o[i]}>${o[i + 1]}`, (pairs.get(`${o[i]}>${o[i + 1]}`) ?? 0) + 1);
      expect(pairs.size).toBe(k * (k - 1));
      expect(new Set(pairs.values()).size).toBe(1);
    });
  }

  it('a participant\'s trials: one block per condition in its order, every challenge\'s attempts in each', () => {
    const d = exampleDesign();
    const t2 = trialsFor(d, 2);
    expect(t2).toHaveLength(d.conditions.length * d.challenges.length * d.attempts);
    expect(t2.map((t) => `${t.block}:${t.condition.id}:${t.challenge}:${t.attempt}`)).toEqual([
      '1:on:luxo-high-hop:1', '1:on:luxo-high-hop:2', '1:on:luxo-hop-forward:1', '1:on:luxo-hop-forward:2',
      '2:off:luxo-high-hop:1', '2:off:luxo-high-hop:2', '2:off:luxo-hop-forward:1', '2:off:luxo-hop-forward:2',
    ]);
    expect(t2.map((t) => t.index)).toEqual([1, 2, 3, 4, 5, 6, 7, 8]);
  });
});

describe('the design as a link', () => {
  it('the README\'s example link is the example design', () => {
    const readme = readFileSync(new URL('../README.md', import.meta.url), 'utf8');
    const m = /#study=[A-Za-z0-9_-]+/.exec(readme);
    expect(m, 'the README shows a study link').not.toBeNull();
    expect(designFromFragment(m![0], KNOWN)).toEqual(exampleDesign());
  });

  it('round-trips, and a damaged or unusable one says what is wrong', () => {
    const d = exampleDesign();
    expect(designFromFragment(designFragment(d), KNOWN)).toEqual(d);
    expect(() => designFromFragment('#study=@@', KNOWN)).toThrow(/not a study link/);
    expect(() => designFromFragment('#study=AAAA', KNOWN)).toThrow(/damaged/);
    const bad = (over: Partial<StudyDesign> | Record<string, unknown>) => () => checkDesign({ ...d, ...over }, KNOWN);
    expect(bad({ challenges: ['moonwalk'] })).toThrow(/"moonwalk" is not a challenge; there are luxo-high-hop/);
    expect(bad({ challenges: ['cat-bound', 'cat-bound'] })).toThrow(/listed twice/);
    expect(bad({ attempts: 0 })).toThrow(/attempts must be a whole number from 1 to 10/);
    expect(bad({ conditions: [{ id: 'on', label: 'x', predictions: true }, { id: 'on', label: 'y', predictions: false }] })).toThrow(/same id/);
    expect(bad({ conditions: [{ id: 'on', label: 'x', predictions: true, tempo: 0.3 }] })).toThrow(/tempo must be one of/);
    expect(bad({ version: 2 })).toThrow(DesignError);
  });
});

const row = (over: Partial<ResultRow> = {}): ResultRow => ({
  study: 'S, "quoted"', participant: 1, trial: 1, block: 1, condition: 'on', challenge: 'cat-bound', attempt: 1, success: true, seconds: 4.25, resets: 0, verdict: 'done', link: 'http://x/#r=abc', ...over,
});

describe('results', () => {
  it('CSV round-trips, quoting included; a file that is not one is refused by name and row', () => {
    const rows = [row(), row({ trial: 2, success: false, seconds: 20, verdict: 'fell', resets: 2 })];
    expect(fromCsv(toCsv(rows))).toEqual(rows);
    expect(() => fromCsv('a,b\n1,2\n', 'x.csv')).toThrow(/x\.csv is not a Glimpse study results file/);
    const broken = toCsv(rows).replace(',4.25,', ',four,');
    expect(() => fromCsv(broken, 'p1.csv')).toThrow(/p1\.csv, row 2: seconds is "four", not a number/);
  });

  it('pools participants and refuses one file dropped twice; the summary is per challenge and condition', () => {
    const p1 = [row(), row({ condition: 'off', success: false, seconds: 20, verdict: 'timeUp' })];
    const p2 = [row({ participant: 2, seconds: 2.75 }), row({ participant: 2, condition: 'off', seconds: 6 })];
    const all = pool([{ name: 'a.csv', rows: p1 }, { name: 'b.csv', rows: p2 }]);
    expect(all).toHaveLength(4);
    expect(() => pool([{ name: 'a.csv', rows: p1 }, { name: 'a copy.csv', rows: p1 }])).toThrow(/Participant 1 is in both a\.csv and a copy\.csv/);
    const s = summarise(all);
    expect(s.conditions).toEqual(['on', 'off']);
    const on = s.cells.find((c) => c.condition === 'on')!;
    expect(on).toMatchObject({ attempts: 2, successRate: 1, meanSeconds: 3.5 });
    const off = s.cells.find((c) => c.condition === 'off')!;
    expect(off).toMatchObject({ attempts: 2, successRate: 0.5, meanSeconds: 6 });
    expect(off.participants).toEqual([{ participant: 1, successRate: 0, meanSeconds: null }, { participant: 2, successRate: 1, meanSeconds: 6 }]);
    expect(ResultsError).toBeDefined();
  });
});

/** A page that performs each attempt by script: done after `done` seconds, or never. */
function fakePage(outcome: (challenge: string, attempt: number) => { done: number | null; resets?: number }) {
  let ch: ChallengeState | null = null;
  let t = 0;
  const applied: string[] = [];
  let locked = false;
  let count = 0;
  const host: StudyHost = {
    apply: (c) => applied.push(c.id),
    start: (id) => {
      count++;
      t = 0;
      ch = { id, title: id, goal: '', world: 'flat', attempt: 1, elapsed: 0, limit: 30, verdict: 'running', progress: { done: 0, of: 0, unit: '' }, stage: 0, stages: 1, best: null, finishX: null };
    },
    challenge: () => ch,
    takeSeconds: () => t,
    link: async () => `link-${count}`,
    lock: (on) => (locked = on),
  };
  /** simulated seconds pass; R after `resetAt` */
  const pass = (s: number, o: ReturnType<typeof outcome>) => {
    t += s;
    if (ch && o.done !== null && t >= o.done) ch = { ...ch, verdict: 'done', elapsed: o.done };
  };
  return { host, applied, pass, locked: () => locked, reset: () => ch && ((ch = { ...ch, attempt: ch.attempt + 1 }), (t = 0)) };
}

describe('a participant\'s run', () => {
  it('goes through its screens, applies each block\'s condition, and records every attempt, the time limit and the resets', async () => {
    const d: StudyDesign = { ...exampleDesign(), attempts: 1, limit: 5 };
    const page = fakePage((c) => ({ done: c === 'luxo-high-hop' ? 2 : null }));
    const run = new StudyRun(d, 2, page.host);
    expect(run.screen.kind).toBe('intro');
    run.next();
    expect(page.locked()).toBe(true);
    expect(run.screen.kind).toBe('practice');
    run.next();
    const settle = () => new Promise((r) => setTimeout(r, 0));
    const perform = async () => {
      const s = run.screen;
      if (s.kind !== 'trial') throw new Error(`expected a trial, got ${s.kind}`);
      const o = { done: s.trial.challenge === 'luxo-high-hop' ? 2 : null };
      for (let k = 0; k < 40 && run.screen.kind === 'trial'; k++) {
        if (k === 10 && o.done === null) page.reset();
        page.pass(0.25, o);
        run.tick();
        await settle();
      }
    };
    await perform();
    expect(run.screen).toMatchObject({ kind: 'result', practice: true });
    run.next();
    expect(run.screen).toMatchObject({ kind: 'block', block: 1, condition: { id: 'on' } });
    const kinds: string[] = [];
    while (run.screen.kind !== 'end') {
      kinds.push(run.screen.kind);
      if (run.screen.kind === 'trial') await perform();
      else run.next();
    }
    expect(kinds).toEqual(['block', 'trial', 'result', 'trial', 'result', 'break', 'block', 'trial', 'result', 'trial', 'result']);
    expect(page.locked()).toBe(false);
    expect(run.rows.map((r) => [r.condition, r.challenge, r.success, r.resets, r.verdict])).toEqual([
      ['on', 'luxo-high-hop', true, 0, 'done'],
      ['on', 'luxo-hop-forward', false, 1, 'timeUp'],
      ['off', 'luxo-high-hop', true, 0, 'done'],
      ['off', 'luxo-hop-forward', false, 1, 'timeUp'],
    ]);
    // the time limit counts the attempt R replaced: 2.5 s before it, 2.5 s after
    expect(run.rows[1]!.seconds).toBe(5);
    expect(run.rows[0]!.seconds).toBe(2);
    expect(run.rows.every((r) => r.participant === 2 && r.link.startsWith('link-'))).toBe(true);
    expect(page.applied).toEqual(['practice', 'on', 'on', 'off', 'off']);
  });
});
