// The embeddable player's addresses: `?embed#r=…` is the page showing only the player (for an
// <iframe> in a blog post), and the same address without `embed` is Glimpse itself. Pure string
// work on URLs, so the share box, the embed's "Open in Glimpse" link and the tests agree.

/** The query parameter that makes the page the embeddable player. */
export const EMBED_PARAM = 'embed';

/** The size the snippet gives its frame (CSS px): the player needs about this much to be usable. */
export const EMBED_SIZE = { width: 640, height: 400 } as const;

/** The page is the embeddable player (its query names `embed`). */
export function isEmbed(search: string): boolean {
  return new URLSearchParams(search).has(EMBED_PARAM);
}

/** `href` without `embed` in its query: the full app at the same link. */
export function fullAppUrl(href: string): string {
  const url = new URL(href);
  url.searchParams.delete(EMBED_PARAM);
  // URLSearchParams writes `embed=` back for a bare key; keep the query as the performer would type it
  url.search = url.searchParams.toString().replace(/=(?=&|$)/g, '');
  return url.href;
}

/** `href` with `embed` in its query, its fragment (the recording) kept. */
export function embedUrl(href: string): string {
  const url = new URL(fullAppUrl(href));
  url.search = url.search ? `${url.search}&${EMBED_PARAM}` : `?${EMBED_PARAM}`;
  return url.href;
}

const attr = (s: string) => s.replace(/&/g, '&amp;').replace(/"/g, '&quot;').replace(/</g, '&lt;').replace(/>/g, '&gt;');

/** The `<iframe>` a page pastes to show the performance at `shareUrl` (a `#r=…` link). */
export function iframeSnippet(shareUrl: string, title = 'A Glimpse performance'): string {
  const { width, height } = EMBED_SIZE;
  // gamepad: a pad may drive the frame's player too; fullscreen for the video-like use
  return `<iframe src="${attr(embedUrl(shareUrl))}" width="${width}" height="${height}" title="${attr(title)}" style="border:0;max-width:100%" allow="gamepad; fullscreen" loading="lazy"></iframe>`;
}
