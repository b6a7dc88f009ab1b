import { defineConfig, type Plugin } from 'vitest/config';
import { fileURLToPath } from 'node:url';
import { CSP } from './scripts/csp.mjs';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));

/**
 * The production Content-Security-Policy as a <meta http-equiv> first in the built index.html, so
 * any static host serves it (no header configuration needed). Build only: the dev server's module
 * graph (HMR, /@vite/client) needs what the policy forbids.
 */
function cspMeta(): Plugin {
  return {
    name: 'glimpse-csp-meta',
    apply: 'build',
    transformIndexHtml: () => [{ tag: 'meta', attrs: { 'http-equiv': 'Content-Security-Policy', content: CSP }, injectTo: 'head-prepend' }],
  };
}

export default defineConfig({
  plugins: [cspMeta()],
  root: here('./web'),
  publicDir: here('./public'),
  base: './',
  build: {
    // GLIMPSE_DIST: a separate build folder, so two browser-test runs on one machine do not share one
    outDir: process.env.GLIMPSE_DIST ? here(process.env.GLIMPSE_DIST) : here('./dist'),
    emptyOutDir: true,
    target: 'es2022',
  },
  server: { port: 5173, strictPort: false, fs: { allow: [here('.')] } },
  preview: { port: 4173, strictPort: false },
  worker: { format: 'es' },
  test: {
    root: here('.'),
    include: ['tests/**/*.test.ts'],
    exclude: ['tests/e2e/**', 'node_modules/**'],
    testTimeout: 60_000,
  },
});
