// The mapping editor's core against the real physics: a mapping built through the draft API
// saves, reloads from storage into a fresh Sim and drives the character; hostile storage and JSON
// are refused with clear messages; the drag kinematics agree with the Sim's own; a performance
// with a custom mapping travels in a link and replays to the same hash; and while the editor is
// open the body holds still (posing is kinematic) and nothing is recorded, whatever key pose is
// chosen, and closing leaves the performance where it was.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { afterEach, describe, expect, test } from 'vitest';
import { freedAfterEach } from './support/sims';
import { MemoryStorage, refusingStorage } from './support/storage';
import { loadWasm } from './support/wasm';
import { Sim } from '../web/physics';
import { MappingDraft, gridInput, nearestGridPoint } from '../web/core/mapping/draft';
import { dragAngle, grabOffset, groundedRootY, jointAngleIn, jointPivot, keyPosePoses, nearestJoint, pickJoint, standingPoses } from '../web/core/mapping/posing';
import { maxMappings, PREVIEW_NAME, STORAGE_PREFIX, editorSpec, nameProblem, type EditorSpec } from '../web/core/mapping/spec';
import { openEditor, sessionEditorHost } from '../web/core/mapping/on-session';
import { TRIAL_SECONDS } from '../web/core/mapping/trial';
import { toWorld } from '../web/core/character';
import { Session } from '../web/core/session';
import { defaultSettings, Preferences } from '../web/core/preferences';
import { simPhysics } from '../web/core/sim-physics';
import { commands } from '../web/ui/commands';
import { compiledPhysics } from './support/delayed-workers';
import { liveRig, type LiveRig, type RigOptions } from './support/live-harness';
import { CustomMappings } from '../web/core/mapping/store';
import { startRecording } from '../web/core/recording';
import { screenToWorld } from '../web/core/camera';
import { BLANK, EditorSession } from '../web/core/mapping/editing';
import { KEY_POSE_PX, keyPoseAt } from '../web/ui/mapping-editor/overlay';
import { mountMappingEditor } from '../web/ui/mapping-editor/panel';
import { Recorder } from '../web/core/recording/recorder';
import { fromFragment, toFragment } from '../web/core/recording/link';
import { replay } from '../web/core/recording/replay';
import { decodeRollout } from '../web/core/predictions/predictions';
import { createContext, handleRequest, type RolloutContext } from '../web/workers/rollout';
import type { ResultsReply, WireResult } from '../web/workers/protocol';

// the cases below are listed from the characters' data, so the physics loads before collection
await loadWasm();

const { sim } = freedAfterEach();


const specOf = (c: string) => Sim.characterSpec(c);
const spec = (c: string): EditorSpec => editorSpec(Sim.characterSpec(c));
const deg = (rad: number) => (rad * 180) / Math.PI;
const SECOND = 180; // steps: every character runs at dt = 1/180 s

/**
 * The luxo "nod": u turns the head from down-left to up-right, v does nothing, with a middle
 * column inserted and then edited, all through the draft API.
 */
function buildNod(): MappingDraft {
  const d = MappingDraft.blank(spec('luxo'));
  expect([d.nu, d.nv]).toEqual([2, 2]);
  for (const row of [0, 1]) {
    d.select(0, row);
    d.setAngle('neck', -60);
    d.select(1, row);
    d.setAngle('neck', 60);
  }
  expect(d.addColumn(1)).toBe(1);
  expect(d.nu).toBe(3);
  // inserted halfway between its neighbours
  expect(d.pose(1, 0)).toEqual([30, -70, 0]);
  d.select(1, 1);
  d.setAngle('neck', 30);
  d.setAngle('hinge', 20);
  d.name = 'nod';
  return d;
}

describe('the draft', () => {
  test('a blank draft holds the starting pose everywhere; grid points have their (u, v)', () => {
    const s = spec('luxo');
    const d = MappingDraft.blank(s, 3, 2);
    for (let row = 0; row < 2; row++) for (let col = 0; col < 3; col++) expect(d.pose(col, row)).toEqual([30, -70, 10]);
    expect(d.inputOf(0, 0)).toEqual([0, 0]);
    expect(d.inputOf(1, 1)).toEqual([0.5, 1]);
    expect(d.inputOf(2, 0)).toEqual([1, 0]);
    expect(gridInput(1, 1, 0, 0)).toEqual([0.5, 0.5]);
    expect(nearestGridPoint(3, 2, 0.3, 0.7)).toEqual({ col: 1, row: 1 });
    expect(nearestGridPoint(3, 2, 0.2, 0.2)).toEqual({ col: 0, row: 0 });
    expect(nearestGridPoint(3, 2, -5, 9)).toEqual({ col: 0, row: 1 });
    expect(nearestGridPoint(1, 1, 0.9, 0.1)).toEqual({ col: 0, row: 0 });
    expect(d.selectNearest(0.9, 0.1)).toEqual({ col: 2, row: 0 });
    expect(d.selected).toEqual({ col: 2, row: 0 });
  });

  test('its JSON is exactly what Sim.addMapping takes, and the Sim then targets the key poses', () => {
    const d = buildNod();
    const json = d.toJSON();
    expect(JSON.parse(json)).toEqual({
      name: 'nod',
      nu: 3,
      nv: 2,
      posesDeg: [
        [[30, -70, -60], [30, -70, 0], [30, -70, 60]],
        [[30, -70, -60], [20, -70, 30], [30, -70, 60]],
      ],
      mirror: [],
    });
    const s = sim('luxo');
    expect(s.addMapping(json)).toBe('nod');
    s.setMapping('nod');
    for (let row = 0; row < d.nv; row++) {
      for (let col = 0; col < d.nu; col++) {
        const [u, v] = d.inputOf(col, row);
        s.setInput(u, v);
        Array.from(s.targets()).forEach((t, i) => expect(deg(t)).toBeCloseTo(d.pose(col, row)[i], 9));
      }
    }
    // and back: the same draft, the same text
    expect(MappingDraft.fromJSON(spec('luxo'), json).toJSON()).toBe(json);
  });

  test('a copy of a built-in mapping keeps its key poses and mirror pairs, under its own name', () => {
    const s = spec('biped');
    const d = MappingDraft.copy(s, 'squat', 'deep squat');
    const squat = JSON.parse(Sim.characterSpec('biped')).mappings[0];
    expect(d.toMapping()).toEqual({ name: 'deep squat', nu: squat.nu, nv: squat.nv, posesDeg: squat.posesDeg, mirror: squat.mirror });
    // the draft is a copy: editing it leaves the spec alone
    d.setAngle('kneeL', -20);
    expect(s.builtIns[0].posesDeg[0][0][1]).toBe(-135);
    // blank biped drafts keep the mirror pairs, so Tab still swaps the legs
    expect(MappingDraft.blank(s).mirror).toEqual(squat.mirror);
  });

  test('angles clamp to the joint limits and keep 0.1°; unknown joints and non-numbers throw', () => {
    const d = MappingDraft.blank(spec('luxo'));
    expect(d.setAngle('elbow', 50)).toBe(20);
    expect(d.setAngle('elbow', -500)).toBe(-160);
    expect(d.setAngle(0, 12.3456)).toBe(12.3);
    expect(d.setAngle('neck', -0.01)).toBe(0);
    expect(Object.is(d.pose()[2], -0)).toBe(false);
    expect(d.pose()).toEqual([12.3, -160, 0]);
    expect(() => d.setAngle('knee', 1)).toThrow(/luxo has no joint "knee"/);
    expect(() => d.setAngle(3, 1)).toThrow(/no joint 3/);
    expect(() => d.setAngle('neck', Number.NaN)).toThrow(/must be a number/);
    expect(() => d.select(2, 0)).toThrow(/no grid point \(2, 0\) on a 2 × 2 grid/);
  });

  test('rows and columns: inserted halfway or copied at an edge, removed down to one, at most 16', () => {
    const d = MappingDraft.blank(spec('luxo'), 2, 1);
    d.select(0, 0);
    d.setAngle('hinge', 0);
    d.select(1, 0);
    d.setAngle('hinge', 90);
    expect(d.addColumn(1)).toBe(1);
    expect(d.pose(1, 0)[0]).toBe(45);
    // the selection follows its key pose
    expect(d.selected).toEqual({ col: 2, row: 0 });
    d.addColumn(3);
    expect(d.pose(3, 0)).toEqual(d.pose(2, 0));
    d.addRow(0);
    expect(d.nv).toBe(2);
    expect(d.pose(0, 0)).toEqual(d.pose(0, 1));
    expect(d.selected).toEqual({ col: 2, row: 1 });
    d.removeColumn(2);
    expect(d.nu).toBe(3);
    expect(d.selected).toEqual({ col: 2, row: 1 });
    d.removeRow(1);
    expect(d.nv).toBe(1);
    expect(() => d.removeRow(0)).toThrow(/at least one row/);
    expect(() => d.addColumn(9)).toThrow(/goes in at 0 … 3/);
    while (d.nu < 16) d.addColumn(d.nu);
    expect(() => d.addColumn(0)).toThrow(/at most 16 columns/);
    const s = sim('luxo');
    expect(s.addMapping(d.jsonAs('wide'))).toBe('wide');
  });

  test('names: 1–40 bytes, no clash with a built-in or another saved mapping, nothing reserved', () => {
    const ctx = { builtIns: ['hop'], customs: ['nod'] };
    expect(nameProblem('sway', ctx)).toBeNull();
    expect(nameProblem('', ctx)).toMatch(/Give the mapping a name/);
    expect(nameProblem(' sway', ctx)).toMatch(/start or end with a space/);
    expect(nameProblem('x'.repeat(40), ctx)).toBeNull();
    expect(nameProblem('x'.repeat(41), ctx)).toMatch(/at most 40/);
    // the physics counts bytes: 14 three-byte letters are 42
    expect(nameProblem('あ'.repeat(14), ctx)).toMatch(/at most 40/);
    expect(nameProblem('a\u0007b', ctx)).toMatch(/control characters/);
    expect(nameProblem('a\u202Eb', ctx)).toMatch(/control characters/);
    for (const bad of ['__proto__', 'constructor', 'prototype', 'toString', 'hasOwnProperty']) expect(nameProblem(bad, ctx)).toMatch(/reserved/);
    expect(nameProblem(PREVIEW_NAME, ctx)).toMatch(/editor's own/);
    expect(nameProblem('hop', ctx)).toMatch(/"hop" is a built-in mapping/);
    expect(nameProblem('HOP', ctx)).toMatch(/"hop" is a built-in mapping/);
    expect(nameProblem('nod', ctx)).toMatch(/custom mapping named "nod" exists/);
    expect(nameProblem('Nod', ctx)).toMatch(/custom mapping named "nod" exists/);
    // replacing is explicit, and only of the mapping named
    expect(nameProblem('nod', { ...ctx, replacing: 'nod' })).toBeNull();
    expect(nameProblem('hop', { ...ctx, replacing: 'hop' })).toMatch(/built-in/);
    const d = MappingDraft.blank(spec('luxo'));
    expect(() => d.toJSON()).toThrow(/Give the mapping a name/);
    d.name = 'hop';
    expect(d.nameProblem([])).toMatch(/built-in/);
  });

  const luxo = spec('luxo');
  const good = { name: 'g', nu: 1, nv: 1, posesDeg: [[[0, 0, 0]]] };
  const hostile: [string, unknown, RegExp][] = [
    ['not text', 42, /is not text/],
    ['not JSON', '{"name":', /is not valid JSON/],
    ['an array', '[1,2]', /is not an object/],
    ['null', 'null', /is not an object/],
    ['a __proto__ key', '{"__proto__":{"polluted":1},"name":"g","nu":1,"nv":1,"posesDeg":[[[0,0,0]]]}', /unknown field "__proto__"/],
    ['a constructor key', { ...good, constructor: 1 }, /unknown field "constructor"/],
    ['an unknown key', { ...good, colour: 'red' }, /unknown field "colour"/],
    ['no name', { ...good, name: undefined }, /name must be text/],
    ['a reserved name', { ...good, name: '__proto__' }, /reserved/],
    ['a long name', { ...good, name: 'n'.repeat(41) }, /at most 40/],
    ['the preview name', { ...good, name: PREVIEW_NAME }, /editor's own/],
    ['nu 0', { ...good, nu: 0, posesDeg: [[]] }, /"nu" must be a whole number from 1 to 16/],
    ['nu 17', { ...good, nu: 17 }, /"nu" must be a whole number from 1 to 16/],
    ['nv 1.5', { ...good, nv: 1.5 }, /"nv" must be a whole number/],
    ['nu a string', { ...good, nu: '1' }, /"nu" must be a whole number/],
    ['rows missing', { ...good, posesDeg: undefined }, /"posesDeg" must have 1 rows/],
    ['a short row', { ...good, nu: 2 }, /posesDeg\[0\] must have 2 poses/],
    ['a short pose', { ...good, posesDeg: [[[0, 0]]] }, /posesDeg\[0\]\[0\] must have 3 angles, one per joint \(hinge, elbow, neck\)/],
    ['a string angle', { ...good, posesDeg: [[[0, '0', 0]]] }, /posesDeg\[0\]\[0\]\[1\] is not a finite number/],
    ['a null angle (NaN in JSON)', '{"name":"g","nu":1,"nv":1,"posesDeg":[[[0,null,0]]]}', /posesDeg\[0\]\[0\]\[1\] is not a finite number/],
    ['a huge angle', { ...good, posesDeg: [[[0, 0, 1e300]]] }, /beyond ±360°/],
    ['a mirror of unknown joints', { ...good, mirror: [['hipL', 'hipR']] }, /"hipL", which is not a joint \(hinge, elbow, neck\)/],
    ['a mirror pair of one joint', { ...good, mirror: [['neck', 'neck']] }, /joint "neck" is in two pairs|with itself/],
    ['a mirror not of pairs', { ...good, mirror: [['neck']] }, /mirror\[0\] must be two joint names/],
    ['a description not text', { ...good, description: 5 }, /"description" must be text/],
    ['too long', JSON.stringify({ ...good, description: 'x'.repeat(70000) }), /longer than 65536 bytes/],
  ];
  test.each(hostile)('fromJSON refuses %s with a clear Error', (_what, input, message) => {
    const text = typeof input === 'string' || typeof input === 'number' ? input : JSON.stringify(input);
    expect(() => MappingDraft.fromJSON(luxo, text as string)).toThrow(message);
    // and nothing leaked into Object.prototype
    expect(({} as Record<string, unknown>).polluted).toBeUndefined();
  });
  test('fromJSON takes a description, and drops it', () => {
    expect(JSON.parse(MappingDraft.fromJSON(luxo, JSON.stringify({ ...good, description: 'hi' })).toJSON())).toEqual({ ...good, mirror: [] });
  });
});

describe('the store', () => {
  test('a mapping built through the editor saves, reloads into a fresh Sim, and the character follows it', () => {
    const storage = new MemoryStorage();
    const store = new CustomMappings(storage, specOf);
    const nod = buildNod();
    expect(store.save(nod)).toBe('nod');
    expect(storage.data.get(`${STORAGE_PREFIX}luxo`)).toBe(`[${nod.toJSON()}]`);

    // another page load: a new store reads the same storage
    const again = new CustomMappings(storage, specOf);
    expect(again.names('luxo')).toEqual(['nod']);
    expect(again.problems('luxo')).toEqual([]);
    const s = sim('luxo');
    expect(again.applyTo(s)).toEqual(['nod']);
    expect(s.mappings()).toEqual(['hop', 'nod']);
    s.setMapping('nod');
    const d = MappingDraft.fromJSON(again.spec('luxo'), again.json('luxo', 'nod')!);
    for (const [col, row] of [[2, 0], [1, 1], [0, 1]] as const) {
      const [u, v] = d.inputOf(col, row);
      s.setInput(u, v);
      s.step(Math.round(1.5 * SECOND));
      expect(s.failed()).toBe(false);
      const angles = Array.from(s.jointAngles(), deg);
      const pose = d.pose(col, row);
      angles.forEach((a, i) => expect(Math.abs(a - pose[i]), `(${col}, ${row}) ${d.spec.joints[i].name}: ${a.toFixed(2)}° for ${pose[i]}°`).toBeLessThan(4));
    }
  });

  test('stable order: saved order, a replacement keeps its place; remove; every Sim gets the same identity', () => {
    const storage = new MemoryStorage();
    const store = new CustomMappings(storage, specOf);
    const s = spec('luxo');
    for (const name of ['b', 'a', 'c']) {
      const d = MappingDraft.blank(s);
      d.name = name;
      store.save(d);
    }
    const a2 = MappingDraft.fromJSON(s, store.json('luxo', 'a')!);
    a2.setAngle('neck', 77);
    expect(() => store.save(a2)).toThrow(/custom mapping named "a" exists/);
    expect(store.save(a2, { replacing: 'a' })).toBe('a');
    expect(store.names('luxo')).toEqual(['b', 'a', 'c']);
    expect(JSON.parse(store.json('luxo', 'a')!).posesDeg[0][0][2]).toBe(77);
    expect([...store.asMap('luxo').keys()]).toEqual(['b', 'a', 'c']);
    expect(store.jsonList('luxo')).toEqual(['b', 'a', 'c'].map((n) => store.json('luxo', n)));
    const one = sim('luxo');
    const two = sim('luxo');
    new CustomMappings(storage, specOf).applyTo(one);
    store.applyTo(two);
    expect(one.mappings()).toEqual(['hop', 'b', 'a', 'c']);
    expect(one.stateHash()).toBe(two.stateHash());
    // applying twice adds nothing
    expect(store.applyTo(two)).toEqual(['b', 'a', 'c']);
    expect(two.stateHash()).toBe(one.stateHash());
    expect(store.remove('luxo', 'a')).toBe(true);
    expect(store.remove('luxo', 'a')).toBe(false);
    expect(new CustomMappings(storage, specOf).names('luxo')).toEqual(['b', 'c']);
    // other characters are apart
    expect(store.names('biped')).toEqual([]);
  });

  test('a character holds at most 9 mappings, built in and custom', () => {
    const store = new CustomMappings(new MemoryStorage(), specOf);
    const s = spec('biped');
    // three built in (squat, cossack, step)
    expect(store.room('biped')).toBe(maxMappings() - 3);
    for (let i = 0; i < maxMappings() - 3; i++) {
      const d = MappingDraft.blank(s);
      d.name = `m${i}`;
      store.save(d);
    }
    expect(store.room('biped')).toBe(0);
    const d = MappingDraft.blank(s);
    d.name = 'one too many';
    expect(() => store.save(d)).toThrow(/biped holds at most 9 mappings/);
    const b = sim('biped');
    expect(store.applyTo(b)).toHaveLength(6);
    expect(b.mappings()).toHaveLength(9);
  });

  test('corrupt entries are refused with a message, the rest load, and the next save drops them; one named as a built-in loads under a free name', () => {
    const storage = new MemoryStorage();
    const ok = (name: string, neck = 0) => ({ name, nu: 1, nv: 1, posesDeg: [[[30, -70, neck]]], mirror: [] });
    storage.setItem(
      `${STORAGE_PREFIX}luxo`,
      JSON.stringify([
        ok('first'),
        { name: 'short', nu: 1, nv: 1, posesDeg: [[[1, 2]]] },
        ok('hop'),
        ok('first', 5),
        'not an object',
        ok('__proto__'),
        ok('second'),
      ]).replace('"name":"__proto__"', '"__proto__":{"x":1},"name":"__proto__"'),
    );
    storage.writes = 0;
    const store = new CustomMappings(storage, specOf);
    expect(store.names('luxo')).toEqual(['first', 'hop-2', 'second']);
    const problems = store.problems('luxo');
    expect(problems).toHaveLength(5);
    expect(problems[0]).toMatch(/saved mapping "short" of luxo is damaged: .*posesDeg\[0\]\[0\] must have 3 angles/);
    // a version that adds a built-in of that name does not take the performer's mapping away
    expect(problems[1]).toBe('The saved mapping "hop" of luxo has the name of a built-in mapping; it is kept as "hop-2".');
    expect(problems[2]).toMatch(/"first" of luxo cannot be used: A custom mapping named "first" exists/);
    expect(problems[3]).toMatch(/saved mapping number 5 of luxo is damaged: Mapping JSON: is not an object/);
    expect(problems[4]).toMatch(/unknown field "__proto__"/);
    for (const p of problems.filter((_, i) => i !== 1)) expect(p).toMatch(/dropped from storage at the next save/);
    // reading writes nothing: the entries are only dropped when the performer next saves
    expect(storage.writes).toBe(0);
    const d = MappingDraft.blank(store.spec('luxo'));
    d.name = 'third';
    store.save(d);
    expect(JSON.parse(storage.data.get(`${STORAGE_PREFIX}luxo`)!).map((m: { name: string }) => m.name)).toEqual(['first', 'hop-2', 'second', 'third']);
    expect(new CustomMappings(storage, specOf).problems('luxo')).toEqual([]);
  });

  test('a stored mapping that does not fit stays stored through saves, and loads once one is removed', () => {
    const storage = new MemoryStorage();
    const room = new CustomMappings(storage, specOf).room('biped');
    const ok = (name: string) => ({ name, nu: 1, nv: 1, posesDeg: [[[10, -20, 5, 10, -20, 5]]], mirror: [] });
    const names = Array.from({ length: room + 1 }, (_, i) => `m${i + 1}`);
    storage.setItem(`${STORAGE_PREFIX}biped`, JSON.stringify(names.map(ok)));
    const store = new CustomMappings(storage, specOf);
    expect(store.names('biped')).toEqual(names.slice(0, room));
    expect(store.problems('biped')).toEqual([`The saved mapping "m${room + 1}" of biped does not fit: biped holds at most 9 mappings. It stays stored, and loads once a custom one is removed.`]);
    const stored = () => JSON.parse(storage.data.get(`${STORAGE_PREFIX}biped`)!).map((m: { name: string }) => m.name);
    // changing one that loaded writes the waiting one back too
    store.save({ character: 'biped', json: JSON.stringify(ok('m1')) }, { replacing: 'm1' });
    expect(stored()).toEqual(names);
    expect(store.remove('biped', 'm2')).toBe(true);
    expect(store.names('biped')).toEqual(names.filter((n) => n !== 'm2'));
    expect(store.problems('biped')).toEqual([]);
    expect(stored()).toEqual(names.filter((n) => n !== 'm2'));
  });

  test.each([
    ['not JSON', '[{"name"'],
    ['not a list', '{"name":"x"}'],
    ['a number', '7'],
  ])('a stored value that is %s loads nothing and says so', (_what, text) => {
    const storage = new MemoryStorage();
    storage.setItem(`${STORAGE_PREFIX}cat`, text);
    const store = new CustomMappings(storage, specOf);
    expect(store.names('cat')).toEqual([]);
    expect(store.problems('cat')).toEqual([expect.stringMatching(/saved mappings of cat are damaged \(not a JSON list\)/)]);
    expect(store.applyTo(sim('cat'))).toEqual([]);
  });

  test('storage that throws, or none at all: reading says so, saving fails cleanly or stays in memory', () => {
    const store = new CustomMappings(refusingStorage, specOf);
    expect(store.names('luxo')).toEqual([]);
    expect(store.problems('luxo')[0]).toMatch(/could not be read \(SecurityError\)/);
    const d = MappingDraft.blank(store.spec('luxo'));
    d.name = 'x';
    expect(() => store.save(d)).toThrow(/browser refused to store the mappings \(QuotaExceededError\); nothing was saved/);
    expect(store.names('luxo')).toEqual([]);

    const memory = new CustomMappings(null, specOf);
    memory.save(d);
    expect(memory.names('luxo')).toEqual(['x']);
  });
});

describe('posing by dragging', () => {
  // a few poses per character: the starting pose, and every key pose of every built-in mapping
  const cases = Sim.characters().flatMap((c) => {
    const s = spec(c);
    const poses = [s.initialDeg.slice(), ...s.builtIns.flatMap((m) => m.posesDeg.flat())];
    return poses.map((p, k) => [c, k, p] as const);
  });

  test.each(cases)('%s pose %i: keyPosePoses is what Sim.targetPoses draws', (c, _k, pose) => {
    const s = spec(c);
    const live = sim(c);
    const d = MappingDraft.blank(s, 1, 1, 'probe');
    d.setPose(pose);
    live.addMapping(d.toJSON());
    live.setMapping('probe');
    live.step(30);
    live.setInput(0.5, 0.5);
    const target = live.targetPoses();
    // the draft's angles clamp; the Sim's targets are the clamped ones too
    const mine = keyPosePoses(s, target.slice(0, 3), d.pose());
    mine.forEach((x, i) => expect(x).toBeCloseTo(target[i], 10));
  });

  test.each(Sim.characters())('%s: a drag straight along a link gives back its angle; a press anywhere, with its grab offset, too', (c) => {
    const s = spec(c);
    for (const pose of [s.initialDeg, ...s.builtIns.flatMap((m) => m.posesDeg.flat())]) {
      const poses = keyPosePoses(s, [0.1, 0.4, 0.2], pose);
      for (const j of s.joints) {
        const [px, py] = jointPivot(s, poses, j.index);
        const dir = poses[3 * j.child + 2] + j.restAngle;
        const current = deg(jointAngleIn(s, poses, j.index));
        const expected = Math.min(j.maxDeg, Math.max(j.minDeg, current));
        for (const r of [0.01, 0.3]) {
          expect(dragAngle(s, poses, j.index, px + r * Math.cos(dir), py + r * Math.sin(dir))).toBeCloseTo(expected, 1);
        }
        // a press off the link's axis, dragged nowhere, leaves the angle alone
        const gx = px + 0.05 * Math.cos(dir + 0.7), gy = py + 0.05 * Math.sin(dir + 0.7);
        const off = grabOffset(s, poses, j.index, gx, gy);
        expect(off).toBeCloseTo(0.7, 9);
        expect(dragAngle(s, poses, j.index, gx, gy, off)).toBeCloseTo(expected, 1);
        // on the hinge itself there is no direction: the angle stays
        expect(dragAngle(s, poses, j.index, px, py)).toBeCloseTo(expected, 1);
      }
    }
  });

  test('turning the pointer about a hinge turns the joint by as much, up to its limits', () => {
    const s = spec('luxo');
    const poses = keyPosePoses(s, [0, 0.015, 0], [30, -70, 10]);
    const neck = s.joints.findIndex((j) => j.name === 'neck');
    const elbow = s.joints.findIndex((j) => j.name === 'elbow');
    const at = (joint: number, turnDeg: number) => {
      const j = s.joints[joint];
      const [px, py] = jointPivot(s, poses, joint);
      const dir = poses[3 * j.child + 2] + j.restAngle + (turnDeg * Math.PI) / 180;
      return dragAngle(s, poses, joint, px + 0.1 * Math.cos(dir), py + 0.1 * Math.sin(dir));
    };
    expect(at(neck, 40)).toBeCloseTo(50, 6);
    expect(at(neck, -100)).toBeCloseTo(-90, 6);
    // beyond the limit: clamped to the limit on that side
    expect(at(neck, 150)).toBe(120);
    expect(at(neck, -150)).toBe(-120);
    // past the back, the nearer limit by angle: 10 + 200 = 210° is 90° from +120, 30° from −120 (= 240)
    expect(at(neck, 200)).toBe(-120);
    // elbow −70 in [−160, 20]: +120 would be 50, past its 20
    expect(at(elbow, 120)).toBe(20);
    expect(at(elbow, -80)).toBe(-150);
    expect(at(elbow, -100)).toBe(-160);
  });

  test('picking: the hinge nearest, the link under the pointer, the near leg where they overlap, nothing far away', () => {
    const s = spec('luxo');
    const poses = keyPosePoses(s, [0, 0.015, 0], [30, -70, 10]);
    for (const j of s.joints) {
      const [px, py] = jointPivot(s, poses, j.index);
      expect(nearestJoint(s, poses, px + 0.001, py)).toBe(j.index);
      // the middle of the child link (its centre of mass) picks the joint that turns it
      expect(pickJoint(s, poses, poses[3 * j.child], poses[3 * j.child + 1], 0.02)).toBe(j.index);
    }
    expect(nearestJoint(s, poses, 5, 5, 0.1)).toBeNull();
    expect(pickJoint(s, poses, 5, 5, 0.1)).toBeNull();
    const b = spec('biped');
    const stand = keyPosePoses(b, [0, 0.95, 0], b.initialDeg);
    const hipL = b.joints.findIndex((j) => j.name === 'hipL');
    const thigh = b.joints[hipL].child;
    expect(pickJoint(b, stand, stand[3 * thigh], stand[3 * thigh + 1], 0.03)).toBe(hipL);
  });
});

describe('custom mappings travel', () => {
  /** A short performance on `live` (at step 0) that switches to `use` and moves the input about. */
  function perform(rec: Recorder, live: Sim, use: string): void {
    rec.mapping(use);
    for (let i = 0; i < 240; i++) {
      rec.input(0.5 + 0.45 * Math.sin(i / 20), 0.3 + 0.2 * Math.cos(i / 33));
      live.step(1);
    }
    rec.mapping('hop');
    rec.input(0.2, 0.9);
    live.step(30);
  }

  test('a shared link with a custom mapping replays exactly', async () => {
    const storage = new MemoryStorage();
    const store = new CustomMappings(storage, specOf);
    store.save(buildNod());
    const sway = MappingDraft.copy(store.spec('luxo'), 'hop', 'sway');
    sway.select(1, 1);
    sway.setAngle('hinge', 0);
    store.save(sway);

    const live = sim('luxo');
    store.applyTo(live);
    const rec = startRecording(live, store.asMap('luxo'));
    // only "nod" is performed; "sway" is held by the Sim all the same, and must travel too
    perform(rec, live, 'nod');
    const take = rec.take({ name: 'nodding' });
    expect(take.finalHash).toBe(live.stateHash());
    expect(take.mappings.map((m) => m.name)).toEqual(['hop', 'nod', 'sway']);
    expect(take.mappings[1].custom).toBe(store.json('luxo', 'nod'));

    const link = await toFragment(take);
    expect(link).toMatch(/^#r=[A-Za-z0-9_-]+$/);
    const back = await fromFragment(link, { characters: Sim.characters() });
    expect(back).toStrictEqual(take);
    // the person opening the link has none of these mappings saved
    const fresh = sim('luxo');
    expect(fresh.mappings()).toEqual(['hop']);
    const result = replay(back, fresh);
    expect(result.matched).toBe(true);
    expect(result.hash).toBe(take.finalHash);
    expect(result.steps).toBe(270);
    // and a viewer who likes the mapping can keep it straight from the link
    const viewer = new CustomMappings(new MemoryStorage(), specOf);
    expect(viewer.save({ character: 'luxo', json: back.mappings[1].custom! })).toBe('nod');
    expect(viewer.json('luxo', 'nod')).toBe(store.json('luxo', 'nod'));
  });

  test('a take that starts on a custom mapping replays exactly too', async () => {
    const store = new CustomMappings(new MemoryStorage(), specOf);
    store.save(buildNod());
    const live = sim('luxo');
    store.applyTo(live);
    live.setMapping('nod');
    live.setInput(0.7, 0.5);
    const rec = startRecording(live, store.asMap('luxo'));
    expect(live.mapping()).toBe('nod');
    perform(rec, live, 'nod');
    const take = rec.take();
    const result = replay(await fromFragment(await toFragment(take)), sim('luxo'));
    expect(result.matched).toBe(true);
  });

  test('why startRecording: a plain Recorder on a Sim holding an unused custom mapping does not replay', () => {
    const store = new CustomMappings(new MemoryStorage(), specOf);
    store.save(buildNod());
    const live = sim('luxo');
    store.applyTo(live);
    const rec = new Recorder(live, { custom: store.asMap('luxo') });
    rec.input(0.3, 0.6);
    live.step(60);
    const take = rec.take();
    expect(take.mappings.map((m) => m.name)).toEqual(['hop']);
    expect(replay(take, sim('luxo')).matched).toBe(false);
    expect(() => startRecording(sim('luxo'), store.asMap('luxo'))).toThrow(/are not its built-in ones followed by the custom ones \(nod\)/);
  });

  test("a prediction job with the store's customMappings restores the main Sim's snapshot and predicts what it does", async () => {
    const ctx: RolloutContext = createContext();
    const bytes = readFileSync(fileURLToPath(new URL('../physics-wasm/pkg/physics_wasm_bg.wasm', import.meta.url)));
    expect((await handleRequest({ id: 1, type: 'init', module: await WebAssembly.compile(bytes) }, ctx)).reply.type).toBe('ready');
    const store = new CustomMappings(new MemoryStorage(), specOf);
    store.save(buildNod());
    const main = sim('luxo');
    store.applyTo(main);
    main.setMapping('nod');
    main.setInput(0.2, 0.5);
    main.step(60);
    const out = await handleRequest(
      { id: 2, type: 'rollout', generation: 1, character: 'luxo', snapshot: main.snapshot(), seconds: 0.4, strobeEvery: 0, samples: [{ index: 0, u: 0.9, v: 0.5 }], customMappings: store.jsonList('luxo') },
      ctx,
    );
    expect(out.reply.type).toBe('results');
    const r = (out.reply as ResultsReply).results[0] as Extract<WireResult, { raw: Float64Array }>;
    const steps = decodeRollout(r.raw).stepsTaken;
    main.setInput(0.9, 0.5);
    main.step(steps);
    expect(main.stateHash()).toBe(r.hash);
  });
});

// ---- the panel, on a minimal stand-in for the DOM ----------------------------------------------
// Node has no DOM, and the panel needs little of it: elements, text, attributes, events.

class FakeDocument {
  activeElement: FakeElement | null = null;
  createElement(tag: string): FakeElement {
    return new FakeElement(tag, this);
  }
}

class FakeElement {
  children: FakeElement[] = [];
  parent: FakeElement | null = null;
  style: Record<string, string> = {};
  className = '';
  readonly dataset: Record<string, string> = {};
  readonly classList = { add: (c: string) => void (this.className = `${this.className} ${c}`.trim()) };
  hidden = false;
  disabled = false;
  value = '';
  type = '';
  title = '';
  id = '';
  htmlFor = '';
  min = '';
  max = '';
  step = '';
  maxLength = -1;
  spellcheck = true;
  private text = '';
  private readonly attrs = new Map<string, string>();
  private readonly listeners = new Map<string, ((e: unknown) => void)[]>();
  constructor(
    readonly tagName: string,
    readonly ownerDocument: FakeDocument,
  ) {}
  get textContent(): string {
    return this.text + this.children.map((c) => c.textContent).join('');
  }
  set textContent(t: string) {
    this.children = [];
    this.text = t;
  }
  get innerHTML(): never {
    throw new Error('the panel must not use innerHTML');
  }
  set innerHTML(_: string) {
    throw new Error('the panel must not use innerHTML');
  }
  append(...els: FakeElement[]): void {
    for (const e of els) {
      e.parent = this;
      this.children.push(e);
    }
  }
  replaceChildren(...els: FakeElement[]): void {
    this.children = [];
    this.text = '';
    this.append(...els);
  }
  remove(): void {
    if (this.parent) this.parent.children = this.parent.children.filter((c) => c !== this);
    this.parent = null;
  }
  setAttribute(k: string, v: string): void {
    this.attrs.set(k, String(v));
  }
  getAttribute(k: string): string | null {
    return this.attrs.get(k) ?? null;
  }
  addEventListener(type: string, f: (e: unknown) => void): void {
    this.listeners.set(type, [...(this.listeners.get(type) ?? []), f]);
  }
  /** bubbles, like the real thing */
  dispatch(type: string, extra: Record<string, unknown> = {}): void {
    const e = { type, target: this, preventDefault() {}, stopPropagation() {}, ...extra };
    for (let n: FakeElement | null = this; n; n = n.parent) for (const f of n.listeners.get(type) ?? []) f(e);
  }
  click(): void {
    if (!this.disabled) this.dispatch('click');
  }
  focus(): void {
    this.ownerDocument.activeElement = this;
  }
  blur(): void {
    if (this.ownerDocument.activeElement === this) this.ownerDocument.activeElement = null;
  }
  all(role: string): FakeElement[] {
    const out: FakeElement[] = [];
    const walk = (n: FakeElement) => {
      if (n.getAttribute('data-role') === role) out.push(n);
      n.children.forEach(walk);
    };
    walk(this);
    return out;
  }
  one(role: string, attr?: [string, string]): FakeElement {
    const found = this.all(role).filter((e) => !attr || e.getAttribute(attr[0]) === attr[1]);
    expect(found, `${role} ${attr?.join('=') ?? ''}`).toHaveLength(1);
    return found[0];
  }
}

describe('the panel', () => {
  const camera = { x: 0, y: 0, ppm: 600, groundY: 450, centerX: 400, width: 800 };
  const toScreen = (x: number, y: number) => [camera.width / 2 + (x - camera.x) * camera.ppm, camera.groundY - y * camera.ppm] as const;

  function setup(character = 'luxo') {
    const storage = new MemoryStorage();
    const store = new CustomMappings(storage, specOf);
    let live = sim(character);
    store.applyTo(live);
    const calls: string[] = [];
    const container = new FakeDocument().createElement('div');
    const { session: editor } = mountMappingEditor(container as unknown as HTMLElement, {
      character: () => live.character,
      spec: (n) => editorSpec(specOf(n)),
      sim: () => live,
      store,
      canvasToWorld: (px, py) => screenToWorld(camera, px, py),
      // each try's Sim is the editor's to free
      trialSim: (c) => new Sim(c),
      onSaved: (name) => calls.push(`saved ${name}`),
      onClosed: (saved, storeChanged) => calls.push(`closed ${saved}${storeChanged ? ' (store changed)' : ''}`),
    });
    return { storage, store, container, editor, calls, live: () => live, replace: (s: Sim) => (live = s) };
  }

  test('the editor creates a mapping that then drives the character', () => {
    const { store, container, editor, calls, live } = setup();
    const root = container.one('mapping-editor');
    expect(root.hidden).toBe(true);
    const untouched = { hash: live().stateHash(), mappings: live().mappings(), mapping: live().mapping(), input: Array.from(live().input()) };
    const isUntouched = () => expect({ hash: live().stateHash(), mappings: live().mappings(), mapping: live().mapping(), input: Array.from(live().input()) }).toEqual(untouched);
    editor.open(BLANK);
    expect(editor.isOpen).toBe(true);
    expect(root.hidden).toBe(false);
    // the stage shows the key pose being edited, computed from its angles; the live Sim is only read
    isUntouched();
    const shownAngle = (j: number) => deg(jointAngleIn(editor.draft!.spec, editor.shown()!.poses, j));
    expect(editor.draft!.spec.joints.map((j) => shownAngle(j.index))).toEqual(editor.draft!.pose().map((a) => expect.closeTo(a, 9)));
    expect(container.all('grid-point')).toHaveLength(4);

    // pick the bottom-right key pose, type the neck's angle
    const point = (col: number, row: number) => container.all('grid-point').find((b) => b.getAttribute('data-col') === String(col) && b.getAttribute('data-row') === String(row))!;
    point(1, 0).click();
    expect(point(1, 0).getAttribute('aria-pressed')).toBe('true');
    expect(point(0, 0).getAttribute('aria-pressed')).toBe('false');
    expect(editor.draft!.selected).toEqual({ col: 1, row: 0 });
    isUntouched();
    const neck = container.one('angle', ['data-joint', 'neck']);
    neck.value = '50';
    neck.dispatch('input');
    expect(editor.draft!.pose()[2]).toBe(50);
    expect(shownAngle(2)).toBeCloseTo(50, 9);
    neck.value = '500';
    neck.dispatch('change');
    expect(neck.value).toBe('120');

    // drag the shade down about its hinge: grab it at its centre, turn 40° clockwise
    const o = editor.overlay()!;
    expect(o.selected).toEqual({ col: 1, row: 0, u: 1, v: 0 });
    const s = editor.draft!.spec;
    const j = s.joints[2];
    const [hx, hy] = o.pivots[2];
    const [gx, gy] = [o.poses[3 * j.child], o.poses[3 * j.child + 1]];
    expect(editor.pointerDown(...toScreen(gx, gy))).toBe(true);
    const turn = (-40 * Math.PI) / 180;
    const [rx, ry] = [gx - hx, gy - hy];
    const to = toScreen(hx + rx * Math.cos(turn) - ry * Math.sin(turn), hy + rx * Math.sin(turn) + ry * Math.cos(turn));
    expect(editor.pointerMove(...to)).toBe(true);
    // the part grabbed is under the pointer: the shade's centre is where the pointer went
    const shade = editor.shown()!.poses;
    const [tx, ty] = screenToWorld(camera, ...to);
    expect(Math.hypot(shade[3 * j.child] - tx, shade[3 * j.child + 1] - ty)).toBeLessThan(1e-3);
    expect(editor.pointerUp(...to)).toBe(true);
    expect(editor.draft!.pose()[2]).toBeCloseTo(80, 0);
    expect(Number(neck.value)).toBeCloseTo(80, 0);
    expect(shownAngle(2)).toBeCloseTo(editor.draft!.pose()[2], 9);
    expect(editor.overlay()!.selectedJoint).toBe(2);
    isUntouched();
    // a press on empty sky is not the editor's
    expect(editor.pointerDown(5, 5)).toBe(false);
    expect(editor.pointerMove(6, 6)).toBe(false);

    // a column in the middle, then name and save
    container.one('add-column').click();
    expect(editor.draft!.nu).toBe(3);
    expect(editor.draft!.selected).toEqual({ col: 1, row: 0 });
    expect(editor.draft!.pose()[2]).toBeCloseTo((10 + 80) / 2, 0);
    const name = container.one('name');
    name.value = '  wave ';
    name.dispatch('input');
    container.one('save').click();
    expect(editor.isOpen).toBe(false);
    expect(root.hidden).toBe(true);
    expect(calls).toEqual(['closed wave (store changed)', 'saved wave']);
    expect(store.names('luxo')).toEqual(['wave']);
    isUntouched();

    // the app reinstalls its Sim from the store (a reset), and the new mapping drives the character
    const next = sim('luxo');
    store.applyTo(next);
    next.setMapping('wave');
    next.setInput(1, 0);
    next.step(Math.round(1.5 * SECOND));
    const pose = MappingDraft.fromJSON(store.spec('luxo'), store.json('luxo', 'wave')!).pose(2, 0);
    Array.from(next.jointAngles(), deg).forEach((a, i) => expect(Math.abs(a - pose[i])).toBeLessThan(4));
  });

  test('a clash is shown on the error line and nothing is saved; Esc cancels', () => {
    const { store, container, editor, calls } = setup();
    editor.open();
    // by default, a copy of the mapping being performed, under a free name
    expect(editor.draft!.toMapping().posesDeg).toEqual(store.spec('luxo').builtIns[0].posesDeg);
    expect(container.one('name').value).toBe('hop 2');
    container.one('name').value = 'Hop';
    container.one('name').dispatch('input');
    expect(editor.save()).toBeNull();
    expect(editor.error).toMatch(/"hop" is a built-in mapping/);
    expect(container.one('error').textContent).toBe(editor.error);
    expect(editor.isOpen).toBe(true);
    expect(store.names('luxo')).toEqual([]);
    container.one('mapping-editor').dispatch('keydown', { key: 'Escape' });
    expect(editor.isOpen).toBe(false);
    expect(calls).toEqual(['closed null']);
  });

  test('opening a saved mapping changes it in place; Delete asks twice', () => {
    const { store, container, editor, calls } = setup();
    store.save(buildNod());
    const other = MappingDraft.blank(store.spec('luxo'));
    other.name = 'still';
    store.save(other);
    editor.open('nod');
    expect(container.one('delete').hidden).toBe(false);
    expect(container.one('name').value).toBe('nod');
    const hinge = container.one('angle', ['data-joint', 'hinge']);
    hinge.value = '25';
    hinge.dispatch('change');
    container.one('name').dispatch('keydown', { key: 'Enter' });
    expect(calls).toEqual(['closed nod (store changed)', 'saved nod']);
    expect(store.names('luxo')).toEqual(['nod', 'still']);
    expect(JSON.parse(store.json('luxo', 'nod')!).posesDeg[0][0][0]).toBe(25);

    editor.open('still');
    container.one('delete').click();
    expect(editor.isOpen).toBe(true);
    expect(container.one('delete').textContent).toBe('Really delete?');
    container.one('delete').click();
    expect(editor.isOpen).toBe(false);
    expect(store.names('luxo')).toEqual(['nod']);
    expect(calls.at(-1)).toBe('closed null (store changed)');
  });

  test('a press on a key pose\'s ring in the input square picks it, as its button does', () => {
    const { container, editor, live } = setup();
    editor.open(BLANK);
    editor.draft!.addColumn(1);
    const square = { x: 100, y: 50, size: 400 };
    const o = editor.overlay()!;
    // the ring of (1, 1): u 0.5, v 1, on screen at (300, 50); a press 8 px off still picks it
    expect(keyPoseAt(o, square, 306, 55)).toEqual({ col: 1, row: 1 });
    expect(keyPoseAt(o, square, 300 + KEY_POSE_PX + 1, 50)).toBeNull();
    // between two rings the nearer wins
    expect(keyPoseAt(o, square, 100 + 0.7 * 400, 450, 200)).toEqual({ col: 1, row: 0 });
    expect(keyPoseAt(o, square, 100 + 0.8 * 400, 450, 200)).toEqual({ col: 2, row: 0 });
    const input = Array.from(live().input());
    editor.select(1, 1);
    expect(editor.draft!.selected).toEqual({ col: 1, row: 1 });
    expect(editor.overlay()!.selected).toEqual({ col: 1, row: 1, u: 0.5, v: 1 });
    expect(Array.from(live().input())).toEqual(input);
    const pressed = container.all('grid-point').filter((b) => b.getAttribute('aria-pressed') === 'true');
    expect(pressed.map((b) => [b.getAttribute('data-col'), b.getAttribute('data-row')])).toEqual([['1', '1']]);
    // off the grid: nothing changes
    editor.select(3, 0);
    editor.select(-1, 0);
    editor.select(0.5, 0);
    expect(editor.draft!.selected).toEqual({ col: 1, row: 1 });
  });

  test('put back and Try in the panel: enabled when they apply, and the note says how the try went', () => {
    const { container, editor, live } = setup();
    const hash = live().stateHash();
    editor.open();
    const putBack = container.one('put-back');
    const tryIt = container.one('try');
    const note = container.one('trial');
    expect(container.one('hint').textContent).toMatch(/nothing is recorded while the editor is open\. R puts the key pose back as it was when you picked it/);
    expect([putBack.disabled, tryIt.hidden, note.hidden]).toEqual([true, false, true]);
    const neck = container.one('angle', ['data-joint', 'neck']);
    const was = neck.value;
    neck.value = '100';
    neck.dispatch('change');
    expect(putBack.disabled).toBe(false);
    putBack.click();
    expect(neck.value).toBe(was);
    expect(putBack.disabled).toBe(true);
    tryIt.click();
    expect([tryIt.textContent, tryIt.getAttribute('aria-pressed'), note.hidden]).toEqual(['Back to posing', 'true', false]);
    expect(note.textContent).toMatch(/a copy of the character holds this key pose from a standing start for 2 s; the performance is untouched/);
    for (let k = 0; k < 130; k++) editor.overlay(1 / 60);
    expect(note.textContent).toMatch(/^Tried for 2 s:/);
    tryIt.click();
    expect([tryIt.textContent, note.hidden]).toEqual(['Try ▸', true]);
    expect(live().stateHash()).toBe(hash);
  });

  test('the live Sim is only read: one replaced under the editor is left as it is; a character switch cancels', () => {
    const { editor, live, replace, calls } = setup();
    editor.open(BLANK);
    editor.draft!.select(0, 1);
    const fresh = sim('luxo');
    const hash = fresh.stateHash();
    replace(fresh);
    expect(editor.overlay()).not.toBeNull();
    expect(fresh.mapping()).toBe('hop');
    expect(fresh.mappings()).toEqual(['hop']);
    expect(fresh.stateHash()).toBe(hash);
    expect(live()).toBe(fresh);
    replace(sim('biped'));
    expect(editor.overlay()).toBeNull();
    expect(editor.isOpen).toBe(false);
    expect(calls).toEqual(['closed null']);
  });

  test('with 9 mappings the key poses are still shown and posed; Save says there is no room', () => {
    const { store, editor, live } = setup('biped');
    for (let i = 0; i < 6; i++) {
      const d = MappingDraft.blank(store.spec('biped'));
      d.name = `m${i}`;
      store.save(d);
    }
    store.applyTo(live());
    editor.open(BLANK);
    expect(editor.error).toBe('');
    expect(editor.shown()).not.toBeNull();
    editor.setAngle(0, 30, true);
    expect(deg(jointAngleIn(editor.draft!.spec, editor.shown()!.poses, 0))).toBeCloseTo(30, 9);
    editor.setName('one more');
    expect(editor.save()).toBeNull();
    expect(editor.error).toMatch(/holds at most 9 mappings/);
    editor.close();
    // a saved one opened for a change saves in place
    editor.open('m3');
    expect(editor.error).toBe('');
    editor.setAngle(0, 12, true);
    expect(editor.save()).toBe('m3');
  });
});

// ---- the editor on a performing session, wired as the page wires it -----------------------------

describe('while the editor is open the body holds still and nothing is recorded', () => {
  const FRAME_MS = 1000 / 60;
  const camera = { x: 0, y: 0, ppm: 600, groundY: 450, centerX: 400, width: 800 };
  const toScreen = (x: number, y: number) => [camera.centerX + (x - camera.x) * camera.ppm, camera.groundY - y * camera.ppm] as const;
  const sessions: Session[] = [];
  afterEach(() => {
    for (const s of sessions.splice(0)) s.dispose();
  });

  /** A session performing `character` at tempo 1 with its editor; frames(n) are the page's frames (the session's, then the editor's overlay). */
  function performing(character: string) {
    const store = new CustomMappings(new MemoryStorage(), specOf);
    const s = new Session(simPhysics, new Preferences({ ...defaultSettings(), character, tempo: 1 }), {
      customMappings: (live) => new Map(store.applyTo(live as Sim).map((n) => [n, store.json(live.character, n)!])),
    });
    sessions.push(s);
    const editor = new EditorSession(sessionEditorHost(s, { store, canvasToWorld: (px, py) => screenToWorld(camera, px, py), physics: simPhysics }));
    let k = 0;
    let ms = 0;
    const frames = (n: number) => {
      for (let i = 0; i < n; i++, k++) {
        // the pointer wanders all along, editor or not
        s.setInput(0.5 + 0.1 * Math.sin(k / 11), 0.6 + 0.1 * Math.sin(k / 17));
        s.frame(ms);
        editor.overlay(FRAME_MS / 1000);
        ms += FRAME_MS;
      }
    };
    /** the body, the Sim's state and everything the live take and the take list hold */
    const performance = () => ({
      hash: s.sim.stateHash(),
      steps: s.sim.stepCount(),
      root: s.state().root,
      failed: s.sim.failed(),
      paused: s.paused,
      mapping: s.sim.mapping(),
      mappings: s.sim.mappings(),
      gain: s.settings.gainScale,
      recording: s.timeline.state(),
    });
    // what the keys reach: the session and the editor, stand-ins for the rest
    const targets = {
      session: s,
      player: { active: false, toggle() {}, seek() {}, close() {}, inStep: () => 0, togglePredictions() {} },
      editor,
      help: { open: false, toggle() {}, close() {} },
      shareBox: { open: false, hide() {} },
      dock: { open: false, drawer: false, close() {} },
      share() {},
      toggleEditor: () => (editor.isOpen ? editor.close() : openEditor(s, editor)),
      toggleGhost() {},
      toggleAuto() {},
      embed: false,
    };
    const run = commands(targets);
    return { s, store, editor, frames, performance, run };
  }

  const firstMappingKeyPoses = Sim.characters().flatMap((c) => {
    const m = spec(c).builtIns[0];
    return Array.from({ length: m.nv * m.nu }, (_, i) => [c, m.name, i % m.nu, Math.floor(i / m.nu)] as const);
  });

  test.each(firstMappingKeyPoses)('%s, %s key pose (%i, %i): 3 s on it leave the body where it was, not fallen, nothing recorded', (c, _m, col, row) => {
    const { s, editor, frames, performance, run } = performing(c);
    frames(40);
    const before = performance();
    run({ type: 'editor' });
    expect(s.editing).toBe(true);
    editor.select(col, row);
    frames(180);
    expect(performance()).toEqual(before);
    // the stage shows the key pose computed from its angles: upright, standing on the ground where the character stands
    const sp = editor.draft!.spec;
    const pose = editor.draft!.pose();
    const shown = s.shown();
    expect(Array.from(shown.poses)).toEqual(Array.from(standingPoses(sp, before.root.x, pose)));
    sp.joints.forEach((j) => expect(deg(jointAngleIn(sp, shown.poses, j.index))).toBeCloseTo(pose[j.index], 9));
    expect(Math.min(...sp.contacts.map((p) => toWorld(shown.poses, p.link, p.point)[1]))).toBeCloseTo(0, 12);
    expect(shown.poses[2]).toBe(sp.rootAngle);
    // the camera follows the body's own centre of mass, which does not move
    expect(Array.from(shown.com)).toEqual(Array.from(s.sim.com()));
    // R: the key pose as it was when picked, not a reset
    run({ type: 'reset' });
    frames(60);
    expect(performance()).toEqual(before);
    expect(s.sim.failed()).toBe(false);
    // closing: the performance goes on from exactly there, in the same take
    run({ type: 'escape' });
    expect(s.editing).toBe(false);
    expect(performance()).toEqual(before);
    expect(Array.from(s.shown().poses)).toEqual(Array.from(s.sim.linkPoses()));
    frames(10);
    expect(s.sim.stepCount()).toBeGreaterThan(before.steps);
    expect(s.timeline.state().take).toBe(before.recording.take);
    expect(s.timeline.state().takes).toHaveLength(before.recording.takes.length);
  });

  test('R in the editor puts the key pose back as it was when picked; the keys that would change the performance wait', () => {
    const { s, editor, frames, performance, run } = performing('luxo');
    frames(120);
    const before = performance();
    run({ type: 'editor' });
    editor.select(1, 1);
    const picked = editor.draft!.pose();
    expect(editor.view()!.changedSincePicked).toBe(false);
    editor.setAngle(2, picked[2] - 40, true);
    expect(editor.view()!.changedSincePicked).toBe(true);
    run({ type: 'reset' });
    expect(editor.draft!.pose()).toEqual(picked);
    expect(editor.view()!.changedSincePicked).toBe(false);
    // what R puts back is the key pose as it was when picked: picking another and coming back picks afresh
    editor.setAngle(2, picked[2] - 20, true);
    editor.select(0, 0);
    editor.select(1, 1);
    run({ type: 'reset' });
    expect(editor.draft!.pose()[2]).toBe(picked[2] - 20);
    // Space, a single step, another character, mapping or mirror, a gain, scrubbing, the oracle's hold, a reset: none applies
    for (const key of ['pause', 'step', 'character', 'mirror'] as const) run({ type: key });
    run({ type: 'mapping', index: 0 });
    s.setGainScale(2);
    s.scrubTo(10);
    s.stepHolding(0.5, 0.5, 10);
    s.reset();
    frames(30);
    expect(performance()).toEqual(before);
    expect(editor.isOpen).toBe(true);
    run({ type: 'editor' });
    expect(editor.isOpen).toBe(false);
    expect(s.sim.stateHash()).toBe(before.hash);
  });

  test("R puts back a built-in key pose exactly, even past a joint's limit (the biped's squat ankles)", () => {
    const { editor, run } = performing('biped');
    run({ type: 'editor' });
    editor.select(1, 0);
    const picked = editor.draft!.pose();
    expect(picked[2]).toBe(69);
    editor.setAngle(2, 10, true);
    run({ type: 'reset' });
    expect(editor.draft!.pose()).toEqual(picked);
  });

  test('opened paused on a past moment and closed: still paused there, the take as it was', () => {
    const { s, editor, frames, performance, run } = performing('biped');
    frames(90);
    run({ type: 'pause' });
    s.scrubTo(60);
    const before = performance();
    expect(before.recording.scrub).toBe(60);
    run({ type: 'editor' });
    editor.select(0, 0);
    frames(60);
    run({ type: 'editor' });
    expect(performance()).toEqual(before);
    expect(s.paused).toBe(true);
  });

  test('after a save the app goes on with the saved mapping: the take before is kept, a new one begins', () => {
    const { s, editor, frames, run } = performing('luxo');
    // a performance worth keeping: the input moved, for over 2 s
    frames(10);
    s.setInput(0.45, 0.6);
    frames(130);
    const take = s.timeline.state().take;
    run({ type: 'editor' });
    editor.select(1, 0);
    editor.setAngle(2, 60, true);
    editor.setName('nod');
    expect(editor.save()).toBe('nod');
    expect(s.editing).toBe(false);
    expect(s.sim.mappings()).toEqual(['hop', 'nod']);
    expect(s.sim.mapping()).toBe('nod');
    expect(s.sim.stepCount()).toBe(0);
    const after = s.timeline.state();
    expect(after.take).not.toBe(take);
    expect(after.takes.map((t) => t.id)).toContain(take);
  });

  test('a drag turns exactly the part grabbed, under the pointer; let go, the pose stands on the ground again', () => {
    // the biped's deep squat: straightening the near knee would push its foot into the ground
    const { s, editor, frames, run } = performing('biped');
    frames(30);
    const steps = s.sim.stepCount();
    run({ type: 'editor' });
    editor.startFrom('squat');
    editor.select(0, 0);
    const sp = editor.draft!.spec;
    const knee = sp.joints.find((j) => j.name === 'kneeL')!;
    const at = s.shown().poses;
    const [hx, hy] = jointPivot(sp, at, knee.index);
    const [gx, gy] = [at[3 * knee.child], at[3 * knee.child + 1]];
    expect(editor.pointerDown(...toScreen(gx, gy))).toBe(true);
    const turn = (35 * Math.PI) / 180;
    for (let k = 1; k <= 5; k++) {
      const a = (turn * k) / 5;
      const [rx, ry] = [gx - hx, gy - hy];
      const to = [hx + rx * Math.cos(a) - ry * Math.sin(a), hy + rx * Math.sin(a) + ry * Math.cos(a)] as const;
      expect(editor.pointerMove(...toScreen(...to))).toBe(true);
      frames(1);
      const now = s.shown().poses;
      // the shin's centre is where the pointer is, the root where it was when grabbed
      expect(Math.hypot(now[3 * knee.child] - to[0], now[3 * knee.child + 1] - to[1])).toBeLessThan(1e-3);
      expect(now[1]).toBe(at[1]);
    }
    expect(editor.draft!.pose()[knee.index]).toBeCloseTo(-100, 0);
    const lowest = (p: Float64Array) => Math.min(...sp.contacts.map((c) => toWorld(p, c.link, c.point)[1]));
    expect(lowest(s.shown().poses)).toBeLessThan(-0.01);
    expect(editor.pointerUp(...toScreen(gx, gy))).toBe(true);
    expect(lowest(s.shown().poses)).toBeCloseTo(0, 12);
    expect(s.shown().poses[1]).toBeCloseTo(groundedRootY(sp, editor.draft!.pose()), 12);
    expect(s.sim.stepCount()).toBe(steps);
  });

  test('Try holds the key pose with physics on a copy of the character; the live take neither moves nor records', () => {
    const { s, editor, frames, performance, run } = performing('luxo');
    frames(120);
    const before = performance();
    run({ type: 'editor' });
    editor.select(1, 1);
    editor.tryIt();
    expect(editor.view()!.trying).toEqual({ seconds: 0, fellAt: null, done: false });
    frames(TRIAL_SECONDS * 60 + 10);
    const t = editor.view()!.trying!;
    expect(t.done).toBe(true);
    expect(t.seconds).toBeCloseTo(TRIAL_SECONDS, 9);
    expect(editor.overlay()!.pivots).toEqual([]);
    // what the stage shows is a fresh lamp held at the top-right corner for the try's time, where the key pose stood
    const copy = sim('luxo');
    const x0 = copy.linkPoses()[0];
    copy.addMapping(editor.draft!.jsonAs(PREVIEW_NAME));
    copy.setMapping(PREVIEW_NAME);
    copy.setInput(1, 1);
    copy.step(Math.round(TRIAL_SECONDS * SECOND));
    const expected = Array.from(copy.linkPoses(), (x, i) => (i % 3 === 0 ? x + (before.root.x - x0) : x));
    expect(Array.from(s.shown().poses)).toEqual(expected);
    expect(Math.abs(expected[0] - before.root.x)).toBeGreaterThan(0.01);
    expect(performance()).toEqual(before);
    // posing again ends the try
    editor.setAngle(0, 20, true);
    expect(editor.view()!.trying).toBeNull();
    expect(editor.overlay()!.pivots).toHaveLength(3);
    run({ type: 'escape' });
    expect(performance()).toEqual(before);
  });

});

describe('the editor on the live loop the page runs', () => {
  let module: WebAssembly.Module;
  const rigs: LiveRig[] = [];
  afterEach(() => {
    for (const r of rigs.splice(0)) r.dispose();
  });
  const rig = async (o: RigOptions) => {
    module ??= await compiledPhysics();
    const r = await liveRig(module, o);
    rigs.push(r);
    return r;
  };

  test('under the manual clock frames go by while it is open, steps are refused in words, and automatic control goes on after it', async () => {
    const r = await rig({ character: 'biped', objective: 'balance', script: () => ({ u: 0.5, v: 0.8 }) });
    const { session } = r;
    await r.advance({ seconds: 0.5 });
    const before = { hash: session.sim.stateHash(), steps: session.sim.stepCount(), recording: session.timeline.state() };
    const editor = new EditorSession(sessionEditorHost(session, { store: new CustomMappings(new MemoryStorage(), specOf), canvasToWorld: () => null }));
    openEditor(session, editor);
    editor.select(0, 0);
    expect(await r.advance({ frames: 60 })).toMatchObject({ frames: 60, steps: 0 });
    await expect(r.advance({ seconds: 1 })).rejects.toThrow(/the mapping editor is open: nothing is simulated while posing/);
    expect({ hash: session.sim.stateHash(), steps: session.sim.stepCount(), recording: session.timeline.state() }).toEqual(before);
    expect(r.live.frame(r.clock.ms, null).poses).toEqual(editor.shown()!.poses);
    editor.close();
    expect(r.autopilot.objective('biped')?.id).toBe('balance');
    const after = await r.advance({ seconds: 0.5 });
    expect(after.steps).toBe(90);
    expect(session.sim.failed()).toBe(false);
    expect(session.timeline.state().take).toBe(before.recording.take);
    // the take, editor and all, replays to where it is
    const rec = session.timeline.recording();
    expect(rec.events.some((e) => 'auto' in e && e.auto)).toBe(true);
    expect(replay(rec, sim('biped'))).toMatchObject({ matched: true, hash: session.sim.stateHash() });
  });
});
