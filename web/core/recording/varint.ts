// Byte-level writing and bounds-checked reading: LEB128 varints, zigzag, little-endian fixed
// widths and length-prefixed UTF-8. The Reader never reads past its end and never returns a
// value its caller did not bound; every failure is a RecordingError naming what was being read.
import { RecordingError } from './model';

/** Signed → unsigned so that small magnitudes stay small: 0, -1, 1, -2 … → 0, 1, 2, 3 … */
export function zigzag(n: number): number {
  return n >= 0 ? 2 * n : -2 * n - 1;
}

export function unzigzag(z: number): number {
  return z % 2 === 0 ? z / 2 : -(z + 1) / 2;
}

const utf8 = new TextEncoder();

export class Writer {
  private buf = new Uint8Array(256);
  private view = new DataView(this.buf.buffer);
  length = 0;

  private room(n: number): void {
    if (this.length + n <= this.buf.length) return;
    let size = this.buf.length * 2;
    while (size < this.length + n) size *= 2;
    const next = new Uint8Array(size);
    next.set(this.buf.subarray(0, this.length));
    this.buf = next;
    this.view = new DataView(next.buffer);
  }

  u8(x: number): void {
    this.room(1);
    this.buf[this.length++] = x;
  }

  u16(x: number): void {
    this.room(2);
    this.view.setUint16(this.length, x, true);
    this.length += 2;
  }

  f64(x: number): void {
    this.room(8);
    this.view.setFloat64(this.length, x, true);
    this.length += 8;
  }

  /** Unsigned LEB128 of an integer in [0, 2^32): 7 bits a byte, low bits first. */
  varint(x: number): void {
    this.room(5);
    while (x >= 0x80) {
      this.buf[this.length++] = (x % 0x80) | 0x80;
      x = Math.floor(x / 0x80);
    }
    this.buf[this.length++] = x;
  }

  bytes(b: Uint8Array): void {
    this.room(b.length);
    this.buf.set(b, this.length);
    this.length += b.length;
  }

  string(s: string): void {
    const b = utf8.encode(s);
    this.varint(b.length);
    this.bytes(b);
  }

  finish(): Uint8Array {
    return this.buf.slice(0, this.length);
  }
}

// fatal: invalid UTF-8 (a lone surrogate, an overlong form) is an error, not U+FFFD
const strictUtf8 = new TextDecoder('utf-8', { fatal: true, ignoreBOM: true });

export class Reader {
  pos = 0;
  private readonly view: DataView;

  constructor(private readonly buf: Uint8Array) {
    this.view = new DataView(buf.buffer, buf.byteOffset, buf.byteLength);
  }

  get remaining(): number {
    return this.buf.length - this.pos;
  }

  private need(n: number, what: string): void {
    if (this.remaining < n) throw new RecordingError('damaged', `The recording is cut short: it ends in the middle of ${what}.`);
  }

  u8(what: string): number {
    this.need(1, what);
    return this.buf[this.pos++];
  }

  u16(what: string): number {
    this.need(2, what);
    const x = this.view.getUint16(this.pos, true);
    this.pos += 2;
    return x;
  }

  /** Any f64, NaN and infinities included: the caller range-checks. */
  f64(what: string): number {
    this.need(8, what);
    const x = this.view.getFloat64(this.pos, true);
    this.pos += 8;
    return x;
  }

  /**
   * A canonical varint (shortest form, at most 5 bytes) ≤ max. Non-canonical forms are refused
   * so that one recording has one encoding.
   */
  varint(max: number, what: string): number {
    let x = 0;
    let scale = 1;
    for (let i = 0; i < 5; i++) {
      const b = this.u8(what);
      x += (b & 0x7f) * scale;
      if (b < 0x80) {
        if (b === 0 && i > 0) throw new RecordingError('field', `${capital(what)} is written in a padded form that Glimpse never writes.`);
        if (x > max) throw new RecordingError('field', `${capital(what)} is ${x}, more than the largest allowed, ${max}.`);
        return x;
      }
      scale *= 0x80;
    }
    throw new RecordingError('field', `${capital(what)} is longer than any number Glimpse writes.`);
  }

  bytes(n: number, what: string): Uint8Array {
    this.need(n, what);
    const b = this.buf.subarray(this.pos, this.pos + n);
    this.pos += n;
    return b;
  }

  /** Length-prefixed UTF-8, at most maxBytes bytes. */
  string(maxBytes: number, what: string): string {
    const n = this.varint(maxBytes, `the length of ${what}`);
    const b = this.bytes(n, what);
    try {
      return strictUtf8.decode(b);
    } catch {
      throw new RecordingError('field', `${capital(what)} is not valid UTF-8 text.`);
    }
  }

  end(what: string): void {
    if (this.remaining !== 0) throw new RecordingError('damaged', `The recording has ${this.remaining} unexpected byte${this.remaining === 1 ? '' : 's'} after ${what}.`);
  }
}

export function capital(s: string): string {
  return s.charAt(0).toUpperCase() + s.slice(1);
}
