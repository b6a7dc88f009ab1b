// The embeddable player (?embed#r=…, core/embed.ts): the page shows only the player, sized to its
// frame, with "Open in Glimpse" to go to the full app at the same link. The live take behind it
// never shows: the stage is the player's, or, when the link cannot be opened, the player's own
// error note over an empty stage.
import { fullAppUrl } from '../core/embed';

const LINK = /(^#|&)r=/;

/** Turns the page into the embeddable player; `problem` says what is wrong with a link that holds no recording. */
export function embedChrome(app: HTMLElement, open: HTMLAnchorElement, problem: (message: string) => void): void {
  app.dataset.embed = '';
  document.documentElement.classList.add('embed');
  open.hidden = false;
  // a new tab: the page embedding it stays where it is
  open.target = '_blank';
  open.rel = 'noopener';
  const follow = () => {
    open.href = fullAppUrl(location.href);
    if (!LINK.test(location.hash)) problem('This embedded player could not be opened: its link holds no recording (#r=…). Copy the embed code again from Share in Glimpse.');
  };
  window.addEventListener('hashchange', follow);
  follow();
}
