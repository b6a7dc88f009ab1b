// Characters given at run time (a JSON file in the character format, physics-wasm/characters/
// README.md) beside the built-in ones. The registry is the physics as every part of the app sees
// it: its characters() lists both kinds, characterSpec() and create() serve both, so the session,
// the player, the mapping editor and the catalog need no second path. A file character travels
// with everything made of it: rollout requests carry its JSON to the workers, recordings carry it
// in their links, so a replay elsewhere builds the same model.
import type { Physics } from './physics-port';

/** A character's JSON, in UTF-8 bytes at most (the built-in ones are 4–9 kB). */
export const CHARACTER_FILE_BYTES = 65536;
const NAME_CHARS = 32;

export interface Added {
  /** the name it is known by here (its file's `name`, made a character name, `-file` on a clash) */
  readonly name: string;
  /** the name the file gave */
  readonly given: string;
  /** the JSON as registered (its `name` field rewritten to `name`) */
  readonly json: string;
  /** why `name` is not `given`, in words; absent when it is */
  readonly renamed?: string;
}

/** A file's character name made one Glimpse can carry: lowercase letters, digits, - and _. */
export function characterName(given: string): string {
  const slug = given
    .normalize('NFKD')
    .toLowerCase()
    .replace(/[^a-z0-9_-]+/g, '-')
    .replace(/^[^a-z]+/, '')
    .replace(/-+$/, '')
    .slice(0, NAME_CHARS - 5);
  return slug || 'character';
}

export class CharacterFiles<S> implements Physics<S> {
  private readonly files = new Map<string, string>();

  /** `builtIn` the embedded characters; `fromJson` builds a Sim of a JSON character in a world (Sim.fromJson), throwing its reasons. */
  constructor(
    private readonly builtIn: Physics<S>,
    private readonly fromJson: (json: string, world?: string) => S & { free(): void },
  ) {}

  characters(): string[] {
    return [...this.builtIn.characters(), ...this.files.keys()];
  }

  characterSpec(name: string): string {
    return this.files.get(name) ?? this.builtIn.characterSpec(name);
  }

  create(name: string, world?: string): S {
    const json = this.files.get(name);
    return json === undefined ? this.builtIn.create(name, world) : this.fromJson(json, world);
  }

  worlds(): string[] {
    return this.builtIn.worlds?.() ?? [];
  }

  /** The characters opened from files, in the order they were first opened. */
  fileNames(): string[] {
    return [...this.files.keys()];
  }

  /** The JSON of a character from a file; undefined for a built-in one (or none). */
  fileJson(name: string): string | undefined {
    return this.files.get(name);
  }

  /**
   * Registers a character file's text. Throws an Error saying what is wrong: not JSON, too big,
   * or the physics' own reason (Sim.fromJson's). A file of the name of a built-in character is
   * known as `<name>-file`; opening a file of a name already opened replaces that one.
   */
  add(text: string): Added {
    const spec = parse(text);
    const given = typeof spec.name === 'string' ? spec.name : '';
    if (!given) throw new Error('This character file has no "name".');
    const why: string[] = [];
    let name = characterName(given);
    if (name !== given) why.push('a character name is lowercase letters, digits, - and _');
    if (this.builtIn.characters().includes(name)) {
      name = `${name}-file`;
      why.push('that name is built in');
    }
    const json = JSON.stringify({ ...spec, name }, null, 1);
    this.check(json);
    this.files.set(name, json);
    return { name, given, json, ...(why.length > 0 && { renamed: why.join(', and ') }) };
  }

  /**
   * Registers the character a recording carries under the name it was recorded with. Throws if
   * that name is built in, or is a character from a file with other data (the recording could
   * not replay against it, and replacing it would change the performer's own).
   */
  adopt(name: string, json: string): void {
    if (this.builtIn.characters().includes(name)) throw new Error(`This carries its own character "${name}", but that is the name of a built-in one.`);
    const have = this.files.get(name);
    if (have === json) return;
    if (have !== undefined) throw new Error(`This recording's character "${name}" is not the character "${name}" opened here from a file: open it in a fresh tab, or rename the "name" in your file.`);
    const spec = parse(json);
    if (spec.name !== name) throw new Error(`This recording's character is called "${name}" but its data says ${JSON.stringify(spec.name)}.`);
    this.check(json);
    this.files.set(name, json);
  }

  /** Builds it once: the physics refuses a bad character with its reason. */
  private check(json: string): void {
    this.fromJson(json).free();
  }
}

function parse(text: string): Record<string, unknown> {
  if (new TextEncoder().encode(text).length > CHARACTER_FILE_BYTES) throw new Error(`This character file is larger than ${CHARACTER_FILE_BYTES / 1024} kB.`);
  let spec: unknown;
  try {
    spec = JSON.parse(text);
  } catch (e) {
    throw new Error(`This character file is not JSON: ${e instanceof Error ? e.message : String(e)}.`);
  }
  if (spec === null || typeof spec !== 'object' || Array.isArray(spec)) throw new Error('This character file is not a JSON object.');
  return spec as Record<string, unknown>;
}

/** Where the characters opened from files are kept between visits: a JSON array of their JSON. */
export const CHARACTER_FILES_KEY = 'glimpse.characters.v1';

interface Store {
  getItem(key: string): string | null;
  setItem(key: string, value: string): void;
}

/**
 * Keeps every character opened from a file, so its takes and the choice of it survive a reload.
 * What the store held that this visit could not read stays there.
 */
export function keepCharacterFiles(store: Store | null, files: CharacterFiles<unknown>): void {
  if (!store) return;
  const names = new Set(files.fileNames());
  const stored = storedList(store);
  const unread = (typeof stored === 'string' ? [] : stored).filter((json) => !names.has(nameIn(json) ?? ''));
  store.setItem(CHARACTER_FILES_KEY, JSON.stringify([...unread, ...files.fileNames().map((n) => files.fileJson(n))]));
}

/** What the store keeps: the list, or why it cannot be read. */
function storedList(store: Store | null): unknown[] | string {
  const text = store?.getItem(CHARACTER_FILES_KEY) ?? null;
  if (text === null) return [];
  let list: unknown;
  try {
    list = JSON.parse(text);
  } catch {
    return 'The characters kept from files are damaged; open the files again.';
  }
  return Array.isArray(list) ? list : 'The characters kept from files are in a form this version does not read; open the files again.';
}

function nameIn(json: unknown): string | null {
  try {
    const name = typeof json === 'string' ? (JSON.parse(json) as { name?: unknown }).name : null;
    return typeof name === 'string' ? name : null;
  } catch {
    return null;
  }
}

/** Registers the kept characters; returns a sentence for each that could not be (kept in the store all the same). */
export function restoreCharacterFiles(store: Store | null, files: CharacterFiles<unknown>): string[] {
  const list = storedList(store);
  if (typeof list === 'string') return [list];
  const problems: string[] = [];
  for (const json of list) {
    try {
      const name = nameIn(json);
      if (typeof json !== 'string' || name === null) throw new Error('it is not a character’s JSON with a name');
      files.adopt(name, json);
    } catch (e) {
      problems.push(`A character kept from a file could not be opened: ${e instanceof Error ? e.message : String(e)}`);
    }
  }
  return problems;
}
