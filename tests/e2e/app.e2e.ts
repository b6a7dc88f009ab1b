// The main screen in headless Chromium, against the production build: what a performer sees and
// what every control does, read back through window.glimpse and the canvas pixels.
import { describe, expect, test } from 'vitest';
import { advance, browserSuite, frames, inputReaches, manualClock, moveToInput, open, panelButton, panelControl, screenshotPath, shows, touchDrag, until, type App } from './browser';

// every test also insists the page logged no error and loaded every resource (see browserSuite)
const suite = browserSuite();
const start = suite.open;

/** Canvas facts read from its pixels. */
function inspectCanvas(a: App) {
  return a.page.evaluate(() => {
    const c = document.getElementById('stage') as HTMLCanvasElement;
    const px = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
    const w = c.width, h = c.height;
    // the backdrop only varies vertically, so a row's left-edge pixel is that row's background:
    // count pixels in the middle third that differ from it (the character, its wireframe)
    let drawn = 0;
    let light = 0;
    for (let y = 0; y < h; y++) {
      const r0 = px[y * w * 4], g0 = px[y * w * 4 + 1], b0 = px[y * w * 4 + 2];
      // the character's half of the stage (the input square stands in the other)
      for (let x = 0; x < Math.floor(w / 2); x++) {
        const i = (y * w + x) * 4;
        if (Math.abs(px[i] - r0) + Math.abs(px[i + 1] - g0) + Math.abs(px[i + 2] - b0) > 60) drawn++;
        if (px[i] > 200 && px[i + 1] > 200 && px[i + 2] > 190) light++;
      }
    }
    return { width: w, height: h, cssWidth: c.clientWidth, cssHeight: c.clientHeight, drawn, light };
  });
}

const maxDiff = (a: number[], b: number[]) => Math.max(...a.map((x, i) => Math.abs(x - b[i])));

describe('the main screen', () => {
  test('loads without console errors and starts running Luxo at tempo 1/3', async () => {
    const a = await start();
    const s = await a.state();
    expect(s).toMatchObject({ character: 'luxo', mapping: 'hop', mirror: false, paused: false, error: null });
    expect(s.tempo).toBeCloseTo(1 / 3, 9);
    expect(s.hash).toMatch(/^[0-9a-f]{16}$/);
    // served without COOP/COEP headers: no SharedArrayBuffer, and none needed
    expect(await a.page.evaluate(() => crossOriginIsolated)).toBe(false);
    // it runs (how fast in wall time is the browser bench's figure, not a test's)
    await until(a, (x) => x.time > s.time, 'simulated time to move on');
    expect(s.runningTempo).toBeLessThanOrEqual(s.tempo);
    // "tempo 1/3×", or on a machine too busy for the predictions "tempo 1/3 → 1/4 for the predictions"
    await shows(a, '#hud', 'tempo 1/3');
  });

  test('the canvas fills the stage beside the panel at device resolution and shows the lamp', async () => {
    const a = await start({ width: 1000, height: 640, deviceScaleFactor: 2 });
    await frames(a, 3);
    const c = await inspectCanvas(a);
    const panel = (await a.page.locator('#panel').boundingBox())!;
    expect(panel.x + panel.width).toBeCloseTo(1000, 0);
    expect([c.cssWidth, c.cssHeight]).toEqual([1000 - panel.width, 640]);
    expect([c.width, c.height]).toEqual([2 * (1000 - panel.width), 1280]);
    // the lamp covers well over 20,000 device pixels at this size; an empty backdrop covers none
    expect(c.drawn).toBeGreaterThan(20_000);
    expect(c.light).toBeGreaterThan(10_000);
    await a.page.setViewportSize({ width: 700, height: 500 });
    await frames(a, 3);
    const d = await inspectCanvas(a);
    const docked = (await a.page.locator('#panel').boundingBox())!;
    expect([d.width, d.height]).toEqual([2 * (700 - docked.width), 1000]);
  });

  test('the pointer over the play area sets (u, v), and the joints follow over time', async () => {
    const a = await start();
    await manualClock(a);
    const before = await a.state();
    await moveToInput(a, 0.1, 0.9, 5);
    await inputReaches(a, 0.1, 0.9);
    const later = await advance(a, { seconds: 0.3 });
    expect(maxDiff(later.jointAngles, before.jointAngles)).toBeGreaterThan(0.2);

    await moveToInput(a, 0.85, 0.15, 5);
    await inputReaches(a, 0.85, 0.15);
    expect(maxDiff((await advance(a, { seconds: 0.3 })).jointAngles, later.jointAngles)).toBeGreaterThan(0.2);

    // a flick just past the edge clamps there; further out, the clutch lets go and the input holds
    const sq = (await a.state()).inputSquare;
    await a.page.mouse.move(sq.x + sq.size + 20, sq.y + 0.15 * sq.size);
    await inputReaches(a, 1, 0.85);
    // on towards the panel, staying out of the square
    await a.page.mouse.move(sq.x + sq.size + 200, 20, { steps: 4 });
    await frames(a, 3);
    expect((await a.state()).input).toEqual({ u: 1, v: expect.closeTo(0.85, 2) });
    expect((await a.state()).clutch.grip).toBeNull();
  });

  test('touch (Pointer Events): a finger drags the input from where it is held; a tap moves nothing', async () => {
    const a = await start({ width: 900, height: 700, touch: true });
    const s = await a.state();
    const sq = s.inputSquare;
    await a.page.touchscreen.tap(sq.x + 0.25 * sq.size, sq.y + 0.7 * sq.size);
    await frames(a, 3);
    expect((await a.state()).input).toEqual(s.input);
    // a drag of a tenth of the square right and a fifth down, started anywhere
    await touchDrag(a, { x: sq.x + 40, y: sq.y + 40 }, { x: sq.x + 40 + 0.1 * sq.size, y: sq.y + 40 + 0.2 * sq.size });
    await inputReaches(a, s.input.u + 0.1, s.input.v - 0.2);
  });

  test('on a touch screen the banner names no key: a fall offers Start again, a pause Play, each a button a finger takes', async () => {
    const a = await start({ width: 390, height: 844, touch: true });
    await (await panelControl(a, 'Character')).selectOption('biped');
    await a.page.tap('.pn-close');
    const sq = (await a.state()).inputSquare;
    await touchDrag(a, { x: sq.x + 0.5 * sq.size, y: sq.y + 0.5 * sq.size }, { x: sq.x + 0.55 * sq.size, y: sq.y + 0.5 * sq.size }, 2);
    // leaning all the way forward for 4 s: the biped falls
    await a.page.evaluate(() => window.glimpse!.debug.holdInput(1, 1, 720));
    expect((await frames(a, 3)).failed).toBe(true);
    await shows(a, '#banner', 'Fallen');
    expect(await a.page.textContent('#banner')).not.toMatch(/press R/);
    await a.page.screenshot({ path: screenshotPath('glimpse-phone-fallen.png') });
    await a.page.tap('#banner .banner-action');
    const again = await until(a, (x) => !x.failed && x.steps < 60, 'started again');
    expect(again.character).toBe('biped');
    expect(await a.page.isVisible('#banner')).toBe(false);
    await a.page.keyboard.press('Space');
    await shows(a, '#banner', 'Paused');
    expect(await a.page.textContent('#banner')).not.toMatch(/Space/);
    await a.page.tap('#banner .banner-action');
    expect((await frames(a, 2)).paused).toBe(false);
    expect(await a.page.isVisible('#banner')).toBe(false);
  });

  test('Space pauses (time stops), . steps one frame, Space resumes', async () => {
    const a = await start();
    await a.page.keyboard.press('Space');
    const paused = await a.state();
    expect(paused.paused).toBe(true);
    await shows(a, '#banner', 'Paused');
    expect(await a.page.isVisible('#banner')).toBe(true);
    // frames go on, time does not
    expect((await frames(a, 20)).time).toBe(paused.time);

    await a.page.keyboard.press('.');
    const stepped = await a.state();
    expect(stepped.paused).toBe(true);
    expect(stepped.time - paused.time).toBeCloseTo(1 / 60, 3);

    await a.page.keyboard.press('Space');
    const resumed = await until(a, (x) => x.time > stepped.time + 0.03, 'time to move on again');
    expect(resumed.paused).toBe(false);
    expect(await a.page.isVisible('#banner')).toBe(false);
  });

  test('Tab mirrors the legs and never moves focus', async () => {
    const a = await start();
    await a.page.keyboard.press('c');
    const focus = () => a.page.evaluate(() => document.activeElement?.tagName);
    expect(await focus()).toBe('BODY');
    await a.page.keyboard.press('Tab');
    expect((await a.state()).mirror).toBe(true);
    expect(await focus()).toBe('BODY');
    await shows(a, '#hud', 'mirrored');
    await a.page.keyboard.press('Tab');
    expect((await a.state()).mirror).toBe(false);
    expect(await focus()).toBe('BODY');
    // the panel's checkbox does the same, and leaves Tab the mirror switch
    await panelButton(a, 'Mirror');
    expect((await a.state()).mirror).toBe(true);
    await a.page.keyboard.press('Tab');
    expect((await a.state()).mirror).toBe(false);
    expect(await focus()).toBe('BODY');
  });

  test('C switches character, 1–9 switch mapping', async () => {
    const a = await start();
    let s = await a.state();
    const names = s.characters;
    const next = (name: string) => names[(names.indexOf(name) + 1) % names.length];
    // C goes to the next character in state().characters order, whatever characters there are
    expect(names).toContain('luxo');
    expect(names).toContain('biped');
    let want = next(s.character);
    await a.page.keyboard.press('c');
    s = await a.state();
    expect(s.character).toBe(want);
    // on to the biped for the mapping keys
    for (let k = 0; k < names.length && s.character !== 'biped'; k++) {
      await a.page.keyboard.press('c');
      s = await a.state();
    }
    expect(s.character).toBe('biped');
    expect(s.mapping).toBe('squat');
    expect(s.jointAngles).toHaveLength(6);
    await shows(a, '#hud', 'biped · squat');
    await a.page.keyboard.press('2');
    expect((await a.state()).mapping).toBe('cossack');
    await a.page.keyboard.press('9'); // no ninth mapping: nothing happens
    expect((await a.state()).mapping).toBe('cossack');
    await a.page.keyboard.press('1');
    expect((await a.state()).mapping).toBe('squat');
    // and round: after as many presses as there are characters, back where it started
    const from = s.character;
    for (let k = 0; k < names.length; k++) {
      want = next((await a.state()).character);
      await a.page.keyboard.press('c');
      expect((await a.state()).character).toBe(want);
    }
    expect((await a.state()).character).toBe(from);
  });

  test('? shows the help, ? or Esc hides it', async () => {
    const a = await start();
    expect(await a.page.isVisible('#help')).toBe(false);
    await a.page.keyboard.press('?');
    expect(await a.page.isVisible('#help')).toBe(true);
    expect((await a.state()).help).toBe(true);
    const text = await a.page.textContent('#help');
    for (const k of ['Space', 'Tab', 'mirror', 'tempo', 'reset']) expect(text).toContain(k);
    await a.page.screenshot({ path: screenshotPath('glimpse-help.png') });
    await a.page.keyboard.press('Escape');
    expect(await a.page.isVisible('#help')).toBe(false);
    await a.page.keyboard.press('?');
    await a.page.keyboard.press('?');
    expect(await a.page.isVisible('#help')).toBe(false);
  });

  test('[ and ] change the tempo within 1/8 … 1, shown in the HUD; R resets', async () => {
    const a = await start();
    await a.page.keyboard.press(']');
    expect((await a.state()).tempo).toBeCloseTo(1 / 2, 9);
    await a.page.waitForFunction(() => document.getElementById('hud')!.textContent!.includes('tempo 1/2'), undefined, { timeout: 5000 });
    for (let k = 0; k < 10; k++) await a.page.keyboard.press('[');
    expect((await a.state()).tempo).toBeCloseTo(1 / 8, 9);
    for (let k = 0; k < 10; k++) await a.page.keyboard.press(']');
    expect((await a.state()).tempo).toBe(1);

    await until(a, (x) => x.time > 0.3, 'a third of a second simulated');
    await a.page.keyboard.press('r');
    const after = await a.state();
    expect(after.time).toBeLessThan(0.1);
    expect(after.tempo).toBe(1); // reset keeps settings
  });

  test('settings persist across a reload', async () => {
    const browser = suite.browser();
    const context = await browser.newContext({ viewport: { width: 1100, height: 700 } });
    const first = await open(browser, { context });
    await first.page.keyboard.press('c');
    await first.page.keyboard.press('2');
    await first.page.keyboard.press('[');
    await first.close();
    const second = await open(browser, { context });
    const s = await second.state();
    await second.close();
    await context.close();
    expect(first.problems).toEqual([]);
    expect(second.problems).toEqual([]);
    expect(s.character).toBe('biped');
    expect(s.mapping).toBe('cossack');
    expect(s.tempo).toBeCloseTo(1 / 4, 9);
  });

  test('screenshots: the lamp and the figure with their desired-pose wireframes', async () => {
    const a = await start();
    await manualClock(a);
    // settle, then ask for another pose: caught on its way there, wireframe and body differ
    await moveToInput(a, 0.55, 0.65, 8);
    await inputReaches(a, 0.55, 0.65);
    await advance(a, { seconds: 0.4 });
    await moveToInput(a, 0.3, 0.3, 4);
    await inputReaches(a, 0.3, 0.3);
    await advance(a, { seconds: 0.07 });
    await frames(a, 2);
    await a.page.screenshot({ path: screenshotPath('glimpse-luxo.png') });
    await a.page.keyboard.press('c');
    await advance(a, { seconds: 0.1 });
    await moveToInput(a, 0.6, 0.35, 4);
    await inputReaches(a, 0.6, 0.35);
    await advance(a, { seconds: 0.15 });
    await frames(a, 2);
    await a.page.screenshot({ path: screenshotPath('glimpse-biped.png') });
    const c = await inspectCanvas(a);
    expect(c.drawn).toBeGreaterThan(5_000);
  });
});
