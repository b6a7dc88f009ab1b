// While the mapping editor is open the main Sim stands still and the stage shows the key pose
// being edited instead of it: the session asks this hold whether it is open and what to show.
import type { ShownPose } from './session-state';

export class EditorHold {
  private isOpen = false;
  private pose: (() => ShownPose | null) | null = null;

  get open(): boolean {
    return this.isOpen;
  }

  /** Opens with the pose to show (none: the Sim's own). False when it was already open. */
  begin(pose?: () => ShownPose | null): boolean {
    if (this.isOpen) return false;
    this.isOpen = true;
    this.pose = pose ?? null;
    return true;
  }

  /** Closes. False when it was not open. */
  end(): boolean {
    if (!this.isOpen) return false;
    this.isOpen = false;
    this.pose = null;
    return true;
  }

  /** The pose the editor holds up, or null when the stage shows the Sim. */
  shown(): ShownPose | null {
    return this.isOpen ? (this.pose?.() ?? null) : null;
  }
}
