// Going back along the live take: a past moment is the nearest keyframe at or before it, then
// the recorded events replayed from there, with the replay's semantics (docs/recording-format.md):
// at position p the Sim has taken p steps and applied every event of a step ≤ p. And taking up an
// earlier take again: its recording re-driven through a fresh Recorder, so the recorder, the
// keyframes and the Sim end exactly as if the performer had just played it.
import type { Keyframes } from './keyframes';
import { applyStart, Recorder, RecordingError, type RecEvent, type Recording, type SimLike } from '../recording';

/** index of the first event with step ≥ s */
function firstAt(events: readonly RecEvent[], s: number): number {
  let lo = 0;
  let hi = events.length;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (events[mid].step < s) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}

function apply(sim: SimLike, e: RecEvent, names: readonly string[]): void {
  switch (e.kind) {
    case 'input':
      return sim.setInput(e.u, e.v);
    case 'mapping':
      return sim.setMapping(names[e.index]);
    case 'mirror':
      return sim.setMirror(e.on);
    case 'gain':
      return sim.setGainScale(e.scale);
  }
}

/**
 * Puts `sim` at step `to` of a take by restoring the nearest keyframe at or before it and
 * replaying `events` from there. Bypasses any Recorder on purpose: this only shows the past;
 * the recording is changed only when the performer re-takes from here (Recorder.rewound).
 */
export function showPast(sim: SimLike, keyframes: Keyframes, events: readonly RecEvent[], names: readonly string[], to: number): void {
  const key = keyframes.at(to);
  if (!key) throw new RangeError(`showPast: no keyframe at or before step ${to}`);
  sim.restore(key.snapshot);
  let pos = key.step;
  // a keyframe is taken before the events of its own step: those are replayed too
  let next = firstAt(events, pos);
  for (;;) {
    while (next < events.length && events[next].step === pos) apply(sim, events[next++], names);
    if (pos >= to) break;
    const target = next < events.length ? Math.min(to, events[next].step) : to;
    sim.step(target - pos);
    pos = target;
  }
}

/**
 * Plays `rec` into a fresh `sim` through a new Recorder, offering keyframes after every stretch of
 * steps, as the live loop does. Returns the Recorder, positioned at the take's end. Throws
 * RecordingError if the replay does not reproduce the take's final hash.
 */
export function redrive(rec: Recording, sim: SimLike, keyframes: Keyframes): Recorder {
  applyStart(sim, rec);
  const custom = new Map<string, string>();
  for (const m of rec.mappings) if (m.custom !== undefined) custom.set(m.name, m.custom);
  const recorder = new Recorder(sim, { custom });
  keyframes.clear();
  keyframes.offer(0, () => sim.snapshot());
  const names = rec.mappings.map((m) => m.name);
  let pos = 0;
  const stepTo = (target: number) => {
    // keyframes every `every` steps, exactly as often as live play would have offered them
    while (pos < target) {
      const n = Math.min(target - pos, keyframes.every - (pos % keyframes.every));
      sim.step(n);
      pos += n;
      keyframes.offer(pos, () => sim.snapshot());
    }
  };
  for (const e of rec.events) {
    stepTo(e.step);
    switch (e.kind) {
      case 'input':
        recorder.input(e.u, e.v, e.auto);
        break;
      case 'mapping':
        recorder.mapping(names[e.index]);
        break;
      case 'mirror':
        recorder.mirror(e.on);
        break;
      case 'gain':
        recorder.gainScale(e.scale);
        break;
    }
  }
  stepTo(rec.endStep);
  const hash = sim.stateHash();
  if (hash !== rec.finalHash) {
    throw new RecordingError('replay', `Taking up "${rec.name || 'the take'}" again did not reproduce it (state ${hash}, recorded ${rec.finalHash}).`);
  }
  return recorder;
}
