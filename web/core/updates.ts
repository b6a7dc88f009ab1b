// A new version of the site, from the service worker's side (the Workbox worker the build makes,
// vite.config.ts): it installs in the background and then waits. The page is told so it can say
// "A new version is ready — reload", and only the performer's Reload asks the waiting worker to
// take over, then reloads once it has. Never on its own: a swap reloads the page, and a reload in
// the middle of a performance would end it. Pure over the few members of the ServiceWorker API it
// uses, so Node tests drive it with stand-ins.

export interface WorkerLike {
  readonly state: string;
  postMessage(message: unknown): void;
  addEventListener(type: 'statechange', listener: () => void): void;
}

export interface RegistrationLike {
  readonly waiting: WorkerLike | null;
  readonly installing: WorkerLike | null;
  addEventListener(type: 'updatefound', listener: () => void): void;
}

export interface ContainerLike {
  /** the worker serving this page; null on the first visit (nothing is cached yet) */
  readonly controller: unknown;
  register(url: string, options: { scope: string; type?: 'classic' }): Promise<RegistrationLike>;
  addEventListener(type: 'controllerchange', listener: () => void): void;
}

/** What the Workbox worker the build makes (skipWaiting off) waits to hear before it takes over. */
export const SKIP_WAITING = { type: 'SKIP_WAITING' } as const;

export interface UpdateHooks {
  /** a new version waits: say so, with `apply` behind the performer's Reload */
  ready(apply: () => void): void;
  reload(): void;
}

/** Registers the worker at `url` (scope: its folder) and reports waiting versions; resolves once registered. */
export async function watchUpdates(container: ContainerLike, url: string, hooks: UpdateHooks): Promise<RegistrationLike> {
  let asked = false;
  container.addEventListener('controllerchange', () => {
    // the first install claims nothing (clientsClaim off); a change is the version we asked for
    if (asked) hooks.reload();
  });
  const offer = (w: WorkerLike) =>
    hooks.ready(() => {
      asked = true;
      w.postMessage(SKIP_WAITING);
    });
  const reg = await container.register(url, { scope: './' });
  // an update that finished installing in an earlier visit, and one still waiting since
  if (reg.waiting && container.controller) offer(reg.waiting);
  reg.addEventListener('updatefound', () => {
    const w = reg.installing;
    if (!w) return;
    w.addEventListener('statechange', () => {
      // installed with a controller in place: a new version beside the running one, not the first
      if (w.state === 'installed' && container.controller) offer(w);
    });
  });
  return reg;
}
