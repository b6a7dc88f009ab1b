// The camera: a scale (pixels per metre, core/stage-layout.ts chooses it per character), a ground
// line, and a centre that follows the character: across with its centre of mass, and up and down
// with the surface under it (a step's top, a pit's floor), so terrain never carries the character
// off the part of the stage the layout keeps for it (on a phone, up under the status box). The
// surface, not the centre of mass, sets the height: a hop then moves the character on the screen
// while the view holds still, and only a new level moves the view.
import type { Extent } from './character';
import { characterPpm, type StageLayout } from './stage-layout';
import { surfaceUnder, type WorldShape } from './world';

export interface Camera {
  /** world x at the horizontal centre of the view, metres */
  x: number;
  /** world y drawn on the ground line, metres: 0 on the flat ground, the followed surface on terrain */
  y: number;
  /** pixels per metre */
  ppm: number;
  /** screen y of the ground line (world y = `y`), CSS px */
  groundY: number;
  /** screen x of world x = `x`, CSS px: where the character is kept */
  centerX: number;
  /** view width, CSS px */
  width: number;
}

/** Follow time constant, real seconds: long enough to be calm, short enough to keep up with a hop. */
export const FOLLOW_SECONDS = 0.4;

/** Moves a camera coordinate towards `target` by one frame of `realSeconds` (exponential follow). */
export function followAxis(x: number, target: number, realSeconds: number): number {
  const k = 1 - Math.exp(-Math.max(0, realSeconds) / FOLLOW_SECONDS);
  return x + (target - x) * k;
}

/** world → screen (CSS px). */
export function worldToScreen(cam: Camera, wx: number, wy: number): [number, number] {
  return [cam.centerX + (wx - cam.x) * cam.ppm, cam.groundY - (wy - cam.y) * cam.ppm];
}

/** The inverse of worldToScreen: canvas CSS px → world metres. */
export function screenToWorld(cam: Camera, px: number, py: number): [number, number] {
  return [cam.x + (px - cam.centerX) / cam.ppm, cam.y + (cam.groundY - py) / cam.ppm];
}

/**
 * The height the camera follows: the highest surface under the character's horizontal extent
 * (what it stands on, or is about to land on, when it straddles an edge); 0 on the flat ground.
 */
export function followHeight(world: WorldShape | null, minX: number, maxX: number): number {
  return Number.isFinite(minX) && Number.isFinite(maxX) ? surfaceUnder(world, minX, maxX) : 0;
}

/** The frame's camera on `stage`, where the rig followed to, at the scale of a character standing `standing`. */
export function stageCamera(at: { x: number; y: number }, stage: StageLayout, standing: Extent, width: number): Camera {
  return { ...at, ppm: characterPpm(stage, standing), groundY: stage.groundY, centerX: stage.characterX, width };
}

/** Keeps the camera following the character, snapping when the simulation was replaced. */
export class CameraRig {
  x = 0;
  y = 0;
  private generation = -1;

  /**
   * `generation` is Session.generation: a new one means a new simulation, so no slow pan across.
   * `targetY` is followHeight(): with the same frames' real seconds as x, so a replay's camera is
   * a function of its states and the frame times it is drawn at, as before.
   */
  update(generation: number, targetX: number, realSeconds: number, targetY = 0): { x: number; y: number } {
    if (generation !== this.generation || !Number.isFinite(this.x) || !Number.isFinite(this.y)) {
      this.generation = generation;
      this.x = targetX;
      this.y = Number.isFinite(targetY) ? targetY : 0;
    } else {
      if (Number.isFinite(targetX)) this.x = followAxis(this.x, targetX, realSeconds);
      if (Number.isFinite(targetY)) this.y = followAxis(this.y, targetY, realSeconds);
    }
    return { x: this.x, y: this.y };
  }

  /** update() towards the character: its centre of mass across, the surface under its body `now` up and down. */
  follow(generation: number, comX: number, now: Extent, world: WorldShape | null, realSeconds: number): { x: number; y: number } {
    return this.update(generation, comX, realSeconds, followHeight(world, now.minX, now.maxX));
  }
}
