// The performer's takes: the live one (being recorded now) and earlier ones kept as branches —
// a re-take from a past moment keeps what it replaced, a reset keeps what came before — so any of
// them can be taken up again, shared or exported. Pure bookkeeping: the session holds the Sim and
// the Recorder of the live take; a finished take is just its Recording.
import type { Recording } from '../recording';
import { LIMITS } from '../recording';
import { showable } from '../text';

export interface Marks {
  /** step of the in mark, null: the start */
  in: number | null;
  /** step of the out mark, null: the end */
  out: number | null;
}

/** What every take has, live or finished. */
interface TakeHead {
  id: number;
  name: string;
  character: string;
  marks: Marks;
  /** the take this one was re-taken from, and at which step (null for a take from reset) */
  parent: number | null;
  from: number | null;
}

export interface TakeInfo extends TakeHead {
  /** steps recorded (for the live take: so far) */
  steps: number;
  live: boolean;
}

/**
 * A take's line in the bar's list: "● take 2 · 3.1 s", with the character named only when the
 * takes are of more than one (the status box names the one on screen, and a phone's list is
 * 96 px wide), and a re-take's moment.
 */
export function takeLabel(t: TakeInfo, all: readonly TakeInfo[], dt: number): string {
  const who = all.some((o) => o.character !== t.character) ? ` · ${t.character}` : '';
  const from = t.parent !== null && t.from !== null ? ` (re-take at ${(t.from * dt).toFixed(1)} s)` : '';
  return `${t.live ? '● ' : ''}${t.name}${who}${from}${t.live ? '' : ` · ${(t.steps * dt).toFixed(1)} s`}`;
}

/** A finished take with everything needed to keep it across a reload (takes/take-archive.ts). */
export interface FinishedTake extends TakeHead {
  recording: Recording;
}

interface Take extends TakeHead {
  /** null while live */
  recording: Recording | null;
}

/** Takes shorter than this (steps) are not kept when the performer resets: a stray R or C. */
export const KEEP_MIN_STEPS = 360;

/**
 * A take worth keeping when the performer resets or switches: at least KEEP_MIN_STEPS long (2 s;
 * shorter is a stray R) and performed, i.e. the performer moved the input after the start. A
 * reset that follows a reset, or a character tried and left, makes no take.
 */
export function worthKeeping(rec: Recording): boolean {
  return rec.endStep >= KEEP_MIN_STEPS && rec.events.some((e) => e.kind === 'input' && !e.auto && e.step > 0);
}
/** Finished takes kept; the oldest goes first. */
export const KEEP_TAKES = 16;

// a name is shown as text and carried in links: keep it within what a recording allows
export function cleanTakeName(name: string): string {
  return [...showable(name)].slice(0, LIMITS.nameChars).join('');
}

export class Takes {
  private list: Take[] = [];
  private liveId = 0;
  private nextId = 1;

  /** Starts with `earlier` finished takes (kept from before a reload), oldest first; ids are theirs. */
  constructor(earlier: readonly FinishedTake[] = []) {
    for (const t of earlier.slice(-KEEP_TAKES)) {
      if (this.find(t.id)) continue;
      this.list.push({ id: t.id, name: cleanTakeName(t.name), character: t.character, marks: { ...t.marks }, parent: t.parent, from: t.from, recording: t.recording });
      this.nextId = Math.max(this.nextId, t.id + 1);
    }
  }

  /** Starts a new live take (after a reset or a character switch); returns its id. */
  startLive(character: string, parent: number | null = null, from: number | null = null): number {
    const id = this.nextId++;
    this.list.push({ id, name: `take ${id}`, character, marks: { in: null, out: null }, parent, from, recording: null });
    this.liveId = id;
    return id;
  }

  get live(): number {
    return this.liveId;
  }

  private find(id: number): Take | undefined {
    return this.list.find((t) => t.id === id);
  }

  private liveTake(): Take {
    const t = this.find(this.liveId);
    if (!t) throw new Error('Takes: no live take');
    return t;
  }

  /**
   * The live take ends as `recording`, or is dropped when it is not worth keeping (worthKeeping;
   * `keep: 'any'` keeps anything recorded, for a take the performer left on purpose); no take is
   * live until startLive or resume. A dropped take gives its number back, so the takes kept are
   * numbered without gaps.
   */
  finishLive(recording: Recording | null, keep: 'performed' | 'any' = 'performed'): void {
    const t = this.find(this.liveId);
    if (!t) return;
    const kept = recording !== null && (keep === 'any' ? recording.endStep > 0 : worthKeeping(recording));
    if (kept) t.recording = recording;
    else {
      this.list = this.list.filter((x) => x !== t);
      if (t.id === this.nextId - 1 && t.name === `take ${t.id}`) this.nextId--;
    }
    this.liveId = 0;
    this.prune();
  }

  /**
   * A re-take from step `from`: the live take is kept as `before` (everything up to now), and a
   * new live take continues from `from`, with the marks that still make sense there.
   */
  branch(before: Recording, from: number): number {
    const old = this.liveTake();
    old.recording = before;
    const id = this.startLive(old.character, old.id, from);
    const t = this.liveTake();
    t.marks = { in: old.marks.in !== null && old.marks.in <= from ? old.marks.in : null, out: null };
    this.prune();
    return id;
  }

  /** Makes a finished take live again (the session re-drives its recording); returns it. */
  resume(id: number): Recording {
    const t = this.find(id);
    if (!t || t.recording === null) throw new Error(`Takes: no finished take ${id}`);
    const rec = t.recording;
    t.recording = null;
    this.liveId = id;
    return rec;
  }

  /** the finished take's recording, or null (live or unknown) */
  recording(id: number): Recording | null {
    return this.find(id)?.recording ?? null;
  }

  rename(name: string): void {
    this.liveTake().name = cleanTakeName(name);
  }

  get name(): string {
    return this.find(this.liveId)?.name ?? '';
  }

  get marks(): Marks {
    const m = this.find(this.liveId)?.marks;
    return m ? { ...m } : { in: null, out: null };
  }

  /** Sets a mark on the live take; a mark on the wrong side of the other clears the other. */
  mark(which: 'in' | 'out', step: number): void {
    const m = this.liveTake().marks;
    m[which] = step;
    if (m.in !== null && m.out !== null && m.in > m.out) m[which === 'in' ? 'out' : 'in'] = null;
  }

  clearMarks(): void {
    this.liveTake().marks = { in: null, out: null };
  }

  /** The finished takes, oldest first (what a reload keeps). */
  finished(): FinishedTake[] {
    return this.list
      .filter((t) => t.id !== this.liveId && t.recording !== null)
      .map((t) => ({ id: t.id, name: t.name, character: t.character, marks: { ...t.marks }, parent: t.parent, from: t.from, recording: t.recording! }));
  }

  /** The live take's id, name and lineage, with `recording` (what it is so far) as its recording. */
  liveAs(recording: Recording): FinishedTake | null {
    const t = this.find(this.liveId);
    return t ? { id: t.id, name: t.name, character: t.character, marks: { ...t.marks }, parent: t.parent, from: t.from, recording } : null;
  }

  /** Every take, oldest first; `liveSteps` is the live take's length so far. */
  info(liveSteps: number): TakeInfo[] {
    return this.list.map((t) => ({
      id: t.id,
      name: t.name,
      character: t.character,
      steps: t.recording ? t.recording.endStep : liveSteps,
      marks: { ...t.marks },
      live: t.id === this.liveId,
      parent: t.parent,
      from: t.from,
    }));
  }

  private prune(): void {
    while (this.list.filter((t) => t.id !== this.liveId).length > KEEP_TAKES) {
      const i = this.list.findIndex((t) => t.id !== this.liveId);
      this.list.splice(i, 1);
    }
  }
}
