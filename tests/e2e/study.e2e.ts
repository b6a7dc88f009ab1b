// Study mode end to end in the real page: a two-condition design opened from its link, one
// participant through every screen with a scripted performer under the manual clock, the CSV
// downloaded and read back, the counterbalanced order for participants 1 and 2, every attempt's
// link judged again to the verdict it was recorded with; and the results page plotting several
// participants' files.
import { readFileSync, writeFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, test } from 'vitest';
import { fromFragment } from '../../web/core/recording/link';
import { designFragment, exampleDesign, type StudyDesign } from '../../web/core/study/design';
import { fromCsv, toCsv, type ResultRow } from '../../web/core/study/results';
import { advance, browserSuite, manualClock, panelButton, screenshotPath, until, type App, performInputs } from './browser';

const suite = browserSuite();
const DIR = fileURLToPath(new URL('../../public/challenges/', import.meta.url));
const DESIGN: StudyDesign = { ...exampleDesign(), title: 'Two conditions', attempts: 2, limit: 6, practice: false };

/** The shipped attempt's inputs by a scripted performer, from the attempt's start (the product's step, 1/180 s). */
async function perform(a: App, challenge: string): Promise<void> {
  await performInputs(a, await fromFragment(readFileSync(`${DIR}${challenge}.link`, 'utf8').trim()), 1 / 180);
}

async function begin(a: App, participant: number): Promise<void> {
  await a.page.fill('#study-participant', String(participant));
  await a.page.click('#study .study-button:has-text("Begin")');
}

describe('study mode', () => {
  test('a two-condition study end to end: screens, counterbalanced blocks, the CSV, and every attempt\'s link judged again', async () => {
    const a = await suite.open({ hash: designFragment(DESIGN) });
    await manualClock(a);
    await a.page.waitForSelector('#study-participant');
    expect(await a.page.textContent('#study')).toContain('Nothing leaves this browser');
    await a.page.screenshot({ path: screenshotPath('glimpse-study-intro.png') });
    await begin(a, 1);
    const order: string[] = [];
    for (let guard = 0; guard < 40; guard++) {
      const s = (await a.state()).study!;
      if (s.screen === 'end') break;
      if (s.screen === 'trial') {
        const st = await a.state();
        order.push(`${s.condition}:${st.challenge!.id}`);
        // the settings are out of reach while the participant performs
        expect(await a.page.isVisible('#panel-button')).toBe(false);
        await perform(a, st.challenge!.id);
        await advance(a, { seconds: 0.5 });
        if (order.length === 1) await a.page.screenshot({ path: screenshotPath('glimpse-study-trial.png') });
        // simulated time only moves by advance(): on until the judge or the time limit ends the attempt
        for (let k = 0; k < 30 && (await a.state()).study!.screen === 'trial'; k++) await advance(a, { seconds: 0.5 });
        await until(a, (x) => x.study!.screen !== 'trial', 'the attempt to end');
        continue;
      }
      if (s.screen === 'block' && order.length === 0) await a.page.screenshot({ path: screenshotPath('glimpse-study-block.png') });
      await a.page.click('#study .study-button');
    }
    // participant 1 meets the conditions in the design's order: off, then on; two challenges, two attempts each
    expect(order).toEqual(['off:luxo-high-hop', 'off:luxo-high-hop', 'off:luxo-hop-forward', 'off:luxo-hop-forward', 'on:luxo-high-hop', 'on:luxo-high-hop', 'on:luxo-hop-forward', 'on:luxo-hop-forward']);
    await a.page.screenshot({ path: screenshotPath('glimpse-study-results.png') });

    const [file] = await Promise.all([a.page.waitForEvent('download'), a.page.click('#study .study-button:has-text("Download CSV")')]);
    const rows = fromCsv(readFileSync((await file.path())!, 'utf8'), 'the download');
    expect(rows).toHaveLength(8);
    expect(rows.map((r) => [r.trial, r.block, r.condition, r.challenge, r.attempt])).toEqual([
      [1, 1, 'off', 'luxo-high-hop', 1], [2, 1, 'off', 'luxo-high-hop', 2], [3, 1, 'off', 'luxo-hop-forward', 1], [4, 1, 'off', 'luxo-hop-forward', 2],
      [5, 2, 'on', 'luxo-high-hop', 1], [6, 2, 'on', 'luxo-high-hop', 2], [7, 2, 'on', 'luxo-hop-forward', 1], [8, 2, 'on', 'luxo-hop-forward', 2],
    ]);
    expect(rows.every((r) => r.participant === 1 && r.study === 'Two conditions' && r.resets === 0)).toBe(true);
    // the shipped attempt at the high hop performs exactly: done, in both conditions
    expect(rows.filter((r) => r.challenge === 'luxo-high-hop').every((r) => r.success && r.verdict === 'done')).toBe(true);
    for (const r of rows) {
      const b = await suite.open({ hash: new URL(r.link).hash });
      const j = (await until(b, (x) => x.playerChallenge !== null, `the link of trial ${r.trial}`)).playerChallenge!;
      expect(j.id).toBe(r.challenge);
      expect(j.verified, `trial ${r.trial}: ${j.text}`).toBe(r.success);
      if (r.success) expect(j.seconds).toBeCloseTo(r.seconds, 9);
      await b.close();
    }

    // participant 2 meets them the other way round
    const c = await suite.open({ hash: designFragment(DESIGN) });
    await c.page.waitForSelector('#study-participant');
    await begin(c, 2);
    expect((await c.state()).study).toMatchObject({ screen: 'block', participant: 2, condition: 'on' });
  }, 240_000);

  test('the results page plots several participants\' files dropped together', async () => {
    const a = await suite.open();
    await panelButton(a, 'Study…');
    await a.page.click('#study .study-button:has-text("Results…")');
    const rows = (p: number, on: number[], off: number[]): ResultRow[] =>
      [...on.map((s, k) => ({ c: 'on', s, k })), ...off.map((s, k) => ({ c: 'off', s, k }))].map(({ c, s, k }, i) => ({
        study: 'Two conditions', participant: p, trial: i + 1, block: c === 'on' ? 1 : 2, condition: c, challenge: k % 2 ? 'luxo-hop-forward' : 'luxo-high-hop', attempt: 1,
        success: s > 0, seconds: s > 0 ? s : 6, resets: 0, verdict: s > 0 ? 'done' : 'timeUp', link: '',
      }));
    const files = [rows(1, [2.4, 5.1], [0, 0]), rows(2, [2.1, 4.2], [3.9, 0]), rows(3, [2.6, 0], [0, 0])].map((r, i) => {
      const path = screenshotPath(`study-p${i + 1}.csv`);
      writeFileSync(path, toCsv(r));
      return path;
    });
    await a.page.setInputFiles('#study-files', files);
    // drawn: the canvas holds the bars' colours
    await a.page.waitForFunction(() => {
      const c = document.querySelector<HTMLCanvasElement>('#study .study-plot');
      if (!c || c.width === 0) return false;
      const px = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
      let bright = 0;
      for (let i = 0; i < px.length; i += 4) if (px[i + 1]! > 200 && px[i]! < 180) bright++;
      return bright > 50;
    }, undefined, { timeout: 5000 });
    await a.page.screenshot({ path: screenshotPath('glimpse-study-pooled.png'), fullPage: true });
  });
});
