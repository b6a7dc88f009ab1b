// Messages between the pool (main thread) and a rollout worker, shared by both sides. Every message
// is {id, type, ...}; a reply carries the id of the request it answers. Bytes travel as transfers.
// Both sides validate what they receive: a worker answers anything it cannot read with an error,
// and the pool treats an unreadable reply as a broken worker.

export const MessageType = {
  Init: 'init',
  Rollout: 'rollout',
  Ready: 'ready',
  Results: 'results',
  Error: 'error',
} as const;

// ---- main → worker ----

/** Instantiate the physics. A compiled WebAssembly.Module is structured-cloneable; tests may send bytes. */
export interface InitRequest {
  id: number;
  type: typeof MessageType.Init;
  module: WebAssembly.Module | ArrayBuffer | Uint8Array;
}

export interface WireSample {
  /** the sample's index in its job */
  index: number;
  u: number;
  v: number;
}

/** Restore `snapshot`, then roll out each sample in turn from it. */
export interface RolloutRequest {
  id: number;
  type: typeof MessageType.Rollout;
  generation: number;
  character: string;
  /** the world the Sims are made in (an id of Sim.worlds()); absent, the flat ground */
  world?: string;
  snapshot: Uint8Array;
  seconds: number;
  /**
   * the verdict horizon, simulated s ≥ seconds: each rollout that stands at the look-ahead goes on
   * (input held) to here, to see whether it falls soon after; absent, only the motion is measured
   */
  verdictSeconds?: number;
  strobeEvery: number;
  samples: WireSample[];
  /** custom mappings the main Sim was given, in order (its snapshots need the same model) */
  customMappings?: string[];
  /** the character's JSON when it was opened from a file (Sim.fromJson), absent for a built-in one */
  characterJson?: string;
  /** a mode switch applied after restoring, before the rollouts: what switching now would give */
  mode?: Mode;
}

/** A mode switch (paper §5.2): the mirror (Tab) and/or another mapping. */
export interface Mode {
  mirror?: boolean;
  mapping?: string;
}

export type Request = InitRequest | RolloutRequest;

// ---- worker → main ----

export interface ReadyReply {
  id: number;
  type: typeof MessageType.Ready;
}

export type WireResult =
  | {
      index: number;
      /** `Sim.rollout` output, as is */
      raw: Float64Array;
      hash: string;
      /** simulated s per step */
      dt: number;
      /** wall ms of restore + rollout */
      ms: number;
      /** past the look-ahead, when it stood there: how it moves on and whether it falls by the verdict horizon */
      beyond?: Beyond;
    }
  | { index: number; error: string };

/**
 * What a rollout did after its look-ahead, input still held: the centre of mass at the look-ahead
 * and its mean velocity over the next MOTION_STEPS steps (the motion cue), and the steps it went
 * on for up to the verdict horizon, stopping where it failed.
 */
export interface Beyond {
  com: [number, number];
  velocity: [number, number];
  steps: number;
  failed: boolean;
}

export interface ResultsReply {
  id: number;
  type: typeof MessageType.Results;
  generation: number;
  results: WireResult[];
}

/** `fatal`: the worker's wasm instance can no longer be trusted (a trap); replace the worker. */
export interface ErrorReply {
  id: number;
  type: typeof MessageType.Error;
  message: string;
  fatal: boolean;
}

export type Reply = ReadyReply | ResultsReply | ErrorReply;

/** The buffers a message can hand over instead of copying. */
export function transfersOf(msg: Request | Reply): Transferable[] {
  switch (msg.type) {
    case MessageType.Rollout:
      return [msg.snapshot.buffer as ArrayBuffer];
    case MessageType.Results:
      return msg.results.flatMap((r) => ('raw' in r ? [r.raw.buffer as ArrayBuffer] : []));
    default:
      return [];
  }
}

// ---- validation: what arrives is unknown until checked ----

type Obj = Record<string, unknown>;
const isObj = (x: unknown): x is Obj => typeof x === 'object' && x !== null;
const isId = (x: unknown): x is number => typeof x === 'number' && Number.isSafeInteger(x);
const isNum = (x: unknown): x is number => typeof x === 'number' && Number.isFinite(x);

/** The request's id if it has a usable one, so even an unreadable request gets an answer. */
export function idOf(msg: unknown): number {
  return isObj(msg) && isId(msg.id) ? msg.id : -1;
}

/** The request, or why it is not one. */
export function parseRequest(msg: unknown): Request | string {
  if (!isObj(msg)) return `a request must be an object, got ${describe(msg)}`;
  if (!isId(msg.id)) return `a request needs an integer id, got ${describe(msg.id)}`;
  switch (msg.type) {
    case MessageType.Init: {
      const m = msg.module;
      if (m instanceof WebAssembly.Module || m instanceof ArrayBuffer || m instanceof Uint8Array) return { id: msg.id, type: MessageType.Init, module: m };
      return `init: module must be a WebAssembly.Module or the .wasm bytes, got ${describe(m)}`;
    }
    case MessageType.Rollout: {
      if (!isId(msg.generation)) return `rollout: generation must be an integer, got ${describe(msg.generation)}`;
      if (typeof msg.character !== 'string') return `rollout: character must be a string, got ${describe(msg.character)}`;
      if (msg.world !== undefined && typeof msg.world !== 'string') return `rollout: world must be a string, got ${describe(msg.world)}`;
      if (!(msg.snapshot instanceof Uint8Array)) return `rollout: snapshot must be a Uint8Array, got ${describe(msg.snapshot)}`;
      if (!isNum(msg.seconds)) return `rollout: seconds must be a finite number, got ${describe(msg.seconds)}`;
      const verdict = msg.verdictSeconds;
      if (verdict !== undefined && !(isNum(verdict) && verdict >= msg.seconds)) return `rollout: verdictSeconds must be a finite number ≥ seconds, got ${describe(verdict)}`;
      if (!isId(msg.strobeEvery) || msg.strobeEvery < 0) return `rollout: strobeEvery must be an integer ≥ 0, got ${describe(msg.strobeEvery)}`;
      const samples = Array.isArray(msg.samples) ? msg.samples.map(wireSample) : [null];
      if (!samples.every((s) => s !== null)) return 'rollout: samples must be an array of {index, u, v} with finite numbers';
      const custom = msg.customMappings;
      if (custom !== undefined && !(Array.isArray(custom) && custom.every((c) => typeof c === 'string'))) {
        return `rollout: customMappings must be an array of JSON strings, got ${describe(custom)}`;
      }
      const characterJson = msg.characterJson;
      if (characterJson !== undefined && typeof characterJson !== 'string') return `rollout: characterJson must be a JSON string, got ${describe(characterJson)}`;
      const mode = msg.mode;
      if (mode !== undefined && !(isObj(mode) && (mode.mirror === undefined || typeof mode.mirror === 'boolean') && (mode.mapping === undefined || typeof mode.mapping === 'string'))) {
        return `rollout: mode must be {mirror?: boolean, mapping?: string}, got ${describe(mode)}`;
      }
      // rebuilt from the checked fields, so nothing unchecked rides along
      const request: RolloutRequest = {
        id: msg.id, type: MessageType.Rollout, generation: msg.generation, character: msg.character, snapshot: msg.snapshot,
        seconds: msg.seconds, strobeEvery: msg.strobeEvery, samples: samples as WireSample[],
      };
      if (typeof msg.world === 'string') request.world = msg.world;
      if (verdict !== undefined) request.verdictSeconds = verdict;
      if (custom !== undefined) request.customMappings = custom as string[];
      if (characterJson !== undefined) request.characterJson = characterJson;
      if (mode !== undefined) request.mode = { ...(mode.mirror !== undefined && { mirror: mode.mirror as boolean }), ...(mode.mapping !== undefined && { mapping: mode.mapping as string }) };
      return request;
    }
    default:
      return `unknown message type ${describe(msg.type)}; expected '${MessageType.Init}' or '${MessageType.Rollout}'`;
  }
}

/** The reply, or null when it is not one (the pool then replaces the worker). */
export function parseReply(msg: unknown): Reply | null {
  if (!isObj(msg) || !isId(msg.id)) return null;
  switch (msg.type) {
    case MessageType.Ready:
      return { id: msg.id, type: MessageType.Ready };
    case MessageType.Error:
      return typeof msg.message === 'string' && typeof msg.fatal === 'boolean' ? { id: msg.id, type: MessageType.Error, message: msg.message, fatal: msg.fatal } : null;
    case MessageType.Results: {
      if (!isId(msg.generation) || !Array.isArray(msg.results)) return null;
      const results = msg.results.map(wireResult);
      return results.every((r) => r !== null) ? { id: msg.id, type: MessageType.Results, generation: msg.generation, results: results as WireResult[] } : null;
    }
    default:
      return null;
  }
}

function wireSample(s: unknown): WireSample | null {
  return isObj(s) && isId(s.index) && isNum(s.u) && isNum(s.v) ? { index: s.index, u: s.u, v: s.v } : null;
}

function wireResult(r: unknown): WireResult | null {
  if (!isObj(r) || !isId(r.index)) return null;
  if (typeof r.error === 'string') return { index: r.index, error: r.error };
  if (!(r.raw instanceof Float64Array && typeof r.hash === 'string' && isNum(r.dt) && isNum(r.ms))) return null;
  const out: WireResult = { index: r.index, raw: r.raw, hash: r.hash, dt: r.dt, ms: r.ms };
  if (r.beyond === undefined) return out;
  const beyond = wireBeyond(r.beyond);
  return beyond ? { ...out, beyond } : null;
}

const isPair = (x: unknown): x is [number, number] => Array.isArray(x) && x.length === 2 && isNum(x[0]) && isNum(x[1]);

function wireBeyond(b: unknown): Beyond | null {
  if (!isObj(b) || !isPair(b.com) || !isPair(b.velocity) || !isId(b.steps) || b.steps < 0 || typeof b.failed !== 'boolean') return null;
  return { com: [b.com[0], b.com[1]], velocity: [b.velocity[0], b.velocity[1]], steps: b.steps, failed: b.failed };
}

function describe(x: unknown): string {
  if (x === null || x === undefined) return String(x);
  if (typeof x === 'string') return `'${x.length > 40 ? `${x.slice(0, 40)}…` : x}'`;
  if (typeof x === 'object') return (x as object).constructor?.name ?? 'object';
  return `${typeof x} ${String(x)}`;
}
