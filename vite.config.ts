import { defineConfig, type Plugin } from 'vitest/config';
import { fileURLToPath } from 'node:url';
import { VitePWA } from 'vite-plugin-pwa';
import { CSP } from './scripts/csp.mjs';
import { siteBase } from './scripts/site-base.mjs';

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

/**
 * Installable and offline: a Workbox service worker precaches everything the site is made of (the
 * app, the physics' wasm, the rollout worker, the gallery), so after one visit it loads and
 * performs with the network off. It waits when a new version arrives (no skipWaiting, no
 * clientsClaim): web/ui/updates.ts announces it and only the performer's Reload swaps it, never a
 * performance in progress. Registered by that module (injectRegister false): the plugin's own
 * registration would be an inline script, which the policy forbids.
 */
function offline(): Plugin[] {
  return VitePWA({
    registerType: 'prompt',
    injectRegister: false,
    manifestFilename: 'manifest.webmanifest',
    manifest: {
      name: 'Glimpse',
      short_name: 'Glimpse',
      description: 'Perform with a physically simulated character, helped by predictive feedback.',
      start_url: './',
      scope: './',
      display: 'standalone',
      background_color: '#10151d',
      theme_color: '#10151d',
      icons: [
        { src: 'icons/icon-192.png', sizes: '192x192', type: 'image/png' },
        { src: 'icons/icon-512.png', sizes: '512x512', type: 'image/png' },
        { src: 'icons/icon-512.png', sizes: '512x512', type: 'image/png', purpose: 'maskable' },
        { src: 'icons/icon.svg', sizes: 'any', type: 'image/svg+xml' },
      ],
    },
    workbox: {
      globPatterns: ['**/*.{js,css,html,wasm,svg,png,json,link,webmanifest}'],
      // the physics is one file well over Workbox's 2 MiB default would allow for, should it grow
      maximumFileSizeToCacheInBytes: 8 * 1024 * 1024,
      // ?embed and any other query is the same page; the fragment (#r=…) never reaches the worker
      navigateFallback: 'index.html',
      ignoreURLParametersMatching: [/.*/],
      cleanupOutdatedCaches: true,
      skipWaiting: false,
      clientsClaim: false,
      // the runtime inside sw.js rather than a second file imported at install time
      inlineWorkboxRuntime: true,
      // Workbox follows NODE_ENV otherwise, and a build under vitest (the browser tests') would ship its debug build
      mode: 'production',
      sourcemap: false,
    },
  });
}

export default defineConfig({
  plugins: [cspMeta(), offline()],
  root: here('./web'),
  publicDir: here('./public'),
  // './' serves from any path; GLIMPSE_BASE=/glimpse/ fixes an absolute one (GitHub Pages' project sites)
  base: siteBase(process.env.GLIMPSE_BASE),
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
