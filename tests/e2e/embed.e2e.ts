// The embeddable player: a take shared from the app, its <iframe> code from the share box pasted
// into another page, replays exactly inside the frame, with only the player's chrome and "Open in
// Glimpse"; a broken embed link says what the player says of it.
import type { Browser, Frame, Page } from 'playwright-core';
import { describe, expect, test } from 'vitest';
import { advance, browserSuite, manualClock, moveToInput, screenshotPath, until, type App } from './browser';

const suite = browserSuite();

/** A short take: stretch and crouch under the manual clock, paused; its link, embed code and final hash. */
async function takeToShare(a: App) {
  await manualClock(a);
  await a.page.keyboard.press('r');
  for (const v of [0.9, 0.15, 0.95, 0.3]) {
    await moveToInput(a, 0.4 + v / 4, v, 3);
    await advance(a, { frames: 15 });
  }
  await a.page.keyboard.press('Space');
  const paused = await until(a, (s) => s.paused, 'paused');
  await a.page.keyboard.press('s');
  await until(a, (s) => s.share?.open === true, 'the share box');
  const code = await a.page.inputValue('#share-embed');
  return { url: (await a.state()).share!.url, code, hash: paused.hash };
}

/** A page like a blog post with the embed code pasted in; the frame and what went wrong in it. */
async function hostPage(browser: Browser, code: string, width: number, height: number) {
  const context = await browser.newContext({ viewport: { width, height } });
  const page = await context.newPage();
  const problems: string[] = [];
  page.on('console', (m) => m.type() === 'error' && problems.push(m.text()));
  page.on('pageerror', (e) => problems.push(e.message));
  page.on('response', (r) => r.status() >= 400 && problems.push(`HTTP ${r.status()} ${r.url()}`));
  await page.setContent(`<!doctype html><meta name="viewport" content="width=device-width"><body style="margin:16px;font:16px/1.5 Georgia,serif;background:#f6f3ee;color:#222"><h1 style="font-size:22px">A hop, performed</h1><p>Here is the take I mentioned: press play.</p>${code}<p>Made with Glimpse.</p></body>`);
  const frame = await frameOf(page);
  await frame.waitForFunction(() => window.glimpse?.state().player !== null && window.glimpse?.state().player !== undefined, undefined, { timeout: 20_000 });
  return { context, page, frame, problems };
}

async function frameOf(page: Page): Promise<Frame> {
  const handle = await page.waitForSelector('iframe');
  const frame = await handle.contentFrame();
  if (!frame) throw new Error('the iframe has no frame');
  return frame;
}

describe('the embeddable player', () => {
  test('the share box’s <iframe> code replays the take exactly inside a frame, with minimal chrome', async () => {
    const a = await suite.open();
    const take = await takeToShare(a);
    expect(take.code).toContain(`src="${new URL(take.url).origin}${new URL(take.url).pathname}?embed#r=`);
    for (const [width, height, name] of [[1280, 720, 'glimpse-embed-1280x720.png'], [390, 844, 'glimpse-embed-390x844.png']] as const) {
      const host = await hostPage(suite.browser(), take.code, width, height);
      try {
        const { frame, page } = host;
        // sized to its frame: the stage fills it, whatever the host page's size
        const box = await page.locator('iframe').boundingBox();
        const fit = await frame.evaluate(() => ({ w: innerWidth, h: innerHeight, stage: document.getElementById('stage')!.getBoundingClientRect().toJSON() as DOMRect }));
        expect(fit.w).toBe(Math.round(box!.width));
        expect(fit.stage.width).toBe(fit.w);
        expect(fit.stage.height).toBe(fit.h);
        expect(fit.w).toBeLessThanOrEqual(width);
        // only the player: no panel, status box, timeline, help or way back to performing
        for (const hidden of ['#panel', '#panel-button', '#hud', '#timeline', '#help-button', '#player-close']) expect(await frame.isVisible(hidden), hidden).toBe(false);
        expect(await frame.isVisible('#player')).toBe(true);
        const openFull = frame.locator('#open-in-glimpse');
        expect(await openFull.isVisible()).toBe(true);
        expect(await openFull.getAttribute('href')).toBe(take.url);
        expect(await openFull.getAttribute('target')).toBe('_blank');
        // the keys do not leave the player, and the live take behind it is never drawn
        await frame.locator('#stage').click({ position: { x: 5, y: 5 } });
        await page.keyboard.press('Escape');
        expect(await frame.evaluate(() => window.glimpse!.state().mode)).toBe('player');
        // play it at 4×: the replay ends on the recorded hash
        await frame.selectOption('#player-speed', '4');
        await frame.click('#player-play');
        await frame.waitForFunction(() => window.glimpse!.state().player?.verdict != null, undefined, { timeout: 30_000 });
        const end = await frame.evaluate(() => window.glimpse!.state().player!);
        expect(end.verdict).toBe('exact');
        expect(end.endHash).toBe(take.hash);
        // the bar says so at its next redraw
        await frame.waitForFunction(() => (document.getElementById('player-verdict')?.textContent ?? '').includes('exact replay'), undefined, { timeout: 10_000 });
        await page.screenshot({ path: screenshotPath(name) });
        expect(host.problems).toEqual([]);
      } finally {
        await host.context.close();
      }
    }
  });

  test('in a small frame (480 × 300) the character stands on a ground line above the player\'s bar, which takes two rows there', async () => {
    const a = await suite.open();
    const take = await takeToShare(a);
    const code = take.code.replace('width="640" height="400"', 'width="480" height="300"');
    expect(code).not.toBe(take.code);
    const host = await hostPage(suite.browser(), code, 800, 600);
    try {
      const { frame } = host;
      await frame.waitForFunction(() => window.glimpse!.state().inputSquare.size > 0);
      const at = await frame.evaluate(() => ({ size: [innerWidth, innerHeight], groundY: window.glimpse!.state().groundY, bar: document.getElementById('player')!.getBoundingClientRect().toJSON() as DOMRect }));
      expect(at.size).toEqual([480, 300]);
      expect(at.bar.height).toBeGreaterThan(50);
      expect(at.groundY, JSON.stringify(at)).toBeLessThan(at.bar.y - 8);
      await host.page.screenshot({ path: screenshotPath('glimpse-embed-480x300.png') });
      expect(host.problems).toEqual([]);
    } finally {
      await host.context.close();
    }
  });

  test('a malformed embed link shows the same clear error the player shows, as text', async () => {
    const broken = '#r=AAAA-not-a-recording';
    const full = await suite.open({ hash: broken });
    const said = (await until(full, (s) => s.notice !== null, 'the notice')).notice!;
    expect(said.kind).toBe('error');
    expect(said.text).toMatch(/^This link could not be opened: /);
    await full.close();
    expect(full.problems).toEqual([]);

    const embed = await suite.open({ hash: `?embed${broken}` });
    const shown = await until(embed, (s) => s.notice !== null, 'the notice');
    expect(shown.notice).toEqual(said);
    expect(shown.mode).toBe('live');
    expect(await embed.page.isVisible('#notice')).toBe(true);
    // the live take behind the note is not drawn, and the full app is one click away
    expect(await embed.page.locator('#stage').evaluate((c) => getComputedStyle(c).visibility)).toBe('hidden');
    expect(await embed.page.isVisible('#open-in-glimpse')).toBe(true);
  });

  test('an embed address without a recording says so', async () => {
    const a = await suite.open({ hash: '?embed' });
    const s = await until(a, (s) => s.notice !== null, 'the notice');
    expect(s.notice).toEqual({ kind: 'error', text: expect.stringMatching(/^This embedded player could not be opened: its link holds no recording/) });
  });
});
