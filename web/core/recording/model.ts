// The recording data model: what the main simulation received from reset to the end of a take,
// exactly enough to replay it bit for bit. docs/recording-format.md is the full description.
import { UNSHOWABLE, utf8Bytes } from '../text';

/** The binary format this code writes; the decoder reads exactly this version. */
export const FORMAT_VERSION = 1;

/** Inputs are quantised to k / INPUT_SCALE, k an integer in [0, INPUT_SCALE]. */
export const INPUT_SCALE = 65535;

/** Bounds that keep a decoded recording cheap to hold and to replay, whatever the link says. */
export const LIMITS = {
  /** 10 minutes at 240 steps/s; replaying that much takes about half a second in wasm */
  steps: 240 * 60 * 10,
  /** more than an event on every step of the longest take, plus switches */
  events: 1_000_000,
  mappings: 16,
  /** take name, in characters (code points) */
  nameChars: 80,
  characterChars: 32,
  mappingNameChars: 48,
  /** a custom mapping's JSON, UTF-8 bytes */
  customBytes: 65536,
  /** a carried character's JSON (one opened from a file), UTF-8 bytes */
  characterBytes: 65536,
  /** nesting of a custom mapping's JSON (the built-in ones nest 4 deep) */
  customDepth: 16,
  /** gain scale accepted by Sim.setGainScale */
  gainMin: 0.1,
  gainMax: 4,
} as const;

/**
 * Every failure to read, check or replay a recording. `message` is written for the person who
 * opened the link (shown as text); `code` is for code that wants to react to the kind of failure.
 */
export class RecordingError extends Error {
  override readonly name = 'RecordingError';
  constructor(
    readonly code: RecordingErrorCode,
    message: string,
  ) {
    super(message);
  }
}

export type RecordingErrorCode =
  | 'link' // not a recording link at all (no #r=, empty, wrong characters)
  | 'size' // over a length cap (link text, compressed data, inflated data)
  | 'damaged' // bytes that fail to inflate, a checksum mismatch, truncated or trailing data
  | 'magic'
  | 'version'
  | 'field' // a field out of range, a bad string, a bad count
  | 'character'
  | 'mapping'
  | 'world' // a world this version does not have, or a simulation in another world
  | 'replay' // the physics refused the replay (blew up, or lacks a feature)
  | 'invalid'; // a Recording built in code that could not be encoded

/** An input event: the performer's (or automatic control's) (u, v), already quantised. */
export interface InputEvent {
  readonly step: number;
  readonly kind: 'input';
  readonly u: number;
  readonly v: number;
  /** the input came (at least partly) from automatic control: the player shows it as the red dot */
  readonly auto: boolean;
}
/** Switch to recording.mappings[index]. */
export interface MappingEvent {
  readonly step: number;
  readonly kind: 'mapping';
  readonly index: number;
}
export interface MirrorEvent {
  readonly step: number;
  readonly kind: 'mirror';
  readonly on: boolean;
}
/** The PD gain scale changed mid-take (a setting that changes the physics). */
export interface GainEvent {
  readonly step: number;
  readonly kind: 'gain';
  readonly scale: number;
}
export type RecEvent = InputEvent | MappingEvent | MirrorEvent | GainEvent;

/** A mapping the take uses: built in to the character (by name), or custom (its JSON). */
export interface MappingRef {
  readonly name: string;
  /** the mapping's JSON when it is not built in */
  readonly custom?: string;
}

export interface Recording {
  readonly version: typeof FORMAT_VERSION;
  /** one of Sim.characters(), or the name of the character `characterJson` carries */
  readonly character: string;
  /**
   * a character opened from a file travels with its takes: its JSON (character format, its
   * `name` the recording's character), which a replay registers before it builds the Sim
   */
  readonly characterJson?: string;
  /** the take's name, ≤ 80 characters, no control characters */
  readonly name: string;
  /** PD gain scale at reset, in [0.1, 4] */
  readonly gainScale: number;
  readonly mappings: readonly MappingRef[];
  /** index into mappings */
  readonly startMapping: number;
  readonly startMirror: boolean;
  /** quantised */
  readonly startInput: { readonly u: number; readonly v: number };
  /**
   * Ordered by step (ties keep their order). At step s the replay applies every event of step s,
   * then steps s → s+1 if s < endStep; events of step endStep are applied before the final hash.
   */
  readonly events: readonly RecEvent[];
  /** steps from reset to the end of the recording */
  readonly endStep: number;
  /** the take the performer marked, 0 ≤ in ≤ out ≤ endStep */
  readonly marks: { readonly in: number; readonly out: number };
  /** Sim.stateHash() at endStep: 16 lowercase hex digits */
  readonly finalHash: string;
  /**
   * the challenge the take was an attempt at (an id of Judge.challenges()), from its step 0: a
   * player re-judges the replay and shows the verdict it gets
   */
  readonly challenge?: string;
  /** the world it was performed in (an id of Sim.worlds()); absent, the flat ground */
  readonly world?: string;
}

/** Why `id` cannot be a recording's world, or null (the ids of physics-wasm/worlds). */
export function worldIdProblem(id: unknown): string | null {
  return typeof id === 'string' && CHALLENGE_ID.test(id) && id !== 'flat' ? null : `the world ${JSON.stringify(id)} is not a world id (lowercase letters, digits and dashes, at most 40; the flat ground is no world field)`;
}

/** The world a recording was performed in. */
export function worldOf(rec: Pick<Recording, 'world'>): string {
  return rec.world ?? 'flat';
}

/** A challenge id: lowercase letters, digits and dashes, 1 to 40 of them. */
const CHALLENGE_ID = /^[a-z0-9][a-z0-9-]{0,39}$/;

/** Why `id` cannot be a recording's challenge, or null. */
export function challengeIdProblem(id: unknown): string | null {
  return typeof id === 'string' && CHALLENGE_ID.test(id) ? null : `the challenge ${JSON.stringify(id)} is not an id (lowercase letters, digits and dashes, at most 40)`;
}

/** Rounds x ∈ [0, 1] (clamped) to the input grid, as an integer k ∈ [0, 65535]. */
export function quantiseIndex(x: number): number {
  if (!Number.isFinite(x)) throw new RangeError(`quantise: ${x} is not a finite input`);
  return Math.round(Math.min(Math.max(x, 0), 1) * INPUT_SCALE);
}

/**
 * The value the main simulation must receive for an input x so that a replay is exact:
 * k / 65535. Idempotent: quantise(quantise(x)) === quantise(x).
 */
export function quantise(x: number): number {
  return quantiseIndex(x) / INPUT_SCALE;
}

/** k when u is exactly k / 65535, else -1. */
export function inputIndex(u: number): number {
  const k = Math.round(u * INPUT_SCALE);
  return k >= 0 && k <= INPUT_SCALE && k / INPUT_SCALE === u ? k : -1;
}

// `in Object.prototype` catches constructor, toString, __defineGetter__ …; __proto__ is listed
// because it is an accessor that some engines hide from `in` checks on null-prototype objects.
const RESERVED_KEYS = new Set(['__proto__', 'constructor', 'prototype']);
function isReservedKey(s: string): boolean {
  return RESERVED_KEYS.has(s) || s in Object.prototype;
}

// C0/C1 controls (Cc) and the bidi embeddings, overrides and isolates, which could make a name
// display as something else; everything else, any script or emoji, is a fine name.

const CHARACTER_NAME = /^[a-z][a-z0-9_-]*$/;

/** Why a character name is unacceptable, or null. */
export function characterProblem(s: string): string | null {
  if (s.length === 0) return 'the character name is empty';
  if (s.length > LIMITS.characterChars) return `the character name is ${s.length} characters long (at most ${LIMITS.characterChars})`;
  if (!CHARACTER_NAME.test(s) || isReservedKey(s)) return `the character name ${JSON.stringify(s)} is not one Glimpse could have (lowercase letters, digits, - and _)`;
  return null;
}

export function unknownCharacter(s: string, known: readonly string[]): string {
  return `this recording is of the character ${JSON.stringify(s)}, which this version of Glimpse does not have (it has ${known.join(', ')})`;
}

export function mappingNameProblem(s: string): string | null {
  const n = [...s].length;
  if (n === 0) return 'the recording lists a mapping with an empty name';
  if (n > LIMITS.mappingNameChars) return `a mapping name is ${n} characters long (at most ${LIMITS.mappingNameChars})`;
  if (UNSHOWABLE.test(s)) return `the mapping name ${JSON.stringify(s)} contains a control character`;
  if (s.trim() !== s) return `the mapping name ${JSON.stringify(s)} starts or ends with a space`;
  if (isReservedKey(s)) return `the mapping name ${JSON.stringify(s)} is not allowed`;
  return null;
}

export function takeNameProblem(s: string): string | null {
  const n = [...s].length;
  if (n > LIMITS.nameChars) return `the take name is ${n} characters long (at most ${LIMITS.nameChars})`;
  if (UNSHOWABLE.test(s)) return `the take name ${JSON.stringify(s)} contains a control character`;
  return null;
}

/**
 * Why a custom mapping's JSON is unacceptable, or null: it must be a JSON object named like its
 * entry, not too big or deep, and without `__proto__` (or other built-in) keys anywhere, so that
 * whatever later copies it into objects cannot be steered into a prototype.
 */
export function customMappingProblem(json: string, name: string): string | null {
  const bytes = utf8Bytes(json);
  if (bytes > LIMITS.customBytes) return `the custom mapping ${JSON.stringify(name)} is ${bytes} bytes (at most ${LIMITS.customBytes})`;
  const depth = jsonDepth(json);
  if (depth > LIMITS.customDepth) return `the custom mapping ${JSON.stringify(name)} nests deeper than ${LIMITS.customDepth} levels`;
  let parsed: unknown;
  try {
    parsed = JSON.parse(json);
  } catch {
    return `the custom mapping ${JSON.stringify(name)} is not valid JSON`;
  }
  if (typeof parsed !== 'object' || parsed === null || Array.isArray(parsed)) {
    return `the custom mapping ${JSON.stringify(name)} is not a JSON object`;
  }
  const bad = reservedKeyIn(parsed);
  if (bad !== null) return `the custom mapping ${JSON.stringify(name)} contains the key ${JSON.stringify(bad)}, which is not allowed`;
  const inner = (parsed as { name?: unknown }).name;
  if (typeof inner !== 'string') return `the custom mapping ${JSON.stringify(name)} has no "name" string`;
  if (inner !== name) return `the custom mapping ${JSON.stringify(name)} names itself ${JSON.stringify(inner)}`;
  return null;
}

/** Why `json` cannot be the character a recording of `name` carries, or null (the physics checks the rest when it builds it). */
export function carriedCharacterProblem(json: string, name: string): string | null {
  const bytes = utf8Bytes(json);
  if (bytes > LIMITS.characterBytes) return `the character ${JSON.stringify(name)} it carries is ${bytes} bytes (at most ${LIMITS.characterBytes})`;
  if (jsonDepth(json) > LIMITS.customDepth) return `the character ${JSON.stringify(name)} it carries nests deeper than ${LIMITS.customDepth} levels`;
  let parsed: unknown;
  try {
    parsed = JSON.parse(json);
  } catch {
    return `the character ${JSON.stringify(name)} it carries is not valid JSON`;
  }
  if (typeof parsed !== 'object' || parsed === null || Array.isArray(parsed)) return `the character ${JSON.stringify(name)} it carries is not a JSON object`;
  const bad = reservedKeyIn(parsed);
  if (bad !== null) return `the character ${JSON.stringify(name)} it carries contains the key ${JSON.stringify(bad)}, which is not allowed`;
  const inner = (parsed as { name?: unknown }).name;
  if (inner !== name) return `the character it carries names itself ${JSON.stringify(inner)}, not ${JSON.stringify(name)}`;
  return null;
}

// Bracket depth outside strings, so a deeply nested payload is refused before JSON.parse sees it.
function jsonDepth(json: string): number {
  let depth = 0;
  let max = 0;
  let inString = false;
  for (let i = 0; i < json.length; i++) {
    const c = json.charCodeAt(i);
    if (inString) {
      if (c === 0x5c) i++;
      else if (c === 0x22) inString = false;
    } else if (c === 0x22) inString = true;
    else if (c === 0x5b || c === 0x7b) max = Math.max(max, ++depth);
    else if (c === 0x5d || c === 0x7d) depth--;
  }
  return max;
}

// JSON.parse makes "__proto__" an own property rather than setting the prototype, so it shows
// up in Object.keys; depth is already bounded, so recursion is safe.
function reservedKeyIn(x: unknown): string | null {
  if (typeof x !== 'object' || x === null) return null;
  if (Array.isArray(x)) {
    for (const y of x) {
      const bad = reservedKeyIn(y);
      if (bad !== null) return bad;
    }
    return null;
  }
  for (const [k, y] of Object.entries(x)) {
    if (isReservedKey(k)) return k;
    const bad = reservedKeyIn(y);
    if (bad !== null) return bad;
  }
  return null;
}

const HASH = /^[0-9a-f]{16}$/;

/**
 * Checks a Recording against every rule the decoder enforces, so that whatever encodes also
 * decodes. Throws RecordingError(code) naming the first problem.
 */
export function checkRecording(rec: Recording, code: RecordingErrorCode = 'invalid', characters?: readonly string[]): void {
  const fail = (message: string, c: RecordingErrorCode = code): never => {
    throw new RecordingError(c, sentence(message));
  };
  if (rec.version !== FORMAT_VERSION) fail(`recording version ${String(rec.version)} is not ${FORMAT_VERSION}`);
  const cp = characterProblem(rec.character);
  if (cp) fail(cp);
  if (rec.characterJson !== undefined) {
    const p = carriedCharacterProblem(rec.characterJson, rec.character);
    if (p) fail(p);
  } else if (characters && !characters.includes(rec.character)) fail(unknownCharacter(rec.character, characters), 'character');
  const np = takeNameProblem(rec.name);
  if (np) fail(np);
  checkGain(rec.gainScale, 'the gain scale', fail);
  if (rec.mappings.length < 1 || rec.mappings.length > LIMITS.mappings) {
    fail(`a recording lists 1 to ${LIMITS.mappings} mappings, this one ${rec.mappings.length}`);
  }
  const seen = new Set<string>();
  for (const m of rec.mappings) {
    const mp = mappingNameProblem(m.name);
    if (mp) fail(mp);
    if (seen.has(m.name)) fail(`the mapping ${JSON.stringify(m.name)} is listed twice`);
    seen.add(m.name);
    if (m.custom !== undefined) {
      const p = customMappingProblem(m.custom, m.name);
      if (p) fail(p);
    }
  }
  checkIndex(rec.startMapping, rec.mappings.length, 'the start mapping', fail);
  if (typeof rec.startMirror !== 'boolean') fail('the start mirror switch is not true or false');
  if (rec.challenge !== undefined) {
    const chp = challengeIdProblem(rec.challenge);
    if (chp) fail(chp);
  }
  if (rec.world !== undefined) {
    const wp = worldIdProblem(rec.world);
    if (wp) fail(wp);
  }
  if (inputIndex(rec.startInput.u) < 0 || inputIndex(rec.startInput.v) < 0) {
    fail(`the start input (${rec.startInput.u}, ${rec.startInput.v}) is not quantised (k / 65535)`);
  }
  checkCount(rec.endStep, LIMITS.steps, 'the end step', fail);
  checkCount(rec.marks.in, rec.endStep, 'the in mark', fail);
  checkCount(rec.marks.out, rec.endStep, 'the out mark', fail);
  if (rec.marks.in > rec.marks.out) fail(`the in mark (${rec.marks.in}) is after the out mark (${rec.marks.out})`);
  if (typeof rec.finalHash !== 'string' || !HASH.test(rec.finalHash)) fail(`the final hash ${JSON.stringify(rec.finalHash)} is not 16 lowercase hex digits`);
  if (rec.events.length > LIMITS.events) fail(`${rec.events.length} events is more than ${LIMITS.events}`);
  let last = 0;
  for (let i = 0; i < rec.events.length; i++) {
    const e = rec.events[i];
    checkCount(e.step, rec.endStep, `event ${i}'s step`, fail);
    if (e.step < last) fail(`event ${i} (step ${e.step}) comes before the step of the event ahead of it (${last})`);
    last = e.step;
    switch (e.kind) {
      case 'input':
        if (inputIndex(e.u) < 0 || inputIndex(e.v) < 0) fail(`event ${i}'s input (${e.u}, ${e.v}) is not quantised (k / 65535)`);
        if (typeof e.auto !== 'boolean') fail(`event ${i}'s auto flag is not true or false`);
        break;
      case 'mapping':
        checkIndex(e.index, rec.mappings.length, `event ${i}'s mapping`, fail);
        break;
      case 'mirror':
        if (typeof e.on !== 'boolean') fail(`event ${i}'s mirror switch is not true or false`);
        break;
      case 'gain':
        checkGain(e.scale, `event ${i}'s gain scale`, fail);
        break;
      default:
        fail(`event ${i} has the unknown kind ${JSON.stringify((e as { kind: unknown }).kind)}`);
    }
  }
}

type Fail = (message: string) => never;

/** 'the gain scale is NaN' → 'The gain scale is NaN.' */
export function sentence(s: string): string {
  const t = s.charAt(0).toUpperCase() + s.slice(1);
  return /[.!?]$/.test(t) ? t : `${t}.`;
}

function checkGain(x: number, what: string, fail: Fail): void {
  if (typeof x !== 'number' || !Number.isFinite(x)) fail(`${what} is ${String(x)}, not a finite number`);
  if (x < LIMITS.gainMin || x > LIMITS.gainMax) fail(`${what} is ${x}, outside [${LIMITS.gainMin}, ${LIMITS.gainMax}]`);
}

function checkCount(x: number, max: number, what: string, fail: Fail): void {
  if (!Number.isSafeInteger(x) || x < 0 || x > max) fail(`${what} is ${String(x)}, not a whole number in [0, ${max}]`);
}

function checkIndex(x: number, length: number, what: string, fail: Fail): void {
  if (!Number.isSafeInteger(x) || x < 0 || x >= length) fail(`${what} is ${String(x)}, but the recording lists ${length} mapping${length === 1 ? '' : 's'}`);
}
