// The mapping editor's model (issue 7, paper §3.5: "New mappings can be interactively defined to
// expand the character's action repertoire"), without the DOM: a draft mapping being edited, the
// store of custom mappings in localStorage, the kinematics that turn a drag on the canvas into a
// joint angle, and the one way to start a recording whose link replays with custom mappings.
//
// A mapping is a grid of key poses over the input square, interpolated bilinearly in wasm
// (physics-wasm/src/mapping.rs). Everything here produces exactly the JSON Sim.addMapping takes,
// and checks it at least as strictly as the physics and the recording format do, so a mapping
// that saves also loads, records, travels in a link and replays.
import type { KeyValueStore } from './preferences';
import { messageOf, UNSHOWABLE } from './text';

// ---- limits ----------------------------------------------------------------------------------

/** Mappings a character can hold, built in and custom together (MAX_MAPPINGS in physics-wasm/src/model.rs). */
export const MAX_MAPPINGS = 9;
/** Grid points per side (Mapping::from_grid in physics-wasm/src/model.rs). */
export const MAX_GRID = 16;
/** Longest name, in UTF-8 bytes: the physics counts bytes (model.rs add_mapping). */
export const NAME_MAX_BYTES = 40;
/** Angles the editor produces are kept to this many degrees: far finer than a PD target is tracked, and short in a link. */
export const ANGLE_STEP_DEG = 0.1;
/** Key-pose angles beyond ±this are refused when read: no joint turns that far, and it keeps hostile input bounded. */
export const ANGLE_BOUND_DEG = 360;
/** A mapping's JSON text, UTF-8 bytes: the recording format's cap on custom mappings (LIMITS.customBytes). */
export const MAPPING_MAX_BYTES = 65536;
/**
 * While the editor is open, the draft is given to the live Sim under this name so the real
 * character shows the key pose being edited. No saved mapping may take it.
 */
export const PREVIEW_NAME = '(mapping editor)';
/** localStorage key prefix; the character's name follows. Bump the version if the value's shape changes. */
export const STORAGE_PREFIX = 'glimpse.mappings.v1.';

// ---- the character, as the editor needs it ----------------------------------------------------

export type Vec2 = readonly [number, number];

export interface EditorJoint {
  readonly name: string;
  /** index in the character's joint (= dof) order */
  readonly index: number;
  /** link indices */
  readonly parent: number;
  readonly child: number;
  /** the hinge in the parent's and in the child's frame, metres */
  readonly parentAnchor: Vec2;
  readonly childAnchor: Vec2;
  readonly minDeg: number;
  readonly maxDeg: number;
  /**
   * Direction the child link points from its hinge, in its own frame (radians): towards its
   * centre of mass, the link frame's origin. A drag turns this direction towards the pointer.
   */
  readonly restAngle: number;
}

/** A mapping exactly as Sim.addMapping (and a character's `mappings[]`) takes it. */
export interface MappingJson {
  name: string;
  nu: number;
  nv: number;
  /** [row][col][joint], degrees; rows go up in v from v = 0, columns right in u */
  posesDeg: number[][][];
  /** joint-name pairs swapped by the mirror switch (Tab) */
  mirror: [string, string][];
}

export interface EditorSpec {
  readonly character: string;
  readonly links: readonly string[];
  /** links drawn behind (the biped's far leg): picking prefers the others */
  readonly far: readonly boolean[];
  readonly joints: readonly EditorJoint[];
  /** degrees, one per joint */
  readonly initialDeg: readonly number[];
  readonly builtIns: readonly MappingJson[];
}

const isRecord = (x: unknown): x is Record<string, unknown> => typeof x === 'object' && x !== null && !Array.isArray(x);
const isVec2 = (x: unknown): x is [number, number] => Array.isArray(x) && x.length === 2 && x.every((n) => typeof n === 'number' && Number.isFinite(n));

/** What the editor needs of Sim.characterSpec(name). Throws an Error naming what is missing. */
export function editorSpec(specJson: string): EditorSpec {
  let raw: unknown;
  try {
    raw = JSON.parse(specJson);
  } catch {
    throw new Error('mapping editor: the character data is not JSON');
  }
  if (!isRecord(raw)) throw new Error('mapping editor: the character data is not an object');
  const character = typeof raw.name === 'string' ? raw.name : '?';
  const fail = (what: string): never => {
    throw new Error(`mapping editor: character ${JSON.stringify(character)}: ${what}`);
  };
  if (!Array.isArray(raw.links) || raw.links.length === 0) fail('has no links');
  const links = (raw.links as unknown[]).map((l, i) => (isRecord(l) && typeof l.name === 'string' ? l.name : fail(`links[${i}] has no name`)));
  const display = isRecord(raw.display) ? raw.display : {};
  const farNames = new Set(Array.isArray(display.far) ? display.far : []);
  if (!Array.isArray(raw.joints)) fail('has no joints');
  const joints = (raw.joints as unknown[]).map((j, index): EditorJoint => {
    if (!isRecord(j) || typeof j.name !== 'string') return fail(`joints[${index}] has no name`);
    const parent = links.indexOf(String(j.parent));
    const child = links.indexOf(String(j.child));
    if (parent < 0 || child < 0) return fail(`joint ${j.name} names an unknown link`);
    // kinematics below walks joints in order and needs each parent placed before its child
    if (parent >= child) return fail(`joint ${j.name}: the parent must come before the child`);
    if (!isVec2(j.parentAnchor) || !isVec2(j.childAnchor)) return fail(`joint ${j.name} has no anchors`);
    const minDeg = Number(j.minDeg);
    const maxDeg = Number(j.maxDeg);
    if (!Number.isFinite(minDeg) || !Number.isFinite(maxDeg) || minDeg > maxDeg) return fail(`joint ${j.name} has bad limits`);
    const [ax, ay] = j.childAnchor;
    // a hinge at the centre of mass has no direction of its own; point along the link's x axis
    const restAngle = Math.hypot(ax, ay) > 1e-9 ? Math.atan2(-ay, -ax) : 0;
    return { name: j.name, index, parent, child, parentAnchor: [j.parentAnchor[0], j.parentAnchor[1]], childAnchor: [ax, ay], minDeg, maxDeg, restAngle };
  });
  // "one per non-root link, in link order" (characters/README.md): walking them in order places
  // every parent before its children
  if (joints.some((j, i) => i > 0 && j.child <= joints[i - 1].child)) fail('lists its joints out of link order');
  const dof = joints.length;
  const initialDeg = Array.isArray(raw.initialDeg) ? (raw.initialDeg as unknown[]).map(Number) : [];
  if (initialDeg.length !== dof || !initialDeg.every(Number.isFinite)) fail(`initialDeg must have ${dof} angles`);
  if (!Array.isArray(raw.mappings) || raw.mappings.length === 0) fail('has no mappings');
  const partial: EditorSpec = { character, links, far: links.map((l) => farNames.has(l)), joints, initialDeg, builtIns: [] };
  // the embedded mappings go through the same reader as anything else, without the limits check:
  // the biped's squat holds its ankles past their limits on purpose
  const builtIns = (raw.mappings as unknown[]).map((m, i) => {
    try {
      return readMapping(partial, JSON.stringify(m), { lenientName: true });
    } catch (e) {
      return fail(`mappings[${i}]: ${messageOf(e)}`);
    }
  });
  return { ...partial, builtIns };
}

// ---- names -----------------------------------------------------------------------------------

// the same sets the recording format refuses (recording/model.ts): a name that saves must also travel
const RESERVED = new Set(['__proto__', 'constructor', 'prototype']);

export function utf8Bytes(s: string): number {
  let n = 0;
  for (const ch of s) {
    const c = ch.codePointAt(0)!;
    n += c < 0x80 ? 1 : c < 0x800 ? 2 : c < 0x10000 ? 3 : 4;
  }
  return n;
}

/** What a name may not be, whatever else exists. */
function syntaxProblem(name: unknown): string | null {
  if (typeof name !== 'string') return 'The name must be text.';
  if (name.length === 0) return 'Give the mapping a name.';
  if (name.trim() !== name) return 'The name may not start or end with a space.';
  const bytes = utf8Bytes(name);
  if (bytes > NAME_MAX_BYTES) return `The name is too long: at most ${NAME_MAX_BYTES} characters (letters outside plain ASCII count as 2 to 4).`;
  if (UNSHOWABLE.test(name)) return 'The name may not contain control characters.';
  if (RESERVED.has(name) || name in Object.prototype) return `The name ${JSON.stringify(name)} is reserved; choose another.`;
  if (name === PREVIEW_NAME) return `The name ${JSON.stringify(name)} is the editor's own; choose another.`;
  return null;
}

export interface NameContext {
  /** the character's built-in mapping names */
  readonly builtIns: readonly string[];
  /** the custom mappings already saved for the character */
  readonly customs: readonly string[];
  /** the saved custom mapping this draft may overwrite (the one it was opened from), if any */
  readonly replacing?: string | null;
}

/**
 * Why `name` cannot be saved, or null. Names compare without case against what exists: the
 * physics would tell "Hop" from "hop", a performer reading the list would not.
 */
export function nameProblem(name: string, ctx: NameContext): string | null {
  const syntax = syntaxProblem(name);
  if (syntax) return syntax;
  const lower = name.toLowerCase();
  const builtIn = ctx.builtIns.find((b) => b.toLowerCase() === lower);
  if (builtIn !== undefined) return `${JSON.stringify(builtIn)} is a built-in mapping; choose another name.`;
  const custom = ctx.customs.find((c) => c.toLowerCase() === lower);
  if (custom !== undefined && custom !== ctx.replacing) return `A custom mapping named ${JSON.stringify(custom)} exists already; choose another name, or open it to change it.`;
  return null;
}

// ---- reading mapping JSON --------------------------------------------------------------------

const MAPPING_KEYS = new Set(['name', 'description', 'nu', 'nv', 'posesDeg', 'mirror']);

function readMapping(spec: Pick<EditorSpec, 'joints'>, json: unknown, options: { lenientName?: boolean } = {}): MappingJson {
  const fail = (what: string): never => {
    throw new Error(`Mapping JSON: ${what}`);
  };
  if (typeof json !== 'string') return fail('is not text.');
  if (utf8Bytes(json) > MAPPING_MAX_BYTES) return fail(`is longer than ${MAPPING_MAX_BYTES} bytes.`);
  let raw: unknown;
  try {
    raw = JSON.parse(json);
  } catch {
    return fail('is not valid JSON.');
  }
  if (!isRecord(raw)) return fail('is not an object.');
  // JSON.parse makes "__proto__" an own key, so Object.keys sees it like any other unknown key
  for (const k of Object.keys(raw)) if (!MAPPING_KEYS.has(k)) fail(`has the unknown field ${JSON.stringify(k)}.`);
  const name = raw.name;
  const np = options.lenientName ? (typeof name === 'string' && name.length > 0 ? null : 'has no name.') : syntaxProblem(name);
  if (np) fail(np.charAt(0).toLowerCase() + np.slice(1));
  if (raw.description !== undefined && typeof raw.description !== 'string') fail('"description" must be text.');
  const grid = (key: 'nu' | 'nv'): number => {
    const n = raw[key];
    return Number.isInteger(n) && (n as number) >= 1 && (n as number) <= MAX_GRID ? (n as number) : fail(`"${key}" must be a whole number from 1 to ${MAX_GRID}.`);
  };
  const nu = grid('nu');
  const nv = grid('nv');
  const dof = spec.joints.length;
  const rows = raw.posesDeg;
  if (!Array.isArray(rows) || rows.length !== nv) return fail(`"posesDeg" must have ${nv} rows (nv).`);
  const posesDeg = rows.map((row, r) => {
    if (!Array.isArray(row) || row.length !== nu) return fail(`posesDeg[${r}] must have ${nu} poses (nu).`);
    return row.map((pose, c) => {
      if (!Array.isArray(pose) || pose.length !== dof) {
        return fail(`posesDeg[${r}][${c}] must have ${dof} angles, one per joint (${spec.joints.map((j) => j.name).join(', ')}).`);
      }
      return pose.map((a, d) => {
        if (typeof a !== 'number' || !Number.isFinite(a)) return fail(`posesDeg[${r}][${c}][${d}] is not a finite number.`);
        if (Math.abs(a) > ANGLE_BOUND_DEG) return fail(`posesDeg[${r}][${c}][${d}] is ${a}°, beyond ±${ANGLE_BOUND_DEG}°.`);
        return a;
      });
    });
  });
  const mirror: [string, string][] = [];
  if (raw.mirror !== undefined) {
    if (!Array.isArray(raw.mirror) || raw.mirror.length > dof) fail('"mirror" must be a list of joint pairs.');
    const used = new Set<string>();
    const names = spec.joints.map((j) => j.name);
    for (const [i, pair] of (raw.mirror as unknown[]).entries()) {
      if (!Array.isArray(pair) || pair.length !== 2 || typeof pair[0] !== 'string' || typeof pair[1] !== 'string') fail(`mirror[${i}] must be two joint names.`);
      const [a, b] = pair as [string, string];
      for (const j of [a, b]) {
        if (!names.includes(j)) fail(`mirror[${i}] names ${JSON.stringify(j)}, which is not a joint (${names.join(', ')}).`);
        if (used.has(j)) fail(`mirror[${i}]: the joint ${JSON.stringify(j)} is in two pairs.`);
        used.add(j);
      }
      if (a === b) fail(`mirror[${i}] pairs ${JSON.stringify(a)} with itself.`);
      mirror.push([a, b]);
    }
  }
  return { name: name as string, nu, nv, posesDeg, mirror };
}

/** The one text of a mapping: fixed key order, so equal mappings have equal JSON everywhere they travel. */
export function mappingText(m: MappingJson): string {
  return JSON.stringify({ name: m.name, nu: m.nu, nv: m.nv, posesDeg: m.posesDeg, mirror: m.mirror });
}

// ---- the draft -------------------------------------------------------------------------------

export interface GridPoint {
  readonly col: number;
  readonly row: number;
}

const roundAngle = (deg: number) => {
  const r = Math.round(deg / ANGLE_STEP_DEG) * ANGLE_STEP_DEG;
  // 0.1 × k is rarely exact in binary; the shortest decimal is what the JSON should carry
  return Number(r.toFixed(6)) + 0;
};

/** The input (u, v) of grid point (col, row) on an nu × nv grid; a grid one point wide is the same everywhere, so its centre. */
export function gridInput(nu: number, nv: number, col: number, row: number): [number, number] {
  return [nu === 1 ? 0.5 : col / (nu - 1), nv === 1 ? 0.5 : row / (nv - 1)];
}

/** The grid point whose key pose governs (u, v) most: the nearest one. */
export function nearestGridPoint(nu: number, nv: number, u: number, v: number): GridPoint {
  const at = (n: number, x: number) => (n === 1 || !Number.isFinite(x) ? 0 : Math.min(n - 1, Math.max(0, Math.round(x * (n - 1)))));
  return { col: at(nu, u), row: at(nv, v) };
}

/**
 * A mapping being edited: a grid of key poses of one character, one of them selected. Every
 * change keeps it a valid mapping for that character (grid 1…16 per side, one angle per joint,
 * edited angles within the joint's limits), so toJSON() is always accepted by Sim.addMapping.
 */
export class MappingDraft {
  name: string;
  private poses: number[][][];
  private mirrorPairs: [string, string][];
  private sel: GridPoint = { col: 0, row: 0 };

  private constructor(
    readonly spec: EditorSpec,
    m: MappingJson,
  ) {
    this.name = m.name;
    this.poses = m.posesDeg.map((row) => row.map((p) => p.slice()));
    this.mirrorPairs = m.mirror.map(([a, b]) => [a, b]);
  }

  /** Every key pose the character's initial pose; the mirror pairs of its first mapping, so Tab still works. */
  static blank(spec: EditorSpec, nu = 2, nv = 2, name = ''): MappingDraft {
    if (!Number.isInteger(nu) || !Number.isInteger(nv) || nu < 1 || nv < 1 || nu > MAX_GRID || nv > MAX_GRID) {
      throw new Error(`A mapping's grid is 1 to ${MAX_GRID} points per side, not ${nu} × ${nv}.`);
    }
    const pose = spec.initialDeg.slice();
    return new MappingDraft(spec, {
      name,
      nu,
      nv,
      posesDeg: Array.from({ length: nv }, () => Array.from({ length: nu }, () => pose.slice())),
      mirror: spec.builtIns[0]?.mirror ?? [],
    });
  }

  /** A copy of a built-in mapping (by name) or of a mapping's JSON, under `name`. */
  static copy(spec: EditorSpec, source: string, name = ''): MappingDraft {
    const builtIn = spec.builtIns.find((m) => m.name === source);
    const m = builtIn ?? readMapping(spec, source);
    return new MappingDraft(spec, { ...m, name });
  }

  /** A draft from mapping JSON (a saved custom mapping, a paste): hostile input throws an Error saying what is wrong. */
  static fromJSON(spec: EditorSpec, json: string): MappingDraft {
    return new MappingDraft(spec, readMapping(spec, json));
  }

  get nu(): number {
    return this.poses[0].length;
  }
  get nv(): number {
    return this.poses.length;
  }
  get mirror(): readonly (readonly [string, string])[] {
    return this.mirrorPairs;
  }

  get selected(): GridPoint {
    return this.sel;
  }

  select(col: number, row: number): void {
    if (!Number.isInteger(col) || !Number.isInteger(row) || col < 0 || row < 0 || col >= this.nu || row >= this.nv) {
      throw new RangeError(`There is no grid point (${col}, ${row}) on a ${this.nu} × ${this.nv} grid.`);
    }
    this.sel = { col, row };
  }

  /** Selects the key pose nearest (u, v). */
  selectNearest(u: number, v: number): GridPoint {
    const p = nearestGridPoint(this.nu, this.nv, u, v);
    this.select(p.col, p.row);
    return p;
  }

  /** The (u, v) of a grid point (the selected one by default). */
  inputOf(col = this.sel.col, row = this.sel.row): [number, number] {
    return gridInput(this.nu, this.nv, col, row);
  }

  /** A key pose, degrees per joint (a copy). */
  pose(col = this.sel.col, row = this.sel.row): number[] {
    const p = this.poses[row]?.[col];
    if (!p) throw new RangeError(`There is no grid point (${col}, ${row}) on a ${this.nu} × ${this.nv} grid.`);
    return p.slice();
  }

  jointIndex(joint: number | string): number {
    const i = typeof joint === 'number' ? joint : this.spec.joints.findIndex((j) => j.name === joint);
    if (!Number.isInteger(i) || i < 0 || i >= this.spec.joints.length) throw new RangeError(`${this.spec.character} has no joint ${JSON.stringify(joint)}.`);
    return i;
  }

  /** Sets one joint's angle in the selected key pose, clamped to the joint's limits; returns the angle kept. */
  setAngle(joint: number | string, deg: number): number {
    const j = this.spec.joints[this.jointIndex(joint)];
    if (typeof deg !== 'number' || !Number.isFinite(deg)) throw new RangeError(`The angle for ${j.name} must be a number, not ${String(deg)}.`);
    const kept = Math.min(j.maxDeg, Math.max(j.minDeg, roundAngle(deg)));
    this.poses[this.sel.row][this.sel.col][j.index] = kept;
    return kept;
  }

  /** Sets the whole selected key pose (each angle clamped). */
  setPose(anglesDeg: readonly number[]): void {
    if (anglesDeg.length !== this.spec.joints.length) throw new RangeError(`A pose of ${this.spec.character} has ${this.spec.joints.length} angles, not ${anglesDeg.length}.`);
    anglesDeg.forEach((a, i) => this.setAngle(i, a));
  }

  /**
   * Inserts a column of key poses before column `at` (0 … nu). Its poses are the mean of the
   * columns either side, or a copy of the edge column at an end. The grid stays evenly spread
   * over u, so every column moves; the key poses themselves are kept. Returns the new column.
   */
  addColumn(at: number): number {
    this.checkInsert(at, this.nu, 'column');
    for (const row of this.poses) row.splice(at, 0, between(row[at - 1], row[at]));
    if (this.sel.col >= at) this.sel = { col: this.sel.col + 1, row: this.sel.row };
    return at;
  }

  /** Inserts a row before row `at` (0 … nv; rows go up in v), like addColumn. Returns the new row. */
  addRow(at: number): number {
    this.checkInsert(at, this.nv, 'row');
    const below = this.poses[at - 1];
    const above = this.poses[at];
    const row = Array.from({ length: this.nu }, (_, c) => between(below?.[c], above?.[c]));
    this.poses.splice(at, 0, row);
    if (this.sel.row >= at) this.sel = { col: this.sel.col, row: this.sel.row + 1 };
    return at;
  }

  removeColumn(at: number): void {
    this.checkRemove(at, this.nu, 'column');
    for (const row of this.poses) row.splice(at, 1);
    if (this.sel.col > at || this.sel.col === this.nu) this.sel = { col: this.sel.col - 1, row: this.sel.row };
  }

  removeRow(at: number): void {
    this.checkRemove(at, this.nv, 'row');
    this.poses.splice(at, 1);
    if (this.sel.row > at || this.sel.row === this.nv) this.sel = { col: this.sel.col, row: this.sel.row - 1 };
  }

  /** Why the draft's name cannot be saved, or null. */
  nameProblem(customs: readonly string[], replacing: string | null = null): string | null {
    return nameProblem(this.name, { builtIns: this.spec.builtIns.map((m) => m.name), customs, replacing });
  }

  toMapping(name = this.name): MappingJson {
    return { name, nu: this.nu, nv: this.nv, posesDeg: this.poses.map((row) => row.map((p) => p.slice())), mirror: this.mirrorPairs.map(([a, b]) => [a, b]) };
  }

  /**
   * The text Sim.addMapping takes (a string, so JSON.stringify(draft) would quote it: call this).
   * Throws if the name cannot be a mapping's at all; whether it clashes is nameProblem's question.
   */
  toJSON(): string {
    const p = syntaxProblem(this.name);
    if (p) throw new Error(p);
    return mappingText(this.toMapping());
  }

  /** The draft under another name, for previewing on the live Sim before it has a name of its own. */
  jsonAs(name: string): string {
    return mappingText(this.toMapping(name));
  }

  clone(): MappingDraft {
    const d = new MappingDraft(this.spec, this.toMapping());
    d.sel = this.sel;
    return d;
  }

  private checkInsert(at: number, n: number, what: string): void {
    if (n >= MAX_GRID) throw new RangeError(`A mapping has at most ${MAX_GRID} ${what}s.`);
    if (!Number.isInteger(at) || at < 0 || at > n) throw new RangeError(`A ${what} goes in at 0 … ${n}, not ${String(at)}.`);
  }

  private checkRemove(at: number, n: number, what: string): void {
    if (n <= 1) throw new RangeError(`A mapping needs at least one ${what}.`);
    if (!Number.isInteger(at) || at < 0 || at >= n) throw new RangeError(`There is no ${what} ${String(at)}.`);
  }
}

/** The pose halfway between two key poses, or a copy of the one that exists (at an edge). */
function between(a: readonly number[] | undefined, b: readonly number[] | undefined): number[] {
  if (a && b) return a.map((x, i) => roundAngle((x + b[i]) / 2));
  return (a ?? b)!.slice();
}

// ---- the store -------------------------------------------------------------------------------

export interface CustomMapping {
  readonly name: string;
  /** the canonical JSON, as Sim.addMapping, the Recorder and the prediction jobs take it */
  readonly json: string;
}

export interface SaveOptions {
  /** the saved mapping this one may overwrite (keeping its place, so its 1–9 key stays) */
  readonly replacing?: string | null;
}

/** Anything with Sim.addMapping (the real Sim, a worker's, a test's). */
export interface MappingTarget {
  readonly character: string;
  mappings(): string[];
  addMapping(json: string): string;
}

/**
 * The custom mappings of every character, persisted in a Storage (localStorage in the app, a
 * fake in tests) under STORAGE_PREFIX + character as a JSON array of mappings, in the order they
 * were first saved. That order is the order they are given to every Sim, which makes the Sim's
 * identity (and so snapshots and state hashes) the same wherever the same store is applied, and
 * gives them the 1–9 keys after the built-in ones.
 *
 * Reading is defensive: an entry that is corrupt, clashes or does not fit is left out with a
 * message in problems(), and the rest load. Nothing is written until the next save or remove,
 * which writes only what loaded (the message says so).
 */
export class CustomMappings {
  private readonly cache = new Map<string, { list: CustomMapping[]; problems: string[] }>();
  private readonly specs = new Map<string, EditorSpec>();

  /**
   * @param storage null when the browser refuses storage: mappings then last for the page's life
   * @param specOf Sim.characterSpec
   */
  constructor(
    private readonly storage: KeyValueStore | null,
    private readonly specOf: (character: string) => string,
  ) {}

  spec(character: string): EditorSpec {
    let s = this.specs.get(character);
    if (!s) {
      s = editorSpec(this.specOf(character));
      this.specs.set(character, s);
    }
    return s;
  }

  /** The custom mappings of a character, in their stable order. */
  list(character: string): readonly CustomMapping[] {
    return this.entry(character).list;
  }

  names(character: string): string[] {
    return this.list(character).map((m) => m.name);
  }

  json(character: string, name: string): string | undefined {
    return this.list(character).find((m) => m.name === name)?.json;
  }

  /** name → JSON in order: the Recorder's `custom` option. */
  asMap(character: string): Map<string, string> {
    return new Map(this.list(character).map((m) => [m.name, m.json]));
  }

  /** The JSON in order: a prediction job's `customMappings` (the worker adds them in this order). */
  jsonList(character: string): string[] {
    return this.list(character).map((m) => m.json);
  }

  /** Why stored entries of the character were left out when it was read (empty when none were). */
  problems(character: string): readonly string[] {
    return this.entry(character).problems;
  }

  /** How many more custom mappings the character can hold. */
  room(character: string): number {
    return MAX_MAPPINGS - this.spec(character).builtIns.length - this.list(character).length;
  }

  /** Why `name` cannot be saved for the character, or null. */
  nameProblem(character: string, name: string, replacing: string | null = null): string | null {
    return nameProblem(name, { builtIns: this.spec(character).builtIns.map((m) => m.name), customs: this.names(character), replacing });
  }

  /**
   * Saves a draft (or mapping JSON) for its character, replacing `options.replacing` if that is its
   * name. Throws an Error for people (a clash, no room, storage refused) and then changes nothing.
   * Returns the saved mapping's name.
   */
  save(draft: MappingDraft | { character: string; json: string }, options: SaveOptions = {}): string {
    const character = draft instanceof MappingDraft ? draft.spec.character : draft.character;
    // another tab may have saved since this one read: start from what is stored now
    this.reload(character);
    const d = draft instanceof MappingDraft ? draft : MappingDraft.fromJSON(this.spec(character), draft.json);
    if (d.spec.character !== character) throw new Error(`This draft is of ${d.spec.character}, not ${character}.`);
    const problem = this.nameProblem(character, d.name, options.replacing ?? null);
    if (problem) throw new Error(problem);
    const list = this.list(character).slice();
    const saved: CustomMapping = { name: d.name, json: d.toJSON() };
    const at = list.findIndex((m) => m.name === d.name);
    if (at >= 0) list[at] = saved;
    else {
      if (this.room(character) <= 0) {
        throw new Error(`${character} holds at most ${MAX_MAPPINGS} mappings, built in and custom together; remove a custom one to make room.`);
      }
      list.push(saved);
    }
    this.write(character, list);
    return d.name;
  }

  /** Removes a custom mapping; false if there was none of that name. */
  remove(character: string, name: string): boolean {
    this.reload(character);
    const list = this.list(character).filter((m) => m.name !== name);
    if (list.length === this.list(character).length) return false;
    this.write(character, list);
    return true;
  }

  /** Forgets what was read, so the next call reads the storage again. */
  reload(character?: string): void {
    if (character === undefined) this.cache.clear();
    else this.cache.delete(character);
  }

  /**
   * Gives a Sim the custom mappings of its character, in the stable order, skipping any it has.
   * Returns the names it holds afterwards, in order, which is what a Recorder and the prediction
   * jobs must be given. A mapping the physics refuses is left out and noted in problems().
   */
  applyTo(sim: MappingTarget): string[] {
    const character = sim.character;
    const have = new Set(sim.mappings());
    const applied: string[] = [];
    for (const m of this.list(character)) {
      if (!have.has(m.name)) {
        try {
          sim.addMapping(m.json);
        } catch (e) {
          this.entry(character).problems.push(`The custom mapping ${JSON.stringify(m.name)} could not be loaded: ${messageOf(e)}`);
          continue;
        }
      }
      applied.push(m.name);
    }
    return applied;
  }

  private key(character: string): string {
    return STORAGE_PREFIX + character;
  }

  private entry(character: string): { list: CustomMapping[]; problems: string[] } {
    let e = this.cache.get(character);
    if (!e) {
      e = this.read(character);
      this.cache.set(character, e);
    }
    return e;
  }

  private read(character: string): { list: CustomMapping[]; problems: string[] } {
    const spec = this.spec(character);
    const list: CustomMapping[] = [];
    const problems: string[] = [];
    const dropped = 'It was left out, and will be dropped from storage at the next save.';
    let text: string | null = null;
    try {
      text = this.storage?.getItem(this.key(character)) ?? null;
    } catch (e) {
      problems.push(`The saved mappings of ${character} could not be read (${messageOf(e)}).`);
    }
    if (text === null) return { list, problems };
    let raw: unknown;
    try {
      raw = JSON.parse(text);
    } catch {
      raw = undefined;
    }
    if (!Array.isArray(raw)) {
      problems.push(`The saved mappings of ${character} are damaged (not a JSON list). They were left out, and will be replaced at the next save.`);
      return { list, problems };
    }
    const builtIns = spec.builtIns.map((m) => m.name);
    for (const [i, item] of raw.entries()) {
      const label = isRecord(item) && typeof item.name === 'string' && item.name.length <= 60 ? JSON.stringify(item.name) : `number ${i + 1}`;
      let d: MappingDraft;
      try {
        d = MappingDraft.fromJSON(spec, JSON.stringify(item));
      } catch (e) {
        problems.push(`The saved mapping ${label} of ${character} is damaged: ${messageOf(e)} ${dropped}`);
        continue;
      }
      const clash = nameProblem(d.name, { builtIns, customs: list.map((m) => m.name) });
      if (clash) {
        problems.push(`The saved mapping ${label} of ${character} cannot be used: ${clash} ${dropped}`);
        continue;
      }
      if (builtIns.length + list.length >= MAX_MAPPINGS) {
        problems.push(`The saved mapping ${label} of ${character} does not fit: ${character} holds at most ${MAX_MAPPINGS} mappings. ${dropped}`);
        continue;
      }
      list.push({ name: d.name, json: d.toJSON() });
    }
    return { list, problems };
  }

  private write(character: string, list: CustomMapping[]): void {
    const text = `[${list.map((m) => m.json).join(',')}]`;
    if (this.storage) {
      try {
        this.storage.setItem(this.key(character), text);
      } catch (e) {
        throw new Error(`The browser refused to store the mappings (${messageOf(e)}); nothing was saved.`);
      }
    }
    this.cache.set(character, { list, problems: [] });
  }
}

// ---- posing by dragging ----------------------------------------------------------------------

/** [x, y, angle] per link, world metres, radians: the layout of Sim.linkPoses() and targetPoses(). */
export type Poses = ArrayLike<number>;

function world(poses: Poses, link: number, p: Vec2): [number, number] {
  const x = poses[3 * link], y = poses[3 * link + 1], a = poses[3 * link + 2];
  const c = Math.cos(a), s = Math.sin(a);
  return [x + c * p[0] - s * p[1], y + s * p[0] + c * p[1]];
}

/**
 * The link poses of a key pose: the root link where `root` ([x, y, angle], e.g. the first three
 * numbers of Sim.targetPoses()) puts it, every joint at its angle. This is what Sim.targetPoses()
 * gives while the Sim's input sits on that key pose, computed here so the wireframe and the drag
 * follow the draft itself, not whatever the Sim was last given (or its mirror switch).
 */
export function keyPosePoses(spec: EditorSpec, root: ArrayLike<number>, anglesDeg: readonly number[]): Float64Array {
  const out = new Float64Array(3 * spec.links.length);
  out[0] = root[0];
  out[1] = root[1];
  out[2] = root[2];
  for (const j of spec.joints) {
    const [px, py] = world(out, j.parent, j.parentAnchor);
    const a = out[3 * j.parent + 2] + (anglesDeg[j.index] * Math.PI) / 180;
    const c = Math.cos(a), s = Math.sin(a);
    out[3 * j.child] = px - (c * j.childAnchor[0] - s * j.childAnchor[1]);
    out[3 * j.child + 1] = py - (s * j.childAnchor[0] + c * j.childAnchor[1]);
    out[3 * j.child + 2] = a;
  }
  return out;
}

/** A joint's hinge in world metres. */
export function jointPivot(spec: EditorSpec, poses: Poses, joint: number): [number, number] {
  const j = spec.joints[joint];
  return world(poses, j.parent, j.parentAnchor);
}

/** The joint whose hinge is nearest (x, y), within `maxDistance` metres; null if none is. */
export function nearestJoint(spec: EditorSpec, poses: Poses, x: number, y: number, maxDistance = Infinity): number | null {
  let best: number | null = null;
  let bestD = maxDistance;
  for (const j of spec.joints) {
    const [px, py] = jointPivot(spec, poses, j.index);
    const d = Math.hypot(x - px, y - py);
    if (d <= bestD) {
      best = j.index;
      bestD = d;
    }
  }
  return best;
}

/**
 * The joint to turn when the performer presses at (x, y): the one whose child link is nearest,
 * measured to the segment from its hinge through its centre of mass to as far again (roughly the
 * link's far end), within `maxDistance` metres. Where links overlap (the biped's legs side by
 * side) the near-side one wins, as it is the one drawn on top.
 */
export function pickJoint(spec: EditorSpec, poses: Poses, x: number, y: number, maxDistance: number): number | null {
  let best: number | null = null;
  let bestD = Infinity;
  let bestFar = true;
  for (const j of spec.joints) {
    const [ax, ay] = jointPivot(spec, poses, j.index);
    const bx = 2 * poses[3 * j.child] - ax;
    const by = 2 * poses[3 * j.child + 1] - ay;
    const d = segmentDistance(x, y, ax, ay, bx, by);
    if (d > maxDistance) continue;
    const far = spec.far[j.child];
    const better = d < bestD - 1e-9 || (Math.abs(d - bestD) <= 1e-9 && bestFar && !far);
    if (better) {
      best = j.index;
      bestD = d;
      bestFar = far;
    }
  }
  return best;
}

function segmentDistance(px: number, py: number, ax: number, ay: number, bx: number, by: number): number {
  const dx = bx - ax, dy = by - ay;
  const len2 = dx * dx + dy * dy;
  const t = len2 > 0 ? Math.min(1, Math.max(0, ((px - ax) * dx + (py - ay) * dy) / len2)) : 0;
  return Math.hypot(px - (ax + t * dx), py - (ay + t * dy));
}

/** A joint's angle in `poses`, radians: the child's angle less the parent's. */
export function jointAngleIn(spec: EditorSpec, poses: Poses, joint: number): number {
  const j = spec.joints[joint];
  return poses[3 * j.child + 2] - poses[3 * j.parent + 2];
}

/**
 * How far off the child link's own direction the pointer was pressed, radians, so a drag turns
 * the link from where it is rather than snapping it to point at the pointer.
 */
export function grabOffset(spec: EditorSpec, poses: Poses, joint: number, x: number, y: number): number {
  const j = spec.joints[joint];
  const [px, py] = jointPivot(spec, poses, joint);
  if (Math.hypot(x - px, y - py) < 1e-9) return 0;
  return wrapPi(Math.atan2(y - py, x - px) - (poses[3 * j.child + 2] + j.restAngle));
}

/**
 * The joint angle (degrees) that turns the joint's child link towards world point (x, y): the
 * direction of the point from the hinge, less the parent's angle and the child's rest direction
 * (and `offset`, from grabOffset). Of the angles that differ by whole turns, the one within the
 * joint's limits nearest its angle in `poses`; if none is within them, the nearer limit. Rounded
 * to ANGLE_STEP_DEG. A point on the hinge itself gives the angle in `poses`.
 */
export function dragAngle(spec: EditorSpec, poses: Poses, joint: number, x: number, y: number, offset = 0): number {
  const j = spec.joints[joint];
  const current = (jointAngleIn(spec, poses, joint) * 180) / Math.PI;
  const [px, py] = jointPivot(spec, poses, joint);
  if (Math.hypot(x - px, y - py) < 1e-9) return clampDeg(j, current);
  const q = ((Math.atan2(y - py, x - px) - offset - j.restAngle - poses[3 * j.parent + 2]) * 180) / Math.PI;
  const base = q - 360 * Math.round((q - current) / 360);
  let best: number | null = null;
  for (let k = -2; k <= 2; k++) {
    const c = base + 360 * k;
    if (c >= j.minDeg && c <= j.maxDeg && (best === null || Math.abs(c - current) < Math.abs(best - current))) best = c;
  }
  if (best === null) {
    const gap = (a: number) => Math.abs(wrap180(q - a));
    best = gap(j.minDeg) <= gap(j.maxDeg) ? j.minDeg : j.maxDeg;
  }
  return clampDeg(j, best);
}

function clampDeg(j: EditorJoint, deg: number): number {
  return Math.min(j.maxDeg, Math.max(j.minDeg, roundAngle(deg)));
}

const wrap180 = (deg: number) => deg - 360 * Math.round(deg / 360);
const wrapPi = (rad: number) => rad - 2 * Math.PI * Math.round(rad / (2 * Math.PI));

