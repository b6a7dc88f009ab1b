// A gamepad, scripted through navigator.getGamepads (an init script stands in for the browser's
// pads): its stick drives the input through its clutch, its buttons pause, reset, mirror, switch
// automatic control and the predictions, and the help lists them while it is connected.
import type { Browser, BrowserContext } from 'playwright-core';
import { describe, expect, test } from 'vitest';
import { advance, browserSuite, frames, manualClock, panelControl, screenshotPath, until, type App } from './browser';

const suite = browserSuite();
const PAD_ID = 'Scripted pad (STANDARD GAMEPAD Vendor: 0000 Product: 0000)';

/** A context whose pages see one standard pad, driven through window.__pad. */
async function padContext(browser: Browser, width: number, height: number): Promise<BrowserContext> {
  const context = await browser.newContext({ viewport: { width, height } });
  await context.addInitScript((id) => {
    const pad = {
      id,
      index: 0,
      connected: true,
      mapping: 'standard',
      timestamp: 0,
      axes: [0, 0, 0, 0],
      buttons: Array.from({ length: 17 }, () => ({ pressed: false, touched: false, value: 0 })),
    };
    Object.assign(window, { __pad: pad });
    Object.defineProperty(Navigator.prototype, 'getGamepads', { configurable: true, value: () => [pad, null, null, null] });
  }, PAD_ID);
  return context;
}

type Pad = { axes: number[]; buttons: { pressed: boolean; value: number }[] };

async function stick(a: App, x: number, y: number): Promise<void> {
  await a.page.evaluate(([x, y]) => ((window as unknown as { __pad: Pad }).__pad.axes = [x!, y!, 0, 0]), [x, y]);
}

/** A press and release of button `index`, each seen by the page's polling (a few frames each). */
async function press(a: App, index: number): Promise<void> {
  const set = (down: boolean) => a.page.evaluate(([i, d]) => Object.assign((window as unknown as { __pad: Pad }).__pad.buttons[i as number]!, { pressed: d, value: d ? 1 : 0 }), [index, down] as const);
  await set(true);
  await frames(a, 3);
  await set(false);
  await frames(a, 3);
}

const near = (x: number, y: number) => Math.abs(x - y) < 0.002;

describe('the gamepad', () => {
  test('the stick takes hold past the dead zone, glides to its place, drives the character and lets go at rest', async () => {
    const a = await suite.open({ context: await padContext(suite.browser(), 1280, 720) });
    const s0 = await until(a, (s) => s.gamepad.id === PAD_ID, 'the pad seen');
    expect(s0.gamepad.holding).toBe(false);
    // the mouse holds the input (the suite took hold); a stick resting off centre changes nothing
    await stick(a, 0.1, -0.05);
    const resting = await frames(a, 5);
    expect(resting.gamepad.holding).toBe(false);
    expect(resting.input).toEqual(s0.input);

    // past the dead zone: the pad has it, the mouse let go, the input arrives where the stick points
    // (0.9 of full tilt right: u = 0.5 + ((0.9 − 0.2) / 0.8) / 2)
    await stick(a, 0.9, 0);
    const right = await until(a, (s) => near(s.input.u, 0.9375) && near(s.input.v, 0.5), 'the input at the stick');
    expect(right.gamepad.holding).toBe(true);
    expect(right.clutch.grip).toBeNull();
    // the mouse only looks while the stick holds
    await a.page.mouse.move(right.clutch.at.x, right.clutch.at.y);
    await a.page.mouse.move(right.inputSquare.x + 5, right.inputSquare.y + 5, { steps: 4 });
    expect((await frames(a, 2)).input.u).toBeCloseTo(0.9375, 3);

    // the stick performs: full up stretches the lamp, and the recording has what it did
    await manualClock(a);
    // steps after the last input, so the stick's next one is an event of its own: inputs within one
    // step replace each other (a loaded machine can switch the clock before the real one stepped)
    await advance(a, { frames: 3 });
    const before = await a.state();
    await stick(a, 0, -1);
    await until(a, (s) => near(s.input.u, 0.5) && near(s.input.v, 1), 'the input at the top');
    const after = await advance(a, { frames: 30 });
    expect(after.steps).toBeGreaterThan(before.steps);
    expect(after.recording.events).toBeGreaterThan(before.recording.events);
    expect(after.hash).not.toBe(before.hash);

    // back at rest it lets go, and the input stays where the stick left it
    await stick(a, 0, 0);
    const rest = await until(a, (s) => !s.gamepad.holding, 'the stick letting go');
    expect(rest.input.u).toBeCloseTo(0.5, 3);
    expect(rest.input.v).toBeCloseTo(1, 3);
  });

  test('the buttons pause, reset, mirror, switch automatic control and the predictions', async () => {
    const a = await suite.open({ context: await padContext(suite.browser(), 1280, 720) });
    await until(a, (s) => s.gamepad.id === PAD_ID, 'the pad seen');
    // the biped: the character with a mirror and automatic control
    while ((await a.state()).character !== 'biped') await a.page.keyboard.press('c');
    await press(a, 0);
    expect((await a.state()).paused).toBe(true);
    await press(a, 0);
    expect((await a.state()).paused).toBe(false);
    await press(a, 2);
    expect((await a.state()).mirror).toBe(true);
    await press(a, 5);
    expect((await a.state()).predictionsOn).toBe(false);
    await press(a, 5);
    expect((await a.state()).predictionsOn).toBe(true);
    const auto = await panelControl(a, 'Automatic control');
    expect(await auto.inputValue()).toBe('off');
    await press(a, 3);
    expect(await auto.inputValue()).not.toBe('off');
    await press(a, 3);
    expect(await auto.inputValue()).toBe('off');
    // a reset starts again from the standing pose, step 0, unmirrored
    await manualClock(a);
    await advance(a, { frames: 30 });
    const before = await a.state();
    await press(a, 1);
    const reset = await a.state();
    expect(reset.mirror).toBe(false);
    expect(reset.steps).toBeLessThan(before.steps);
  });

  for (const [width, height] of [[1280, 720], [390, 844]] as const) {
    test(`the help says what the pad does while one is connected (${width} × ${height})`, async () => {
      const a = await suite.open({ context: await padContext(suite.browser(), width, height) });
      await until(a, (s) => s.gamepad.id === PAD_ID, 'the pad seen');
      await a.page.keyboard.press('?');
      await until(a, (s) => s.help, 'the help');
      const pad = a.page.locator('#help .help-pad');
      expect(await pad.textContent()).toContain('With the gamepad');
      expect(await pad.textContent()).toContain(PAD_ID);
      for (const what of ['left stick', 'pause / resume', 'reset the character', 'mirror the legs', 'automatic control on / off', 'predictions on / off']) expect(await pad.textContent()).toContain(what);
      await pad.scrollIntoViewIfNeeded();
      await a.page.screenshot({ path: screenshotPath(`glimpse-help-gamepad-${width}x${height}.png`) });
    });
  }

  test('without a pad the help has no gamepad section', async () => {
    const a = await suite.open();
    expect((await a.state()).gamepad).toEqual({ id: null, holding: false });
    await a.page.keyboard.press('?');
    await until(a, (s) => s.help, 'the help');
    expect(await a.page.locator('#help .help-pad').textContent()).toBe('');
  });
});
