// Where the miniatures go: each in the cell above its input point (through the current square),
// sized from the character's width and height, the mode-change previews in the same cell, one
// scale for the set, clear of the character's body; culled or ordered by verdict. Then, for every
// character with the real wasm at both stage shapes, every drawn box against every other and
// against the body.
import { beforeAll, describe, expect, test } from 'vitest';
import { characterExtent, parseCharacterDrawing, type CharacterDrawing, type Extent } from '../web/core/character';
import { inputToPoint } from '../web/core/input';
import {
  bodyBox, CELL_GAP, layoutMiniatures, miniatureScale, MOTION_CUE_MAX_SHARE, MOTION_CUE_S, planCell, type LayoutOptions, type MiniatureItem, type MiniatureLayout,
} from '../web/core/predictions/miniature-layout';
import { clearOf, labelPlace, overlapArea, type Box } from '../web/core/predictions/screen-box';
import { alternateMode, mirroredMappings } from '../web/core/predictions/mode-previews';
import { decodeRollout, type Prediction, type RolloutResult, type Verdict } from '../web/core/predictions/predictions';
import { DEFAULT_SPACING_PX, LOOKAHEAD_DEFAULT_S, samplesFor, type PatternName } from '../web/core/sampling';
import { characterPpm, stageLayout } from '../web/core/stage-layout';
import { Sim } from '../web/physics';
import { loadWasm } from './support/wasm';

beforeAll(loadWasm);

// ---- a made-up character: one rectangular link, so a pose is a box of any size anywhere

/** A drawing of one link: a w × h rectangle standing on the link's origin. */
function boxDrawing(w: number, h: number): CharacterDrawing {
  return { name: 'box', style: 'paper', links: [{ name: 'b', shapes: [{ kind: 'poly', points: [[-w / 2, 0], [w / 2, 0], [w / 2, h], [-w / 2, h]] }], far: false }], order: [0], pins: [] };
}

const square = { x: 100, y: 50, size: 400 };

function result(final: number[]): RolloutResult {
  return { stepsTaken: 1, failed: false, good: false, frames: 0, links: 1, strobe: new Float64Array(0), final: new Float64Array(final), seconds: 0.35, simulated: 0.35, fallsAt: null, motion: null, hash: 'h', ms: 1 };
}

/** A prediction at input (u, v) whose final pose puts the box's foot at world (x, y). */
function prediction(u: number, v: number, verdict: Verdict, at: [number, number] = [0, 0]): Prediction {
  const failed = verdict === 'failed';
  return { dx: 0, dy: 0, x: 0, y: 0, u, v, generation: 4, verdict, failed, falling: verdict === 'falling', highlighted: verdict === 'good', result: verdict === 'missing' ? null : result([at[0], at[1], 0]) };
}

/** A tall, narrow character (0.2 × 1 m, like the biped) and a long, low one (0.6 × 0.3 m, like the cat). */
const TALL = boxDrawing(0.2, 1);
const LONG = boxDrawing(0.6, 0.3);

const base: LayoutOptions = { square, spacing: 75, standingHeight: 1, standingWidth: 0.2, drawing: TALL, mainRootX: 0, offset: { dx: 0, dy: 0 }, showFailed: false };
const long: LayoutOptions = { ...base, standingHeight: 0.3, standingWidth: 0.6, drawing: LONG };

/** The cross of five inputs around the square's middle, 75 px apart. */
function cross(verdict: Verdict = 'ordinary', at?: (k: number) => [number, number]): Prediction[] {
  const d = 75 / square.size;
  return [[0, 0], [-d, 0], [d, 0], [0, d], [0, -d]].map(([du, dv], k) => prediction(0.5 + du!, 0.5 + dv!, verdict, at?.(k)));
}

/** The cell of an input point: the spacing × spacing above it, centred across. */
function cell(p: { x: number; y: number }, s: number): Box {
  return { x: p.x - s / 2, y: p.y - s, w: s, h: s };
}

function within(inner: Box, outer: Box, eps = 1e-9): boolean {
  return inner.x >= outer.x - eps && inner.y >= outer.y - eps && inner.x + inner.w <= outer.x + outer.w + eps && inner.y + inner.h <= outer.y + outer.h + eps;
}

const everything = (l: MiniatureLayout): MiniatureItem[] => [...l.items, ...l.alternates];

describe('miniature layout', () => {
  test('a standing miniature fills its cell up to the headroom, by height when tall and by width when long', () => {
    // tall and narrow: its height sets the size, under 0.9 × spacing
    const tall = miniatureScale(75, 1, 0.2);
    expect(tall * 1).toBeLessThan(0.9 * 75);
    expect(tall * 1).toBeGreaterThan(0.75 * 75);
    // long and low: its width does, and it is no wider than the cell leaves
    const longScale = miniatureScale(75, 0.3, 0.6);
    expect(longScale * 0.6).toBeLessThan((1 - CELL_GAP) * 75);
    expect(longScale * 0.6).toBeGreaterThan(0.75 * 75);
    // scaled by height alone (a caller that does not give the width), a standing one is 0.65 ×
    // spacing tall, and the long one would be far wider than a cell
    expect(miniatureScale(75, 0.3) * 0.3).toBeCloseTo(0.65 * 75, 9);
    expect(miniatureScale(75, 0.3) * 0.6).toBeGreaterThan(75);
    // it all scales with the spacing
    expect(miniatureScale(150, 0.3, 0.6)).toBeCloseTo(2 * longScale, 9);
  });

  test('with previews, a tall character shares its cell side by side and a long one one above the other', () => {
    expect(planCell(75, 0.2, 1, false).arrangement).toBe('alone');
    const tall = planCell(75, 0.2, 1, true), low = planCell(75, 0.6, 0.3, true);
    expect(tall.arrangement).toBe('beside');
    expect(low.arrangement).toBe('above');
    for (const plan of [tall, low]) {
      // both slots inside the cell and apart
      const c = cell({ x: 0, y: 0 }, 75);
      expect(within(plan.ordinary, c)).toBe(true);
      expect(within(plan.preview!, c)).toBe(true);
      expect(overlapArea(plan.ordinary, plan.preview!)).toBe(0);
    }
    // the other way round each would be smaller: the tall one is taller than a stacked slot, the
    // long one wider than a side-by-side slot
    const half = ((1 - CELL_GAP) * 75) / 1.85;
    expect(tall.scale * 1).toBeGreaterThan(half);
    expect(low.scale * 0.6).toBeGreaterThan(half);
  });

  test('each stands on its input point in the current square, the main character\'s root x there', () => {
    const l = layoutMiniatures([prediction(0.25, 0.75, 'ordinary', [1.5, 0]), prediction(1, 0, 'good', [1.5, 0])], { ...base, mainRootX: 1.5 });
    expect(l.originX).toBe(1.5);
    expect(l.lifted).toBe(false);
    expect(l.items.map((i) => [i.input, i.at, i.anchor])).toEqual([
      [{ x: 200, y: 150 }, { x: 200, y: 150 }, { x: 200, y: 150 }],
      [{ x: 500, y: 450 }, { x: 500, y: 450 }, { x: 500, y: 450 }],
    ]);
    // the drawn box is the pose's, standing on the point, its ground through the point
    const b = l.items[0]!.box;
    expect(b.x + b.w / 2).toBeCloseTo(200, 9);
    expect(b.y + b.h).toBeCloseTo(150, 9);
    expect(b.h).toBeCloseTo(l.scale * 1, 9);
    expect(l.items[0]!.ground.y).toBe(150);
    expect(l.items[0]!.ground.x0).toBeLessThan(200);
    expect(l.items[0]!.ground.x1).toBeGreaterThan(200);
  });

  test('a prediction keeps its displacement and its flight as far as its cell allows', () => {
    const s = 75;
    const l = layoutMiniatures([prediction(0.5, 0.5, 'ordinary', [0.05, 0]), prediction(0.5, 0.3, 'ordinary', [3, 0]), prediction(0.5, 0.7, 'ordinary', [0, 0.04])], base);
    const [near, far, up] = l.items as [MiniatureItem, MiniatureItem, MiniatureItem];
    // a small step forward lands right of the point by that much
    expect(near.anchor).toEqual(near.input);
    expect(near.box.x + near.box.w / 2 - near.input.x).toBeCloseTo(0.05 * l.scale, 9);
    // a long way off is held at the cell's edge, never in the neighbour's
    expect(far.box.x + far.box.w).toBeCloseTo(far.input.x + (s * (1 - CELL_GAP)) / 2, 9);
    // a little off the ground floats above its point
    expect(up.box.y + up.box.h).toBeCloseTo(up.input.y - 0.04 * l.scale, 9);
    for (const i of l.items) expect(within(i.box, cell(i.input, s))).toBe(true);
  });

  test('a pose bigger than its slot shrinks the whole set, previews alike, until it fits', () => {
    const wide = boxDrawing(1.6, 0.8); // eight times the standing width: wider than the cell at the standing scale
    const o = { ...base, drawing: wide };
    const alone = layoutMiniatures(cross(), base), fitted = layoutMiniatures(cross(), o);
    expect(fitted.scale).toBeLessThan(alone.scale);
    for (const i of fitted.items) expect(within(i.box, cell(i.input, 75))).toBe(true);
    const pairs = layoutMiniatures(cross(), { ...o, alternates: cross() });
    expect(pairs.altScale / pairs.scale).toBeCloseTo(0.85, 9);
    for (const i of everything(pairs)) expect(within(i.box, cell(i.input, 75))).toBe(true);
  });

  test('a fallen one too long for its slot, drawn faint, shrinks alone: the set keeps the scale of those standing', () => {
    // two links, one over the other while standing; the fallen one's second link lies 1.5 m off
    const two: CharacterDrawing = { ...TALL, links: [TALL.links[0]!, { ...TALL.links[0]!, name: 'c' }], order: [0, 1] };
    const twice = (p: Prediction, second: [number, number]): Prediction => ({ ...p, result: { ...p.result!, links: 2, final: new Float64Array([...p.result!.final, second[0], second[1], 0]) } });
    const standing = cross().map((p) => twice(p, [0, 0]));
    const lying = twice(prediction(0.8, 0.2, 'failed'), [1.5, 0]);
    const o = { ...base, drawing: two };
    const alone = layoutMiniatures(standing, o);
    const l = layoutMiniatures([...standing, lying], { ...o, showFailed: true });
    expect(l.scale).toBe(alone.scale);
    const faint = l.items.find((i) => i.look === 'failed')!;
    expect(faint.scale).toBeLessThan(l.scale);
    expect(within(faint.box, cell(faint.input, 75))).toBe(true);
    for (const i of l.items.filter((x) => x.look !== 'failed')) expect(i.scale).toBe(l.scale);
  });

  test('failed ones are culled unless shown faint; timed-out ones are never drawn; good ones on top', () => {
    const set = [prediction(0.5, 0.5, 'good'), prediction(0.3, 0.5, 'failed'), prediction(0.7, 0.5, 'ordinary'), prediction(0.5, 0.7, 'missing')];
    expect(layoutMiniatures(set, base).items.map((i) => i.look)).toEqual(['ordinary', 'good']);
    expect(layoutMiniatures(set, { ...base, showFailed: true }).items.map((i) => i.look)).toEqual(['failed', 'ordinary', 'good']);
    const alts = layoutMiniatures([], { ...base, alternates: set, showFailed: true }).alternates;
    expect(alts.map((i) => i.look)).toEqual(['failed', 'ordinary', 'good']);
  });

  test('a pose about to fall is drawn with its own look, over the ordinary ones and under the good', () => {
    const set = [prediction(0.5, 0.5, 'good'), prediction(0.3, 0.5, 'falling'), prediction(0.7, 0.5, 'ordinary')];
    expect(layoutMiniatures(set, base).items.map((i) => i.look)).toEqual(['ordinary', 'falling', 'good']);
  });

  test('a culled sample leaves a mark in its own cell, moved with the set; none when falls are drawn faint', () => {
    const set = [prediction(0.5, 0.5, 'ordinary'), prediction(0.3, 0.5, 'failed'), prediction(0.7, 0.5, 'failed')];
    const l = layoutMiniatures(set, base);
    expect(l.culled.map((c) => [c.u, c.v])).toEqual([[0.3, 0.5], [0.7, 0.5]]);
    for (const c of l.culled) {
      const input = inputToPoint({ u: c.u, v: c.v }, square);
      expect(within({ x: c.at.x, y: c.at.y, w: 0, h: 0 }, cell(input, 75))).toBe(true);
      // above its point, where a figure standing there would be
      expect(c.at.y).toBeLessThan(input.y);
    }
    const lifted = layoutMiniatures(set, { ...base, offset: { dx: 0, dy: -40 } });
    expect(lifted.culled.map((c) => c.at.y)).toEqual(l.culled.map((c) => c.at.y - 40));
    expect(layoutMiniatures(set, { ...base, showFailed: true }).culled).toEqual([]);
  });

  test('the motion cue runs from the pose\'s centre of mass along its velocity, 0.2 s of it, capped in its cell', () => {
    const withMotion = (vx: number, vy: number): Prediction => {
      const p = prediction(0.5, 0.5, 'ordinary');
      return { ...p, result: { ...p.result!, motion: { com: [0, 0.5], velocity: [vx, vy] } } };
    };
    const slow = layoutMiniatures([withMotion(0.5, 0)], base).items[0]!;
    const m = slow.motion!;
    // the centre of mass, 0.5 m up, drawn at the item's scale above its anchor
    expect(m.from.x).toBeCloseTo(slow.anchor.x, 9);
    expect(m.from.y).toBeCloseTo(slow.anchor.y - 0.5 * slow.scale, 9);
    expect(m.to.x - m.from.x).toBeCloseTo(0.5 * MOTION_CUE_S * slow.scale, 9);
    expect(m.to.y).toBeCloseTo(m.from.y, 9);
    // falling fast: down on screen, and no longer than its share of the spacing
    const fast = layoutMiniatures([withMotion(0, -20)], base).items[0]!.motion!;
    expect(fast.to.y).toBeGreaterThan(fast.from.y);
    expect(Math.hypot(fast.to.x - fast.from.x, fast.to.y - fast.from.y)).toBeCloseTo(MOTION_CUE_MAX_SHARE * 75, 9);
    expect(layoutMiniatures([prediction(0.5, 0.5, 'ordinary')], base).items[0]!.motion).toBeNull();
  });

  test('previews share their input\'s cell: beside a tall character, above a long one, on the same input', () => {
    for (const [o, side] of [[base, 'beside'], [long, 'above']] as const) {
      const l = layoutMiniatures(cross(), { ...o, alternates: cross() });
      expect(l.arrangement).toBe(side);
      expect(l.alternates).toHaveLength(5);
      l.alternates.forEach((p, k) => {
        const mine = l.items[k]!;
        expect(p.input).toEqual(mine.input);
        expect(p.at).toEqual(mine.at);
        expect(within(p.box, cell(p.input, 75))).toBe(true);
        if (side === 'beside') {
          expect(p.box.x).toBeGreaterThanOrEqual(mine.box.x + mine.box.w);
          // the pair stands on one ground, the input between their feet
          expect(p.ground.y).toBe(mine.ground.y);
          expect(mine.box.x + mine.box.w).toBeLessThanOrEqual(p.input.x);
          expect(p.box.x).toBeGreaterThanOrEqual(p.input.x);
        } else {
          expect(p.box.y + p.box.h).toBeLessThanOrEqual(mine.box.y);
          expect(p.ground.y).toBeLessThan(mine.ground.y);
        }
        // legible: most of the ordinary one's size
        expect(Math.max(p.box.w, p.box.h)).toBeGreaterThan(0.8 * Math.max(mine.box.w, mine.box.h));
      });
    }
  });

  test('room for the previews is kept before they arrive, so the ordinary set does not jump when they do', () => {
    const waiting = layoutMiniatures(cross(), { ...base, paired: true });
    const arrived = layoutMiniatures(cross(), { ...base, alternates: cross() });
    expect(waiting.items.map((i) => i.box)).toEqual(arrived.items.map((i) => i.box));
  });

  test('a set that would reach into the body moves as one, by the least distance, and keeps its leader lines', () => {
    const plain = layoutMiniatures(cross(), base);
    // a body right above the top row's point, reaching 40 px down to it: into the top miniature
    const top = plain.items.find((i) => i.prediction.v > 0.6)!;
    const body: Box = { x: top.input.x - 20, y: top.input.y - 200, w: 40, h: 160 };
    const l = layoutMiniatures(cross(), { ...base, keepOut: body });
    expect(l.lifted).toBe(true);
    for (const i of l.items) {
      expect(overlapArea(i.box, body)).toBe(0);
      // the inputs stay; each stands where the set moved to
      expect(i.at).toEqual({ x: i.input.x + l.shift.dx, y: i.input.y + l.shift.dy });
    }
    // as one: every box moved by the same amount
    l.items.forEach((i, k) => {
      expect(i.box.x - plain.items[k]!.box.x).toBeCloseTo(l.shift.dx, 9);
      expect(i.box.y - plain.items[k]!.box.y).toBeCloseTo(l.shift.dy, 9);
    });
    // the least move (with the margin kept): down here, less than either way sideways
    const down = body.y + body.h + 4 - top.box.y;
    expect(down).toBeLessThan(body.x + body.w + 4 - top.box.x);
    expect(down).toBeLessThan(top.box.x + top.box.w - (body.x - 4));
    expect(l.shift.dx).toBe(0);
    expect(l.shift.dy).toBeCloseTo(down, 9);
    // nothing in the way, nothing moves
    expect(layoutMiniatures(cross(), { ...base, keepOut: { x: 0, y: 0, w: 50, h: 50 } }).lifted).toBe(false);
  });

  test('clearOf: the least move along one axis that clears every box', () => {
    const k: Box = { x: 0, y: 0, w: 10, h: 10 };
    expect(clearOf([{ x: 20, y: 0, w: 5, h: 5 }], k)).toEqual({ dx: 0, dy: 0 });
    expect(clearOf([{ x: 8, y: 2, w: 5, h: 5 }], k)).toEqual({ dx: 2, dy: 0 });
    expect(clearOf([{ x: 2, y: 9, w: 5, h: 5 }], k)).toEqual({ dx: 0, dy: 1 });
    // the first free place may be past a second box
    const d = clearOf([{ x: 8, y: 0, w: 4, h: 4 }, { x: -2, y: 0, w: 4, h: 20 }], k);
    for (const b of [{ x: 8, y: 0, w: 4, h: 4 }, { x: -2, y: 0, w: 4, h: 20 }]) expect(overlapArea({ ...b, x: b.x + d.dx, y: b.y + d.dy }, k)).toBe(0);
  });

  test('a pen\'s lift moves the set; the inputs stay', () => {
    const l = layoutMiniatures([prediction(0.5, 0.5, 'ordinary')], { ...base, offset: { dx: 0, dy: -40 } });
    expect(l.lifted).toBe(true);
    expect(l.items[0]!.input).toEqual({ x: 300, y: 250 });
    expect(l.items[0]!.at).toEqual({ x: 300, y: 210 });
  });

  test('the set\'s label goes under the set, over it when the bottom is taken, and never on the dot', () => {
    const fp: Box = { x: 100, y: 100, w: 200, h: 150 };
    const size = { w: 80, h: 19 };
    const stage: Box = { x: 0, y: 0, w: 1000, h: 1000 };
    const under = labelPlace(fp, size, stage);
    expect(under.y).toBeGreaterThan(250);
    expect(under.x + under.w / 2).toBeCloseTo(200, 9);
    // the stage ends just under the set
    expect(labelPlace(fp, size, { ...stage, h: 260 }).y + size.h).toBeLessThan(100);
    // automatic control's dot right where the label would go
    const dot = { x: 200, y: under.y + 5, r: 10 };
    const moved = labelPlace(fp, size, stage, [dot]);
    expect(overlapArea(moved, { x: dot.x - dot.r, y: dot.y - dot.r, w: 2 * dot.r, h: 2 * dot.r })).toBe(0);
  });
});

// ---- every character, the real physics, the stage's own layout

const SIZES: [number, number][] = [[1280, 720], [390, 844]];
const PATTERNS: PatternName[] = ['cross5', 'grid9'];
/** A drawn box may share this much of the smaller box's area with another, or with the body. */
const MAX_SHARE = 0.1;

interface Character {
  name: string;
  drawing: CharacterDrawing;
  standing: Extent;
  comX: number;
  spec: string;
}

function characterOf(name: string): Character {
  const spec = Sim.characterSpec(name);
  const drawing = parseCharacterDrawing(spec);
  const sim = new Sim(name);
  try {
    return { name, drawing, standing: characterExtent(drawing, sim.linkPoses()), comX: sim.com()[0]!, spec };
  } finally {
    sim.free();
  }
}

/** The standing character's box where the stage puts it: its centre of mass at characterX, on the ground. */
function standingBody(c: Character, w: number, h: number): Box {
  const stage = stageLayout(w, h);
  const ppm = characterPpm(stage, c.standing);
  const e = c.standing;
  return { x: stage.characterX + (e.minX - c.comX) * ppm, y: stage.groundY - e.maxY * ppm, w: (e.maxX - e.minX) * ppm, h: (e.maxY - e.minY) * ppm };
}

/** The set's predictions from `snapshot`, for the samples of `pattern` around `cursor`: each held for the look-ahead. */
function predict(sim: Sim, snapshot: Uint8Array, mode: { mirror?: boolean; mapping?: string } | null, pattern: PatternName, cursor: { x: number; y: number }, sq: { x: number; y: number; size: number }): Prediction[] {
  return samplesFor(pattern, cursor, DEFAULT_SPACING_PX, { x: sq.x, y: sq.y, width: sq.size, height: sq.size }).map((s) => {
    sim.restore(snapshot);
    if (mode?.mirror !== undefined) sim.setMirror(mode.mirror);
    if (mode?.mapping !== undefined) sim.setMapping(mode.mapping);
    const r = decodeRollout(sim.rollout(s.u, s.v, LOOKAHEAD_DEFAULT_S, 0));
    const res: RolloutResult = { ...r, final: r.final.slice(), strobe: r.strobe.slice(), seconds: 0, simulated: 0, fallsAt: null, motion: null, hash: '', ms: 0 };
    return { ...s, generation: 1, verdict: r.failed ? 'failed' : r.good ? 'good' : 'ordinary', failed: r.failed, falling: false, highlighted: r.good, result: res };
  });
}

interface Measured {
  what: string;
  layout: MiniatureLayout;
  body: Box;
}

/**
 * Every layout the live screen would draw for `c`: each mapping (and the previews of the switch one
 * key away), each stage size and pattern, around the character's own input and around inputs all
 * over the square (its corners and edges, where the cells reach out of it), from the standing
 * state and from one in motion.
 */
function layoutsOf(c: Character): Measured[] {
  const out: Measured[] = [];
  const sim = new Sim(c.name);
  try {
    const neutral = Array.from(sim.input()) as [number, number];
    const mirrored = mirroredMappings(c.spec);
    const initial = sim.snapshot();
    for (const mapping of sim.mappings()) {
      sim.restore(initial);
      sim.setMapping(mapping);
      const standing = sim.snapshot();
      // in motion: a quarter second towards a far corner of the square
      sim.setInput(0.85, 0.15);
      sim.step(Math.round(0.25 / sim.dt));
      const moving = sim.snapshot();
      const mode = alternateMode(sim.mappings(), mapping, sim.mirror(), mirrored);
      for (const [state, snapshot] of [['standing', standing], ['moving', moving]] as const) {
        sim.restore(snapshot);
        const rootX = sim.linkPoses()[0]!;
        for (const [w, h] of SIZES) {
          const stage = stageLayout(w, h);
          const sq = stage.square;
          const inputs: [number, number][] = [neutral, [0.5, 0.5], [0, 0], [1, 1], [0, 1], [1, 0], [0.5, 1], [0.5, 0], [0, 0.5], [1, 0.5]];
          for (const pattern of PATTERNS) {
            for (const [u, v] of inputs) {
              const cursor = inputToPoint({ u, v }, sq);
              const ordinary = predict(sim, snapshot, null, pattern, cursor, sq);
              const previews = mode ? predict(sim, snapshot, mode.mode, pattern, cursor, sq) : [];
              const layout = layoutMiniatures(ordinary, {
                square: sq,
                spacing: DEFAULT_SPACING_PX,
                standingHeight: c.standing.maxY - Math.min(0, c.standing.minY),
                standingWidth: c.standing.maxX - c.standing.minX,
                drawing: c.drawing,
                mainRootX: rootX,
                offset: { dx: 0, dy: 0 },
                showFailed: true,
                paired: mode !== null,
                alternates: previews,
                keepOut: bodyBox(stage, c.standing),
              });
              out.push({ what: `${c.name} ${mapping} ${state} ${w}×${h} ${pattern} at (${u}, ${v})`, layout, body: standingBody(c, w, h) });
            }
          }
        }
      }
    }
  } finally {
    sim.free();
  }
  return out;
}

const area = (b: Box) => b.w * b.h;

describe('every character\'s miniatures on the stage', () => {
  const names = () => Sim.characters();

  test('the characters are there, and the biped and the cat have previews', async () => {
    await loadWasm();
    expect(names()).toEqual(expect.arrayContaining(['luxo', 'biped', 'cat']));
  });

  for (const name of ['luxo', 'biped', 'cat']) {
    test(`${name}: no two drawn miniatures, and no miniature and the body, share more than 10 %`, async () => {
      await loadWasm();
      expect(names()).toContain(name);
      const c = characterOf(name);
      const layouts = layoutsOf(c);
      let worstPair = 0, worstBody = 0, drawn = 0, previews = 0;
      for (const { what, layout, body } of layouts) {
        const all = everything(layout);
        drawn += all.length;
        previews += layout.alternates.length;
        for (let i = 0; i < all.length; i++) {
          const a = all[i]!.box;
          expect(area(a), `${what}: an empty box`).toBeGreaterThan(0);
          const withBody = overlapArea(a, body) / Math.min(area(a), area(body));
          worstBody = Math.max(worstBody, withBody);
          expect(withBody, `${what}: miniature ${i} over the body`).toBeLessThanOrEqual(MAX_SHARE);
          for (let j = i + 1; j < all.length; j++) {
            const b = all[j]!.box;
            const share = overlapArea(a, b) / Math.min(area(a), area(b));
            worstPair = Math.max(worstPair, share);
            expect(share, `${what}: miniatures ${i} and ${j}`).toBeLessThanOrEqual(MAX_SHARE);
          }
        }
        // each miniature stays in the cell of the input that produces it, where the set stands
        for (const i of all) expect(within(i.box, cell(i.at, DEFAULT_SPACING_PX), 1e-6), `${what}: out of its cell`).toBe(true);
        // and stands on its input, unless the set had to move off the body (then leader lines)
        if (!layout.lifted) for (const i of all) expect(i.at).toEqual(i.input);
      }
      expect(drawn).toBeGreaterThan(layouts.length * 3);
      if (name === 'luxo') expect(previews).toBe(0);
      else expect(previews).toBeGreaterThan(layouts.length * 3);
      console.log(`${name}: ${layouts.length} layouts, ${drawn} miniatures (${previews} previews); worst overlap between two ${(100 * worstPair).toFixed(1)} %, with the body ${(100 * worstBody).toFixed(1)} %`);
    });
  }

  // two miniatures share a cell: a pose as wide as it is tall (the Cossack sunk onto one leg, the
  // other kicked out) can be no bigger than about half the cell; from a standing start nothing is
  // smaller than that, and a preview is never less than 0.85 of the ordinary scale (the 25 px
  // sticks were 0.55). A character in mid-tumble, lying across its whole slot, shrinks its set more.
  test('legible: from standing, every ordinary miniature is at least 0.38 × spacing in its long dimension, every preview 0.32 ×', async () => {
    await loadWasm();
    for (const name of names()) {
      for (const { what, layout } of layoutsOf(characterOf(name))) {
        if (layout.alternates.length > 0) expect(layout.altScale / layout.scale).toBeCloseTo(0.85, 9);
        if (!what.includes(' standing ')) continue;
        for (const i of layout.items) expect(Math.max(i.box.w, i.box.h), `${what}`).toBeGreaterThanOrEqual(0.38 * DEFAULT_SPACING_PX);
        for (const i of layout.alternates) expect(Math.max(i.box.w, i.box.h), `${what}`).toBeGreaterThanOrEqual(0.32 * DEFAULT_SPACING_PX);
      }
    }
  });
});
