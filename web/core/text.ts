// Text the app shows or stores, checked the same way everywhere: error messages, and names
// (mappings, takes) that must stay readable and cannot reorder what is around them.

/** The message of anything thrown: an Error's message, else its string form. */
export function messageOf(e: unknown): string {
  return e instanceof Error ? e.message : String(e);
}

/**
 * Characters a shown name may not contain: control characters, and the bidirectional overrides
 * and isolates that could make a name display as something else.
 */
export const UNSHOWABLE = /[\p{Cc}\u202A-\u202E\u2066-\u2069]/u;

/** `s` without its unshowable characters. */
export function showable(s: string): string {
  return s.replace(new RegExp(UNSHOWABLE.source, 'gu'), '');
}

/** Bytes of `s` in UTF-8 (limits on names are in bytes, as the physics counts them). */
export function utf8Bytes(s: string): number {
  return new TextEncoder().encode(s).length;
}
