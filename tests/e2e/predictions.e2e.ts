// Predictive feedback in the real page: real Workers running the real wasm, drawn by the real
// presenter, driven by the mouse, wheel, keys and touch a performer uses, read back through
// window.glimpse (state() for what is on screen, glimpse.debug for the test-only hooks).
import { describe, expect, test } from 'vitest';
import type { GlimpseState } from '../../web/ui/automation';
import { poolSize } from '../../web/workers/pool';
import { advance, browserSuite, frames, inputReaches, manualClock, moveToInput, open, panelControl, pause, screenshotPath, sleep, touchDrag, until, type App, settled } from './browser';

const suite = browserSuite();

/** The drawn entries' grid offsets (screen order: dy +1 is below), from their inputs, in spacings. */
function offsets(s: GlimpseState): [number, number][] {
  const c = s.predictions[0]!; // the centre comes first
  const k = s.inputSquare.size / s.spacing;
  return s.predictions.map((p) => [(p.u - c.u) * k, -(p.v - c.v) * k]);
}

function expectOffsets(s: GlimpseState, want: [number, number][]): void {
  const got = offsets(s);
  expect(got).toHaveLength(want.length);
  // inputs are quantised to k / 65535 (as the simulation receives them): two of them differ by at
  // most one quantum from their exact difference, in spacings that is size / spacing quanta
  const tolerance = (s.inputSquare.size / s.spacing / 65535) * 1.01;
  got.forEach(([dx, dy], i) => {
    expect(Math.abs(dx - want[i]![0]), `sample ${i} dx`).toBeLessThanOrEqual(tolerance);
    expect(Math.abs(dy - want[i]![1]), `sample ${i} dy`).toBeLessThanOrEqual(tolerance);
  });
  // nothing here fails at the default look-ahead, so every entry is drawn, each on its own input
  for (const p of s.predictions) {
    expect(p.drawn).toBe(true);
    expect(p.at!.x).toBeCloseTo(s.inputSquare.x + p.u * s.inputSquare.size, 6);
    expect(p.at!.y).toBeCloseTo(s.inputSquare.y + (1 - p.v) * s.inputSquare.size, 6);
  }
}

const CROSS5: [number, number][] = [[0, 0], [-1, 0], [1, 0], [0, -1], [0, 1]];
const LINE3H: [number, number][] = [[0, 0], [-1, 0], [1, 0]];
const GRID9: [number, number][] = [[0, 0], [-1, 0], [1, 0], [0, -1], [0, 1], [-1, -1], [1, -1], [-1, 1], [1, 1]];

/** Presses P until the pattern is `name`. */
async function choosePattern(a: App, name: string): Promise<void> {
  for (let k = 0; k < 8 && (await a.state()).pattern !== name; k++) await a.page.keyboard.press('p');
  expect((await a.state()).pattern).toBe(name);
}

/** Turns the wheel until the look-ahead is `seconds` (0.05 s a notch). */
async function chooseLookahead(a: App, seconds: number): Promise<void> {
  for (let k = 0; k < 30; k++) {
    const l = (await a.state()).lookahead;
    if (Math.abs(l - seconds) < 1e-9) return;
    await a.page.mouse.wheel(0, l < seconds ? -100 : 100);
    await sleep(10);
  }
  expect((await a.state()).lookahead).toBeCloseTo(seconds, 9);
}

/** Counts canvas pixels in a CSS-px box that differ from their row's left-edge background. */
function drawnPixels(a: App, box: { x: number; y: number; w: number; h: number }): Promise<number> {
  return a.page.evaluate((b) => {
    const c = document.getElementById('stage') as HTMLCanvasElement;
    const k = c.width / c.clientWidth;
    const px = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let y = Math.round(b.y * k); y < Math.round((b.y + b.h) * k); y++) {
      const r0 = px[y * c.width * 4]!, g0 = px[y * c.width * 4 + 1]!, b0 = px[y * c.width * 4 + 2]!;
      for (let x = Math.round(b.x * k); x < Math.round((b.x + b.w) * k); x++) {
        const i = (y * c.width + x) * 4;
        if (Math.abs(px[i]! - r0) + Math.abs(px[i + 1]! - g0) + Math.abs(px[i + 2]! - b0) > 60) n++;
      }
    }
    return n;
  }, box);
}

describe('predictions', () => {
  test('appear around the cursor in the chosen pattern at the chosen spacing, and the HUD shows the budget', async () => {
    const a = await suite.open();
    // the budget figures are behind the status box's "Performance figures" option
    await (await panelControl(a, 'Performance figures')).check();
    await manualClock(a);
    await moveToInput(a, 0.5, 0.5, 8);
    await inputReaches(a, 0.5, 0.5);
    await advance(a, { seconds: 0.3 }); // Luxo settles into the middle pose
    await pause(a);
    let s = await settled(a);
    expect(s).toMatchObject({ predictionsOn: true, pattern: 'cross5', spacing: 75, lookahead: 0.35, predictionAge: 1 });
    expectOffsets(s, CROSS5);
    expect(s.predictions.every((p) => p.generation === s.generation)).toBe(true);

    const hud = (await a.page.textContent('#hud'))!;
    // the pool's size is the page's (poolSize of its hardwareConcurrency), said in the HUD
    const cores = await a.page.evaluate(() => navigator.hardwareConcurrency);
    const workers = poolSize(cores);
    expect(hud).toContain(`predict cross5 ×5 · l 0.35 s · ${workers} worker${workers === 1 ? '' : 's'}`);
    expect(hud).toMatch(/A 0\.\d+ · K \d+\.\d ms · R 0\.00× · gen \d+\.\d ms/); // paused: the main simulation costs nothing
    // the HUD's running numbers refresh a few times a second
    await a.page.waitForFunction(() => document.getElementById('hud')!.textContent!.includes('age 1 frame'), undefined, { timeout: 2000 });
    // the budget's figures are measured (whether five samples of 0.35 s fit a frame on this
    // machine is the browser bench's figure, not a test's): here, that they are there and sane
    expect(s.budget).toMatchObject({ n: 5, l: 0.35, workers });
    expect(s.budget!.A).toBeGreaterThan(0);
    expect(s.budget!.A).toBeLessThan(0.05);
    expect(s.budget!.generationWall).toBeGreaterThan(0);

    await choosePattern(a, 'grid9');
    s = await settled(a, (x) => x.pattern === 'grid9');
    expectOffsets(s, GRID9);
    await choosePattern(a, 'line3h');
    s = await settled(a, (x) => x.predictions.length === 3);
    expectOffsets(s, LINE3H);
    // Shift+P goes back
    await a.page.keyboard.press('Shift+P');
    expect((await a.state()).pattern).toBe('grid9');
    // wider: = twice is 85 px
    await a.page.keyboard.press('=');
    await a.page.keyboard.press('=');
    s = await settled(a, (x) => x.spacing === 85 && x.predictions.length === 9);
    expect(s.spacing).toBe(85);
    expectOffsets(s, GRID9);
    await a.page.keyboard.press('-');
    s = await settled(a, (x) => x.spacing === 80 && x.predictions.length === 9);
    expectOffsets(s, GRID9);
    const help = (await a.page.textContent('#help'))!;
    for (const k of ['P  Shift+P', '-  =', 'mouse wheel']) expect(help).toContain(k);
  });

  test('paused, they keep following the pointer from the paused state; a still pointer asks nothing new', async () => {
    const a = await suite.open();
    await pause(a);
    const first = await settled(a);
    await moveToInput(a, 0.3, 0.6, 3);
    await inputReaches(a, 0.3, 0.6);
    const moved = await settled(a, (x) => Math.abs(x.predictions[0]!.u - 0.3) < 0.005);
    expect(moved.time).toBe(first.time);
    expect(moved.generation!).toBeGreaterThan(first.generation!);
    expect(Math.abs(moved.predictions[0]!.v - 0.6)).toBeLessThan(0.005);
    // nothing changes for thirty frames: the same generation stays up, none is issued
    const still = await frames(a, 30);
    expect(still.issuedGeneration).toBe(moved.issuedGeneration);
    expect(still.generation).toBe(moved.generation);
    expect(still.predictionAge).toBe(1);
  });

  test('the wheel sets the look-ahead, shown beside the pointer for about a second', async () => {
    const a = await suite.open();
    await pause(a);
    await settled(a);
    await a.page.mouse.wheel(0, -100); // one notch up: further ahead
    expect((await a.state()).lookahead).toBeCloseTo(0.4, 9);
    expect(await a.page.isVisible('#cursor-label')).toBe(true);
    expect(await a.page.textContent('#cursor-label')).toBe('look-ahead 0.40 s');
    expect((await a.state()).lookaheadLabel).toBe('look-ahead 0.40 s');
    // the label sits beside the pointer
    const box = (await a.page.locator('#cursor-label').boundingBox())!;
    const s0 = await a.state();
    const px = s0.inputSquare.x + s0.input.u * s0.inputSquare.size, py = s0.inputSquare.y + (1 - s0.input.v) * s0.inputSquare.size;
    expect(Math.hypot(box.x - px, box.y - py)).toBeLessThan(40);
    // the predictions are re-asked at the new look-ahead: 0.4 s is 72 steps of 1/180 s
    await settled(a, (x) => x.budget?.l === 0.4);
    const d = await a.page.evaluate(() => window.glimpse!.debug.prediction(0));
    expect(d!.verdict).not.toBe('failed');
    expect(d!.stepsTaken).toBe(72);
    await a.page.waitForSelector('#cursor-label', { state: 'hidden', timeout: 5000 });
    // clamped to 0.1 … 1.0 s
    for (let k = 0; k < 25; k++) await a.page.mouse.wheel(0, -100);
    expect((await a.state()).lookahead).toBe(1);
    for (let k = 0; k < 25; k++) await a.page.mouse.wheel(0, 100);
    expect((await a.state()).lookahead).toBe(0.1);
    expect(await a.page.textContent('#cursor-label')).toBe('look-ahead 0.10 s');
  });

  test('the real Worker\'s prediction is what the main simulation then does (final hash and poses)', async () => {
    const a = await suite.open();
    // Luxo mid-motion: crouched, then flicked up, paused on the way
    await manualClock(a);
    await moveToInput(a, 0.5, 0.1, 6);
    await inputReaches(a, 0.5, 0.1);
    await advance(a, { seconds: 0.4 });
    await moveToInput(a, 0.6, 0.9, 2);
    await inputReaches(a, 0.6, 0.9);
    await advance(a, { seconds: 0.05 });
    await pause(a);
    const check = async () => {
      const s = await settled(a);
      const n = s.predictions.length;
      for (let i = 0; i < n; i++) {
        const d = (await a.page.evaluate((k) => window.glimpse!.debug.prediction(k), i))!;
        expect(d.sourceHash).toBe((await a.state()).hash);
        // holding that input on the main simulation for the rollout's steps lands on its final state
        await a.page.evaluate(([u, v, steps]) => window.glimpse!.debug.holdInput(u!, v!, steps!), [d.u, d.v, d.stepsTaken]);
        const after = await a.state();
        expect(after.hash, `${s.character} sample ${i}`).toBe(d.hash);
        expect(after.steps).toBe(d.sourceSteps + d.stepsTaken);
        const poses = await a.page.evaluate(() => window.glimpse!.debug.mainPoses());
        expect(poses).toHaveLength(d.final.length);
        poses.forEach((x, k) => expect(Math.abs(x - d.final[k]!)).toBeLessThanOrEqual(1e-12));
        // the main state moved on: wait for the predictions from there before the next sample
        if (i + 1 < n) await settled(a, (x) => x.generation! > s.generation! && x.predictions.length > i + 1);
      }
    };
    await check();
    // the biped with a long look-ahead, where some rollouts fail early: equal at the failing step too
    await a.page.keyboard.press('c');
    await pause(a);
    await moveToInput(a, 0.25, 0.9, 3);
    await chooseLookahead(a, 1.0);
    const s = await settled(a, (x) => x.character === 'biped' && x.budget?.l === 1);
    expect(s.predictions.some((p) => p.failed)).toBe(true);
    // of the failing samples, the one that fails earliest (a sample may fall only at the end)
    const failing = s.predictions.map((p, k) => (p.failed ? k : -1)).filter((k) => k >= 0);
    const all = await a.page.evaluate((ks) => ks.map((k) => window.glimpse!.debug.prediction(k)!), failing);
    const d = all.reduce((x, y) => (y.stepsTaken < x.stepsTaken ? y : x));
    expect(d.verdict).toBe('failed');
    expect(d.stepsTaken).toBeLessThan(180);
    await a.page.evaluate(([u, v, steps]) => window.glimpse!.debug.holdInput(u!, v!, steps!), [d.u, d.v, d.stepsTaken]);
    const after = await a.state();
    expect(after.hash).toBe(d.hash);
    expect(after.failed).toBe(true);
  });

  test('a failing sample is culled; "show failed faint" draws it', async () => {
    const a = await suite.open();
    await a.page.keyboard.press('c');
    // paused while still standing (held at u = 0.25 the biped itself would soon fall)
    await pause(a);
    // leaning far back with a long look-ahead: the left neighbour falls
    await moveToInput(a, 0.25, 0.75, 3);
    await chooseLookahead(a, 1.0);
    let s = await settled(a, (x) => x.character === 'biped' && x.budget?.l === 1);
    const failed = s.predictions.filter((p) => p.failed);
    const standing = s.predictions.filter((p) => !p.failed);
    expect(failed.length).toBeGreaterThan(0);
    expect(standing.length).toBeGreaterThan(0);
    expect(failed.every((p) => !p.drawn && p.at === null)).toBe(true);
    expect(standing.every((p) => p.drawn)).toBe(true);
    // the failed sample farthest from the pointer: the pointer's own mark sits on the centre one
    const f = failed.reduce((x, y) => (Math.abs(y.u - 0.25) + Math.abs(y.v - 0.75) > Math.abs(x.u - 0.25) + Math.abs(x.v - 0.75) ? y : x));
    expect(Math.abs(f.u - 0.25) + Math.abs(f.v - 0.75)).toBeGreaterThan(0.05);
    const sq = s.inputSquare;
    const fx = sq.x + f.u * sq.size, fy = sq.y + (1 - f.v) * sq.size;
    // the box the miniature standing on the failed sample's point would cover: left of the point,
    // where the biped's Tab preview (right of it) leaves the ordinary one its half of the cell, and
    // inside the square (not on its dashed edge), and clear of the ✕ the culled sample leaves
    // at the middle of its cell (its own test is in verdict.e2e.ts)
    const top = Math.max(fy - 60, sq.y + 2);
    const box = { x: fx - 32, y: top, w: 23, h: fy + 4 - top };
    expect(await drawnPixels(a, box)).toBe(0);

    await (await panelControl(a, 'Show falls faintly')).click({ timeout: 5000 });
    await a.page.waitForFunction(() => window.glimpse!.state().predictions.some((p) => p.failed && p.drawn), undefined, { timeout: 5000 });
    s = await a.state();
    expect(s.predictions.filter((p) => p.failed).every((p) => p.drawn)).toBe(true);
    expect(await drawnPixels(a, box)).toBeGreaterThan(30);
    await a.page.screenshot({ path: screenshotPath('glimpse-predictions-failed.png') });
  });

  test('a worker killed mid-run is replaced and predictions resume', async () => {
    const a = await suite.open();
    await a.page.waitForFunction(() => window.glimpse!.state().generation !== null, undefined, { timeout: 5000 });
    const r = await a.page.evaluate(
      () =>
        new Promise<{ ms: number; killedWhileOut: boolean; killedGen: number }>((resolve, reject) => {
          const g = window.glimpse!;
          // in a frame callback, right after the app's own, with a generation out (a frame without
          // a simulation step asks nothing new, so look for one that did)
          let tries = 0;
          const kill = () => {
            const before = g.state();
            if (before.issuedGeneration <= (before.generation ?? 0) && ++tries < 120) return requestAnimationFrame(kill);
            const t0 = performance.now();
            if (!g.debug.killWorker(0, 'crash')) return reject(new Error('no worker to kill'));
            const poll = () => {
              const back = g.debug.answers().find((x) => x.issuedAt > t0 && x.accepted && x.errors === 0 && x.timeouts === 0);
              if (back) return resolve({ ms: back.answeredAt - t0, killedWhileOut: before.issuedGeneration > (before.generation ?? 0), killedGen: before.issuedGeneration });
              if (performance.now() - t0 > 20_000) return reject(new Error('no complete generation within 20 s of the kill'));
              requestAnimationFrame(poll);
            };
            requestAnimationFrame(poll);
          };
          requestAnimationFrame(kill);
        }),
    );
    // how soon is the browser bench's figure (npm run bench:browser), not a test's
    console.log(`[e2e] worker crashed mid-run: a complete generation was back ${r.ms.toFixed(1)} ms after the kill`);
    expect(r.killedWhileOut).toBe(true);
    // the generation that was out came back with the killed worker's samples errored: drawn for
    // the samples the other workers answered, not at all when it had the only worker
    const answers = await a.page.evaluate(() => window.glimpse!.debug.answers());
    const killed = answers.find((x) => x.generation === r.killedGen)!;
    const w = await a.page.evaluate(() => window.glimpse!.debug.workers());
    expect(killed.errors).toBeGreaterThan(0);
    if (w.poolSize === 1) expect(killed.ok).toBe(0);
    else expect(killed.ok).toBeGreaterThan(0);
    expect(killed.accepted).toBe(killed.ok > 0);
    expect(w).toMatchObject({ respawns: 1, crashes: 1 });
    expect(w.live).toBe(w.poolSize);
  });

  test('a worker that stops answering is timed out and replaced; the frames go on meanwhile', async () => {
    const a = await suite.open();
    await a.page.waitForFunction(() => window.glimpse!.state().generation !== null, undefined, { timeout: 5000 });
    const r = await a.page.evaluate(
      () =>
        new Promise<{ ms: number; frames: number; timeAdvanced: number }>((resolve, reject) => {
          const g = window.glimpse!;
          requestAnimationFrame(() => {
            const t0 = performance.now();
            const sim0 = g.state().time;
            let frames = 0;
            g.debug.killWorker(0, 'hang');
            const poll = () => {
              frames++;
              const back = g.debug.answers().find((x) => x.issuedAt > t0 && x.accepted && x.errors === 0 && x.timeouts === 0);
              if (back) return resolve({ ms: back.answeredAt - t0, frames, timeAdvanced: g.state().time - sim0 });
              if (performance.now() - t0 > 20_000) return reject(new Error('no complete generation within 20 s of the hang'));
              requestAnimationFrame(poll);
            };
            requestAnimationFrame(poll);
          });
        }),
    );
    console.log(`[e2e] worker hung: replaced, a complete generation back after ${r.ms.toFixed(1)} ms; ${r.frames} frames meanwhile`);
    // the pool's deadline is at least 250 ms (a lower bound, whatever the machine); then a fresh
    // worker starts and answers. The frames kept coming meanwhile (at what rate is the bench's)
    expect(r.ms).toBeGreaterThan(200);
    expect(r.frames).toBeGreaterThan(3);
    const w = await a.page.evaluate(() => window.glimpse!.debug.workers());
    expect(w).toMatchObject({ timeouts: 1, respawns: 1 });
    expect(w.live).toBe(w.poolSize);
  });

  test('no stale generation is ever drawn: drawn sets are whole, complete and in order', async () => {
    const a = await suite.open();
    // a busy few seconds: moving, switching patterns, a look-ahead change, a crash, a character switch
    const t0 = await a.page.evaluate(() => performance.now());
    for (let k = 0; k < 24; k++) {
      await moveToInput(a, 0.4 + 0.2 * Math.sin(k / 3), 0.45 + 0.15 * Math.cos(k / 4), 2);
      if (k % 6 === 2) await a.page.keyboard.press('p');
      if (k === 9) await a.page.mouse.wheel(0, -200);
      if (k === 12) await a.page.evaluate(() => window.glimpse!.debug.killWorker(0));
      if (k === 17) await a.page.keyboard.press('c');
      await sleep(90);
    }
    const { drawn, answers } = await a.page.evaluate(() => ({ drawn: window.glimpse!.debug.drawn(), answers: window.glimpse!.debug.answers() }));
    const frames = drawn.filter((d) => d.at >= t0);
    // (how many frames and generations a few seconds hold depends on the machine: a few of each)
    expect(frames.length).toBeGreaterThan(20);
    const complete = new Set(answers.filter((x) => x.accepted && !x.superseded).map((x) => x.generation));
    let last = 0;
    let shown = 0;
    for (const f of frames) {
      if (f.generation === null) {
        expect(f.generations).toEqual([]);
        continue;
      }
      shown++;
      expect(f.generation).toBeGreaterThanOrEqual(last);
      last = f.generation;
      expect(complete.has(f.generation)).toBe(true);
      expect(f.generations.every((g) => g === f.generation)).toBe(true);
    }
    expect(shown).toBeGreaterThan(frames.length / 2);
    // many generations went by, and the character switch dropped what was out
    expect(new Set(frames.map((f) => f.generation)).size).toBeGreaterThan(5);
    expect((await a.state()).character).toBe('biped');
  });

  test('over budget with adaptive tempo the tempo comes down and the drawn predictions stay within 2 frames; without it they refresh less often, visibly', async () => {
    const a = await suite.open();
    await (await panelControl(a, 'Performance figures')).check();
    await a.page.keyboard.press('c'); // the biped: the dearer rollouts
    await moveToInput(a, 0.5, 0.9, 3);
    // the paper's rejected baseline, a fixed grid over the whole square, at its densest: 9 × 9 = 81
    // rollouts of 1 s are several frames of work for the workers on any machine this runs on
    await choosePattern(a, 'fixed');
    // the slider's far end: 9 points a side
    await (await panelControl(a, 'Fixed grid size')).press('End');
    await moveToInput(a, 0.5, 0.9, 1); // straight back from the panel, not across the square's edge
    await chooseLookahead(a, 1.0);
    const t0 = await a.page.evaluate(() => performance.now());
    const lowered = await until(a, (x) => x.predictions.length === 81 && x.adaptiveTempo.running < x.tempo, 'the tempo lowered', 30_000, (x) => x.adaptiveTempo);
    expect(lowered.adaptiveTempo.behind).toBe('predictions');
    await a.page.waitForFunction(() => /tempo 1\/3 → 1\/\d+ for the predictions/.test(document.getElementById('hud')!.textContent!), undefined, { timeout: 5000 });
    // the generations take several frames (their age), yet on every frame drawn since the grid
    // went up, the state on screen was at most 2 frames (of the tempo chosen) past the set's state
    await sleep(1500);
    const drawn = (await a.page.evaluate(() => window.glimpse!.debug.drawn())).filter((d) => d.at >= t0 && d.lag !== null);
    expect(drawn.length).toBeGreaterThan(10);
    expect(Math.max(...drawn.map((d) => d.lag!))).toBeLessThanOrEqual(2);
    expect((await a.state()).refreshFrames!).toBeGreaterThanOrEqual(1.5);
    await a.page.screenshot({ path: screenshotPath('glimpse-predictions-adaptive.png') });

    // adaptive tempo off: the tempo chosen, and the predictions refresh less often, visibly
    await (await panelControl(a, 'Slow down to keep up')).click({ timeout: 5000 });
    await moveToInput(a, 0.5, 0.9, 1);
    const off = await until(a, (x) => !x.adaptiveTempo.on && x.adaptiveTempo.running === x.tempo, 'the tempo chosen again');
    expect(off.runningTempo).toBe(off.tempo);
    await a.page.waitForSelector('#hud .hud-warn', { timeout: 5000 });
    expect(await a.page.textContent('#hud .hud-warn')).toMatch(/refresh every \d+ frames · age \d+ frames?/);
    const t1 = await a.page.evaluate(() => performance.now());
    await until(a, (x) => x.predictionLag !== null && x.predictionLag.frames > 2, 'the drawn set more than 2 frames behind');
    expect((await a.page.evaluate(() => window.glimpse!.debug.drawn())).filter((d) => d.at >= t1).every((d) => d.tempo === off.tempo)).toBe(true);
    await a.page.screenshot({ path: screenshotPath('glimpse-predictions-degraded.png') });
    // back to the default pattern and look-ahead: fresh every frame, no warning
    await choosePattern(a, 'cross5');
    await chooseLookahead(a, 0.35);
    await a.page.waitForFunction(() => document.querySelector('#hud .hud-warn') === null, undefined, { timeout: 10_000 });
    await until(a, (x) => x.predictionAge === 1, 'fresh predictions');
  });

  test('predictions off hides them and persists; on again brings them back', async () => {
    const browser = suite.browser();
    const context = await browser.newContext({ viewport: { width: 1280, height: 720 } });
    const first = await open(browser, { context });
    await first.page.waitForFunction(() => window.glimpse!.state().predictions.length > 0, undefined, { timeout: 5000 });
    await (await panelControl(first, 'Show predictions')).click({ timeout: 5000 });
    await first.page.waitForFunction(() => window.glimpse!.state().predictions.length === 0, undefined, { timeout: 5000 });
    expect((await first.state()).predictionsOn).toBe(false);
    expect((await first.state()).generation).toBeNull();
    await first.page.waitForFunction(() => document.getElementById('hud')!.textContent!.includes('look-ahead off'), undefined, { timeout: 5000 });
    await first.close();
    const second = await open(browser, { context });
    const s = await frames(second, 10);
    expect(s.predictionsOn).toBe(false);
    expect(s.predictions).toEqual([]);
    await (await panelControl(second, 'Show predictions')).click({ timeout: 5000 });
    await second.page.waitForFunction(() => window.glimpse!.state().predictions.length > 0, undefined, { timeout: 5000 });
    await second.close();
    await context.close();
    expect(first.problems).toEqual([]);
    expect(second.problems).toEqual([]);
  });

  test('touch: a finger drags the input from wherever it touched, and the miniatures stand on their inputs', async () => {
    const a = await suite.open({ width: 900, height: 700, touch: true });
    const start = await a.state();
    const sq = start.inputSquare;
    // a finger near the square's lower right corner, dragged down a seventh of it and held there:
    // the input follows from where it was, and the finger stays clear of the samples it moves
    const from = { x: sq.x + 0.95 * sq.size, y: sq.y + 0.8 * sq.size };
    await touchDrag(a, from, { x: from.x, y: from.y + 0.15 * sq.size }, 8, false);
    await inputReaches(a, start.input.u, start.input.v - 0.15);
    await pause(a);
    const s = await settled(a, (x) => x.pointerType === 'touch' && x.clutch.grip === 'drag');
    expect(s.predictions.length).toBe(5);
    for (const p of s.predictions) {
      const ix = sq.x + p.u * sq.size, iy = sq.y + (1 - p.v) * sq.size;
      expect(p.drawn).toBe(true);
      // not lifted: nothing stands between a miniature and the input that produces it
      expect(p.at!.x).toBeCloseTo(ix, 6);
      expect(p.at!.y).toBeCloseTo(iy, 6);
      expect(p.box!.y + p.box!.h).toBeLessThanOrEqual(iy + 1e-6);
    }
    await a.page.screenshot({ path: screenshotPath('glimpse-predictions-touch.png') });
  });

  test('screenshots: predictions around the pointer for the lamp and the figure', async () => {
    const a = await suite.open();
    await manualClock(a);
    await moveToInput(a, 0.5, 0.55, 8);
    await inputReaches(a, 0.5, 0.55);
    await advance(a, { seconds: 0.33 });
    await moveToInput(a, 0.72, 0.7, 6);
    await inputReaches(a, 0.72, 0.7);
    await advance(a, { seconds: 0.17 });
    await until(a, (x) => x.predictionsCurrent && x.predictions.filter((p) => p.drawn).length >= 4, 'four miniatures drawn');
    await a.page.screenshot({ path: screenshotPath('glimpse-predictions-luxo.png') });
    await a.page.keyboard.press('c');
    await advance(a, { seconds: 0.1 });
    await moveToInput(a, 0.7, 0.88, 6);
    await inputReaches(a, 0.7, 0.88);
    await advance(a, { seconds: 0.23 });
    const biped = await until(a, (x) => x.predictionsCurrent && x.predictions.filter((p) => p.drawn).length >= 3, 'three miniatures drawn');
    expect(biped.character).toBe('biped');
    await a.page.screenshot({ path: screenshotPath('glimpse-predictions-biped.png') });
  });
});
