// The rollout worker's whole behaviour, as a plain function of (message, context), so Node tests
// run exactly what the worker runs. rollout.worker.ts only adapts it to self.onmessage.
import { Sim, initPhysics } from '../physics';
import type { PhysicsSim } from '../core/physics-port';
import { MessageType, idOf, parseRequest, transfersOf, type Beyond, type Reply, type RolloutRequest, type WireResult } from './protocol';
import { messageOf } from '../core/text';

/** The part of `Sim` a rollout needs. */
export type RolloutSim = Pick<PhysicsSim, 'restore' | 'rollout' | 'stateHash' | 'com' | 'setMapping' | 'setMirror' | 'addMapping' | 'dt' | 'free'>;

/** Steps after the look-ahead over which the motion cue's velocity is measured: 1/20 s at 180 Hz. */
export const MOTION_STEPS = 9;

/** The physics as a worker starts it: instantiated once from the posted module, then Sims. */
export interface RolloutPhysics {
  init(source: WebAssembly.Module | BufferSource): Promise<void>;
  /** a character by name (a built-in one, or one given as JSON: opened from a file) in a world (absent: flat) */
  createSim(character: string, world?: string, json?: string): RolloutSim;
}

export const wasmPhysics: RolloutPhysics = {
  init: initPhysics,
  createSim: (character, world, json) => {
    const flat = world === undefined || world === 'flat';
    if (json !== undefined) return flat ? Sim.fromJson(json) : Sim.fromJsonWithWorld(json, Sim.worldSpec(world));
    return flat ? new Sim(character) : Sim.withWorld(character, world);
  },
};

export interface RolloutContext {
  readonly physics: RolloutPhysics;
  /** memoised: the first init instantiates, later ones wait for it */
  ready: Promise<void> | null;
  /** one Sim per character, reused: restore costs about a microsecond, construction much more */
  readonly sims: Map<string, RolloutSim>;
  /** set after a wasm trap; the instance may be corrupt, so every later request fails fatally */
  broken: string | null;
}

export function createContext(physics: RolloutPhysics = wasmPhysics): RolloutContext {
  return { physics, ready: null, sims: new Map(), broken: null };
}

export interface Outgoing {
  reply: Reply;
  transfer: Transferable[];
}

/** Answers one message. Never throws: every failure becomes an error reply. */
export async function handleRequest(msg: unknown, ctx: RolloutContext): Promise<Outgoing> {
  const id = idOf(msg);
  try {
    if (ctx.broken) return error(id, `worker unusable after an earlier wasm trap: ${ctx.broken}`, true);
    const req = parseRequest(msg);
    if (typeof req === 'string') return error(id, req, false);
    if (req.type === MessageType.Init) {
      ctx.ready ??= ctx.physics.init(req.module);
      try {
        await ctx.ready;
      } catch (e) {
        return error(id, `init: ${messageOf(e)}`, true);
      }
      return out({ id, type: MessageType.Ready });
    }
    if (!ctx.ready) return error(id, 'rollout before init', true);
    try {
      await ctx.ready;
    } catch (e) {
      return error(id, `init had failed: ${messageOf(e)}`, true);
    }
    return out(rollouts(req, ctx));
  } catch (e) {
    if (e instanceof WebAssembly.RuntimeError) {
      ctx.broken = messageOf(e);
      return error(id, `wasm trap: ${ctx.broken}`, true);
    }
    return error(id, messageOf(e), false);
  }
}

function rollouts(req: RolloutRequest, ctx: RolloutContext): Reply {
  // a Sim per character (and its data, for one from a file), world and set of custom mappings:
  // the snapshot's identity covers them all
  const custom = req.customMappings ?? [];
  const key = [req.character, req.world ?? 'flat', req.characterJson ?? '', ...custom].join('\u0000');
  let sim = ctx.sims.get(key);
  if (!sim) {
    sim = ctx.physics.createSim(req.character, req.world, req.characterJson);
    for (const json of custom) sim.addMapping(json);
    ctx.sims.set(key, sim);
  }
  const results: WireResult[] = [];
  for (const s of req.samples) {
    const t0 = performance.now();
    // a rejected snapshot is the request's fault, not one sample's: it throws out of the batch
    sim.restore(req.snapshot);
    if (req.mode?.mapping !== undefined) sim.setMapping(req.mode.mapping);
    if (req.mode?.mirror !== undefined) sim.setMirror(req.mode.mirror);
    try {
      const raw = sim.rollout(s.u, s.v, req.seconds, req.strobeEvery);
      // the hash is the look-ahead's: what the main simulation reaches holding this input that long
      const hash = sim.stateHash();
      const beyond = raw[1] === 1 ? undefined : goOn(sim, s.u, s.v, Math.round(req.seconds / sim.dt), req.verdictSeconds);
      results.push({ index: s.index, raw, hash, dt: sim.dt, ms: performance.now() - t0, ...(beyond && { beyond }) });
    } catch (e) {
      if (e instanceof WebAssembly.RuntimeError) throw e;
      // a blow-up in one rollout says nothing about the others
      results.push({ index: s.index, error: messageOf(e) });
    }
  }
  return { id: req.id, type: MessageType.Results, generation: req.generation, results };
}

/**
 * From a rollout that stood at its look-ahead (`done` steps), the same input held on: a rollout
 * continues exactly where the last one stopped (each sets the input and re-evaluates the mapping
 * every step), so these are the steps one longer rollout would take, and the look-ahead's result
 * stays what it was.
 */
function goOn(sim: RolloutSim, u: number, v: number, done: number, verdictSeconds: number | undefined): Beyond {
  const dt = sim.dt;
  const at = sim.com();
  const probe = sim.rollout(u, v, MOTION_STEPS * dt, 0);
  const after = sim.com();
  const probed = probe[0]!;
  const span = Math.max(1, probed) * dt;
  const beyond: Beyond = { com: [at[0]!, at[1]!], velocity: [(after[0]! - at[0]!) / span, (after[1]! - at[1]!) / span], steps: probed, failed: probe[1] === 1 };
  const rest = verdictSeconds === undefined ? 0 : Math.round(verdictSeconds / dt) - done - probed;
  if (!beyond.failed && rest > 0) {
    const more = sim.rollout(u, v, rest * dt, 0);
    beyond.steps += more[0]!;
    beyond.failed = more[1] === 1;
  }
  return beyond;
}

function out(reply: Reply): Outgoing {
  return { reply, transfer: transfersOf(reply) };
}

function error(id: number, message: string, fatal: boolean): Outgoing {
  return out({ id, type: MessageType.Error, message, fatal });
}

