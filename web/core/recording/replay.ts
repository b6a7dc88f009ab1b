// The reference semantics of a recording, and a headless, incremental replayer for players that
// scrub and play at any speed.
//
//   fresh Sim(character) → applyStart (gain, mappings, start mapping, mirror, input)
//   for s = 0 … endStep: apply every event of step s in order; if s < endStep, step once
//   finalHash = stateHash()
//
// The app drives its main Sim through a Recorder, which applies the same calls in the same
// order, so a replay reproduces the performance to the bit.
import { RecordingError, type RecEvent, type Recording } from './model';
import type { PhysicsSim } from '../physics-port';
import { messageOf } from '../text';

/** What the replay needs of a Sim. */
export type SimLike = Pick<
  PhysicsSim,
  'character' | 'mappings' | 'mapping' | 'mirror' | 'input' | 'gainScale' | 'stepCount' | 'setMapping' | 'setMirror' | 'setInput' | 'setGainScale' | 'step' | 'stateHash' | 'snapshot' | 'restore' | 'addMapping'
>;

/** What applyStart needs: a Sim just made or reset. */
export type StartableSim = Pick<SimLike, 'character' | 'mappings' | 'stepCount' | 'setGainScale' | 'setMapping' | 'setMirror' | 'setInput' | 'addMapping'> & Partial<Pick<PhysicsSim, 'world'>>;

export type Start = Pick<Recording, 'character' | 'gainScale' | 'mappings' | 'startMapping' | 'startMirror' | 'startInput' | 'world'>;

/**
 * Puts a freshly made Sim in a recording's start state. The replayer and the live recorder both
 * start this way. Throws RecordingError if the Sim cannot play the recording.
 */
export function applyStart(sim: StartableSim, start: Start): void {
  if (sim.character !== start.character) {
    throw new RecordingError('character', `This recording is of ${JSON.stringify(start.character)}, but the simulation is of ${JSON.stringify(sim.character)}.`);
  }
  const world = start.world ?? 'flat';
  if ((sim.world ?? 'flat') !== world) {
    throw new RecordingError('world', `This recording was performed in the world ${JSON.stringify(world)}, but the simulation is in ${JSON.stringify(sim.world ?? 'flat')}.`);
  }
  if (sim.stepCount() !== 0) {
    throw new RecordingError('replay', `A replay starts from a fresh simulation; this one is at step ${sim.stepCount()}.`);
  }
  for (const m of start.mappings) {
    if (m.custom === undefined || sim.mappings().includes(m.name)) continue;
    physics(() => sim.addMapping(m.custom!), `The custom mapping ${JSON.stringify(m.name)} could not be loaded`);
  }
  const have = sim.mappings();
  for (const m of start.mappings) {
    if (!have.includes(m.name)) {
      throw new RecordingError('mapping', `This recording uses the mapping ${JSON.stringify(m.name)}, which ${start.character} does not have (it has ${have.join(', ')}).`);
    }
  }
  physics(() => sim.setGainScale(start.gainScale), 'The gain scale was refused');
  physics(() => sim.setMapping(start.mappings[start.startMapping].name), 'The start mapping was refused');
  sim.setMirror(start.startMirror);
  physics(() => sim.setInput(start.startInput.u, start.startInput.v), 'The start input was refused');
}

/** Runs a physics call, turning its Error into a RecordingError that says what was being done. */
function physics<T>(f: () => T, doing: string): T {
  try {
    return f();
  } catch (e) {
    const why = messageOf(e);
    throw new RecordingError('replay', `${doing}: ${why}`);
  }
}

export interface ReplayerOptions {
  /** steps between keyframe snapshots for seeking back (0: none); 240 = one a second */
  readonly keyframeEvery?: number;
}

interface Keyframe {
  readonly step: number;
  readonly snapshot: Uint8Array;
  readonly auto: boolean;
}

/**
 * Replays a recording into a fresh Sim, forward with advance(), anywhere with seek(). At
 * position p the Sim has taken p steps and every event of a step ≤ p has been applied.
 * The caller owns the Sim (and frees it).
 */
export class Replayer {
  private pos = 0;
  private next = 0;
  private autoNow = false;
  private broken: RecordingError | null = null;
  private readonly keyframes: Keyframe[] = [];
  private readonly every: number;
  private readonly names: readonly string[];

  constructor(
    readonly recording: Recording,
    readonly sim: SimLike,
    options: ReplayerOptions = {},
  ) {
    this.every = Math.max(0, Math.floor(options.keyframeEvery ?? 240));
    this.names = recording.mappings.map((m) => m.name);
    applyStart(sim, recording);
    this.applyEventsAt(0);
    this.keyframe();
  }

  /** steps taken */
  get step(): number {
    return this.pos;
  }

  get endStep(): number {
    return this.recording.endStep;
  }

  get done(): boolean {
    return this.pos === this.recording.endStep;
  }

  /** the input now in force came from automatic control */
  get auto(): boolean {
    return this.autoNow;
  }

  /** Steps forward to min(toStep, endStep); never back (see seek). */
  advance(toStep: number): void {
    if (this.broken) throw this.broken;
    const to = Math.min(Math.max(Math.floor(toStep), this.pos), this.recording.endStep);
    const events = this.recording.events;
    while (this.pos < to) {
      let target = to;
      if (this.next < events.length) target = Math.min(target, events[this.next].step);
      if (this.every > 0) target = Math.min(target, (Math.floor(this.pos / this.every) + 1) * this.every);
      try {
        this.sim.step(target - this.pos);
      } catch (e) {
        const why = messageOf(e);
        this.broken = new RecordingError('replay', `The replay stopped between steps ${this.pos} and ${target}: ${why}`);
        throw this.broken;
      }
      this.pos = target;
      this.applyEventsAt(this.pos);
      this.keyframe();
    }
  }

  /** Moves to any step in [0, endStep], restoring the nearest keyframe at or before it if needed. */
  seek(toStep: number): void {
    if (this.broken) throw this.broken;
    const to = Math.min(Math.max(Math.floor(toStep), 0), this.recording.endStep);
    if (to < this.pos) {
      let k = this.keyframes.length - 1;
      while (k > 0 && this.keyframes[k].step > to) k--;
      const key = this.keyframes[k];
      this.sim.restore(key.snapshot);
      this.pos = key.step;
      this.autoNow = key.auto;
      this.next = firstAfter(this.recording.events, key.step);
    }
    this.advance(to);
  }

  hash(): string {
    return this.sim.stateHash();
  }

  private applyEventsAt(step: number): void {
    const events = this.recording.events;
    while (this.next < events.length && events[this.next].step === step) {
      this.apply(events[this.next]);
      this.next++;
    }
  }

  private apply(e: RecEvent): void {
    switch (e.kind) {
      case 'input':
        physics(() => this.sim.setInput(e.u, e.v), `The input at step ${e.step} was refused`);
        this.autoNow = e.auto;
        break;
      case 'mapping':
        physics(() => this.sim.setMapping(this.names[e.index]), `The mapping switch at step ${e.step} was refused`);
        break;
      case 'mirror':
        this.sim.setMirror(e.on);
        break;
      case 'gain':
        physics(() => this.sim.setGainScale(e.scale), `The gain change at step ${e.step} was refused`);
        break;
    }
  }

  private keyframe(): void {
    if (this.every === 0 && this.keyframes.length > 0) return;
    if (this.every > 0 && this.pos % this.every !== 0) return;
    const last = this.keyframes[this.keyframes.length - 1];
    if (last && last.step >= this.pos) return;
    this.keyframes.push({ step: this.pos, snapshot: this.sim.snapshot(), auto: this.autoNow });
  }
}

/** index of the first event with step > s */
function firstAfter(events: readonly RecEvent[], s: number): number {
  let lo = 0;
  let hi = events.length;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (events[mid].step <= s) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}

export interface ReplayResult {
  /** Sim.stateHash() at the end step */
  readonly hash: string;
  /** it equals the recording's final hash: the replay reproduced the performance */
  readonly matched: boolean;
  readonly steps: number;
}

/** Replays rec from start to end into a fresh Sim (the caller frees it). */
export function replay(rec: Recording, sim: SimLike): ReplayResult {
  const r = new Replayer(rec, sim, { keyframeEvery: 0 });
  r.advance(rec.endStep);
  const hash = r.hash();
  return { hash, matched: hash === rec.finalHash, steps: r.step };
}

/**
 * The recording cut at its out mark, for sharing just the take: events after it dropped, the
 * final hash recomputed by replaying into the fresh Sim given.
 */
export function trimToOut(rec: Recording, sim: SimLike): Recording {
  const out = rec.marks.out;
  const cut: Recording = { ...rec, events: rec.events.filter((e) => e.step <= out), endStep: out, marks: { in: rec.marks.in, out } };
  const r = new Replayer(cut, sim, { keyframeEvery: 0 });
  r.advance(out);
  return { ...cut, finalHash: r.hash() };
}
