// The recording format without physics: quantisation, varints, base64url, the input lattice,
// capped inflation, and encode/decode round trips (examples and fast-check properties).
import { describe, expect, test } from 'vitest';
import fc from 'fast-check';
import { deflateRawSync } from 'node:zlib';
import {
  FORMAT_VERSION,
  INPUT_SCALE,
  LIMITS,
  RecordingError,
  checkRecording,
  inputIndex,
  quantise,
  quantiseIndex,
  takeNameProblem,
  mappingNameProblem,
  customMappingProblem,
  type RecEvent,
  type Recording,
} from '../web/core/recording/model';
import { Reader, Writer, unzigzag, zigzag } from '../web/core/recording/varint';
import { decode, encode, inputGrid, lattice, pack, readBody, unpack, writeBody } from '../web/core/recording/codec';
import { deflateRaw, inflateRaw } from '../web/core/recording/deflate';
import { fromBase64url, fromFragment, recordingParam, toBase64url, toFragment } from '../web/core/recording/link';
import { mulberry32 } from '../web/core/recording/random';

const k = (x: number) => x / INPUT_SCALE;

/** A recording with every kind of event and field in use. */
function sample(): Recording {
  return {
    version: FORMAT_VERSION,
    character: 'biped',
    name: 'Cossack → squat, mirrored ✓',
    gainScale: 1.25,
    mappings: [{ name: 'squat' }, { name: 'cossack' }, { name: 'wide', custom: '{"name":"wide","nu":2,"nv":2,"posesDeg":[[[0],[1]],[[2],[3]]]}' }],
    startMapping: 1,
    startMirror: true,
    startInput: { u: k(32768), v: k(65535) },
    events: [
      { step: 0, kind: 'input', u: k(100), v: k(0), auto: false },
      { step: 0, kind: 'mapping', index: 0 },
      { step: 4, kind: 'input', u: k(65535), v: k(12345), auto: true },
      { step: 4, kind: 'mirror', on: false },
      { step: 9, kind: 'gain', scale: 0.1 },
      { step: 9, kind: 'gain', scale: 4 },
      { step: 300, kind: 'mirror', on: true },
      { step: 300, kind: 'mapping', index: 2 },
      { step: 1000, kind: 'input', u: k(1), v: k(65534), auto: false },
    ],
    endStep: 1000,
    marks: { in: 4, out: 900 },
    finalHash: '0123456789abcdef',
  };
}

describe('quantise', () => {
  test('maps [0, 1] onto k / 65535, clamping outside, and is idempotent', () => {
    expect(quantise(0)).toBe(0);
    expect(quantise(1)).toBe(1);
    expect(quantise(-3)).toBe(0);
    expect(quantise(7)).toBe(1);
    expect(quantise(0.5)).toBe(32768 / 65535);
    expect(quantiseIndex(0.5)).toBe(32768);
    fc.assert(
      fc.property(fc.double({ min: -2, max: 3, noNaN: true }), (x) => {
        const q = quantise(x);
        const i = inputIndex(q);
        return i >= 0 && i === quantiseIndex(x) && quantise(q) === q && Math.abs(q - Math.min(Math.max(x, 0), 1)) <= 0.5 / INPUT_SCALE + 1e-15;
      }),
    );
  });
  test('refuses what the physics would refuse', () => {
    expect(() => quantise(NaN)).toThrow(RangeError);
    expect(() => quantise(Infinity)).toThrow(RangeError);
  });
  test('inputIndex recognises exactly the quantised values', () => {
    expect(inputIndex(0.5)).toBe(-1);
    expect(inputIndex(k(12345))).toBe(12345);
    expect(inputIndex(k(12345) + 1e-12)).toBe(-1);
    expect(inputIndex(-k(1))).toBe(-1);
    expect(inputIndex(NaN)).toBe(-1);
  });
});

describe('varints and the reader', () => {
  test('zigzag is a bijection on the residual range', () => {
    let wrong = 0;
    for (let n = -300000; n <= 300000; n++) if (unzigzag(zigzag(n)) !== n || zigzag(n) < 0) wrong++;
    expect(wrong).toBe(0);
    expect([0, -1, 1, -2, 2].map(zigzag)).toEqual([0, 1, 2, 3, 4]);
  });
  test('varints round-trip, shortest form, up to 2^32 - 1', () => {
    const xs = [0, 1, 127, 128, 255, 16383, 16384, 2 ** 21, 2 ** 28 - 1, 2 ** 28, 2 ** 32 - 1];
    const w = new Writer();
    for (const x of xs) w.varint(x);
    const bytes = w.finish();
    expect(bytes.length).toBe(1 + 1 + 1 + 2 + 2 + 2 + 3 + 4 + 4 + 5 + 5);
    const r = new Reader(bytes);
    for (const x of xs) expect(r.varint(2 ** 32 - 1, 'x')).toBe(x);
    r.end('the numbers');
  });
  test('the reader refuses padded, over-long, over-bound and cut varints', () => {
    const read = (b: number[], max = 1000) => () => new Reader(new Uint8Array(b)).varint(max, 'the count');
    expect(read([0x80, 0x00])).toThrow(/padded form/);
    expect(read([0xff, 0xff, 0xff, 0xff, 0xff, 0x01], 2 ** 32)).toThrow(/longer than any number/);
    expect(read([0xe9, 0x07])).toThrow(/The count is 1001, more than the largest allowed, 1000/);
    expect(read([0x80])).toThrow(/cut short.*the count/);
    expect(read([])).toThrow(RecordingError);
  });
  test('strings are length-prefixed strict UTF-8', () => {
    const w = new Writer();
    w.string('ça ✓ 🤸');
    const r = new Reader(w.finish());
    expect(r.string(100, 'the name')).toBe('ça ✓ 🤸');
    expect(() => new Reader(new Uint8Array([2, 0xc0, 0x80])).string(10, 'the name')).toThrow(/The name is not valid UTF-8/);
    expect(() => new Reader(new Uint8Array([3, 0xed, 0xa0, 0x80])).string(10, 'the name')).toThrow(/not valid UTF-8/);
    expect(() => new Reader(new Uint8Array([11, 0x41])).string(10, 'the name')).toThrow(/length of the name is 11/);
  });
  test('f64 reads NaN and infinities as they are, for the caller to refuse', () => {
    const w = new Writer();
    for (const x of [NaN, Infinity, -Infinity, -0, 5e-324]) w.f64(x);
    const r = new Reader(w.finish());
    expect([1, 2, 3, 4, 5].map(() => r.f64('x'))).toEqual([NaN, Infinity, -Infinity, -0, 5e-324]);
  });
});

describe('base64url', () => {
  test('matches Node\'s base64url for every length, and round-trips', () => {
    const r = mulberry32(7);
    for (let n = 0; n < 70; n++) {
      const b = Uint8Array.from({ length: n }, () => Math.floor(r() * 256));
      const text = toBase64url(b);
      expect(text).toBe(Buffer.from(b).toString('base64url'));
      expect(fromBase64url(text)).toEqual(b);
    }
  });
  test('is strict: padding, foreign letters, impossible lengths and dirty last letters are refused', () => {
    expect(() => fromBase64url('QUJD=')).toThrow(/'=' \(padding\) at position 5/);
    expect(() => fromBase64url('QU+D')).toThrow(/'\+' at position 3/);
    expect(() => fromBase64url('QU D')).toThrow(/a space at position 3/);
    expect(() => fromBase64url('QUJDR')).toThrow(/5 letters long/);
    // "QR" and "QQ" both carry the byte 0x41 if the low 4 bits are ignored
    expect(fromBase64url('QQ')).toEqual(new Uint8Array([0x41]));
    expect(() => fromBase64url('QR')).toThrow(/last letter/);
    expect(fromBase64url('QUI')).toEqual(new Uint8Array([0x41, 0x42]));
    expect(() => fromBase64url('QUJ')).toThrow(/last letter/);
  });
  test('finds the r parameter among others', () => {
    expect(recordingParam('#r=abc')).toBe('abc');
    expect(recordingParam('r=abc')).toBe('abc');
    expect(recordingParam('#t=5&r=abc&x')).toBe('abc');
    expect(() => recordingParam('#t=5')).toThrow(/no recording/);
    expect(() => recordingParam('#r=a&r=b')).toThrow(/twice/);
  });
});

describe('the input lattice', () => {
  const pixels = (width: number, dpr: number, n = 200) => {
    const r = mulberry32(width);
    return Array.from({ length: n }, () => quantiseIndex(Math.round(r() * width * dpr) / dpr / width));
  };
  test('finds the device-pixel width behind u = px / width', () => {
    expect(inputGrid(pixels(1280, 1))).toBe(1280);
    expect(inputGrid(pixels(1280, 2))).toBe(2560);
    expect(inputGrid(pixels(777, 1))).toBe(777);
    expect(inputGrid(pixels(1001, 1.25))).toBe(5005);
    // v = 1 − y / height lies on the same lattice, reflected
    const r = mulberry32(3);
    expect(inputGrid(Array.from({ length: 100 }, () => quantiseIndex(1 - Math.round(r() * 720) / 720)))).toBe(720);
  });
  test('falls back to the identity for unstructured input or too little of it', () => {
    const r = mulberry32(5);
    expect(inputGrid(Array.from({ length: 500 }, () => Math.floor(r() * 65536)))).toBe(INPUT_SCALE);
    expect(inputGrid([1, 2, 3])).toBe(INPUT_SCALE);
    expect(inputGrid([0, 65535, 0, 65535, 0, 65535, 0, 65535, 0, 65535])).toBe(INPUT_SCALE);
  });
  test('lattice(i, n) is exact rounding and the identity at n = 65535', () => {
    for (let i = 0; i <= 65535; i += 97) expect(lattice(i, INPUT_SCALE)).toBe(i);
    for (const n of [1, 2, 3, 720, 1280, 16384]) {
      for (let i = 0; i <= n; i += Math.max(1, n >> 6)) {
        const exact = (i * INPUT_SCALE) / n;
        expect(lattice(i, n)).toBe(Math.floor(exact + 0.5));
      }
      expect(lattice(n, n)).toBe(INPUT_SCALE);
    }
  });
});

describe('capped inflation', () => {
  test('round-trips and stops at the cap', async () => {
    const data = new TextEncoder().encode('the lamp hops '.repeat(1000));
    const z = await deflateRaw(data);
    expect(await inflateRaw(z, data.length)).toEqual(data);
    await expect(inflateRaw(z, data.length - 1)).rejects.toThrow(/more than 13999 bytes/);
  });
  test('agrees with zlib', async () => {
    const data = Uint8Array.from({ length: 5000 }, (_, i) => (i * 7) % 13);
    expect(await inflateRaw(new Uint8Array(deflateRawSync(data)), 5000)).toEqual(data);
    expect(new Uint8Array(await inflateRaw(await deflateRaw(data), 5000))).toEqual(data);
  });
});

describe('encode / decode', () => {
  test('a recording with every kind of event round-trips exactly', async () => {
    const rec = sample();
    const back = await decode(await encode(rec));
    expect(back).toStrictEqual(rec);
    expect(Object.getPrototypeOf(back)).toBe(Object.prototype);
    expect(await fromFragment(await toFragment(rec))).toStrictEqual(rec);
  });
  test('the body is canonical: re-encoding a decoded body gives the same bytes', async () => {
    const body = writeBody(sample());
    expect(writeBody(readBody(body))).toEqual(body);
    expect(await unpack(await pack(body))).toEqual(body);
  });
  test('the container starts "GL", version 1', async () => {
    const bytes = await encode(sample());
    expect([...bytes.subarray(0, 3)]).toEqual([0x47, 0x4c, 1]);
    expect((await toFragment(sample())).startsWith('#r=R0wB')).toBe(true);
  });
  test('refuses to encode what it could not decode', async () => {
    const bad = (patch: Partial<Recording>, pattern: RegExp) => expect(() => writeBody({ ...sample(), ...patch })).toThrow(pattern);
    bad({ startInput: { u: 0.5, v: 1 } }, /start input .* not quantised/);
    bad({ events: [{ step: 0, kind: 'input', u: 0.1, v: 0, auto: false }] }, /not quantised/);
    bad({ events: [{ step: 5, kind: 'mirror', on: true }, { step: 4, kind: 'mirror', on: false }] }, /comes before/);
    bad({ events: [{ step: 1001, kind: 'mirror', on: true }] }, /step is 1001, not a whole number in \[0, 1000\]/);
    bad({ events: [{ step: 1, kind: 'mapping', index: 3 }] }, /lists 3 mappings/);
    bad({ gainScale: 4.5 }, /gain scale is 4.5/);
    bad({ name: 'x'.repeat(81) }, /81 characters/);
    bad({ finalHash: 'ABCDEF0123456789' }, /16 lowercase hex/);
    bad({ marks: { in: 5, out: 4 } }, /in mark \(5\) is after the out mark \(4\)/);
    bad({ mappings: [{ name: 'squat' }, { name: 'squat' }] }, /listed twice/);
    expect(() => writeBody({ ...sample(), startInput: { u: 0.5, v: 1 } })).toThrow(RecordingError);
  });
  test('names: any script, no controls; mapping names avoid object built-ins', () => {
    expect(takeNameProblem('二段ジャンプ 🤸 Ünïcødé')).toBeNull();
    expect(takeNameProblem('a\u0007b')).toMatch(/control character/);
    expect(takeNameProblem('evil\u202Eexe.txt')).toMatch(/control character/);
    expect(mappingNameProblem('squat')).toBeNull();
    expect(mappingNameProblem('__proto__')).toMatch(/not allowed/);
    expect(mappingNameProblem('hasOwnProperty')).toMatch(/not allowed/);
    expect(customMappingProblem('{"name":"a","x":{"__proto__":{"p":1}}}', 'a')).toMatch(/"__proto__"/);
    expect(customMappingProblem('{"name":"a","x":[1,{"b":2}]}', 'a')).toBeNull();
  });
  test('the 60 s size target is met by a mouse-like input stream (without physics)', async () => {
    // the physics does not change the size; the full measurement with the real Sim is in recording-replay
    const r = mulberry32(11);
    const events: RecEvent[] = [];
    let x = 640;
    let y = 360;
    let vx = 0;
    let vy = 0;
    for (let f = 0; f < 3600; f++) {
      vx = 0.95 * vx + 0.8 * (r() - 0.5);
      vy = 0.95 * vy + 0.8 * (r() - 0.5);
      x = Math.min(Math.max(x + vx, 0), 1280);
      y = Math.min(Math.max(y + vy, 0), 720);
      events.push({ step: 4 * f, kind: 'input', u: quantise(Math.round(x) / 1280), v: quantise(1 - Math.round(y) / 720), auto: false });
    }
    const rec: Recording = { ...sample(), events, endStep: 14400, marks: { in: 0, out: 14400 } };
    const link = await toFragment(rec);
    expect(link.length).toBeLessThanOrEqual(8192);
    expect(await fromFragment(link)).toStrictEqual(rec);
  });
});

// ---------- properties ----------

const hex16 = fc.stringMatching(/^[0-9a-f]{16}$/);
const characterName = fc.stringMatching(/^[a-z][a-z0-9_-]{0,31}$/).filter((s) => !(s in Object.prototype));
const takeName = fc.string({ unit: 'grapheme', maxLength: 80 }).filter((s) => takeNameProblem(s) === null);
const mappingName = fc.string({ unit: 'grapheme', minLength: 1, maxLength: 48 }).filter((s) => mappingNameProblem(s) === null);
const customJson = (name: string) =>
  fc.json({ maxDepth: 4 }).map((j) => `{"name":${JSON.stringify(name)},"data":${j}}`).filter((j) => customMappingProblem(j, name) === null);
const mappingRef = mappingName.chain((name) => fc.oneof({ arbitrary: fc.constant({ name }), weight: 4 }, { arbitrary: customJson(name).map((custom) => ({ name, custom })), weight: 1 }));

/** k on a lattice n (with occasional corrections) or anywhere, so both coding paths run */
const inputK = (n: number) =>
  fc.oneof(
    { arbitrary: fc.integer({ min: 0, max: n }).map((i) => lattice(i, n)), weight: 30 },
    { arbitrary: fc.integer({ min: 0, max: n }).chain((i) => fc.integer({ min: -2, max: 2 }).map((c) => Math.min(Math.max(lattice(i, n) + c, 0), INPUT_SCALE))), weight: 1 },
    { arbitrary: fc.integer({ min: 0, max: INPUT_SCALE }), weight: 1 },
  );

const recording: fc.Arbitrary<Recording> = fc
  .record({
    character: characterName,
    name: takeName,
    gainScale: fc.double({ min: 0.1, max: 4, noNaN: true }),
    mappings: fc.uniqueArray(mappingRef, { minLength: 1, maxLength: 16, selector: (m) => m.name }),
    startMirror: fc.boolean(),
    su: fc.integer({ min: 0, max: INPUT_SCALE }),
    sv: fc.integer({ min: 0, max: INPUT_SCALE }),
    nu: fc.oneof(fc.integer({ min: 1, max: 16384 }), fc.constant(INPUT_SCALE)),
    nv: fc.oneof(fc.integer({ min: 1, max: 2000 }), fc.constant(INPUT_SCALE)),
    hash: hex16,
    tail: fc.integer({ min: 0, max: 50 }),
    a: fc.nat(),
    b: fc.nat(),
    m: fc.nat(),
  })
  .chain((h) =>
    fc
      .array(
        fc.record({
          delta: fc.oneof({ arbitrary: fc.constantFrom(0, 1, 4), weight: 8 }, { arbitrary: fc.integer({ min: 0, max: 5000 }), weight: 1 }),
          kind: fc.constantFrom('input', 'input', 'input', 'mapping', 'mirror', 'gain'),
          ku: inputK(h.nu),
          kv: inputK(h.nv),
          auto: fc.boolean(),
          index: fc.nat({ max: h.mappings.length - 1 }),
          on: fc.boolean(),
          scale: fc.double({ min: 0.1, max: 4, noNaN: true }),
        }),
        { maxLength: 400, size: 'large' },
      )
      .map((raw) => {
        let step = 0;
        const events: RecEvent[] = [];
        for (const e of raw) {
          if (step + e.delta > LIMITS.steps - 50) break;
          step += e.delta;
          if (e.kind === 'input') events.push({ step, kind: 'input', u: e.ku / INPUT_SCALE, v: e.kv / INPUT_SCALE, auto: e.auto });
          else if (e.kind === 'mapping') events.push({ step, kind: 'mapping', index: e.index });
          else if (e.kind === 'mirror') events.push({ step, kind: 'mirror', on: e.on });
          else events.push({ step, kind: 'gain', scale: e.scale });
        }
        const endStep = step + h.tail;
        const [i, o] = [h.a % (endStep + 1), h.b % (endStep + 1)].sort((x, y) => x - y);
        return {
          version: FORMAT_VERSION,
          character: h.character,
          name: h.name,
          gainScale: h.gainScale,
          mappings: h.mappings,
          startMapping: h.m % h.mappings.length,
          startMirror: h.startMirror,
          startInput: { u: h.su / INPUT_SCALE, v: h.sv / INPUT_SCALE },
          events,
          endStep,
          marks: { in: i, out: o },
          finalHash: h.hash,
        } satisfies Recording;
      }),
  );

describe('properties (fast-check)', () => {
  test('the generator reaches both input codings, custom mappings and long event lists', () => {
    const seen = { lattice: 0, identity: 0, custom: 0, builtin: 0, long: 0 };
    for (const rec of fc.sample(recording, { numRuns: 120, seed: 1 })) {
      const grid = inputGrid(rec.events.flatMap((e) => (e.kind === 'input' ? [inputIndex(e.u)] : [])));
      seen[grid === INPUT_SCALE ? 'identity' : 'lattice']++;
      seen[rec.mappings.some((m) => m.custom !== undefined) ? 'custom' : 'builtin']++;
      if (rec.events.length > 100) seen.long++;
    }
    for (const [what, n] of Object.entries(seen)) expect(n, what).toBeGreaterThan(12);
  });

  test('decode(encode(r)) = r, encode(decode(x)) = x, and the body bytes are canonical', async () => {
    await fc.assert(
      fc.asyncProperty(recording, async (rec) => {
        checkRecording(rec);
        const bytes = await encode(rec);
        const back = await decode(bytes);
        expect(back).toStrictEqual(rec);
        const body = await unpack(bytes);
        expect(writeBody(back)).toEqual(body);
        // and encode(decode(link)) is the link itself
        const link = await toFragment(rec);
        expect(await toFragment(await fromFragment(link))).toBe(link);
      }),
      { numRuns: 100 },
    );
  });

  test('a damaged link is a RecordingError or a valid recording, never anything else', async () => {
    await fc.assert(
      fc.asyncProperty(
        recording,
        fc.array(fc.record({ at: fc.nat(), op: fc.constantFrom('flip', 'delete', 'insert', 'set'), bit: fc.nat({ max: 7 }), byte: fc.nat({ max: 255 }) }), { minLength: 1, maxLength: 4 }),
        async (rec, edits) => {
          const bytes = [...(await encode(rec))];
          for (const e of edits) {
            const at = e.at % (bytes.length + 1);
            if (e.op === 'flip' && at < bytes.length) bytes[at] ^= 1 << e.bit;
            else if (e.op === 'delete') bytes.splice(at, 1);
            else if (e.op === 'insert') bytes.splice(at, 0, e.byte);
            else if (at < bytes.length) bytes[at] = e.byte;
          }
          try {
            const back = await decode(new Uint8Array(bytes));
            checkRecording(back, 'field');
          } catch (e) {
            expect(e).toBeInstanceOf(RecordingError);
            expect((e as RecordingError).message).toMatch(/^[A-Z].{20,}[.)]$/s);
          }
        },
      ),
      { numRuns: 120 },
    );
  });

  test('any text at all is a RecordingError or a recording', async () => {
    await fc.assert(
      fc.asyncProperty(fc.oneof(fc.string(), fc.string({ unit: 'binary' }), fc.base64String().map((s) => `#r=${s}`), fc.stringMatching(/^#r=R0wB[A-Za-z0-9_-]{0,60}$/)), async (text) => {
        try {
          await fromFragment(text);
        } catch (e) {
          expect(e).toBeInstanceOf(RecordingError);
        }
      }),
      { numRuns: 300 },
    );
  });
});
