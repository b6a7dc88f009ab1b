// The performer's own mappings, per character, kept in a Storage (localStorage in the app, a fake
// in tests), and given to every main Sim after its built-in ones. No DOM.
import type { PhysicsSim } from '../physics-port';
import type { KeyValueStore } from '../preferences';
import { messageOf } from '../text';
import { MappingDraft } from './draft';
import { editorSpec, isRecord, maxMappings, nameProblem, STORAGE_PREFIX, type EditorSpec } from './spec';

export interface CustomMapping {
  readonly name: string;
  /** the canonical JSON, as Sim.addMapping, the Recorder and the prediction jobs take it */
  readonly json: string;
}

export interface SaveOptions {
  /** the saved mapping this one may overwrite (keeping its place, so its 1–9 key stays) */
  readonly replacing?: string | null;
}

/** Anything with Sim.addMapping (the real Sim, a worker's, a test's). */
/** What the store gives its mappings to: a main Sim. */
export type MappingTarget = Pick<PhysicsSim, 'character' | 'mappings' | 'addMapping'>;

/**
 * The custom mappings of every character, persisted in a Storage (localStorage in the app, a
 * fake in tests) under STORAGE_PREFIX + character as a JSON array of mappings, in the order they
 * were first saved. That order is the order they are given to every Sim, which makes the Sim's
 * identity (and so snapshots and state hashes) the same wherever the same store is applied, and
 * gives them the 1–9 keys after the built-in ones.
 *
 * Reading is defensive: an entry that is corrupt or clashes with another custom one is left out
 * with a message in problems(), and the rest load. Nothing is written until the next save or
 * remove, which writes only what loaded (the message says so). Nothing well-formed is lost: one
 * named as a built-in mapping now is (a version that added the built-in) loads under a free name,
 * and one that does not fit stays stored until there is room.
 */
export class CustomMappings {
  private readonly cache = new Map<string, Entry>();
  private readonly specs = new Map<string, EditorSpec>();

  /**
   * @param storage null when the browser refuses storage: mappings then last for the page's life
   * @param specOf Sim.characterSpec
   */
  constructor(
    private readonly storage: KeyValueStore | null,
    private readonly specOf: (character: string) => string,
  ) {}

  spec(character: string): EditorSpec {
    let s = this.specs.get(character);
    if (!s) {
      s = editorSpec(this.specOf(character));
      this.specs.set(character, s);
    }
    return s;
  }

  /** The custom mappings of a character, in their stable order. */
  list(character: string): readonly CustomMapping[] {
    return this.entry(character).list;
  }

  names(character: string): string[] {
    return this.list(character).map((m) => m.name);
  }

  json(character: string, name: string): string | undefined {
    return this.list(character).find((m) => m.name === name)?.json;
  }

  /** name → JSON in order: the Recorder's `custom` option. */
  asMap(character: string): Map<string, string> {
    return new Map(this.list(character).map((m) => [m.name, m.json]));
  }

  /** The JSON in order: a prediction job's `customMappings` (the worker adds them in this order). */
  jsonList(character: string): string[] {
    return this.list(character).map((m) => m.json);
  }

  /** Why stored entries of the character were left out when it was read (empty when none were). */
  problems(character: string): readonly string[] {
    return this.entry(character).problems;
  }

  /** How many more custom mappings the character can hold. */
  room(character: string): number {
    return maxMappings() - this.spec(character).builtIns.length - this.list(character).length;
  }

  /** Why `name` cannot be saved for the character, or null. */
  nameProblem(character: string, name: string, replacing: string | null = null): string | null {
    return nameProblem(name, { builtIns: this.spec(character).builtIns.map((m) => m.name), customs: this.names(character), replacing });
  }

  /**
   * Saves a draft (or mapping JSON) for its character, replacing `options.replacing` if that is its
   * name. Throws an Error for people (a clash, no room, storage refused) and then changes nothing.
   * Returns the saved mapping's name.
   */
  save(draft: MappingDraft | { character: string; json: string }, options: SaveOptions = {}): string {
    const character = draft instanceof MappingDraft ? draft.spec.character : draft.character;
    // another tab may have saved since this one read: start from what is stored now
    this.reload(character);
    const d = draft instanceof MappingDraft ? draft : MappingDraft.fromJSON(this.spec(character), draft.json);
    if (d.spec.character !== character) throw new Error(`This draft is of ${d.spec.character}, not ${character}.`);
    const problem = this.nameProblem(character, d.name, options.replacing ?? null);
    if (problem) throw new Error(problem);
    const list = this.list(character).slice();
    const saved: CustomMapping = { name: d.name, json: d.toJSON() };
    const at = list.findIndex((m) => m.name === d.name);
    if (at >= 0) list[at] = saved;
    else {
      if (this.room(character) <= 0) {
        throw new Error(`${character} holds at most ${maxMappings()} mappings, built in and custom together; remove a custom one to make room.`);
      }
      list.push(saved);
    }
    this.write(character, list);
    return d.name;
  }

  /** Removes a custom mapping; false if there was none of that name. */
  remove(character: string, name: string): boolean {
    this.reload(character);
    const list = this.list(character).filter((m) => m.name !== name);
    if (list.length === this.list(character).length) return false;
    this.write(character, list);
    return true;
  }

  /** Forgets what was read, so the next call reads the storage again. */
  reload(character?: string): void {
    if (character === undefined) this.cache.clear();
    else this.cache.delete(character);
  }

  /**
   * A recording's custom mappings saved as this viewer's own, with the editor's checks; one
   * already saved with the same definition counts as kept. What was kept, and what was refused
   * and why.
   */
  keepFrom(rec: { character: string; mappings: readonly { name: string; custom?: string }[] }): { kept: string[]; refused: string[] } {
    const kept: string[] = [];
    const refused: string[] = [];
    for (const m of rec.mappings) {
      if (m.custom === undefined) continue;
      if (this.json(rec.character, m.name) === m.custom) {
        kept.push(m.name);
        continue;
      }
      try {
        kept.push(this.save({ character: rec.character, json: m.custom }));
      } catch (e) {
        refused.push(`“${m.name}”: ${messageOf(e)}`);
      }
    }
    return { kept, refused };
  }

  /**
   * Gives a Sim the custom mappings of its character, in the stable order, skipping any it has.
   * Returns the names it holds afterwards, in order, which is what a Recorder and the prediction
   * jobs must be given. A mapping the physics refuses is left out and noted in problems().
   */
  applyTo(sim: MappingTarget): string[] {
    const character = sim.character;
    const have = new Set(sim.mappings());
    const applied: string[] = [];
    for (const m of this.list(character)) {
      if (!have.has(m.name)) {
        try {
          sim.addMapping(m.json);
        } catch (e) {
          this.entry(character).problems.push(`The custom mapping ${JSON.stringify(m.name)} could not be loaded: ${messageOf(e)}`);
          continue;
        }
      }
      applied.push(m.name);
    }
    return applied;
  }

  private key(character: string): string {
    return STORAGE_PREFIX + character;
  }

  private entry(character: string): Entry {
    let e = this.cache.get(character);
    if (!e) {
      e = this.read(character);
      this.cache.set(character, e);
    }
    return e;
  }

  private read(character: string): Entry {
    const spec = this.spec(character);
    const list: CustomMapping[] = [];
    const waiting: string[] = [];
    const problems: string[] = [];
    const dropped = 'It was left out, and will be dropped from storage at the next save.';
    let text: string | null = null;
    try {
      text = this.storage?.getItem(this.key(character)) ?? null;
    } catch (e) {
      problems.push(`The saved mappings of ${character} could not be read (${messageOf(e)}).`);
    }
    if (text === null) return { list, problems, waiting };
    let raw: unknown;
    try {
      raw = JSON.parse(text);
    } catch {
      raw = undefined;
    }
    if (!Array.isArray(raw)) {
      problems.push(`The saved mappings of ${character} are damaged (not a JSON list). They were left out, and will be replaced at the next save.`);
      return { list, problems, waiting };
    }
    const builtIns = spec.builtIns.map((m) => m.name);
    for (const [i, item] of raw.entries()) {
      const label = isRecord(item) && typeof item.name === 'string' && item.name.length <= 60 ? JSON.stringify(item.name) : `number ${i + 1}`;
      let d: MappingDraft;
      try {
        d = MappingDraft.fromJSON(spec, JSON.stringify(item));
      } catch (e) {
        problems.push(`The saved mapping ${label} of ${character} is damaged: ${messageOf(e)} ${dropped}`);
        continue;
      }
      if (builtIns.some((b) => b.toLowerCase() === d.name.toLowerCase())) {
        const free = freeName(d.name, builtIns, list.map((m) => m.name));
        if (free !== null) {
          problems.push(`The saved mapping ${label} of ${character} has the name of a built-in mapping; it is kept as ${JSON.stringify(free)}.`);
          d.name = free;
        }
      }
      const clash = nameProblem(d.name, { builtIns, customs: list.map((m) => m.name) });
      if (clash) {
        problems.push(`The saved mapping ${label} of ${character} cannot be used: ${clash} ${dropped}`);
        continue;
      }
      if (builtIns.length + list.length >= maxMappings()) {
        problems.push(`The saved mapping ${label} of ${character} does not fit: ${character} holds at most ${maxMappings()} mappings. It stays stored, and loads once a custom one is removed.`);
        waiting.push(d.toJSON());
        continue;
      }
      list.push({ name: d.name, json: d.toJSON() });
    }
    return { list, problems, waiting };
  }

  private write(character: string, list: CustomMapping[]): void {
    const { waiting } = this.entry(character);
    const text = `[${[...list.map((m) => m.json), ...waiting].join(',')}]`;
    if (this.storage) {
      try {
        this.storage.setItem(this.key(character), text);
      } catch (e) {
        throw new Error(`The browser refused to store the mappings (${messageOf(e)}); nothing was saved.`);
      }
    }
    // what waits for room is read again (it may fit now that one was removed)
    if (this.storage && waiting.length > 0) this.cache.delete(character);
    else this.cache.set(character, { list, problems: [], waiting });
  }
}

interface Entry {
  list: CustomMapping[];
  problems: string[];
  /** the JSON of stored mappings that do not fit yet, written back with the rest */
  waiting: string[];
}

/** `name-2`, `name-3`, …: the first that is neither built in nor taken; null if none can be. */
function freeName(name: string, builtIns: readonly string[], customs: readonly string[]): string | null {
  for (let k = 2; k < 100; k++) {
    const candidate = `${name}-${k}`;
    if (nameProblem(candidate, { builtIns, customs }) === null) return candidate;
  }
  return null;
}

/** What to tell the viewer after keepFrom: the kept ones, and why any were not. */
export function keptMessage(r: { kept: readonly string[]; refused: readonly string[] }, character: string): { kind: 'error' | 'info'; text: string } {
  const names = r.kept.map((n) => `“${n}”`).join(', ');
  if (r.refused.length > 0) return { kind: 'error', text: `${r.kept.length > 0 ? `Kept ${names}. ` : ''}Not kept: ${r.refused.join(' ')}` };
  return { kind: 'info', text: `Kept ${names} for ${character}: on the number keys from the next take (R) when you go back to performing.` };
}
