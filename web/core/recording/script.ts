// A recording as a plain JSON replay script: what a native (Rust) test needs to replay it
// without this codec. Inputs carry their integer k too, since k / 65535.0 is the exact value
// and a JSON float parser need not round-trip.
import { inputIndex, type Recording } from './model';

export const SCRIPT_SEMANTICS =
  'new Sim(character); setGainScale(gainScale); setMapping(start.mapping); setMirror(start.mirror); setInput(ku/65535, kv/65535); ' +
  'then for s = 0..=endStep: apply every event with step == s in order (input: setInput(ku/65535, kv/65535); mapping: setMapping; ' +
  'mirror: setMirror; gain: setGainScale), then step(1) if s < endStep; finally stateHash() == expectedHash';

function bits(x: number): string {
  const v = new DataView(new ArrayBuffer(8));
  v.setFloat64(0, x);
  return v.getBigUint64(0).toString(16).padStart(16, '0');
}

export type ScriptEvent =
  | { step: number; kind: 'input'; ku: number; kv: number; u: number; v: number; auto: boolean }
  | { step: number; kind: 'mapping'; mapping: string }
  | { step: number; kind: 'mirror'; mirror: boolean }
  | { step: number; kind: 'gain'; gainScale: number; gainScaleBits: string };

export interface ReplayScript {
  semantics: string;
  format: number;
  name: string;
  character: string;
  /** the world, when not the flat ground */
  world?: string;
  gainScale: number;
  /** IEEE-754 bits, big-endian hex, for an exact value whatever the JSON parser does */
  gainScaleBits: string;
  mappings: string[];
  start: { mapping: string; mirror: boolean; ku: number; kv: number; u: number; v: number };
  events: ScriptEvent[];
  endStep: number;
  expectedHash: string;
}

export function toReplayScript(rec: Recording): ReplayScript {
  const names = rec.mappings.map((m) => m.name);
  return {
    semantics: SCRIPT_SEMANTICS,
    format: rec.version,
    name: rec.name,
    character: rec.character,
    // in a world, the Sim is Sim::with_world(character, world) instead of new Sim(character)
    ...(rec.world !== undefined && { world: rec.world }),
    gainScale: rec.gainScale,
    gainScaleBits: bits(rec.gainScale),
    mappings: names,
    start: {
      mapping: names[rec.startMapping],
      mirror: rec.startMirror,
      ku: inputIndex(rec.startInput.u),
      kv: inputIndex(rec.startInput.v),
      u: rec.startInput.u,
      v: rec.startInput.v,
    },
    events: rec.events.map((e): ScriptEvent => {
      switch (e.kind) {
        case 'input':
          return { step: e.step, kind: 'input', ku: inputIndex(e.u), kv: inputIndex(e.v), u: e.u, v: e.v, auto: e.auto };
        case 'mapping':
          return { step: e.step, kind: 'mapping', mapping: names[e.index] };
        case 'mirror':
          return { step: e.step, kind: 'mirror', mirror: e.on };
        case 'gain':
          return { step: e.step, kind: 'gain', gainScale: e.scale, gainScaleBits: bits(e.scale) };
      }
    }),
    endStep: rec.endStep,
    expectedHash: rec.finalHash,
  };
}

/** Pretty JSON with one event a line, so a diff of two scripts reads event by event. */
export function formatReplayScript(s: ReplayScript): string {
  const { events, ...head } = s;
  const top = JSON.stringify(head, null, 2).slice(0, -2);
  const lines = events.map((e) => `    ${JSON.stringify(e)}`).join(',\n');
  return `${top},\n  "events": [\n${lines}${events.length ? '\n' : ''}  ]\n}\n`;
}
