// The performance as a WebM video: the recording replayed into a fresh Sim in real time, each frame
// drawn onto a canvas of its own, captured with canvas.captureStream + MediaRecorder. Real time
// because MediaRecorder stamps frames with the wall clock: the video then runs at the speed of
// the physics. From the in mark to the end of the (shared, cut) recording.
import type { PerformWords } from '../core/coach';
import type { CharacterDrawing, Extent } from '../core/character';
import { Replayer, type Recording, type SimLike } from '../core/recording';
import { SimFramePainter, type SimFrameSource } from './sim-frame';
import type { PhysicsSim } from '../core/physics-port';
import { stageLayout } from '../core/stage-layout';

export type VideoSim = SimLike & SimFrameSource & Pick<PhysicsSim, 'dt' | 'free'>;

export interface VideoOptions {
  drawing: CharacterDrawing;
  extent: Extent;
  wireframe: boolean;
  /** the character's words for the square's directions */
  words?: PerformWords | null;
  width?: number;
  height?: number;
  fps?: number;
  /** 0 … 1 as the export goes */
  onProgress?(fraction: number): void;
}

/** The first container type this browser's MediaRecorder takes, VP9 preferred. */
export function webmType(): string | null {
  if (typeof MediaRecorder === 'undefined') return null;
  for (const t of ['video/webm;codecs=vp9', 'video/webm;codecs=vp8', 'video/webm']) if (MediaRecorder.isTypeSupported(t)) return t;
  return null;
}

const nextFrame = () => new Promise<number>((resolve) => requestAnimationFrame(resolve));

/** Replays `rec` into `sim` (the export frees it) and resolves with the video. */
export async function exportWebm(rec: Recording, sim: VideoSim, o: VideoOptions): Promise<Blob> {
  const type = webmType();
  if (!type) {
    sim.free();
    throw new Error('this browser cannot record video (no MediaRecorder for WebM)');
  }
  const width = o.width ?? 1280;
  const height = o.height ?? 720;
  // captured from a canvas in the page (kept out of sight): a detached canvas is not painted
  const canvas = document.createElement('canvas');
  canvas.width = width;
  canvas.height = height;
  canvas.className = 'export-canvas';
  document.body.append(canvas);
  const ctx = canvas.getContext('2d', { alpha: false })!;
  const painter = new SimFramePainter();
  try {
    const replayer = new Replayer(rec, sim, { keyframeEvery: 0 });
    replayer.advance(rec.marks.in);
    const stage = stageLayout(width, height);
    const draw = (realSeconds: number) => {
      const look = { drawing: o.drawing, extent: o.extent, wireframe: o.wireframe, inputSquare: true, auto: replayer.auto, words: o.words ?? null };
      painter.draw(ctx, width, height, sim, look, painter.camera(width, sim, look, realSeconds, stage), stage);
    };
    draw(0);
    const stream = canvas.captureStream(o.fps ?? 30);
    const recorder = new MediaRecorder(stream, { mimeType: type, videoBitsPerSecond: 4_000_000 });
    const chunks: Blob[] = [];
    recorder.ondataavailable = (e) => {
      if (e.data.size > 0) chunks.push(e.data);
    };
    const stopped = new Promise<void>((resolve, reject) => {
      recorder.onstop = () => resolve();
      recorder.onerror = () => reject(new Error('the video recorder failed'));
    });
    recorder.start(250);
    const from = rec.marks.in;
    const steps = Math.max(1, rec.endStep - from);
    let t0 = await nextFrame();
    let last = t0;
    while (!replayer.done) {
      const now = await nextFrame();
      // a frame that came late (a busy machine) is not caught up in a burst
      if (now - last > 100) t0 += now - last - 100;
      replayer.advance(from + Math.floor((now - t0) / 1000 / sim.dt));
      draw((now - last) / 1000);
      last = now;
      o.onProgress?.((replayer.step - from) / steps);
    }
    // hold the last frame a moment, so the end is in the video
    for (let k = 0; k < 6; k++) await nextFrame();
    recorder.stop();
    await stopped;
    stream.getTracks().forEach((t) => t.stop());
    return new Blob(chunks, { type: 'video/webm' });
  } finally {
    canvas.remove();
    sim.free();
  }
}
