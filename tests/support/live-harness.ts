// The live screen's simulation side as the page builds it (LiveLoop: Session, PredictionDriver,
// AutoPilot, the step gate, adaptive tempo, the manual clock) on the real RolloutPool, whose
// workers run the worker's own code and answer when DelayedWorkers says. No DOM: what the page
// would draw is left out; everything that decides what the simulation does is in.
import { AutoPilot } from '../../web/core/control/auto-pilot';
import type { Square } from '../../web/core/input';
import { stageLayout } from '../../web/core/stage-layout';
import { LiveLoop } from '../../web/core/live';
import type { Advanced, AdvanceRequest } from '../../web/core/manual-clock';
import { PredictionDriver } from '../../web/core/predictions/prediction-driver';
import { Session, type ScriptedPerformer } from '../../web/core/session';
import { defaultSettings, type Settings, Preferences } from '../../web/core/preferences';
import { simPhysics } from '../../web/core/sim-physics';
import { RolloutPool } from '../../web/workers/pool';
import { DelayedWorkers } from './delayed-workers';

export const FRAME_MS = 1000 / 60;

/** The page's input square at 1280 × 720 (what the browser tests open). */
export const DESKTOP_SQUARE: Square = stageLayout(1280, 720).square;

export interface LiveRig {
  session: Session;
  live: LiveLoop;
  driver: PredictionDriver;
  autopilot: AutoPilot;
  workers: DelayedWorkers;
  pool: RolloutPool;
  /** ms of the fake 60 Hz clock */
  clock: { ms: number };
  /** messages automatic control gave up with */
  stopped: string[];
  /** One live frame at the fake clock (steps, then the frame's question), then the workers' tick. */
  frame(): Promise<void>;
  /** Under the manual clock, as glimpse.debug.advance does it. */
  advance(req: AdvanceRequest): Promise<Advanced>;
  dispose(): void;
}

export interface RigOptions {
  character: string;
  /** the objective on (null: automatic control off) */
  objective?: string | null;
  tempo?: number;
  adaptiveTempo?: boolean;
  script?: ScriptedPerformer;
  square?: Square;
  settings?: Partial<Settings>;
  /** ticks each rollout reply waits */
  delay?: () => number;
}

export async function liveRig(module: WebAssembly.Module, o: RigOptions): Promise<LiveRig> {
  const settings: Settings = { ...defaultSettings(), character: o.character, tempo: o.tempo ?? 1, adaptiveTempo: o.adaptiveTempo ?? true, ...o.settings };
  const workers = new DelayedWorkers(o.delay);
  const pool = new RolloutPool({ size: 1, module, createWorker: workers.create, minTimeoutMs: 1e9, initTimeoutMs: 1e9 });
  await workers.tick();
  await pool.ready();
  const driver = new PredictionDriver(pool, { now: () => clock.ms });
  const session = new Session(simPhysics, new Preferences(settings));
  const autopilot = new AutoPilot((name) => simPhysics.characterSpec(name));
  const clock = { ms: 0 };
  const stopped: string[] = [];
  const live = new LiveLoop({
    session,
    predictions: driver,
    autopilot,
    onProblem: (m) => stopped.push(m),
    now: () => clock.ms,
    yieldToEvents: () => workers.tick(),
  });
  live.square = o.square ?? DESKTOP_SQUARE;
  if (o.objective) autopilot.choose(o.objective);
  if (o.script) session.stepper.perform(o.script);
  const present = () => void live.ask(live.cursor(null), clock.ms);
  return {
    session,
    live,
    driver,
    autopilot,
    workers,
    pool,
    clock,
    stopped,
    frame: async () => {
      if (live.manual.on) live.setClock('real');
      live.step(clock.ms);
      present();
      clock.ms += FRAME_MS;
      await workers.tick();
    },
    advance: (req) => {
      if (!live.manual.on) live.setClock('manual');
      return live.advance(req, present, () => null);
    },
    dispose: () => {
      pool.dispose();
      session.dispose();
    },
  };
}
