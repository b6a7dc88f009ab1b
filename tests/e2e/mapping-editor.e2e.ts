// The mapping editor in the real page (paper §3.5): E opens it on the mapping being performed, the
// character is shown in the key pose being edited and holds still (no physics while posing, nothing
// recorded), a drag on the character turns a joint, a typed angle sets one, R puts the key pose
// back; closing returns to the performance exactly where it was; saving names the mapping, puts it
// on the next number key and in localStorage, and the character then follows it under the pointer;
// a reload keeps it, and a take performed with it shared as a link replays exactly in a page that
// never saw the mapping. It fits a desktop window and a phone, beside the character.
import { describe, expect, test } from 'vitest';
import type { GlimpseState } from '../../web/ui/automation';
import { advance, browserSuite, frames, inputReaches, manualClock, moveToInput, open, panelControl, playToEnd, screenshotPath, settled, tempoOne, until, textIs, type App } from './browser';

const suite = browserSuite();
const DEG = Math.PI / 180;

const angleInput = (a: App, joint: string) => a.page.locator(`[data-role=angle][data-joint=${joint}]`);

async function typeAngle(a: App, joint: string, deg: number): Promise<void> {
  await angleInput(a, joint).fill(String(deg));
  await angleInput(a, joint).dispatchEvent('change');
}

/** Opens the editor (E) and picks the key pose at grid point (col, row). */
async function editKeyPose(a: App, col: number, row: number): Promise<void> {
  await a.page.keyboard.press('e');
  await pickKeyPose(a, col, row);
}

async function pickKeyPose(a: App, col: number, row: number): Promise<void> {
  await until(a, (s) => s.editor.open && s.editing, 'the editor open');
  expect(await a.page.isVisible('[data-role=mapping-editor]')).toBe(true);
  await a.page.click(`[data-role=grid-point][data-col="${col}"][data-row="${row}"]`);
  expect(await a.page.getAttribute(`[data-role=grid-point][data-col="${col}"][data-row="${row}"]`, 'aria-pressed')).toBe('true');
}

/** What must not change while the editor is open: the body, the Sim's state, the take and the take list. */
const performance = (s: GlimpseState) => ({ hash: s.hash, steps: s.steps, root: s.root, failed: s.failed, mapping: s.mapping, take: s.recording.take, events: s.recording.events, takes: s.recording.takes.length });

/** The editor's panel and the drawn key pose's hinges: no hinge under the panel, the panel inside the window. */
async function panelBesideCharacter(a: App): Promise<void> {
  const s = await until(a, (x) => x.editor.hinges.length > 0, 'the hinges on screen');
  const box = (await a.page.locator('[data-role=mapping-editor]').boundingBox())!;
  const view = a.page.viewportSize()!;
  expect(box.x).toBeGreaterThanOrEqual(0);
  expect(box.y).toBeGreaterThanOrEqual(0);
  expect(box.x + box.width).toBeLessThanOrEqual(view.width);
  expect(box.y + box.height).toBeLessThanOrEqual(view.height);
  const under = s.editor.hinges.filter((h) => h.x >= box.x && h.x <= box.x + box.width && h.y >= box.y && h.y <= box.y + box.height);
  expect(under, JSON.stringify({ box, hinges: s.editor.hinges })).toEqual([]);
}

describe('mapping editor', () => {
  test('makes a mapping that then drives the character; it persists, and a link performed with it replays exactly', async () => {
    const a = await suite.open();
    await tempoOne(a);
    expect((await a.state()).mappings).toEqual(['hop']);
    await editKeyPose(a, 1, 0);
    // the lamp is posed, not simulated: it stands still while its key pose is edited
    const posing = performance(await a.state());
    await typeAngle(a, 'neck', 60);
    expect(await angleInput(a, 'neck').inputValue()).toBe('60');
    expect(performance(await frames(a, 5))).toEqual(posing);
    await a.page.fill('[data-role=name]', 'nod');
    await a.page.press('[data-role=name]', 'Enter');
    const saved = await until(a, (s) => !s.editor.open && !s.editing, 'the editor closed');
    expect(saved.mappings).toEqual(['hop', 'nod']);
    expect(saved.mapping).toBe('nod');
    expect(await a.page.isVisible('[data-role=mapping-editor]')).toBe(false);
    const stored = await a.page.evaluate(() => localStorage.getItem('glimpse.mappings.v1.luxo'));
    expect(JSON.parse(stored!)).toMatchObject([{ name: 'nod', nu: 2, nv: 2 }]);
    // the panel lists it on key 2
    expect(await a.page.locator('select option', { hasText: '2 · nod' }).count()).toBe(1);

    // 1 then 2: the number key selects it, and the pointer at the corner drives the neck to 60°
    await a.page.keyboard.press('1');
    expect((await a.state()).mapping).toBe('hop');
    await a.page.keyboard.press('2');
    expect((await a.state()).mapping).toBe('nod');
    await manualClock(a);
    await a.page.keyboard.press('r');
    await moveToInput(a, 0.5, 0.5, 2);
    await inputReaches(a, 0.5, 0.5);
    await advance(a, { seconds: 0.3 });
    await moveToInput(a, 1, 0, 6);
    await inputReaches(a, 1, 0);
    const driven = await advance(a, { seconds: 1.5 });
    expect(driven.mapping).toBe('nod');
    expect(Math.abs(driven.jointAngles[2]! - 60 * DEG)).toBeLessThan(4 * DEG);
    // predictions run with it (the workers were given the custom mapping)
    await until(a, (x) => x.predictions.length > 0, 'predictions with the custom mapping');

    // shared: the link carries the mapping, and a page without it replays the take exactly
    await moveToInput(a, 0.2, 0.6, 4);
    await inputReaches(a, 0.2, 0.6);
    await advance(a, { seconds: 0.4 });
    await a.page.keyboard.press('Space');
    const live = await until(a, (s) => s.paused, 'paused');
    const url = await a.page.evaluate(() => window.glimpse!.shareUrl());
    const b = await open(suite.browser(), { hash: new URL(url).hash });
    try {
      expect(await b.page.evaluate(() => localStorage.getItem('glimpse.mappings.v1.luxo'))).toBeNull();
      await until(b, (s) => s.player !== null, 'the player');
      const end = await playToEnd(b);
      expect(end.player!.verdict).toBe('exact');
      expect(end.player!.endHash).toBe(live.hash);
      // the viewer keeps the mapping the take was performed with, and performs with it
      await textIs(b, '#player-keep', 'Keep its mapping “nod”');
      await b.page.click('#player-keep');
      const kept = await until(b, (s) => s.notice !== null, 'the notice');
      expect(kept.notice).toMatchObject({ kind: 'info', text: expect.stringContaining('Kept “nod” for luxo') });
      expect(JSON.parse((await b.page.evaluate(() => localStorage.getItem('glimpse.mappings.v1.luxo')))!)).toEqual(JSON.parse(stored!));
      await b.page.click('#player-close');
      await until(b, (s) => s.mode === 'live', 'live mode');
      await b.page.keyboard.press('r');
      const viewer = await until(b, (s) => s.mappings.length === 2, 'the kept mapping on the number keys');
      expect(viewer.mappings).toEqual(['hop', 'nod']);
      // a second keep changes nothing and says so kindly
      await b.page.evaluate((h) => (location.hash = h), new URL(url).hash);
      await until(b, (s) => s.player !== null, 'the player again');
      await b.page.click('#player-keep');
      await until(b, (s) => s.notice?.kind === 'info' && /Kept “nod”/.test(s.notice.text), 'the notice again');
    } finally {
      await b.close();
    }
    expect(b.problems).toEqual([]);

    // a reload keeps the mapping, and the choice of it
    await a.page.reload();
    await a.page.waitForFunction(() => (window.glimpse?.state().time ?? 0) > 0);
    const reloaded = await a.state();
    expect(reloaded.mappings).toEqual(['hop', 'nod']);
    expect(reloaded.mapping).toBe('nod');
  });

  test('a drag on the character turns the joint under the pointer; Esc cancels and nothing is kept', async () => {
    const a = await suite.open();
    await tempoOne(a);
    // a take long enough to be kept (more than half a second), then simulated time only when asked
    await until(a, (x) => x.time > 0.6, 'a take of more than half a second');
    await manualClock(a);
    const opened = await a.state();
    // the crouch (hop's bottom-left key pose): the lamp is shown in it at once, standing still
    await editKeyPose(a, 0, 0);
    const s = await until(a, (x) => x.editor.hinges.length === 3, 'the hinges on screen');
    const elbowBefore = Number(await angleInput(a, 'elbow').inputValue());
    // grab the upper arm halfway between the elbow and the neck, and swing it about the elbow
    const [, elbow, neck] = s.editor.hinges as [{ x: number; y: number }, { x: number; y: number }, { x: number; y: number }];
    const grab = { x: (elbow.x + neck.x) / 2, y: (elbow.y + neck.y) / 2 };
    const r = Math.hypot(grab.x - elbow.x, grab.y - elbow.y);
    const start = Math.atan2(-(grab.y - elbow.y), grab.x - elbow.x);
    // 25° anticlockwise (the screen's y axis points down): the elbow angle goes up by about that
    const turn = 25 * DEG;
    await a.page.mouse.move(grab.x, grab.y);
    await a.page.mouse.down();
    for (let k = 1; k <= 8; k++) {
      const t = start + (turn * k) / 8;
      await a.page.mouse.move(elbow.x + r * Math.cos(t), elbow.y - r * Math.sin(t));
    }
    await a.page.mouse.up();
    const elbowAfter = Number(await angleInput(a, 'elbow').inputValue());
    expect(elbowAfter - elbowBefore).toBeGreaterThan(20);
    expect(elbowAfter - elbowBefore).toBeLessThan(30);
    // the drag posed the draft, not the performance: the Sim and its input are as they were
    const held = await a.state();
    expect(held.input).toEqual(opened.input);
    expect(performance(held)).toEqual(performance(opened));
    await a.page.waitForFunction(() => document.getElementById('hud')!.textContent!.includes('mapping editor · not recording'), undefined, { timeout: 3000 });
    await a.page.screenshot({ path: screenshotPath('glimpse-mapping-editor.png') });
    // a press on a key pose's ring in the input square picks it: the top-right corner is (1, 1)
    const sq = held.inputSquare;
    await a.page.mouse.click(sq.x + sq.size - 3, sq.y + 4);
    await a.page.waitForFunction(() => document.querySelector('[data-role=grid-point][data-col="1"][data-row="1"]')?.getAttribute('aria-pressed') === 'true', undefined, { timeout: 5000 });
    // Esc cancels: nothing saved, and the performance is exactly where it was, in the same take
    await a.page.keyboard.press('Escape');
    const closed = await until(a, (x) => !x.editor.open && !x.editing, 'the editor closed');
    expect(closed.mappings).toEqual(['hop']);
    expect(performance(closed)).toEqual(performance(opened));
    expect(await a.page.evaluate(() => localStorage.getItem('glimpse.mappings.v1.luxo'))).toBeNull();
  });

  test("Luxo's top-right key pose: the lamp neither moves nor falls, R neither falls nor makes a take, closing returns to performing", async () => {
    const a = await suite.open();
    await tempoOne(a);
    await until(a, (x) => x.time > 0.6, 'a take of more than half a second');
    await manualClock(a);
    const before = await a.state();
    // the corner that, held with physics, launches the lamp
    await editKeyPose(a, 1, 1);
    const posed = await advance(a, { frames: 180 });
    expect(posed.editing).toBe(true);
    expect(performance(posed)).toEqual(performance(before));
    expect(posed.failed).toBe(false);
    expect(await a.page.isVisible('#banner')).toBe(false);
    // simulated time is not for taking while posing, and says why
    await expect(advance(a, { seconds: 1 })).rejects.toThrow(/the mapping editor is open: nothing is simulated while posing/);
    // R: the key pose put back as it was when picked; not a reset, so not a fall and not a take
    const shade = Number(await angleInput(a, 'neck').inputValue());
    await typeAngle(a, 'neck', shade - 30);
    expect(await a.page.isEnabled('[data-role=put-back]')).toBe(true);
    // out of the field first: typed into, R is a letter
    await angleInput(a, 'neck').blur();
    await a.page.keyboard.press('r');
    await a.page.waitForFunction((v) => (document.querySelector('[data-role=angle][data-joint=neck]') as HTMLInputElement).value === String(v), shade, { timeout: 5000 });
    expect(await a.page.isEnabled('[data-role=put-back]')).toBe(false);
    const afterR = await advance(a, { frames: 60 });
    expect(performance(afterR)).toEqual(performance(before));
    expect(afterR.editor.open).toBe(true);
    expect(await a.page.isVisible('#banner')).toBe(false);
    expect(await a.page.textContent('[data-role=hint]')).toContain('R puts the key pose back');
    await a.page.screenshot({ path: screenshotPath('glimpse-mapping-editor-1280x720.png') });
    await panelBesideCharacter(a);
    // Try runs the key pose with physics on a copy; the live lamp stays where it is
    await a.page.click('[data-role=try]');
    await until(a, (x) => x.editor.hinges.length === 0, 'the try on screen');
    await advance(a, { frames: 30 });
    await a.page.click('[data-role=try]');
    await until(a, (x) => x.editor.hinges.length === 3, 'back to posing');
    expect(performance(await a.state())).toEqual(performance(before));
    // closing: performing again, from exactly there, in the same take
    await a.page.keyboard.press('Escape');
    const closed = await until(a, (x) => !x.editor.open && !x.editing, 'the editor closed');
    expect(performance(closed)).toEqual(performance(before));
    const going = await advance(a, { seconds: 0.5 });
    expect(going.steps).toBe(before.steps + 90);
    expect(going.recording.take).toBe(before.recording.take);
    expect(going.recording.takes.length).toBe(before.recording.takes.length);
  });

  test("the biped's step mapping: in the picker and on key 3, predicted with its mirror, and opened in the editor as its 2 × 6 grid", async () => {
    const a = await suite.open();
    await (await panelControl(a, 'Character')).selectOption('biped');
    await until(a, (s) => s.character === 'biped', 'the biped');
    await manualClock(a);
    const picker = await panelControl(a, 'Mapping');
    expect(await picker.locator('option').allTextContents()).toEqual(['1 · squat', '2 · cossack', '3 · step']);
    await a.page.keyboard.press('3');
    await until(a, (s) => s.mapping === 'step', 'the step mapping');
    await moveToInput(a, 0.5, 0.7);
    // the ordinary set and Tab's violet set, both of the step mapping's poses
    const s = await settled(a, (x) => (x.alternates?.current ?? false) && x.alternates!.predictions.length > 0);
    expect(s.predictions).toHaveLength(5);
    expect(s.alternates).toMatchObject({ key: 'Tab', mode: { mirror: true } });
    await a.page.keyboard.press('e');
    await until(a, (x) => x.editor.open && x.editing, 'the editor open');
    expect(await a.page.locator('[data-role=grid-point]').count()).toBe(12);
    await pickKeyPose(a, 1, 3);
    await panelBesideCharacter(a);
    await a.page.keyboard.press('Escape');
    const closed = await until(a, (x) => !x.editor.open && !x.editing, 'the editor closed');
    expect(closed.mapping).toBe('step');
  });

  test('on a phone the editor fits below the character and poses it', async () => {
    const a = await suite.open({ width: 390, height: 844, touch: true });
    await manualClock(a);
    const before = await a.state();
    await editKeyPose(a, 1, 1);
    const s = await advance(a, { frames: 30 });
    expect(performance(s)).toEqual(performance(before));
    await panelBesideCharacter(a);
    // every control of the panel is within reach: it scrolls inside the window rather than off it
    const save = a.page.locator('[data-role=save]');
    await save.scrollIntoViewIfNeeded();
    expect(await save.isVisible()).toBe(true);
    await a.page.locator('[data-role=mapping-editor]').evaluate((e) => e.scrollTo(0, 0));
    await a.page.screenshot({ path: screenshotPath('glimpse-mapping-editor-390x844.png') });
    await a.page.tap('[data-role=cancel]');
    const closed = await until(a, (x) => !x.editor.open && !x.editing, 'the editor closed');
    expect(performance(closed)).toEqual(performance(before));
  });
});
