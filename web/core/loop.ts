// The fixed-step loop, without the browser: the caller feeds frame timestamps (requestAnimationFrame's
// in the app, a fake clock in tests) and gets back how many fixed steps the simulation may take.
// The simulation only ever sees its own dt; tempo and frame rate only change how many steps run.

export interface LoopOptions {
  /** the simulation's fixed step, simulated seconds */
  dt: number;
  /**
   * Longest real interval one frame may account for, seconds. A frame that took longer (a GC pause,
   * a hidden tab, a debugger stop) counts as this long, so the simulation slows down for that frame
   * instead of catching up in a burst of steps the performer never saw.
   */
  maxFrameSeconds?: number;
}

export interface LoopTick {
  /** fixed steps to take now */
  steps: number;
  /** real seconds since the previous frame, before clamping (for the fps display) */
  realSeconds: number;
}

export class FixedStepLoop {
  readonly dt: number;
  readonly maxFrameSeconds: number;
  // simulated seconds owed to the simulation; always in [0, dt) between frames
  private owed = 0;
  private lastMs: number | null = null;

  constructor({ dt, maxFrameSeconds = 0.1 }: LoopOptions) {
    if (!(dt > 0)) throw new Error(`FixedStepLoop: dt must be > 0, got ${dt}`);
    this.dt = dt;
    this.maxFrameSeconds = maxFrameSeconds;
  }

  /** One frame at timestamp `nowMs` (milliseconds, any origin). Paused frames owe nothing. */
  frame(nowMs: number, tempo: number, paused: boolean): LoopTick {
    const realSeconds = this.lastMs === null ? 0 : Math.max(0, (nowMs - this.lastMs) / 1000);
    this.lastMs = nowMs;
    if (paused) {
      this.owed = 0;
      return { steps: 0, realSeconds };
    }
    this.owed += Math.min(realSeconds, this.maxFrameSeconds) * tempo;
    // the small slack keeps 1/60 s at tempo 1 from coming out as 3.9999… steps
    const steps = Math.floor(this.owed / this.dt + 1e-9);
    this.owed = Math.max(0, this.owed - steps * this.dt);
    return { steps, realSeconds };
  }

  /** Forget the last timestamp and any owed time (after a reset or a character switch). */
  reset(): void {
    this.owed = 0;
    this.lastMs = null;
  }
}

/** Frames per second and work time per frame, smoothed so the HUD is readable. */
export class FrameMeter {
  fps = 0;
  workMs = 0;
  private readonly smoothing: number;

  constructor(smoothing = 0.1) {
    this.smoothing = smoothing;
  }

  add(realSeconds: number, workMs: number): void {
    if (realSeconds > 0) {
      const fps = 1 / realSeconds;
      this.fps = this.fps === 0 ? fps : this.fps + (fps - this.fps) * this.smoothing;
    }
    this.workMs = this.workMs === 0 ? workMs : this.workMs + (workMs - this.workMs) * this.smoothing;
  }
}
