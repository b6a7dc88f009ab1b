// Mode-change previews (paper §5.2: "provide feedback indicating the movement possibilities of
// alternate input mappings while in the current mode"). Which switch is one key away now:
// Tab's mirror when the active mapping swaps legs, otherwise the next mapping (the 1–9 key after
// the current one). The presenter draws that mode's predictions as a second, dimmer set.

export interface ModeSwitch {
  /** what the workers apply after restoring (protocol `mode`) */
  mode: { mirror?: boolean; mapping?: string };
  /** the key that makes the switch, and a word for the marker */
  key: string;
  label: string;
}

/** The mapping names of a character that have mirror pairs, from Sim.characterSpec(name). */
export function mirroredMappings(specJson: string): Set<string> {
  const spec = JSON.parse(specJson) as { mappings?: { name?: unknown; mirror?: unknown }[] };
  const out = new Set<string>();
  for (const m of spec.mappings ?? []) {
    if (typeof m.name === 'string' && Array.isArray(m.mirror) && m.mirror.length > 0) out.add(m.name);
  }
  return out;
}

/**
 * The switch to preview: Tab when the mapping mirrors (`mirrored` holds the names that do,
 * custom ones included), else the next mapping in `mappings` order, else none.
 */
export function alternateMode(mappings: readonly string[], mapping: string, mirror: boolean, mirrored: ReadonlySet<string>): ModeSwitch | null {
  if (mirrored.has(mapping)) return { mode: { mirror: !mirror }, key: 'Tab', label: mirror ? 'Tab: legs back' : 'Tab: swap legs' };
  const i = mappings.indexOf(mapping);
  if (i < 0 || mappings.length < 2) return null;
  const next = mappings[(i + 1) % mappings.length]!;
  const digit = ((i + 1) % mappings.length) + 1;
  return { mode: { mapping: next }, key: String(digit), label: `${digit}: ${next}` };
}

/**
 * The switch as a finger makes it, where there is no key: the settings' Mirror button, or the
 * Mapping list and its entry ("2 · nod", as the list writes it).
 */
export function fingerSwitch(s: ModeSwitch): ModeSwitch {
  if (s.mode.mirror !== undefined) return { ...s, key: 'Mirror', label: `Mirror: ${s.label.replace(/^Tab: /, '')}` };
  return { ...s, key: 'Mapping', label: `Mapping: ${s.key} · ${s.mode.mapping ?? ''}` };
}
