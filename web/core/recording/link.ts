// Recordings in the URL fragment: #r=<base64url of the container>, no padding.
// The fragment never reaches a server, and base64url needs no percent-escaping.
import { RecordingError, type Recording } from './model';
import { decode, encode, guard, type DecodeOptions } from './codec';

export const LINK_PARAM = 'r';
/** Longest fragment read at all (the compressed cap, as base64, plus room for other params). */
export const MAX_LINK_CHARS = 1 << 20;

const ALPHABET = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_';
const VALUE = (() => {
  const t = new Int8Array(128).fill(-1);
  for (let i = 0; i < 64; i++) t[ALPHABET.charCodeAt(i)] = i;
  return t;
})();

export function toBase64url(bytes: Uint8Array): string {
  let s = '';
  let i = 0;
  for (; i + 2 < bytes.length; i += 3) {
    const n = (bytes[i] << 16) | (bytes[i + 1] << 8) | bytes[i + 2];
    s += ALPHABET[n >> 18] + ALPHABET[(n >> 12) & 63] + ALPHABET[(n >> 6) & 63] + ALPHABET[n & 63];
  }
  const rest = bytes.length - i;
  if (rest === 1) {
    const n = bytes[i] << 16;
    s += ALPHABET[n >> 18] + ALPHABET[(n >> 12) & 63];
  } else if (rest === 2) {
    const n = (bytes[i] << 16) | (bytes[i + 1] << 8);
    s += ALPHABET[n >> 18] + ALPHABET[(n >> 12) & 63] + ALPHABET[(n >> 6) & 63];
  }
  return s;
}

/**
 * Strict base64url: only the 64 letters, no padding, and the unused low bits of the last letter
 * zero, so every byte string has exactly one text and no edit of the text goes unnoticed.
 */
export function fromBase64url(text: string): Uint8Array {
  for (let i = 0; i < text.length; i++) {
    const c = text.charCodeAt(i);
    if (c >= 128 || VALUE[c] < 0) {
      throw new RecordingError('link', `The link contains ${describeChar(text, i)} at position ${i + 1}, which cannot be part of a recording link; it may have been broken or altered when it was copied.`);
    }
  }
  if (text.length % 4 === 1) throw new RecordingError('damaged', `The recording link is ${text.length} letters long, which no recording produces; it was probably cut short.`);
  const out = new Uint8Array(Math.floor((text.length * 3) / 4));
  let o = 0;
  let i = 0;
  for (; i + 3 < text.length; i += 4) {
    const n = (VALUE[text.charCodeAt(i)] << 18) | (VALUE[text.charCodeAt(i + 1)] << 12) | (VALUE[text.charCodeAt(i + 2)] << 6) | VALUE[text.charCodeAt(i + 3)];
    out[o++] = n >> 16;
    out[o++] = (n >> 8) & 255;
    out[o++] = n & 255;
  }
  const rest = text.length - i;
  if (rest > 0) {
    let n = 0;
    for (let j = 0; j < rest; j++) n |= VALUE[text.charCodeAt(i + j)] << (18 - 6 * j);
    const used = rest === 2 ? 8 : 16;
    if ((n >> (24 - 6 * rest)) & ((1 << (6 * rest - used)) - 1)) {
      throw new RecordingError('damaged', 'The last letter of the recording link does not fit; the link was probably cut short or altered.');
    }
    out[o++] = n >> 16;
    if (rest === 3) out[o++] = (n >> 8) & 255;
  }
  return out;
}

function describeChar(text: string, i: number): string {
  const c = text.codePointAt(i) ?? 0;
  const names: Record<number, string> = { 0x20: 'a space', 0x09: 'a tab', 0x0a: 'a line break', 0x0d: 'a line break', 0x3d: "'=' (padding)", 0x25: "'%' (percent-escaping)" };
  if (c in names) return names[c];
  if (c < 0x20 || c === 0x7f || (c >= 0x80 && c < 0xa0)) return `the control character U+${c.toString(16).toUpperCase().padStart(4, '0')}`;
  return `'${String.fromCodePoint(c)}'`;
}

/** "#r=…", the fragment that carries a recording. */
export async function toFragment(rec: Recording): Promise<string> {
  return `#${LINK_PARAM}=${toBase64url(await encode(rec))}`;
}

/** Length in characters (= bytes, all ASCII) of the fragment that carries rec. */
export async function fragmentBytes(rec: Recording): Promise<number> {
  return (await toFragment(rec)).length;
}

/**
 * The base64url text of the recording in a fragment ("#r=…", "r=…", or "#a=1&r=…&b=2"; other
 * parameters are left to the app), without decoding it.
 */
export function recordingParam(fragment: string): string {
  if (typeof fragment !== 'string') throw new RecordingError('link', 'The link is not text.');
  if (fragment.length > MAX_LINK_CHARS) {
    throw new RecordingError('size', `The link is ${fragment.length} characters long, more than the ${MAX_LINK_CHARS} Glimpse reads.`);
  }
  const text = fragment.startsWith('#') ? fragment.slice(1) : fragment;
  if (text.length === 0) throw new RecordingError('link', 'The link has no recording in it (its #r=… part is missing).');
  let found: string | null = null;
  for (const part of text.split('&')) {
    const eq = part.indexOf('=');
    const key = eq < 0 ? part : part.slice(0, eq);
    if (key !== LINK_PARAM) continue;
    if (found !== null) throw new RecordingError('link', 'The link has two recordings in it (#r=… appears twice).');
    found = eq < 0 ? '' : part.slice(eq + 1);
  }
  if (found === null) throw new RecordingError('link', 'The link has no recording in it (its #r=… part is missing).');
  if (found.length === 0) throw new RecordingError('link', 'The link\'s recording (#r=…) is empty.');
  return found;
}

/** The Recording in a fragment; any failure is a RecordingError with a message for people. */
export async function fromFragment(fragment: string, options: DecodeOptions = {}): Promise<Recording> {
  return guard(async () => decode(fromBase64url(recordingParam(fragment)), options));
}
