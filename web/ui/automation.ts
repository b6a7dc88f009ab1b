// window.glimpse: a small, read-only handle for end-to-end tests and for performers poking at
// the console. state() only reads; everything that changes the performance goes through the same
// pointer and keys a person uses, so a test exercises what a person would. The one exception is
// `debug`: hooks for the browser tests only (killing a worker, the oracle check), never used by
// the app itself.
import type { Budget } from '../core/predictions/budget';
import type { Square } from '../core/input';
import type { AnswerRecord } from '../core/predictions/prediction-driver';
import type { PlayerState } from '../core/player';
import type { PatternName } from '../core/sampling';
import type { RecordingBench } from '../debug/recording-bench';
import type { AdvanceRequest, Advanced } from '../core/manual-clock';
import type { ScriptedPerformer, SessionState } from '../core/session';
import type { RecordingCost } from '../core/takes/live-take';
import type { KillMode } from '../debug/tracked-workers';

/** One answered sample of the displayed set, as state() reports it. */
export interface PredictionState {
  u: number;
  v: number;
  generation: number;
  failed: boolean;
  highlighted: boolean;
  /** the miniature was drawn this frame (failed ones only with "show failed faint") */
  drawn: boolean;
  /** where the miniature stands, CSS px; null when not drawn */
  at: { x: number; y: number } | null;
}

export interface GlimpseState extends SessionState {
  /** the input square on screen, CSS px relative to the page */
  inputSquare: Square;
  /** the help overlay is showing */
  help: boolean;
  predictionsOn: boolean;
  /** the pattern being sampled (a pattern override, e.g. automatic control, wins over the setting) */
  pattern: PatternName;
  /** px */
  spacing: number;
  /** simulated s */
  lookahead: number;
  /** the displayed set, one entry per answered sample (timed-out ones are left out) */
  predictions: PredictionState[];
  /** generation of the displayed set, null before one completes */
  generation: number | null;
  /** the latest generation issued */
  issuedGeneration: number;
  /** frames the displayed set lags the current question; 1 is as fresh as it gets */
  predictionAge: number | null;
  /**
   * how far the state on screen has moved on since the state the drawn set was predicted from:
   * fixed steps, and frames of 1/60 s at the tempo chosen. With adaptive tempo on it stays
   * within 2 frames (at least 1 step); null while no set is drawn
   */
  predictionLag: { steps: number; frames: number } | null;
  /** the displayed set answers exactly the current question (state, samples, look-ahead): paused and still */
  predictionsCurrent: boolean;
  /** frames between refreshes, measured */
  refreshFrames: number | null;
  /** the paper's budget for this frame's question, measured; null before the first rollout */
  budget: (Budget & { A: number; n: number; l: number; K: number; R: number; workers: number }) | null;
  /** the look-ahead label beside the pointer, while it shows */
  lookaheadLabel: string | null;
  /** what the last pointer event was: 'mouse', 'touch', 'pen' (null before one) */
  pointerType: string | null;
  /** frames per second and main-thread work per frame (simulation, predictions' bookkeeping, drawing), smoothed */
  frame: { fps: number; workMs: number };
  /**
   * automatic control's input this frame (quantised, what the simulation receives), null while off
   * or before a set of its pattern has arrived; `saturated`: no bracket, clamped to the best sample
   */
  auto: { objective: string; u: number; v: number; saturated: boolean } | null;
  /**
   * adaptive tempo: the option, the tempo the simulation runs at, and what holds it below the
   * tempo chosen ('predictions', 'control': automatic control's predictions), null when nothing does
   */
  adaptiveTempo: { on: boolean; running: number; behind: 'predictions' | 'control' | null };
  /** 'manual' while a test drives simulated time (debug.clock), else 'real' */
  clock: 'real' | 'manual';
  /** 'player' while a recording (a link, the gallery, a file) is showing instead of the live take */
  mode: 'live' | 'player';
  /** the player: position, speed, loop, and the verdict once the end was reached; null when live */
  player: PlayerState | null;
  /** the message on screen (a link that could not be opened, an export saved), null if none */
  notice: { kind: 'error' | 'info'; text: string } | null;
  /** the last link shared: 'copied' to the clipboard, or only 'shown' in the box */
  share: { url: string; outcome: 'copied' | 'shown' | null; open: boolean } | null;
  /** an export in progress ('video'), else null */
  exporting: string | null;
  /**
   * mode-change previews (paper §5.2): the switch one key away (`key`, and the mode the workers
   * apply) and its displayed set, drawn dimmer beside the ordinary one; null while none is shown
   */
  alternates: {
    key: string;
    label: string;
    mode: { mirror?: boolean; mapping?: string };
    generation: number | null;
    current: boolean;
    predictions: PredictionState[];
  } | null;
  /** the ghost of an earlier take, in step with the live one; null while off */
  ghost: { take: number; character: string; step: number; endStep: number; ended: boolean; hash: string; drawn: boolean } | null;
  /**
   * the mapping editor (its panel is [data-role=mapping-editor]): open or not, and while open the
   * hinges of the key pose being edited, CSS px in joint order, where a drag grabs them
   */
  editor: { open: boolean; hinges: { x: number; y: number }[] };
}

/** A prediction of the displayed set in full, for the oracle check. */
export interface PredictionDetail {
  u: number;
  v: number;
  generation: number;
  verdict: string;
  stepsTaken: number;
  /** stateHash() the rollout ended in */
  hash: string;
  /** final link poses, [x, y, angle] per link */
  final: number[];
  /** the main simulation's state the generation was issued from */
  sourceHash: string;
  sourceSteps: number;
}

/** What the presenter drew in one frame. */
export interface DrawnRecord {
  /** performance.now() of the frame */
  at: number;
  /** the displayed set's generation, null when none */
  generation: number | null;
  /** the generation of every miniature drawn */
  generations: number[];
  /** the drawn set's lag behind the state on screen, frames at the tempo chosen (null: none drawn) */
  lag: number | null;
  /** the tempo the simulation ran at */
  tempo: number;
}

/** Test-only hooks. Not part of the performance; the app never calls them. */
export interface GlimpseDebug {
  /** Kills live rollout worker `index`; the pool must replace it. */
  killWorker(index?: number, mode?: KillMode): boolean;
  /** rollout workers alive now, and the pool's respawn/timeout/crash counts */
  workers(): { live: number; poolSize: number; respawns: number; timeouts: number; crashes: number; stale: number };
  /** prediction `index` of the displayed set in full, or null */
  prediction(index: number): PredictionDetail | null;
  /** the same for the mode-change previews' displayed set */
  alternate(index: number): PredictionDetail | null;
  /** the main simulation's link poses now, [x, y, angle] per link */
  mainPoses(): number[];
  /** Holds (u, v) on the main simulation for exactly `steps` fixed steps, now (the oracle check). */
  holdInput(u: number, v: number, steps: number): void;
  /** the last frames' drawn sets, oldest first */
  drawn(): DrawnRecord[];
  /** every answer the pool gave (the last 2000), oldest first */
  answers(): AnswerRecord[];
  /** time spent recording since the page loaded: Recorder calls and keyframe snapshots */
  recordingCost(): RecordingCost;
  /** what recording adds to a frame, measured in this page on a scratch Sim of the live character */
  recordingBench(frames?: number): RecordingBench;
  /**
   * 'manual': simulated time moves only through advance(), so a test reaches the same state
   * whatever the machine's speed; 'real' gives it back to the frames
   */
  clock(mode: 'manual' | 'real'): void;
  /**
   * Under the manual clock: runs frames of 1/60 s at the tempo chosen until `steps` (or
   * `seconds`) of simulated time were taken, or `frames` were presented. A frame held by automatic
   * control waits for its predictions. Rejects when the simulation cannot go on (paused, an error).
   */
  advance(req: AdvanceRequest): Promise<Advanced>;
  /** A performer as a function of simulated time, applied at every control point; null: the pointer again. */
  perform(script: ScriptedPerformer | null): void;
  /** Pauses exactly when the simulation reaches `step`; null cancels. */
  pauseAt(step: number | null): void;
}

export interface GlimpseHandle {
  /** bumped when state() changes incompatibly; fields are only ever added */
  readonly version: 1;
  /** A fresh plain-data snapshot of the performance. */
  state(): GlimpseState;
  /**
   * The link the Share button would copy: this page with #r=… of the recording in front of the
   * performer (the player's, else the live take cut at its out mark). A Promise (encoding
   * compresses asynchronously); it rejects with the reason when no link can be made.
   */
  shareUrl(): Promise<string>;
  /** test-only hooks (see GlimpseDebug) */
  readonly debug: GlimpseDebug;
}

declare global {
  interface Window {
    glimpse?: GlimpseHandle;
  }
}

export function installHandle(state: () => GlimpseState, shareUrl: () => Promise<string>, debug: GlimpseDebug): GlimpseHandle {
  const handle: GlimpseHandle = Object.freeze({ version: 1 as const, state, shareUrl, debug: Object.freeze(debug) });
  Object.defineProperty(window, 'glimpse', { value: handle, configurable: true, enumerable: true, writable: false });
  return handle;
}
