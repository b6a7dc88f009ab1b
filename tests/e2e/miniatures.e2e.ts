// The miniatures as the page draws them, for every character and mapping, on a desktop stage and
// on a phone held upright (touch): the boxes state() reports for the ordinary set and the
// mode-change previews may not cover each other, or the character's body, by more than 10 % of
// the smaller box. A screenshot of each goes to test-results/ to be looked at.
import { beforeAll, describe, expect, test } from 'vitest';
import { characterExtent, parseCharacterDrawing, type CharacterDrawing, type Extent } from '../../web/core/character';
import { characterPpm, stageLayout } from '../../web/core/stage-layout';
import type { GlimpseState, PredictionState } from '../../web/ui/automation';
import { Sim } from '../../web/physics';
import { loadWasm } from '../support/wasm';
import { browserSuite, manualClock, moveToInput, pause, screenshotPath, touchDrag, until, type App } from './browser';

const suite = browserSuite();

interface Box {
  x: number;
  y: number;
  w: number;
  h: number;
}

const MAX_SHARE = 0.1;

const overlap = (a: Box, b: Box) => {
  const w = Math.min(a.x + a.w, b.x + b.w) - Math.max(a.x, b.x);
  const h = Math.min(a.y + a.h, b.y + b.h) - Math.max(a.y, b.y);
  return w > 0 && h > 0 ? w * h : 0;
};
const area = (b: Box) => b.w * b.h;
const share = (a: Box, b: Box) => overlap(a, b) / Math.min(area(a), area(b));

interface Character {
  drawing: CharacterDrawing;
  standing: Extent;
  standingComX: number;
  mappings: string[];
}

const characters = new Map<string, Character>();

beforeAll(async () => {
  await loadWasm();
  for (const name of Sim.characters()) {
    const drawing = parseCharacterDrawing(Sim.characterSpec(name));
    const sim = new Sim(name);
    characters.set(name, { drawing, standing: characterExtent(drawing, sim.linkPoses()), standingComX: sim.com()[0]!, mappings: sim.mappings() });
    sim.free();
  }
});

/**
 * The character's box on the page, as the stage places it (the camera keeps its centre of mass
 * at characterX, its feet on the ground line): standing, and in the pose it has now.
 */
function bodies(c: Character, stage: ReturnType<typeof stageLayout>, s: GlimpseState, poses: number[]): Box[] {
  const ppm = characterPpm(stage, c.standing);
  const place = (e: Extent, comX: number): Box => ({ x: stage.characterX + (e.minX - comX) * ppm, y: stage.groundY - e.maxY * ppm, w: (e.maxX - e.minX) * ppm, h: (e.maxY - e.minY) * ppm });
  return [place(c.standing, c.standingComX), place(characterExtent(c.drawing, poses), s.com.x)];
}

async function choose(a: App, name: string, mapping: string): Promise<void> {
  for (let k = 0; k < 4 && (await a.state()).character !== name; k++) {
    const before = (await a.state()).character;
    await a.page.keyboard.press('c');
    await until(a, (s) => s.character !== before, 'the next character');
  }
  const s = await until(a, (x) => x.character === name, name);
  const index = s.mappings.indexOf(mapping);
  expect(index, `${name} has ${mapping}`).toBeGreaterThanOrEqual(0);
  if (s.mapping !== mapping) await a.page.keyboard.press(String(index + 1));
  await until(a, (x) => x.mapping === mapping, `${name}'s ${mapping}`);
}

/** Until both sets answer exactly this paused state and pointer, every sample drawn: the state. */
function settled(a: App, previews: boolean): Promise<GlimpseState> {
  const whole = (list: PredictionState[]) => list.length > 0 && list.every((p) => p.drawn && p.box !== null);
  return until(
    a,
    (s) =>
      s.paused &&
      s.predictionsCurrent &&
      s.generation === s.issuedGeneration &&
      whole(s.predictions) &&
      (previews ? s.alternates !== null && s.alternates.current && s.alternates.predictions.length === s.predictions.length && whole(s.alternates.predictions) : s.alternates === null),
    'the predictions and previews of this moment',
    15_000,
    (s) => ({ paused: s.paused, current: s.predictionsCurrent, n: s.predictions.length, alternates: s.alternates && { current: s.alternates.current, n: s.alternates.predictions.length } }),
  );
}

const CASES: [string, string][] = [['luxo', 'hop'], ['biped', 'squat'], ['biped', 'cossack'], ['biped', 'step'], ['cat', 'bound'], ['cat', 'trot']];
// at twice the pixels, as most screens now are, so the close-ups show what a person sees
const SIZES: { width: number; height: number; touch: boolean; deviceScaleFactor: number }[] = [
  { width: 1280, height: 720, touch: false, deviceScaleFactor: 2 },
  { width: 390, height: 844, touch: true, deviceScaleFactor: 2 },
];

describe('miniatures on the page', () => {
  for (const size of SIZES) {
    for (const [name, mapping] of CASES) {
      test(`${name} (${mapping}) at ${size.width} × ${size.height}${size.touch ? ', touch' : ''}: no miniature covers another or the body by more than 10 %`, async () => {
        const a = await suite.open(size);
        await manualClock(a);
        await choose(a, name, mapping);
        const start = await a.state();
        // the stage is the canvas (a docked panel may take a side of the window)
        const canvas = await a.page.evaluate(() => ({ w: document.getElementById('stage')!.clientWidth, h: document.getElementById('stage')!.clientHeight }));
        const stage = stageLayout(canvas.w, canvas.h);
        // the page's stage is the one laid out here
        expect(start.inputSquare.x).toBeCloseTo(stage.square.x, 6);
        expect(start.inputSquare.y).toBeCloseTo(stage.square.y, 6);
        expect(start.inputSquare.size).toBeCloseTo(stage.square.size, 6);
        // take hold of the input where the character holds it
        await moveToInput(a, start.input.u, start.input.v);
        if (size.touch) {
          // and a finger on the glass, low in the square, away from the samples: it drags from there
          const sq = start.inputSquare;
          const at = { x: sq.x + 0.15 * sq.size, y: sq.y + 0.92 * sq.size };
          await touchDrag(a, at, at, 1, false);
          await until(a, (s) => s.pointerType === 'touch' && s.clutch.grip === 'drag', 'the finger holding the input');
        }
        await pause(a);
        const c = characters.get(name)!;
        const hasPreviews = name !== 'luxo';
        const s = await settled(a, hasPreviews);
        expect(s.character).toBe(name);
        expect(s.mapping).toBe(mapping);
        expect(s.pattern).toBe('cross5');
        expect(s.spacing).toBe(75);
        const ordinary = s.predictions.map((p) => p.box!);
        const previews = (s.alternates?.predictions ?? []).map((p) => p.box!);
        if (hasPreviews) expect(previews.length).toBe(ordinary.length);
        const boxes = [...ordinary, ...previews];
        expect(boxes.length).toBeGreaterThanOrEqual(3);
        const poses = await a.page.evaluate(() => window.glimpse!.debug.mainPoses());
        const body = bodies(c, stage, s, poses);
        let worstPair = 0, worstBody = 0;
        boxes.forEach((b, i) => {
          expect(area(b)).toBeGreaterThan(0);
          for (const k of body) {
            worstBody = Math.max(worstBody, share(b, k));
            expect(share(b, k), `miniature ${i} over the body`).toBeLessThanOrEqual(MAX_SHARE);
          }
          for (let j = i + 1; j < boxes.length; j++) {
            worstPair = Math.max(worstPair, share(b, boxes[j]!));
            expect(share(b, boxes[j]!), `miniatures ${i} and ${j}`).toBeLessThanOrEqual(MAX_SHARE);
          }
        });
        // each preview is grouped with the ordinary miniature of its input: the same place, and
        // nearer to it than to any other
        const centre = (b: Box) => ({ x: b.x + b.w / 2, y: b.y + b.h / 2 });
        const dist = (p: Box, q: Box) => Math.hypot(centre(p).x - centre(q).x, centre(p).y - centre(q).y);
        s.alternates?.predictions.forEach((p, k) => {
          const own = s.predictions[k]!;
          expect([p.u, p.v]).toEqual([own.u, own.v]);
          expect(p.at).toEqual(own.at);
          for (const other of s.predictions) if (other !== own) expect(dist(p.box!, own.box!)).toBeLessThan(dist(p.box!, other.box!));
        });
        console.log(`${name} ${mapping} ${size.width}×${size.height}: ${ordinary.length} + ${previews.length} miniatures; worst overlap between two ${(100 * worstPair).toFixed(1)} %, with the body ${(100 * worstBody).toFixed(1)} %`);
        const shot = `glimpse-miniatures-${name}-${mapping}-${size.width}x${size.height}`;
        await a.page.screenshot({ path: screenshotPath(`${shot}.png`) });
        // and close up: the miniatures, the previews and their marker
        const x0 = Math.min(...boxes.map((b) => b.x)) - 30, y0 = Math.min(...boxes.map((b) => b.y)) - 30;
        const x1 = Math.max(...boxes.map((b) => b.x + b.w)) + 30, y1 = Math.max(...boxes.map((b) => b.y + b.h)) + 60;
        const offset = await a.page.evaluate(() => document.getElementById('stage')!.getBoundingClientRect().toJSON() as { x: number; y: number });
        const clip = { x: Math.max(0, offset.x + x0), y: Math.max(0, offset.y + y0), width: x1 - x0, height: y1 - y0 };
        await a.page.screenshot({ path: screenshotPath(`${shot}-closeup.png`), clip });
      });
    }
  }

  test('with automatic control on (three samples along u, the red dot among them), the miniatures and previews keep apart', async () => {
    const a = await suite.open();
    await manualClock(a);
    await choose(a, 'biped', 'squat');
    const start = await a.state();
    await moveToInput(a, start.input.u, start.input.v);
    // paused, control shows the input it would apply now
    await pause(a);
    await a.page.keyboard.press('a');
    await until(a, (s) => s.auto !== null && s.pattern === 'line3h', 'automatic control on');
    const s = await settled(a, true);
    expect(s.predictions.length).toBe(3);
    const boxes = [...s.predictions, ...s.alternates!.predictions].map((p) => p.box!);
    for (let i = 0; i < boxes.length; i++) for (let j = i + 1; j < boxes.length; j++) expect(share(boxes[i]!, boxes[j]!)).toBeLessThanOrEqual(MAX_SHARE);
    await a.page.screenshot({ path: screenshotPath('glimpse-miniatures-biped-auto-1280x720.png') });
  });
});
