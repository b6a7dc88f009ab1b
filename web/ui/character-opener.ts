// "Character file…": a character of the performer's own, a JSON file in the character format
// (physics-wasm/characters/README.md), opened into the registry every part reads
// (core/character-files.ts), kept for the next visit and chosen at once. A file the physics
// refuses is refused with its reason; nothing the performer had is touched.
import { CHARACTER_FILE_BYTES, keepCharacterFiles, type CharacterFiles } from '../core/character-files';
import type { KeyValueStore } from '../core/preferences';
import { messageOf } from '../core/text';
import { FilePicker } from './files';
import type { Notice } from './notice';

export interface CharacterOpenerOptions {
  files: CharacterFiles<unknown>;
  store: KeyValueStore | null;
  notice: Notice;
  /** perform with the named character now */
  choose(name: string): void;
}

export class CharacterOpener {
  private readonly picker: FilePicker;

  constructor(private readonly o: CharacterOpenerOptions) {
    this.picker = new FilePicker('character-file', '.json,application/json', (file) => void this.openFile(file));
  }

  pick(): void {
    this.picker.pick();
  }

  /** Registers a character file's text and performs with it; false (and the reason, shown) if it is refused. */
  open(text: string, fileName: string): boolean {
    const { notice } = this.o;
    try {
      const added = this.o.files.add(text);
      keepCharacterFiles(this.o.store, this.o.files);
      this.o.choose(added.name);
      const renamed = added.renamed === undefined ? '' : ` (as “${added.name}”: ${added.renamed})`;
      notice.show('info', `Opened the character “${added.given}” from “${fileName}”${renamed}. It is kept here, and every take of it carries it in its link.`);
      return true;
    } catch (e) {
      notice.show('error', `“${fileName}” could not be opened as a character: ${messageOf(e)}`);
      return false;
    }
  }

  private async openFile(file: File): Promise<void> {
    // checked before reading: a huge file is refused without loading it
    if (file.size > CHARACTER_FILE_BYTES) {
      this.o.notice.show('error', `“${file.name}” could not be opened as a character: it is ${Math.ceil(file.size / 1024)} kB, more than the ${CHARACTER_FILE_BYTES / 1024} kB a character can be.`);
      return;
    }
    this.open(await file.text(), file.name);
  }
}
