// The physics as core sees it: one type shaped like the generated wasm `Sim` (web/physics.ts),
// and the module's static side. Every consumer names what it uses as a Pick<> of PhysicsSim, so a
// test's stand-in implements just that, and a method the Sim gains is known here at once.
import type { Sim } from '../physics';

/** The generated Sim's instance side (its string-named members; disposal glue left out). */
export type PhysicsSim = { [K in keyof Sim as K extends string ? K : never]: Sim[K] };

/**
 * The physics module: its characters, their data, a constructor (of a Sim, or the part a consumer
 * uses) in a world (absent: the flat ground), and the worlds it has.
 */
export interface Physics<S = PhysicsSim> {
  characters(): string[];
  characterSpec(name: string): string;
  create(name: string, world?: string): S;
  worlds?(): string[];
  /** a character opened from a file: its JSON, which recordings and rollout requests carry (character-files.ts) */
  fileJson?(name: string): string | undefined;
  /** registers the character a recording carries, under its recorded name; throws why it cannot */
  adopt?(name: string, json: string): void;
}
