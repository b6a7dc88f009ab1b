// Links made to hurt, or damaged on the way: every one must end in a RecordingError whose
// message says what is wrong, never another exception, never a hang, never a polluted prototype.
// Bodies are crafted field by field after the layout in docs/recording-format.md (the first
// tests check that this crafting reproduces the encoder byte for byte).
import { afterAll, describe, expect, test } from 'vitest';
import { deflateRawSync } from 'node:zlib';
import { FORMAT_VERSION, INPUT_SCALE, LIMITS, RecordingError, type Recording } from '../web/core/recording/model';
import { Writer } from '../web/core/recording/varint';
import { MAX_BODY_BYTES, MAX_PACKED_BYTES, encode, pack, withCrc, writeBody } from '../web/core/recording/codec';
import { MAX_LINK_CHARS, fromFragment, toBase64url } from '../web/core/recording/link';
import { mulberry32 } from '../web/core/recording/random';

const CHARACTERS = ['biped', 'luxo'];
const k = (x: number) => x / INPUT_SCALE;

const base: Recording = {
  version: FORMAT_VERSION,
  character: 'luxo',
  name: 'base',
  gainScale: 1,
  mappings: [{ name: 'hop' }],
  startMapping: 0,
  startMirror: false,
  startInput: { u: 0, v: 0 },
  events: [
    { step: 0, kind: 'input', u: k(100), v: k(200), auto: false },
    { step: 10, kind: 'mirror', on: true },
    { step: 20, kind: 'gain', scale: 2 },
    { step: 30, kind: 'input', u: k(300), v: k(400), auto: true },
    { step: 40, kind: 'mapping', index: 0 },
  ],
  endStep: 100,
  marks: { in: 0, out: 100 },
  finalHash: '00112233445566ff',
};

// ---------- crafting, after the documented layout ----------

type Bytes = number[] | Uint8Array;
/** a string field: text (length-prefixed UTF-8) or raw bytes written as they are */
type Str = string | { raw: Bytes };

interface Header {
  character: Str;
  name: Str;
  gain: number;
  flags: number;
  mappings: Bytes; // count and entries
  startMapping: number;
  su: number;
  sv: number;
  endStep: number;
  markIn: number;
  markOut: number;
  hash: Bytes;
  gridU: number;
  gridV: number;
}

function str(w: Writer, s: Str): void {
  if (typeof s === 'string') w.string(s);
  else w.bytes(Uint8Array.from(s.raw));
}
function bytesOf(f: (w: Writer) => void): Uint8Array {
  const w = new Writer();
  f(w);
  return w.finish();
}
/** mapping list: [name, kind, custom json?] entries after a count (default: their number) */
function mappings(entries: [Str, number, Str?][], count = entries.length): Uint8Array {
  return bytesOf((w) => {
    w.varint(count);
    for (const [name, kind, custom] of entries) {
      str(w, name);
      w.u8(kind);
      if (custom !== undefined) str(w, custom);
    }
  });
}

const baseHeader: Header = {
  character: 'luxo',
  name: 'base',
  gain: 1,
  flags: 0,
  mappings: mappings([['hop', 0]]),
  startMapping: 0,
  su: 0,
  sv: 0,
  endStep: 100,
  markIn: 0,
  markOut: 100,
  hash: [0x00, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0xff],
  gridU: INPUT_SCALE,
  gridV: INPUT_SCALE,
};

function header(h: Partial<Header> = {}): Uint8Array {
  const f = { ...baseHeader, ...h };
  return bytesOf((w) => {
    str(w, f.character);
    str(w, f.name);
    w.f64(f.gain);
    w.u8(f.flags);
    w.bytes(Uint8Array.from(f.mappings));
    w.varint(f.startMapping);
    w.u16(f.su);
    w.u16(f.sv);
    w.varint(f.endStep);
    w.varint(f.markIn);
    w.varint(f.markOut);
    w.bytes(Uint8Array.from(f.hash));
    w.varint(f.gridU);
    w.varint(f.gridV);
  });
}

interface Events {
  count: number;
  heads: number[];
  u: number[];
  v: number[];
  corrections: number[];
  mappings: number[];
  gains: number[];
  /** raw bytes after everything (trailing data) */
  tail: Bytes;
}
// the base events by hand: heads are step delta · 8 + code; u, v zigzag residuals of linear
// prediction from the start input (0, 0): 100 → 200, then 300 − 2·100 = 100 → 200; v 200 → 400, 0
const baseEvents: Events = {
  count: 5,
  heads: [0 * 8 + 0, 10 * 8 + 4, 10 * 8 + 5, 10 * 8 + 1, 10 * 8 + 2],
  u: [200, 200],
  v: [400, 0],
  corrections: [0, 0, 0, 0],
  mappings: [0],
  gains: [2],
  tail: [],
};

function events(e: Partial<Events> = {}): Uint8Array {
  const f = { ...baseEvents, ...e };
  return bytesOf((w) => {
    w.varint(f.count);
    for (const x of [...f.heads, ...f.u, ...f.v, ...f.corrections, ...f.mappings]) w.varint(x);
    for (const g of f.gains) w.f64(g);
    w.bytes(Uint8Array.from(f.tail));
  });
}

const concat = (...parts: Bytes[]) => Uint8Array.from(parts.flatMap((p) => [...p]));
const fragment = (bytes: Uint8Array) => `#r=${toBase64url(bytes)}`;
async function body(h: Partial<Header> = {}, e: Partial<Events> = {}): Promise<string> {
  return fragment(await pack(concat(header(h), events(e))));
}
/** a container by hand: magic, version, declared length, payload, CRC (right unless given) */
function container(o: { magic?: Bytes; version?: Bytes; length?: Bytes; payload: Bytes; crc?: number }): string {
  const head = concat(o.magic ?? [0x47, 0x4c], o.version ?? [1], o.length ?? [0], o.payload);
  if (o.crc === undefined) return fragment(withCrc(head));
  const out = concat(head, [0, 0, 0, 0]);
  new DataView(out.buffer).setUint32(head.length, o.crc, true);
  return fragment(out);
}
const varint = (x: number) => [...bytesOf((w) => w.varint(x))];

// ---------- the checks every case must pass ----------

const DAMAGED = /damaged|cut short|checksum|altered|not a Glimpse recording|format version|inflates|letters long|last letter|unexpected byte/;

async function refused(link: string | (() => Promise<string>), pattern: RegExp): Promise<RecordingError> {
  const text = typeof link === 'string' ? link : await link();
  const t0 = performance.now();
  let error: unknown = null;
  try {
    await fromFragment(text, { characters: CHARACTERS });
  } catch (e) {
    error = e;
  }
  const ms = performance.now() - t0;
  expect(error, 'decoding must fail').not.toBeNull();
  expect(error).toBeInstanceOf(RecordingError);
  const e = error as RecordingError;
  expect(e.name).toBe('RecordingError');
  // informative: a sentence for people, about this failure, with no leaked internals
  expect(e.message).toMatch(new RegExp(pattern.source, `${pattern.flags}i`));
  expect(e.message).toMatch(/^[A-Z][\s\S]{24,}[.)]$/);
  expect(e.message).not.toMatch(/undefined|\[object|at Object\.|TypeError|RangeError/);
  expect(ms, 'must not hang').toBeLessThan(3000);
  return e;
}

type Case = [name: string, link: string | (() => Promise<string>), pattern: RegExp];
const cases: Case[] = [];
const add = (name: string, link: Case[1], pattern: RegExp) => cases.push([name, link, pattern]);

const baseBytes = await encode(base);
// a container whose last base64 letter has unused bits (its length is not a multiple of 3)
const ragged = await (async () => {
  for (let n = 0; ; n++) {
    const b = await encode({ ...base, name: `ragged${'x'.repeat(n)}` });
    if (b.length % 3 !== 0) return toBase64url(b);
  }
})();
const baseLink = fragment(baseBytes);
const b64 = baseLink.slice(3);
const ALPHABET = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_';

describe('the crafting reproduces the encoder', () => {
  test('header and events, byte for byte', async () => {
    expect(writeBody(base)).toEqual(concat(header(), events()));
    expect((await fromFragment(await body(), { characters: CHARACTERS })).events).toStrictEqual(base.events);
    expect(await fromFragment(container({ length: varint(writeBody(base).length), payload: deflateRawSync(writeBody(base)) }))).toStrictEqual(base);
  });
});

// ---------- text that is not a link ----------

for (const [name, text] of [
  ['empty', ''],
  ['just #', '#'],
  ['a space', ' '],
  ['a line break', '\n'],
  ['tabs', '\t\t'],
  ['another parameter', '#t=12'],
  ['a word', 'hello'],
  ['a whole URL', 'https://example.com/glimpse/#r=R0wB'],
  ['percent-escaped key', '#%72=R0wB'],
  ['r without =', '#r&x=1'],
] as const) {
  add(`text: ${name}`, text, /no recording|empty|unexpected|cannot be part/);
}
add('text: #r= empty', '#r=', /empty/);
add('text: two recordings', '#r=R0wB&r=R0wB', /twice/);
add('text: longer than the cap', () => Promise.resolve(`#r=${'A'.repeat(MAX_LINK_CHARS + 1)}`), /characters long, more than/);
add('text: ten million letters', () => Promise.resolve(`#r=${'Q'.repeat(10_000_000)}`), /characters long, more than/);
add('text: the cap in valid letters', () => Promise.resolve(`#r=${'A'.repeat(MAX_LINK_CHARS - 4)}`), /not a Glimpse recording/);
add('text: one letter', '#r=A', /1 letters long/);
add('text: five letters', '#r=R0wBA', /5 letters long/);
add('text: two zero bytes', '#r=AAA', /not a Glimpse recording/);
add('text: padding', '#r=R0wB==', /padding/);
add('text: standard base64 "+"', '#r=R0wB+w', /'\+'/);
add('text: standard base64 "/"', '#r=R0wB/w', /'\/'/);
for (const [what, c] of [
  ['a space', ' '],
  ['a tab', '\t'],
  ['a line break', '\n'],
  ['a carriage return', '\r'],
  ['NUL', '\u0000'],
  ['DEL', '\u007f'],
  ['a zero-width space', '\u200b'],
  ['a non-breaking space', '\u00a0'],
  ['é', 'é'],
  ['€', '€'],
  ['an emoji', '😀'],
  ['a lone surrogate', '\ud800'],
  ['a dot', '.'],
  ['a tilde', '~'],
  ['percent', '%'],
  ['an angle bracket', '<'],
  ['a quote', '"'],
  ['a backslash', '\\'],
  ['=', '='],
  ['#', '#'],
] as const) {
  for (const where of ['start', 'middle', 'end'] as const) {
    const at = where === 'start' ? 0 : where === 'middle' ? b64.length >> 1 : b64.length;
    add(`text: ${what} at the ${where}`, `#r=${b64.slice(0, at)}${c}${b64.slice(at)}`, /at position \d+, which cannot be part of a recording link/);
  }
}
for (let i = 0; i < 10; i++) {
  add(`text: random letters ${i}`, () => {
    const r = mulberry32(i + 100);
    const n = 4 + Math.floor(r() * 400);
    let s = '';
    for (let j = 0; j < n; j++) s += ALPHABET[Math.floor(r() * 64)];
    return Promise.resolve(`#r=${s.length % 4 === 1 ? s.slice(1) : s}`);
  }, DAMAGED);
}

// ---------- a real link, damaged ----------

for (let i = 1; i < 25; i++) {
  const cut = Math.floor((b64.length * i) / 25);
  add(`truncated to ${cut} of ${b64.length} letters`, `#r=${b64.slice(0, cut)}`, DAMAGED);
}
{
  const last = ragged.length - 1;
  add('the last letter\'s unused bits set', `#r=${ragged.slice(0, last)}${ALPHABET[ALPHABET.indexOf(ragged[last]) ^ 1]}`, /last letter/);
}
for (let i = 0; i < 30; i++) {
  const r = mulberry32(i + 7);
  const at = Math.floor(r() * (b64.length - 1));
  const c = ALPHABET[(ALPHABET.indexOf(b64[at]) + 1 + Math.floor(r() * 63)) % 64];
  add(`letter ${at} changed to ${c} (${i})`, `#r=${b64.slice(0, at)}${c}${b64.slice(at + 1)}`, DAMAGED);
}
// every single-bit flip of the whole container: CRC-32 catches all of them
for (let byte = 0; byte < baseBytes.length; byte++) {
  add(`bit flips in byte ${byte} of ${baseBytes.length}`, async () => {
    // eight flips per case; each must fail on its own
    for (let bit = 1; bit < 8; bit++) {
      const b = baseBytes.slice();
      b[byte] ^= 1 << bit;
      await refused(fragment(b), DAMAGED);
    }
    const b = baseBytes.slice();
    b[byte] ^= 1;
    return fragment(b);
  }, DAMAGED);
}
add('trailing junk', fragment(concat(baseBytes, [1, 2, 3])), /checksum/);
add('a second container appended', fragment(concat(baseBytes, baseBytes)), /checksum/);

// ---------- the container ----------

for (const magic of [[0x47, 0x4d], [0x67, 0x6c], [0, 0], [0x50, 0x4b], [0x1f, 0x8b], [0x4c, 0x47], [0x47]]) {
  add(`magic ${magic.join(',')}`, container({ magic, payload: [] }), /not a Glimpse recording/);
}
for (const v of [0, 2, 3, 9, 127, 128, 1000, 2 ** 31, 2 ** 32 - 1]) {
  add(`format version ${v}`, container({ version: varint(v), payload: [1, 2, 3] }), new RegExp(`format version ${v};.*reads format version 1`));
}
add('format version 2 says it is newer', container({ version: [2], payload: [] }), /newer version of Glimpse/);
add('format version unreadably long', container({ version: [0xff, 0xff, 0xff, 0xff, 0xff, 0x7f], payload: [] }), /format version is unreadable/);
add('format version cut off', fragment(Uint8Array.from([0x47, 0x4c, 0x81])), /format version is unreadable/);
add('no data after the version', fragment(Uint8Array.from([0x47, 0x4c, 1])), /cut short/);
add('checksum wrong', async () => container({ length: varint(writeBody(base).length), payload: deflateRawSync(writeBody(base)), crc: 12345 }), /checksum/);
add('not deflate at all', container({ length: [100], payload: [0xff, 0xfe, 0xfd, 0xfc, 0xfb, 0xfa] }), /compressed data is damaged/);
add('deflate cut short', container({ length: [100], payload: [...deflateRawSync(new Uint8Array(100).fill(3))].slice(0, 3) }), /compressed data is damaged/);
add('no payload', container({ length: [10], payload: [] }), /compressed data is damaged/);
add('declares fewer bytes than it holds', async () => container({ length: varint(10), payload: deflateRawSync(writeBody(base)) }), /inflates to more than 10 bytes/);
add('declares more bytes than it holds', async () => container({ length: varint(writeBody(base).length + 1), payload: deflateRawSync(writeBody(base)) }), /declares/);
add('declares zero bytes', async () => container({ length: varint(0), payload: deflateRawSync(writeBody(base)) }), /inflates to more than 0 bytes/);
add('declares more than the body cap', container({ length: varint(MAX_BODY_BYTES + 1), payload: [3, 0] }), /length is \d+, more than the largest allowed/);
add('declares 2^32 - 1 bytes', container({ length: varint(2 ** 32 - 1), payload: [3, 0] }), /length is \d+, more than the largest allowed/);
// the text cap is the compressed cap in base64, so a link meets the text cap first
add('compressed data over its cap', () => Promise.resolve(container({ length: [10], payload: new Uint8Array(MAX_PACKED_BYTES) })), /characters long, more than/);

// decompression bombs: inflation stops at the declared length, the declared length at the cap
let bomb: Uint8Array | null = null;
const bombPayload = () => (bomb ??= new Uint8Array(deflateRawSync(Buffer.alloc(256 << 20), { level: 9 })));
add('bomb: 256 MiB of zeros declared as 1000 bytes', () => Promise.resolve(container({ length: varint(1000), payload: bombPayload() })), /inflates to more than 1000 bytes.*decompression bomb/);
add('bomb: 256 MiB of zeros declared at the cap', () => Promise.resolve(container({ length: varint(MAX_BODY_BYTES), payload: bombPayload() })), /inflates to more than 8388608 bytes/);
add('bomb: 256 MiB of zeros declared as its size', () => Promise.resolve(container({ length: varint(256 << 20), payload: bombPayload() })), /more than the largest allowed/);
add('bomb: a body padded with 8 MiB of zeros', async () => {
  const b = concat(writeBody(base), new Uint8Array(MAX_BODY_BYTES - writeBody(base).length));
  return container({ length: varint(b.length), payload: deflateRawSync(b) });
}, /unexpected byte/);

// ---------- the header, field by field ----------

const H = (name: string, h: Partial<Header>, pattern: RegExp) => add(`header: ${name}`, () => body(h), pattern);
H('character empty', { character: '' }, /character name is empty/);
H('character too long', { character: 'l'.repeat(33) }, /length of the character name is 33, more than the largest allowed, 32/);
H('character capitalised', { character: 'Luxo' }, /character name "Luxo" is not one Glimpse could have/);
H('character with a space', { character: 'lu xo' }, /is not one Glimpse could have/);
H('character with NUL', { character: 'luxo\u0000' }, /is not one Glimpse could have/);
H('character __proto__', { character: '__proto__' }, /character name "__proto__" is not one/);
H('character constructor', { character: 'constructor' }, /character name "constructor" is not one/);
H('character toString', { character: 'toString' }, /is not one Glimpse could have/);
H('character hasownproperty-like', { character: 'valueof' }, /"valueof", which this version of Glimpse does not have \(it has biped, luxo\)/);
H('character unknown', { character: 'robot' }, /character "robot", which this version of Glimpse does not have/);
H('character invalid UTF-8', { character: { raw: [2, 0xc3, 0x28] } }, /character name is not valid UTF-8/);
H('character length enormous', { character: { raw: [0xff, 0xff, 0xff, 0xff, 0x0f] } }, /length of the character name is 4294967295/);
add('header: character length past the end', async () => fragment(await pack(Uint8Array.from([20, 0x6c, 0x75]))), /cut short: it ends in the middle of the character name/);
H('character length padded', { character: { raw: [0x84, 0x00, 0x6c, 0x75, 0x78, 0x6f] } }, /padded form/);
H('name too long', { name: 'n'.repeat(81) }, /take name is 81 characters long \(at most 80\)/);
H('name of 81 emoji', { name: '🤸'.repeat(81) }, /take name is 81 characters long|length of the take name/);
H('name with NUL', { name: 'a\u0000b' }, /take name .* contains a control character/);
H('name with a line break', { name: 'a\nb' }, /control character/);
H('name with ESC', { name: '\u001b[31mred' }, /control character/);
H('name with a bidi override', { name: 'abc\u202Egnp.exe' }, /control character/);
H('name with an isolate', { name: 'x\u2066y' }, /control character/);
H('name with C1 control', { name: 'x\u0085y' }, /control character/);
H('name of a lone surrogate (CESU)', { name: { raw: [3, 0xed, 0xa0, 0x80] } }, /take name is not valid UTF-8/);
H('name overlong NUL', { name: { raw: [2, 0xc0, 0x80] } }, /not valid UTF-8/);
H('name length 2^31', { name: { raw: [0x80, 0x80, 0x80, 0x80, 0x08] } }, /length of the take name is 2147483648/);
for (const [what, g] of [
  ['NaN', NaN],
  ['+Infinity', Infinity],
  ['-Infinity', -Infinity],
  ['0', 0],
  ['-0', -0],
  ['-1', -1],
  ['just under 0.1', 0.09999999999999999],
  ['just over 4', 4.000000000000001],
  ['1e308', 1e308],
  ['-1e308', -1e308],
  ['the smallest subnormal', 5e-324],
  ['2^53', 2 ** 53],
] as const) {
  H(`gain scale ${what}`, { gain: g }, /gain scale is .*outside \[0.1, 4\]/);
}
H('flags 16', { flags: 16 }, /flags byte is 16; format 1 uses only the lowest four bits/);
H('flags 4 without a world id after it', { flags: 4 }, /world/);
H('flags 8 without a character after it', { flags: 8 }, /character "luxo" it carries/);
H('flags 2 without a challenge id after it', { flags: 2 }, /challenge/);
H('flags 255', { flags: 255 }, /flags byte is 255/);
H('no mappings', { mappings: mappings([]) }, /lists no mappings/);
H('17 mappings', { mappings: mappings([['hop', 0]], 17) }, /number of mappings is 17, more than the largest allowed, 16/);
H('2^31 mappings', { mappings: varint(2 ** 31) }, /number of mappings is 2147483648/);
H('2^32 - 1 mappings', { mappings: varint(2 ** 32 - 1) }, /number of mappings is 4294967295/);
H('mapping count overlong', { mappings: [0xff, 0xff, 0xff, 0xff, 0xff, 0x01] }, /longer than any number/);
H('mapping count says 3, has 1', { mappings: mappings([['hop', 0]], 3) }, /a mapping with an empty name/);
H('mapping name empty', { mappings: mappings([['', 0]]) }, /a mapping with an empty name/);
H('mapping name __proto__', { mappings: mappings([['__proto__', 0]]) }, /mapping name "__proto__" is not allowed/);
H('mapping name constructor', { mappings: mappings([['constructor', 0]]) }, /mapping name "constructor" is not allowed/);
H('mapping name prototype', { mappings: mappings([['prototype', 0]]) }, /mapping name "prototype" is not allowed/);
H('mapping name __defineGetter__', { mappings: mappings([['__defineGetter__', 0]]) }, /not allowed/);
H('mapping name with NUL', { mappings: mappings([['hop\u0000', 0]]) }, /control character/);
H('mapping name padded with spaces', { mappings: mappings([[' hop', 0]]) }, /starts or ends with a space/);
H('mapping name 49 characters', { mappings: mappings([['m'.repeat(49), 0]]) }, /49 characters long \(at most 48\)/);
H('mapping name invalid UTF-8', { mappings: mappings([[{ raw: [1, 0xff] }, 0]]) }, /name of mapping 0 is not valid UTF-8/);
H('mapping listed twice', { mappings: mappings([['hop', 0], ['hop', 0]]) }, /"hop" is listed twice/);
H('mapping kind 2', { mappings: mappings([['hop', 2]]) }, /unknown kind 2/);
H('mapping kind 255', { mappings: mappings([['hop', 255]]) }, /unknown kind 255/);
const C = (name: string, json: string, pattern: RegExp) =>
  H(`custom mapping: ${name}`, { mappings: mappings([['hop', 0], ['c', 1, json]]) }, pattern);
C('not JSON', 'not json', /custom mapping "c" is not valid JSON/);
C('cut JSON', '{"name":"c",', /not valid JSON/);
C('an array', '[{"name":"c"}]', /not a JSON object/);
C('a string', '"c"', /not a JSON object/);
C('null', 'null', /not a JSON object/);
C('a number', '1e999', /not a JSON object/);
C('__proto__ at the top', '{"name":"c","__proto__":{"polluted":true}}', /contains the key "__proto__"/);
C('__proto__ nested', '{"name":"c","poses":{"a":{"__proto__":{"polluted":true}}}}', /contains the key "__proto__"/);
C('__proto__ in an array', '{"name":"c","list":[1,{"__proto__":[]}]}', /contains the key "__proto__"/);
C('__proto__ escaped', '{"name":"c","\\u005f_proto__":{"polluted":true}}', /contains the key "__proto__"/);
C('constructor key', '{"name":"c","constructor":{"prototype":{"polluted":true}}}', /contains the key "constructor"/);
C('prototype key', '{"name":"c","x":{"prototype":1}}', /contains the key "prototype"/);
C('nested 10 000 deep', `{"name":"c","x":${'['.repeat(10000)}${']'.repeat(10000)}}`, /nests deeper than 16 levels/);
C('nested 17 deep', `{"name":"c","x":${'{"a":'.repeat(16)}1${'}'.repeat(16)}}`, /nests deeper than 16 levels/);
C('unbalanced brackets', `{"name":"c","x":${'['.repeat(20)}`, /nests deeper|not valid JSON/);
C('names another mapping', '{"name":"d"}', /names itself "d"/);
C('has no name', '{"nu":2}', /has no "name" string/);
C('a numeric name', '{"name":1}', /has no "name" string/);
C('too big', `{"name":"c","pad":"${'x'.repeat(LIMITS.customBytes)}"}`, /length of the custom mapping "c" is \d+, more than the largest allowed, 65536/);
C('invalid UTF-8', { raw: [3, 0x7b, 0xff, 0x7d] } as unknown as string, /custom mapping "c" is not valid UTF-8/);
H('custom mapping JSON missing', { mappings: mappings([['c', 1]]) }, /cut short|not valid|length of the custom/);
H('start mapping past the list', { startMapping: 1 }, /start mapping is 1, more than the largest allowed, 0/);
H('start mapping 2^32 - 1', { startMapping: 2 ** 32 - 1 }, /start mapping is 4294967295/);
H('end step over ten minutes', { endStep: LIMITS.steps + 1, markOut: 0 }, /end step is 144001, more than the largest allowed, 144000/);
H('end step 2^32 - 1', { endStep: 2 ** 32 - 1 }, /end step is 4294967295/);
H('in mark after the end', { markIn: 101 }, /in mark is 101, more than the largest allowed, 100/);
H('out mark after the end', { markOut: 101 }, /out mark is 101, more than the largest allowed, 100/);
H('in mark after the out mark', { markIn: 60, markOut: 50 }, /in mark \(60\) is after the out mark \(50\)/);
H('hash cut short', { hash: [1, 2, 3], gridU: 0x10, gridV: 0x10 }, /number of events is \d+, more than the largest allowed/);
H('u grid 0', { gridU: 0 }, /input grid is 0/);
H('v grid 0', { gridV: 0 }, /input grid is 0/);
H('u grid 65536', { gridU: 65536 }, /u input grid is 65536, more than the largest allowed, 65535/);
H('v grid 2^32 - 1', { gridV: 2 ** 32 - 1 }, /v input grid is 4294967295/);

// ---------- the events ----------

const E = (name: string, e: Partial<Events>, pattern: RegExp, h: Partial<Header> = {}) => add(`events: ${name}`, () => body(h, e), pattern);
E('count 2^31', { count: 2 ** 31 }, /number of events is 2147483648, more than the largest allowed/);
E('count past the data', { count: 500 }, /number of events is 500, more than the largest allowed/);
E('count one more than there are', { count: 6 }, /cut short: it ends in the middle of/);
E('count one fewer', { count: 4 }, /gain scale is 0, outside/);
E('count over the limit', { count: LIMITS.events + 1 }, /number of events is 1000001/);
E('unknown code 6', { heads: [6, ...baseEvents.heads.slice(1)] }, /event 0 has the unknown code 6/);
E('unknown code 7', { heads: [...baseEvents.heads.slice(0, 4), 10 * 8 + 7] }, /event 4 has the unknown code 7/);
E('a step past the end', { heads: [...baseEvents.heads.slice(0, 4), 100 * 8 + 2] }, /event 4 is at step 130, after the end step 100/);
E('a step delta of 2^32 − 1', { heads: [2 ** 32 - 1, ...baseEvents.heads.slice(1)] }, /head of event 0 is 4294967295, more than the largest allowed/);
E('a head padded', { count: 1, heads: [], u: [], v: [], corrections: [], mappings: [], gains: [], tail: [0x80, 0x00] }, /head of event 0 is written in a padded form/);
E('a head over five bytes', { count: 1, heads: [], u: [], v: [], corrections: [], mappings: [], gains: [], tail: [0xff, 0xff, 0xff, 0xff, 0xff, 0x0f] }, /head of event 0 is longer than any number/);
E('a mapping index past the list', { mappings: [1] }, /mapping of event 4 is 1, more than the largest allowed, 0/);
E('a mapping index of 2^32 − 1', { mappings: [2 ** 32 - 1] }, /mapping of event 4 is 4294967295/);
E('u off its grid', { u: [200, 401] }, /input 1's u is off its grid \(-1 of 65535\)/);
E('u below zero', { u: [201, 200] }, /input 0's u is off its grid \(-101 of 65535\)/);
E('v residual too big', { v: [400, 4 * INPUT_SCALE + 1] }, /the v of input 1 is 262141, more than the largest allowed, 262140/);
E('u on a grid of 10 past 10', { u: [22, 0] }, /input 0's u is off its grid \(11 of 10\)/, { gridU: 10 });
E('a correction past 1', { corrections: [2 * 65535, 0, 0, 0] }, /the u correction of input 0 is 131070, more than the largest allowed, 131069|input 0's u is .* outside \[0, 1\]/);
E('a correction below 0', { corrections: [0, 0, 0, 801] }, /input 1's v is -1\/65535, outside \[0, 1\]/);
E('a correction on a coarse grid, past 1', { u: [2, 0], corrections: [0, 0, 80000, 0] }, /input 1's u is 105535\/65535, outside \[0, 1\]/, { gridU: 2 });
for (const [what, g] of [
  ['NaN', NaN],
  ['Infinity', Infinity],
  ['-Infinity', -Infinity],
  ['0', 0],
  ['5', 5],
  ['-2', -2],
  ['1e300', 1e300],
] as const) {
  E(`gain event ${what}`, { gains: [g] }, /event 2's gain scale is .*outside \[0.1, 4\]/);
}
E('gain value cut short', { gains: [], tail: [0, 0, 0, 0] }, /cut short.*gain scale of event 2/);
E('input column cut short', { u: [200], v: [], corrections: [], mappings: [], gains: [] }, /cut short|padded|more than/);
E('no event data at all', { heads: [], u: [], v: [], corrections: [], mappings: [], gains: [] }, /cut short.*head of event 0|more than the largest/);
E('one trailing byte', { tail: [0] }, /1 unexpected byte after the last event/);
E('a kilobyte of trailing bytes', { tail: new Uint8Array(1024).fill(0x41) }, /1024 unexpected bytes after the last event/);
E('a second recording appended', { tail: concat(header(), events()) }, /unexpected bytes after the last event/);
E('an empty character name', {}, /character name is empty/, { character: { raw: [0] } });

// ---------- the suite ----------

const before = Object.getOwnPropertyNames(Object.prototype).sort();

describe(`hostile links (${cases.length} cases)`, () => {
  test('there are at least 200 cases', () => {
    expect(cases.length).toBeGreaterThanOrEqual(200);
    expect(new Set(cases.map((c) => c[0])).size).toBe(cases.length);
  });
  test.each(cases)('%s', async (_, link, pattern) => {
    await refused(link, pattern);
  }, 15_000);
});

describe('prototype pollution', () => {
  test('a take named __proto__ is only a name', async () => {
    const rec = await fromFragment(fragment(await encode({ ...base, name: '__proto__' })));
    expect(rec.name).toBe('__proto__');
    expect(Object.getPrototypeOf(rec)).toBe(Object.prototype);
    expect(Object.keys(rec)).toContain('name');
    expect(({} as Record<string, unknown>).polluted).toBeUndefined();
  });
  test('a custom mapping whose JSON is clean round-trips as the same text', async () => {
    const custom = '{"name":"c","note":"__proto__ in a value is fine","nu":2}';
    const rec = await fromFragment(fragment(await encode({ ...base, mappings: [{ name: 'hop' }, { name: 'c', custom }] })));
    expect(rec.mappings[1]).toStrictEqual({ name: 'c', custom });
  });
});

afterAll(() => {
  // nothing above may have reached Object.prototype
  expect(Object.getOwnPropertyNames(Object.prototype).sort()).toEqual(before);
  expect(({} as Record<string, unknown>).polluted).toBeUndefined();
});
