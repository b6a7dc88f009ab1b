// Posing without physics: a key pose's link poses from its joint angles, standing on the ground,
// and the kinematics that turn a press and a drag on the canvas into a joint angle, on the one
// link transform the drawing uses (character.ts toWorld). No DOM.
import { toWorld } from '../character';
import type { MappingDraft } from './draft';
import { roundAngle, type EditorJoint, type EditorSpec } from './spec';
import type { TrialState } from './trial';

/** [x, y, angle] per link, world metres, radians: the layout of Sim.linkPoses() and targetPoses(). */
export type Poses = ArrayLike<number>;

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
    const [px, py] = toWorld(out, j.parent, j.parentAnchor);
    const a = out[3 * j.parent + 2] + (anglesDeg[j.index] * Math.PI) / 180;
    const c = Math.cos(a), s = Math.sin(a);
    out[3 * j.child] = px - (c * j.childAnchor[0] - s * j.childAnchor[1]);
    out[3 * j.child + 1] = py - (s * j.childAnchor[0] + c * j.childAnchor[1]);
    out[3 * j.child + 2] = a;
  }
  return out;
}

/**
 * The root height that stands a key pose on the ground: its lowest contact point on y = 0, the
 * root turned as the character starts. A character without contact points keeps its starting height.
 */
export function groundedRootY(spec: EditorSpec, anglesDeg: readonly number[]): number {
  if (spec.contacts.length === 0) return spec.rootY;
  const poses = keyPosePoses(spec, [0, 0, spec.rootAngle], anglesDeg);
  let lowest = Infinity;
  for (const c of spec.contacts) lowest = Math.min(lowest, toWorld(poses, c.link, c.point)[1]);
  return -lowest;
}

/**
 * A key pose as the editor shows it: upright (the root turned as the character starts), its root
 * at `x`, standing on the ground, or with the root at height `rootY` when given (held still during
 * a drag, so the part dragged stays under the pointer while the lowest point changes).
 */
export function standingPoses(spec: EditorSpec, x: number, anglesDeg: readonly number[], rootY = groundedRootY(spec, anglesDeg)): Float64Array {
  return keyPosePoses(spec, [x, rootY, spec.rootAngle], anglesDeg);
}

/** A joint's hinge in world metres. */
export function jointPivot(spec: EditorSpec, poses: Poses, joint: number): [number, number] {
  const j = spec.joints[joint];
  return toWorld(poses, j.parent, j.parentAnchor);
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

/** Plain data for drawing the editor over the scene. */
export interface EditorOverlay {
  readonly character: string;
  /** the edited key pose, [x, y, angle] per link, world metres, standing where the character is (during a try, the try's moment) */
  readonly poses: Float64Array;
  /** each joint's hinge, world metres, in joint order; none during a try (there is nothing to grab) */
  readonly pivots: readonly (readonly [number, number])[];
  /** a try on screen (trial.ts), null while posing */
  readonly trying: TrialState | null;
  /** the joint being dragged or last dragged, and the one under the pointer */
  readonly selectedJoint: number | null;
  readonly hoverJoint: number | null;
  readonly grid: {
    readonly nu: number;
    readonly nv: number;
    readonly points: readonly { readonly col: number; readonly row: number; readonly u: number; readonly v: number; readonly selected: boolean }[];
  };
  /** the selected key pose and its input */
  readonly selected: { readonly col: number; readonly row: number; readonly u: number; readonly v: number };
}

/** The overlay of the draft's selected key pose standing at `poses`, with its hinges and the grid (a try's moment: no hinges). */
export function editorOverlay(
  character: string,
  s: EditorSpec,
  d: MappingDraft,
  poses: Float64Array,
  selectedJoint: number | null,
  hoverJoint: number | null,
  trying: TrialState | null = null,
): EditorOverlay {
  const points = [];
  for (let row = 0; row < d.nv; row++) {
    for (let col = 0; col < d.nu; col++) {
      const [u, v] = d.inputOf(col, row);
      points.push({ col, row, u, v, selected: col === d.selected.col && row === d.selected.row });
    }
  }
  const [u, v] = d.inputOf();
  return {
    character,
    poses,
    pivots: trying ? [] : s.joints.map((j) => jointPivot(s, poses, j.index)),
    trying,
    selectedJoint,
    hoverJoint,
    grid: { nu: d.nu, nv: d.nv, points },
    selected: { col: d.selected.col, row: d.selected.row, u, v },
  };
}
