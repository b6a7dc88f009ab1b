// Challenges in the real page: chosen in the panel, performed under the manual clock by a scripted
// performer, judged live after every step; the best time kept across a reload; a completed attempt's
// link judged again by the page that opens it ("✓ verified"), a tampered one refused; a
// screenshot of every challenge.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, test } from 'vitest';
import { fromFragment, toFragment } from '../../web/core/recording/link';
import { advance, browserSuite, frames, manualClock, panelControl, pause, screenshotPath, settled, shows, tempoOne, until, type App, textIs, performInputs } from './browser';
import type { GlimpseState } from '../../web/ui/automation';

const suite = browserSuite();
const DIR = fileURLToPath(new URL('../../public/challenges/', import.meta.url));
const IDS = ['biped-box', 'biped-cossack', 'biped-five-squats', 'biped-one-foot', 'cat-bound', 'cat-trot', 'luxo-backflip', 'luxo-high-hop', 'luxo-hop-forward', 'luxo-ramp-gap', 'luxo-steps'];
/** the challenges on terrain, and their worlds (the others are on the flat ground) */
const WORLDS: Record<string, string> = { 'biped-box': 'box', 'luxo-ramp-gap': 'ramp-gap', 'luxo-steps': 'steps' };

async function choose(a: App, id: string | null): Promise<void> {
  await (await panelControl(a, 'Challenge')).selectOption(id ?? 'off');
  await until(a, (s) => (s.challenge?.id ?? null) === id, `the challenge ${id}`);
}

/** Under the manual clock (the player's once a link is open): plays it to its end, whatever the machine's speed. */
async function replayToEnd(b: App): Promise<GlimpseState> {
  await manualClock(b);
  await b.page.click('#player-play');
  await until(b, (x) => x.player!.playing, 'playing');
  const at = (await b.state()).player!;
  const s = await advance(b, { steps: at.endStep - at.step });
  if (s.player!.verdict !== null) return s;
  return until(b, (x) => x.player!.verdict !== null, 'the verdict at the end of the replay');
}

/** The player's bar lies inside the page, and every control of it inside the bar, its words on one line. */
async function barWhole(b: App, width: number, height: number): Promise<void> {
  const r = await b.page.evaluate(() => {
    const box = (e: Element) => e.getBoundingClientRect().toJSON() as { x: number; y: number; width: number; height: number; right: number; bottom: number };
    const bar = document.getElementById('player')!;
    const parts = [...bar.children].filter((e) => (e as HTMLElement).offsetParent !== null).map((e) => ({ id: e.id, box: box(e) }));
    return { bar: box(bar), parts };
  });
  const where = JSON.stringify(r);
  expect(r.bar.x >= 0 && r.bar.y >= 0 && r.bar.right <= width + 0.5 && r.bar.bottom <= height + 0.5, where).toBe(true);
  for (const p of r.parts) {
    expect(p.box.x >= r.bar.x - 0.5 && p.box.right <= r.bar.right + 0.5 && p.box.y >= r.bar.y - 0.5 && p.box.bottom <= r.bar.bottom + 0.5, `${p.id} inside the bar: ${where}`).toBe(true);
    if (p.id !== 'player-scrub') expect(p.box.height, `${p.id} on one line: ${where}`).toBeLessThan(32);
  }
}

describe('challenges', () => {
  test('choose one, perform it, and it is done at the step the judge says; the best time stays; its link is verified where it is opened', async () => {
    const a = await suite.open();
    await manualClock(a);
    await choose(a, 'luxo-high-hop');
    let s = await a.state();
    expect(s.world).toBe('flat');
    expect(s).toMatchObject({ character: 'luxo', mapping: 'hop', steps: 0, challenge: { id: 'luxo-high-hop', attempt: 1, verdict: 'running', best: null } });
    await shows(a, '#hud', 'Clear 8 cm · attempt 1');

    // the shipped attempt's inputs all change on control points: performed live, it is the same performance
    const rec = await fromFragment(readFileSync(`${DIR}luxo-high-hop.link`, 'utf8').trim());
    // the product's fixed step, 1/180 s
    await performInputs(a, rec, 1 / 180);
    s = await advance(a, { steps: rec.endStep });
    expect(s.challenge!.verdict).toBe('done');
    expect(s.challenge!.elapsed).toBeGreaterThan(0.5);
    expect(s.challenge!.best).toBe(s.challenge!.elapsed);
    expect(s.hash).toBe(rec.finalHash);
    await shows(a, '#hud', '✓ Clear 8 cm in');
    await frames(a, 2);
    await a.page.screenshot({ path: screenshotPath('glimpse-challenge-done.png') });

    // the take is an attempt: its link says so, and the page that opens it judges the replay again
    const url = await a.page.evaluate(() => window.glimpse!.shareUrl());
    const b = await suite.open({ hash: new URL(url).hash });
    const opened = await until(b, (x) => x.playerChallenge !== null, 'the judged link');
    expect(opened.playerChallenge).toMatchObject({ id: 'luxo-high-hop', verdict: 'done', verified: true });
    expect(opened.playerChallenge!.seconds).toBeCloseTo(s.challenge!.elapsed, 9);
    await textIs(b, '#player-challenge', `✓ verified: Clear 8 cm in ${s.challenge!.elapsed.toFixed(2)} s`);
    await b.page.screenshot({ path: screenshotPath('glimpse-challenge-verified.png') });

    // R is the next attempt; the best time is still there after a reload
    await a.page.keyboard.press('r');
    s = await until(a, (x) => x.challenge?.attempt === 2 && x.steps === 0, 'the second attempt');
    expect(s.challenge!.verdict).toBe('running');
    await a.page.reload();
    await a.page.waitForFunction(() => window.glimpse !== undefined);
    await choose(a, 'luxo-high-hop');
    expect((await a.state()).challenge!.best).toBe(opened.playerChallenge!.seconds);
  });

  test('a link whose replay does not complete its challenge says so; a tampered one is refused', async () => {
    const a = await suite.open();
    await manualClock(a);
    await choose(a, 'luxo-hop-forward');
    await advance(a, { seconds: 1 });
    const url = await a.page.evaluate(() => window.glimpse!.shareUrl());
    const b = await suite.open({ hash: new URL(url).hash });
    const j = (await until(b, (x) => x.playerChallenge !== null, 'the judged link')).playerChallenge!;
    expect(j).toMatchObject({ id: 'luxo-hop-forward', verified: false });
    expect(j.text).toMatch(/^✗ Hop a metre not completed/);

    // one character of a verified link changed: the link's own checks refuse it before any judging
    const good = readFileSync(`${DIR}luxo-backflip.link`, 'utf8').trim();
    const k = Math.floor(good.length * 0.6);
    const tampered = good.slice(0, k) + (good[k] === 'A' ? 'B' : 'A') + good.slice(k + 1);
    const c = await suite.open({ hash: tampered });
    const refused = await until(c, (x) => x.notice !== null, 'the refusal');
    expect(refused.player).toBeNull();
    expect(refused.playerChallenge).toBeNull();
  });

  test('every challenge: its character in its mapping, the goal in the HUD, and a screenshot', async () => {
    const a = await suite.open();
    for (const id of IDS) {
      await choose(a, id);
      const s = await frames(a, 3);
      expect(s.challenge).toMatchObject({ id, attempt: 1, verdict: 'running', world: WORLDS[id] ?? 'flat' });
      // choosing it put the character in the challenge's world
      expect(s.world).toBe(WORLDS[id] ?? 'flat');
      expect(s.character).toBe(id.split('-')[0] === 'luxo' ? 'luxo' : id.split('-')[0]);
      await shows(a, '#hud', `${s.challenge!.title} · attempt 1`);
      expect(await (await panelControl(a, 'Challenge')).evaluate((el) => el.closest('details')!.textContent)).toContain(s.challenge!.goal);
      await a.page.screenshot({ path: screenshotPath(`glimpse-challenge-${id}.png`) });
    }
    await choose(a, null);
    expect((await a.state()).challenge).toBeNull();
  });

  // one test each: a replay played to its end at both sizes is seconds of simulated time apiece
  for (const [id, title] of [['luxo-steps', 'Up three steps'], ['biped-box', 'Step up onto the box'], ['luxo-ramp-gap', 'Over the gap']] as const) {
    test(`the terrain challenge ${id}: its verified link replays in its world and shows the verdict, on a desktop and on a phone`, async () => {
      const link = readFileSync(`${DIR}${id}.link`, 'utf8').trim();
      // (and beside the panel on a 1024 px screen, once: the bar's controls in two rows there)
      const sizes = [{ width: 1280, height: 800 }, { width: 390, height: 844, touch: true }, ...(id === 'luxo-steps' ? [{ width: 1024, height: 768 }] : [])];
      for (const size of sizes) {
        const b = await suite.open({ ...size, hash: link });
        const opened = await until(b, (x) => x.playerChallenge !== null, 'the judged link');
        expect(opened.playerChallenge).toMatchObject({ id, verdict: 'done', verified: true });
        await textIs(b, '#player-challenge', `✓ verified: ${title} in ${opened.playerChallenge!.seconds!.toFixed(2)} s`);
        // played to its end (on the top step, both feet on the box, past the gap) the replay reproduced the take
        const end = await replayToEnd(b);
        expect(end.player!.verdict).toBe('exact');
        await frames(b, 2);
        await barWhole(b, size.width, size.height);
        await b.page.screenshot({ path: screenshotPath(`glimpse-challenge-${id}-verified-${size.width}x${size.height}.png`) });
      }
    });
  }

  test('a terrain challenge\'s link with its world taken out is not a completed attempt', async () => {
    const link = readFileSync(`${DIR}luxo-steps.link`, 'utf8').trim();
    // the same performance with its world taken out of the link is not a completed attempt
    const rec = await fromFragment(link);
    const { world: _world, ...flat } = rec;
    expect(_world).toBe('steps');
    const c = await suite.open({ hash: await toFragment(flat) });
    const j = (await until(c, (x) => x.playerChallenge !== null, 'the judged link')).playerChallenge!;
    expect(j).toMatchObject({ id: 'luxo-steps', verified: false });
  });

  test('on top of the steps the view has risen with them: the lamp clear of the status box and of the square, on a desktop and on a phone', async () => {
    const rec = await fromFragment(readFileSync(`${DIR}luxo-steps.link`, 'utf8').trim());
    for (const size of [{ width: 1280, height: 800 }, { width: 390, height: 844, touch: true }]) {
      const a = await suite.open(size);
      await manualClock(a);
      // on the phone the panel is a drawer over half the stage: put away once used
      const phone = size.width < size.height;
      const putAway = async () => (phone ? a.page.locator('#panel .pn-close').click() : undefined);
      await choose(a, 'luxo-steps');
      // the climb without predictions (a thousand frames; the performer needs none) and at tempo 1:
      // the performer acts at control points in simulated time, so it is the same climb in a third
      // of the frames. The predictions are back for the screenshot, drawn from the still landing
      const show = await panelControl(a, 'Show predictions');
      await show.click();
      await putAway();
      await tempoOne(a);
      const flat = (await frames(a, 2)).characterBox!;
      await performInputs(a, rec, 1 / 180);
      expect((await advance(a, { steps: rec.endStep })).challenge!.verdict).toBe('done');
      // two seconds on the landing (in the manual clock's frames, which the camera follows in)
      await advance(a, { frames: 120 });
      await pause(a);
      await (await panelControl(a, 'Show predictions')).click();
      await putAway();
      const s = await settled(a);
      expect(s.com.y).toBeGreaterThan(0.3);
      const box = s.characterBox!;
      const hud = (await a.page.locator('#hud').boundingBox())!;
      expect(box.y).toBeGreaterThan(hud.y + hud.height);
      // where it stood at the foot of the steps, to the pixel or two the stances differ by
      expect(Math.abs(box.y + box.height - (flat.y + flat.height))).toBeLessThan(3);
      const sq = s.inputSquare;
      if (phone) expect(box.y + box.height).toBeLessThan(sq.y);
      else expect(box.x + box.width).toBeLessThan(sq.x);
      await a.page.screenshot({ path: screenshotPath(`glimpse-challenge-luxo-steps-top-${size.width}x${size.height}.png`) });
      // the phone's page is the suite's to close (and check); the desktop's is done with
      if (!phone) {
        expect(a.problems).toEqual([]);
        await a.close();
      }
    }
  }, 240_000);

  test('on a phone, a distance challenge shows its finish line and its line in the HUD', async () => {
    const a = await suite.open({ width: 390, height: 844, touch: true });
    await choose(a, 'cat-bound');
    const s = await frames(a, 3);
    expect(s.challenge!.finishX).not.toBeNull();
    await shows(a, '#hud', 'Bound a metre · attempt 1');
    await a.page.screenshot({ path: screenshotPath('glimpse-challenge-cat-bound-390x844.png') });
  });

  test('a world picked in the panel: the character stands on it, the predictions are rolled out on it, a challenge elsewhere takes the character back, and a reload keeps the world picked', async () => {
    const a = await suite.open();
    const before = await a.state();
    expect(before.world).toBe('flat');
    await (await panelControl(a, 'World')).selectOption('ramp-gap');
    const s = await until(a, (x) => x.world === 'ramp-gap', 'the world ramp-gap');
    expect(s.character).toBe(before.character);
    // the workers' Sims are in the same world: their snapshots restore, so a still moment's whole
    // prediction set answers (paused, so a loaded machine cannot keep it from catching up)
    await pause(a);
    const p = await settled(a);
    expect(p.world).toBe('ramp-gap');
    expect(p.predictions.some((e) => !e.failed)).toBe(true);
    await a.page.screenshot({ path: screenshotPath('glimpse-world-ramp-gap.png') });
    await choose(a, 'luxo-steps');
    expect((await a.state()).world).toBe('steps');
    expect(await (await panelControl(a, 'World')).inputValue()).toBe('steps');

    // the performer's pick comes back after a reload; the challenge's world was the challenge's
    await a.page.reload();
    await a.page.waitForFunction(() => window.glimpse !== undefined);
    const back = await a.state();
    expect(back).toMatchObject({ world: 'ramp-gap', character: before.character, challenge: null });
    expect(await (await panelControl(a, 'World')).inputValue()).toBe('ramp-gap');

    // a stored world this version does not have is ignored: the flat ground, no error
    await a.page.evaluate(() => {
      const stored = JSON.parse(localStorage.getItem('glimpse.settings.v1')!) as Record<string, unknown>;
      localStorage.setItem('glimpse.settings.v1', JSON.stringify({ ...stored, world: 'moon' }));
    });
    await a.page.reload();
    await a.page.waitForFunction(() => window.glimpse !== undefined);
    expect(await a.state()).toMatchObject({ world: 'flat', error: null });
    expect(await (await panelControl(a, 'World')).inputValue()).toBe('flat');
  });
});
