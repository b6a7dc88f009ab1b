// The real physics as core takes it (tests swap in fakes through the same interface): the
// built-in characters and those opened from files, through one registry.
import { Sim } from '../physics';
import { CharacterFiles } from './character-files';
import type { Physics } from './physics-port';

const flat = (world: string | undefined) => world === undefined || world === 'flat';

const builtIn: Physics = {
  characters: () => Sim.characters(),
  characterSpec: (name) => Sim.characterSpec(name),
  create: (name, world) => (flat(world) ? new Sim(name) : Sim.withWorld(name, world!)),
  worlds: () => Sim.worlds(),
};

export const simPhysics = new CharacterFiles(builtIn, (json, world) => (flat(world) ? Sim.fromJson(json) : Sim.fromJsonWithWorld(json, Sim.worldSpec(world!))));
