// One frame of a simulation that is not the live session — the player's replay, the video export —
// drawn the way the main screen draws the live one: scene, character, desired pose, input square
// with the input held and each direction's meaning, and the red dot when that input came from
// automatic control.
import { CameraRig, stageCamera, type Camera } from '../core/camera';
import { characterExtent, type CharacterDrawing, type Extent } from '../core/character';
import type { Square } from '../core/input';
import { stageLayout, type StageLayout } from '../core/stage-layout';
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

  /** The next frame starts a new shot: the camera snaps to the character instead of panning. */
  cut(): void {
    this.key++;
  }

  /** `stage`: where things stand (absent: the layout of a `width` × `height` stage with a one-row bar) */
  draw(ctx: CanvasRenderingContext2D, width: number, height: number, sim: SimFrameSource, o: SimFrameOptions, realSeconds: number, stage: StageLayout = stageLayout(width, height)): { camera: Camera; square: Square } {
    const poses = sim.linkPoses();
    const i = sim.input();
    const input = { u: i[0], v: i[1] };
    const world = worldShape(sim);
    const body = characterExtent(o.drawing, poses);
    const camera = stageCamera(this.rig.follow(this.key, sim.com()[0]!, body, world, realSeconds), stage, o.extent, width);
    const { square } = stage;
    const axes = o.words?.mappings[sim.mapping()] ?? null;
    drawScene(ctx, { width, height, camera, drawing: o.drawing, poses, target: o.wireframe ? sim.targetPoses() : null, inputSquare: o.inputSquare ? square : null, input, world, axes });
    if (o.inputSquare && axes) drawSquareLabels(ctx, square, axes);
    if (o.auto) {
      const p = { x: square.x + input.u * square.size, y: square.y + (1 - input.v) * square.size };
      drawOverlays(ctx, [autoDotLayer(() => ({ objective: '', u: input.u, v: input.v, saturated: false }))], { camera, square, cursor: p, predictions: null, world });
    }
    return { camera, square };
  }
}
