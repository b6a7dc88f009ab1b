// The gallery: performances that ship with the site (public/gallery/), listed in index.json as
// [{ file, title, character }], each file holding a "#r=…" link. Fetched relative to the page, so
// the site works from any path of any static host. What the index says is data from the network:
// entries are checked, and a file may only name a plain .link file next to the index.
import { MAX_LINK_CHARS } from '../core/recording';
import { messageOf } from '../core/text';

export interface GalleryEntry {
  file: string;
  title: string;
  character: string;
}

const FILE = /^[A-Za-z0-9][A-Za-z0-9._-]*\.link$/;
const MAX_ENTRIES = 100;

function galleryUrl(file: string): URL {
  return new URL(`gallery/${file}`, document.baseURI);
}

/** The gallery's entries (the valid ones); throws with a message for the performer if none load. */
export async function loadGallery(): Promise<GalleryEntry[]> {
  const response = await fetch(galleryUrl('index.json'));
  if (!response.ok) throw new Error(`the gallery could not be loaded (HTTP ${response.status})`);
  const raw: unknown = await response.json();
  if (!Array.isArray(raw)) throw new Error('the gallery index is not a list');
  const out: GalleryEntry[] = [];
  for (const e of raw.slice(0, MAX_ENTRIES)) {
    if (typeof e !== 'object' || e === null) continue;
    const { file, title, character } = e as Record<string, unknown>;
    if (typeof file !== 'string' || !FILE.test(file) || typeof title !== 'string' || typeof character !== 'string') continue;
    out.push({ file, title: title.slice(0, 120), character: character.slice(0, 32) });
  }
  return out;
}

/** A piece's link text ("#r=…"), trimmed. */
export async function loadPiece(entry: GalleryEntry): Promise<string> {
  const response = await fetch(galleryUrl(entry.file));
  if (!response.ok) throw new Error(`"${entry.title}" could not be loaded (HTTP ${response.status})`);
  const text = await response.text();
  if (text.length > MAX_LINK_CHARS) throw new Error(`"${entry.title}" is larger than a recording link can be`);
  return text.trim();
}

/**
 * Fills the panel's gallery once the index is loaded; a piece chosen opens in the player. A
 * gallery that cannot be loaded says why in the panel; a piece that cannot be opened, in a notice.
 */
export function wireGallery(
  panel: { setGallery(entries: readonly GalleryEntry[], open: (index: number) => void): void; galleryUnavailable(why: string): void },
  open: (fragment: string, title: string) => Promise<void>,
  problem: (message: string) => void,
): void {
  loadGallery()
    .then((entries) =>
      panel.setGallery(entries, (i) => {
        const entry = entries[i];
        if (entry) void loadPiece(entry).then((f) => open(f, `“${entry.title}”`)).catch((e) => problem(`The gallery piece could not be opened: ${messageOf(e)}`));
      }),
    )
    .catch((e) => panel.galleryUnavailable(messageOf(e)));
}
