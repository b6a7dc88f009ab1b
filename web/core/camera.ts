// The camera: a scale (pixels per metre) chosen per character so it fills a steady share of the
// window, a ground line at a fixed height, and a horizontal centre that follows the character.
import type { Extent } from './character';

export interface Camera {
  /** world x at the horizontal centre of the view, metres */
  x: number;
  /** pixels per metre */
  ppm: number;
  /** screen y of the ground (world y = 0), CSS px */
  groundY: number;
  /** view width, CSS px */
  width: number;
}

/** Share of the view height the standing character takes. */
export const CHARACTER_SHARE = 0.42;
/** Screen height of the ground line, as a share of the view height from the top. */
export const GROUND_AT = 0.8;
/** Follow time constant, real seconds: long enough to be calm, short enough to keep up with a hop. */
export const FOLLOW_SECONDS = 0.4;

/** Pixels per metre for a character whose standing pose has height `extent` in a view `height` px tall. */
export function framePpm(extent: Extent, height: number): number {
  const standing = Math.max(0.05, extent.maxY - Math.min(0, extent.minY));
  return (CHARACTER_SHARE * height) / standing;
}

/** Moves the camera centre towards `targetX` by one frame of `realSeconds` (exponential follow). */
export function followX(x: number, targetX: number, realSeconds: number): number {
  const k = 1 - Math.exp(-Math.max(0, realSeconds) / FOLLOW_SECONDS);
  return x + (targetX - x) * k;
}

/** world → screen (CSS px). */
export function worldToScreen(cam: Camera, wx: number, wy: number): [number, number] {
  return [cam.width / 2 + (wx - cam.x) * cam.ppm, cam.groundY - wy * cam.ppm];
}

/** The inverse of worldToScreen: canvas CSS px → world metres. */
export function screenToWorld(cam: Camera, px: number, py: number): [number, number] {
  return [cam.x + (px - cam.width / 2) / cam.ppm, (cam.groundY - py) / cam.ppm];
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
