// One frame of a simulation that is not the live session — the player's replay, the video export —
// drawn the way the main screen draws the live one: scene, character, desired pose, input square
// with the input held and each direction's meaning, and the red dot when that input came from
// automatic control.
import { CameraRig, stageCamera, type Camera } from '../core/camera';
import { characterExtent, type CharacterDrawing, type Extent } from '../core/character';
import { inputToPoint } from '../core/input';
import type { Box } from '../core/predictions/screen-box';
import { markBoxes, SquareLabels } from '../core/square-labels';
import type { StageLayout } from '../core/stage-layout';
import { autoDotLayer } from './auto-dot';
import { drawOverlays, drawScene, drawSquareLabels } from './presenter';
import type { PerformWords } from '../core/coach';
import type { PhysicsSim } from '../core/physics-port';
import { worldShape, type WorldSource } from '../core/world';

/** What is drawn of the Sim. */
export type SimFrameSource = Pick<PhysicsSim, 'linkPoses' | 'targetPoses' | 'com' | 'input' | 'mapping'> & WorldSource;

export interface SimFrameOptions {
  drawing: CharacterDrawing;
  /** the character's standing box, for the scale */
  extent: Extent;
  wireframe: boolean;
  inputSquare: boolean;
  /** the input in force came from automatic control */
  auto: boolean;
  /** the character's words for its mappings' directions (a custom mapping has none: u and v then) */
  words?: PerformWords | null;
}

export class SimFramePainter {
  private readonly rig = new CameraRig();
  private key = 0;
  private readonly labels = new SquareLabels();

  /** The next frame starts a new shot: the camera snaps to the character instead of panning. */
  cut(): void {
    this.key++;
  }

  /** The frame's camera, following the character: once a frame, before `draw`. */
  camera(width: number, sim: SimFrameSource, o: SimFrameOptions, realSeconds: number, stage: StageLayout): Camera {
    const body = characterExtent(o.drawing, sim.linkPoses());
    return stageCamera(this.rig.follow(this.key, sim.com()[0]!, body, worldShape(sim), realSeconds), stage, o.extent, width);
  }

  /**
   * `camera` from `camera()`; `stage`: where things stand; `avoid`: what the caller draws over the
   * square (its predictions), which the square's labels keep clear of, as they do of the input's mark.
   */
  draw(ctx: CanvasRenderingContext2D, width: number, height: number, sim: SimFrameSource, o: SimFrameOptions, camera: Camera, stage: StageLayout, avoid: readonly Box[] = []): void {
    const poses = sim.linkPoses();
    const i = sim.input();
    const input = { u: i[0], v: i[1] };
    const world = worldShape(sim);
    const { square } = stage;
    const axes = o.words?.mappings[sim.mapping()] ?? null;
    drawScene(ctx, { width, height, camera, drawing: o.drawing, poses, target: o.wireframe ? sim.targetPoses() : null, inputSquare: o.inputSquare ? square : null, input, world, axes });
    const p = inputToPoint(input, square);
    if (o.inputSquare && axes) drawSquareLabels(ctx, square, axes, this.labels, [...avoid, ...markBoxes([p])]);
    if (o.auto) drawOverlays(ctx, [autoDotLayer(() => ({ objective: '', u: input.u, v: input.v, saturated: false }))], { camera, square, cursor: p, predictions: null, world });
  }
}
