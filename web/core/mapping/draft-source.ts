// Where an editing's draft comes from (the panel's "Start from"): BLANK, every key pose the
// character's starting pose; a built-in mapping, copied under a name of its own; or a saved
// mapping, changed in place (saving it replaces it). No DOM.
import { utf8Bytes } from '../text';
import { MappingDraft } from './draft';
import { nameMaxBytes, type EditorSpec } from './spec';
import type { CustomMappings } from './store';

/** `open(BLANK)`: a mapping whose every key pose is the character's starting pose. */
export const BLANK = '';

export interface DraftStart {
  draft: MappingDraft;
  /** BLANK, `b:name` (built in) or `c:name` (saved) */
  source: string;
  /** the saved mapping the draft was opened from: saving it replaces it; else null */
  replacing: string | null;
}

/** A draft from `from`: BLANK, a saved name or a built-in one (an unknown name: the first built-in). Throws if it cannot be read. */
export function draftFrom(spec: EditorSpec, store: CustomMappings, character: string, from: string): DraftStart {
  if (from === BLANK) return { draft: MappingDraft.blank(spec, 2, 2, suggestName(store, character, 'pose')), source: BLANK, replacing: null };
  if (store.names(character).includes(from)) {
    return { draft: MappingDraft.fromJSON(spec, store.json(character, from)!), source: `c:${from}`, replacing: from };
  }
  const built = spec.builtIns.some((m) => m.name === from) ? from : spec.builtIns[0]!.name;
  return { draft: MappingDraft.copy(spec, built, suggestName(store, character, built)), source: `b:${built}`, replacing: null };
}

// a copy is named after what it copies, numbered from 2, shortened to fit the name's limit
function suggestName(store: CustomMappings, character: string, base: string): string {
  for (let k = 2; k < 100; k++) {
    let stem = base;
    const suffix = ` ${k}`;
    while (utf8Bytes(stem + suffix) > nameMaxBytes()) stem = [...stem].slice(0, -1).join('');
    const name = stem.trim() + suffix;
    if (store.nameProblem(character, name) === null) return name;
  }
  return '';
}
