// How much recording costs a frame, measured where it runs (glimpse.debug.recordingBench in the
// page): the same frames — a new input every frame, then the frame's steps — once straight into a
// Sim and once through a Recorder, each timed as a whole so a coarse clock (the page's
// performance.now() is 0.1 ms without cross-origin isolation) still gives a fine per-frame figure.
import { Recorder } from '../core/recording';
import type { Physics } from '../core/physics-port';

export interface RecordingBench {
  frames: number;
  stepsPerFrame: number;
  /** µs per frame without recording (setInput + steps) */
  directUs: number;
  /** µs per frame through the Recorder (Recorder.input + steps) */
  recordedUs: number;
  /** the difference: what recording adds to a frame */
  overheadUs: number;
}

export function benchRecording(physics: Physics, character: string, frames = 20000, stepsPerFrame = 3): RecordingBench {
  // a pointer's path: a new quantised input on every frame, the worst case for the Recorder
  const u = (f: number) => 0.5 + 0.3 * Math.sin(f / 17);
  const v = (f: number) => 0.5 + 0.3 * Math.cos(f / 23);
  const direct = () => {
    const sim = physics.create(character);
    try {
      const t0 = performance.now();
      for (let f = 0; f < frames; f++) {
        sim.setInput(u(f), v(f));
        sim.step(stepsPerFrame);
      }
      return ((performance.now() - t0) * 1000) / frames;
    } finally {
      sim.free();
    }
  };
  const recorded = () => {
    const sim = physics.create(character);
    try {
      const rec = new Recorder(sim);
      const t0 = performance.now();
      for (let f = 0; f < frames; f++) {
        rec.input(u(f), v(f));
        sim.step(stepsPerFrame);
      }
      return ((performance.now() - t0) * 1000) / frames;
    } finally {
      sim.free();
    }
  };
  // once each to warm the JIT, then the measured pair
  direct();
  recorded();
  const directUs = direct();
  const recordedUs = recorded();
  return { frames, stepsPerFrame, directUs, recordedUs, overheadUs: recordedUs - directUs };
}
