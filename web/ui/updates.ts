// The service worker on the page: registered in the built site (the dev server has none: the build
// is what links the web manifest, vite.config.ts, so that link is the sign), and a new version
// announced in #update with a Reload button; core/updates.ts says why it never reloads by itself.
import { watchUpdates, type ContainerLike } from '../core/updates';
import { messageOf } from '../core/text';

/** Registers the offline worker; `problem` hears why it could not be (the app works on without it). */
export function offlineAndUpdates(root: HTMLElement, problem: (message: string) => void): void {
  // not import.meta.env.PROD: a build made under vitest (the browser tests') has NODE_ENV=test
  if (!document.querySelector('link[rel="manifest"]') || !('serviceWorker' in navigator)) return;
  const text = document.createElement('span');
  text.textContent = 'A new version is ready — ';
  const reload = document.createElement('button');
  reload.type = 'button';
  reload.textContent = 'Reload';
  const later = document.createElement('button');
  later.type = 'button';
  later.textContent = 'Later';
  later.addEventListener('click', () => (root.hidden = true));
  root.replaceChildren(text, reload, later);
  root.hidden = true;
  // BASE_URL is './' or an absolute path (GLIMPSE_BASE): either way the worker sits at the site's root
  const url = new URL(`${import.meta.env.BASE_URL}sw.js`, document.baseURI).href;
  const container: ContainerLike = navigator.serviceWorker;
  watchUpdates(container, url, {
    ready: (apply) => {
      reload.onclick = () => {
        reload.disabled = true;
        apply();
      };
      root.hidden = false;
    },
    reload: () => location.reload(),
  }).catch((e) => problem(`Glimpse will not work offline here: ${messageOf(e)}`));
}
