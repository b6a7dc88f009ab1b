// axe-core's checks (WCAG 2.1 A and AA) on every screen a performer meets, at a desktop's and a
// phone's size (and a small phone's live screen, and a touch screen's banner): none of the serious or
// critical kind may be found.
import AxeBuilder from '@axe-core/playwright';
import { describe, expect, test } from 'vitest';
import { readFileSync } from 'node:fs';
import { browserSuite, frames, panelButton, panelControl, screenshotPath, touchDrag, until, type App } from './browser';

const suite = browserSuite();

async function serious(a: App): Promise<string[]> {
  const r = await new AxeBuilder({ page: a.page }).withTags(['wcag2a', 'wcag2aa', 'wcag21a', 'wcag21aa', 'best-practice']).analyze();
  return r.violations.filter((v) => v.impact === 'serious' || v.impact === 'critical').map((v) => `${v.id} (${v.impact}): ${v.help} at ${v.nodes.map((n) => n.target.join(' ')).slice(0, 4).join(', ')}`);
}

const SIZES = [
  { name: 'desktop', width: 1280, height: 720, touch: false },
  { name: 'phone', width: 390, height: 844, touch: true },
];

describe.each(SIZES)('accessibility at $name size', ({ name, width, height, touch }) => {
  test('the live screen, with the panel open', async () => {
    const a = await suite.open({ width, height, touch, firstVisit: true });
    await frames(a, 3);
    if (touch) await a.page.tap('#panel-button');
    await frames(a, 2);
    expect(await serious(a)).toEqual([]);
    await a.page.screenshot({ path: screenshotPath(`axe-live-${name}.png`) });
  });

  test('the help', async () => {
    const a = await suite.open({ width, height, touch });
    if (touch) await a.page.tap('#help-button');
    else await a.page.keyboard.press('?');
    await frames(a, 2);
    expect(await serious(a)).toEqual([]);
  });

  test('the player', async () => {
    const a = await suite.open({ width, height, touch });
    await panelButton(a, '(luxo)');
    await until(a, (x) => x.player !== null, 'the player');
    await frames(a, 3);
    expect(await serious(a)).toEqual([]);
  });

  test('a study: its designer, and a participant\'s first screen', async () => {
    const a = await suite.open({ width, height, touch });
    await panelButton(a, 'Study…');
    await a.page.waitForSelector('#study .study-card');
    expect(await serious(a)).toEqual([]);
    await a.page.click('#study .study-button:has-text("Run it here")');
    await a.page.waitForSelector('#study-participant');
    expect(await serious(a)).toEqual([]);
    await a.page.screenshot({ path: screenshotPath(`axe-study-${name}.png`) });
  });

  test('a challenge taken up, and a verified link in the player', async () => {
    const a = await suite.open({ width, height, touch });
    await (await panelControl(a, 'Challenge')).selectOption('cat-bound');
    await until(a, (x) => x.challenge?.id === 'cat-bound', 'the challenge');
    await frames(a, 3);
    expect(await serious(a)).toEqual([]);
    const b = await suite.open({ width, height, touch, hash: readFileSync(new URL('../../public/challenges/cat-bound.link', import.meta.url), 'utf8').trim() });
    await until(b, (x) => x.playerChallenge !== null, 'the verdict');
    await frames(b, 2);
    expect(await serious(b)).toEqual([]);
    await b.page.screenshot({ path: screenshotPath(`axe-verified-${name}.png`) });
  });

  test('the mapping editor', async () => {
    const a = await suite.open({ width, height, touch });
    await panelButton(a, 'Mapping editor');
    await until(a, (x) => x.editor.open, 'the editor');
    await frames(a, 3);
    expect(await serious(a)).toEqual([]);
  });
});

test('accessibility on a small phone (320 × 568), where the panel\'s switch is its ☰ alone: the live screen, with the panel open', async () => {
  const a = await suite.open({ width: 320, height: 568, touch: true, firstVisit: true });
  await frames(a, 3);
  expect(await a.page.getByRole('button', { name: 'Settings' }).isVisible()).toBe(true);
  expect(await serious(a)).toEqual([]);
  await a.page.tap('#panel-button');
  await frames(a, 2);
  expect(await serious(a)).toEqual([]);
  await a.page.screenshot({ path: screenshotPath('axe-live-small-phone.png') });
});

test('accessibility of a touch screen\'s banner: paused, its Play is a named button axe finds nothing against', async () => {
  const a = await suite.open({ width: 390, height: 844, touch: true });
  const sq = (await frames(a, 3)).inputSquare;
  await touchDrag(a, { x: sq.x + sq.size / 2, y: sq.y + sq.size / 2 }, { x: sq.x + sq.size / 2 + 10, y: sq.y + sq.size / 2 }, 2);
  await a.page.keyboard.press('Space');
  await until(a, (s) => s.paused, 'paused');
  await frames(a, 2);
  expect(await a.page.getByRole('button', { name: 'Play' }).isVisible()).toBe(true);
  expect(await serious(a)).toEqual([]);
});
