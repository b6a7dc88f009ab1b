// Characters opened from files (core/character-files.ts): the registry every part reads, the
// reasons a file is refused, recordings that carry the character, the workers building the same
// model, and keeping them for the next visit. Real wasm throughout.
import { beforeAll, describe, expect, it } from 'vitest';
import { CHARACTER_FILES_KEY, CharacterFiles, characterName, keepCharacterFiles, restoreCharacterFiles } from '../web/core/character-files';
import type { Physics } from '../web/core/physics-port';
import { decode, encode, quantise, Recorder, replay, RecordingError, startRecording } from '../web/core/recording';
import { Sim } from '../web/physics';
import { createContext, handleRequest } from '../web/workers/rollout';
import type { ResultsReply } from '../web/workers/protocol';
import { MemoryStorage } from './support/storage';
import { loadWasm } from './support/wasm';
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

const builtIn: Physics<Sim> = { characters: () => Sim.characters(), characterSpec: (n) => Sim.characterSpec(n), create: (n) => new Sim(n) };
const registry = () => new CharacterFiles<Sim>(builtIn, (json) => Sim.fromJson(json));

/** Luxo with a base half as heavy again, called `name`. */
function heavyLuxo(name = 'heavy-lamp'): string {
  const spec = JSON.parse(Sim.characterSpec('luxo')) as { name: string; links: { name: string; mass: number }[] };
  spec.name = name;
  spec.links[0]!.mass *= 1.5;
  return JSON.stringify(spec);
}

/** The state hash after `steps` steps holding (u, v) from the start. */
function hashAfter(sim: Sim, u: number, v: number, steps: number): string {
  sim.setInput(u, v);
  sim.step(steps);
  const h = sim.stateHash();
  sim.free();
  return h;
}

beforeAll(loadWasm);

describe('a character file', () => {
  it('joins the characters, and its Sim is its own model: another trajectory than the built-in one, the same as Sim.fromJson of its data', () => {
    const files = registry();
    const added = files.add(heavyLuxo());
    expect(added).toMatchObject({ name: 'heavy-lamp', given: 'heavy-lamp' });
    expect(files.characters()).toEqual([...Sim.characters(), 'heavy-lamp']);
    expect(JSON.parse(files.characterSpec('heavy-lamp')).links[0].mass).toBeCloseTo(0.525, 12);
    const sim = files.create('heavy-lamp');
    expect(sim.character).toBe('heavy-lamp');
    const ours = hashAfter(sim, 0.3, 0.7, 120);
    expect(ours).toBe(hashAfter(Sim.fromJson(added.json), 0.3, 0.7, 120));
    expect(ours).not.toBe(hashAfter(new Sim('luxo'), 0.3, 0.7, 120));
    expect(files.fileJson('heavy-lamp')).toBe(added.json);
    expect(files.fileJson('luxo')).toBeUndefined();
  });

  it('of a built-in name is known as <name>-file, and a name Glimpse cannot carry is made one', () => {
    const files = registry();
    expect(files.add(Sim.characterSpec('biped'))).toMatchObject({ name: 'biped-file', given: 'biped', renamed: 'that name is built in' });
    expect(files.create('biped-file').character).toBe('biped-file');
    expect(characterName('My Lamp #2')).toBe('my-lamp-2');
    expect(characterName('42')).toBe('character');
    expect(files.add(heavyLuxo('Big Lamp'))).toMatchObject({ name: 'big-lamp', renamed: 'a character name is lowercase letters, digits, - and _' });
    expect(files.add(heavyLuxo('Luxo')).renamed).toBe('a character name is lowercase letters, digits, - and _, and that name is built in');
    expect(files.add(heavyLuxo('lamp')).renamed).toBeUndefined();
  });

  it('is refused with the reason: not JSON, no name, too big, or what the physics says is wrong', () => {
    const files = registry();
    expect(() => files.add('{"name": "x",')).toThrow(/not JSON/);
    expect(() => files.add('[1, 2]')).toThrow(/not a JSON object/);
    expect(() => files.add('{"links": []}')).toThrow(/no "name"/);
    expect(() => files.add(JSON.stringify({ name: 'big', pad: 'x'.repeat(70_000) }))).toThrow(/larger than 64 kB/);
    const negative = JSON.parse(heavyLuxo()) as { links: { mass: number }[] };
    negative.links[1]!.mass = -1;
    expect(() => files.add(JSON.stringify(negative))).toThrow(/mass/);
    expect(() => files.add(JSON.stringify({ ...JSON.parse(heavyLuxo()), wings: 2 }))).toThrow(/wings/);
    // nothing was registered by the refusals
    expect(files.characters()).toEqual(Sim.characters());
  });
});

describe('a take of a character from a file', () => {
  function take(files: CharacterFiles<Sim>) {
    const sim = files.create('heavy-lamp');
    const rec: Recorder = startRecording(sim, new Map(), files.fileJson('heavy-lamp'));
    for (let i = 0; i < 60; i++) {
      rec.input(quantise(0.2 + i / 100), quantise(0.6), false);
      sim.step(3);
    }
    const out = rec.take({ name: 'heavy hop' });
    sim.free();
    return out;
  }

  it('carries the character in its bytes: another registry that never saw the file replays it to the same hash', async () => {
    const mine = registry();
    mine.add(heavyLuxo());
    const rec = take(mine);
    expect(rec.characterJson).toBe(mine.fileJson('heavy-lamp'));
    const back = await decode(await encode(rec), { characters: Sim.characters() });
    expect(back.characterJson).toBe(rec.characterJson);
    const theirs = registry();
    theirs.adopt(back.character, back.characterJson!);
    const sim = theirs.create(back.character);
    expect(replay(back, sim)).toMatchObject({ matched: true, steps: rec.endStep });
    sim.free();
  });

  it('is refused when what it carries is not the character it names, or when it carries nothing and the character is unknown', async () => {
    const mine = registry();
    mine.add(heavyLuxo());
    const rec = take(mine);
    await expect(encode({ ...rec, characterJson: heavyLuxo('other-lamp') })).rejects.toThrow(/names itself "other-lamp"/);
    const bare = await encode({ ...rec, characterJson: undefined });
    await expect(decode(bare, { characters: Sim.characters() })).rejects.toMatchObject({ code: 'character' });
    await expect(decode(bare, { characters: Sim.characters() })).rejects.toBeInstanceOf(RecordingError);
  });

  it('cannot replace a different character of the same name, nor take a built-in name', () => {
    const files = registry();
    files.add(heavyLuxo());
    const heavier = JSON.parse(files.fileJson('heavy-lamp')!) as { links: { mass: number }[] };
    heavier.links[0]!.mass = 0.6;
    expect(() => files.adopt('heavy-lamp', JSON.stringify(heavier))).toThrow(/is not the character "heavy-lamp" opened here/);
    expect(() => files.adopt('luxo', Sim.characterSpec('luxo'))).toThrow(/built-in/);
    // the same data again is no change
    expect(() => files.adopt('heavy-lamp', files.fileJson('heavy-lamp')!)).not.toThrow();
  });
});

describe('the workers', () => {
  it('build the file character from the JSON a request carries: a rollout reaches the hash the main Sim reaches', async () => {
    const files = registry();
    const { json } = files.add(heavyLuxo());
    const main = files.create('heavy-lamp');
    main.step(20);
    const snapshot = main.snapshot();
    main.rollout(0.4, 0.8, 0.3, 12);
    const expected = main.stateHash();
    main.free();
    const ctx = createContext();
    const bytes = readFileSync(fileURLToPath(new URL('../physics-wasm/pkg/physics_wasm_bg.wasm', import.meta.url)));
    await handleRequest({ id: 1, type: 'init', module: bytes }, ctx);
    const msg = { id: 2, type: 'rollout', generation: 1, character: 'heavy-lamp', characterJson: json, snapshot, seconds: 0.3, strobeEvery: 12, samples: [{ index: 0, u: 0.4, v: 0.8 }] };
    const reply = (await handleRequest(msg, ctx)).reply as ResultsReply;
    expect(reply.type).toBe('results');
    expect(reply.results[0]).toMatchObject({ index: 0, hash: expected });
    // without its data the worker cannot know the character, and says so
    const without = (await handleRequest({ ...msg, id: 3, characterJson: undefined }, ctx)).reply;
    expect(without).toMatchObject({ type: 'error' });
    expect(JSON.stringify(without)).toMatch(/heavy-lamp/);
  });
});

describe('kept for the next visit', () => {
  it('restores every character opened, and keeps what it could not read', () => {
    const store = new MemoryStorage();
    const files = registry();
    files.add(heavyLuxo());
    keepCharacterFiles(store, files);
    const next = registry();
    expect(restoreCharacterFiles(store, next)).toEqual([]);
    expect(next.characters()).toContain('heavy-lamp');
    expect(next.fileJson('heavy-lamp')).toBe(files.fileJson('heavy-lamp'));

    const broken = JSON.stringify({ ...JSON.parse(heavyLuxo('broken-lamp')), links: [] });
    store.setItem(CHARACTER_FILES_KEY, JSON.stringify([broken, files.fileJson('heavy-lamp')]));
    const third = registry();
    const problems = restoreCharacterFiles(store, third);
    expect(problems).toHaveLength(1);
    expect(problems[0]).toMatch(/could not be opened/);
    third.add(heavyLuxo('second-lamp'));
    keepCharacterFiles(store, third);
    const kept = JSON.parse(store.getItem(CHARACTER_FILES_KEY)!) as string[];
    expect(kept).toContain(broken);
    expect(kept.map((j) => JSON.parse(j).name)).toEqual(['broken-lamp', 'heavy-lamp', 'second-lamp']);
  });
});
