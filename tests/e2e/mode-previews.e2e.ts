// Mode-change previews in the real page (paper §5.2): on a mapping with a mirror (the biped's
// squat), a second, dimmer set shows what pressing Tab now would give, beside the ordinary set and
// marked with its key; pressing Tab and holding a sample's input then lands exactly on that
// sample's preview (the oracle check of the ordinary predictions, for the other mode). A setting
// turns them off; a character with nothing to switch to shows none.
import { describe, expect, test } from 'vitest';
import type { GlimpseState } from '../../web/ui/automation';
import { browserSuite, frames, moveToInput, panelControl, pause, screenshotPath, touchDrag, until, watchCanvasTextBoxes, watchCanvasTexts, type App } from './browser';

const suite = browserSuite();

/** Until both sets answer exactly this paused state and pointer: returns the state. */
async function bothSettled(a: App, extra: (s: GlimpseState) => boolean = () => true): Promise<GlimpseState> {
  return until(
    a,
    (s) => s.predictionsCurrent && s.generation === s.issuedGeneration && s.predictions.length === 5 && s.alternates !== null && s.alternates.current && s.alternates.predictions.length === 5 && extra(s),
    'both prediction sets for this state',
    10_000,
    (s) => ({ current: s.predictionsCurrent, n: s.predictions.length, alternates: s.alternates && { ...s.alternates, predictions: s.alternates.predictions.length } }),
  );
}

async function biped(a: App): Promise<void> {
  await a.page.keyboard.press('c');
  await until(a, (s) => s.character === 'biped', 'the biped');
}

describe('mode-change previews', () => {
  test('on a mirrored mapping, a dimmer set beside the ordinary one shows Tab; Tab then gives exactly what it showed', async () => {
    const a = await suite.open();
    await biped(a);
    await moveToInput(a, 0.5, 0.35, 3);
    await until(a, (x) => x.time > 0.2 && Math.abs(x.input.v - 0.35) < 0.01, 'the crouch under way');
    await pause(a);
    let s = await bothSettled(a);
    expect(s.mapping).toBe('squat');
    expect(s.mirror).toBe(false);
    expect(s.alternates).toMatchObject({ key: 'Tab', label: 'Tab: swap legs', mode: { mirror: true } });
    // the same inputs as the ordinary set, each drawn beside its ordinary miniature, to the right,
    // in that input's cell (the spacing square above its point)
    expect(s.alternates!.predictions.map((p) => [p.u, p.v])).toEqual(s.predictions.map((p) => [p.u, p.v]));
    s.alternates!.predictions.forEach((p, i) => {
      const ordinary = s.predictions[i]!;
      expect(p.drawn && ordinary.drawn).toBe(true);
      expect(p.at).toEqual(ordinary.at);
      expect(p.box!.x).toBeGreaterThanOrEqual(ordinary.box!.x + ordinary.box!.w);
      expect(p.box!.x + p.box!.w).toBeLessThanOrEqual(p.at!.x + s.spacing / 2);
      expect(ordinary.box!.x).toBeGreaterThanOrEqual(p.at!.x - s.spacing / 2);
    });
    await a.page.screenshot({ path: screenshotPath('glimpse-mode-previews.png') });

    // the oracle: for two samples in turn, Tab and then that sample's input held for its steps
    for (const k of [0, 2]) {
      const d = (await a.page.evaluate((i) => window.glimpse!.debug.alternate(i), k))!;
      const before = await a.state();
      expect(d.sourceHash).toBe(before.hash);
      expect(d.sourceSteps).toBe(before.steps);
      await a.page.keyboard.press('Tab');
      await a.page.evaluate(([u, v, steps]) => window.glimpse!.debug.holdInput(u!, v!, steps!), [d.u, d.v, d.stepsTaken]);
      const after = await a.state();
      expect(after.mirror).toBe(!before.mirror);
      expect(after.hash, `alternate sample ${k}`).toBe(d.hash);
      expect(after.steps).toBe(d.sourceSteps + d.stepsTaken);
      const poses = await a.page.evaluate(() => window.glimpse!.debug.mainPoses());
      poses.forEach((x, j) => expect(Math.abs(x - d.final[j]!)).toBeLessThanOrEqual(1e-12));
      // and from there, the other way round: Tab now puts the legs back (under load the first
      // frames after the switch may still show the set asked before it; it must come, not stay)
      s = await bothSettled(a, (x) => x.hash === after.hash && x.alternates?.mode.mirror === !after.mirror);
      expect(s.alternates).toMatchObject({ key: 'Tab', mode: { mirror: !after.mirror } });
      expect(s.alternates!.predictions.map((p) => [p.u, p.v])).toEqual(s.predictions.map((p) => [p.u, p.v]));
    }
  });

  test('the setting turns them off and on; Luxo, with one mapping and no mirror, has none', async () => {
    const a = await suite.open();
    // Luxo: nothing one key away
    const luxo = await until(a, (x) => x.predictions.length > 0, 'predictions');
    expect(luxo.character).toBe('luxo');
    expect(luxo.predictions.length).toBeGreaterThan(0);
    expect(luxo.alternates).toBeNull();
    await biped(a);
    // the pointer mid-square, so all five samples are inside it
    await moveToInput(a, 0.5, 0.35, 3);
    await pause(a);
    await bothSettled(a);
    const box = await panelControl(a, 'Mirror previews');
    await box.click();
    const off = await until(a, (x) => x.alternates === null, 'the previews gone');
    expect(off.predictions.length).toBe(5);
    // stored with the other settings
    expect(await a.page.evaluate(() => localStorage.getItem('glimpse.settings.v1'))).toMatch(/"modePreviews":false/);
    await box.click();
    await pause(a);
    await bothSettled(a);
  });

  test('on a touch screen the marker names the control a finger uses, not a key: Mirror, or the Mapping list\'s entry', async () => {
    const a = await suite.open({ width: 390, height: 844, touch: true });
    const drawn = await watchCanvasTexts(a);
    for (const [character, cap, what] of [['biped', 'Mirror', 'swap legs'], ['cat', 'Mapping', '2 · trot']] as const) {
      await (await panelControl(a, 'Character')).selectOption(character);
      await a.page.tap('.pn-close');
      const sq = (await a.state()).inputSquare;
      const mid = { x: sq.x + sq.size / 2, y: sq.y + sq.size / 2 };
      await touchDrag(a, { x: mid.x, y: mid.y + 20 }, mid, 4);
      await pause(a);
      await drawn();
      await until(a, (x) => x.alternates !== null && x.alternates.current && x.alternates.predictions.some((q) => q.drawn), `${character}'s previews drawn`);
      await frames(a, 2);
      const texts = await drawn();
      expect(texts, character).toEqual(expect.arrayContaining([cap, what]));
      expect(texts, character).not.toContain('Tab');
      expect(await a.page.textContent('#legend'), character).toContain(`after ${cap}`);
      await a.page.screenshot({ path: screenshotPath(`glimpse-mode-previews-touch-${character}.png`) });
      await a.page.keyboard.press('Space');
    }
  });

  test('in a narrow window, the input low in the square: the direction labels keep clear of the previews\' marker under the set', async () => {
    // at 390 px wide the marker under the crouching set stood on "↓ crouch"
    const a = await suite.open({ width: 390, height: 844 });
    await biped(a);
    await moveToInput(a, 0.5, 0.1, 3);
    await until(a, (x) => Math.abs(x.input.v - 0.1) < 0.01, 'the input low');
    await pause(a);
    // the sample under the bottom edge is left out: four in each set
    await until(a, (x) => x.predictionsCurrent && x.alternates !== null && x.alternates.current && x.predictions.length > 0 && x.predictions.every((q) => q.drawn || q.failed) && x.alternates.predictions.some((q) => q.drawn), 'both sets drawn');
    const boxes = await watchCanvasTextBoxes(a);
    await frames(a, 2);
    const drawn = [...new Map((await boxes()).map((t) => [t.text, t])).values()];
    const marker = drawn.filter((t) => t.text === 'Tab' || t.text === 'swap legs');
    const labels = drawn.filter((t) => /^(↑ |↓ |← )|( →)$/.test(t.text));
    expect(marker.length).toBe(2);
    expect(labels.length).toBe(4);
    const meets = (p: { x: number; y: number; width: number; height: number }, q: typeof p) => p.x < q.x + q.width && p.x + p.width > q.x && p.y < q.y + q.height && p.y + p.height > q.y;
    for (const l of labels) expect(marker.filter((m) => meets(m, l)), `"${l.text}" at ${JSON.stringify(l)}`).toEqual([]);
    await a.page.screenshot({ path: screenshotPath('glimpse-mode-previews-marker-labels.png') });
  });

  test('on the cat\'s unmirrored mapping the preview is the next mapping, its key the digit', async () => {
    const a = await suite.open();
    await a.page.keyboard.press('c');
    await a.page.keyboard.press('c');
    await until(a, (s) => s.character === 'cat', 'the cat');
    await pause(a);
    const s = await bothSettled(a);
    expect(s.mapping).toBe('bound');
    expect(s.alternates).toMatchObject({ key: '2', label: '2: trot', mode: { mapping: 'trot' } });
    // pressing 2 and holding the centre sample gives that preview
    const d = (await a.page.evaluate(() => window.glimpse!.debug.alternate(0)))!;
    await a.page.keyboard.press('2');
    await a.page.evaluate(([u, v, steps]) => window.glimpse!.debug.holdInput(u!, v!, steps!), [d.u, d.v, d.stepsTaken]);
    const after = await a.state();
    expect(after.mapping).toBe('trot');
    expect(after.hash).toBe(d.hash);
  });
});
