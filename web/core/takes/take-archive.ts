// The performer's takes kept across a reload: the finished takes and the live one as it stands,
// each as its encoded recording (the link's bytes, base64url) with its name, marks and lineage, in
// one localStorage entry. Writing is asynchronous (encoding compresses) and coalesced: only the
// newest state is written, and a take already encoded is not encoded again. Reading is defensive:
// an entry that is not a take is left out with a message and the rest load. No DOM.
import { decode, encode, fromBase64url, RecordingError, toBase64url, type Recording } from '../recording';
import type { KeyValueStore } from '../preferences';
import { worthKeeping, type FinishedTake } from './takes';
import { messageOf } from '../text';

export const TAKES_KEY = 'glimpse.takes.v1';

/** The live take is written at most this often while it grows (ms). */
export const LIVE_EVERY_MS = 3000;

/** A finished take as stored: its recording as text. */
type StoredTake = Omit<FinishedTake, 'recording'> & {
  /** base64url of encode(recording) */
  data: string;
};

export interface LoadedTakes {
  takes: FinishedTake[];
  /** why entries were left out, for the performer */
  problems: string[];
}

const isRecord = (x: unknown): x is Record<string, unknown> => typeof x === 'object' && x !== null && !Array.isArray(x);
const isStep = (x: unknown, max: number): x is number => Number.isInteger(x) && (x as number) >= 0 && (x as number) <= max;
const isId = (x: unknown): x is number => Number.isInteger(x) && (x as number) > 0 && (x as number) < 2 ** 31;

/**
 * The takes kept in `store` (null: none). Each entry's recording goes through the codec's checks
 * (`characters`: the ones this version has); what fails is left out, each with a message.
 */
export async function loadTakes(store: KeyValueStore | null, characters: readonly string[]): Promise<LoadedTakes> {
  const problems: string[] = [];
  let text: string | null = null;
  try {
    text = store?.getItem(TAKES_KEY) ?? null;
  } catch (e) {
    problems.push(`The takes kept from before could not be read (${messageOf(e)}).`);
  }
  if (text === null) return { takes: [], problems };
  let raw: unknown;
  try {
    raw = JSON.parse(text);
  } catch {
    return { takes: [], problems: ['The takes kept from before are damaged and were left out.'] };
  }
  if (!isRecord(raw) || raw.v !== 1 || !Array.isArray(raw.takes)) return { takes: [], problems: ['The takes kept from before are in a form this version does not read; they were left out.'] };
  const takes: FinishedTake[] = [];
  for (const [i, e] of (raw.takes as unknown[]).entries()) {
    const label = isRecord(e) && typeof e.name === 'string' ? `“${e.name.slice(0, 40)}”` : `number ${i + 1}`;
    try {
      if (!isRecord(e) || !isId(e.id) || typeof e.name !== 'string' || typeof e.data !== 'string' || !isRecord(e.marks)) throw new RecordingError('invalid', 'it is not a take');
      if (takes.some((t) => t.id === e.id)) throw new RecordingError('invalid', 'its id repeats another take’s');
      const recording = await decode(fromBase64url(e.data), { characters });
      const end = recording.endStep;
      const inn = e.marks.in, out = e.marks.out;
      if (!(inn === null || isStep(inn, end)) || !(out === null || isStep(out, end))) throw new RecordingError('invalid', 'its marks lie outside it');
      const parent = e.parent === null || isId(e.parent) ? (e.parent as number | null) : null;
      const from = e.from === null || isStep(e.from, end) ? (e.from as number | null) : null;
      takes.push({ id: e.id, name: e.name, character: recording.character, marks: { in: inn, out }, parent, from, recording });
    } catch (err) {
      problems.push(`Take ${label} kept from before was left out: ${messageOf(err)}`);
    }
  }
  return { takes, problems };
}

export class TakeArchive {
  private readonly store: KeyValueStore | null;
  private readonly onProblem: (message: string) => void;
  /** encoded recordings by the Recording object they came from */
  private readonly encoded = new WeakMap<Recording, string>();
  private wanted: { finished: FinishedTake[]; live: FinishedTake | null } | null = null;
  private writing: Promise<void> | null = null;
  /** what was last asked for: the finished takes alone, and with the live one */
  private lastFinished = '';
  private lastKey = '';
  private lastLiveAt = -Infinity;
  private failed = false;

  /** `onProblem` hears once that takes cannot be kept (storage full or refused). */
  constructor(store: KeyValueStore | null, onProblem: (message: string) => void) {
    this.store = store;
    this.onProblem = onProblem;
  }

  /**
   * The takes to keep now: the finished ones, and the live one (`live()` is only asked for when
   * due: the live take is written at most every LIVE_EVERY_MS, when it changed). Cheap when
   * nothing changed; call it every frame.
   */
  update(finished: FinishedTake[], live: () => FinishedTake | null, nowMs: number): void {
    if (!this.store || this.failed) return;
    const key = finished.map((t) => `${t.id}:${t.name}:${t.marks.in}:${t.marks.out}:${t.recording.endStep}:${t.recording.finalHash}`).join('|');
    const liveDue = nowMs - this.lastLiveAt >= LIVE_EVERY_MS;
    if (key === this.lastFinished && !liveDue) return;
    this.lastFinished = key;
    const liveTake = live();
    if (liveDue) this.lastLiveAt = nowMs;
    const fullKey = `${key}#${liveTake ? `${liveTake.id}:${liveTake.name}:${liveTake.marks.in}:${liveTake.marks.out}:${liveTake.recording.endStep}:${liveTake.recording.finalHash}` : ''}`;
    if (fullKey === this.lastKey) return;
    this.lastKey = fullKey;
    this.wanted = { finished, live: liveTake };
    // started on a microtask, so `writing` is set before write() can finish and clear it
    this.writing ??= Promise.resolve().then(() => this.write());
  }

  /** Resolves when everything asked for so far is written (tests; a page need not wait). */
  async flush(): Promise<void> {
    while (this.writing) await this.writing;
  }

  private async write(): Promise<void> {
    try {
      while (this.wanted) {
        const { finished, live } = this.wanted;
        this.wanted = null;
        // the live take as a reset would keep it: a stray moment after loading is not a take
        const all = live && worthKeeping(live.recording) ? [...finished, live] : finished;
        const takes: StoredTake[] = [];
        for (const t of all) takes.push({ id: t.id, name: t.name, character: t.character, marks: t.marks, parent: t.parent, from: t.from, data: await this.data(t.recording) });
        if (this.wanted) continue;
        try {
          this.store!.setItem(TAKES_KEY, JSON.stringify({ v: 1, takes }));
        } catch (e) {
          this.failed = true;
          this.onProblem(`Your takes can no longer be kept across a reload: the browser refused to store them (${messageOf(e)}). Share or download the ones you want.`);
          return;
        }
      }
    } finally {
      this.writing = null;
    }
  }

  private async data(rec: Recording): Promise<string> {
    let d = this.encoded.get(rec);
    if (d === undefined) {
      d = toBase64url(await encode(rec));
      this.encoded.set(rec, d);
    }
    return d;
  }
}
