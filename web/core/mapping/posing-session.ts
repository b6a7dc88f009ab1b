// Posing on the canvas during one editing (docs/mapping-editor.md "Posing holds the body still"):
// the key pose being edited stands where the character stood when the editor opened, a press
// grabs the part under it, and a drag turns that part about its hinge. Kinematic: the live Sim is
// not touched, so a dragged part follows the pointer exactly. No DOM.
import type { MappingDraft } from './draft';
import { dragAngle, editorOverlay, grabOffset, groundedRootY, pickJoint, standingPoses, type EditorOverlay } from './posing';
import type { EditorSpec } from './spec';

/** How close (CSS px) to a part of the character a press must be to grab it. */
export const PICK_PX = 14;

/** Canvas CSS px → world metres, null before the first frame has placed the camera. */
export type CanvasToWorld = (px: number, py: number) => readonly [number, number] | null;

/** Where the character stands when the editor opens: its root's x, and the centre of mass the camera follows. */
export interface Stand {
  x: number;
  com: Float64Array;
}

export class PosingSession {
  /** the root's height is held during a drag, so the part dragged stays under the pointer */
  private drag: { joint: number; offset: number; rootY: number } | null = null;
  private selectedJoint: number | null = null;
  private hoverJoint: number | null = null;

  constructor(
    private readonly spec: EditorSpec,
    readonly stand: Stand,
    private readonly canvasToWorld: CanvasToWorld,
  ) {}

  get dragging(): boolean {
    return this.drag !== null;
  }

  /** Another draft: nothing is held, selected or under the pointer. */
  reset(): void {
    this.drag = null;
    this.selectedJoint = null;
    this.hoverJoint = null;
  }

  /** The drag ends where it is (the pose changes by other means: put back, a try). */
  letGo(): void {
    this.drag = null;
  }

  /** The joint whose angle was typed is the selected one. */
  selectJoint(joint: number): void {
    this.selectedJoint = joint;
  }

  /** The edited key pose's link poses, standing on the ground where the character stands (during a drag, at the height it had when grabbed). */
  poses(draft: MappingDraft): Float64Array {
    const pose = draft.pose();
    return standingPoses(this.spec, this.stand.x, pose, this.drag?.rootY ?? groundedRootY(this.spec, pose));
  }

  /** A press: grabs the part under it, if there is one (true). */
  grab(draft: MappingDraft, px: number, py: number): boolean {
    const hit = this.pickAt(draft, px, py);
    if (!hit) return false;
    this.drag = { joint: hit.joint, offset: grabOffset(this.spec, hit.poses, hit.joint, hit.x, hit.y), rootY: hit.poses[1]! };
    this.selectedJoint = hit.joint;
    return true;
  }

  /** The pointer moved without a drag: the part under it is highlighted. */
  hover(draft: MappingDraft, px: number, py: number): void {
    this.hoverJoint = this.pickAt(draft, px, py)?.joint ?? null;
  }

  /** The pointer moved during a drag: the grabbed joint turns towards it; true if the draft changed. */
  dragTo(draft: MappingDraft, px: number, py: number): boolean {
    const drag = this.drag;
    if (!drag) return false;
    const w = this.worldAt(px, py);
    const poses = this.poses(draft);
    if (!w) return false;
    draft.setAngle(drag.joint, dragAngle(this.spec, poses, drag.joint, w[0], w[1], drag.offset));
    return true;
  }

  /** The edited key pose with its hinges and the grid, for the overlay. */
  overlay(character: string, draft: MappingDraft): EditorOverlay {
    return editorOverlay(character, this.spec, draft, this.poses(draft), this.selectedJoint, this.hoverJoint);
  }

  private worldAt(px: number, py: number): readonly [number, number] | null {
    const w = this.canvasToWorld(px, py);
    return w && Number.isFinite(w[0]) && Number.isFinite(w[1]) ? w : null;
  }

  private pickAt(draft: MappingDraft, px: number, py: number): { joint: number; x: number; y: number; poses: Float64Array } | null {
    const w = this.worldAt(px, py);
    const edge = this.worldAt(px + PICK_PX, py);
    const poses = this.poses(draft);
    if (!w || !edge) return null;
    const joint = pickJoint(this.spec, poses, w[0], w[1], Math.hypot(edge[0] - w[0], edge[1] - w[1]));
    return joint === null ? null : { joint, x: w[0], y: w[1], poses };
  }
}
