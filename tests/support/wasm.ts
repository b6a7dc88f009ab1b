// Node tests load the same wasm build the browser uses, from its bytes.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { initPhysics } from '../../web/physics';

export async function loadWasm(): Promise<void> {
  const bytes = readFileSync(fileURLToPath(new URL('../../physics-wasm/pkg/physics_wasm_bg.wasm', import.meta.url)));
  await initPhysics(bytes);
}
