// A new version of the site (core/updates.ts): announced once it waits, swapped only when the
// performer asks, the page reloaded only for the swap it asked for.
import { describe, expect, test } from 'vitest';
import { SKIP_WAITING, watchUpdates, type ContainerLike, type RegistrationLike, type WorkerLike } from '../web/core/updates';

class FakeWorker implements WorkerLike {
  state = 'installing';
  messages: unknown[] = [];
  private listeners: (() => void)[] = [];
  postMessage(m: unknown): void {
    this.messages.push(m);
  }
  addEventListener(_: 'statechange', l: () => void): void {
    this.listeners.push(l);
  }
  become(state: string): void {
    this.state = state;
    for (const l of this.listeners) l();
  }
}

class FakeRegistration implements RegistrationLike {
  waiting: FakeWorker | null = null;
  installing: FakeWorker | null = null;
  private found: (() => void)[] = [];
  addEventListener(_: 'updatefound', l: () => void): void {
    this.found.push(l);
  }
  update(w: FakeWorker): void {
    this.installing = w;
    for (const l of this.found) l();
  }
}

class FakeContainer implements ContainerLike {
  registered: { url: string; scope: string }[] = [];
  private changes: (() => void)[] = [];
  constructor(public controller: unknown, readonly reg = new FakeRegistration()) {}
  async register(url: string, o: { scope: string }): Promise<RegistrationLike> {
    this.registered.push({ url, scope: o.scope });
    return this.reg;
  }
  addEventListener(_: 'controllerchange', l: () => void): void {
    this.changes.push(l);
  }
  change(): void {
    for (const l of this.changes) l();
  }
}

function hooks() {
  const h = { offers: [] as (() => void)[], reloads: 0 };
  return { h, hooks: { ready: (apply: () => void) => h.offers.push(apply), reload: () => h.reloads++ } };
}

describe('watchUpdates', () => {
  test('registers the worker for its own folder', async () => {
    const c = new FakeContainer(null);
    await watchUpdates(c, 'https://h/glimpse/sw.js', hooks().hooks);
    expect(c.registered).toEqual([{ url: 'https://h/glimpse/sw.js', scope: './' }]);
  });

  test('the first install is no update: nothing announced, nothing reloaded', async () => {
    const c = new FakeContainer(null);
    const { h, hooks: k } = hooks();
    await watchUpdates(c, 'sw.js', k);
    const w = new FakeWorker();
    c.reg.update(w);
    w.become('installed');
    w.become('activated');
    c.change();
    expect(h.offers).toEqual([]);
    expect(h.reloads).toBe(0);
  });

  test('a new version beside the running one is announced, and waits for the performer', async () => {
    const c = new FakeContainer({});
    const { h, hooks: k } = hooks();
    await watchUpdates(c, 'sw.js', k);
    const w = new FakeWorker();
    c.reg.update(w);
    expect(h.offers).toEqual([]);
    w.become('installed');
    expect(h.offers.length).toBe(1);
    // announced only: the worker is not told to take over, and a controller change alone reloads nothing
    expect(w.messages).toEqual([]);
    c.change();
    expect(h.reloads).toBe(0);
    // Reload: the waiting worker is asked to take over, and the page reloads once it has
    h.offers[0]!();
    expect(w.messages).toEqual([SKIP_WAITING]);
    expect(h.reloads).toBe(0);
    c.change();
    expect(h.reloads).toBe(1);
  });

  test('a version that finished installing on an earlier visit is announced at once', async () => {
    const c = new FakeContainer({});
    const w = new FakeWorker();
    w.state = 'installed';
    c.reg.waiting = w;
    const { h, hooks: k } = hooks();
    await watchUpdates(c, 'sw.js', k);
    expect(h.offers.length).toBe(1);
    h.offers[0]!();
    expect(w.messages).toEqual([SKIP_WAITING]);
  });
});
