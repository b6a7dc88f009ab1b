// The real physics as core takes it (tests swap in fakes through the same interface): the
// built-in characters and those opened from files, through one registry.
import { Sim } from '../physics';
import { CharacterFiles } from './character-files';
import type { Physics } from './physics-port';

const builtIn: Physics = {
  characters: () => Sim.characters(),
  characterSpec: (name) => Sim.characterSpec(name),
  create: (name) => new Sim(name),
};

export const simPhysics = new CharacterFiles(builtIn, (json) => Sim.fromJson(json));
