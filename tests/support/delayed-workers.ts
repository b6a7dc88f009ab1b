// Rollout workers for Node tests that run the worker's own code (handleRequest, the real wasm)
// behind the real RolloutPool, and answer when the test says: each reply waits a number of ticks
// chosen by `delay`, so a test can play a fast machine (0) and a slow, uneven one (0…k at random)
// and check that what the simulation does is the same.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { createContext, handleRequest } from '../../web/workers/rollout';
import type { WorkerLike } from '../../web/workers/pool';

/** The wasm module as the page compiles it once and posts to every worker. */
export async function compiledPhysics(): Promise<WebAssembly.Module> {
  const bytes = readFileSync(fileURLToPath(new URL('../../physics-wasm/pkg/physics_wasm_bg.wasm', import.meta.url)));
  return WebAssembly.compile(bytes);
}

interface Due {
  at: number;
  deliver: () => void;
}

export class DelayedWorkers {
  /** ticks a reply waits before it is delivered (called once per reply) */
  delay: () => number;
  private ticks = 0;
  private due: Due[] = [];
  private inFlight = 0;

  constructor(delay: () => number = () => 0) {
    this.delay = delay;
  }

  /** For RolloutPool's createWorker. */
  readonly create = (): WorkerLike => {
    const ctx = createContext();
    const worker: WorkerLike = {
      onmessage: null,
      onerror: null,
      onmessageerror: null,
      postMessage: (msg) => {
        this.inFlight++;
        void handleRequest(msg, ctx).then((out) => {
          this.inFlight--;
          // the init reply comes at once: delays are about rollouts
          const wait = (out.reply as { type?: string }).type === 'ready' ? 0 : this.delay();
          this.due.push({ at: this.ticks + wait, deliver: () => worker.onmessage?.({ data: out.reply } as MessageEvent) });
        });
      },
      terminate: () => {},
    };
    return worker;
  };

  /**
   * One tick: the handlers finish, then every reply that is due is delivered. Resolves once the
   * pool has heard them.
   */
  async tick(): Promise<void> {
    await settle(() => this.inFlight === 0);
    this.ticks++;
    const now = this.due.filter((d) => d.at <= this.ticks);
    this.due = this.due.filter((d) => d.at > this.ticks);
    for (const d of now) d.deliver();
    await settle(() => true);
  }
}

// lets promise chains run until `done` (the wasm calls are synchronous inside them)
async function settle(done: () => boolean): Promise<void> {
  for (let i = 0; i < 1000; i++) {
    await new Promise<void>((r) => setImmediate(r));
    if (done()) return;
  }
  throw new Error('DelayedWorkers: the rollout handlers never finished');
}
