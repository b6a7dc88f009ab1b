// window.glimpse: a small, read-only handle for end-to-end tests and for performers poking at
// the console. state() only reads; everything that changes the performance goes through the same
// pointer and keys a person uses, so a test exercises what a person would. The one exception is
// `debug`: hooks for the browser tests only (killing a worker, the oracle check), never used by
// the app itself.
import type { ClutchView } from '../core/clutch';
import type { Budget } from '../core/predictions/budget';
import { verdictSeconds } from '../core/predictions/prediction-settings';
import type { Square } from '../core/input';
import type { PlayerState } from '../core/player';
import type { PatternName } from '../core/sampling';
import type { RecordingBench } from '../debug/recording-bench';
import type { AdvanceRequest, Advanced } from '../core/manual-clock';
import type { ScriptedPerformer, SessionState } from '../core/session';
import type { AnswerRecord } from '../core/predictions/prediction-driver';
import type { RecordingCost } from '../core/takes/live-take';
import type { KillMode } from '../debug/tracked-workers';
import { worldToScreen } from '../core/camera';
import type { LiveLoop } from '../core/live';
import type { EditorOverlay, EditorSession } from '../core/mapping/editing';
import type { DisplayedSet, PredictionDriver } from '../core/predictions/prediction-driver';
import type { Session } from '../core/session';
import { stateEntries, type LiveView } from './live-view';
import type { PlayerMode, ReplayPredictionsState } from './player-mode';
import type { Screen } from './screen';
import type { PadState } from './gamepad';
import type { ChallengeState } from '../core/challenges/live-challenge';
import type { StudyView } from './study';

/** One answered sample of the displayed set, as state() reports it. */
export interface PredictionState {
  u: number;
  v: number;
  generation: number;
  failed: boolean;
  /** stands at the look-ahead, falls before the verdict horizon: drawn "about to fall" */
  falling: boolean;
  /** simulated s from the state it was predicted from at which a falling one falls */
  fallsAt: number | null;
  highlighted: boolean;
  /** the miniature was drawn this frame (failed ones only with "show failed faint") */
  drawn: boolean;
  /** the motion cue's arrow as drawn, CSS px; null when none was */
  motion: { from: { x: number; y: number }; to: { x: number; y: number } } | null;
  /** a culled sample's ✕ as drawn, CSS px; null for any other */
  culledMark: { x: number; y: number } | null;
  /** where the miniature stands, CSS px; null when not drawn */
  at: { x: number; y: number } | null;
  /** the drawn figure's box, CSS px; null when not drawn */
  box: { x: number; y: number; w: number; h: number } | null;
}

export interface GlimpseState extends SessionState {
  /** the input square on screen, CSS px relative to the page */
  inputSquare: Square;
  /** the screen y of the stage's ground line (CSS px): the live take's and the player's */
  groundY: number;
  /** the help overlay is showing */
  help: boolean;
  predictionsOn: boolean;
  /** the pattern being sampled (a pattern override, e.g. automatic control, wins over the setting) */
  pattern: PatternName;
  /** px */
  spacing: number;
  /** simulated s */
  lookahead: number;
  /** the verdict horizon the predictions are asked with, s: the look-ahead, or the "warn of falls within" time if longer */
  verdictSeconds: number;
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
  /** the live character's box on screen in the last frame drawn (CSS px), null before one */
  characterBox: { x: number; y: number; width: number; height: number } | null;
  /** the first-minute guide's card: the step shown ('take', 'axes', 'try') and its text, null when none */
  coach: { text: string } | null;
  /** the settings panel: open or not, and whether it is a drawer under the stage (a narrow screen) */
  panel: { open: boolean; drawer: boolean };
  /** the clutch: whether the pointer has the input ('pointer', 'drag' for a finger) or it is held (null), and where it is on screen */
  clutch: ClutchView;
  /** the gamepad performing (its id, null while none is connected) and whether its stick holds the input */
  gamepad: PadState;
  /** the challenge taken up on the live screen (its attempt, clock, verdict, best time), null for a free performance */
  challenge: ChallengeState | null;
  /** a study being run: its screen, the participant, the attempt on screen and the rows so far; null without one */
  study: ReturnType<StudyView['state']>;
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
  /** 'manual' while a test drives simulated time (debug.clock) of what is on the stage, else 'real' */
  clock: 'real' | 'manual';
  /** 'player' while a recording (a link, the gallery, a file) is showing instead of the live take */
  mode: 'live' | 'player';
  /** the player: position, speed, loop, and the verdict once the end was reached; null when live */
  player: PlayerState | null;
  /** the open recording's challenge, judged again from its replay: null when it names none */
  playerChallenge: ReturnType<PlayerMode['challenge']>;
  /**
   * the player's predictions: recomputed from the replay at its step, centred on the recorded
   * input (the marker), as last drawn; null when live
   */
  playerPredictions: ReplayPredictionsState | null;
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
  /** steps from the source state at which it falls past the look-ahead (a falling one), else null */
  fallsAtSteps: number | null;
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
  /** the same for the player's predictions as last drawn */
  playerPrediction(index: number): PredictionDetail | null;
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
   * whatever the machine's speed; 'real' gives it back to the frames. It is the clock of what is
   * on the stage: the live take's, or the player's while it shows a recording (which opens on the
   * real clock)
   */
  clock(mode: 'manual' | 'real'): void;
  /**
   * Under the manual clock: runs frames of 1/60 s at the tempo chosen until `steps` (or
   * `seconds`) of simulated time were taken, or `frames` were presented. A frame held by automatic
   * control waits for its predictions. Rejects when the simulation cannot go on (paused, an error).
   * While the player shows a recording, the player's frames at its speed instead (it must be playing).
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

// ---- the handle's contents, assembled from the page's parts ----------------------------------

/** What state() and the debug hooks read. */
export interface AutomationParts {
  session: Session;
  live: LiveLoop;
  view: LiveView;
  screen: Screen;
  predictions: PredictionDriver;
  player: PlayerMode;
  notice: { readonly shown: { kind: 'error' | 'info'; text: string } | null };
  shareBox: { readonly url: string | null; readonly outcome: 'copied' | 'shown' | null; readonly open: boolean };
  exporting(): string | null;
  help: { readonly open: boolean };
  lookaheadLabel(): string | null;
  pointerType(): string | null;
  clutch(): ClutchView;
  gamepad(): PadState;
  challenge(): ChallengeState | null;
  study(): ReturnType<StudyView['state']>;
  coach(): string | null;
  dock: { readonly open: boolean; readonly drawer: boolean };
  editor: Pick<EditorSession, 'isOpen'>;
  /** the mapping editor's overlay as last drawn, null when none */
  editorOverlay(): EditorOverlay | null;
  workers: { readonly count: number; kill(index: number, mode: KillMode): boolean };
  pool: { readonly size: number; readonly stats: { respawns: number; timeouts: number; crashes: number; garbage: number; stale: number } };
  bench(frames?: number): RecordingBench;
}

/** Prediction `index` of a displayed set in full, for the oracle check. */
function detailOf(shown: DisplayedSet | null, index: number, dt: number): PredictionDetail | null {
  const q = shown?.predictions[index];
  if (!shown || !q?.result) return null;
  return {
    u: q.u,
    v: q.v,
    generation: q.generation,
    verdict: q.verdict,
    stepsTaken: q.result.stepsTaken,
    fallsAtSteps: q.result.fallsAt === null ? null : Math.round(q.result.fallsAt / dt),
    hash: q.result.hash,
    final: Array.from(q.result.final),
    sourceHash: shown.source.stateHash,
    sourceSteps: shown.source.steps,
  };
}

/** state(): the session's own state with what is on screen around it. */
export function glimpseState(a: AutomationParts): GlimpseState {
  const { session, live, view, predictions } = a;
  const p = session.settings.predictions;
  const shown = view.onScreen.shown;
  const hud = a.screen.predictionHud();
  const b = predictions.budget(hud.K, hud.R);
  const alt = a.screen.last?.alternates ?? null;
  const ghost = live.ghost.shown();
  const editing = a.editor.isOpen ? a.editorOverlay() : null;
  const cam = view.camera;
  return {
    ...session.state(),
    inputSquare: { ...a.screen.stage.square },
    groundY: a.screen.stage.groundY,
    help: a.help.open,
    predictionsOn: p.on,
    pattern: predictions.patternOverride ?? p.pattern,
    spacing: p.spacing,
    lookahead: p.lookahead,
    verdictSeconds: verdictSeconds(p),
    predictions: stateEntries(view.onScreen),
    generation: shown?.generation ?? null,
    issuedGeneration: predictions.issuedGeneration,
    predictionAge: shown?.age ?? null,
    predictionLag: shown ? live.lag() : null,
    predictionsCurrent: shown?.current ?? false,
    refreshFrames: predictions.refreshFrames,
    budget: b ? { ...b, A: hud.A!, n: hud.n, l: hud.l, K: hud.K, R: hud.R, workers: hud.workers } : null,
    lookaheadLabel: a.lookaheadLabel(),
    pointerType: a.pointerType(),
    clutch: a.clutch(),
    gamepad: a.gamepad(),
    challenge: a.challenge(),
    study: a.study(),
    characterBox: a.view.characterBox ? { ...a.view.characterBox } : null,
    coach: (({ text }) => (text === null ? null : { text }))({ text: a.coach() }),
    panel: { open: a.dock.open, drawer: a.dock.drawer },
    frame: { fps: a.screen.meter.fps, workMs: a.screen.meter.workMs },
    auto: live.autoNow ? { ...live.autoNow } : null,
    adaptiveTempo: { on: session.settings.adaptiveTempo, running: session.runningTempo, behind: live.adaptive.reason },
    clock: (a.player.active ? a.player.manual.on : live.manual.on) ? 'manual' : 'real',
    mode: a.player.active ? 'player' : 'live',
    player: a.player.state(),
    playerChallenge: a.player.challenge(),
    playerPredictions: a.player.predictionsState(),
    notice: a.notice.shown,
    share: a.shareBox.url === null ? null : { url: a.shareBox.url, outcome: a.shareBox.outcome, open: a.shareBox.open },
    exporting: a.exporting(),
    alternates:
      alt && view.altOnScreen.shown
        ? { key: alt.modeSwitch.key, label: alt.modeSwitch.label, mode: { ...alt.modeSwitch.mode }, generation: view.altOnScreen.shown.generation, current: view.altOnScreen.shown.current, predictions: stateEntries(view.altOnScreen) }
        : null,
    ghost: ghost
      ? { take: ghost.ghost.take, character: ghost.ghost.character, step: ghost.pose.step, endStep: ghost.ghost.recording.endStep, ended: ghost.pose.ended, hash: ghost.ghost.hash(), drawn: view.ghostDrawn }
      : null,
    editor: {
      open: a.editor.isOpen,
      hinges: editing && cam ? editing.pivots.map(([x, y]) => ((s) => ({ x: s[0], y: s[1] }))(worldToScreen(cam, x, y))) : [],
    },
  };
}

/** The test-only hooks, on the page's parts. */
export function debugHooks(a: AutomationParts): GlimpseDebug {
  const { session, live, view } = a;
  return {
    killWorker: (index = 0, mode = 'crash') => a.workers.kill(index, mode),
    workers: () => ({ live: a.workers.count, poolSize: a.pool.size, ...a.pool.stats }),
    prediction: (index) => detailOf(view.onScreen.shown, index, session.sim.dt),
    alternate: (index) => detailOf(view.altOnScreen.shown, index, session.sim.dt),
    playerPrediction: (index) => detailOf(a.player.drawnPredictions(), index, session.sim.dt),
    mainPoses: () => Array.from(session.poses().poses),
    holdInput: (u, v, steps) => session.stepHolding(u, v, steps),
    drawn: () => view.drawnLog.map((r) => ({ ...r, generations: r.generations.slice() })),
    answers: () => a.predictions.answers().map((x) => ({ ...x })),
    recordingCost: () => session.timeline.costs(),
    recordingBench: (frames) => a.bench(frames),
    clock: (mode) => {
      if (mode !== 'manual' && mode !== 'real') throw new Error(`clock: "manual" or "real", not ${JSON.stringify(mode)}`);
      // the clock of what is on the stage: the player's while it shows a recording
      if (a.player.active) a.player.setClock(mode);
      else live.setClock(mode);
    },
    // while a recording plays, simulated time is the player's
    advance: (req) => (a.player.active ? a.player.advance(req) : live.advance(req, () => a.screen.presentManual(), () => (a.player.active ? 'the player is showing a recording' : null))),
    perform: (script) => session.stepper.perform(script),
    pauseAt: (step) => session.stepper.pauseAtStep(step),
  };
}
