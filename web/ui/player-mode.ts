// The page's player mode: a recording opened from a link (#r=… on load or on hashchange), from the
// gallery or from a file replaces the live screen with its replay, under the player bar, until the
// performer goes back to performing. A link or file that cannot be opened leaves the page live and
// says why (the RecordingError's message, as text). While it plays, the predictions the performer
// saw are recomputed from the replay's exact state and drawn as the live screen draws them
// (core/predictions/replay-predictions.ts, ui/replay-view.ts), unless the bar's toggle is off.
import { judgeRecording, verdictText, type Judged } from '../core/challenges/challenge';
import { characterExtent, parseCharacterDrawing, type CharacterDrawing, type Extent } from '../core/character';
import { parsePerform, type PerformWords } from '../core/coach';
import type { Input, Square } from '../core/input';
import { ManualClock, type Advanced, type AdvanceRequest } from '../core/manual-clock';
import { Player, type PlayerState } from '../core/player';
import type { MiniatureLayout } from '../core/predictions/miniature-layout';
import type { DisplayedSet, PredictionDriver } from '../core/predictions/prediction-driver';
import type { PredictionSettings } from '../core/predictions/prediction-settings';
import { ReplayPredictions } from '../core/predictions/replay-predictions';
import { decode, fromFragment, MAX_PACKED_BYTES, RecordingError, worldOf, type Recording } from '../core/recording';
import type { Physics } from '../core/physics-port';
import type { PatternName, Point } from '../core/sampling';
import type { StageLayout } from '../core/stage-layout';
import { layoutObstacles } from '../core/square-labels';
import { stateEntries, type OnScreen } from './live-view';
import type { Notice } from './notice';
import type { PredictionState } from './automation';
import { PlayerBar } from './player-bar';
import { drawReplayPredictions, layoutReplayPredictions, type ReplayDrawOptions } from './replay-view';
import { SimFramePainter } from './sim-frame';
import { yieldToEvents } from './yield';
import { messageOf } from '../core/text';

/** The player's predictions: a driver of their own (on the page's pool) and the viewer's settings. */
export interface ReplayPredictionOptions {
  driver: PredictionDriver;
  settings(): PredictionSettings;
}

/** What the player's predictions show, for window.glimpse.state(). */
export interface ReplayPredictionsState {
  /** the player bar's toggle */
  on: boolean;
  /** the player's step now */
  step: number;
  /** the recorded input in force: where the performer's pointer was, and where its marker was drawn */
  input: Input;
  marker: Point | null;
  /** where the settings came from: a recording holds none, so the viewer's */
  settings: 'viewer';
  pattern: PatternName;
  spacing: number;
  lookahead: number;
  /** the drawn set: its generation and the step and state it was predicted from; null before one */
  generation: number | null;
  sourceStep: number | null;
  sourceHash: string | null;
  /** the drawn set answers exactly this step and input (paused, or caught up) */
  current: boolean;
  /** one entry per answered sample of the drawn set */
  predictions: PredictionState[];
}

const NOTHING: OnScreen = { shown: null, drawn: new Map(), culled: [] };

/** The set a frame shows, where it stands, and how it is drawn. */
interface PredictionsShot {
  set: DisplayedSet | null;
  layout: MiniatureLayout | null;
  o: ReplayDrawOptions;
}

/** How the replay's character is drawn, and its words for the square's directions. */
interface Look {
  drawing: CharacterDrawing;
  extent: Extent;
  words: PerformWords | null;
}

export class PlayerMode {
  private current: Player | null = null;
  private look: Look | null = null;
  private readonly painter = new SimFramePainter();
  private readonly bar: PlayerBar;
  private readonly physics: Physics;
  private readonly notice: Notice;
  private readonly onClose: () => void;
  /** the custom mappings of the recording playing, by name (none when they cannot be kept) */
  private custom: string[] = [];
  private readonly canKeep: boolean;
  /** the browser tests' clock: while on, the replay moves only through advance() */
  readonly manual = new ManualClock();
  private readonly replays: (ReplayPredictionOptions & { predictions: ReplayPredictions }) | null;
  /** the input square of the last frame drawn (the manual clock's frames ask with it) */
  private square: Square | null = null;
  private drawn: OnScreen = NOTHING;
  private marker: Point | null = null;
  /** the recording's challenge, judged again from its replay when it was opened; null for none */
  private judged: Judged | null = null;

  /**
   * `keep` saves a recording's custom mappings as the viewer's own (main.ts, through the mapping
   * store); `replays` recomputes the predictions while a recording plays (none: the player shows none).
   */
  constructor(physics: Physics, barRoot: HTMLElement, notice: Notice, onClose: () => void, keep?: (rec: Recording) => void, replays?: ReplayPredictionOptions) {
    this.physics = physics;
    this.notice = notice;
    this.onClose = onClose;
    this.replays = replays ? { ...replays, predictions: new ReplayPredictions(replays.driver) } : null;
    this.bar = new PlayerBar(barRoot, {
      toggle: () => this.toggle(),
      seek: (step) => this.seek(step),
      setSpeed: (s) => this.current?.setSpeed(s),
      setLoop: (on) => {
        if (this.current) this.current.loop = on;
      },
      setPredictions: (on) => this.setPredictions(on),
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

  /** The open recording's challenge as its replay was judged: the verdict line, or null for none. */
  challenge(): { id: string | null; verdict: string; seconds: number | null; text: string; verified: boolean } | null {
    const j = this.judged;
    if (!this.current || !j) return null;
    const { text, ok } = verdictText(j);
    if ('error' in j) return { id: this.current.recording.challenge ?? null, verdict: 'error', seconds: null, text, verified: false };
    return { id: j.info.id, verdict: j.status.verdict, seconds: j.status.seconds, text, verified: ok };
  }

  state(): PlayerState | null {
    return this.current?.state() ?? null;
  }

  /** The predictions on or off (the bar's toggle); on when the player starts. */
  setPredictions(on: boolean): void {
    if (this.replays) this.replays.predictions.on = on;
  }

  /** The predictions on or off the other way (a gamepad's button; the bar's toggle follows). */
  togglePredictions(): void {
    if (this.replays) this.setPredictions(!this.replays.predictions.on);
  }

  /** What the player's predictions show, as last drawn; null when none plays or it has no predictions. */
  predictionsState(): ReplayPredictionsState | null {
    const p = this.current;
    const r = this.replays;
    if (!p || !r) return null;
    const s = r.settings();
    const shown = this.drawn.shown;
    return {
      on: r.predictions.on,
      step: p.step,
      input: ReplayPredictions.inputOf(p),
      marker: this.marker ? { ...this.marker } : null,
      settings: 'viewer',
      pattern: s.pattern,
      spacing: s.spacing,
      lookahead: s.lookahead,
      generation: shown?.generation ?? null,
      sourceStep: shown?.source.steps ?? null,
      sourceHash: shown?.source.stateHash ?? null,
      current: shown?.current ?? false,
      predictions: stateEntries(this.drawn),
    };
  }

  /** The set of predictions drawn in the last frame, null when none. */
  drawnPredictions(): DisplayedSet | null {
    return this.drawn.shown;
  }

  /** The miniatures and marks drawn in the last frame. */
  onScreen(): OnScreen {
    return this.drawn;
  }

  /** The manual clock on or off (glimpse.debug.clock while the player shows a recording). */
  setClock(mode: 'manual' | 'real'): void {
    this.manual.on = mode === 'manual';
    this.manual.reset();
  }

  /**
   * Under the manual clock: frames of 1/60 s at the player's speed while it plays (each frame's
   * predictions asked after its steps, as a played frame does); rejects when it cannot go on
   * (paused, at the end, an error).
   */
  advance(req: AdvanceRequest): Promise<Advanced> {
    const at = () => this.current;
    return this.manual.advance(
      {
        stepBy: (n) => {
          const p = at();
          if (!p) return { taken: 0, held: null };
          const was = p.step;
          const taken = p.stepBy(n);
          if (p.step < was) this.painter.cut();
          return { taken, held: null };
        },
        tempo: () => at()?.speed ?? 1,
        dt: () => at()?.sim.dt ?? 1,
        blocked: () => {
          const p = at();
          return !p ? 'no recording is playing' : p.error ? `the replay stopped: ${p.error}` : p.playing ? null : 'paused';
        },
        present: () => {
          const p = at();
          if (p && this.square) this.ask(p, this.square);
        },
        yield: yieldToEvents,
      },
      req,
    );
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
      return this.open(await fromFragment(fragment, { characters: this.physics.characters(), ...(this.physics.worlds && { worlds: this.physics.worlds() }) }), what);
    } catch (e) {
      this.fail(what, e);
      // the notice says what was wrong with it; left in the address bar, a reload would only fail again
      forgetLink();
      return false;
    }
  }

  /** Opens a recording file's bytes (Download's .glimpse). */
  async openBytes(bytes: Uint8Array, what = 'This file'): Promise<boolean> {
    try {
      if (bytes.length > MAX_PACKED_BYTES) throw new RecordingError('size', `It is ${bytes.length} bytes, more than the ${MAX_PACKED_BYTES} a recording can be.`);
      return this.open(await decode(bytes, { characters: this.physics.characters(), ...(this.physics.worlds && { worlds: this.physics.worlds() }) }), what);
    } catch (e) {
      this.fail(what, e);
      return false;
    }
  }

  /** Opens `rec`, paused at its in mark. */
  open(rec: Recording, what = 'This recording'): boolean {
    let player: Player;
    let look: Look;
    try {
      // a character from a file comes with the recording: known from here on, as if opened
      if (rec.characterJson !== undefined) this.physics.adopt?.(rec.character, rec.characterJson);
      const sim = this.physics.create(rec.character, worldOf(rec));
      const spec = this.physics.characterSpec(rec.character);
      const drawing = parseCharacterDrawing(spec);
      look = { drawing, extent: characterExtent(drawing, sim.linkPoses()), words: parsePerform(spec) };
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
    this.drawn = NOTHING;
    this.marker = null;
    this.judged = judgeRecording(rec);
    // a recording opens playing in real time, whatever clock a test gave the one before
    this.setClock('real');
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
    this.replays?.predictions.stop();
    this.drawn = NOTHING;
    this.marker = null;
    this.bar.update(null);
    this.onClose();
  }

  /**
   * One animation frame: plays, draws the replay onto the stage, updates the bar. `stage`: the
   * screen's layout (clear of the bar and the status column as drawn).
   */
  frame(ctx: CanvasRenderingContext2D, width: number, height: number, realSeconds: number, display: { wireframe: boolean; inputSquare: boolean }, stage: StageLayout): void {
    const p = this.current;
    if (!p || !this.look) return;
    const wasAt = p.step;
    // under the manual clock the replay moves only when a test advances it
    p.frame(this.manual.on ? 0 : realSeconds);
    // a loop back to the start is a cut; otherwise the camera follows in simulated time, so it
    // keeps up at 4× as it does at 1×
    if (p.step < wasAt) this.painter.cut();
    const look = { ...this.look, ...display, auto: p.auto };
    const camera = this.painter.camera(width, p.sim, look, realSeconds * (p.playing ? p.speed : 1), stage);
    this.square = stage.square;
    const shot = this.predictionsShot(p, stage, camera.y);
    this.painter.draw(ctx, width, height, p.sim, look, camera, stage, shot?.layout ? layoutObstacles(shot.layout) : []);
    this.drawPredictions(ctx, shot);
    this.bar.update(p.state(), this.custom, this.replays ? this.replays.predictions.on : null, this.challenge());
  }

  // the frame's question, after its steps: from the replay's state, around the recorded input
  private ask(p: Player, square: Square): void {
    const r = this.replays;
    r?.predictions.frame(p, square, r.settings(), performance.now());
  }

  // the frame's question, and where the set to show stands; null while the predictions are off.
  // `groundY`: the world height the replay's camera stands on its ground line
  private predictionsShot(p: Player, stage: StageLayout, groundY: number): PredictionsShot | null {
    const r = this.replays;
    if (!r || !this.look) return null;
    // on the stage the replay is drawn on
    this.ask(p, stage.square);
    if (!r.predictions.on) return null;
    const s = r.settings();
    const o: ReplayDrawOptions = {
      stage,
      extent: this.look.extent,
      rootX: p.sim.linkPoses()[0]!,
      originY: groundY,
      input: ReplayPredictions.inputOf(p),
      showFailed: s.showFailed,
      trails: s.trails,
      motion: s.motionCue,
    };
    const set = r.predictions.shown(p);
    return { set, layout: set ? layoutReplayPredictions(this.look.drawing, set, o) : null, o };
  }

  private drawPredictions(ctx: CanvasRenderingContext2D, shot: PredictionsShot | null): void {
    if (!shot || !this.look) {
      this.drawn = NOTHING;
      this.marker = null;
      return;
    }
    const drawn = drawReplayPredictions(ctx, this.look.drawing, shot.set, shot.layout, shot.o);
    this.drawn = drawn.onScreen;
    this.marker = drawn.marker;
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
