// A character of the performer's own in the real page: More → Character file… opens a JSON file,
// the character joins the list and is performed with predictions from the workers (which build
// it from the JSON each request carries); a take of it shared as a link replays exactly in a
// browser that never saw the file; a file the physics refuses is refused with its reason, and
// nothing changes; the character is still there after a reload.
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, test } from 'vitest';
import { advance, browserSuite, manualClock, moveToInput, panelControl, playToEnd, screenshotPath, settled, until, type App } from './browser';

const suite = browserSuite();
const LUXO = fileURLToPath(new URL('../../physics-wasm/characters/luxo.json', import.meta.url));
const dir = mkdtempSync(join(tmpdir(), 'glimpse-characters-'));

/** Luxo's file with a heavier base, named `name`, written to a file; its path. */
function characterFile(name: string, edit: (spec: { links: { mass: number }[] }) => void = (s) => (s.links[0]!.mass *= 1.5)): string {
  const spec = JSON.parse(readFileSync(LUXO, 'utf8')) as { name: string; links: { mass: number }[] };
  spec.name = name;
  edit(spec);
  const path = join(dir, `${name}.json`);
  writeFileSync(path, JSON.stringify(spec, null, 2));
  return path;
}

async function openCharacter(a: App, path: string): Promise<void> {
  await a.page.setInputFiles('#character-file', path);
}

describe('a character of your own', () => {
  test('opens from a file, is performed with predictions, and its shared take replays exactly where the file never was', async () => {
    const a = await suite.open();
    await openCharacter(a, characterFile('Heavy Lamp'));
    const s = await until(a, (x) => x.character === 'heavy-lamp', 'the character from the file');
    expect(s.notice).toMatchObject({ kind: 'info' });
    expect(s.notice!.text).toMatch(/Opened the character “Heavy Lamp” from “Heavy Lamp.json” \(as “heavy-lamp”/);
    expect(await (await panelControl(a, 'Character')).locator('option[value="heavy-lamp"]').count()).toBe(1);
    // the workers build it from the request's JSON: predictions answer, and some stand (under the
    // manual clock the state holds still, so a loaded machine's set catches up with it)
    await manualClock(a);
    const p = await settled(a);
    await a.page.screenshot({ path: screenshotPath('character-file.png') });
    expect(p.predictions.length).toBeGreaterThan(0);
    expect(p.predictions.some((e) => !e.failed)).toBe(true);

    await moveToInput(a, 0.4, 0.2, 3);
    await advance(a, { frames: 30 });
    await moveToInput(a, 0.6, 0.9, 3);
    await advance(a, { frames: 30 });
    await a.page.keyboard.press('Space');
    const live = await until(a, (x) => x.paused, 'paused');
    const url = await a.page.evaluate(() => window.glimpse!.shareUrl());

    // a browser of its own: no stored characters, never opened the file
    const b = await suite.open({ hash: new URL(url).hash });
    await until(b, (x) => x.player !== null, 'the player');
    const end = await playToEnd(b);
    expect(end.player).toMatchObject({ verdict: 'exact', endHash: live.hash });

    // kept: after a reload the character is still in the list and still chosen
    await a.page.reload();
    await a.page.waitForFunction(() => (window.glimpse?.state().time ?? 0) > 0, undefined, { timeout: 20_000 });
    expect((await a.state()).character).toBe('heavy-lamp');
  }, 90_000);

  test('a file the physics refuses is refused with its reason, and nothing changes', async () => {
    const a = await suite.open();
    const before = await a.state();
    await openCharacter(a, characterFile('broken-lamp', (s) => (s.links[1]!.mass = -1)));
    const s = await until(a, (x) => x.notice?.kind === 'error', 'the error');
    expect(s.notice!.text).toMatch(/^“broken-lamp.json” could not be opened as a character: .*mass/);
    expect(s.character).toBe(before.character);
    expect(await (await panelControl(a, 'Character')).locator('option[value="broken-lamp"]').count()).toBe(0);
    writeFileSync(join(dir, 'not-json.json'), '{"name": "x",');
    await openCharacter(a, join(dir, 'not-json.json'));
    await until(a, (x) => x.notice?.kind === 'error' && /not JSON/.test(x.notice.text), 'the JSON error');
  }, 60_000);
});
