// Opening the app in Debian's Chromium, with every console error, page error, failed request and
// Content-Security-Policy violation collected so each test can insist there were none.
import { mkdirSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { chromium, type Browser, type BrowserContext, type Locator, type Page } from 'playwright-core';
import { afterAll, afterEach, beforeAll, expect, inject } from 'vitest';
import type { AdvanceRequest } from '../../web/core/manual-clock';
import type { Recording } from '../../web/core/recording/model';
import type { GlimpseState } from '../../web/ui/automation';

export const RESULTS_DIR = fileURLToPath(new URL('../../test-results/', import.meta.url));

export function launch(): Promise<Browser> {
  return chromium.launch({
    executablePath: '/usr/bin/chromium',
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--no-first-run'],
  });
}

export interface App {
  context: BrowserContext;
  page: Page;
  /** console errors, uncaught exceptions, failed or 4xx/5xx requests, in order */
  problems: string[];
  state(): Promise<GlimpseState>;
  close(): Promise<void>;
}

export interface OpenOptions {
  width?: number;
  height?: number;
  deviceScaleFactor?: number;
  /** a touch screen instead of a mouse */
  touch?: boolean;
  /** reuse a context (e.g. to test persistence across a reload) */
  context?: BrowserContext;
  /** opened at this fragment ("#r=…"): a shared link */
  hash?: string;
  /**
   * a first visit: the first-minute guide shows, and the mouse is left where it is (no hold
   * taken). By default a test opens the app as a returning performer: guide done, input held.
   */
  firstVisit?: boolean;
}

/** The shipped characters, for a returning performer who has seen every guide. */
const SHIPPED = ['luxo', 'biped', 'cat'];

export async function open(browser: Browser, opts: OpenOptions = {}): Promise<App> {
  const context =
    opts.context ??
    (await browser.newContext({
      viewport: { width: opts.width ?? 1280, height: opts.height ?? 720 },
      deviceScaleFactor: opts.deviceScaleFactor ?? 1,
      hasTouch: opts.touch ?? false,
      isMobile: opts.touch ?? false,
    }));
  const page = await context.newPage();
  const problems: string[] = [];
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push(`console.error: ${m.text()}`);
    // Chromium reports a blocked resource or script as a console message mentioning the policy
    else if (/Content.Security.Policy/i.test(m.text())) problems.push(`CSP: ${m.text()}`);
  });
  // every violation of the page's policy (the build's <meta http-equiv>), reported by the page itself
  await page.exposeFunction('__cspViolation', (v: string) => problems.push(`CSP violation: ${v}`));
  await page.addInitScript(() => {
    document.addEventListener('securitypolicyviolation', (e) => {
      void (window as unknown as { __cspViolation(v: string): void }).__cspViolation(`${e.effectiveDirective} blocked ${e.blockedURI || '(inline)'} at ${e.sourceFile}:${e.lineNumber}`);
    });
  });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => problems.push(`request failed: ${r.url()} ${r.failure()?.errorText ?? ''}`));
  page.on('response', (r) => {
    if (r.status() >= 400) problems.push(`HTTP ${r.status()}: ${r.url()}`);
  });
  if (!opts.firstVisit) {
    await page.addInitScript((coached) => {
      if (localStorage.getItem('glimpse.settings.v1') === null) localStorage.setItem('glimpse.settings.v1', JSON.stringify({ coached }));
    }, SHIPPED);
  }
  await page.goto(inject('baseURL') + (opts.hash ?? ''));
  // ready = the handle exists and the loop has produced a frame (of the live take, or of the player)
  await page.waitForFunction(
    () => {
      const s = window.glimpse?.state();
      return s !== undefined && (s.time > 0 || s.player !== null || s.notice !== null);
    },
    undefined,
    { timeout: 20_000 },
  );
  const app: App = {
    context,
    page,
    problems,
    state: () => page.evaluate(() => window.glimpse!.state()),
    close: () => (opts.context ? page.close() : context.close()),
  };
  // park the mouse on the input the character already holds: a later gesture then starts from
  // there, not from the page corner (dragging through the square's corner would fling Luxo)
  const { input } = await app.state();
  if (!opts.hash && !opts.firstVisit) await moveToInput(app, input.u, input.v);
  return app;
}

/** Waits for the input (u, v) to reach the simulation (pointer moves apply at the next frame). */
export async function inputReaches(app: App, u: number, v: number): Promise<void> {
  await app.page.waitForFunction(
    ([u, v]) => {
      const i = window.glimpse!.state().input;
      return Math.abs(i.u - u) < 0.005 && Math.abs(i.v - v) < 0.005;
    },
    [u, v] as const,
    { timeout: 5000 },
  );
}

/** Takes hold of the input with the mouse, as a performer does: onto the ring where the clutch holds it. */
export async function takeHold(app: App): Promise<void> {
  const { clutch } = await app.state();
  if (clutch.grip !== null) return;
  await app.page.mouse.move(clutch.at.x, clutch.at.y);
  await until(app, (s) => s.clutch.grip !== null, `the clutch to take hold at ${JSON.stringify(clutch.at)}`, 5000, (s) => ({ clutch: s.clutch, square: s.inputSquare, mode: s.mode, editor: s.editor.open }));
}

/** Moves the mouse to input (u, v) of the app's input square, taking hold first. */
export async function moveToInput(app: App, u: number, v: number, steps = 1): Promise<void> {
  await takeHold(app);
  const { inputSquare: sq } = await app.state();
  await app.page.mouse.move(sq.x + u * sq.size, sq.y + (1 - v) * sq.size, { steps });
}

/**
 * The hooks every browser test file needs: one Chromium for the file, and after each test the app
 * it opened is closed and must have logged no console error, page error or failed request.
 */
export function browserSuite(): { browser(): Browser; open(opts?: OpenOptions): Promise<App> } {
  let browser: Browser | undefined;
  let current: App | null = null;
  beforeAll(async () => {
    browser = await launch();
  });
  afterAll(async () => {
    await browser?.close();
  });
  afterEach(async () => {
    const a = current;
    current = null;
    if (a) {
      await a.close();
      expect(a.problems).toEqual([]);
    }
  });
  return {
    browser: () => browser!,
    open: async (opts) => (current = await open(browser!, opts)),
  };
}

/**
 * Real-time wait, for what takes real time and asserts nothing about it (a gesture's pace, a
 * screenshot's moment). Outcomes are asserted under the manual clock instead.
 */
export const sleep = (ms: number) => new Promise((r) => setTimeout(r, ms));

/** From now on simulated time moves only through advance(): the same steps on any machine. */
export async function manualClock(a: App): Promise<void> {
  await a.page.evaluate(() => window.glimpse!.debug.clock('manual'));
}

/** Under the manual clock: advances simulated time (waiting for automatic control's predictions); the state after. */
export function advance(a: App, req: AdvanceRequest): Promise<GlimpseState> {
  return a.page.evaluate(async (r) => {
    await window.glimpse!.debug.advance(r);
    return window.glimpse!.state();
  }, req);
}

/**
 * Until the element's text contains `text` (the HUD and the timeline redraw on the next frame,
 * their running numbers a few times a second).
 */
export async function shows(a: App, selector: string, text: string, timeout = 10_000): Promise<void> {
  await a.page.waitForFunction(([sel, t]) => (document.querySelector(sel!)?.textContent ?? '').includes(t!), [selector, text] as const, { timeout });
}

/** Waits for `n` animation frames of the page (so what was just done is drawn); the state then. */
export function frames(a: App, n = 2): Promise<GlimpseState> {
  return a.page.evaluate(
    (n) =>
      new Promise<GlimpseState>((resolve) => {
        let left = n;
        const tick = () => (--left <= 0 ? resolve(window.glimpse!.state()) : requestAnimationFrame(tick));
        requestAnimationFrame(tick);
      }),
    n,
  );
}

export function screenshotPath(name: string): string {
  mkdirSync(RESULTS_DIR, { recursive: true });
  return `${RESULTS_DIR}${name}`;
}

/**
 * Until state() satisfies `ok`; on timeout, throws with `detail` of the last state (by default a
 * summary of the mode, the player, the notice and the take).
 */
export async function until(
  a: App,
  ok: (s: GlimpseState) => boolean,
  what: string,
  ms = 8000,
  detail: (s: GlimpseState) => unknown = (s) => ({ mode: s.mode, player: s.player, notice: s.notice, recording: { ...s.recording, takes: s.recording.takes.length } }),
): Promise<GlimpseState> {
  const deadline = Date.now() + ms;
  for (;;) {
    const s = await a.state();
    if (ok(s)) return s;
    if (Date.now() > deadline) throw new Error(`timed out waiting for ${what}: ${JSON.stringify(detail(s))}`);
    await sleep(30);
  }
}

/** Presses ] until the tempo is 1 (real time). */
export async function tempoOne(a: App): Promise<void> {
  for (let k = 0; k < 8 && (await a.state()).tempo < 1; k++) await a.page.keyboard.press(']');
  expect((await a.state()).tempo).toBe(1);
}

/** Space, unless already paused. */
export async function pause(a: App): Promise<void> {
  if (!(await a.state()).paused) await a.page.keyboard.press('Space');
  expect((await a.state()).paused).toBe(true);
}

/** The player of a page opened at a link, played to the end at 4×: its final state. */
export async function playToEnd(b: App): Promise<GlimpseState> {
  await b.page.selectOption('#player-speed', '4');
  await b.page.click('#player-play');
  return until(b, (s) => s.player?.verdict !== null && s.player?.verdict !== undefined, 'the end of the replay', 20_000);
}

/** Opens the settings panel (a closed drawer, a hidden dock) and the folded section holding `target`. */
export async function reveal(a: App, target: Locator): Promise<Locator> {
  await a.page.evaluate(() => {
    if (document.getElementById('app')!.dataset.panel === 'closed') document.getElementById('panel-button')!.click();
  });
  await target.first().evaluate((el) => {
    const d = el.closest('details');
    if (d && !d.open) d.open = true;
  });
  return target.first();
}

/**
 * Watches the texts the page draws on its canvases from now on: returns a function that gives
 * those drawn since it was last called (the first call: since the watch began), for checking
 * what a canvas says.
 */
export async function watchCanvasTexts(a: App): Promise<() => Promise<string[]>> {
  const boxes = await watchCanvasTextBoxes(a);
  return async () => [...new Set((await boxes()).map((b) => b.text))];
}

/**
 * Starts recording where each text is filled on the canvas: a call of the returned function gives
 * the texts filled since the last call, each with its ink's box in CSS px of the page (from the
 * context's own measure, alignment, baseline and transform).
 */
export async function watchCanvasTextBoxes(a: App): Promise<() => Promise<{ text: string; x: number; y: number; width: number; height: number }[]>> {
  type Drawn = { text: string; x: number; y: number; width: number; height: number };
  type Watched = Window & { drawnTextBoxes?: () => Drawn[] };
  await a.page.evaluate(() => {
    let seen: Drawn[] = [];
    const fill = CanvasRenderingContext2D.prototype.fillText;
    CanvasRenderingContext2D.prototype.fillText = function (this: CanvasRenderingContext2D, text: string, x: number, y: number, w?: number) {
      const m = this.measureText(text);
      const t = this.getTransform();
      const page = this.canvas.getBoundingClientRect();
      const css = page.width / this.canvas.width;
      const [x0, x1, y0, y1] = [x - m.actualBoundingBoxLeft, x + m.actualBoundingBoxRight, y - m.actualBoundingBoxAscent, y + m.actualBoundingBoxDescent];
      seen.push({ text, x: page.x + (t.a * x0 + t.e) * css, y: page.y + (t.d * y0 + t.f) * css, width: t.a * (x1 - x0) * css, height: t.d * (y1 - y0) * css });
      return w === undefined ? fill.call(this, text, x, y) : fill.call(this, text, x, y, w);
    };
    (window as Watched).drawnTextBoxes = () => {
      const out = seen;
      seen = [];
      return out;
    };
  });
  return () => a.page.evaluate(() => (window as Watched).drawnTextBoxes!());
}

/** Clicks the settings panel's button labelled `name`, opening the panel and its section if need be. */
export async function panelButton(a: App, name: string): Promise<void> {
  // the part of the panel for what is on screen (performing, or the player)
  await (await reveal(a, a.page.locator('#panel .pn-part:not([hidden]) button', { hasText: name }))).click();
}

/** The settings panel's control (input or select) in the row labelled `label`, revealed. */
export async function panelControl(a: App, label: string): Promise<Locator> {
  return reveal(a, a.page.locator('#panel .pn-part:not([hidden]) .pn-row', { has: a.page.locator('label', { hasText: label }) }).locator('input, select'));
}

/**
 * A finger down at the first point, through the others, lifted at the last, as a touch screen
 * sends it (CDP touch events); `between` runs after each move (e.g. advancing simulated time).
 */
export async function touchPath(a: App, points: readonly { x: number; y: number }[], between?: () => Promise<unknown>, lift = true): Promise<void> {
  const cdp = await a.context.newCDPSession(a.page);
  const at = (p: { x: number; y: number }) => [{ x: p.x, y: p.y, id: 1, radiusX: 4, radiusY: 4, force: 1 }];
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: at(points[0]!) });
  for (const p of points.slice(1)) {
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: at(p) });
    await between?.();
  }
  if (lift) await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
  await cdp.detach();
}

/** A finger's straight drag from `from` to `to` in `steps` moves; `lift` false leaves it down. */
export function touchDrag(a: App, from: { x: number; y: number }, to: { x: number; y: number }, steps = 8, lift = true): Promise<void> {
  return touchPath(a, Array.from({ length: steps + 1 }, (_, k) => ({ x: from.x + (k / steps) * (to.x - from.x), y: from.y + (k / steps) * (to.y - from.y) })), undefined, lift);
}

/**
 * A recording's inputs given back by a scripted performer: at each control point, the input in
 * force at that step of the recording (`dt` the step). The live performance is the recording's
 * exactly when its inputs all fall on control points.
 */
export async function performInputs(a: App, rec: Pick<Recording, 'events' | 'startInput'>, dt: number): Promise<void> {
  const inputs = rec.events.flatMap((e) => (e.kind === 'input' ? [{ step: e.step, u: e.u, v: e.v }] : []));
  await a.page.evaluate(
    ([inputs, start, dt]) => {
      window.glimpse!.debug.perform((t) => {
        const step = Math.round(t / dt);
        let now = start;
        for (const e of inputs) if (e.step <= step) now = e;
        return { u: now.u, v: now.v };
      });
    },
    [inputs, rec.startInput, dt] as const,
  );
}

/** Until the element's text is exactly `text` (the page redraws it at its next frame); fails with what it shows. */
export async function textIs(a: App, selector: string, text: string, timeout = 10_000): Promise<void> {
  try {
    await a.page.waitForFunction(([sel, t]) => document.querySelector(sel!)?.textContent === t, [selector, text] as const, { timeout });
  } catch {
    expect(await a.page.textContent(selector)).toBe(text);
  }
}

/** Until the drawn set answers exactly the current question (paused, pointer still): returns the state. */
export async function settled(a: App, extra: (s: GlimpseState) => boolean = () => true): Promise<GlimpseState> {
  const deadline = Date.now() + 8000;
  for (;;) {
    // two frames on from whatever the test just did (a key, a wheel turn), so the frame's question includes it
    const s = await a.page.evaluate(() => new Promise<GlimpseState>((resolve) => requestAnimationFrame(() => requestAnimationFrame(() => resolve(window.glimpse!.state())))));
    if (s.predictionsCurrent && s.generation === s.issuedGeneration && s.predictions.length > 0 && extra(s)) return s;
    if (Date.now() > deadline) throw new Error(`predictions never settled: ${JSON.stringify({ gen: s.generation, issued: s.issuedGeneration, current: s.predictionsCurrent, n: s.predictions.length, pattern: s.pattern, l: s.lookahead })}`);
  }
}
