// Recording ⇄ bytes, format version 1 (docs/recording-format.md is the specification).
//
//   container:  'G' 'L' · varint version · varint body length · deflate-raw(body) · u32 CRC-32 of all before it
//   body:       header fields, then the events as columns (heads, u, v, corrections, mappings, gains)
//
// The version sits outside the compressed part, so a link from a future format is named as such
// without inflating anything. The CRC covers the compressed bytes, so any damage to a link is
// caught before inflation; the declared length caps inflation for links made to hurt.
import { messageOf } from '../text';
import { readBody, writeBody, type DecodeOptions } from './body';
import { deflateRaw, inflateRaw } from './deflate';
import { FORMAT_VERSION, RecordingError, type Recording } from './model';
import { Reader, Writer } from './varint';

export { inputGrid, lattice, readBody, writeBody } from './body';

export const MAGIC = [0x47, 0x4c] as const; // "GL"
/** Inflated body cap: far above the longest allowed take (~10 bytes an event). */
export const MAX_BODY_BYTES = 8 << 20;
/** Compressed container cap (the link text cap, in bytes). */
export const MAX_PACKED_BYTES = 768 << 10;

export type { DecodeOptions } from './body';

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
