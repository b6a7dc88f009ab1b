// The rollout workers the pool started, kept in a list so a browser test can kill one on purpose
// (glimpse.debug.killWorker) and watch the pool replace it. Test machinery only: nothing in the app
// kills workers. Main thread side; the pool itself never knows its workers are tracked.
import { createRolloutWorker, type WorkerLike } from '../workers/pool';

/** How a test-killed worker dies. */
export type KillMode =
  /** terminated, and reported to the pool through its onerror, as a worker that threw is */
  | 'crash'
  /** terminated silently: it just never answers, and the pool's deadline has to notice */
  | 'hang';

export class TrackedWorkers {
  private readonly live: WorkerLike[] = [];
  private readonly make: () => WorkerLike;

  constructor(make: () => WorkerLike = createRolloutWorker) {
    this.make = make;
  }

  /** For RolloutPool's createWorker. */
  readonly create = (): WorkerLike => {
    const w = this.make();
    const terminate = w.terminate.bind(w);
    w.terminate = () => {
      const i = this.live.indexOf(w);
      if (i >= 0) this.live.splice(i, 1);
      terminate();
    };
    this.live.push(w);
    return w;
  };

  /** Workers started and not yet terminated. */
  get count(): number {
    return this.live.length;
  }

  /** Kills live worker `index` (start order). False when there is none. */
  kill(index: number, mode: KillMode = 'crash'): boolean {
    const w = this.live[index];
    if (!w) return false;
    const onerror = w.onerror;
    w.terminate();
    if (mode === 'crash') {
      // what the browser dispatches when a worker's script throws: the pool's handler replaces it
      onerror?.(new ErrorEvent('error', { message: 'killed on purpose by glimpse.debug.killWorker' }));
    }
    return true;
  }
}
