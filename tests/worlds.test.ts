// Worlds in the front end: a recording carries its world (an old link without one is flat, an
// unknown world is refused in words), a replay needs a Sim in that world, the rollout workers make
// their Sims in the world the request names so a prediction on terrain is the live simulation's
// future to the bit, and the session and a challenge put the character in a world.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { beforeAll, describe, expect, it } from 'vitest';
import { LiveChallenge } from '../web/core/challenges/live-challenge';
import { defaultSettings, Preferences } from '../web/core/preferences';
import { decode, encode, fromFragment, quantise, replay, toFragment, worldOf, type Recording } from '../web/core/recording';
import { Session } from '../web/core/session';
import { simPhysics } from '../web/core/sim-physics';
import { surfaceAt, worldShape } from '../web/core/world';
import { Sim } from '../web/physics';
import { createContext, handleRequest, wasmPhysics } from '../web/workers/rollout';
import type { ResultsReply } from '../web/workers/protocol';
import { perform } from './support/performer';
import { loadWasm } from './support/wasm';

const wasmBytes = () => readFileSync(fileURLToPath(new URL('../physics-wasm/pkg/physics_wasm_bg.wasm', import.meta.url)));
const hop = (): Recording => perform({ file: 'x', title: 'a hop', character: 'luxo', mapping: 'hop', world: 'steps', balance: false, script: [[0.5, 0.5, 0.3], [0.6, 0.0, 0.4, 0.2], [0.6, 1.0, 0.15], [0.5, 0.3, 0.5]] });

beforeAll(loadWasm);

describe('a recording and its world', () => {
  it('carries the world it was performed in through the link, and replays only in it', async () => {
    const rec = hop();
    expect(rec.world).toBe('steps');
    const back = await fromFragment(await toFragment(rec), { characters: Sim.characters(), worlds: Sim.worlds() });
    expect(back.world).toBe('steps');
    expect(back).toEqual(rec);
    const sim = Sim.withWorld('luxo', 'steps');
    expect(replay(back, sim)).toMatchObject({ matched: true });
    sim.free();
    const flat = new Sim('luxo');
    expect(() => replay(back, flat)).toThrow(/performed in the world "steps", but the simulation is in "flat"/);
    flat.free();
  });

  it('an old link without a world is on the flat ground; an unknown world or an explicit flat is refused in words', async () => {
    const old = await fromFragment(readFileSync(fileURLToPath(new URL('../public/gallery/luxo-hop.link', import.meta.url)), 'utf8').trim());
    expect(old.world).toBeUndefined();
    expect(worldOf(old)).toBe('flat');
    const moon = { ...hop(), world: 'moon' };
    const bytes = await encode(moon);
    await expect(decode(bytes, { worlds: Sim.worlds() })).rejects.toMatchObject({ code: 'world', message: expect.stringMatching(/set in the world "moon", which this version of Glimpse does not have \(it has box, flat, ramp-gap, steps\)/) });
    await expect(encode({ ...hop(), world: 'flat' })).rejects.toMatchObject({ code: 'invalid', message: expect.stringMatching(/the flat ground is no world field/) });
  });
});

describe('predictions on terrain', () => {
  it('a worker rollout in the request\'s world reaches exactly the live simulation\'s state, and the terrain shapes it', async () => {
    const ctx = createContext(wasmPhysics);
    expect((await handleRequest({ id: 1, type: 'init', module: wasmBytes() }, ctx)).reply).toEqual({ id: 1, type: 'ready' });
    // Luxo on the first step, hopping forward towards the second
    const live = Sim.withWorld('luxo', 'steps');
    live.placeCom(0.55, live.com()[1]! + 0.062);
    live.step(60);
    const snapshot = live.snapshot();
    const [u, v] = [quantise(0.62), quantise(1.0)];
    const msg = { id: 2, type: 'rollout', generation: 1, character: 'luxo', world: 'steps', snapshot: snapshot.slice(), seconds: 0.6, strobeEvery: 0, samples: [{ index: 0, u, v }] };
    const reply = (await handleRequest(msg, ctx)).reply as ResultsReply;
    const result = reply.results[0]!;
    expect('hash' in result).toBe(true);
    live.setInput(u, v);
    live.step(Math.round(0.6 / live.dt));
    expect('hash' in result && result.hash).toBe(live.stateHash());
    // the same state asked of a flat world's Sim is refused, naming the world
    const flatMsg = { ...msg, id: 3, world: undefined, snapshot: snapshot.slice() };
    expect((await handleRequest(flatMsg, ctx)).reply).toMatchObject({ type: 'error', message: expect.stringMatching(/in world 'steps', not in world 'flat'/) });
    // the steps bear it: on the flat ground the same start and hop end lower
    const flat = new Sim('luxo');
    flat.placeCom(0.55, flat.com()[1]! + 0.062);
    flat.step(60);
    flat.setInput(u, v);
    flat.step(Math.round(0.6 / flat.dt));
    expect(Math.abs(live.com()[1]! - flat.com()[1]!)).toBeGreaterThan(0.01);
    live.free();
    flat.free();
  });
});

describe('the session in a world', () => {
  it('setCharacter takes a world and keeps it; a challenge puts its character in its world; state() says which', () => {
    const session = new Session(simPhysics, new Preferences(defaultSettings()));
    expect(session.state().world).toBe('flat');
    session.setCharacter('luxo', 'steps');
    expect(session.state()).toMatchObject({ character: 'luxo', world: 'steps' });
    expect(session.timeline.recording().world).toBe('steps');
    session.reset();
    session.setCharacter('biped');
    expect(session.state()).toMatchObject({ character: 'biped', world: 'steps' });
    const challenges = new LiveChallenge(session, null);
    challenges.choose('biped-box');
    expect(session.state()).toMatchObject({ character: 'biped', world: 'box' });
    expect(challenges.state()).toMatchObject({ id: 'biped-box', world: 'box', attempt: 1 });
    challenges.choose('luxo-high-hop');
    expect(session.state().world).toBe('flat');
    // what the stage draws of it: the box's top is 10 cm up
    const shape = worldShape(Sim.withWorld('biped', 'box'));
    expect(shape?.polygons).toHaveLength(1);
    expect(surfaceAt(shape, 0.5)).toBeCloseTo(0.1, 12);
    expect(surfaceAt(shape, 0)).toBe(0);
    challenges.dispose();
    session.dispose();
  });
});
