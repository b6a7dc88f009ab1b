// A clock for the browser tests: while it is on, simulated time moves only when a test asks
// (glimpse.debug.advance), in frames of 1/60 s at the tempo chosen, and a frame whose steps the
// gate held waits for the predictions instead of dropping them. So a test that performs N seconds
// reaches the same state on a quiet machine and on a loaded one; only the wall time differs.
// No DOM: the host steps, presents and yields.
import type { Hold } from './step-gate';

export interface ManualHost {
  /** takes up to n steps through the gate */
  stepBy(n: number): { taken: number; held: Hold | null };
  /** the tempo chosen (simulated s per 60 Hz frame × 60) */
  tempo(): number;
  dt(): number;
  /** a step that is not for stepping (paused, an error, the editor): why */
  blocked(): string | null;
  /** the frame's drawing and predictions, after its steps */
  present(held: Hold | null): void;
  /** lets the workers' answers in */
  yield(): Promise<void>;
}

export interface AdvanceRequest {
  /** fixed steps to take (exactly) */
  steps?: number;
  /** simulated seconds to take, rounded to steps */
  seconds?: number;
  /** 60 Hz frames to present, at the tempo chosen (the steps they owe) */
  frames?: number;
}

export interface Advanced {
  frames: number;
  steps: number;
  /** frames that waited for predictions (automatic control's) */
  waits: number;
}

/**
 * Waits at most this long (wall ms) for one frame's predictions before giving up. Not a speed
 * requirement: a worker that fails is timed out, replaced and asked again by the pool, and
 * automatic control stops with its own message after a few failures, so this only catches a
 * page that has stopped answering at all. A yield is a fraction of a millisecond, so a count of
 * them would be a wall-clock bound a loaded machine can miss.
 */
const MAX_WAIT_MS = 120_000;

export class ManualClock {
  on = false;
  /** simulated seconds owed to the simulation, below one step between frames */
  private owed = 0;
  private busy = false;

  async advance(host: ManualHost, req: AdvanceRequest): Promise<Advanced> {
    if (!this.on) throw new Error('advance: the manual clock is off (glimpse.debug.clock("manual") first)');
    if (this.busy) throw new Error('advance: already advancing');
    const dt = host.dt();
    const target = req.steps ?? (req.seconds !== undefined ? Math.round(req.seconds / dt) : null);
    const frames = req.frames ?? null;
    if ((target === null) === (frames === null)) throw new Error('advance: give exactly one of steps, seconds or frames');
    const limit = target ?? Infinity;
    if (!(Number.isInteger(limit) || limit === Infinity) || limit < 0 || (frames !== null && !(Number.isInteger(frames) && frames >= 0))) {
      throw new Error(`advance: ${JSON.stringify(req)} is not a whole, non-negative amount`);
    }
    this.busy = true;
    const done: Advanced = { frames: 0, steps: 0, waits: 0 };
    try {
      while (frames === null ? done.steps < limit : done.frames < frames) {
        const why = host.blocked();
        if (why) throw new Error(`advance: stopped after ${done.steps} steps: ${why}`);
        this.owed += host.tempo() / 60;
        let k = Math.min(Math.floor(this.owed / dt + 1e-9), limit - done.steps);
        this.owed -= k * dt;
        let held: Hold | null = null;
        const since = performance.now();
        for (let tries = 0; k > 0; tries++) {
          const r = host.stepBy(k);
          k -= r.taken;
          done.steps += r.taken;
          held = r.held;
          if (k === 0 || held === null) break;
          if (tries === 0) done.waits++;
          if (performance.now() - since > MAX_WAIT_MS) throw new Error(`advance: the predictions for step ${done.steps} never came back (${MAX_WAIT_MS / 1000} s)`);
          await host.yield();
        }
        if (k > 0 && held === null && host.blocked()) throw new Error(`advance: stopped after ${done.steps} steps: ${host.blocked()}`);
        done.frames++;
        host.present(held);
        await host.yield();
      }
    } finally {
      this.busy = false;
    }
    return done;
  }

  /** Forget owed time (the clock was switched, or the simulation jumped). */
  reset(): void {
    this.owed = 0;
  }
}
