// Sims live in wasm memory, which the garbage collector does not see: every Sim a test makes
// through this is freed after the test, whatever happens in it.
import { afterEach } from 'vitest';
import { Sim } from '../../web/physics';

/** Call at a test file's top level; the returned functions make Sims that are freed after each test (or at freeNow, for a test that makes many). */
export function freedAfterEach(): { sim(character: string): Sim; track<T extends { free(): void }>(s: T): T; freeNow(): void } {
  const made: { free(): void }[] = [];
  const freeNow = () => {
    for (const s of made.splice(0)) s.free();
  };
  afterEach(freeNow);
  const track = <T extends { free(): void }>(s: T): T => (made.push(s), s);
  return { sim: (character) => track(new Sim(character)), track, freeNow };
}
