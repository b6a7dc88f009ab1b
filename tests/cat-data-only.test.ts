// Issue 7: the cat is a character made of data only. Its JSON is the one file that adds it: the
// simulator lists it, the front end's parsers read its drawing and control objectives, and no
// source file of the simulator or the front end names it or any of its parts.
import { readdirSync, readFileSync } from 'node:fs';
import { join, relative } from 'node:path';
import { fileURLToPath } from 'node:url';
import { beforeAll, describe, expect, test } from 'vitest';
import { characterExtent, parseCharacterDrawing } from '../web/core/character';
import { measure, parseControlBody } from '../web/core/control/autocontrol';
import { Sim } from '../web/physics';
import { loadWasm } from './support/wasm';

beforeAll(loadWasm);

const root = fileURLToPath(new URL('..', import.meta.url));

/** every file under `dir` (relative to the repository) whose name ends in one of `exts` */
function sources(dir: string, exts: readonly string[]): string[] {
  const out: string[] = [];
  const walk = (d: string) => {
    for (const e of readdirSync(d, { withFileTypes: true })) {
      const p = join(d, e.name);
      if (e.isDirectory()) walk(p);
      else if (exts.some((x) => e.name.endsWith(x))) out.push(p);
    }
  };
  walk(join(root, dir));
  return out;
}

/** the code a character could be special-cased in: the front end, the simulator and its build script */
const code = () => [...sources('web', ['.ts', '.html']), ...sources('physics-wasm/src', ['.rs']), join(root, 'physics-wasm/build.rs')];

const quoted = (word: string) => new RegExp(`["'\`]${word}["'\`]`);

describe('the cat is data only', () => {
  test('the simulator lists it, from its JSON under physics-wasm/characters', () => {
    // the simulator's characters are exactly the JSON files there: a file is a character
    const files = readdirSync(join(root, 'physics-wasm/characters')).filter((f) => f.endsWith('.json'));
    expect(files).toContain('cat.json');
    expect([...Sim.characters()].sort()).toEqual(files.map((f) => f.replace(/\.json$/, '')).sort());
    const onDisk = JSON.parse(readFileSync(join(root, 'physics-wasm/characters/cat.json'), 'utf8')) as unknown;
    expect(JSON.parse(Sim.characterSpec('cat'))).toStrictEqual(onDisk);
    const sim = new Sim('cat');
    try {
      expect(sim.linkPoses().length).toBe(9 * 3); // a torso and four legs of two links
      expect(sim.jointAngles().length).toBe(8);
      expect(sim.mappings()).toContain('bound');
    } finally {
      sim.free();
    }
  });

  test("the front end's parsers read its drawing and its control objectives", () => {
    const spec = Sim.characterSpec('cat');
    const drawing = parseCharacterDrawing(spec);
    expect(drawing.links.map((l) => l.name)).toHaveLength(9);
    expect(drawing.links.every((l) => l.shapes.length > 0)).toBe(true);
    expect(drawing.links.some((l) => l.shapes.some((s) => s.kind === 'head'))).toBe(true);
    // the far legs (the right pair) are drawn first, behind the torso and the near legs
    const far = drawing.links.filter((l) => l.far).map((l) => l.name);
    expect(far).toHaveLength(4);
    expect(drawing.order.slice(0, 4).map((i) => drawing.links[i].name)).toEqual(far);

    const sim = new Sim('cat');
    try {
      // a house cat: about 40 cm long, a little over 30 cm to the tips of its ears, standing on y = 0
      const e = characterExtent(drawing, sim.linkPoses());
      expect(e.minY).toBeGreaterThan(-0.005);
      expect(e.minY).toBeLessThan(0.005);
      expect(e.maxY).toBeGreaterThan(0.25);
      expect(e.maxY).toBeLessThan(0.45);
      expect(e.maxX - e.minX).toBeGreaterThan(0.4);
      expect(e.maxX - e.minX).toBeLessThan(0.7);

      const body = parseControlBody(spec);
      expect(body.masses).toHaveLength(9);
      expect(body.masses.reduce((a, b) => a + b, 0)).toBeGreaterThan(3.5);
      expect(body.masses.reduce((a, b) => a + b, 0)).toBeLessThan(4.5);
      expect(body.objectives.map((o) => [o.id, o.axis])).toEqual([['level', 'v'], ['balance', 'v']]);
      // standing at its neutral input, both objectives are met: COM between the paws, back level
      sim.step(180);
      const pose = sim.linkPoses();
      for (const o of body.objectives) expect(Math.abs(measure(o, body, pose) - o.target)).toBeLessThan(0.03);
    } finally {
      sim.free();
    }
  });

  test('no simulator or front-end source names the cat or its parts', () => {
    const spec = JSON.parse(Sim.characterSpec('cat')) as {
      links: { name: string }[];
      joints: { name: string }[];
      contacts: { name: string }[];
    };
    // the cat's own identifiers: its links, joints and paws (upperFL, shoulderL, pawHR, ...), but not
    // the names another character has too (torso, hipL) nor plain words (back, bound) that code may
    // well say for other reasons
    const others = Sim.characters()
      .filter((n) => n !== 'cat')
      .map((n) => Sim.characterSpec(n))
      .join('\n');
    const parts = [...spec.links, ...spec.joints, ...spec.contacts]
      .map((x) => x.name)
      .filter((n) => /[a-z][A-Z]/.test(n) && !quoted(n).test(others));
    expect(parts).toEqual(expect.arrayContaining(['upperFL', 'lowerHR', 'shoulderL', 'elbowR', 'pawFL', 'pawHR']));
    // the scan finds a quoted name and nothing else
    expect(quoted('cat').test("new Sim('cat')")).toBe(true);
    expect(quoted('cat').test('concat(cats, "category")')).toBe(false);
    const files = code();
    expect(files.length).toBeGreaterThan(20);
    const mentions: string[] = [];
    for (const file of files) {
      const text = readFileSync(file, 'utf8');
      for (const word of ['cat', ...parts]) if (quoted(word).test(text)) mentions.push(`${relative(root, file)}: "${word}"`);
    }
    expect(mentions).toEqual([]);
  });
});
