// The real physics as core takes it (tests swap in fakes through the same interface).
import { Sim } from '../physics';
import type { Physics } from './physics-port';

export const simPhysics: Physics = {
  characters: () => Sim.characters(),
  characterSpec: (name) => Sim.characterSpec(name),
  create: (name, world) => (world === undefined || world === 'flat' ? new Sim(name) : Sim.withWorld(name, world)),
  worlds: () => Sim.worlds(),
};
