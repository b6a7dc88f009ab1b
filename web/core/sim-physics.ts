// The real physics in the shape a Session takes (tests swap in fakes through the same interface).
import { Sim } from '../physics';
import type { Physics } from './session';

export const simPhysics: Physics = {
  characters: () => Sim.characters(),
  characterSpec: (name) => Sim.characterSpec(name),
  create: (name) => new Sim(name),
};
