// The only importer of physics-wasm/pkg. One compiled WebAssembly.Module serves the main thread and
// every worker (workers receive it by postMessage); Node tests pass the .wasm bytes instead.
import init, { Judge, Sim, type SimLimits } from '../physics-wasm/pkg/physics_wasm.js';

export { Judge, Sim, type SimLimits };

let limits: SimLimits | null = null;

/**
 * The physics' own limits (Sim.limits(): mappings, grid size, name bytes, gain range, rollout
 * header …), read once: the front end checks against these, never against copies of them. The
 * physics must be initialised first.
 */
export function physicsLimits(): SimLimits {
  return (limits ??= Sim.limits());
}

let initialised: Promise<void> | null = null;

/** Compiles the wasm module (browser), once. */
export async function compilePhysics(): Promise<WebAssembly.Module> {
  const url = new URL('../physics-wasm/pkg/physics_wasm_bg.wasm', import.meta.url);
  const response = await fetch(url);
  if (!response.ok) throw new Error(`physics: could not load ${url} (${response.status})`);
  return WebAssembly.compile(await response.arrayBuffer());
}

/** Instantiates the physics from a compiled module or the .wasm bytes; later calls reuse the first. */
export function initPhysics(source: WebAssembly.Module | BufferSource): Promise<void> {
  if (!initialised) initialised = init({ module_or_path: source }).then(() => undefined);
  return initialised;
}

/** Frees a Sim whatever happens in `use` (wasm memory is not garbage-collected). */
export function withSim<T>(character: string, use: (sim: Sim) => T): T {
  const sim = new Sim(character);
  try {
    return use(sim);
  } finally {
    sim.free();
  }
}
