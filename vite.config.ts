import { defineConfig } from 'vitest/config';
import { fileURLToPath } from 'node:url';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));

export default defineConfig({
  root: here('./web'),
  publicDir: here('./public'),
  base: './',
  resolve: {
    alias: [
      // lil-gui's package "exports" lists only its scripts; the panel imports its stylesheet as a file
      // (injectStyles: false), so the site needs no inline <style> under its CSP
      { find: /^lil-gui\/dist\/lil-gui\.css$/, replacement: here('./node_modules/lil-gui/dist/lil-gui.css') },
    ],
  },
  build: {
    outDir: here('./dist'),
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
