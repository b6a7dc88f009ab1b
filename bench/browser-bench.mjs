// npm run bench:browser — the app in headless Chromium (Debian's /usr/bin/chromium, driven by
// playwright-core) against the production build served by `vite preview` under the production CSP.
// For each character and prediction load, at tempo 1, a requestAnimationFrame sampler in the page
// records ~5 s of frames: frame time (rAF interval) p50/p95, prediction age, how often a fresh
// generation was drawn, the generation round trip, and the §3.4 budget with its headroom.
// One JSON line per measurement. Set up like a performer would: keys for tempo, character and
// pattern, the mouse wheel for the look-ahead. The mode-change previews (on by default; the biped's
// squat has them, Luxo has nothing to switch to) are measured on and off, the fixed 9 × 9 grid at
// 1 s with adaptive tempo on and off, the biped's default with the fall warning (the verdict
// horizon) off. Then the wall-clock figures the browser tests do not assert:
// automatic control's squat on the real clock (how fast it runs, how often it waits), a crashed and
// a hung worker's recovery, and what recording costs a frame in the page.
// BENCH_ONLY=frames,control,workers,recording picks some of them; BENCH_ONLY=pools measures the
// biped's default three times each on a page told it has 2 and 3 cores (the pool sizes itself by that).
import { createServer } from 'node:net';
import os from 'node:os';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { build, preview } from 'vite';
import { CSP } from '../scripts/csp.mjs';

const SECONDS = Number(process.env.BENCH_SECONDS ?? 5);
const WARMUP_MS = 1500;
const root = fileURLToPath(new URL('..', import.meta.url));
const configFile = `${root}/vite.config.ts`;

const LOADS = [
  { load: 'default', pattern: 'cross5', lookahead: 0.35 },
  { load: 'grid9x1s', pattern: 'grid9', lookahead: 1.0 },
];
// the paper's rejected baseline at its densest, over budget on any machine this runs on
const FIXED81 = { load: 'fixed81x1s', pattern: 'fixed', lookahead: 1.0, fixedSize: 9 };
const ONLY = new Set((process.env.BENCH_ONLY ?? 'frames,control,workers,recording').split(','));
// inputs each character holds steadily from a reset (standing, balanced) so the run measures
// predictions, not a fall — and far enough from the square's edges that no sample of a 3×3 pattern
// is dropped. The biped held from its start at (0.5, 0.8) tips over backwards in 1.6 s; at
// (0.6, 0.8) it stands (measured holding each input 8 s from the start)
const HOLD = { luxo: [0.5, 0.5], biped: [0.6, 0.8] };

function freePort() {
  return new Promise((resolve, reject) => {
    const srv = createServer();
    srv.once('error', reject);
    srv.listen(0, '127.0.0.1', () => {
      const { port } = srv.address();
      srv.close(() => resolve(port));
    });
  });
}

const machine = `${os.cpus()[0]?.model ?? 'cpu'} ×${os.cpus().length}`;
const q = (sorted, p) => sorted[Math.min(sorted.length - 1, Math.max(0, Math.ceil(p * sorted.length) - 1))];
const round = (x, d = 3) => (x === null || x === undefined || !Number.isFinite(x) ? x : Math.round(x * 10 ** d) / 10 ** d);

await build({ configFile, logLevel: 'warn' });
const port = await freePort();
const server = await preview({ configFile, logLevel: 'warn', preview: { host: '127.0.0.1', port, strictPort: true, open: false, headers: { 'Content-Security-Policy': CSP } } });
const url = `http://127.0.0.1:${port}/`;
const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--no-first-run'],
});
const browserVersion = browser.version();

async function measure(character, { load, pattern, lookahead, fixedSize }, previews = true, adaptive = true, warnWithin = undefined, cores = undefined) {
  // the machine's 1-minute load when the run starts: other work on a 2-core machine shows in the figures
  const loadavg = round(os.loadavg()[0], 2);
  const context = await browser.newContext({ viewport: { width: 1280, height: 720 }, deviceScaleFactor: 1 });
  // options as stored settings: clicking the panel would drag the pointer, and so the input, across the square
  const stored = { adaptiveTempo: adaptive, predictions: { modePreviews: previews, ...(fixedSize ? { fixedSize } : {}), ...(warnWithin !== undefined ? { warnWithin } : {}) } };
  await context.addInitScript((s) => localStorage.setItem('glimpse.settings.v1', JSON.stringify(s)), stored);
  // the pool sizes itself from navigator.hardwareConcurrency: a page told `cores` sizes it so
  if (cores !== undefined) await context.addInitScript((n) => Object.defineProperty(Navigator.prototype, 'hardwareConcurrency', { get: () => n }), cores);
  const page = await context.newPage();
  const problems = [];
  page.on('pageerror', (e) => problems.push(e.message));
  page.on('console', (m) => m.type() === 'error' && problems.push(m.text()));
  await page.goto(url);
  await page.waitForFunction(() => window.glimpse?.state().time > 0, undefined, { timeout: 20_000 });
  const state = () => page.evaluate(() => window.glimpse.state());
  const moveTo = async (u, v, steps = 1) => {
    const { inputSquare: sq } = await state();
    await page.mouse.move(sq.x + u * sq.size, sq.y + (1 - v) * sq.size, { steps });
  };
  const parked = (await state()).input;
  await moveTo(parked.u, parked.v);
  for (let k = 0; k < 8 && (await state()).tempo < 1; k++) await page.keyboard.press(']');
  for (let k = 0; k < 4 && (await state()).character !== character; k++) await page.keyboard.press('c');
  for (let k = 0; k < 8 && (await state()).pattern !== pattern; k++) await page.keyboard.press('p');
  for (let k = 0; k < 30; k++) {
    const l = (await state()).lookahead;
    if (Math.abs(l - lookahead) < 1e-9) break;
    await page.mouse.wheel(0, l < lookahead ? -100 : 100);
  }
  // the input held from a reset on, by a scripted performer (a mouse moved there would pass through
  // other inputs on the way, at moments that depend on the machine)
  const [u, v] = HOLD[character];
  await moveTo(u, v, 6);
  await page.evaluate(([u, v]) => window.glimpse.debug.perform(() => ({ u, v })), [u, v]);
  await page.keyboard.press('r');
  await page.waitForTimeout(WARMUP_MS);

  const s0 = await state();
  if (s0.character !== character || s0.pattern !== pattern || Math.abs(s0.lookahead - lookahead) > 1e-9 || s0.tempo !== 1) {
    throw new Error(`set-up failed: ${JSON.stringify({ character: s0.character, pattern: s0.pattern, lookahead: s0.lookahead, tempo: s0.tempo })}`);
  }
  const rec = await page.evaluate(
    (seconds) =>
      new Promise((resolve) => {
        const g = window.glimpse;
        const intervals = [], ages = [], lags = [];
        let last = null, fresh = 0, frames = 0, lastGen = null, altShown = 0, altFresh = 0, lastAlt = null, slowest = Infinity;
        const t0 = performance.now();
        const sim0 = g.state().time;
        const tick = (now) => {
          if (last !== null) intervals.push(now - last);
          last = now;
          const s = g.state();
          frames++;
          slowest = Math.min(slowest, s.runningTempo);
          if (s.predictionAge !== null) ages.push(s.predictionAge);
          if (s.predictionLag !== null) lags.push(s.predictionLag.frames);
          if (s.generation !== null && s.generation !== lastGen) fresh++;
          lastGen = s.generation;
          if (s.alternates && s.alternates.predictions.some((p) => p.drawn)) altShown++;
          const altGen = s.alternates?.generation ?? null;
          if (altGen !== null && altGen !== lastAlt) altFresh++;
          lastAlt = altGen;
          if (now - t0 < seconds * 1000) requestAnimationFrame(tick);
          else {
            const answers = g.debug.answers().filter((a) => a.issuedAt >= t0);
            const end = g.state();
            resolve({ intervals, ages, lags, fresh, frames, answers, end, workers: g.debug.workers(), altShown, altFresh, slowest, simPerWall: (end.time - sim0) / ((now - t0) / 1000) });
          }
        };
        requestAnimationFrame(tick);
      }),
    SECONDS,
  );
  await context.close();

  const iv = rec.intervals.slice().sort((a, b) => a - b);
  const ages = rec.ages.slice().sort((a, b) => a - b);
  const trips = rec.answers.filter((a) => a.accepted).map((a) => a.answeredAt - a.issuedAt).sort((a, b) => a - b);
  const b = rec.end.budget;
  const K = 1 / 60;
  // the workers' own time per generation (⌈n/W⌉ rollouts, each to the verdict horizon, at the
  // measured A) against the frame
  const workerMs = b ? b.perWorker * b.L * 1000 : null;
  return {
    bench: 'browser-frame',
    character,
    load,
    pattern,
    n: rec.end.predictions.length,
    lookahead,
    verdict_s: rec.end.verdictSeconds,
    tempo: rec.end.tempo,
    adaptive_tempo: adaptive,
    running_tempo_end: round(rec.end.runningTempo, 4),
    running_tempo_min: round(rec.slowest, 4),
    sim_s_per_wall_s: round(rec.simPerWall, 3),
    lag_frames_max: round(Math.max(...rec.lags), 2),
    failed: rec.end.failed,
    workers: rec.workers.poolSize,
    seconds: SECONDS,
    frames: rec.frames,
    frame_ms_p50: round(q(iv, 0.5), 2),
    frame_ms_p95: round(q(iv, 0.95), 2),
    frame_ms_max: round(iv[iv.length - 1], 2),
    frames_over_20ms: rec.intervals.filter((x) => x > 20).length,
    main_work_ms: round(rec.end.frame.workMs, 2),
    age_p50: q(ages, 0.5),
    age_p95: q(ages, 0.95),
    age_max: ages[ages.length - 1],
    fresh_set_per_frame: round(rec.fresh / rec.frames, 3),
    mode_previews: previews,
    previews_drawn_per_frame: round(rec.altShown / rec.frames, 3),
    previews_fresh_per_frame: round(rec.altFresh / rec.frames, 3),
    generations: rec.answers.length,
    roundtrip_ms_p50: round(q(trips, 0.5), 2),
    roundtrip_ms_p95: round(q(trips, 0.95), 2),
    A: round(b?.A ?? null, 6),
    worker_ms_per_generation: round(workerMs, 2),
    headroom_worker: round(workerMs ? (K * 1000) / workerMs : null, 2),
    headroom_roundtrip: round(trips.length ? (K * 1000) / q(trips, 0.5) : null, 2),
    refresh_every_frames: round(rec.end.refreshFrames, 2),
    respawns: rec.workers.respawns,
    timeouts: rec.workers.timeouts,
    problems,
    loadavg,
    machine,
    browser: browserVersion,
  };
}

/** A fresh page at 1280 × 720, ready (the loop has produced a frame), with the mouse parked on the input held. */
async function openPage() {
  const context = await browser.newContext({ viewport: { width: 1280, height: 720 }, deviceScaleFactor: 1 });
  const page = await context.newPage();
  const problems = [];
  page.on('pageerror', (e) => problems.push(e.message));
  page.on('console', (m) => m.type() === 'error' && problems.push(m.text()));
  await page.goto(url);
  await page.waitForFunction(() => window.glimpse?.state().time > 0, undefined, { timeout: 20_000 });
  const state = () => page.evaluate(() => window.glimpse.state());
  const { inputSquare: sq, input } = await state();
  await page.mouse.move(sq.x + input.u * sq.size, sq.y + (1 - input.v) * sq.size);
  return { context, page, problems, state };
}

// Automatic control on the real clock: the biped's scripted 0.5 Hz squat at tempo 1 with balance
// on, 10 s simulated. The simulation waits at a control point whose predictions are not back;
// adaptive tempo lowers the tempo when that happens often. How long it took, how often it waited.
async function control() {
  const loadavg = round(os.loadavg()[0], 2);
  const { context, page, problems, state } = await openPage();
  for (let k = 0; k < 8 && (await state()).tempo < 1; k++) await page.keyboard.press(']');
  for (let k = 0; k < 4 && (await state()).character !== 'biped'; k++) await page.keyboard.press('c');
  await page.keyboard.press('a');
  await page.evaluate(() => window.glimpse.debug.perform((t) => ({ u: 0.5, v: 0.5 + 0.5 * Math.cos(Math.PI * t) })));
  await page.keyboard.press('r');
  await page.evaluate(() => window.glimpse.debug.pauseAt(1800));
  const rec = await page.evaluate(
    () =>
      new Promise((resolve) => {
        const g = window.glimpse;
        const t0 = performance.now();
        let frames = 0, still = 0, lastSteps = g.state().steps, slowest = Infinity;
        const tick = () => {
          const s = g.state();
          frames++;
          if (s.steps === lastSteps && !s.paused) still++;
          lastSteps = s.steps;
          slowest = Math.min(slowest, s.runningTempo);
          if (s.paused || s.failed || performance.now() - t0 > 120_000) resolve({ wallS: (performance.now() - t0) / 1000, frames, still, slowest, end: s });
          else requestAnimationFrame(tick);
        };
        requestAnimationFrame(tick);
      }),
  );
  await context.close();
  return {
    bench: 'browser-control',
    task: 'biped squat 0.5 Hz, balance, tempo 1, 10 s simulated',
    reached_step: rec.end.steps,
    failed: rec.end.failed,
    wall_s: round(rec.wallS, 2),
    sim_s_per_wall_s: round(rec.end.time / rec.wallS, 3),
    frames: rec.frames,
    frames_waiting: rec.still,
    running_tempo_min: round(rec.slowest, 4),
    hash: rec.end.hash,
    problems,
    loadavg,
    machine,
    browser: browserVersion,
  };
}

// A worker crashed mid-generation, and one that stops answering: how long until a complete
// generation is back, and the frames meanwhile.
async function workers() {
  const out = [];
  for (const mode of ['crash', 'hang']) {
    const loadavg = round(os.loadavg()[0], 2);
    const { context, page, problems } = await openPage();
    await page.waitForFunction(() => window.glimpse.state().generation !== null, undefined, { timeout: 10_000 });
    const r = await page.evaluate(
      (mode) =>
        new Promise((resolve, reject) => {
          const g = window.glimpse;
          let tries = 0;
          const kill = () => {
            const before = g.state();
            // a frame with a generation out (a frame without a step asks nothing new)
            if (before.issuedGeneration <= (before.generation ?? 0) && ++tries < 120) return requestAnimationFrame(kill);
            const t0 = performance.now();
            const sim0 = before.time;
            let frames = 0;
            if (!g.debug.killWorker(0, mode)) return reject(new Error('no worker to kill'));
            const poll = () => {
              frames++;
              const back = g.debug.answers().find((x) => x.issuedAt > t0 && x.accepted && x.errors === 0 && x.timeouts === 0);
              if (back) return resolve({ ms: back.answeredAt - t0, frames, simAdvanced: g.state().time - sim0 });
              if (performance.now() - t0 > 20_000) return reject(new Error('no complete generation within 20 s'));
              requestAnimationFrame(poll);
            };
            requestAnimationFrame(poll);
          };
          requestAnimationFrame(kill);
        }),
      mode,
    );
    await context.close();
    out.push({ bench: 'browser-worker-recovery', mode, recovered_ms: round(r.ms, 1), frames_meanwhile: r.frames, fps_meanwhile: round(r.frames / (r.ms / 1000), 1), sim_s_meanwhile: round(r.simAdvanced, 3), problems, loadavg, machine, browser: browserVersion });
  }
  return out;
}

// What recording adds to a frame, measured in the page on a scratch Sim (20 000 frames).
async function recording() {
  const out = [];
  for (const character of ['luxo', 'biped']) {
    const loadavg = round(os.loadavg()[0], 2);
    const { context, page, state } = await openPage();
    for (let k = 0; k < 4 && (await state()).character !== character; k++) await page.keyboard.press('c');
    const b = await page.evaluate(() => window.glimpse.debug.recordingBench(20000));
    await context.close();
    out.push({ bench: 'browser-recording', character, frames: 20000, direct_us_per_frame: round(b.directUs, 2), recorded_us_per_frame: round(b.recordedUs, 2), overhead_us_per_frame: round(b.overheadUs, 2), loadavg, machine, browser: browserVersion });
  }
  return out;
}

try {
  if (ONLY.has('frames')) {
    for (const character of ['luxo', 'biped']) {
      for (const load of LOADS) {
        console.log(JSON.stringify(await measure(character, load)));
        // what the previews cost: the same run with them off (only the biped has any)
        if (character === 'biped') console.log(JSON.stringify(await measure(character, load, false)));
      }
    }
    // what the verdict horizon costs: the biped's default with the fall warning off
    console.log(JSON.stringify(await measure('biped', LOADS[0], true, true, 0)));
    // over budget: adaptive tempo on (the default) and off
    console.log(JSON.stringify(await measure('biped', FIXED81, true, true)));
    console.log(JSON.stringify(await measure('biped', FIXED81, true, false)));
  }
  // the biped's default on the pool sizes of 2 and 3 cores, alternately (BENCH_ONLY=pools)
  if (ONLY.has('pools')) {
    for (let round = 0; round < 3; round++) {
      for (const cores of [2, 3]) console.log(JSON.stringify({ reported_cores: cores, ...(await measure('biped', LOADS[0], true, true, undefined, cores)) }));
    }
  }
  if (ONLY.has('control')) console.log(JSON.stringify(await control()));
  if (ONLY.has('workers')) for (const line of await workers()) console.log(JSON.stringify(line));
  if (ONLY.has('recording')) for (const line of await recording()) console.log(JSON.stringify(line));
} finally {
  await browser.close();
  await server.close();
}
