// The characters as the app reads them: each character's JSON (Sim.characterSpec) parsed once into
// what each part needs — the drawing, automatic control's body and objectives, the mapping
// editor's joints and limits, the link and joint names of the motion export, the mappings that
// mirror, the guide's words — each part parsed when first asked for, by the module that owns its meaning.
import { parseCharacterDrawing, type CharacterDrawing } from './character';
import { parsePerform, type PerformWords } from './coach';
import { parseControlBody, type ControlBody } from './control/autocontrol';
import { editorSpec, type EditorSpec } from './mapping/spec';
import { bodyNames } from './motion-export';
import { mirroredMappings } from './predictions/mode-previews';

export class CharacterEntry {
  private memo = new Map<string, unknown>();

  constructor(
    readonly name: string,
    readonly json: string,
  ) {}

  get drawing(): CharacterDrawing {
    return this.once('drawing', () => parseCharacterDrawing(this.json));
  }
  get control(): ControlBody {
    return this.once('control', () => parseControlBody(this.json));
  }
  get editor(): EditorSpec {
    return this.once('editor', () => editorSpec(this.json));
  }
  get names(): { links: string[]; joints: string[] } {
    return this.once('names', () => bodyNames(this.json));
  }
  /** the first-minute guide's words, null when the character has none */
  get perform(): PerformWords | null {
    return this.once('perform', () => parsePerform(this.json));
  }
  /** the built-in mappings that swap legs (Tab) */
  get mirrored(): ReadonlySet<string> {
    return this.once('mirrored', () => mirroredMappings(this.json));
  }

  private once<T>(key: string, parse: () => T): T {
    if (!this.memo.has(key)) this.memo.set(key, parse());
    return this.memo.get(key) as T;
  }
}

export class CharacterCatalog {
  private readonly entries = new Map<string, CharacterEntry>();

  /** `spec` gives a character's JSON (Sim.characterSpec); it is asked once per character. */
  constructor(private readonly spec: (name: string) => string) {}

  get(name: string): CharacterEntry {
    let e = this.entries.get(name);
    if (!e) this.entries.set(name, (e = new CharacterEntry(name, this.spec(name))));
    return e;
  }
}
