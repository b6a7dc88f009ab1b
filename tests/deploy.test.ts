// The static deployment: the GitHub Pages workflow (parsed, and its steps checked against what a
// developer runs) and the base path the build takes from GLIMPSE_BASE.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, test } from 'vitest';
import { parse } from 'yaml';
import { siteBase } from '../scripts/site-base.mjs';

const root = (p: string) => fileURLToPath(new URL(`../${p}`, import.meta.url));

interface Step { uses?: string; run?: string; with?: Record<string, unknown>; env?: Record<string, string>; id?: string }
interface Job { 'runs-on': string; needs?: string; steps: Step[]; environment?: { name: string } }
interface Workflow { on: Record<string, unknown>; permissions: Record<string, string>; jobs: Record<string, Job> }

describe('the GitHub Pages workflow', () => {
  const wf = parse(readFileSync(root('.github/workflows/pages.yml'), 'utf8'), { strict: true, uniqueKeys: true }) as Workflow;

  test('runs on a push to main and by hand, with the permissions Pages needs', () => {
    expect(wf.on).toHaveProperty('push.branches', ['main']);
    expect(wf.on).toHaveProperty('workflow_dispatch');
    expect(wf.permissions).toEqual({ contents: 'read', pages: 'write', 'id-token': 'write' });
  });

  test('builds with the developers’ set-up and npm run build, for the project site’s sub-path', () => {
    const steps = wf.jobs.build!.steps;
    const runs = steps.map((s) => s.run).filter(Boolean);
    expect(runs).toEqual(['bash scripts/setup.sh', 'npm run build']);
    const build = steps.find((s) => s.run === 'npm run build')!;
    expect(build.env?.GLIMPSE_BASE).toBe('/${{ github.event.repository.name }}/');
    // the set-up needs the sources and node before it, and the upload comes after the build
    const at = (uses: string) => steps.findIndex((s) => s.uses?.startsWith(uses));
    const setup = steps.findIndex((s) => s.run === 'bash scripts/setup.sh');
    expect(at('actions/checkout@')).toBeLessThan(setup);
    expect(at('actions/setup-node@')).toBeLessThan(setup);
    const upload = steps[at('actions/upload-pages-artifact@')]!;
    expect(steps.indexOf(upload)).toBeGreaterThan(steps.indexOf(build));
    // what vite.config.ts builds into when GLIMPSE_DIST is not set
    expect(upload.with?.path).toBe('dist');
  });

  test('deploys the uploaded site after the build', () => {
    const deploy = wf.jobs.deploy!;
    expect(deploy.needs).toBe('build');
    expect(deploy.environment?.name).toBe('github-pages');
    expect(deploy.steps.map((s) => s.uses?.split('@')[0])).toEqual(['actions/deploy-pages']);
  });

  test('every action is pinned to a major version', () => {
    for (const job of Object.values(wf.jobs)) for (const s of job.steps) if (s.uses) expect(s.uses).toMatch(/^[\w-]+\/[\w-]+@v\d+$/);
  });
});

describe('the base path (GLIMPSE_BASE)', () => {
  test('unset, the site is relative: it serves from / and from any other path', () => {
    expect(siteBase(undefined)).toBe('./');
    expect(siteBase('')).toBe('./');
  });

  test('an absolute path is taken as it is', () => {
    expect(siteBase('/glimpse/')).toBe('/glimpse/');
    expect(siteBase('/')).toBe('/');
    expect(siteBase('/a/b.c/')).toBe('/a/b.c/');
  });

  test('anything else is refused with the reason, before a broken site is built', () => {
    for (const bad of ['glimpse', '/glimpse', 'glimpse/', './x/', '/a b/', 'https://example.org/']) expect(() => siteBase(bad)).toThrow(/GLIMPSE_BASE must be an absolute path/);
  });
});
