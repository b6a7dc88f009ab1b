// The shipped site: built for a sub-path (GLIMPSE_BASE=/glimpse/, as on GitHub Pages) it performs,
// predicts and shares from there; after one visit its service worker has precached it, so with
// the network off a reload still performs and predicts.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import type { Page } from 'playwright-core';
import { describe, expect, inject, test } from 'vitest';
import { advance, browserSuite, manualClock, moveToInput, open, playToEnd, reveal, until, type App } from './browser';
import { CSP, E2E_BASE } from './global-setup';

const DIST = (file: string) => fileURLToPath(new URL(`../../${process.env.GLIMPSE_DIST ?? 'dist'}/${file}`, import.meta.url));

const suite = browserSuite();

/** Performs a little under the manual clock: stretch, crouch, stretch; the state after. */
async function performSome(a: App) {
  await manualClock(a);
  const before = await a.state();
  for (const v of [0.9, 0.1, 0.9]) {
    await moveToInput(a, 0.5, v, 3);
    await advance(a, { frames: 20 });
  }
  const after = await a.state();
  expect(after.steps).toBeGreaterThan(before.steps);
  expect(after.recording.events).toBeGreaterThan(before.recording.events);
  expect(after.hash).not.toBe(before.hash);
  return after;
}

/** The predictions answer the state on the stage (a set drawn, with miniatures). */
async function predicts(a: App): Promise<void> {
  const s = await until(a, (s) => s.generation !== null && s.predictions.length > 0 && s.predictions.some((p) => p.drawn), 'a drawn set of predictions', 15_000);
  expect(s.predictionsOn).toBe(true);
}

/** The app after a reload: the handle is back and the loop has drawn a frame. */
async function reloaded(page: Page): Promise<void> {
  await page.reload();
  await page.waitForFunction(() => (window.glimpse?.state().time ?? 0) > 0, undefined, { timeout: 20_000 });
}

describe('the site under a sub-path', () => {
  test('served under /glimpse/, it performs, predicts, and shares a link that opens there', async () => {
    const a = await suite.open();
    const base = new URL(inject('baseURL'));
    expect(base.pathname).toBe(E2E_BASE);
    expect(new URL(a.page.url()).pathname).toBe(E2E_BASE);
    // the scripts, the wasm and the worker all came from under the sub-path (a 404 would be a problem logged)
    const loaded = await a.page.evaluate(() => performance.getEntriesByType('resource').map((e) => new URL(e.name).pathname));
    expect(loaded.some((p) => /\/assets\/physics_wasm_bg-[\w-]+\.wasm$/.test(p))).toBe(true);
    expect(loaded.some((p) => /\/assets\/rollout\.worker-[\w-]+\.js$/.test(p))).toBe(true);
    for (const p of loaded) expect(p.startsWith(E2E_BASE)).toBe(true);
    expect((await a.state()).budget?.workers ?? 0).toBeGreaterThan(0);
    await predicts(a);
    await performSome(a);
    // the gallery is fetched from under the sub-path too
    const pieces = await reveal(a, a.page.locator('#panel .pn-list button'));
    expect(await pieces.textContent()).toMatch(/\(\w+\)/);

    await a.page.keyboard.press('Space');
    await until(a, (s) => s.paused, 'paused');
    const url = await a.page.evaluate(() => window.glimpse!.shareUrl());
    expect(url.startsWith(`${base.origin}${E2E_BASE}#r=`)).toBe(true);
    const b = await open(suite.browser(), { hash: new URL(url).hash });
    try {
      expect(new URL(b.page.url()).pathname).toBe(E2E_BASE);
      const end = await playToEnd(b);
      expect(end.player!.verdict).toBe('exact');
      expect(end.player!.endHash).toBe((await a.state()).hash);
      expect(b.problems).toEqual([]);
    } finally {
      await b.close();
    }
  });

  test('the web manifest is linked, under the sub-path, with icons that load', async () => {
    const a = await suite.open();
    const href = await a.page.getAttribute('link[rel="manifest"]', 'href');
    expect(href).toBe(`${E2E_BASE}manifest.webmanifest`);
    const manifest = await a.page.evaluate(async (h) => (await fetch(h)).json(), href!);
    expect(manifest).toMatchObject({ name: 'Glimpse', display: 'standalone', start_url: './', scope: './' });
    const sizes = (manifest.icons as { sizes: string }[]).map((i) => i.sizes);
    expect(sizes).toEqual(expect.arrayContaining(['192x192', '512x512']));
    for (const icon of manifest.icons as { src: string; type: string }[]) {
      const got = await a.page.evaluate(async (u) => {
        const r = await fetch(u);
        return { ok: r.ok, type: r.headers.get('content-type') ?? '', bytes: (await r.arrayBuffer()).byteLength };
      }, new URL(icon.src, new URL(href!, a.page.url())).href);
      expect(got.ok).toBe(true);
      expect(got.type).toContain(icon.type);
      expect(got.bytes).toBeGreaterThan(300);
    }
  });
});

describe('offline', () => {
  test('the service worker keeps to the policy: one file of the site’s own, no eval, no script imported', () => {
    const sw = readFileSync(DIST('sw.js'), 'utf8');
    expect(sw).not.toMatch(/\beval\(|new Function\(/);
    // the Workbox runtime is inlined: no second script imported, from anywhere
    expect(sw).not.toMatch(/importScripts\(/);
    // it waits for the performer's Reload rather than taking over
    expect(sw).toContain('SKIP_WAITING');
    expect(sw).not.toMatch(/self\.skipWaiting\(\)\s*[;,]\s*self\.clients|clients\.claim\(\)/);
  });

  test('after one visit, with the network off, a reload still performs and predicts', async () => {
    // a context of the test's own, so the reload keeps the worker; the suite closes its page after
    const context = await suite.browser().newContext({ viewport: { width: 1280, height: 720 } });
    {
      const a = await suite.open({ context });
      // the first visit installs the worker; it is active once everything is precached
      const cached = await a.page.evaluate(async () => {
        const reg = await navigator.serviceWorker.ready;
        const w = reg.active!;
        if (w.state !== 'activated') await new Promise((r) => w.addEventListener('statechange', () => w.state === 'activated' && r(null)));
        const urls: string[] = [];
        for (const name of await caches.keys()) for (const req of await (await caches.open(name)).keys()) urls.push(new URL(req.url).pathname);
        return { scope: new URL(reg.scope).pathname, urls };
      });
      expect(cached.scope).toBe(E2E_BASE);
      for (const want of [/\/index\.html$/, /\.wasm$/, /rollout\.worker-[\w-]+\.js$/, /gallery\/index\.json$/, /\.link$/, /manifest\.webmanifest$/]) {
        expect(cached.urls.some((u) => want.test(u)), `${want} precached`).toBe(true);
      }

      await context.setOffline(true);
      const fromNetwork: string[] = [];
      a.page.on('response', (r) => {
        if (!r.fromServiceWorker()) fromNetwork.push(r.url());
      });
      await reloaded(a.page);
      expect(await a.page.evaluate(() => navigator.onLine)).toBe(false);
      expect(await a.page.evaluate(() => navigator.serviceWorker.controller !== null)).toBe(true);
      expect(fromNetwork.filter((u) => u.startsWith('http'))).toEqual([]);
      // the page the worker served is the built one, policy and all
      expect(await a.page.getAttribute('meta[http-equiv="Content-Security-Policy"]', 'content')).toBe(CSP);
      // the returning performer's input is held where the character is: take it and perform
      await predicts(a);
      await performSome(a);
      await predicts(a);
      // the gallery is there too
      await reveal(a, a.page.locator('#panel .pn-list button'));
      expect(await a.page.locator('#panel .pn-list button').count()).toBeGreaterThanOrEqual(4);
      expect((await a.state()).notice).toBeNull();
    }
  });
});
