// The stage's layout: the input square beside the character, never on it, inside the stage and
// clear of the bottom bar, at desktop, laptop, tablet and phone sizes, for every character.
import { beforeAll, describe, expect, test } from 'vitest';
import { characterExtent, parseCharacterDrawing } from '../web/core/character';
import { BAR_ROOM, characterPpm, stageLayout } from '../web/core/stage-layout';
import { Sim } from '../web/physics';
import { loadWasm } from './support/wasm';

beforeAll(loadWasm);

const SIZES: [number, number][] = [[1280, 720], [1920, 1080], [1024, 768], [980, 720], [768, 1024], [390, 844], [360, 640], [844, 390]];

describe('stage layout', () => {
  test.each(SIZES)('%i × %i: the square lies inside the stage, above the bottom bar', (w, h) => {
    const { square: sq } = stageLayout(w, h);
    expect(sq.x).toBeGreaterThanOrEqual(0);
    expect(sq.y).toBeGreaterThanOrEqual(0);
    expect(sq.x + sq.size).toBeLessThanOrEqual(w);
    expect(sq.y + sq.size).toBeLessThanOrEqual(h - BAR_ROOM + 1e-9);
    // big enough to perform in: a thumb's travel on a phone, a wrist's on a desktop
    expect(sq.size).toBeGreaterThan(Math.min(w, h) * 0.4);
  });

  test.each(SIZES)('%i × %i: no character standing at its place overlaps the square', (w, h) => {
    const layout = stageLayout(w, h);
    const sq = layout.square;
    for (const name of Sim.characters()) {
      const sim = new Sim(name);
      try {
        const e = characterExtent(parseCharacterDrawing(Sim.characterSpec(name)), sim.linkPoses());
        const ppm = characterPpm(layout, e);
        const comX = sim.com()[0]!;
        const box = { left: layout.characterX + (e.minX - comX) * ppm, right: layout.characterX + (e.maxX - comX) * ppm, top: layout.groundY - e.maxY * ppm, bottom: layout.groundY - e.minY * ppm };
        const apart = box.right <= sq.x || box.left >= sq.x + sq.size || box.bottom <= sq.y || box.top >= sq.y + sq.size;
        expect(apart, `${name} at ${w}×${h}: box ${JSON.stringify(box)}, square ${JSON.stringify(sq)}`).toBe(true);
        // and the character is on the stage
        expect(box.left).toBeGreaterThan(0);
        expect(box.top).toBeGreaterThan(0);
      } finally {
        sim.free();
      }
    }
  });

  test('on a phone a standing character stays under the status box and its legend (180 px)', () => {
    for (const name of Sim.characters()) {
      const sim = new Sim(name);
      try {
        const e = characterExtent(parseCharacterDrawing(Sim.characterSpec(name)), sim.linkPoses());
        const layout = stageLayout(390, 844);
        expect(layout.groundY - e.maxY * characterPpm(layout, e), name).toBeGreaterThan(180);
      } finally {
        sim.free();
      }
    }
  });

  test('on a small phone whose status box and legend wrap lower, the ground goes lower so each character stands under them, as far as the square keeps 55 % of the width; past that the character stands smaller', () => {
    for (const name of Sim.characters()) {
      const sim = new Sim(name);
      try {
        const e = characterExtent(parseCharacterDrawing(Sim.characterSpec(name)), sim.linkPoses());
        const top = (l: ReturnType<typeof stageLayout>) => l.groundY - e.maxY * characterPpm(l, e);
        // 320 × 640 with the column's bottom at 162 px: under 180 px without it
        expect(top(stageLayout(320, 640)), name).toBeLessThan(162);
        const low = stageLayout(320, 640, undefined, 162);
        expect(top(low), name).toBeGreaterThan(162);
        expect(low.square.size).toBeGreaterThanOrEqual(0.55 * 320);
        expect(low.square.y + low.square.size).toBeLessThanOrEqual(640 - BAR_ROOM);
        // where that would leave too small a square, the square keeps its floor and the ground stops
        const floor = stageLayout(320, 640, undefined, 400);
        expect(floor.square.size).toBeCloseTo(0.55 * 320, 0);
        expect(floor.groundY).toBeLessThan(400);
        // a column that fits already changes nothing
        expect(stageLayout(390, 844, undefined, 125)).toEqual(stageLayout(390, 844));
        // 320 × 568: the ground can go no lower (the square is under 55 % already), so the square
        // stays as it is and the character stands smaller, under the column
        const small = stageLayout(320, 568, undefined, 144);
        expect(small.square).toEqual(stageLayout(320, 568).square);
        expect(top(small), name).toBeGreaterThan(144);
        expect(top(stageLayout(320, 568, undefined, 125)), name).toBeGreaterThan(125);
        expect(small.characterShare).toBeLessThan(stageLayout(320, 568).characterShare);
        // and no smaller than a seventh of the height, whatever the column
        expect(stageLayout(320, 568, undefined, 300).characterShare).toBeCloseTo(0.14, 6);
      } finally {
        sim.free();
      }
    }
  });

  test('a tall stage puts the square under the ground, a wide one beside the character', () => {
    const phone = stageLayout(390, 844);
    expect(phone.square.y).toBeGreaterThan(phone.groundY);
    const desk = stageLayout(1280, 720);
    expect(desk.square.x).toBeGreaterThan(desk.characterX);
    expect(desk.square.y + desk.square.size).toBeLessThanOrEqual(desk.groundY);
  });

  test('on a phone the player, which shows no guide\'s card, keeps no room for one: its square is the width\'s', () => {
    const live = stageLayout(390, 844, 100, 110);
    const player = stageLayout(390, 844, 100, 110, 0);
    expect(player.groundY).toBe(live.groundY);
    expect(player.square.size).toBeGreaterThan(live.square.size);
    expect(player.square.size).toBe(390 - 32);
    expect(player.square.y + player.square.size).toBeLessThanOrEqual(844 - 100);
  });

  test('a low stage keeps its ground line above the bar as drawn (an embedded player\'s two rows in a 480 × 300 frame)', () => {
    const low = stageLayout(480, 300, 79);
    expect(low.groundY).toBeLessThanOrEqual(300 - 79);
    expect(low.square.y + low.square.size).toBeLessThanOrEqual(low.groundY + 1e-9);
    // a desktop's ground stays at four fifths of the height
    expect(stageLayout(1280, 720, 52).groundY).toBe(576);
  });

  test('a phone\'s short stage above its open drawer keeps the square under the status column, its foot on the ground; where the column stands higher the square stays centred', () => {
    // 390 px wide, 404 px over the drawer; the status box and legend reach 145 px down, over all of the width
    const open = stageLayout(390, 404, BAR_ROOM, 145);
    expect(open.square.y).toBeGreaterThanOrEqual(145);
    expect(open.square.y + open.square.size).toBeLessThanOrEqual(open.groundY + 1e-9);
    expect(open.square.size).toBe(stageLayout(390, 404).square.size);
    // a desktop's column (its bottom at 110 px) is higher than the centred square's top
    for (const [w, h] of [[1280, 720], [1024, 768], [844, 390]] as const) expect(stageLayout(w, h, BAR_ROOM, 110).square).toEqual(stageLayout(w, h).square);
  });
});
