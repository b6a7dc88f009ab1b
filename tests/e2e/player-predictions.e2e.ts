// The player shows the predictions the performer saw, recomputed: a gallery piece opened in the
// real page, played under the manual clock, paused; its miniatures are drawn around the recorded
// input (marked), re-asked when scrubbed, and each equals, to the rollout's state hash, the
// prediction the live screen computes at the same step of the same performance from the same
// input (the piece performed again in the live page by a scripted performer). Screenshots at
// 1280 × 720 and on a 390 × 844 touch screen.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, test } from 'vitest';
import { fromFragment, type Recording } from '../../web/core/recording';
import type { GlimpseState, PredictionDetail } from '../../web/ui/automation';
import { advance, browserSuite, frames, manualClock, panelButton, screenshotPath, shows, until, type App, performInputs, watchCanvasTextBoxes } from './browser';

const suite = browserSuite();

const GALLERY = fileURLToPath(new URL('../../public/gallery/', import.meta.url));
const index = JSON.parse(readFileSync(`${GALLERY}index.json`, 'utf8')) as { file: string; title: string; character: string }[];
const piece = index.find((e) => e.file === 'luxo-hop.link')!;
const link = readFileSync(`${GALLERY}${piece.file}`, 'utf8').trim();

/** A step between the piece's inputs, where the input is well inside the square (every sample kept). */
const STEP = 350;

const playerSet = (s: GlimpseState) => s.playerPredictions;

/** Where each drawn miniature stands relative to its input's point, rounded to 1e-6 px. */
function offsets(s: GlimpseState): { dx: number; dy: number }[] {
  const sq = s.inputSquare;
  const round = (x: number) => Math.round(x * 1e6) / 1e6 + 0;
  const out = s.playerPredictions!.predictions.filter((q) => q.drawn).map((q) => ({ dx: round(q.at!.x - (sq.x + q.u * sq.size)), dy: round(q.at!.y - (sq.y + (1 - q.v) * sq.size)) }));
  expect(out.length).toBeGreaterThan(0);
  return out;
}

/** Until the player's drawn set answers exactly its step now, with every sample drawn; the state then. */
function answered(a: App, step: number): Promise<GlimpseState> {
  return until(
    a,
    (s) => {
      const p = playerSet(s);
      return p !== null && p.step === step && p.current && p.sourceStep === step && p.predictions.length > 0 && p.predictions.every((q) => q.drawn || q.failed);
    },
    `the player's predictions at step ${step}`,
    20_000,
    (s) => ({ player: s.player, predictions: s.playerPredictions }),
  );
}

/** Every prediction of a drawn set in full (the rollout's hash among them), by debug hook. */
function details(a: App, n: number, hook: 'playerPrediction' | 'prediction'): Promise<PredictionDetail[]> {
  return a.page.evaluate(
    ([n, hook]) => Array.from({ length: n as number }, (_, k) => window.glimpse!.debug[hook as 'prediction'](k)!),
    [n, hook] as const,
  );
}

/** Presses Space until the player is (not) playing. */
async function playing(a: App, on: boolean): Promise<void> {
  if ((await a.state()).player!.playing !== on) await a.page.keyboard.press('Space');
  await until(a, (s) => s.player!.playing === on, on ? 'playing' : 'paused');
}

/** Plays the open piece to `step` under the manual clock, then pauses there. */
async function playTo(a: App, step: number): Promise<void> {
  await playing(a, true);
  const s = await advance(a, { steps: step - (await a.state()).player!.step });
  expect(s.player!.step).toBe(step);
  await playing(a, false);
}

describe("the player's predictions", () => {
  test('a gallery piece shows the predictions the performer saw at each step, equal to the live screen\'s, and re-asks when scrubbed', async () => {
    const a = await suite.open();
    await manualClock(a);
    await panelButton(a, `${piece.title} (${piece.character})`);
    const opened = await until(a, (s) => s.player !== null, 'the gallery piece');
    // focus off the panel's button, as a click anywhere else does: Space is then the player's
    await a.page.click('#player-title');
    // a recording opens on the real clock; the manual clock set now is the player's
    await manualClock(a);
    expect(opened.player).toMatchObject({ character: piece.character, step: 0, playing: false });
    // on by default, with the viewer's settings (a recording holds none)
    expect(opened.playerPredictions).toMatchObject({ on: true, settings: 'viewer', pattern: opened.pattern, spacing: opened.spacing, lookahead: opened.lookahead });
    expect(await a.page.isChecked('#player-predictions')).toBe(true);
    // paused at the start, a frozen moment is answered
    await answered(a, 0);

    await playTo(a, STEP);
    const paused = await answered(a, STEP);
    const p = paused.playerPredictions!;
    // the samples are the live screen's pattern around the recorded input, which is marked
    const sq = paused.inputSquare;
    expect(p.marker!.x).toBeCloseTo(sq.x + p.input.u * sq.size, 6);
    expect(p.marker!.y).toBeCloseTo(sq.y + (1 - p.input.v) * sq.size, 6);
    expect(p.predictions).toHaveLength(5); // cross5, well inside the square
    expect(p.predictions).toContainEqual(expect.objectContaining({ u: p.input.u, v: p.input.v }));
    // all of one generation, every miniature on its own input's point (the square is beside the
    // character: nothing moves the set off its inputs)
    for (const q of p.predictions) expect(q.generation).toBe(p.generation);
    for (const o of offsets(paused)) expect(o).toEqual({ dx: 0, dy: 0 });
    await frames(a, 2);
    await a.page.screenshot({ path: screenshotPath('glimpse-player-predictions.png') });
    const replayed = await details(a, p.predictions.length, 'playerPrediction');
    expect(replayed.every((d) => d.sourceSteps === STEP && d.sourceHash === p.sourceHash)).toBe(true);

    // scrubbing re-asks at the new step; a set from the step before is never drawn there
    await a.page.focus('#player-scrub');
    await a.page.keyboard.press('ArrowRight');
    const next = await answered(a, STEP + 1);
    expect(next.playerPredictions!.generation).toBeGreaterThan(p.generation!);
    expect(next.playerPredictions!.sourceHash).not.toBe(p.sourceHash);
    // (a change gives the keys back to the page: the slider is focused again)
    await a.page.focus('#player-scrub');
    await a.page.keyboard.press('ArrowLeft');
    const back = await answered(a, STEP);
    expect(back.playerPredictions!.sourceHash).toBe(p.sourceHash);
    expect((await details(a, back.playerPredictions!.predictions.length, 'playerPrediction')).map((d) => d.hash)).toEqual(replayed.map((d) => d.hash));

    // the legend says what the colours mean, as on the live screen
    expect(await a.page.textContent('#legend')).toMatch(/stays up/);
    // the toggle: off draws nothing (and the legend goes), on again answers the same moment
    await a.page.click('#player-predictions');
    await until(a, (s) => s.playerPredictions?.on === false, 'predictions off');
    // what is on screen is what the next frame drew
    const off = await frames(a, 2);
    expect(off.playerPredictions!.predictions).toEqual([]);
    expect(off.playerPredictions!.marker).toBeNull();
    expect(await a.page.isVisible('#legend')).toBe(false);
    await a.page.click('#player-predictions');
    await answered(a, STEP);
    await shows(a, '#legend', 'stays up');
    expect(await a.page.isVisible('#legend')).toBe(true);

    // the live screen, the same performance from a reset: the piece's inputs given by a scripted
    // performer at the steps they were recorded, the pointer off the stage
    const rec = await fromFragment(link, {});
    await a.page.keyboard.press('Escape');
    await until(a, (s) => s.mode === 'live', 'live mode');
    await a.page.keyboard.press('r');
    await until(a, (s) => s.steps === 0, 'a fresh take');
    await perform(a, rec, opened.player!.duration / opened.player!.endStep);
    const live = await advance(a, { steps: STEP });
    expect(live.steps).toBe(STEP);
    expect(live.hash).toBe(p.sourceHash);
    expect(live.input).toEqual(p.input);
    await a.page.keyboard.press('Space');
    const still = await until(
      a,
      (s) => s.paused && s.predictionsCurrent && s.predictions.length > 0,
      'the live predictions of the same moment',
      20_000,
      (s) => ({ steps: s.steps, paused: s.paused, current: s.predictionsCurrent, n: s.predictions.length }),
    );
    const computed = await details(a, still.predictions.length, 'prediction');
    expect(computed.every((d) => d.sourceSteps === STEP && d.sourceHash === p.sourceHash)).toBe(true);
    const key = (d: PredictionDetail) => `${d.u},${d.v}`;
    const hashes = (ds: PredictionDetail[]) => Object.fromEntries(ds.map((d) => [key(d), d.hash]));
    expect(hashes(replayed)).toEqual(hashes(computed));
    // distinct futures: the comparison is of something
    expect(new Set(replayed.map((d) => d.hash)).size).toBe(replayed.length);
  }, 90_000);

  test('on a phone (390 × 844, touch), a gallery piece\'s link shows its predictions, legible, beside the character', async () => {
    const a = await suite.open({ width: 390, height: 844, touch: true, hash: link });
    await until(a, (s) => s.player !== null, 'the piece');
    // opened straight into the player: no empty legend under the status box before anything is drawn
    const legend = a.page.locator('#legend');
    if (await legend.isVisible()) expect((await legend.textContent())!.trim()).not.toBe('');
    await manualClock(a);
    await playTo(a, STEP);
    const s = await answered(a, STEP);
    const p = s.playerPredictions!;
    expect(p.predictions.length).toBeGreaterThanOrEqual(3);
    await shows(a, '#legend', 'stays up');
    expect(await a.page.isVisible('#legend')).toBe(true);
    // not lifted 90 px for the finger (nobody's finger is on the square while a recording plays):
    // each stands by its input, moved at most a little to keep clear of the character's body
    for (const o of offsets(s)) expect(Math.hypot(o.dx, o.dy)).toBeLessThan(p.spacing / 2);
    for (const q of p.predictions.filter((x) => x.drawn)) {
      expect(q.at!.x).toBeGreaterThanOrEqual(0);
      expect(q.at!.x).toBeLessThanOrEqual(390);
      expect(q.at!.y).toBeGreaterThanOrEqual(0);
      expect(q.at!.y).toBeLessThanOrEqual(844);
    }
    // the square's edges say what each direction did in this mapping, as while performing, not u
    // and v, each where no miniature stands on it
    const drawn = await watchCanvasTextBoxes(a);
    const now = await frames(a, 2);
    const boxes = await drawn();
    const texts = boxes.map((b) => b.text);
    expect(texts).toEqual(expect.arrayContaining(['↑ stretch', '↓ crouch', '← lean back', 'lean forward →']));
    expect(texts).not.toContain('u →');
    const figures = now.playerPredictions!.predictions.flatMap((q) => (q.box ? [q.box] : []));
    expect(figures.length).toBeGreaterThanOrEqual(3);
    for (const b of boxes.filter((t) => ['↑ stretch', '↓ crouch', '← lean back', 'lean forward →'].includes(t.text))) {
      const on = figures.filter((f) => f.x < b.x + b.width && f.x + f.w > b.x && f.y < b.y + b.height && f.y + f.h > b.y);
      expect(on, `"${b.text}" at ${JSON.stringify(b)}`).toEqual([]);
    }
    await a.page.screenshot({ path: screenshotPath('glimpse-player-predictions-phone.png') });
  }, 60_000);

  test('in a small embed (480 × 300), the square\'s direction labels stand clear of the miniatures at the piece\'s start', async () => {
    // the 186 px square under a low frame's top: the up and down figures stood on "stretch" and "crouch"
    const a = await suite.open({ width: 480, height: 300, hash: `?embed${link}` });
    await until(a, (s) => s.player !== null, 'the piece');
    await manualClock(a);
    const s = await answered(a, 0);
    const drawn = await watchCanvasTextBoxes(a);
    await frames(a, 2);
    // the last frame's of each (the manual clock holds the replay still, so every frame draws the same)
    const labels = [...new Map((await drawn()).filter((t) => /^(↑ |↓ |← )|( →)$/.test(t.text)).map((t) => [t.text, t])).values()];
    expect(labels.length).toBe(4);
    const figures = s.playerPredictions!.predictions.flatMap((q) => (q.box ? [q.box] : []));
    expect(figures.length).toBeGreaterThanOrEqual(3);
    // up and down slide along their edges; the sides, in their corners, have only inwards to go, where the bottom figure stands in this frame
    for (const b of labels.filter((t) => /^(↑|↓) /.test(t.text))) {
      const on = figures.filter((f) => f.x < b.x + b.width && f.x + f.w > b.x && f.y < b.y + b.height && f.y + f.h > b.y);
      expect(on, `"${b.text}" at ${JSON.stringify(b)}`).toEqual([]);
    }
    const sq = s.inputSquare;
    for (const b of labels) expect(b.x >= sq.x && b.x + b.width <= sq.x + sq.size && b.y >= sq.y && b.y + b.height <= sq.y + sq.size, `"${b.text}" inside the square`).toBe(true);
    await a.page.screenshot({ path: screenshotPath('glimpse-embed-480x300-labels.png') });
  }, 60_000);
});

/** The piece's inputs by a scripted performer; it changes nothing else, and its inputs fall on control points (every 3 steps). */
async function perform(a: App, rec: Recording, dt: number): Promise<void> {
  expect(rec.events.every((e) => e.kind === 'input' && e.step % 3 === 0)).toBe(true);
  await performInputs(a, rec, dt);
}
