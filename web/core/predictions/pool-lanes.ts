// One worker pool for two drivers that never need it at once: the live screen's predictions and
// the player's. Each driver numbers its generations itself, while the pool insists that every
// job is newer than the last one it ran; a lane gives each job the pool's next number and hands
// the answer back under the driver's own. A lane cancels only its own job, so the player letting
// go of the pool never cancels what the live screen has just asked, nor the other way round.
import type { PoolLike } from './prediction-driver';

export class PoolLanes {
  private next = 1;
  /** the lane whose job the pool ran last */
  private owner = 0;
  private lanes = 0;

  constructor(private readonly pool: PoolLike) {}

  /** A PoolLike over the shared pool, for one driver. */
  lane(): PoolLike {
    const id = ++this.lanes;
    const { pool } = this;
    return {
      get size() {
        return pool.size;
      },
      run: (job) => {
        this.owner = id;
        const own = job.generation;
        return pool.run({ ...job, generation: this.next++ }).then((answer) => ({ ...answer, generation: own }));
      },
      cancel: () => {
        if (this.owner === id) pool.cancel();
      },
    };
  }
}
