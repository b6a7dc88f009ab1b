// The page's player mode: a recording opened from a link (#r=… on load or on hashchange), from the
// gallery or from a file replaces the live screen with its replay, under the player bar, until the
// performer goes back to performing. A link or file that cannot be opened leaves the page live and
// says why (the RecordingError's message, as text).
import { characterExtent, parseCharacterDrawing, type CharacterDrawing, type Extent } from '../core/character';
import { Player, type PlayerState } from '../core/player';
import { decode, fromFragment, MAX_PACKED_BYTES, RecordingError, type Recording } from '../core/recording';
import type { Physics } from '../core/physics-port';
import type { Notice } from './notice';
import { PlayerBar } from './player-bar';
import { SimFramePainter } from './sim-frame';
import { messageOf } from '../core/text';


export class PlayerMode {
  private current: Player | null = null;
  private look: { drawing: CharacterDrawing; extent: Extent } | null = null;
  private readonly painter = new SimFramePainter();
  private readonly bar: PlayerBar;
  private readonly physics: Physics;
  private readonly notice: Notice;
  private readonly onClose: () => void;
  /** the custom mappings of the recording playing, by name (none when they cannot be kept) */
  private custom: string[] = [];
  private readonly canKeep: boolean;

  /** `keep` saves a recording's custom mappings as the viewer's own (main.ts, through the mapping store). */
  constructor(physics: Physics, barRoot: HTMLElement, notice: Notice, onClose: () => void, keep?: (rec: Recording) => void) {
    this.physics = physics;
    this.notice = notice;
    this.onClose = onClose;
    this.bar = new PlayerBar(barRoot, {
      toggle: () => this.toggle(),
      seek: (step) => this.seek(step),
      setSpeed: (s) => this.current?.setSpeed(s),
      setLoop: (on) => {
        if (this.current) this.current.loop = on;
      },
      keepMappings: () => {
        if (this.current && keep) keep(this.current.recording);
      },
      close: () => this.close(),
    });
    this.canKeep = keep !== undefined;
  }

  get active(): boolean {
    return this.current !== null;
  }

  get player(): Player | null {
    return this.current;
  }

  state(): PlayerState | null {
    return this.current?.state() ?? null;
  }

  /** Play / pause; playing from the end starts over, and the camera cuts back with it. */
  toggle(): void {
    if (!this.current) return;
    const was = this.current.step;
    this.current.toggle();
    if (this.current.step < was) this.painter.cut();
  }

  /** Jumps to `step`; the camera cuts to it rather than panning across. */
  seek(step: number): void {
    if (!this.current) return;
    this.current.seek(step);
    this.painter.cut();
  }

  /** Opens the recording in a fragment ("#r=…"); false (and a notice) if it cannot be played. */
  async openFragment(fragment: string, what = 'This link'): Promise<boolean> {
    try {
      return this.open(await fromFragment(fragment, { characters: this.physics.characters() }), what);
    } catch (e) {
      this.fail(what, e);
      return false;
    }
  }

  /** Opens a recording file's bytes (Download's .glimpse). */
  async openBytes(bytes: Uint8Array, what = 'This file'): Promise<boolean> {
    try {
      if (bytes.length > MAX_PACKED_BYTES) throw new RecordingError('size', `It is ${bytes.length} bytes, more than the ${MAX_PACKED_BYTES} a recording can be.`);
      return this.open(await decode(bytes, { characters: this.physics.characters() }), what);
    } catch (e) {
      this.fail(what, e);
      return false;
    }
  }

  /** Opens `rec`, paused at its in mark. */
  open(rec: Recording, what = 'This recording'): boolean {
    let player: Player;
    let look: { drawing: CharacterDrawing; extent: Extent };
    try {
      const sim = this.physics.create(rec.character);
      const drawing = parseCharacterDrawing(this.physics.characterSpec(rec.character));
      look = { drawing, extent: characterExtent(drawing, sim.linkPoses()) };
      // the player owns the Sim from here (and frees it if it cannot play the recording)
      player = new Player(rec, sim);
    } catch (e) {
      this.fail(what, e);
      return false;
    }
    this.current?.dispose();
    this.current = player;
    this.look = look;
    this.custom = this.canKeep ? rec.mappings.filter((m) => m.custom !== undefined).map((m) => m.name) : [];
    this.painter.cut();
    this.notice.clear();
    return true;
  }

  /** The in mark of the recording playing (where R goes back to); 0 when none plays. */
  inStep(): number {
    return this.current?.recording.marks.in ?? 0;
  }

  /** Opens the page's own link (#r=…) now, and whenever the fragment changes to another one. */
  followLinks(): void {
    const open = () => {
      if (LINK_IN_FRAGMENT.test(location.hash)) void this.openFragment(location.hash);
    };
    window.addEventListener('hashchange', open);
    open();
  }

  close(): void {
    if (!this.current) return;
    this.current.dispose();
    this.current = null;
    this.look = null;
    this.bar.update(null);
    this.onClose();
  }

  /** One animation frame: plays, draws the replay onto the stage, updates the bar. */
  frame(ctx: CanvasRenderingContext2D, width: number, height: number, realSeconds: number, display: { wireframe: boolean; inputSquare: boolean }): void {
    const p = this.current;
    if (!p || !this.look) return;
    const wasAt = p.step;
    p.frame(realSeconds);
    // a loop back to the start is a cut; otherwise the camera follows in simulated time, so it
    // keeps up at 4× as it does at 1×
    if (p.step < wasAt) this.painter.cut();
    this.painter.draw(ctx, width, height, p.sim, { ...this.look, ...display, auto: p.auto }, realSeconds * (p.playing ? p.speed : 1));
    this.bar.update(p.state(), this.custom);
  }

  private fail(what: string, e: unknown): void {
    this.notice.show('error', `${what} could not be opened: ${messageOf(e)}`);
  }
}

const LINK_IN_FRAGMENT = /(^#|&)r=/;

/** Back to performing: the link leaves the address bar, so a reload does not reopen it. */
export function forgetLink(): void {
  if (LINK_IN_FRAGMENT.test(location.hash)) history.replaceState(null, '', location.href.split('#')[0]);
}
