// The golden scripted sequences of physics-wasm/tests/golden.json, played through the JS boundary
// of the wasm build: the hash must equal the one the native and the wasm Rust tests pin, so
// native, wasm-in-Rust and wasm-from-JS all agree to the bit. The test-only characters
// (physics-wasm/tests/characters/) come in through Sim.fromJson, the way a character from outside
// the build would.
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { Sim, withSim } from '../web/physics';
import { loadWasm } from './support/wasm';

type Script = { steps: [number, number, number][]; mirrorAt: number[]; hash: string };
const golden = JSON.parse(readFileSync(new URL('../physics-wasm/tests/golden.json', import.meta.url), 'utf8')) as {
  scripts: Record<string, Script>;
  testOnly: Record<string, Script>;
};
const testCharacter = (name: string) =>
  readFileSync(new URL(`../physics-wasm/tests/characters/${name}.json`, import.meta.url), 'utf8');

/** golden.json's script played on `sim`; the state hash it ends in */
function play(sim: Sim, script: Script): string {
  let mirror = false;
  script.steps.forEach(([u, v, n], i) => {
    if (script.mirrorAt.includes(i)) {
      mirror = !mirror;
      sim.setMirror(mirror);
    }
    sim.setInput(u, v);
    sim.step(n);
  });
  return sim.stateHash();
}


beforeAll(loadWasm);

describe('determinism across the JS boundary', () => {
  for (const [name, script] of Object.entries(golden.scripts)) {
    it(`${name}: the scripted sequence ends in the pinned hash`, () => {
      const hash = withSim(name, (sim) => play(sim, script));
      expect(hash).toMatch(/^[0-9a-f]{16}$/);
      expect(hash).toBe(script.hash);
    });
  }

  for (const [name, script] of Object.entries(golden.testOnly)) {
    it(`${name} (test-only, from its JSON): the scripted sequence ends in the pinned hash, twice`, () => {
      const hashes = [0, 1].map(() => {
        const sim = Sim.fromJson(testCharacter(name));
        try {
          return play(sim, script);
        } finally {
          sim.free();
        }
      });
      expect(hashes).toEqual([script.hash, script.hash]);
    });
  }

  it('a character JSON the simulator cannot read is refused with the field named', () => {
    const spec = JSON.parse(testCharacter('stilts')) as { joints: { parent: string }[] };
    spec.joints[0]!.parent = 'nobody';
    expect(() => Sim.fromJson(JSON.stringify(spec))).toThrow(/nobody/);
    expect(() => Sim.fromJson('{ not json')).toThrow(/JSON|json|expected/);
  });

  it('a malformed snapshot throws a clear error and changes nothing', () => {
    withSim('luxo', (sim) => {
      sim.step(30);
      const good = sim.snapshot();
      const before = sim.stateHash();
      const bad = good.slice();
      bad[40] ^= 0x10;
      expect(() => sim.restore(bad)).toThrow(/restore: snapshot is corrupt/);
      expect(() => sim.restore(good.slice(0, 10))).toThrow(/too short/);
      expect(sim.stateHash()).toBe(before);
      expect(() => new Sim('teapot')).toThrow(/unknown character 'teapot'.*luxo/);
    });
  });
});
