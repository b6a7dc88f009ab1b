// Browser tests: vitest drives Debian's Chromium (playwright-core) against the production build,
// served by `vite preview`. The global setup builds the site first, so what is tested is what ships.
import { fileURLToPath } from 'node:url';
import { defineConfig } from 'vitest/config';

export default defineConfig({
  test: {
    root: fileURLToPath(new URL('../..', import.meta.url)),
    include: ['tests/e2e/**/*.e2e.ts'],
    globalSetup: ['tests/e2e/global-setup.ts'],
    // one browser at a time: the machine has two cores and the tests measure motion over real time
    fileParallelism: false,
    // a hang still fails; a loaded 2-core machine meets this with a wide margin
    testTimeout: 120_000,
    hookTimeout: 90_000,
    reporters: ['verbose'],
  },
});
