// A mapping as data (paper §3.5: "New mappings can be interactively defined to expand the
// character's action repertoire"): what the editor needs of a character (its joints, limits and
// built-in mappings), the rules for a mapping's name, and reading and writing a mapping's JSON.
// A mapping is a grid of key poses over the input square, interpolated bilinearly in wasm
// (physics-wasm/src/mapping.rs). Everything here produces exactly the JSON Sim.addMapping takes,
// and checks it at least as strictly as the physics and the recording format do, so a mapping
// that saves also loads, records, travels in a link and replays.
import { physicsLimits } from '../../physics';
import { messageOf, UNSHOWABLE, utf8Bytes } from '../text';

// ---- limits ----------------------------------------------------------------------------------

// The physics' own limits (Sim.limits()), read when first needed: the physics is initialised by then.
/** Mappings a character can hold, built in and custom together. */
export const maxMappings = (): number => physicsLimits().maxMappings;
/** Grid points per side. */
export const maxGrid = (): number => physicsLimits().mappingGridMax;
/** Longest name, in UTF-8 bytes: the physics counts bytes. */
export const nameMaxBytes = (): number => physicsLimits().mappingNameBytes;
/** Angles the editor produces are kept to this many degrees: far finer than a PD target is tracked, and short in a link. */
export const ANGLE_STEP_DEG = 0.1;
/** An angle on the editor's grid of ANGLE_STEP_DEG, as the shortest decimal (what the JSON carries). */
export const roundAngle = (deg: number) => {
  const r = Math.round(deg / ANGLE_STEP_DEG) * ANGLE_STEP_DEG;
  // 0.1 × k is rarely exact in binary; the shortest decimal is what the JSON should carry
  return Number(r.toFixed(6)) + 0;
};
/** Key-pose angles beyond ±this are refused when read: no joint turns that far, and it keeps hostile input bounded. */
export const ANGLE_BOUND_DEG = 360;
/** A mapping's JSON text, UTF-8 bytes: the recording format's cap on custom mappings (LIMITS.customBytes). */
export const MAPPING_MAX_BYTES = 65536;
/**
 * Try (the draft with physics, on a Sim of its own) gives that Sim the draft under this name, so
 * a draft without a name yet can be tried. No saved mapping may take it.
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

/** A ground contact point: link index and the point in its frame, metres. */
export interface EditorContact {
  readonly link: number;
  readonly point: Vec2;
}

export interface EditorSpec {
  readonly character: string;
  readonly links: readonly string[];
  /** the root link's starting angle (radians) and height (metres): a key pose is shown upright, as the character starts */
  readonly rootAngle: number;
  readonly rootY: number;
  /** where the character touches the ground: a key pose is shown with the lowest of these on it */
  readonly contacts: readonly EditorContact[];
  /** links drawn behind (the biped's far leg): picking prefers the others */
  readonly far: readonly boolean[];
  readonly joints: readonly EditorJoint[];
  /** degrees, one per joint */
  readonly initialDeg: readonly number[];
  readonly builtIns: readonly MappingJson[];
}

export const isRecord = (x: unknown): x is Record<string, unknown> => typeof x === 'object' && x !== null && !Array.isArray(x);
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
  const root = isRecord(raw.root) ? raw.root : {};
  const rootAngleDeg = Number(root.angleDeg ?? 0);
  const rootY = isVec2(root.position) ? root.position[1] : 0;
  if (!Number.isFinite(rootAngleDeg)) fail('root.angleDeg must be a number');
  const contacts = (Array.isArray(raw.contacts) ? (raw.contacts as unknown[]) : []).map((c, i): EditorContact => {
    const link = isRecord(c) ? links.indexOf(String(c.link)) : -1;
    if (!isRecord(c) || link < 0 || !isVec2(c.point)) return fail(`contacts[${i}] needs a link and a point`);
    return { link, point: [c.point[0], c.point[1]] };
  });
  const partial: EditorSpec = {
    character,
    links,
    rootAngle: (rootAngleDeg * Math.PI) / 180,
    rootY,
    contacts,
    far: links.map((l) => farNames.has(l)),
    joints,
    initialDeg,
    builtIns: [],
  };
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

/** What a name may not be, whatever else exists. */
export function syntaxProblem(name: unknown): string | null {
  if (typeof name !== 'string') return 'The name must be text.';
  if (name.length === 0) return 'Give the mapping a name.';
  if (name.trim() !== name) return 'The name may not start or end with a space.';
  const bytes = utf8Bytes(name);
  if (bytes > nameMaxBytes()) return `The name is too long: at most ${nameMaxBytes()} characters (letters outside plain ASCII count as 2 to 4).`;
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

export function readMapping(spec: Pick<EditorSpec, 'joints'>, json: unknown, options: { lenientName?: boolean } = {}): MappingJson {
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
    return Number.isInteger(n) && (n as number) >= 1 && (n as number) <= maxGrid() ? (n as number) : fail(`"${key}" must be a whole number from 1 to ${maxGrid()}.`);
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
