// A recording's body, format version 1 (docs/recording-format.md): the header fields, then the
// events as columns — heads (step delta and code), the inputs' u and v on a lattice with their
// corrections, the mappings, the gains. Written compactly; read with every field range-checked as
// it is read, so a hostile body is refused in words before anything is built from it.
import {
  FORMAT_VERSION,
  INPUT_SCALE,
  LIMITS,
  RecordingError,
  carriedCharacterProblem,
  challengeIdProblem,
  characterProblem,
  checkRecording,
  customMappingProblem,
  inputIndex,
  mappingNameProblem,
  sentence,
  takeNameProblem,
  unknownCharacter,
  worldIdProblem,
  type MappingRef,
  type RecEvent,
  type Recording,
} from './model';
import { Reader, Writer, unzigzag, zigzag } from './varint';

export interface DecodeOptions {
  /** Sim.characters(): when given, a recording of any other character is refused at once */
  readonly characters?: readonly string[];
  /** Sim.worlds(): when given, a recording set in any other world is refused at once */
  readonly worlds?: readonly string[];
}

// event head = step delta · 8 + code
const Code = { Input: 0, InputAuto: 1, Mapping: 2, MirrorOff: 3, MirrorOn: 4, Gain: 5 } as const;
const CODES = 8;
const LAST_CODE = Code.Gain;

// UTF-8 byte caps that follow from the character caps (≤ 4 bytes a code point)
const NAME_BYTES = LIMITS.nameChars * 4;
const CHALLENGE_BYTES = 40;
const MAPPING_NAME_BYTES = LIMITS.mappingNameChars * 4;

/**
 * The input lattice. Pointer positions are whole device pixels, so u = px / width puts every k
 * on round(i · 65535 / n) for n = width in device pixels; coding i instead of k takes ~6 bits
 * off every coordinate. n = 65535 is the identity. Any n is lossless: k = lattice(i, n) + c,
 * and the corrections c are zero wherever the guess was right.
 */
export function lattice(i: number, n: number): number {
  // round-half-up of i·Q/n in exact integer arithmetic (i·Q < 2^32, far from a float tie)
  return Math.floor((2 * i * INPUT_SCALE + n) / (2 * n));
}

function latticeIndex(k: number, n: number): number {
  return Math.round((k * n) / INPUT_SCALE);
}

const GRID_SAMPLE = 64;
const GRID_MAX = 16384;

/** The coarsest lattice n ≤ 16384 that nearly all of ks lie on, else 65535. */
export function inputGrid(ks: ArrayLike<number>): number {
  const sample: number[] = [];
  const seen = new Set<number>();
  // the edges 0 and 65535 lie on every lattice and say nothing
  for (let j = 0; j < ks.length && sample.length < GRID_SAMPLE; j++) {
    const k = ks[j];
    if (k > 0 && k < INPUT_SCALE && !seen.has(k)) {
      seen.add(k);
      sample.push(k);
    }
  }
  if (sample.length < 8) return INPUT_SCALE;
  // float rounding of u = px / width can put an odd k one off its lattice point; allow a few
  const allowed = Math.max(1, sample.length >> 3);
  for (let n = 1; n <= GRID_MAX; n++) {
    let misses = 0;
    for (const k of sample) {
      if (lattice(latticeIndex(k, n), n) !== k && ++misses > allowed) break;
    }
    if (misses <= allowed) return n;
  }
  return INPUT_SCALE;
}

function hashBytes(hex: string): Uint8Array {
  const out = new Uint8Array(8);
  for (let i = 0; i < 8; i++) out[i] = parseInt(hex.slice(2 * i, 2 * i + 2), 16);
  return out;
}

function hashHex(b: Uint8Array): string {
  let s = '';
  for (let i = 0; i < b.length; i++) s += b[i].toString(16).padStart(2, '0');
  return s;
}

/** The uncompressed body of a recording. Throws RecordingError('invalid') if rec breaks a rule. */
export function writeBody(rec: Recording): Uint8Array {
  checkRecording(rec);
  const w = new Writer();
  w.string(rec.character);
  w.string(rec.name);
  w.f64(rec.gainScale);
  // bit 0: the start mirror; bit 1: a challenge id follows; bit 2: a world id follows (absent:
  // flat); bit 3: the character's JSON follows (one opened from a file)
  w.u8((rec.startMirror ? 1 : 0) | (rec.challenge !== undefined ? 2 : 0) | (rec.world !== undefined ? 4 : 0) | (rec.characterJson !== undefined ? 8 : 0));
  if (rec.challenge !== undefined) w.string(rec.challenge);
  if (rec.world !== undefined) w.string(rec.world);
  if (rec.characterJson !== undefined) w.string(rec.characterJson);
  w.varint(rec.mappings.length);
  for (const m of rec.mappings) {
    w.string(m.name);
    if (m.custom === undefined) w.u8(0);
    else {
      w.u8(1);
      w.string(m.custom);
    }
  }
  w.varint(rec.startMapping);
  const su = inputIndex(rec.startInput.u);
  const sv = inputIndex(rec.startInput.v);
  w.u16(su);
  w.u16(sv);
  w.varint(rec.endStep);
  w.varint(rec.marks.in);
  w.varint(rec.marks.out);
  w.bytes(hashBytes(rec.finalHash));

  const inputs = rec.events.filter((e) => e.kind === 'input');
  const ku = Int32Array.from(inputs, (e) => inputIndex(e.u));
  const kv = Int32Array.from(inputs, (e) => inputIndex(e.v));
  const nu = inputGrid(ku);
  const nv = inputGrid(kv);
  w.varint(nu);
  w.varint(nv);
  w.varint(rec.events.length);

  let prev = 0;
  for (const e of rec.events) {
    const code =
      e.kind === 'input' ? (e.auto ? Code.InputAuto : Code.Input)
      : e.kind === 'mapping' ? Code.Mapping
      : e.kind === 'mirror' ? (e.on ? Code.MirrorOn : Code.MirrorOff)
      : Code.Gain;
    w.varint((e.step - prev) * CODES + code);
    prev = e.step;
  }
  // Each axis predicts its lattice index by linear extrapolation from the last two: a moving
  // mouse leaves small residuals. Columns rather than interleaving give deflate runs of alike.
  for (const [ks, n, start] of [[ku, nu, su], [kv, nv, sv]] as const) {
    let p1 = latticeIndex(start, n);
    let p2 = p1;
    for (let j = 0; j < ks.length; j++) {
      const i = latticeIndex(ks[j], n);
      w.varint(zigzag(i - (2 * p1 - p2)));
      p2 = p1;
      p1 = i;
    }
  }
  for (let j = 0; j < ku.length; j++) {
    w.varint(zigzag(ku[j] - lattice(latticeIndex(ku[j], nu), nu)));
    w.varint(zigzag(kv[j] - lattice(latticeIndex(kv[j], nv), nv)));
  }
  for (const e of rec.events) if (e.kind === 'mapping') w.varint(e.index);
  for (const e of rec.events) if (e.kind === 'gain') w.f64(e.scale);
  return w.finish();
}

// a refused field: a RecordingError saying which and why
function bad(message: string, code: 'field' | 'character' | 'mapping' = 'field'): never {
  throw new RecordingError(code, sentence(message));
}

/** A Recording from an uncompressed body; every field is range-checked as it is read. */
export function readBody(body: Uint8Array, options: DecodeOptions = {}): Recording {
  const r = new Reader(body);
  const { character, name, gainScale, flags, challenge, world, characterJson } = readHead(r, options);
  const mappings = readMappings(r);
  const start = readStart(r, mappings.length);
  const events = readEvents(r, start, mappings.length);
  r.end('the last event');
  const rec: Recording = {
    version: FORMAT_VERSION,
    character,
    name,
    gainScale,
    mappings,
    startMapping: start.mapping,
    startMirror: (flags & 1) === 1,
    startInput: { u: start.su / INPUT_SCALE, v: start.sv / INPUT_SCALE },
    events,
    endStep: start.endStep,
    marks: { in: start.markIn, out: start.markOut },
    finalHash: start.finalHash,
    ...(challenge !== undefined && { challenge }),
    ...(world !== undefined && { world }),
    ...(characterJson !== undefined && { characterJson }),
  };
  // the same rules the encoder applies, so whatever decodes re-encodes
  checkRecording(rec, 'field', options.characters);
  return rec;
}

interface Head {
  character: string;
  name: string;
  gainScale: number;
  flags: number;
  challenge?: string;
  world?: string;
  characterJson?: string;
}

function readHead(r: Reader, options: DecodeOptions): Head {
  const character = r.string(LIMITS.characterChars, 'the character name');
  const cp = characterProblem(character);
  if (cp) bad(cp);
  const name = r.string(NAME_BYTES, 'the take name');
  const np = takeNameProblem(name);
  if (np) bad(np);
  const gainScale = r.f64('the gain scale');
  if (!Number.isFinite(gainScale) || gainScale < LIMITS.gainMin || gainScale > LIMITS.gainMax) {
    bad(`the gain scale is ${gainScale}, outside [${LIMITS.gainMin}, ${LIMITS.gainMax}]`);
  }
  const flags = r.u8('the flags');
  if (flags > 15) bad(`the flags byte is ${flags}; format 1 uses only the lowest four bits`);
  const head: Head = { character, name, gainScale, flags };
  if ((flags & 2) !== 0) {
    const challenge = r.string(CHALLENGE_BYTES, 'the challenge');
    const chp = challengeIdProblem(challenge);
    if (chp) bad(chp);
    head.challenge = challenge;
  }
  if ((flags & 4) !== 0) {
    const world = r.string(CHALLENGE_BYTES, 'the world');
    const wp = worldIdProblem(world);
    if (wp) bad(wp);
    if (options.worlds && !options.worlds.includes(world)) {
      throw new RecordingError('world', sentence(`this recording is set in the world ${JSON.stringify(world)}, which this version of Glimpse does not have (it has ${options.worlds.join(', ')})`));
    }
    head.world = world;
  }
  if ((flags & 8) !== 0) {
    head.characterJson = r.string(LIMITS.characterBytes, 'the character it carries');
    const p = carriedCharacterProblem(head.characterJson, character);
    if (p) bad(p);
  } else if (options.characters && !options.characters.includes(character)) bad(unknownCharacter(character, options.characters), 'character');
  return head;
}

function readMappings(r: Reader): MappingRef[] {
  const count = r.varint(LIMITS.mappings, 'the number of mappings');
  if (count === 0) bad('the recording lists no mappings');
  // plain literals, names checked against reserved keys; a Set, never an object, for lookups
  const mappings: MappingRef[] = [];
  const names = new Set<string>();
  for (let i = 0; i < count; i++) {
    const mname = r.string(MAPPING_NAME_BYTES, `the name of mapping ${i}`);
    const mp = mappingNameProblem(mname);
    if (mp) bad(mp, 'mapping');
    if (names.has(mname)) bad(`the mapping ${JSON.stringify(mname)} is listed twice`, 'mapping');
    names.add(mname);
    const kind = r.u8(`the kind of mapping ${i}`);
    if (kind === 0) mappings.push({ name: mname });
    else if (kind === 1) {
      const custom = r.string(LIMITS.customBytes, `the custom mapping ${JSON.stringify(mname)}`);
      const p = customMappingProblem(custom, mname);
      if (p) bad(p, 'mapping');
      mappings.push({ name: mname, custom });
    } else bad(`mapping ${i} has the unknown kind ${kind} (0 built in, 1 custom)`, 'mapping');
  }
  return mappings;
}

interface Start {
  mapping: number;
  su: number;
  sv: number;
  endStep: number;
  markIn: number;
  markOut: number;
  finalHash: string;
  nu: number;
  nv: number;
}

function readStart(r: Reader, mappingCount: number): Start {
  const mapping = r.varint(mappingCount - 1, 'the start mapping');
  const su = r.u16('the start input');
  const sv = r.u16('the start input');
  const endStep = r.varint(LIMITS.steps, 'the end step');
  const markIn = r.varint(endStep, 'the in mark');
  const markOut = r.varint(endStep, 'the out mark');
  if (markIn > markOut) bad(`the in mark (${markIn}) is after the out mark (${markOut})`);
  const finalHash = hashHex(r.bytes(8, 'the final hash'));
  const nu = r.varint(INPUT_SCALE, 'the u input grid');
  const nv = r.varint(INPUT_SCALE, 'the v input grid');
  if (nu === 0 || nv === 0) bad('an input grid is 0; it must be at least 1');
  return { mapping, su, sv, endStep, markIn, markOut, finalHash, nu, nv };
}

function readEvents(r: Reader, start: Start, mappingCount: number): RecEvent[] {
  const { steps, codes, inputCount } = readHeads(r, start.endStep);
  const [ku, kv] = readInputs(r, start, inputCount);
  const count = steps.length;
  const events: RecEvent[] = new Array(count);
  let input = 0;
  for (let j = 0; j < count; j++) {
    const s = steps[j]!;
    switch (codes[j]) {
      case Code.Input:
      case Code.InputAuto:
        events[j] = { step: s, kind: 'input', u: ku[input]! / INPUT_SCALE, v: kv[input]! / INPUT_SCALE, auto: codes[j] === Code.InputAuto };
        input++;
        break;
      case Code.Mapping:
        events[j] = { step: s, kind: 'mapping', index: r.varint(mappingCount - 1, `the mapping of event ${j}`) };
        break;
      case Code.MirrorOff:
      case Code.MirrorOn:
        events[j] = { step: s, kind: 'mirror', on: codes[j] === Code.MirrorOn };
        break;
    }
  }
  for (let j = 0; j < count; j++) {
    if (codes[j] !== Code.Gain) continue;
    const scale = r.f64(`the gain scale of event ${j}`);
    if (!Number.isFinite(scale) || scale < LIMITS.gainMin || scale > LIMITS.gainMax) {
      bad(`event ${j}'s gain scale is ${scale}, outside [${LIMITS.gainMin}, ${LIMITS.gainMax}]`);
    }
    events[j] = { step: steps[j]!, kind: 'gain', scale };
  }
  return events;
}

// the events' heads: each step (a delta from the one before) and code
function readHeads(r: Reader, endStep: number): { steps: Float64Array; codes: Uint8Array; inputCount: number } {
  // every event takes at least one head byte, so the count cannot outrun the data
  const count = r.varint(Math.min(LIMITS.events, r.remaining), 'the number of events');
  const steps = new Float64Array(count);
  const codes = new Uint8Array(count);
  let step = 0;
  let inputCount = 0;
  const maxHead = LIMITS.steps * CODES + LAST_CODE;
  for (let j = 0; j < count; j++) {
    const head = r.varint(maxHead, `the head of event ${j}`);
    const code = head % CODES;
    if (code > LAST_CODE) bad(`event ${j} has the unknown code ${code}`);
    step += (head - code) / CODES;
    if (step > endStep) bad(`event ${j} is at step ${step}, after the end step ${endStep}`);
    steps[j] = step;
    codes[j] = code;
    if (code <= Code.InputAuto) inputCount++;
  }
  return { steps, codes, inputCount };
}

// the inputs: u and v each a second-difference on its lattice, then each one's correction off it
function readInputs(r: Reader, start: Start, inputCount: number): [Int32Array, Int32Array] {
  const ku = new Int32Array(inputCount);
  const kv = new Int32Array(inputCount);
  for (const [ks, n, from, axis] of [[ku, start.nu, start.su, 'u'], [kv, start.nv, start.sv, 'v']] as const) {
    let p1 = latticeIndex(from, n);
    let p2 = p1;
    for (let j = 0; j < inputCount; j++) {
      const i = 2 * p1 - p2 + unzigzag(r.varint(4 * n, `the ${axis} of input ${j}`));
      if (i < 0 || i > n) bad(`input ${j}'s ${axis} is off its grid (${i} of ${n})`);
      ks[j] = i;
      p2 = p1;
      p1 = i;
    }
  }
  for (let j = 0; j < inputCount; j++) {
    for (const [ks, n, axis] of [[ku, start.nu, 'u'], [kv, start.nv, 'v']] as const) {
      const k = lattice(ks[j]!, n) + unzigzag(r.varint(2 * INPUT_SCALE, `the ${axis} correction of input ${j}`));
      if (k < 0 || k > INPUT_SCALE) bad(`input ${j}'s ${axis} is ${k}/65535, outside [0, 1]`);
      ks[j] = k;
    }
  }
  return [ku, kv];
}
