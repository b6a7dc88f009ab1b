// The rollout worker's own code (web/workers/rollout.ts) in Node, initialised with the real wasm
// module as a Worker is, and the Sims a test makes, freed after each test.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { beforeAll, expect } from 'vitest';
import type { Sim } from '../../web/physics';
import { createContext, handleRequest, type RolloutContext } from '../../web/workers/rollout';
import { freedAfterEach } from './sims';
import { loadWasm } from './wasm';

export function rolloutHarness(): { ctx(): RolloutContext; track(s: Sim): Sim } {
  let ctx: RolloutContext | null = null;
  const { track } = freedAfterEach();
  beforeAll(async () => {
    await loadWasm();
    ctx = createContext();
    const bytes = readFileSync(fileURLToPath(new URL('../../physics-wasm/pkg/physics_wasm_bg.wasm', import.meta.url)));
    expect((await handleRequest({ id: 1, type: 'init', module: await WebAssembly.compile(bytes) }, ctx)).reply.type).toBe('ready');
  });
  return {
    ctx: () => ctx!,
    track: (s) => track(s),
  };
}
