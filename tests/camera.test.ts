// The camera follows terrain: across with the centre of mass and up and down with the surface under
// the character, so on the top of a flight of steps the character is drawn where it stands on the
// flat ground, and everything mapped world ↔ screen (the character, the ground, the miniatures)
// moves as one. On the flat ground it is the camera it was: the height it follows is exactly 0.
import { beforeAll, describe, expect, it } from 'vitest';
import { CameraRig, FOLLOW_SECONDS, followHeight, screenToWorld, worldToScreen, type Camera } from '../web/core/camera';
import { characterExtent, parseCharacterDrawing } from '../web/core/character';
import { layoutMiniatures, type LayoutOptions } from '../web/core/predictions/miniature-layout';
import type { Prediction } from '../web/core/predictions/predictions';
import { characterPpm, stageLayout } from '../web/core/stage-layout';
import { surfaceUnder, worldShape } from '../web/core/world';
import { Sim } from '../web/physics';
import { loadWasm } from './support/wasm';

beforeAll(loadWasm);

const luxo = () => parseCharacterDrawing(Sim.characterSpec('luxo'));

/** The camera a 390 × 844 phone frames Luxo with, `y` the height it follows. */
function phoneCamera(x: number, y: number): Camera {
  const stage = stageLayout(390, 844);
  const standing = new Sim('luxo');
  const ppm = characterPpm(stage, characterExtent(luxo(), standing.linkPoses()));
  standing.free();
  return { x, y, ppm, groundY: stage.groundY, centerX: stage.characterX, width: 390 };
}

/** Luxo standing still at `x` in `world`, settled on whatever is under it. */
function standingAt(world: string, x: number, rise: number): Sim {
  const sim = Sim.withWorld('luxo', world);
  sim.setMapping('hop');
  sim.placeCom(x, sim.com()[1]! + rise);
  sim.step(360);
  return sim;
}

describe('the camera and terrain', () => {
  it('on the flat ground the height it follows is exactly 0 and the map is the one it always was', () => {
    const rig = new CameraRig();
    const sim = new Sim('luxo');
    const d = luxo();
    for (let k = 0; k < 120; k++) {
      sim.setInput(0.5 + 0.4 * Math.sin(k / 7), (k % 30) / 30);
      sim.step(3);
      const e = characterExtent(d, sim.linkPoses());
      const at = rig.update(1, sim.com()[0]!, 1 / 60, followHeight(worldShape(sim), e.minX, e.maxX));
      expect(at.y).toBe(0);
    }
    sim.free();
    const cam = phoneCamera(0.3, 0);
    for (const [wx, wy] of [[0.31, 0.2], [-1.5, 0], [2.25, -0.3]] as const) {
      const [sx, sy] = worldToScreen(cam, wx, wy);
      expect(sy).toBe(cam.groundY - wy * cam.ppm);
      expect(sx).toBe(cam.centerX + (wx - cam.x) * cam.ppm);
    }
  });

  it('on the top step Luxo is drawn where it stands on the flat ground: its head as high on the phone, its base on the ground line', () => {
    const d = luxo();
    const flat = standingAt('flat', 1.5, 0);
    const top = standingAt('steps', 1.5, 0.18);
    const onFlat = characterExtent(d, flat.linkPoses());
    const onTop = characterExtent(d, top.linkPoses());
    // it stands on the landing, 18 cm up
    expect(onTop.minY).toBeGreaterThan(0.17);
    const h = followHeight(worldShape(top), onTop.minX, onTop.maxX);
    expect(h).toBeCloseTo(0.18, 12);
    // the rig snaps to it on a new simulation, as it does across
    const rig = new CameraRig();
    expect(rig.update(7, top.com()[0]!, 1 / 60, h)).toEqual({ x: top.com()[0], y: h });
    const camTop = phoneCamera(top.com()[0]!, h), camFlat = phoneCamera(flat.com()[0]!, 0);
    const [, headTop] = worldToScreen(camTop, 0, onTop.maxY);
    const [, headFlat] = worldToScreen(camFlat, 0, onFlat.maxY);
    expect(Math.abs(headTop - headFlat)).toBeLessThan(1);
    expect(Math.abs(worldToScreen(camTop, 0, onTop.minY)[1] - camTop.groundY)).toBeLessThan(2);
    // a camera that did not follow would have drawn it 18 cm (about 80 px on the phone) higher
    expect(camTop.groundY - worldToScreen({ ...camTop, y: 0 }, 0, 0.18)[1]).toBeGreaterThan(70);
    // and the screen maps back to the same world
    const [wx, wy] = screenToWorld(camTop, ...worldToScreen(camTop, 1.62, 0.31));
    expect(wx).toBeCloseTo(1.62, 12);
    expect(wy).toBeCloseTo(0.31, 12);
    flat.free();
    top.free();
  });

  it('a step up moves the view smoothly, without overshoot, and the same frames give the same view', () => {
    const follow = (frames: number[]) => {
      const rig = new CameraRig();
      rig.update(1, 0, 0, 0.12);
      return frames.map((s) => rig.update(1, 0, s, 0.18).y);
    };
    const frames = Array.from({ length: 150 }, (_, k) => (k % 3 === 0 ? 1 / 30 : 1 / 60));
    const ys = follow(frames);
    for (let k = 1; k < ys.length; k++) expect(ys[k]!).toBeGreaterThanOrEqual(ys[k - 1]!);
    expect(Math.max(...ys)).toBeLessThanOrEqual(0.18);
    // one frame covers a small part of the 6 cm; a time constant later it is most of the way
    expect(ys[0]! - 0.12).toBeLessThan(0.06 * 0.1);
    const t = frames.reduce((a, b) => a + b, 0);
    expect(0.18 - ys.at(-1)!).toBeCloseTo(0.06 * Math.exp(-t / FOLLOW_SECONDS), 9);
    expect(follow(frames)).toEqual(ys);
  });

  it('the height is the highest surface under the character: a straddled edge is the upper side, a pit only when it is wholly over it', () => {
    const sim = Sim.withWorld('luxo', 'ramp-gap');
    const shape = worldShape(sim);
    sim.free();
    // the gap is 3.4 … 3.65 m, 30 cm deep
    expect(surfaceUnder(shape, 3.45, 3.6)).toBe(-0.3);
    expect(surfaceUnder(shape, 3.3, 3.5)).toBe(0);
    expect(surfaceUnder(shape, 3.6, 3.7)).toBe(0);
    // up the ramp (0.5 → 1.5 m, to 12 cm): its higher end; over the plateau's corner: the plateau
    expect(surfaceUnder(shape, 0.9, 1.1)).toBeCloseTo(0.072, 12);
    expect(surfaceUnder(shape, 1.4, 1.6)).toBeCloseTo(0.12, 12);
    expect(followHeight(null, 0, 1)).toBe(0);
    expect(followHeight(shape, Number.POSITIVE_INFINITY, Number.NEGATIVE_INFINITY)).toBe(0);
  });

  it('a miniature of the character standing on the step stands on its own mark, as on the flat ground', () => {
    const d = luxo();
    const flat = standingAt('flat', 1.5, 0);
    const top = standingAt('steps', 1.5, 0.18);
    const prediction = (sim: Sim): Prediction => ({
      dx: 0, dy: 0, x: 0, y: 0, u: 0.5, v: 0.5, generation: 1, verdict: 'ordinary', failed: false, falling: false, highlighted: false,
      result: { stepsTaken: 1, failed: false, good: false, frames: 0, links: 4, strobe: new Float64Array(0), final: sim.linkPoses(), seconds: 0.35, simulated: 0.35, fallsAt: null, motion: null, hash: 'h', ms: 1 },
    });
    const e = characterExtent(d, flat.linkPoses());
    const o: LayoutOptions = { square: { x: 20, y: 400, size: 350 }, spacing: 75, standingHeight: e.maxY, standingWidth: e.maxX - e.minX, drawing: d, mainRootX: 0, offset: { dx: 0, dy: 0 }, showFailed: false };
    const onFlat = layoutMiniatures([prediction(flat)], { ...o, mainRootX: flat.linkPoses()[0]! }).items[0]!;
    const onTop = layoutMiniatures([prediction(top)], { ...o, mainRootX: top.linkPoses()[0]!, originY: 0.18 }).items[0]!;
    // the foot of its box on its ground mark (within the few mm the two stances differ)
    expect(Math.abs(onTop.box.y + onTop.box.h - onTop.ground.y)).toBeLessThan(1);
    expect(Math.abs(onTop.box.y - onFlat.box.y)).toBeLessThan(1);
    // without the height it would float 18 cm (at the miniature's scale) above it
    const floating = layoutMiniatures([prediction(top)], { ...o, mainRootX: top.linkPoses()[0]! }).items[0]!;
    expect(floating.box.y + floating.box.h).toBeLessThan(onTop.box.y + onTop.box.h - 5);
    flat.free();
    top.free();
  });
});
