// A newcomer's first minute, in the real browser at a desktop's 1280×720 and a phone's 390×844
// (touch): reaching for a control never moves the character, the keys always perform, the help
// fits, the guide teaches by performing, the status box speaks to a performer, the panel explains
// itself, the phone layout keeps the character in view, and the small things a user trips over.
// Simulated time runs under the manual clock: what happens depends on the steps, not the machine.
import { describe, expect, test } from 'vitest';
import { advance, browserSuite, frames, manualClock, moveToInput, open, panelButton, panelControl, screenshotPath, shows, takeHold, touchDrag, touchPath, until, watchCanvasTextBoxes, type App } from './browser';

const suite = browserSuite();

const PHONE = { width: 390, height: 844, touch: true };
type Box = { x: number; y: number; width: number; height: number };
const overlap = (a: Box, b: Box) => Math.max(0, Math.min(a.x + a.width, b.x + b.width) - Math.max(a.x, b.x)) * Math.max(0, Math.min(a.y + a.height, b.y + b.height) - Math.max(a.y, b.y));
const inside = (a: Box, w: number, h: number) => a.x >= -0.5 && a.y >= -0.5 && a.x + a.width <= w + 0.5 && a.y + a.height <= h + 0.5;

const p0 = (at: (u: number, v: number) => { x: number; y: number }) => at(0.5, 0.5);

/** Moves the mouse from `from` to `to` in `n` moves, `seconds` of simulated time going by on the way. */
async function travel(a: App, from: { x: number; y: number }, to: { x: number; y: number }, n: number, seconds: number): Promise<void> {
  for (let k = 1; k <= n; k++) {
    const t = k / n;
    await a.page.mouse.move(from.x + t * (to.x - from.x), from.y + t * (to.y - from.y));
    await advance(a, { seconds: seconds / n });
  }
}

/** The bottom labels stand this far above the input square's edge at least (presenter.ts: 6 px, less their halo). */
const LABELS_ABOVE_EDGE = 4;

/**
 * The guide's card, at its step `step`, stands under the input square, clear of its bottom labels
 * (a phone's card may reach up to them, over the square's edge), and over the bar.
 */
async function cardUnderSquare(a: App, step: number): Promise<void> {
  const { inputSquare: sq, coach } = await a.state();
  const card = (await a.page.locator('#coach').boundingBox())!;
  const bar = (await a.page.locator('.bottom').boundingBox())!;
  const where = `step ${step} (${coach?.text}): the card ${JSON.stringify(card)}, the square's bottom ${sq.y + sq.size}`;
  expect(card.y, where).toBeGreaterThanOrEqual(sq.y + sq.size - LABELS_ABOVE_EDGE);
  expect(overlap(card, bar), where).toBe(0);
}

describe('the first minute', () => {
  test('reaching for the tempo slider and coming back: the reach is undone, the lamp has not fallen, and the input waits to be taken again', async () => {
    const a = await suite.open();
    await manualClock(a);
    await moveToInput(a, 0.5, 0.6, 4);
    await advance(a, { seconds: 0.5 });
    const held = (await a.state()).input;
    const sq = (await a.state()).inputSquare;
    const start = { x: sq.x + 0.5 * sq.size, y: sq.y + 0.4 * sq.size };
    const slider = await panelControl(a, 'Tempo');
    const box = (await slider.boundingBox())!;
    const target = { x: box.x + box.width * 0.8, y: box.y + box.height / 2 };
    // a reach at a hand's pace: half a second of real time, a sixth of a second simulated at tempo 1/3
    await travel(a, start, target, 24, 1 / 6);
    await a.page.mouse.down();
    await a.page.mouse.up();
    const changed = await a.state();
    expect(changed.tempo).toBeGreaterThan(1 / 3);
    // back into the square somewhere else, not over the ring: nothing moves
    const back = { x: sq.x + 0.8 * sq.size, y: sq.y + 0.8 * sq.size };
    await travel(a, target, back, 24, 1 / 6);
    let s = await advance(a, { seconds: 2 });
    expect(s.failed).toBe(false);
    expect(s.input).toEqual(held);
    expect(s.clutch.grip).toBeNull();
    // passing over the ring takes it back, without a jump
    const ring = s.clutch.at;
    await a.page.mouse.move(ring.x + 30, ring.y);
    await a.page.mouse.move(ring.x - 3, ring.y);
    s = await frames(a, 2);
    expect(s.clutch.grip).toBe('pointer');
    expect(Math.abs(s.input.u - held.u) * sq.size).toBeLessThan(15);
  });

  test.each([0.25, 1, 2])('entering the square from the left in %s s knocks nothing over', async (seconds) => {
    const a = await suite.open({ firstVisit: true });
    await manualClock(a);
    const s0 = await a.state();
    const sq = s0.inputSquare;
    await travel(a, { x: 1, y: sq.y + 0.7 * sq.size }, { x: sq.x + 0.2 * sq.size, y: sq.y + 0.7 * sq.size }, 12, seconds);
    const s = await advance(a, { seconds: 2 });
    expect(s.failed).toBe(false);
    expect(s.input).toEqual(s0.input);
  });

  test('a click on the panel gives the keys back: after Reset, Space pauses; after a list, P steps the pattern; after a gallery piece, Space plays it; Tab stays the mirror', async () => {
    const a = await suite.open();
    await manualClock(a);
    await advance(a, { seconds: 1 });
    await panelButton(a, 'Reset');
    expect((await a.state()).steps).toBe(0);
    await advance(a, { seconds: 0.5 });
    // Space with the Reset button just clicked: a pause, not a second reset
    await a.page.keyboard.press('Space');
    await frames(a, 2);
    const paused = await a.state();
    expect(paused.paused).toBe(true);
    expect(paused.steps).toBe(90);
    await a.page.keyboard.press('Space');
    expect((await a.state()).paused).toBe(false);
    // a list chosen from, then P
    await (await panelControl(a, 'Character')).selectOption('biped');
    expect((await a.state()).character).toBe('biped');
    expect((await a.state()).pattern).toBe('cross5');
    await a.page.keyboard.press('p');
    expect((await a.state()).pattern).toBe('grid9');
    // Tab never takes the focus anywhere
    for (let k = 0; k < 3; k++) await a.page.keyboard.press('Tab');
    expect(await a.page.evaluate(() => document.activeElement?.tagName)).toBe('BODY');
    // a gallery piece, then Space
    await panelButton(a, '(luxo)');
    await until(a, (x) => x.player !== null, 'the player');
    expect((await a.state()).player!.playing).toBe(false);
    await a.page.keyboard.press('Space');
    expect((await until(a, (x) => x.player?.playing === true, 'playing')).player!.playing).toBe(true);
  });

  test.each([{ name: 'desktop', width: 1280, height: 720, touch: false }, { name: 'phone', ...PHONE }])('$name: the help lies inside the window, opaque, how to perform first, and scrolls', async ({ name, width, height, touch }) => {
    const a = await suite.open({ width, height, touch });
    if (touch) await a.page.tap('#help-button');
    else await a.page.keyboard.press('?');
    expect((await a.state()).help).toBe(true);
    const box = (await a.page.locator('#help').boundingBox())!;
    expect(inside(box, width, height), JSON.stringify(box)).toBe(true);
    const bg = await a.page.evaluate(() => getComputedStyle(document.getElementById('help')!).backgroundColor);
    expect(bg).toMatch(/^rgb\(/); // no alpha: opaque
    const text = (await a.page.textContent('#help'))!;
    expect(text.indexOf('The first minute')).toBeGreaterThan(-1);
    expect(text.indexOf('The first minute')).toBeLessThan(text.indexOf('Keys'));
    const body = a.page.locator('.help-body');
    const { scrollHeight, clientHeight } = await body.evaluate((el) => ({ scrollHeight: el.scrollHeight, clientHeight: el.clientHeight }));
    expect(scrollHeight).toBeGreaterThan(clientHeight);
    // each colour's meaning: beside its name on a desktop, under it (the whole width) on a phone
    const [dt, dd] = await a.page.evaluate(() => [...document.querySelectorAll('.help-cues dt, .help-cues dd')].slice(0, 2).map((e) => e.getBoundingClientRect().toJSON() as DOMRect));
    if (touch) expect(dd!.x === dt!.x && dd!.y >= dt!.y + dt!.height - 0.5, JSON.stringify({ dt, dd })).toBe(true);
    else expect(dd!.x, JSON.stringify({ dt, dd })).toBeGreaterThan(dt!.x + dt!.width);
    await a.page.screenshot({ path: screenshotPath(`first-minute-help-${name}.png`) });
    const b = (await body.boundingBox())!;
    if (touch) await touchDrag(a, { x: b.x + b.width / 2, y: b.y + b.height * 0.8 }, { x: b.x + b.width / 2, y: b.y + b.height * 0.2 }, 10);
    else {
      await a.page.mouse.move(b.x + b.width / 2, b.y + b.height / 2);
      await a.page.mouse.wheel(0, 400);
    }
    await a.page.waitForFunction(() => document.querySelector('.help-body')!.scrollTop > 50, undefined, { timeout: 5000 });
    // and it closes with its button
    await a.page.locator('.help-close').first().click();
    expect((await a.state()).help).toBe(false);
  });

  test.each([{ name: 'desktop', width: 1280, height: 720, touch: false }, { name: 'phone', ...PHONE }])('$name: the guide teaches in three steps done by performing, and does not come back', async ({ name, width, height, touch }) => {
    const a = await suite.open({ width, height, touch, firstVisit: true });
    await manualClock(a);
    let s = await frames(a, 3);
    expect(s.coach!.text).toMatch(touch ? /Touch the square and drag/ : /Move the pointer onto the ring/);
    // the status box speaks to a performer: no budget figures, nothing orange, the colours explained
    const hud = (await a.page.textContent('#hud'))!;
    expect(hud).toMatch(/luxo · hop/);
    expect(hud).toMatch(/tempo 1\/3×/);
    expect(hud).toMatch(/look-ahead 0\.35 s/);
    expect(hud).not.toMatch(/fps|gen |A 0|K \d|refresh|age /);
    expect(await a.page.locator('#hud .hud-warn:visible').count()).toBe(0);
    // the colours are explained once the first predictions are drawn (a loaded machine may take a few frames)
    await shows(a, '#legend', 'stays up');
    await cardUnderSquare(a, 1);
    await a.page.screenshot({ path: screenshotPath(`first-minute-1-${name}.png`) });
    const sq = s.inputSquare;
    const at = (u: number, v: number) => ({ x: sq.x + u * sq.size, y: sq.y + (1 - v) * sq.size });
    // 1: take hold
    if (touch) await touchDrag(a, at(0.5, 0.5), at(0.52, 0.5), 2);
    else await takeHold(a);
    s = await advance(a, { frames: 2 });
    expect(s.coach!.text).toMatch(/Up and down: crouch ↔ stretch/);
    await cardUnderSquare(a, 2);
    await a.page.screenshot({ path: screenshotPath(`first-minute-2-${name}.png`) });
    // 2: down and up, left and right
    if (touch) {
      const p = at(0.5, 0.5);
      const d = (dx: number, dy: number) => ({ x: p.x + dx * sq.size, y: p.y + dy * sq.size });
      await touchPath(a, [p, d(0, 0.3), d(0, -0.3), d(-0.2, 0), d(0.2, 0), p], () => advance(a, { seconds: 0.2 }));
    } else {
      for (const [u, v] of [[0.5, 0.15], [0.5, 0.85], [0.3, 0.5], [0.7, 0.5], [0.5, 0.5]]) {
        await moveToInput(a, u!, v!, 3);
        await advance(a, { seconds: 0.2 });
      }
    }
    s = await advance(a, { frames: 2 });
    expect(s.coach!.text).toMatch(/Hop: dip to the bottom/);
    await cardUnderSquare(a, 3);
    await a.page.screenshot({ path: screenshotPath(`first-minute-3-${name}.png`) });
    // 3: performing a while (8 s of frames holding the input; a finger holds it down) and the guide takes its leave
    if (touch) await touchPath(a, [p0(at), p0(at), p0(at)], () => advance(a, { frames: 4 * 60 + 5 }));
    else await advance(a, { frames: 8 * 60 + 10 });
    s = await frames(a, 2);
    expect(s.coach).toBeNull();
    // not again on the next visit
    const again = await open(suite.browser(), { context: a.context, firstVisit: true });
    try {
      expect((await frames(again, 3)).coach).toBeNull();
    } finally {
      await again.page.close();
    }
  });

  test('"Skip the guide" ends it; the help brings it back', async () => {
    const a = await suite.open({ firstVisit: true });
    expect((await frames(a, 2)).coach).not.toBeNull();
    await a.page.locator('.coach-skip').click();
    expect((await frames(a, 2)).coach).toBeNull();
    await a.page.keyboard.press('?');
    await a.page.locator('#help button', { hasText: 'guide again' }).click();
    expect((await frames(a, 2)).coach!.text).toMatch(/ring/);
  });

  test('on laptop and desktop screens the guide\'s card stands under the square, clear of its bottom labels, and over the bar', async () => {
    for (const [width, height] of [[1366, 768], [1440, 900], [1920, 1080]] as const) {
      const a = await suite.open({ width, height, firstVisit: true });
      await frames(a, 3);
      await cardUnderSquare(a, 1);
      if (width === 1366) await a.page.screenshot({ path: screenshotPath('first-minute-laptop-card.png') });
      // the last one the suite closes and checks; the others here
      if (width !== 1920) {
        await a.close();
        expect(a.problems).toEqual([]);
      }
    }
  });

  test('the panel opens with only the essentials, every control explains itself in words and fits; the player shows only what applies', async () => {
    const a = await suite.open();
    const visible = await a.page.locator('#panel :is(button, select, input):visible').count();
    expect(visible).toBeLessThanOrEqual(16);
    expect(await a.page.locator('#panel details[open]').count()).toBe(0);
    // with a mouse, the essentials' keys stand beside them (Space, R, Tab, [ ], wheel, S, ?, …)
    expect(await a.page.locator('#panel .pn-key:visible').count()).toBeGreaterThanOrEqual(8);
    // every control, folded or not, has a tooltip in words that screen readers also get
    const tips = await a.page.$$eval('#panel :is(button, select, input)', (els) =>
      els.filter((e) => !e.closest('summary')).map((e) => ({ what: e.textContent || e.id, tip: document.getElementById(e.getAttribute('aria-describedby') ?? '')?.textContent ?? '' })),
    );
    expect(tips.length).toBeGreaterThan(30);
    for (const t of tips) expect(t.tip.length, t.what).toBeGreaterThan(15);
    // hovering shows it
    await a.page.hover('#panel .pn-row:has(label:text("Tempo"))');
    await a.page.waitForSelector('#tip:not([hidden])', { timeout: 5000 });
    expect(await a.page.textContent('#tip')).toMatch(/how fast the world runs/i);
    // nothing is cut off: every label and button, and every list's longest choice, for every character
    await a.page.evaluate(() => document.querySelectorAll('#panel details').forEach((d) => ((d as HTMLDetailsElement).open = true)));
    for (const c of (await a.state()).characters) {
      await (await panelControl(a, 'Character')).selectOption(c);
      const cut = await a.page.$$eval('#panel :is(.pn-label, .pn-button, select)', (els) =>
        els
          .filter((e) => (e as HTMLElement).offsetParent !== null)
          .filter((e) => {
            if (!(e instanceof HTMLSelectElement)) return e.scrollWidth > e.clientWidth + 1;
            const ctx = document.createElement('canvas').getContext('2d')!;
            ctx.font = getComputedStyle(e).font;
            // the arrow and the padding take about 28 px
            return [...e.options].some((o) => ctx.measureText(o.text).width > e.clientWidth - 28);
          })
          .map((e) => (e instanceof HTMLSelectElement ? [...e.options].map((o) => o.text).join(' | ') : e.textContent)),
      );
      expect(cut, `cut off for ${c}`).toEqual([]);
    }
    // automatic control picks the pattern: the pattern list says so instead of showing another
    await a.page.keyboard.press('a');
    await until(a, (x) => x.pattern === 'line3h', 'automatic control on');
    const pattern = await panelControl(a, 'Sample pattern');
    expect(await pattern.isDisabled()).toBe(true);
    expect(await pattern.evaluate((s) => (s as HTMLSelectElement).selectedOptions[0]!.text)).toBe('three horizontal (automatic control)');
    await a.page.keyboard.press('a');
    // the player: what applies to playing, nothing of the performer's
    await panelButton(a, '(luxo)');
    await until(a, (x) => x.player !== null, 'the player');
    await frames(a, 2);
    expect(await a.page.locator('#panel button:visible', { hasText: 'Back to performing' }).count()).toBe(1);
    for (const label of ['Tempo', 'Mapping', 'Automatic control', 'Stiffness']) expect(await a.page.locator('#panel .pn-row:visible', { has: a.page.locator(`label:text-is("${label}")`) }).count(), label).toBe(0);
    await a.page.screenshot({ path: screenshotPath('first-minute-player-panel-desktop.png') });
  });

  test('phone: the panel is a closed drawer at load and never over the character; the bars fit 390 px; the square is under the thumb, by the character', async () => {
    const a = await suite.open(PHONE);
    let s = await frames(a, 3);
    expect(s.panel).toEqual({ open: false, drawer: true });
    expect(await a.page.locator('#panel').isVisible()).toBe(false);
    const char = s.characterBox!;
    expect(inside(char, 390, 844)).toBe(true);
    const sq = s.inputSquare;
    expect(sq.size).toBeGreaterThan(0.8 * 390);
    expect(sq.y - (char.y + char.height)).toBeLessThan(40);
    expect(sq.y + sq.size).toBeLessThan(844 - 56);
    for (const sel of ['#hud', '.top-left', '.bottom', '#timeline', '.panel-button']) {
      const b = (await a.page.locator(sel).boundingBox())!;
      expect(inside(b, 390, 844), `${sel} ${JSON.stringify(b)}`).toBe(true);
    }
    const spill = await a.page.$$eval('#timeline, #timeline *', (els) => els.filter((e) => e.scrollWidth > e.clientWidth + 1 && getComputedStyle(e).overflow !== 'visible').map((e) => e.id || e.className));
    expect(spill).toEqual([]);
    const hudBox = (await a.page.locator('#hud').boundingBox())!;
    expect(overlap(hudBox, (await a.page.locator('.panel-button').boundingBox())!)).toBe(0);
    await a.page.screenshot({ path: screenshotPath('first-minute-phone-live.png') });
    // the drawer opens under the stage, and the character stays clear of it
    await a.page.tap('#panel-button');
    s = await frames(a, 3);
    expect(s.panel.open).toBe(true);
    const panel = (await a.page.locator('#panel').boundingBox())!;
    expect(overlap(panel, s.characterBox!)).toBe(0);
    expect(inside(panel, 390, 844)).toBe(true);
    // on the short stage above it, the square and its top label stand under the status column,
    // which gives up the legend's lines for the settings' moment
    expect(await a.page.locator('#legend').isVisible()).toBe(false);
    // no key caps beside the controls on a touch screen
    expect(await a.page.locator('#panel .pn-key').count()).toBeGreaterThan(0);
    expect(await a.page.locator('#panel .pn-key:visible').count()).toBe(0);
    const column = (await a.page.locator('.top-left').boundingBox())!;
    expect(s.inputSquare.y, `the square ${JSON.stringify(s.inputSquare)} under the column ${JSON.stringify(column)}`).toBeGreaterThanOrEqual(column.y + column.height);
    expect(s.inputSquare.y + s.inputSquare.size).toBeLessThanOrEqual(panel.y);
    await a.page.screenshot({ path: screenshotPath('first-minute-phone-drawer.png') });
    // the player's bar fits too, its title whole
    await panelButton(a, 'Luxo backflip');
    await until(a, (x) => x.player !== null, 'the player');
    await a.page.tap('.pn-close');
    await frames(a, 3);
    const bar = (await a.page.locator('#player').boundingBox())!;
    expect(inside(bar, 390, 844)).toBe(true);
    expect(await a.page.locator('#player-title').evaluate((e) => e.scrollWidth <= e.clientWidth + 1)).toBe(true);
    await a.page.screenshot({ path: screenshotPath('first-minute-phone-player.png') });
  });

  test.each([640, 568])('a small phone (320 × %i): the status box and legend wrap to more lines, and every character stands whole under them, the square under it', async (height) => {
    const a = await suite.open({ width: 320, height, touch: true });
    for (const c of (await a.state()).characters) {
      await (await panelControl(a, 'Character')).selectOption(c);
      await a.page.tap('.pn-close');
      // the legend grows a line when the predictions first show a colour (the biped's "about to
      // fall"), and the next frame lays the stage out again: both read at one moment, frame by frame
      const where = () => {
        const box = window.glimpse!.state().characterBox;
        const bottom = document.querySelector('.top-left')!.getBoundingClientRect().bottom;
        return { clear: box !== null && box.y > bottom, box, bottom };
      };
      let w = await a.page.evaluate(where);
      for (let k = 0; k < 60 && !w.clear; k++) {
        await frames(a, 1);
        w = await a.page.evaluate(where);
      }
      expect(w.clear, `${c} under the status box and legend: ${JSON.stringify(w)}`).toBe(true);
      const s = await frames(a, 3);
      expect(s.panel.open).toBe(false);
      const char = s.characterBox!;
      expect(inside(char, 320, height), c).toBe(true);
      expect(s.inputSquare.y).toBeGreaterThan(char.y + char.height);
      // the square keeps 55 % of the width where the ground can go lower for the column, else what the ground leaves it
      expect(s.inputSquare.size).toBeGreaterThanOrEqual((height >= 640 ? 0.55 * 320 : 160) - 1);
      // the character stands smaller rather than under the column, but not tiny
      expect(char.height, c).toBeGreaterThan(0.1 * height);
      expect(overlap((await a.page.locator('#hud').boundingBox())!, (await a.page.locator('.panel-button').boundingBox())!), c).toBe(0);
      await a.page.screenshot({ path: screenshotPath(`first-minute-small-phone-${height}-${c}.png`) });
    }
  });

  test('a small phone (320 × 640), first visit: every character\'s every mapping says its directions in a card clear of the square\'s bottom labels', async () => {
    // the directions' step is the guide's longest, and its words are each mapping's own
    const a = await suite.open({ width: 320, height: 640, touch: true, firstVisit: true });
    let s = await frames(a, 3);
    for (const c of s.characters) {
      if (s.character !== c) {
        await (await panelControl(a, 'Character')).selectOption(c);
        await a.page.tap('.pn-close');
      }
      s = await frames(a, 3);
      expect(s.coach?.text, c).toMatch(/Touch the square and drag/);
      const sq = s.inputSquare;
      const mid = { x: sq.x + sq.size / 2, y: sq.y + sq.size / 2 };
      await touchDrag(a, mid, { x: mid.x + 4, y: mid.y }, 2);
      for (const m of s.mappings) {
        if ((await a.state()).mapping !== m) {
          await (await panelControl(a, 'Mapping')).selectOption(m);
          await a.page.tap('.pn-close');
        }
        const now = await frames(a, 2);
        expect(now.mapping).toBe(m);
        expect(now.coach?.text, `${c} ${m}`).toMatch(/^Up and down/);
        await cardUnderSquare(a, 2);
      }
    }
    await a.page.screenshot({ path: screenshotPath('first-minute-small-phone-directions.png') });
  });

  test('a phone (360 × 740), the input at rest: every character\'s direction labels stand inside the square, clear of every miniature drawn', async () => {
    // at the paper's 75 px spacing the cross's top and bottom figures stood on the up and down labels of a 270 px square
    const a = await suite.open({ width: 360, height: 740, touch: true });
    await manualClock(a);
    const labels = await watchCanvasTextBoxes(a);
    let s = await frames(a, 3);
    for (const c of s.characters) {
      if (s.character !== c) {
        await (await panelControl(a, 'Character')).selectOption(c);
        await a.page.tap('.pn-close');
      }
      s = await until(a, (t) => t.character === c && t.predictions.some((p) => p.drawn) && (t.alternates === null || t.alternates.predictions.some((p) => p.drawn)), `${c}'s predictions drawn`);
      await labels();
      s = await frames(a, 2);
      const words = /^(↑ |↓ |← )|( →)$/;
      const drawn = new Map((await labels()).filter((t) => words.test(t.text)).map((t) => [t.text, t]));
      const figures = [...s.predictions, ...(s.alternates?.predictions ?? [])].flatMap((p) => (p.box ? [{ x: p.box.x, y: p.box.y, width: p.box.w, height: p.box.h }] : []));
      const sq = s.inputSquare;
      expect([...drawn.keys()].length, `${c}: the four labels`).toBe(4);
      expect(figures.length, c).toBeGreaterThanOrEqual(5);
      for (const [text, box] of drawn) {
        expect(figures.filter((f) => overlap(f, box) > 0), `${c}: "${text}" at ${JSON.stringify(box)}`).toEqual([]);
        expect(box.x >= sq.x && box.x + box.width <= sq.x + sq.size && box.y >= sq.y && box.y + box.height <= sq.y + sq.size, `${c}: "${text}" inside the square`).toBe(true);
      }
      await a.page.screenshot({ path: screenshotPath(`first-minute-phone-labels-${c}.png`) });
    }
  });

  test.each([[844, 390], [667, 375]])('a phone held sideways (%i × %i), first visit: the panel starts closed, the character stands whole, clear of the status column and the guide\'s card, which keeps over the square', async (width, height) => {
    const a = await suite.open({ width, height, touch: true, firstVisit: true });
    const s = await frames(a, 3);
    expect(s.panel).toEqual({ open: false, drawer: false });
    expect(s.coach).not.toBeNull();
    const char = s.characterBox!;
    const sq = s.inputSquare;
    const card = (await a.page.locator('#coach').boundingBox())!;
    const column = (await a.page.locator('.top-left').boundingBox())!;
    expect(inside(char, width, height)).toBe(true);
    expect(overlap(char, card), `the card ${JSON.stringify(card)} over the character ${JSON.stringify(char)}`).toBe(0);
    expect(overlap(char, column), `the column ${JSON.stringify(column)} over the character ${JSON.stringify(char)}`).toBe(0);
    expect(overlap(column, { x: sq.x, y: sq.y, width: sq.size, height: sq.size }), 'the column over the square').toBe(0);
    expect(card.x).toBeGreaterThanOrEqual(Math.min(sq.x, sq.x + sq.size / 2 - 150) - 0.5);
    await a.page.screenshot({ path: screenshotPath(`first-minute-sideways-${width}.png`) });
    // the panel opens beside the stage all the same
    await a.page.tap('#panel-button');
    expect((await frames(a, 2)).panel.open).toBe(true);
  });

  test('a broken link: its note stands clear of the status box and the banner, the address bar forgets it, and it goes when a good recording opens', async () => {
    const a = await suite.open({ hash: '#r=not-a-recording' });
    const s = await until(a, (x) => x.notice !== null, 'the notice');
    expect(s.notice!.kind).toBe('error');
    expect(await a.page.evaluate(() => location.hash)).toBe('');
    await a.page.keyboard.press('Space'); // the banner shows too
    await frames(a, 2);
    const note = (await a.page.locator('#notice').boundingBox())!;
    for (const sel of ['#hud', '#banner', '#legend']) {
      const b = await a.page.locator(sel).boundingBox();
      if (b) expect(overlap(note, b), sel).toBe(0);
    }
    await a.page.keyboard.press('Space');
    await panelButton(a, '(luxo)');
    await until(a, (x) => x.player !== null && x.notice === null, 'the note gone with a good recording');
  });

  test('resets with no performance make no take; the timeline\'s Now reads as a word; a long player title is whole on a desktop', async () => {
    const a = await suite.open();
    await manualClock(a);
    for (let k = 0; k < 5; k++) {
      await advance(a, { seconds: 1 });
      await a.page.keyboard.press('r');
    }
    const s = await frames(a, 2);
    expect(s.recording.takes.map((t) => t.name)).toEqual(['take 1']);
    expect(await a.page.textContent('#timeline-now')).toBe('Now');
    await panelButton(a, 'Luxo backflip');
    await until(a, (x) => x.player !== null, 'the player');
    expect(await a.page.locator('#player-title').evaluate((e) => e.scrollWidth <= e.clientWidth + 1)).toBe(true);
  });
});
