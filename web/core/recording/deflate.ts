// deflate-raw through the platform's CompressionStream / DecompressionStream (browsers, Node ≥ 18),
// with inflation that stops at a cap: the input goes in small pieces and the output is counted
// as it comes, so a decompression bomb costs at most about cap + one piece's expansion.
import { RecordingError } from './model';

// Deflate expands at most ~1032:1, so one 1 KiB piece yields ≤ ~1 MiB before we can look.
const PIECE = 1024;

export async function deflateRaw(data: Uint8Array): Promise<Uint8Array> {
  const stream = new CompressionStream('deflate-raw');
  const writer = stream.writable.getWriter();
  const written = writer.write(data as Uint8Array<ArrayBuffer>).then(() => writer.close());
  const out = await collect(stream.readable.getReader(), Infinity);
  await written;
  return out;
}

/**
 * Inflates deflate-raw data of at most `cap` bytes. Throws RecordingError('size') as soon as the
 * output passes the cap, RecordingError('damaged') if the data is not valid deflate.
 */
export async function inflateRaw(data: Uint8Array, cap: number): Promise<Uint8Array> {
  const stream = new DecompressionStream('deflate-raw');
  const writer = stream.writable.getWriter();
  const reader = stream.readable.getReader();
  let stop = false;
  // Feeding runs alongside reading; write() resolves once a piece has been consumed, which is
  // what keeps the transform from inflating far ahead of the cap check.
  const feeding = (async () => {
    for (let i = 0; i < data.length && !stop; i += PIECE) {
      await writer.write(data.subarray(i, i + PIECE) as Uint8Array<ArrayBuffer>);
    }
    if (!stop) await writer.close();
  })();
  feeding.catch(() => undefined); // its failure surfaces through the reader
  try {
    const out = await collect(reader, cap);
    await feeding;
    return out;
  } catch (e) {
    stop = true;
    await Promise.allSettled([reader.cancel(), writer.abort()]);
    if (e instanceof RecordingError) throw e;
    const why = e instanceof Error && e.message ? ` (${e.message})` : '';
    throw new RecordingError('damaged', `The recording's compressed data is damaged${why}; the link may have been cut short or altered.`);
  }
}

async function collect(reader: ReadableStreamDefaultReader<Uint8Array>, cap: number): Promise<Uint8Array> {
  const chunks: Uint8Array[] = [];
  let total = 0;
  for (;;) {
    const { done, value } = await reader.read();
    if (done) break;
    total += value.length;
    if (total > cap) throw new RecordingError('size', `The recording inflates to more than ${cap} bytes, more than it declares; it is refused (it may be a decompression bomb).`);
    chunks.push(value);
  }
  const out = new Uint8Array(total);
  let at = 0;
  for (const c of chunks) {
    out.set(c, at);
    at += c.length;
  }
  return out;
}
