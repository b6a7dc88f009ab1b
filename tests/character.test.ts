import { beforeAll, describe, expect, test } from 'vitest';
import { characterExtent, parseCharacterDrawing, toWorld } from '../web/core/character';
import { Sim } from '../web/physics';
import { mapAround } from '../web/ui/character-painter';
import { loadWasm } from './wasm';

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
});
