// Builds the site into dist/ and serves it with `vite preview` on a free port for the browser tests,
// under a sub-path (/glimpse/, as on GitHub Pages: the build's GLIMPSE_BASE), so every test also
// checks that links, workers, the wasm and the gallery are right away from the host's root.
// The server sends no policy header of its own: the Content-Security-Policy is the one the build
// puts in index.html as a <meta http-equiv> (what any static host will serve), so an inline script,
// an injected <style> or an unexpected fetch is a violation and fails the tests.
import { createServer } from 'node:net';
import { fileURLToPath } from 'node:url';
import { build, preview } from 'vite';
import type { TestProject } from 'vitest/node';
import { CSP } from '../../scripts/csp.mjs';

declare module 'vitest' {
  export interface ProvidedContext {
    baseURL: string;
  }
}

export { CSP };

/** The path the site is built for and served under in the browser tests. */
export const E2E_BASE = '/glimpse/';

const root = fileURLToPath(new URL('../..', import.meta.url));

function freePort(): Promise<number> {
  return new Promise((resolve, reject) => {
    const srv = createServer();
    srv.once('error', reject);
    srv.listen(0, '127.0.0.1', () => {
      const addr = srv.address();
      srv.close(() => (typeof addr === 'object' && addr ? resolve(addr.port) : reject(new Error('no port'))));
    });
  });
}

export default async function setup(project: TestProject): Promise<() => Promise<void>> {
  const configFile = `${root}/vite.config.ts`;
  // the documented way to build for a sub-path (vite.config.ts reads it)
  process.env.GLIMPSE_BASE = E2E_BASE;
  await build({ configFile, logLevel: 'warn' });
  const port = await freePort();
  const server = await preview({
    configFile,
    logLevel: 'warn',
    preview: { host: '127.0.0.1', port, strictPort: true, open: false },
  });
  const url = server.resolvedUrls?.local[0] ?? `http://127.0.0.1:${port}${E2E_BASE}`;
  if (!url.endsWith(E2E_BASE)) throw new Error(`vite preview serves at ${url}, not under ${E2E_BASE}`);
  project.provide('baseURL', url);
  console.log(`[e2e] serving dist/ at ${url}`);
  return async () => {
    await server.close();
  };
}
