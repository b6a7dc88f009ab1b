// The camera: a scale (pixels per metre, core/stage-layout.ts chooses it per character), a ground
// line, and a horizontal centre that follows the character.

export interface Camera {
  /** world x at the horizontal centre of the view, metres */
  x: number;
  /** pixels per metre */
  ppm: number;
  /** screen y of the ground (world y = 0), CSS px */
  groundY: number;
  /** screen x of world x = `x`, CSS px: where the character is kept */
  centerX: number;
  /** view width, CSS px */
  width: number;
}

/** Follow time constant, real seconds: long enough to be calm, short enough to keep up with a hop. */
export const FOLLOW_SECONDS = 0.4;

/** Moves the camera centre towards `targetX` by one frame of `realSeconds` (exponential follow). */
export function followX(x: number, targetX: number, realSeconds: number): number {
  const k = 1 - Math.exp(-Math.max(0, realSeconds) / FOLLOW_SECONDS);
  return x + (targetX - x) * k;
}

/** world → screen (CSS px). */
export function worldToScreen(cam: Camera, wx: number, wy: number): [number, number] {
  return [cam.centerX + (wx - cam.x) * cam.ppm, cam.groundY - wy * cam.ppm];
}

/** The inverse of worldToScreen: canvas CSS px → world metres. */
export function screenToWorld(cam: Camera, px: number, py: number): [number, number] {
  return [cam.x + (px - cam.centerX) / cam.ppm, (cam.groundY - py) / cam.ppm];
}

/** Keeps the camera centre following the character, snapping when the simulation was replaced. */
export class CameraRig {
  x = 0;
  private generation = -1;

  /** `generation` is Session.generation: a new one means a new simulation, so no slow pan across. */
  update(generation: number, targetX: number, realSeconds: number): number {
    if (generation !== this.generation || !Number.isFinite(this.x)) {
      this.generation = generation;
      this.x = targetX;
    } else if (Number.isFinite(targetX)) {
      this.x = followX(this.x, targetX, realSeconds);
    }
    return this.x;
  }
}
