// The golden scripted sequences of physics-wasm/tests/golden.json, played through the JS boundary
// of the wasm build: the hash must equal the one the native and the wasm Rust tests pin, so
// native, wasm-in-Rust and wasm-from-JS all agree to the bit.
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { Sim, withSim } from '../web/physics';
import { loadWasm } from './wasm';

type Script = { steps: [number, number, number][]; mirrorAt: number[]; hash: string };
const golden = JSON.parse(readFileSync(new URL('../physics-wasm/tests/golden.json', import.meta.url), 'utf8')) as {
  scripts: Record<string, Script>;
};

beforeAll(loadWasm);

describe('determinism across the JS boundary', () => {
  for (const [name, script] of Object.entries(golden.scripts)) {
    it(`${name}: the scripted sequence ends in the pinned hash`, () => {
      const hash = withSim(name, (sim) => {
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
      });
      expect(hash).toMatch(/^[0-9a-f]{16}$/);
      expect(hash).toBe(script.hash);
    });
  }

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
