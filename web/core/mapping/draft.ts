// The mapping being edited: a grid of key poses, one selected, each an angle per joint (degrees,
// kept within the joint's limits), with columns and rows to add and remove. No DOM.
import { maxGrid, mappingText, nameProblem, readMapping, roundAngle, syntaxProblem, type EditorSpec, type MappingJson } from './spec';

export interface GridPoint {
  readonly col: number;
  readonly row: number;
}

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
    if (!Number.isInteger(nu) || !Number.isInteger(nv) || nu < 1 || nv < 1 || nu > maxGrid() || nv > maxGrid()) {
      throw new Error(`A mapping's grid is 1 to ${maxGrid()} points per side, not ${nu} × ${nv}.`);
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
   * Puts back a pose the selected key pose held before (pose() as it was), exactly: unlike
   * setPose it does not clamp, since a copied built-in key pose may lie past a joint's limits.
   */
  restorePose(anglesDeg: readonly number[]): void {
    if (anglesDeg.length !== this.spec.joints.length || !anglesDeg.every((a) => typeof a === 'number' && Number.isFinite(a))) {
      throw new RangeError(`A pose of ${this.spec.character} is ${this.spec.joints.length} finite angles.`);
    }
    this.poses[this.sel.row][this.sel.col] = anglesDeg.slice();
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

  /** The draft under another name, for trying it (trial.ts) before it has a name of its own. */
  jsonAs(name: string): string {
    return mappingText(this.toMapping(name));
  }

  clone(): MappingDraft {
    const d = new MappingDraft(this.spec, this.toMapping());
    d.sel = this.sel;
    return d;
  }

  private checkInsert(at: number, n: number, what: string): void {
    if (n >= maxGrid()) throw new RangeError(`A mapping has at most ${maxGrid()} ${what}s.`);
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
