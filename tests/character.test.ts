import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, test } from 'vitest';
import { characterExtent, parseCharacterDrawing, toWorld } from '../web/core/character';
import { Sim } from '../web/physics';
import { drawCharacter, mapAround, styleFor } from '../web/ui/character-painter';
import { recordingContext } from './support/recording-context';
import { loadWasm } from './support/wasm';

beforeAll(loadWasm);

describe('character drawing data', () => {
  test('every character parses, with one drawing per simulated link', () => {
    for (const name of Sim.characters()) {
      const d = parseCharacterDrawing(Sim.characterSpec(name));
      const sim = new Sim(name);
      expect(d.links.length * 3).toBe(sim.linkPoses().length);
      expect(d.links.every((l) => l.shapes.length > 0)).toBe(true);
      expect([...d.order].sort((a, b) => a - b)).toEqual(d.links.map((_, i) => i));
      sim.free();
    }
  });

  test('luxo: hinge pins, a bulb, stands about 0.4 m tall on the ground', () => {
    const d = parseCharacterDrawing(Sim.characterSpec('luxo'));
    const sim = new Sim('luxo');
    expect(d.pins).toHaveLength(3);
    expect(d.links.some((l) => l.shapes.some((s) => s.kind === 'bulb'))).toBe(true);
    const e = characterExtent(d, sim.linkPoses());
    expect(e.minY).toBeCloseTo(0, 2);
    expect(e.maxY).toBeGreaterThan(0.25);
    expect(e.maxY).toBeLessThan(0.5);
    sim.free();
  });

  test('biped: the far leg is drawn first, the figure is about 1.3 m tall', () => {
    const d = parseCharacterDrawing(Sim.characterSpec('biped'));
    const sim = new Sim('biped');
    const far = d.links.filter((l) => l.far).map((l) => l.name);
    expect(far).toEqual(['thighR', 'shinR', 'footR']);
    expect(d.order.slice(0, 3).map((i) => d.links[i].name)).toEqual(far);
    const e = characterExtent(d, sim.linkPoses());
    expect(e.maxY - e.minY).toBeGreaterThan(1.1);
    expect(e.maxY - e.minY).toBeLessThan(1.5);
    sim.free();
  });

  test('toWorld rotates about the link frame', () => {
    const poses = [1, 2, Math.PI / 2];
    const [x, y] = toWorld(poses, 0, [0.5, 0]);
    expect(x).toBeCloseTo(1, 12);
    expect(y).toBeCloseTo(2.5, 12);
  });

  test('malformed shapes are refused with the character and field named', () => {
    const bad = JSON.stringify({ name: 'x', links: [{ name: 'a' }], display: { shapes: { a: [{ kind: 'capsule', a: [0, 0], b: [0], r: 1 }] } } });
    expect(() => parseCharacterDrawing(bad)).toThrow(/character "x".*shapes\.a\[0\]\.b/);
  });

  test('mapAround puts the chosen world point at the chosen screen point, y flipped', () => {
    const m = mapAround([2, 0.5], { x: 300, y: 200 }, 100);
    expect(m.ox + 2 * m.scale).toBeCloseTo(300, 12);
    expect(m.oy - 0.5 * m.scale).toBeCloseTo(200, 12);
    // a point 0.1 m higher in the world is 10 px higher (smaller y) on screen
    expect(m.oy - 0.6 * m.scale).toBeCloseTo(190, 12);
  });

  test('malformed style names are refused, naming the ones there are', () => {
    const spec = JSON.parse(Sim.characterSpec('luxo')) as { display: { style: string } };
    spec.display.style = 'chrome';
    expect(() => parseCharacterDrawing(JSON.stringify(spec))).toThrow(/character "luxo".*"chrome".*paper, skin/);
  });
});

// A character the build does not ship, drawn from its JSON alone: the painter needs nothing named
// after a character to put the body, both stilts and the hips where the simulation has them.
describe('a test-only character, from its JSON', () => {
  const json = readFileSync(new URL('../physics-wasm/tests/characters/stilts.json', import.meta.url), 'utf8');

  test('settles standing on its stilt tips and is drawn where its links are', () => {
    const drawing = parseCharacterDrawing(json);
    const sim = Sim.fromJson(json);
    try {
      sim.setInput(0.5, 0.5);
      sim.step(180);
      const poses = sim.linkPoses();
      expect(drawing.links.map((l) => l.name)).toEqual(['body', 'stiltL', 'stiltR']);
      const e = characterExtent(drawing, poses);
      // the tips carry it (capsule ends reach 12 mm past them), the body is ~0.8 m up
      expect(e.minY).toBeGreaterThan(-0.03);
      expect(e.minY).toBeLessThan(0.005);
      expect(poses[1]).toBeGreaterThan(0.6);

      const map = mapAround([poses[0]!, poses[1]!], { x: 200, y: 150 }, 100);
      const { ctx, marks } = recordingContext();
      const style = styleFor(drawing);
      drawCharacter(ctx, drawing, poses, map, style);
      // the far stilt first, in the far colour; then the near one and the body box
      const strokes = marks.filter((m) => m.op === 'stroke' && m.color !== style.outline);
      expect(strokes.map((m) => m.color)).toEqual([style.far, style.body]);
      const box = marks.find((m) => m.op === 'fill' && m.points.length === 4)!;
      const cx = box.points.reduce((a, p) => a + p[0], 0) / 4, cy = box.points.reduce((a, p) => a + p[1], 0) / 4;
      expect(cx).toBeCloseTo(200, 6);
      expect(cy).toBeCloseTo(150, 6);
      // a stilt's drawn segment ends at its contact point, on the ground line (screen y = oy), within 2 mm
      const tipY = Math.max(...strokes.flatMap((m) => m.points.map((p) => p[1])));
      expect(Math.abs(tipY - map.oy)).toBeLessThan(0.2);
      // one pin per joint the display names, drawn at the hips
      expect(drawing.pins).toHaveLength(2);
      const pinMarks = marks.filter((m) => m.op === 'fill' && m.points.length === 1);
      expect(pinMarks).toHaveLength(2);
    } finally {
      sim.free();
    }
  });
});
