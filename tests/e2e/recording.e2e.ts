// Recording in the real page: every performance is recorded from reset; a shared link opened in
// another page replays to the recorded hash ("exact replay"); the timeline scrubs back to any moment
// and a re-take keeps the old take reachable; the recording, a WebM video and the motion data
// download as files; a hostile link is refused in words and the page stays usable; a gallery piece
// plays exactly; the production build's Content-Security-Policy is in its index.html and in force.
import { readFileSync, statSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, test } from 'vitest';
import { CSP } from '../../scripts/csp.mjs';
import type { GlimpseState } from '../../web/ui/automation';
import { advance, browserSuite, frames, inputReaches, manualClock, moveToInput, open, panelButton, panelControl, playToEnd, screenshotPath, shows, tempoOne, until, textIs, type App } from './browser';

const suite = browserSuite();
const DIST_INDEX = fileURLToPath(new URL(`../../${process.env.GLIMPSE_DIST ?? 'dist'}/index.html`, import.meta.url));

/**
 * A few seconds of Luxo hopping about, by mouse, under the manual clock: each move reaches the
 * simulation, then simulated time moves a frame at a time, the pose after every frame logged in the
 * page (window.__poses, step → root pose and joint angles) for comparing the past later.
 */
async function hopAbout(a: App, gestures = 3): Promise<void> {
  const frames = (n: number) =>
    a.page.evaluate(async (n) => {
      const w = window as unknown as { __poses?: Record<number, unknown> };
      const log = (w.__poses ??= {});
      for (let k = 0; k < n; k++) {
        await window.glimpse!.debug.advance({ frames: 1 });
        const s = window.glimpse!.state();
        log[s.steps] = { root: s.root, jointAngles: s.jointAngles };
      }
    }, n);
  for (let k = 0; k < gestures; k++) {
    await moveToInput(a, 0.45 + 0.05 * k, 0.05, 4);
    await inputReaches(a, 0.45 + 0.05 * k, 0.05);
    await frames(15);
    await moveToInput(a, 0.55 - 0.04 * k, 0.95, 3);
    await inputReaches(a, 0.55 - 0.04 * k, 0.95);
    await frames(18);
  }
}

/** The poses hopAbout logged, by step. */
function poseLog(a: App): Promise<Record<number, { root: GlimpseState['root']; jointAngles: number[] }>> {
  return a.page.evaluate(() => (window as unknown as { __poses: Record<number, { root: GlimpseState['root']; jointAngles: number[] }> }).__poses);
}

/** Clicks the range input `selector` at `fraction` of its value range. */
async function clickRange(a: App, selector: string, fraction: number): Promise<void> {
  const box = (await a.page.locator(selector).boundingBox())!;
  // Chromium's thumb is about 16 px wide: values run between the thumb's half-widths
  const x = box.x + 8 + fraction * (box.width - 16);
  await a.page.mouse.click(x, box.y + box.height / 2);
}


describe('recording and sharing', () => {
  test('the build carries the Content-Security-Policy in index.html, and the page is held to it', async () => {
    const html = readFileSync(DIST_INDEX, 'utf8');
    const meta = /<meta http-equiv="Content-Security-Policy" content="([^"]*)">/.exec(html);
    expect(meta).not.toBeNull();
    expect(meta![1]!.replaceAll('&#39;', "'")).toBe(CSP);
    // before any script: the policy covers everything the page loads
    expect(html.indexOf('http-equiv="Content-Security-Policy"')).toBeLessThan(html.indexOf('<script'));
    // no eval of any kind, no inline script: only the site's own files and its wasm
    expect(CSP).not.toMatch(/'unsafe-eval'|'unsafe-inline'/);
    const a = await suite.open();
    // the policy is in force (it comes from the meta alone: the test server sends no header): an
    // inline script added to the page does not run, and the page reports the violation
    // (eval cannot be tested from here: code the test evaluates runs outside the page's policy)
    const ran = await a.page.evaluate(async () => {
      const s = document.createElement('script');
      s.textContent = 'window.__inlineRan = true';
      document.head.append(s);
      await new Promise((r) => setTimeout(r, 100));
      return (window as unknown as { __inlineRan?: boolean }).__inlineRan ?? false;
    });
    expect(ran).toBe(false);
    expect(a.problems.some((p) => p.startsWith('CSP violation: script-src-elem blocked inline'))).toBe(true);
    // those were the test's own doing; the app itself caused none
    a.problems.splice(0);
  });

  test('perform, share, open the link in a new page: the replay reproduces the recorded hash', async () => {
    const a = await suite.open();
    await tempoOne(a);
    await manualClock(a);
    await a.page.keyboard.press('r');
    await hopAbout(a, 1);
    await a.page.keyboard.press('i');
    await hopAbout(a, 2);
    await a.page.keyboard.press('Space');
    const live = await until(a, (s) => s.paused, 'paused');
    expect(live.recording.marks.in).toBeGreaterThan(0);
    // every move of the three gestures reached the simulation and the recording
    expect(live.recording.events).toBeGreaterThanOrEqual(6);
    // S: the link is copied or, where the clipboard refuses, shown; either way it is in the box
    await a.page.keyboard.press('s');
    const shared = await until(a, (s) => s.share !== null && s.share.outcome !== null, 'the share box');
    const url = await a.page.evaluate(() => window.glimpse!.shareUrl());
    expect(url).toBe(shared.share!.url);
    expect(url.startsWith(new URL('.', a.page.url()).href)).toBe(true);
    expect(url).toMatch(/#r=[A-Za-z0-9_-]+$/);
    expect(await a.page.inputValue('#share-link')).toBe(url);
    expect(await a.page.textContent('#share .share-status')).toMatch(shared.share!.outcome === 'copied' ? /Copied/ : /Could not copy/);
    const after = await a.state();
    // the take ends where the performer paused: its hash is the live hash now

    const b = await open(suite.browser(), { hash: new URL(url).hash });
    try {
      const opened = await until(b, (s) => s.player !== null, 'the player');
      expect(opened.mode).toBe('player');
      // paused at the in mark, where the performer said the take starts
      expect(opened.player).toMatchObject({ playing: false, step: live.recording.marks.in, inStep: live.recording.marks.in, endStep: after.steps, verdict: null });
      expect(await b.page.isVisible('#player')).toBe(true);
      expect(await b.page.isVisible('#timeline')).toBe(false);
      const end = await playToEnd(b);
      expect(end.player!.verdict).toBe('exact');
      expect(end.player!.endHash).toBe(after.hash);
      await shows(b, '#player-verdict', 'exact replay');
      await b.page.screenshot({ path: screenshotPath('glimpse-player.png') });
      // scrubbing back (keyframes) and to the end again lands on the same hash
      await clickRange(b, '#player-scrub', 0.3);
      expect((await b.state()).player!.step).toBeLessThan(end.player!.endStep);
      await b.page.focus('#player-scrub');
      await b.page.keyboard.press('End');
      const again = await until(b, (s) => s.player!.step === s.player!.endStep, 'the end again');
      expect(again.player!).toMatchObject({ verdict: 'exact', endHash: after.hash });
      // back to performing: the live page, and the link is gone from the address
      await b.page.click('#player-close');
      const back = await until(b, (s) => s.mode === 'live', 'live mode');
      expect(back.player).toBeNull();
      expect(new URL(b.page.url()).hash).toBe('');
      expect(b.problems).toEqual([]);
    } finally {
      await b.close();
    }
  });

  test('scrub back on the timeline, re-take from there; both takes stay reachable', async () => {
    const a = await suite.open();
    await tempoOne(a);
    await manualClock(a);
    await a.page.keyboard.press('r');
    await hopAbout(a, 3);
    await a.page.keyboard.press('Space');
    const head = await until(a, (s) => s.paused, 'paused');
    const log = await poseLog(a);
    const first = head.recording.take;
    // drag the timeline back to about 40 %: the past shows, paused (the bar is laid out for the
    // pause first: on a loaded machine it redraws a few frames late)
    await frames(a, 3);
    await clickRange(a, '#timeline-scrub', 0.4);
    let past = await until(a, (s) => s.recording.scrub !== null, 'scrubbing');
    expect(past.paused).toBe(true);
    expect(past.steps).toBeLessThan(head.steps);
    expect(Math.abs(past.steps - 0.4 * head.steps)).toBeLessThan(0.1 * head.steps);
    await shows(a, '#timeline', 're-takes from here');
    // step the slider onto a moment the page logged while performing (frames end every 3 steps)
    for (let k = 0; k < 3 && !(past.steps in log); k++) {
      await a.page.focus('#timeline-scrub');
      await a.page.keyboard.press('ArrowRight');
      past = await a.state();
    }
    expect(log[past.steps], `no pose logged at step ${past.steps}`).toBeDefined();
    // exactly the state the performance had then
    expect(past.root).toEqual(log[past.steps]!.root);
    expect(past.jointAngles).toEqual(log[past.steps]!.jointAngles);
    expect(past.recording.steps).toBe(head.steps);
    const from = past.steps;

    // Space resumes from here: a new take, the old one kept
    await a.page.keyboard.press('Space');
    await moveToInput(a, 0.3, 0.2, 3);
    await advance(a, { seconds: 0.6 });
    await a.page.keyboard.press('Space');
    const retake = await until(a, (s) => s.paused, 'paused after the re-take');
    expect(retake.recording.scrub).toBeNull();
    expect(retake.recording.take).not.toBe(first);
    // one take more than before: the re-take (whatever the take before R was, kept or not)
    expect(retake.recording.takes).toHaveLength(head.recording.takes.length + 1);
    expect(retake.recording.takes.find((t) => t.live)).toMatchObject({ parent: first, from });
    expect(retake.recording.takes.find((t) => t.id === first)).toMatchObject({ live: false, steps: head.steps });

    // the take list switches back to the first take: exactly where it was left
    await a.page.selectOption('#take-select', String(first));
    const back = await until(a, (s) => s.recording.take === first, 'the first take');
    expect(back.steps).toBe(head.steps);
    expect(back.hash).toBe(head.hash);
    // and to the re-take again
    await a.page.selectOption('#take-select', String(retake.recording.take));
    const again = await until(a, (s) => s.recording.take === retake.recording.take, 'the re-take');
    expect(again.steps).toBe(retake.steps);
    expect(again.hash).toBe(retake.hash);
    await a.page.screenshot({ path: screenshotPath('glimpse-timeline.png') });
  });

  test('the recording, a WebM video and the motion data download as files; the file opens in the player', async () => {
    const a = await suite.open();
    await tempoOne(a);
    await manualClock(a);
    await a.page.keyboard.press('r');
    await hopAbout(a, 1);
    await a.page.keyboard.press('Space');
    const live = await until(a, (s) => s.paused, 'paused');
    const save = async (button: string, timeout = 10_000) => {
      const [dl] = await Promise.all([a.page.waitForEvent('download', { timeout }), panelButton(a, button)]);
      const path = screenshotPath(`download-${dl.suggestedFilename()}`);
      await dl.saveAs(path);
      return { name: dl.suggestedFilename(), path, size: statSync(path).size };
    };
    const csv = await save('Motion CSV');
    expect(csv.name).toMatch(/\.csv$/);
    const rows = readFileSync(csv.path, 'utf8').trimEnd().split('\n');
    expect(rows[0]).toMatch(/^step,time,base_x,base_y,base_angle,/);
    expect(rows).toHaveLength(Math.ceil(live.steps / 3) + 2);
    const json = await save('Motion JSON');
    expect(JSON.parse(readFileSync(json.path, 'utf8'))).toMatchObject({ format: 'glimpse-motion', character: 'luxo', finalHash: live.hash });
    const file = await save('Save file');
    expect(file.name).toMatch(/\.glimpse$/);
    expect(file.size).toBeGreaterThan(20);
    // WebM: played in real time into a canvas and recorded (about 2 s of performance)
    const video = await save('Video', 30_000);
    expect(video.name).toMatch(/\.webm$/);
    expect(video.size).toBeGreaterThan(2000);
    // the EBML header every WebM file starts with
    expect([...readFileSync(video.path).subarray(0, 4)]).toEqual([0x1a, 0x45, 0xdf, 0xa3]);
    expect((await a.state()).exporting).toBeNull();

    // the saved file opens in the player and replays exactly
    await a.page.setInputFiles('#recording-file', file.path);
    await until(a, (s) => s.player !== null, 'the player');
    const end = await playToEnd(a);
    expect(end.player).toMatchObject({ verdict: 'exact', endHash: live.hash });
    await a.page.keyboard.press('Escape');
    await until(a, (s) => s.mode === 'live', 'live mode');
  }, 60_000);

  test('a hostile or damaged link shows its error as text and the page stays usable', async () => {
    let dialogs = 0;
    const hostile = '#r=<img src=x onerror=alert(1)>';
    const a = await suite.open({ hash: hostile });
    a.page.on('dialog', (d) => {
      dialogs++;
      void d.dismiss();
    });
    const s = await until(a, (x) => x.notice !== null, 'the notice');
    expect(s.mode).toBe('live');
    expect(s.notice!.kind).toBe('error');
    // (the browser percent-escapes the '<' of the address, and the message names what it found)
    expect(s.notice!.text).toMatch(/^This link could not be opened: The link contains '%' \(percent-escaping\) at position 1/);
    // shown as text: the message's markup is characters, not elements
    expect(await a.page.locator('#notice .notice-text').textContent()).toBe(s.notice!.text);
    expect(await a.page.locator('#notice .notice-text *').count()).toBe(0);
    expect(await a.page.locator('#notice img').count()).toBe(0);
    // the live page goes on, and the keys work
    const t0 = s.time;
    await until(a, (x) => x.time > t0, 'simulated time to move on');
    const before = (await a.state()).character;
    await a.page.keyboard.press('c');
    expect((await a.state()).character).not.toBe(before);
    // a real link with one letter changed fails its checksum, reported the same way (hashchange)
    const url = await a.page.evaluate(() => window.glimpse!.shareUrl());
    const hash = new URL(url).hash;
    const i = hash.length - 8;
    const damaged = hash.slice(0, i) + (hash[i] === 'A' ? 'B' : 'A') + hash.slice(i + 1);
    await a.page.evaluate((h) => (location.hash = h), damaged);
    const d = await until(a, (x) => x.notice !== null && x.notice.text !== s.notice!.text, 'the second notice');
    expect(d.notice!.text).toMatch(/could not be opened: .*(damaged|checksum|altered|cut short)/i);
    expect(d.mode).toBe('live');

    // a valid link can still carry hostile text: a take named like markup shows as those characters
    const name = '<img src=x onerror=alert(1)>';
    const takeName = await panelControl(a, 'Name');
    await takeName.fill(name);
    await takeName.press('Enter');
    expect((await a.state()).recording.name).toBe(name);
    const named = await a.page.evaluate(() => window.glimpse!.shareUrl());
    const b = await open(suite.browser(), { hash: new URL(named).hash });
    b.page.on('dialog', (x) => {
      dialogs++;
      void x.dismiss();
    });
    try {
      const p = await until(b, (x) => x.player !== null, 'the player');
      expect(p.player!.name).toBe(name);
      await textIs(b, '#player-title', `${name} · ${p.player!.character}`);
      expect(await b.page.locator('#player img, #hud img').count()).toBe(0);
      // a few drawn frames for anything the hostile name could still set off
      await b.page.evaluate(() => new Promise((done) => { let n = 10; const f = () => (--n > 0 ? requestAnimationFrame(f) : done(null)); requestAnimationFrame(f); }));
      expect(b.problems).toEqual([]);
    } finally {
      await b.close();
    }
    expect(dialogs).toBe(0);
  });

  test('the gallery lists public/gallery/index.json; a piece opens in the player and replays exactly', async () => {
    const index = JSON.parse(readFileSync(fileURLToPath(new URL('../../public/gallery/index.json', import.meta.url)), 'utf8')) as { title: string; character: string }[];
    const a = await suite.open();
    for (const e of index) await a.page.locator('#panel button', { hasText: `${e.title} (${e.character})` }).waitFor({ state: 'attached' });
    const piece = index[0]!;
    await panelButton(a, `${piece.title} (${piece.character})`);
    const s = await until(a, (x) => x.player !== null, 'the gallery piece');
    expect(s.player!.character).toBe(piece.character);
    await a.page.focus('#player-scrub');
    await a.page.keyboard.press('End');
    const end = await until(a, (x) => x.player!.verdict !== null, 'the end of the piece');
    expect(end.player!.verdict).toBe('exact');
    // the bar says so at its next redraw
    await shows(a, '#player-verdict', 'exact replay');
  });

  test('the ghost of an earlier take moves in step with the live one, exactly as it was recorded', async () => {
    const a = await suite.open();
    // paused, then R: the take starts at step 0 and stays there until the test steps it
    await a.page.keyboard.press('Space');
    await until(a, (s) => s.paused, 'paused');
    await a.page.keyboard.press('r');
    await until(a, (s) => s.steps === 0 && s.paused, 'a fresh take, paused');
    // G with no finished take says so
    await a.page.keyboard.press('g');
    await until(a, (s) => s.notice?.kind === 'info' && /no finished take/.test(s.notice.text), 'the notice');
    // the first take: three held inputs from step 0, the way a performer holds still on a sample
    const hold = (u: number, v: number, steps: number) => a.page.evaluate(([u, v, n]) => window.glimpse!.debug.holdInput(u!, v!, n!), [u, v, steps]);
    const perform = async (log: (step: number, hash: string) => void) => {
      for (const [u, v, n] of [[0.3, 0.1, 60], [0.3, 0.1, 60], [0.8, 0.9, 90], [0.5, 0.5, 150]] as const) {
        await hold(u, v, n);
        const s = await a.state();
        log(s.steps, s.hash);
      }
    };
    const first: [number, string][] = [];
    await perform((step, hash) => first.push([step, hash]));
    const take1 = (await a.state()).recording.take;
    await a.page.keyboard.press('r');
    const fresh = await until(a, (s) => s.steps === 0 && s.recording.take !== take1, 'the next take');
    expect(fresh.recording.takes.find((t) => t.id === take1)).toMatchObject({ live: false, steps: 360 });
    await a.page.keyboard.press('g');
    let s = await until(a, (x) => x.ghost !== null, 'the ghost');
    expect(s.ghost).toMatchObject({ take: take1, character: 'luxo', step: 0, endStep: 360, ended: false, drawn: true });
    // the notice that there was nothing to ghost no longer holds, so it is gone
    expect(s.notice).toBeNull();
    // the HUD says so (it redraws a few times a second)
    await a.page.waitForFunction(() => document.getElementById('hud')!.textContent!.includes('· ghost take'), undefined, { timeout: 3000 });
    // the same performance again: at every moment the ghost is where the first take was then
    // (the hash covers bodies, contacts and input: the ghost is the take, not an approximation)
    const second: [number, string][] = [];
    await perform((step, hash) => second.push([step, hash]));
    expect(second).toEqual(first);
    const ghostAt: [number, string][] = [];
    await a.page.keyboard.press('r');
    await until(a, (x) => x.steps === 0 && x.ghost?.step === 0, 'the ghost back at the start');
    let at = 0;
    for (const [, , n] of [[0.3, 0.1, 60], [0.3, 0.1, 60], [0.8, 0.9, 90], [0.5, 0.5, 150]] as const) {
      // the live take now does something else (held still); the ghost keeps to the first take
      await hold(0.5, 0.5, n);
      at += n;
      s = await until(a, (x) => x.ghost?.step === at, `the ghost at step ${at}`);
      ghostAt.push([s.ghost!.step, s.ghost!.hash]);
    }
    // (at steps 120 and 210 the ghost has already taken the next input of its take, which the
    // first performance's log was read just before; at 60 and at the end there is none)
    expect(ghostAt[0]).toEqual(first[0]);
    expect(ghostAt.at(-1)).toEqual(first.at(-1));
    // the HUD's and the timeline's running numbers redraw a few times a second: the picture waits for them
    await a.page.waitForFunction(
      () => document.getElementById('hud')!.textContent!.includes('· 2.00 s') && document.getElementById('timeline')!.textContent!.includes('2.00 / 2.00 s'),
      undefined,
      { timeout: 3000 },
    );
    await a.page.screenshot({ path: screenshotPath('glimpse-ghost.png') });
    // past the end of its take the ghost stands at its last pose
    await hold(0.5, 0.5, 30);
    s = await until(a, (x) => x.ghost?.ended === true, 'the ghost ended');
    expect(s.ghost!.step).toBe(360);
    // G again: gone
    await a.page.keyboard.press('g');
    s = await until(a, (x) => x.ghost === null, 'the ghost gone');
    await a.page.waitForFunction(() => !document.getElementById('hud')!.textContent!.includes('ghost'), undefined, { timeout: 3000 });
  });

  test('takes are kept across a reload: listed again, taken up exactly where they ended', async () => {
    const a = await suite.open();
    await a.page.keyboard.press('Space');
    await until(a, (s) => s.paused, 'paused');
    await a.page.keyboard.press('r');
    await until(a, (s) => s.steps === 0, 'a fresh take');
    const hold = (u: number, v: number, steps: number) => a.page.evaluate(([u, v, n]) => window.glimpse!.debug.holdInput(u!, v!, n!), [u, v, steps]);
    // 2.2 s: long enough to be kept as a take
    await hold(0.3, 0.1, 200);
    await hold(0.7, 0.9, 200);
    const first = await a.state();
    await a.page.keyboard.press('r');
    await until(a, (s) => s.recording.take !== first.recording.take, 'the next take');
    // written asynchronously (encoding compresses)
    await a.page.waitForFunction((id) => (JSON.parse(localStorage.getItem('glimpse.takes.v1') ?? '{"takes":[]}') as { takes: { id: number }[] }).takes.some((t) => t.id === id), first.recording.take, { timeout: 5000 });
    await a.page.reload();
    await a.page.waitForFunction(() => (window.glimpse?.state().time ?? 0) > 0);
    const back = await a.state();
    expect(back.notice).toBeNull();
    expect(back.recording.takes.find((t) => t.id === first.recording.take)).toMatchObject({ live: false, steps: 400, name: first.recording.name });
    expect(back.recording.take).toBeGreaterThan(first.recording.take);
    // the take list offers it; choosing it replays it into the page and continues from its end
    await a.page.selectOption('#take-select', String(first.recording.take));
    const resumed = await until(a, (s) => s.recording.take === first.recording.take, 'the kept take taken up again');
    expect(resumed.error).toBeNull();
    expect(resumed.steps).toBe(400);
    expect(resumed.hash).toBe(first.hash);
  });
});
