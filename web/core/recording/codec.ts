// Recording ⇄ bytes, format version 1 (docs/recording-format.md is the specification).
//
//   container:  'G' 'L' · varint version · varint body length · deflate-raw(body) · u32 CRC-32 of all before it
//   body:       header fields, then the events as columns (heads, u, v, corrections, mappings, gains)
//
// The version sits outside the compressed part, so a link from a future format is named as such
// without inflating anything. The CRC covers the compressed bytes, so any damage to a link is
// caught before inflation; the declared length caps inflation for links made to hurt.
import { messageOf } from '../text';
import {
  FORMAT_VERSION,
  INPUT_SCALE,
  LIMITS,
  RecordingError,
  characterProblem,
  checkRecording,
  customMappingProblem,
  inputIndex,
  mappingNameProblem,
  sentence,
  takeNameProblem,
  unknownCharacter,
  type MappingRef,
  type RecEvent,
  type Recording,
} from './model';
import { Reader, Writer, unzigzag, zigzag } from './varint';
import { deflateRaw, inflateRaw } from './deflate';

export const MAGIC = [0x47, 0x4c] as const; // "GL"
/** Inflated body cap: far above the longest allowed take (~10 bytes an event). */
export const MAX_BODY_BYTES = 8 << 20;
/** Compressed container cap (the link text cap, in bytes). */
export const MAX_PACKED_BYTES = 768 << 10;

export interface DecodeOptions {
  /** Sim.characters(): when given, a recording of any other character is refused at once */
  readonly characters?: readonly string[];
}

// event head = step delta · 8 + code
const Code = { Input: 0, InputAuto: 1, Mapping: 2, MirrorOff: 3, MirrorOn: 4, Gain: 5 } as const;
const CODES = 8;
const LAST_CODE = Code.Gain;

// UTF-8 byte caps that follow from the character caps (≤ 4 bytes a code point)
const NAME_BYTES = LIMITS.nameChars * 4;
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

function crc32(b: Uint8Array): number {
  let c = ~0;
  for (let i = 0; i < b.length; i++) c = CRC_TABLE[(c ^ b[i]) & 0xff] ^ (c >>> 8);
  return ~c >>> 0;
}
const CRC_TABLE = (() => {
  const t = new Int32Array(256);
  for (let n = 0; n < 256; n++) {
    let c = n;
    for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    t[n] = c;
  }
  return t;
})();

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
  w.u8(rec.startMirror ? 1 : 0);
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

/** A Recording from an uncompressed body; every field is range-checked as it is read. */
export function readBody(body: Uint8Array, options: DecodeOptions = {}): Recording {
  const r = new Reader(body);
  const bad = (message: string, code: 'field' | 'character' | 'mapping' = 'field'): never => {
    throw new RecordingError(code, sentence(message));
  };

  const character = r.string(LIMITS.characterChars, 'the character name');
  const cp = characterProblem(character);
  if (cp) bad(cp);
  if (options.characters && !options.characters.includes(character)) bad(unknownCharacter(character, options.characters), 'character');

  const name = r.string(NAME_BYTES, 'the take name');
  const np = takeNameProblem(name);
  if (np) bad(np);

  const gainScale = r.f64('the gain scale');
  if (!Number.isFinite(gainScale) || gainScale < LIMITS.gainMin || gainScale > LIMITS.gainMax) {
    bad(`the gain scale is ${gainScale}, outside [${LIMITS.gainMin}, ${LIMITS.gainMax}]`);
  }
  const flags = r.u8('the flags');
  if (flags > 1) bad(`the flags byte is ${flags}; format 1 uses only the lowest bit`);

  const mappingCount = r.varint(LIMITS.mappings, 'the number of mappings');
  if (mappingCount === 0) bad('the recording lists no mappings');
  // plain literals, names checked against reserved keys; a Set, never an object, for lookups
  const mappings: MappingRef[] = [];
  const names = new Set<string>();
  for (let i = 0; i < mappingCount; i++) {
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
  const startMapping = r.varint(mappingCount - 1, 'the start mapping');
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
  const ku = new Int32Array(inputCount);
  const kv = new Int32Array(inputCount);
  for (const [ks, n, start, axis] of [[ku, nu, su, 'u'], [kv, nv, sv, 'v']] as const) {
    let p1 = latticeIndex(start, n);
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
    for (const [ks, n, axis] of [[ku, nu, 'u'], [kv, nv, 'v']] as const) {
      const k = lattice(ks[j], n) + unzigzag(r.varint(2 * INPUT_SCALE, `the ${axis} correction of input ${j}`));
      if (k < 0 || k > INPUT_SCALE) bad(`input ${j}'s ${axis} is ${k}/65535, outside [0, 1]`);
      ks[j] = k;
    }
  }
  const events: RecEvent[] = new Array(count);
  let input = 0;
  for (let j = 0; j < count; j++) {
    const s = steps[j];
    switch (codes[j]) {
      case Code.Input:
      case Code.InputAuto:
        events[j] = { step: s, kind: 'input', u: ku[input] / INPUT_SCALE, v: kv[input] / INPUT_SCALE, auto: codes[j] === Code.InputAuto };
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
    events[j] = { step: steps[j], kind: 'gain', scale };
  }
  r.end('the last event');

  const rec: Recording = {
    version: FORMAT_VERSION,
    character,
    name,
    gainScale,
    mappings,
    startMapping,
    startMirror: flags === 1,
    startInput: { u: su / INPUT_SCALE, v: sv / INPUT_SCALE },
    events,
    endStep,
    marks: { in: markIn, out: markOut },
    finalHash,
  };
  // the same rules the encoder applies, so whatever decodes re-encodes
  checkRecording(rec, 'field', options.characters);
  return rec;
}

/** Wraps a body in the container: magic, version, length, deflate-raw, CRC-32. */
export async function pack(body: Uint8Array, version: number = FORMAT_VERSION): Promise<Uint8Array> {
  const w = new Writer();
  w.u8(MAGIC[0]);
  w.u8(MAGIC[1]);
  w.varint(version);
  w.varint(body.length);
  w.bytes(await deflateRaw(body));
  return withCrc(w.finish());
}

/** bytes followed by the CRC-32 of bytes, little-endian */
export function withCrc(bytes: Uint8Array): Uint8Array {
  const out = new Uint8Array(bytes.length + 4);
  out.set(bytes);
  new DataView(out.buffer).setUint32(bytes.length, crc32(bytes), true);
  return out;
}

/** The body inside a container, after checking magic, version, caps and checksum. */
export async function unpack(bytes: Uint8Array): Promise<Uint8Array> {
  if (bytes.length === 0) throw new RecordingError('link', 'The link holds no recording data.');
  if (bytes.length > MAX_PACKED_BYTES) throw new RecordingError('size', `The recording is ${bytes.length} bytes compressed, more than the ${MAX_PACKED_BYTES} Glimpse accepts.`);
  if (bytes.length < 2 || bytes[0] !== MAGIC[0] || bytes[1] !== MAGIC[1]) {
    throw new RecordingError('magic', 'This is not a Glimpse recording: its first bytes are not the recording signature.');
  }
  const r = new Reader(bytes);
  r.pos = 2;
  let version: number;
  try {
    version = r.varint(0xffffffff, 'the format version');
  } catch {
    throw new RecordingError('version', 'The recording\'s format version is unreadable; the link was cut short or altered.');
  }
  if (version !== FORMAT_VERSION) {
    const newer = version > FORMAT_VERSION ? ' It was probably made by a newer version of Glimpse.' : '';
    throw new RecordingError('version', `This recording is in format version ${version}; this version of Glimpse reads format version ${FORMAT_VERSION}.${newer}`);
  }
  if (bytes.length < r.pos + 4 + 1) throw new RecordingError('damaged', 'The recording is cut short: it ends before its data.');
  const payloadEnd = bytes.length - 4;
  const stored = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength).getUint32(payloadEnd, true);
  if (crc32(bytes.subarray(0, payloadEnd)) !== stored) {
    throw new RecordingError('damaged', 'The recording fails its checksum: the link was cut short or altered.');
  }
  const length = new Reader(bytes.subarray(0, payloadEnd));
  length.pos = r.pos;
  const declared = length.varint(MAX_BODY_BYTES, 'the recording\'s length');
  const body = await inflateRaw(bytes.subarray(length.pos, payloadEnd), declared);
  if (body.length !== declared) {
    throw new RecordingError('damaged', `The recording inflates to ${body.length} bytes but declares ${declared}; it is damaged.`);
  }
  return body;
}

/** Recording → container bytes (compressed). */
export async function encode(rec: Recording): Promise<Uint8Array> {
  return pack(writeBody(rec));
}

/** Container bytes → Recording; any failure is a RecordingError. */
export async function decode(bytes: Uint8Array, options: DecodeOptions = {}): Promise<Recording> {
  return guard(async () => readBody(await unpack(bytes), options));
}

/** Runs f, turning anything but a RecordingError into one: a bug must not escape as a crash. */
export async function guard<T>(f: () => Promise<T>): Promise<T> {
  try {
    return await f();
  } catch (e) {
    if (e instanceof RecordingError) throw e;
    const why = messageOf(e);
    throw new RecordingError('damaged', `The recording could not be read (${why}).`);
  }
}
