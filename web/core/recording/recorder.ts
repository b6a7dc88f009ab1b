// Always-on recording of the main simulation. The app makes every call that changes what the
// Sim will do (input, mapping, mirror, gain) through the Recorder, which quantises, applies and
// records it at the Sim's current step, so what is recorded is by construction what the Sim got.
import {
  FORMAT_VERSION,
  INPUT_SCALE,
  LIMITS,
  RecordingError,
  checkRecording,
  inputIndex,
  quantiseIndex,
  type MappingRef,
  type RecEvent,
  type Recording,
} from './model';
import { applyStart, type SimLike, type StartableSim } from './replay';

/** What the Recorder needs of the live Sim (physics.ts `Sim` has it all). */
export type RecordableSim = StartableSim & Pick<SimLike, 'mapping' | 'mirror' | 'input' | 'gainScale' | 'stateHash'>;

export interface RecorderOptions {
  /** custom mappings the Sim has been given, name → JSON; every other name is built in */
  readonly custom?: ReadonlyMap<string, string>;
  /** the character's JSON when it was opened from a file: every take carries it */
  readonly characterJson?: string;
}

export interface TakeOptions {
  readonly name?: string;
  /** defaults to the whole recording, 0 … the current step */
  readonly marks?: { readonly in: number; readonly out: number };
  /** the challenge the take is an attempt at */
  readonly challenge?: string;
}

export class Recorder {
  private events: RecEvent[] = [];
  private readonly mappings: MappingRef[] = [];
  private readonly mappingIndex = new Map<string, number>();
  private readonly start: Pick<Recording, 'character' | 'gainScale' | 'startMapping' | 'startMirror' | 'startInput' | 'world'>;
  // what the Sim has now, as far as the recording knows
  private ku: number;
  private kv: number;
  private autoNow = false;
  private mappingNow: number;
  private mirrorNow: boolean;
  private gainNow: number;

  /**
   * Starts recording a Sim that has just been made or reset (step 0). Its current settings
   * become the start; its input is re-applied quantised, as the replay will apply it.
   */
  constructor(
    readonly sim: RecordableSim,
    private readonly options: RecorderOptions = {},
  ) {
    const input = sim.input();
    this.ku = quantiseIndex(input[0]);
    this.kv = quantiseIndex(input[1]);
    this.mappingNow = this.indexOf(sim.mapping());
    this.mirrorNow = sim.mirror();
    this.gainNow = sim.gainScale();
    this.start = {
      character: sim.character,
      // a Sim in a world says which (a flat one, or a stand-in without worlds, says nothing)
      ...(sim.world !== undefined && sim.world !== 'flat' && { world: sim.world }),
      gainScale: this.gainNow,
      startMapping: this.mappingNow,
      startMirror: this.mirrorNow,
      startInput: { u: this.ku / INPUT_SCALE, v: this.kv / INPUT_SCALE },
    };
    applyStart(sim, { ...this.start, mappings: this.mappings });
  }

  /** the step the next event would be recorded at */
  get step(): number {
    return this.sim.stepCount();
  }

  get eventCount(): number {
    return this.events.length;
  }

  /** Quantises (u, v), gives it to the Sim and records it. Call it once per frame or more. */
  input(u: number, v: number, auto = false): void {
    const ku = quantiseIndex(u);
    const kv = quantiseIndex(v);
    if (ku === this.ku && kv === this.kv && auto === this.autoNow) return;
    this.sim.setInput(ku / INPUT_SCALE, kv / INPUT_SCALE);
    const step = this.sim.stepCount();
    const last = this.events[this.events.length - 1];
    // several inputs within one step (paused, or a frame of no steps): only the last one matters
    if (last && last.kind === 'input' && last.step === step) this.events.pop();
    this.events.push({ step, kind: 'input', u: ku / INPUT_SCALE, v: kv / INPUT_SCALE, auto });
    this.ku = ku;
    this.kv = kv;
    this.autoNow = auto;
  }

  mapping(name: string): void {
    this.sim.setMapping(name);
    const index = this.indexOf(name);
    if (index === this.mappingNow) return;
    this.events.push({ step: this.sim.stepCount(), kind: 'mapping', index });
    this.mappingNow = index;
  }

  mirror(on: boolean): void {
    this.sim.setMirror(on);
    if (on === this.mirrorNow) return;
    this.events.push({ step: this.sim.stepCount(), kind: 'mirror', on });
    this.mirrorNow = on;
  }

  gainScale(scale: number): void {
    this.sim.setGainScale(scale);
    if (scale === this.gainNow) return;
    this.events.push({ step: this.sim.stepCount(), kind: 'gain', scale });
    this.gainNow = scale;
  }

  /**
   * After the app restored a keyframe snapshot into the Sim to re-take from there: forgets what
   * was recorded from the Sim's step on, then records whatever differs between the restored
   * Sim and the recording, so it does not matter whether the keyframe was taken before or after
   * the events of its step.
   */
  rewound(): void {
    const step = this.sim.stepCount();
    let keep = this.events.length;
    while (keep > 0 && this.events[keep - 1].step >= step) keep--;
    this.events = this.events.slice(0, keep);
    this.ku = inputIndex(this.start.startInput.u);
    this.kv = inputIndex(this.start.startInput.v);
    this.autoNow = false;
    this.mappingNow = this.start.startMapping;
    this.mirrorNow = this.start.startMirror;
    this.gainNow = this.start.gainScale;
    for (const e of this.events) {
      if (e.kind === 'input') {
        this.ku = inputIndex(e.u);
        this.kv = inputIndex(e.v);
        this.autoNow = e.auto;
      } else if (e.kind === 'mapping') this.mappingNow = e.index;
      else if (e.kind === 'mirror') this.mirrorNow = e.on;
      else this.gainNow = e.scale;
    }
    this.mapping(this.sim.mapping());
    this.mirror(this.sim.mirror());
    this.gainScale(this.sim.gainScale());
    const input = this.sim.input();
    this.input(input[0], input[1], this.autoNow);
  }

  /** The recording so far, ending at the Sim's current step with its hash. */
  take(options: TakeOptions = {}): Recording {
    const endStep = this.sim.stepCount();
    const rec: Recording = {
      version: FORMAT_VERSION,
      ...this.start,
      name: options.name ?? '',
      mappings: this.mappings.slice(),
      events: this.events.slice(),
      endStep,
      marks: options.marks ? { in: options.marks.in, out: options.marks.out } : { in: 0, out: endStep },
      finalHash: this.sim.stateHash(),
      ...(options.challenge !== undefined && { challenge: options.challenge }),
      ...(this.options.characterJson !== undefined && { characterJson: this.options.characterJson }),
    };
    checkRecording(rec);
    return rec;
  }

  private indexOf(name: string): number {
    const known = this.mappingIndex.get(name);
    if (known !== undefined) return known;
    const custom = this.options.custom?.get(name);
    if (this.mappings.length >= LIMITS.mappings) throw new RecordingError('invalid', `A recording can use at most ${LIMITS.mappings} mappings.`);
    this.mappings.push(custom === undefined ? { name } : { name, custom });
    this.mappingIndex.set(name, this.mappings.length - 1);
    return this.mappings.length - 1;
  }
}

/**
 * Starts recording a Sim (at step 0) that holds custom mappings, so that the take's link replays
 * to the same hash. The state hash covers the Sim's whole list of mappings, in order, while a
 * replay gives a fresh Sim only the custom mappings the recording lists, in the order they were
 * first used. So every custom mapping the Sim holds is switched through at step 0, in the Sim's
 * order, starting from a built-in mapping, and then the Sim's own mapping is selected again:
 * the recording then lists them all, in that order, and costs nothing to replay.
 *
 * `custom` is name → JSON of the custom mappings the Sim holds, in its order (CustomMappings.asMap).
 * Throws an Error if the Sim's mappings are not its built-in ones followed by exactly those.
 */
export function startRecording(sim: RecordableSim, custom: ReadonlyMap<string, string>, characterJson?: string): Recorder {
  const options = { custom, ...(characterJson !== undefined && { characterJson }) };
  const have = sim.mappings();
  const names = [...custom.keys()];
  const tail = have.slice(have.length - names.length);
  const builtIns = have.slice(0, have.length - names.length);
  if (names.length > have.length || tail.some((n, i) => n !== names[i]) || builtIns.some((n) => custom.has(n))) {
    throw new Error(`startRecording: the Sim's mappings (${have.join(', ')}) are not its built-in ones followed by the custom ones (${names.join(', ')}) in that order.`);
  }
  if (builtIns.length === 0) throw new Error('startRecording: the Sim has no built-in mapping to start from.');
  if (names.length === 0) return new Recorder(sim, options);
  const wanted = sim.mapping();
  sim.setMapping(builtIns[0]);
  const rec = new Recorder(sim, options);
  for (const name of names) rec.mapping(name);
  rec.mapping(wanted);
  return rec;
}
