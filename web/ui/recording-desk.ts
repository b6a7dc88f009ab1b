// What the performer does with a recording: share it as a link, save it as a file and open one,
// export it as video or motion data. It acts on the recording in front of the performer: the one
// the player shows, else the live take (cut at its out mark). Every failure is said in the notice.
import { parsePerform } from '../core/coach';
import { characterExtent, parseCharacterDrawing } from '../core/character';
import { fullAppUrl } from '../core/embed';
import { bodyNames, motionCsv, motionData, motionJson } from '../core/motion-export';
import { encode, toFragment, worldOf, type Recording } from '../core/recording';
import type { Physics } from '../core/physics-port';
import type { Session } from '../core/session';
import { download, FilePicker, fileStem } from './files';
import type { Notice } from './notice';
import type { RecordingActions } from './panel';
import type { PlayerMode } from './player-mode';
import type { ShareBox } from './share-box';
import { exportWebm } from './video-export';
import { messageOf } from '../core/text';

const kB = (n: number) => `${(n / 1024).toFixed(n < 10240 ? 1 : 0)} kB`;

export interface DeskOptions {
  session: Session;
  physics: Physics;
  player: PlayerMode;
  share: ShareBox;
  notice: Notice;
  /** draw the desired pose in exported video */
  wireframe(): boolean;
}

export class RecordingDesk implements RecordingActions {
  /** what is being exported now ('video'), null when idle */
  exporting: string | null = null;
  private readonly o: DeskOptions;
  private readonly picker: FilePicker;

  constructor(o: DeskOptions) {
    this.o = o;
    this.picker = new FilePicker('recording-file', '.glimpse,application/octet-stream', (file) => void this.openFile(file));
  }

  /** The recording in front of the performer: the player's, else the live take cut at its out mark. */
  current(): Recording {
    const p = this.o.player.player;
    return p ? p.recording : this.o.session.timeline.shareable();
  }

  /** The link to the current recording: this page's address with #r=… */
  async shareUrl(): Promise<string> {
    // from the embeddable player too, the link is to Glimpse itself
    const base = fullAppUrl(location.href).split('#')[0]!;
    return base + (await toFragment(this.current()));
  }

  // ---- RecordingActions (the panel and the keys)

  name(): string {
    return this.o.session.timeline.takes.name;
  }

  rename(name: string): void {
    this.o.session.timeline.rename(name);
  }

  markIn(): void {
    this.o.session.timeline.mark('in');
  }

  markOut(): void {
    this.o.session.timeline.mark('out');
  }

  clearMarks(): void {
    this.o.session.timeline.clearMarks();
  }

  share(): void {
    this.shareUrl()
      .then((url) => this.o.share.show(url))
      .catch((e) => this.o.notice.show('error', `No link could be made: ${messageOf(e)}`));
  }

  download(): void {
    this.attempt('The recording could not be saved', async () => {
      const rec = this.current();
      const bytes = await encode(rec);
      const file = `${fileStem(rec.name, rec.character)}.glimpse`;
      download(bytes, file, 'application/octet-stream');
      this.o.notice.show('info', `Saved ${file} (${kB(bytes.length)}). Open it again with “open recording file…”.`);
    });
  }

  upload(): void {
    this.picker.pick();
  }

  exportCsv(): void {
    this.attempt('The motion could not be exported', async () => this.exportMotion('csv'));
  }

  exportJson(): void {
    this.attempt('The motion could not be exported', async () => this.exportMotion('json'));
  }

  exportVideo(): void {
    if (this.exporting) return this.o.notice.show('info', `Already exporting ${this.exporting}…`);
    this.attempt('The video could not be exported', async () => {
      const rec = this.current();
      const { physics } = this.o;
      const spec = physics.characterSpec(rec.character);
      const drawing = parseCharacterDrawing(spec);
      const probe = physics.create(rec.character, worldOf(rec));
      const extent = characterExtent(drawing, probe.linkPoses());
      const seconds = (rec.endStep - rec.marks.in) * probe.dt;
      probe.free();
      this.exporting = 'video';
      this.o.notice.show('info', `Exporting video: ${seconds.toFixed(1)} s, played in real time…`);
      try {
        const blob = await exportWebm(rec, physics.create(rec.character, worldOf(rec)), {
          drawing,
          extent,
          words: parsePerform(spec),
          wireframe: this.o.wireframe(),
          onProgress: (f) => this.o.notice.show('info', `Exporting video… ${Math.round(100 * f)} %`),
        });
        if (blob.size === 0) throw new Error('the browser recorded no video data');
        const file = `${fileStem(rec.name, rec.character)}.webm`;
        download(new Uint8Array(await blob.arrayBuffer()), file, 'video/webm');
        this.o.notice.show('info', `Saved ${file} (${kB(blob.size)}).`);
      } finally {
        this.exporting = null;
      }
    });
  }

  // ---- internals

  private exportMotion(kind: 'csv' | 'json'): void {
    const rec = this.current();
    const sim = this.o.physics.create(rec.character, worldOf(rec));
    try {
      const data = motionData(rec, sim, bodyNames(this.o.physics.characterSpec(rec.character)));
      const text = kind === 'csv' ? motionCsv(data) : motionJson(data);
      const file = `${fileStem(rec.name, rec.character)}-motion.${kind}`;
      download(text, file, kind === 'csv' ? 'text/csv' : 'application/json');
      this.o.notice.show('info', `Saved ${file}: ${data.frames.length} frames (${kB(text.length)}).`);
    } finally {
      sim.free();
    }
  }

  private async openFile(file: File): Promise<void> {
    // the size is checked before reading: a huge file is refused without loading it
    if (file.size > 1 << 20) return this.o.notice.show('error', `“${file.name}” could not be opened: it is ${kB(file.size)}, larger than any recording.`);
    const bytes = new Uint8Array(await file.arrayBuffer());
    await this.o.player.openBytes(bytes, `“${file.name}”`);
  }

  private attempt(what: string, f: () => Promise<void>): void {
    f().catch((e) => this.o.notice.show('error', `${what}: ${messageOf(e)}`));
  }
}
