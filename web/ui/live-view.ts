// Draws a live frame (core/live.ts FrameData) on the stage: the scene and its camera, the
// mode-change previews, the miniatures, and the overlay layers over them; and keeps what was drawn
// (each miniature where it stood, the last frames' sets), because state() reports what is on
// screen, not the scheduler's newest set, which may have arrived since.
import { calloutOffset } from '../core/callout';
import { CameraRig, stageCamera, worldToScreen, type Camera } from '../core/camera';
import { characterExtent, type Extent } from '../core/character';
import type { FrameData } from '../core/live';
import type { StageLayout } from '../core/stage-layout';
import { inputToPoint } from '../core/input';
import { bodyBox, layoutMiniatures, type CulledMark, type MiniatureItem } from '../core/predictions/miniature-layout';
import { fingerSwitch, type ModeSwitch } from '../core/predictions/mode-previews';
import type { DisplayedSet } from '../core/predictions/prediction-driver';
import type { Prediction } from '../core/predictions/predictions';
import type { Point } from '../core/sampling';
import type { Session } from '../core/session';
import type { DrawnRecord, PredictionState } from './automation';
import type { Surface } from './canvas';
import { AUTO_DOT_RADIUS } from './auto-dot';
import { drawAltLabel, drawAlternates, drawMiniatures, placeAltLabel, type DrawnMiniature } from './miniatures';
import { worldShape } from '../core/world';
import { drawOverlays, drawScene, drawSquareLabels, type OverlayLayer } from './presenter';
import { layoutObstacles, markBoxes, SquareLabels } from '../core/square-labels';

/** Frames of drawn sets kept for glimpse.debug.drawn(): about 10 s at 60 Hz. */
const DRAWN_LOG = 600;

/** A set as it was drawn: the set, and each miniature the painter drew of it. */
export interface OnScreen {
  shown: DisplayedSet | null;
  drawn: Map<Prediction, DrawnMiniature>;
  /** the culled samples' marks as drawn */
  culled: readonly CulledMark[];
}

const NOTHING: OnScreen = { shown: null, drawn: new Map(), culled: [] };

/** A drawn set's entries as state() reports them. */
export function stateEntries(on: OnScreen): PredictionState[] {
  return (on.shown?.predictions ?? [])
    .filter((q) => q.verdict !== 'missing')
    .map((q) => {
      const d = on.drawn.get(q);
      const mark = on.culled.find((c) => c.u === q.u && c.v === q.v);
      return {
        u: q.u, v: q.v, generation: q.generation, failed: q.failed, falling: q.falling, fallsAt: q.result?.fallsAt ?? null, highlighted: q.highlighted,
        drawn: d !== undefined, at: d ? { x: d.x, y: d.y } : null, box: d ? { ...d.box } : null,
        motion: d?.motion ?? null, culledMark: mark ? { ...mark.at } : null,
      };
    });
}

/** A world box on screen, CSS px (y down). */
export function screenBox(cam: Camera, e: Extent): { x: number; y: number; width: number; height: number } {
  const [x0, y0] = worldToScreen(cam, e.minX, e.maxY);
  const [x1, y1] = worldToScreen(cam, e.maxX, e.minY);
  return { x: x0, y: y0, width: x1 - x0, height: y1 - y0 };
}

export class LiveView {
  /** the ordinary set and the previews as last drawn */
  onScreen: OnScreen = NOTHING;
  altOnScreen: OnScreen = NOTHING;
  /** the switch the previews' marker named in the last frame (a finger's control, or the key), null when none */
  altMarker: ModeSwitch | null = null;
  /** the camera of the last frame drawn, null before one */
  camera: Camera | null = null;
  /** the character's box on screen in the last frame, CSS px */
  characterBox: { x: number; y: number; width: number; height: number } | null = null;
  /** the ghost was drawn in the last frame */
  ghostDrawn = false;
  readonly drawnLog: DrawnRecord[] = [];
  private readonly rig = new CameraRig();
  private readonly labels = new SquareLabels();

  constructor(
    readonly surface: Surface,
    private readonly session: Session,
    /** layers drawn over the scene and the miniatures, in order */
    private readonly overlays: readonly OverlayLayer[],
    /** layers drawn over the scene, under the miniatures (the key poses on the square) */
    private readonly underlays: readonly OverlayLayer[] = [],
  ) {}

  draw(f: FrameData, stage: StageLayout, pointer: { type: string; held: Point | null; touch: boolean }, at: number): void {
    const pointerType = pointer.type;
    const { square } = stage;
    const { session } = this;
    const surf = this.surface;
    const display = session.settings.display;
    const p = session.settings.predictions;
    const world = worldShape(session.liveSim);
    const body = characterExtent(session.drawing, f.poses);
    const camera = stageCamera(this.rig.follow(session.generation, f.com[0]!, body, world, f.tick.realSeconds), stage, session.standingExtent, surf.width);
    this.camera = camera;
    this.characterBox = screenBox(camera, body);
    this.ghostDrawn = f.ghost !== null;
    const axes = session.catalog.get(session.character).perform?.mappings[session.sim.mapping()] ?? null;
    drawScene(surf.ctx, {
      width: surf.width,
      height: surf.height,
      camera,
      drawing: session.drawing,
      poses: f.poses,
      target: display.wireframe ? f.target : null,
      inputSquare: display.inputSquare ? square : null,
      input: session.input(),
      ghost: f.ghost,
      world,
      held: pointer.held,
      axes,
    });
    drawOverlays(surf.ctx, this.underlays, { camera, square, cursor: f.question.cursor, predictions: f.shown, world });
    const e = session.standingExtent;
    const alt = f.alternates;
    const ordinary = f.shown && p.on ? f.shown : null;
    const previews = alt?.shown ?? null;
    this.onScreen = { shown: f.shown, drawn: new Map(), culled: [] };
    this.altOnScreen = { shown: previews, drawn: new Map(), culled: [] };
    const spacing = (ordinary ?? previews)?.source.spacing;
    // both sets in one layout: each preview in the cell of its input, beside its ordinary miniature
    const l = spacing === undefined ? null : layoutMiniatures(ordinary?.predictions ?? [], {
      square,
      spacing,
      standingHeight: e.maxY - Math.min(0, e.minY),
      standingWidth: e.maxX - e.minX,
      drawing: session.drawing,
      mainRootX: f.poses[0]!,
      originY: camera.y,
      offset: calloutOffset(pointerType),
      showFailed: p.showFailed,
      paired: alt !== null,
      alternates: previews?.predictions ?? [],
      keepOut: bodyBox(stage, e),
    });
    // the previews' one marker: which key (a finger: which control) makes the switch they show, clear of automatic control's dot
    this.altMarker = l && alt && previews ? (pointer.touch ? fingerSwitch(alt.modeSwitch) : alt.modeSwitch) : null;
    const dot = f.auto ? [{ ...inputToPoint(f.auto, square), r: AUTO_DOT_RADIUS + 3 }] : [];
    const marker = l && this.altMarker ? placeAltLabel(surf.ctx, this.altMarker, l, { x: 0, y: 0, w: surf.width, h: surf.height }, dot) : null;
    if (display.inputSquare && axes) {
      // the input's crosshair, the held ring and automatic control's dot
      const marks = markBoxes([session.input(), ...(f.auto ? [f.auto] : [])].map((i) => inputToPoint(i, square)).concat(pointer.held ?? []));
      drawSquareLabels(surf.ctx, square, axes, this.labels, [...(l ? layoutObstacles(l) : []), ...marks, ...(marker ? [marker.box] : [])]);
    }
    if (l) {
      const drawnOf = (items: MiniatureItem[], drawn: DrawnMiniature[]) => new Map(items.map((item, k) => [item.prediction, drawn[k]!]));
      // the previews first, so the set the pointer drives now is drawn over them
      this.altOnScreen.drawn = drawnOf(l.alternates, drawAlternates(surf.ctx, session.drawing, l, { motion: p.motionCue }));
      this.onScreen.drawn = drawnOf(l.items, drawMiniatures(surf.ctx, session.drawing, l, { trails: p.trails, motion: p.motionCue }));
      this.onScreen.culled = l.culled;
    }
    if (marker) drawAltLabel(surf.ctx, marker);
    const drawn = this.onScreen.drawn;
    this.drawnLog.push({ at, generation: f.shown?.generation ?? null, generations: [...drawn.values()].map((d) => d.generation), lag: drawn.size > 0 ? (f.lag?.frames ?? null) : null, tempo: session.runningTempo });
    if (this.drawnLog.length > DRAWN_LOG) this.drawnLog.shift();
    drawOverlays(surf.ctx, this.overlays, { camera, square, cursor: f.question.cursor, predictions: f.shown, world });
  }

  /** Nothing computed for the live state stays on screen (the player took it). */
  clear(): void {
    this.onScreen = NOTHING;
    this.altOnScreen = NOTHING;
    this.altMarker = null;
    this.ghostDrawn = false;
  }
}
