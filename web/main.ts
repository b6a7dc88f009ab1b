// Composition root: load the physics once, then wire pointer, wheel and keys → session →
// predictions → automatic control → presenter; and around the live screen, the recording: the
// timeline of the take, sharing and files, exports, and the player for links and the gallery;
// the mapping editor, the mode-change previews and the ghost of an earlier take.
import type { AutoInput } from './core/control/autocontrol';
import { AutoPilot } from './core/control/auto-pilot';
import { benchRecording } from './debug/recording-bench';
import { calloutOffset } from './core/callout';
import { CameraRig, framePpm, GROUND_AT, worldToScreen, type Camera } from './core/camera';
import { parseCharacterDrawing, type CharacterDrawing } from './core/character';
import { Ghost, type GhostPose } from './core/takes/ghost';
import { CustomMappings } from './core/mapping/store';
import { loadTakes, TakeArchive } from './core/takes/take-archive';
import type { Recording } from './core/recording';
import { alternateMode, mirroredMappings, type ModeSwitch } from './core/predictions/mode-previews';
import { inputSquare, pointToInput, type Square } from './core/input';
import { FrameMeter } from './core/loop';
import { layoutMiniatures, type LayoutOptions, type MiniatureItem, type MiniatureLayout } from './core/predictions/miniature-layout';
import { LiveLoop, type Lag } from './core/live';
import { PredictionDriver, type DisplayedSet } from './core/predictions/prediction-driver';
import type { Prediction } from './core/predictions/predictions';
import type { Point } from './core/sampling';
import { Session, type SessionTick } from './core/session';
import { simPhysics } from './core/sim-physics';
import { loadSettings, Preferences, saveSettings, type KeyValueStore } from './core/preferences';
import { compilePhysics, initPhysics, Sim } from './physics';
import { autoDotLayer } from './ui/auto-dot';
import { installHandle, type DrawnRecord, type GlimpseState, type PredictionDetail, type PredictionState } from './ui/automation';
import { loadGallery, loadPiece, type GalleryEntry } from './ui/gallery';
import { Notice } from './ui/notice';
import { drawMappingEditorOverlay, keyPoseAt, mountMappingEditor, screenToWorld, type EditorOverlay } from './ui/mapping-editor-panel';
import { PlayerMode } from './ui/player-mode';
import { RecordingDesk } from './ui/recording-desk';
import { ShareBox } from './ui/share-box';
import { TimelineBar } from './ui/timeline-bar';
import { fit, surface } from './ui/canvas';
import { CursorLabel } from './ui/cursor-label';
import { Help } from './ui/help';
import { Hud, type AutoHud, type HudInfo, type PredictionHud, type ReplayHud } from './ui/hud';
import { bindKeys, type Action } from './ui/keys';
import { drawAltLabel, drawMiniatures, type DrawnMiniature } from './ui/miniatures';
import { Panel } from './ui/panel';
import { trackPointer, trackWheel } from './ui/pointer';
import { drawOverlays, drawScene, type OverlayLayer } from './ui/presenter';
import { poolSize, RolloutPool } from './workers/pool';
import { TrackedWorkers } from './debug/tracked-workers';
import './ui/style.css';

let compiled: WebAssembly.Module | null = null;

// one task's pause, without setTimeout's 4 ms clamp: the workers' answers arrive meanwhile
const yieldChannel = new MessageChannel();
const yieldWaiters: (() => void)[] = [];
yieldChannel.port1.onmessage = () => yieldWaiters.shift()?.();
function yieldToEvents(): Promise<void> {
  return new Promise((resolve) => {
    yieldWaiters.push(resolve);
    yieldChannel.port2.postMessage(0);
  });
}

/** The compiled physics module, for the prediction workers (they receive it by postMessage). */
export function physicsModule(): WebAssembly.Module | null {
  return compiled;
}


const byId = <T extends HTMLElement>(id: string) => {
  const el = document.getElementById(id);
  if (!el) throw new Error(`index.html lacks #${id}`);
  return el as T;
};

// touching localStorage throws in some sandboxed and privacy modes: then settings just don't persist
function storage(): KeyValueStore | null {
  try {
    return window.localStorage;
  } catch {
    return null;
  }
}

function showFatal(e: unknown): void {
  const el = document.getElementById('fatal');
  if (el) {
    el.textContent = `Glimpse could not start: ${e instanceof Error ? e.message : String(e)}`;
    el.hidden = false;
  }
}

/** Frames of drawn sets kept for glimpse.debug.drawn(): about 10 s at 60 Hz. */
const DRAWN_LOG = 600;

/**
 * The mode-change previews beside the ordinary set: this much smaller, moved right by this share
 * of the spacing, so each stands next to the miniature of the same input without covering it.
 */
const ALT_SHRINK = 0.55;
const ALT_BESIDE = 0.42;

const worldToScreenXY = (cam: Camera, x: number, y: number) => {
  const [sx, sy] = worldToScreen(cam, x, y);
  return { x: sx, y: sy };
};

/** A displayed set's entries as state() reports them. */
function stateEntries(shown: DisplayedSet | null, drawn: ReadonlyMap<Prediction, DrawnMiniature>): PredictionState[] {
  return (shown?.predictions ?? [])
    .filter((q) => q.verdict !== 'missing')
    .map((q) => {
      const d = drawn.get(q);
      return { u: q.u, v: q.v, generation: q.generation, failed: q.failed, highlighted: q.highlighted, drawn: d !== undefined, at: d ? { x: d.x, y: d.y } : null };
    });
}

/** Prediction `index` of a displayed set in full, for the oracle check. */
function detailOf(shown: DisplayedSet | null, index: number): PredictionDetail | null {
  const q = shown?.predictions[index];
  if (!shown || !q?.result) return null;
  return {
    u: q.u,
    v: q.v,
    generation: q.generation,
    verdict: q.verdict,
    stepsTaken: q.result.stepsTaken,
    hash: q.result.hash,
    final: Array.from(q.result.final),
    sourceHash: shown.source.stateHash,
    sourceSteps: shown.source.steps,
  };
}

async function start(): Promise<void> {
  compiled = await compilePhysics();
  await initPhysics(compiled);
  const store = storage();
  // the performer's own mappings (the mapping editor's): every main Sim gets them after its
  // built-in ones, so they are on 1–9 and in every take
  const mappingStore = new CustomMappings(store, (c) => Sim.characterSpec(c));
  // the takes from before a reload: the session starts with them in its take list
  const kept = await loadTakes(store, Sim.characters());
  const preferences = new Preferences(loadSettings(store));
  preferences.onChange(() => saveSettings(store, preferences.settings));
  const session = new Session(simPhysics, preferences, {
    takes: kept.takes,
    customMappings: (sim) => {
      const held = mappingStore.applyTo(sim as unknown as Sim);
      return new Map(held.map((n) => [n, mappingStore.json(sim.character, n)!]));
    },
  });

  // the workers get the module compiled above, so none of them fetches or compiles the wasm again
  const workers = new TrackedWorkers();
  const pool = new RolloutPool({ size: poolSize(navigator.hardwareConcurrency), module: compiled, createWorker: workers.create });
  const predictions = new PredictionDriver(pool);
  // the mode-change previews run on a pool of their own (a pool runs one generation at a time),
  // resting longer when over budget so they never starve the ordinary set
  const altWorkers = new TrackedWorkers();
  const altPool = new RolloutPool({ size: 1, module: compiled, createWorker: altWorkers.create });
  const alternates = new PredictionDriver(altPool, { rest: 2 });
  let altSwitch: ModeSwitch | null = null;
  // automatic control: the objective on, and the input it chose this frame (null while off)
  const autopilot = new AutoPilot((name) => simPhysics.characterSpec(name));
  let autoNow: AutoInput | null = null;
  // the simulation side of the live frame: the gate (automatic control at its control points,
  // adaptive tempo's limit), adaptive tempo and the tests' manual clock
  const live = new LiveLoop({
    session,
    predictions,
    autopilot,
    onControlStopped: (m) => {
      notice.show('error', m);
      panel.sync();
    },
    now: () => performance.now(),
    yieldToEvents,
  });
  // layers drawn over the scene and the miniatures, in order: automatic control's red dot
  const overlays: OverlayLayer[] = [autoDotLayer(() => autoNow)];

  const canvas = byId<HTMLCanvasElement>('stage');
  const surf = surface(canvas);
  const hud = new Hud(byId('hud'), byId('banner'));
  const help = new Help(byId('help'));
  const label = new CursorLabel(byId('cursor-label'));
  byId('help-button').addEventListener('click', (e) => {
    help.toggle();
    (e.currentTarget as HTMLElement).blur();
  });
  const notice = new Notice(byId('notice'));
  if (kept.problems.length > 0) notice.show('error', kept.problems.join(' '));
  const archive = new TakeArchive(store, (m) => notice.show('error', m));
  const shareBox = new ShareBox(byId('share'));
  const timeline = new TimelineBar(byId('timeline'), {
    scrubTo: (step) => session.scrubTo(step),
    backToNow: () => session.endScrub(),
    switchTake: (id) => session.switchTake(id),
  });
  const player = new PlayerMode(
    simPhysics,
    byId('player'),
    notice,
    () => {
      // back to performing: a reload should not reopen the link
      if (/(^#|&)r=/.test(location.hash)) history.replaceState(null, '', location.href.split('#')[0]);
    },
    (rec) => keepMappings(rec),
  );
  // the ghost of an earlier take: the one chosen (a take id) and its replay, built when first drawn
  let ghostChoice: number | null = null;
  let ghost: Ghost | null = null;
  let ghostNow: GhostPose | null = null;
  let ghostDrawn = false;
  const drawings = new Map<string, CharacterDrawing>();
  const drawingOf = (c: string) => {
    let d = drawings.get(c);
    if (!d) drawings.set(c, (d = parseCharacterDrawing(Sim.characterSpec(c))));
    return d;
  };
  // the mappings that mirror (Tab previews), built in and custom, for the mappings the Sim holds now
  let mirroredFor = '';
  let mirrored = new Set<string>();
  const mirroredNow = (): Set<string> => {
    const customs = session.customMappings;
    const key = `${session.character}|${customs.join('\u0000')}`;
    if (key !== mirroredFor) {
      mirroredFor = key;
      mirrored = mirroredMappings(Sim.characterSpec(session.character));
      for (const name of mirroredMappings(JSON.stringify({ mappings: customs.map((j) => JSON.parse(j) as unknown) }))) mirrored.add(name);
    }
    return mirrored;
  };

  const ghostTakes = () =>
    session.timeline
      .state()
      .takes.filter((t) => !t.live && t.steps > 0)
      .map((t) => ({ id: t.id, label: `${t.name} (${t.character}, ${(t.steps * session.dt).toFixed(1)} s)` }));
  let panelSync = () => {};
  const NO_GHOST = 'There is no finished take to ghost yet: perform, press R to start a new take, then G.';
  const chooseGhost = (id: number | null) => {
    if (id !== null) notice.withdraw(NO_GHOST);
    ghost?.free();
    ghost = null;
    ghostNow = null;
    ghostChoice = id;
    panelSync();
  };
  const toggleGhost = () => {
    if (ghostChoice !== null) return chooseGhost(null);
    const last = ghostTakes().at(-1);
    if (last) chooseGhost(last.id);
    else notice.show('info', NO_GHOST);
  };
  // the ghost at the live take's step; null when off. A take that is gone or live now turns it off
  const ghostFrame = (): GhostPose | null => {
    if (ghostChoice === null || session.editing) return null;
    const rec = ghostChoice === session.timeline.takes.live ? null : session.timeline.takes.recording(ghostChoice);
    if (!rec) {
      chooseGhost(null);
      return null;
    }
    try {
      ghost ??= new Ghost(ghostChoice, rec, new Sim(rec.character));
      return (ghostNow = ghost.at(session.stepCount()));
    } catch (e) {
      notice.show('error', `The ghost of that take could not be shown: ${e instanceof Error ? e.message : String(e)}`);
      chooseGhost(null);
      return null;
    }
  };

  const desk = new RecordingDesk({ session, physics: simPhysics, player, share: shareBox, notice, wireframe: () => session.settings.display.wireframe });
  // a recording's custom mappings saved as the viewer's own: the same validation as the editor's,
  // and one already saved with the same definition counts as kept
  const keepMappings = (rec: Recording) => {
    const kept: string[] = [];
    const refused: string[] = [];
    for (const m of rec.mappings) {
      if (m.custom === undefined) continue;
      if (mappingStore.json(rec.character, m.name) === m.custom) {
        kept.push(m.name);
        continue;
      }
      try {
        kept.push(mappingStore.save({ character: rec.character, json: m.custom }));
      } catch (e) {
        refused.push(`“${m.name}”: ${e instanceof Error ? e.message : String(e)}`);
      }
    }
    const names = kept.map((n) => `“${n}”`).join(', ');
    if (refused.length > 0) notice.show('error', `${kept.length > 0 ? `Kept ${names}. ` : ''}Not kept: ${refused.join(' ')}`);
    else notice.show('info', `Kept ${names} for ${rec.character}: on the number keys from the next take (R) when you go back to performing.`);
    panel.sync();
  };

  // the mapping editor (paper §3.5): it previews its draft on the live Sim; closing reinstalls it
  let lastCamera: Camera | null = null;
  const editor = mountMappingEditor(byId('mapping-editor'), {
    character: () => session.character,
    spec: (n) => Sim.characterSpec(n),
    sim: () => session.liveSim as unknown as Sim,
    store: mappingStore,
    canvasToWorld: (px, py) => (lastCamera ? screenToWorld(lastCamera, px, py) : null),
    onClosed: () => session.endEditing(),
    onSaved: (name) => session.selectMapping(name),
    requestRedraw: () => {},
  });
  let editorDrawn: EditorOverlay | null = null;
  overlays.push((ctx, f) => {
    const o = (editorDrawn = editor.overlay());
    if (o) drawMappingEditorOverlay(ctx, o, { camera: f.camera, square: f.square, drawing: session.drawing });
  });
  // the mode-change previews' marker: which key makes the switch they show
  overlays.push((ctx, f) => {
    if (!altSwitch || !altOnScreen.shown || altOnScreen.drawn.size === 0) return;
    drawAltLabel(ctx, altSwitch.label, f.cursor, altOnScreen.shown.source.spacing);
  });

  const toggleEditor = () => {
    if (editor.isOpen) return editor.close();
    session.beginEditing();
    autopilot.choose(null);
    editor.open();
  };

  const panel = new Panel(session, {
    help: () => help.toggle(),
    editor: toggleEditor,
    ghost: { takes: ghostTakes, current: () => ghostChoice, choose: chooseGhost },
    auto: {
      objectives: () => autopilot.objectives(session.character),
      current: () => autopilot.objective(session.character)?.id ?? null,
      choose: (id) => autopilot.choose(id),
    },
    recording: desk,
  });
  panelSync = () => panel.sync();

  // a link to a performance: on load, and whenever the fragment changes to another one
  const openHash = () => {
    if (/(^#|&)r=/.test(location.hash)) void player.openFragment(location.hash);
  };
  window.addEventListener('hashchange', openHash);
  openHash();

  let gallery: GalleryEntry[] = [];
  const openPiece = async (index: number) => {
    const entry = gallery[index];
    if (!entry) return;
    try {
      await player.openFragment(await loadPiece(entry), `“${entry.title}”`);
    } catch (e) {
      notice.show('error', `The gallery piece could not be opened: ${e instanceof Error ? e.message : String(e)}`);
    }
  };
  loadGallery()
    .then((entries) => {
      gallery = entries;
      panel.setGallery(entries, (i) => void openPiece(i));
    })
    .catch((e) => panel.galleryUnavailable(e instanceof Error ? e.message : String(e)));

  let square: Square = inputSquare(window.innerWidth, window.innerHeight);
  let pointer: { x: number; y: number; type: string; generation: number } | null = null;
  // the editor's drags come first: a press on the character poses it instead of performing
  const local = (e: PointerEvent) => {
    const r = canvas.getBoundingClientRect();
    return [e.clientX - r.left, e.clientY - r.top] as const;
  };
  canvas.addEventListener('pointerdown', (e) => {
    if (!editor.isOpen) return;
    const [x, y] = local(e);
    if (editor.pointerDown(x, y)) {
      canvas.setPointerCapture(e.pointerId);
      e.stopImmediatePropagation();
      return;
    }
    // a press on a key pose's ring in the input square picks it
    const at = editorDrawn ? keyPoseAt(editorDrawn, square, x, y) : null;
    if (at) {
      editor.selectKeyPose(at.col, at.row);
      e.stopImmediatePropagation();
    }
  });
  canvas.addEventListener('pointermove', (e) => {
    if (editor.isOpen && editor.pointerMove(...local(e))) e.stopImmediatePropagation();
  });
  for (const t of ['pointerup', 'pointercancel'] as const) canvas.addEventListener(t, (e) => void (editor.isOpen && editor.pointerUp(...local(e))));
  trackPointer(canvas, (x, y, type) => {
    pointer = { x, y, type, generation: session.generation };
    // the editor holds the input at the key pose being edited
    if (!editor.isOpen) {
      const i = pointToInput(x, y, square);
      session.setInput(i.u, i.v);
    }
    label.follow(x, y);
  });
  // The samples centre on the performer's input: where the pointer is once it has moved since the
  // state last jumped, else the input the character holds (after a reset or a character switch the
  // old pointer position is not applied until it moves). Never automatic control's input: the
  // samples stay where the performer put them.
  // While automatic control is on the samples centre on the performer's input exactly as the
  // control points see it, so its questions and the frame's are the same question.
  const cursor = (): Point => live.cursor(pointer && pointer.generation === session.generation ? { x: pointer.x, y: pointer.y } : null);
  trackWheel(canvas, (notches) => {
    session.preferences.stepLookahead(notches);
    const at = cursor();
    label.show(`look-ahead ${session.settings.predictions.lookahead.toFixed(2)} s`, at.x, at.y);
  });

  // while the player shows a recording, the keys drive the player; the live take waits
  const runPlayer = (a: Action) => {
    const p = player.player!;
    switch (a.type) {
      case 'pause': return player.toggle();
      case 'reset': return player.seek(p.recording.marks.in);
      case 'share': return desk.share();
      case 'help': return help.toggle();
      case 'escape':
        if (help.open) return help.close();
        if (shareBox.open) return shareBox.hide();
        return player.close();
    }
  };
  const run = (a: Action) => {
    if (player.active) return runPlayer(a);
    switch (a.type) {
      case 'pause': return session.togglePause();
      case 'reset': return session.reset();
      case 'tempoDown': return session.tempoDown();
      case 'tempoUp': return session.tempoUp();
      case 'character': return session.nextCharacter();
      // the editor holds the mapping and the mirror while it is open
      case 'mapping': return void (editor.isOpen || session.selectMapping(a.index));
      case 'mirror': return editor.isOpen ? undefined : session.toggleMirror();
      case 'step': return session.stepOnce();
      case 'pattern': return session.preferences.cyclePattern(a.step);
      case 'spacing': return session.preferences.stepSpacing(a.step);
      case 'auto':
        autopilot.toggle(session.character);
        live.gate.reset();
        return panel.sync();
      case 'markIn': return session.timeline.mark('in');
      case 'markOut': return session.timeline.mark('out');
      case 'share': return desk.share();
      case 'editor': return toggleEditor();
      case 'ghost': return toggleGhost();
      case 'help': return help.toggle();
      case 'escape':
        shareBox.hide();
        return editor.isOpen ? editor.close() : help.close();
    }
  };
  bindKeys(window, run);

  const rig = new CameraRig();
  const meter = new FrameMeter();
  // what is on screen: the set drawn in the last frame and each miniature the painter drew of it.
  // state() reports this, not the scheduler's newest set, which may have arrived since
  let onScreen: { shown: DisplayedSet | null; drawn: Map<Prediction, DrawnMiniature> } = { shown: null, drawn: new Map() };
  let altOnScreen: { shown: DisplayedSet | null; drawn: Map<Prediction, DrawnMiniature> } = { shown: null, drawn: new Map() };
  const drawnLog: DrawnRecord[] = [];
  // how far the state on screen has moved on since the drawn set's state
  let lagNow: Lag | null = null;

  const frameSeconds = () => (meter.fps > 0 ? 1 / meter.fps : 1 / 60);
  const predictionHud = (): PredictionHud => {
    const p = session.settings.predictions;
    const { shown } = onScreen;
    const R = session.paused ? 0 : session.runningTempo;
    const b = predictions.budget(frameSeconds(), R);
    return {
      // while the editor holds the Sim no predictions run: the HUD says they are off
      on: p.on && !session.editing,
      pattern: predictions.pattern ?? p.pattern,
      n: predictions.samples.length,
      l: p.lookahead,
      workers: pool.size,
      A: predictions.scheduler.cost.A,
      K: frameSeconds(),
      R,
      generationMs: b ? b.generationWall * 1000 : null,
      age: shown?.age ?? null,
      refreshFrames: predictions.refreshFrames,
      current: shown?.current ?? false,
    };
  };

  const autoHud = (): AutoHud | null => {
    const o = autopilot.objective(session.character);
    if (!o) return null;
    return { objective: o.id, label: o.label, axis: o.axis, u: autoNow?.u ?? null, v: autoNow?.v ?? null, saturated: autoNow?.saturated ?? false };
  };

  const state = (): GlimpseState => {
    const p = session.settings.predictions;
    const { shown, drawn } = onScreen;
    const entries = stateEntries(shown, drawn);
    const alt = altOnScreen.shown && altSwitch ? altSwitch : null;
    const hudInfo = predictionHud();
    const b = predictions.budget(hudInfo.K, hudInfo.R);
    return {
      ...session.state(),
      inputSquare: { ...square },
      help: help.open,
      predictionsOn: p.on,
      pattern: predictions.patternOverride ?? p.pattern,
      spacing: p.spacing,
      lookahead: p.lookahead,
      predictions: entries,
      generation: shown?.generation ?? null,
      issuedGeneration: predictions.issuedGeneration,
      predictionAge: shown?.age ?? null,
      predictionLag: lagNow,
      predictionsCurrent: shown?.current ?? false,
      refreshFrames: predictions.refreshFrames,
      budget: b ? { ...b, A: hudInfo.A!, n: hudInfo.n, l: hudInfo.l, K: hudInfo.K, R: hudInfo.R, workers: hudInfo.workers } : null,
      lookaheadLabel: label.text,
      pointerType: pointer?.type ?? null,
      frame: { fps: meter.fps, workMs: meter.workMs },
      auto: autoNow ? { ...autoNow } : null,
      adaptiveTempo: { on: session.settings.adaptiveTempo, running: session.runningTempo, behind: live.adaptive.reason },
      clock: live.manual.on ? 'manual' : 'real',
      mode: player.active ? 'player' : 'live',
      player: player.state(),
      notice: notice.shown,
      share: shareBox.url === null ? null : { url: shareBox.url, outcome: shareBox.outcome, open: shareBox.open },
      exporting: desk.exporting,
      alternates: alt
        ? {
            key: alt.key,
            label: alt.label,
            mode: { ...alt.mode },
            generation: altOnScreen.shown?.generation ?? null,
            current: altOnScreen.shown?.current ?? false,
            predictions: stateEntries(altOnScreen.shown, altOnScreen.drawn),
          }
        : null,
      ghost:
        ghost && ghostNow
          ? { take: ghost.take, character: ghost.character, step: ghostNow.step, endStep: ghost.recording.endStep, ended: ghostNow.ended, hash: ghost.hash(), drawn: ghostDrawn }
          : null,
      editor: {
        open: editor.isOpen,
        hinges: editor.isOpen && editorDrawn && lastCamera ? editorDrawn.pivots.map(([x, y]) => worldToScreenXY(lastCamera!, x, y)) : [],
      },
    };
  };

  const replayHud = (): ReplayHud | null => {
    const s = player.state();
    return s ? { name: s.name, character: s.character, time: s.time, duration: s.duration, speed: s.speed, playing: s.playing } : null;
  };

  const takeHud = (): string | null => {
    if (session.editing) return '✎ mapping editor · not recording';
    const r = session.timeline.state();
    const dt = session.dt;
    const mark = (m: number | null) => (m === null ? '–' : (m * dt).toFixed(1));
    const marks = r.marks.in === null && r.marks.out === null ? '' : ` · in ${mark(r.marks.in)} out ${mark(r.marks.out)}`;
    const g = ghost && ghostNow ? ` · ghost ${session.timeline.takes.info(0).find((t) => t.id === ghost!.take)?.name ?? ''}` : '';
    return (r.scrub === null ? `● rec ${r.name}${marks}` : `◀ ${r.name} at ${(r.scrub * dt).toFixed(2)} s${marks}`) + g;
  };

  installHandle(state, () => desk.shareUrl(), {
    killWorker: (index = 0, mode = 'crash') => workers.kill(index, mode),
    workers: () => ({ live: workers.count, poolSize: pool.size, ...pool.stats }),
    prediction: (index) => detailOf(onScreen.shown, index),
    alternate: (index) => detailOf(altOnScreen.shown, index),
    mainPoses: () => Array.from(session.poses().poses),
    holdInput: (u, v, steps) => session.stepHolding(u, v, steps),
    drawn: () => drawnLog.map((r) => ({ ...r, generations: r.generations.slice() })),
    answers: () => predictions.answers().map((a) => ({ ...a })),
    recordingCost: () => session.timeline.costs(),
    recordingBench: (frames) => benchRecording(simPhysics, session.character, frames),
    clock: (mode) => {
      if (mode !== 'manual' && mode !== 'real') throw new Error(`clock: "manual" or "real", not ${JSON.stringify(mode)}`);
      live.setClock(mode);
    },
    advance: (req) =>
      live.advance(
        req,
        (held) => {
          const t = performance.now();
          present({ steps: 0, heldSteps: 0, held, realSeconds: 1 / 60 }, t, t);
        },
        () => (player.active ? 'the player is showing a recording' : null),
      ),
    perform: (script) => session.perform(script),
    pauseAt: (step) => session.pauseAtStep(step),
  });

  // the HUD's lines; the player and the live frame differ only in what `own` says
  const showHud = (now: number, own: Pick<HudInfo, 'hash' | 'failed' | 'error' | 'auto' | 'replay' | 'take'>) =>
    hud.update(
      {
        visible: session.settings.display.hud,
        fps: meter.fps,
        workMs: meter.workMs,
        time: session.time(),
        tempo: session.tempo,
        runningTempo: player.active ? session.tempo : session.runningTempo,
        behind: live.adaptive.reason,
        character: session.character,
        mapping: session.mapping,
        mirror: session.mirror,
        paused: session.paused,
        predictions: predictionHud(),
        ...own,
      },
      now,
    );

  // the player's frame: the replay on the stage; the live take waits where it was
  let playerWasActive = false;
  let lastNow: number | null = null;
  const playerFrame = (now: number, began: number, realSeconds: number) => {
    if (!playerWasActive) {
      // a link opened while editing: the editor cancels (it edits the live Sim, not a replay)
      if (editor.isOpen) editor.close();
      // nothing computed for the live state is drawn over a replay, or after it
      ghostDrawn = false;
      predictions.invalidate();
      alternates.invalidate();
      onScreen = { shown: null, drawn: new Map() };
      altOnScreen = { shown: null, drawn: new Map() };
      autoNow = null;
    }
    const display = session.settings.display;
    player.frame(surf.ctx, surf.width, surf.height, realSeconds, display);
    meter.add(realSeconds, performance.now() - began);
    showHud(now, { hash: display.hash && player.player ? player.player.sim.stateHash() : null, failed: false, error: null, auto: null, replay: replayHud(), take: null });
  };

  const frame = (now: number) => {
    try {
      const began = performance.now();
      const realSeconds = lastNow === null ? 0 : Math.max(0, (now - lastNow) / 1000);
      lastNow = now;
      fit(canvas, surf);
      square = inputSquare(surf.width, surf.height);
      live.square = square;
      timeline.visible = !player.active;
      if (player.active) {
        playerFrame(now, began, realSeconds);
        playerWasActive = true;
      } else {
        liveFrame(now, began);
        playerWasActive = false;
      }
      requestAnimationFrame(frame);
    } catch (e) {
      // a bug in drawing would repeat every frame: stop and say so once
      showFatal(e);
      throw e;
    }
  };

  const liveFrame = (now: number, began: number) => {
      const tick = live.step(now);
      present(tick, began, now);
  };
  const present = (tick: SessionTick, began: number, now: number) => {
      const p = session.settings.predictions;
      autoNow = live.autoNow;
      // after the main simulation stepped: this frame's state is what the next generation predicts from
      const question = live.ask(cursor(), began);
      // the mode-change previews: the same question with the switch one key away made first
      altSwitch = p.on && p.modePreviews && !session.editing ? alternateMode(session.mappings, session.mapping, session.mirror, mirroredNow()) : null;
      alternates.patternOverride = predictions.patternOverride;
      alternates.frame({ ...question, clocked: false, on: question.on && altSwitch !== null, epoch: `${question.epoch}|${altSwitch?.key}`, mode: altSwitch?.mode }, began);
      const { poses, target, com } = session.poses();
      const display = session.settings.display;
      const camera = {
        x: rig.update(session.generation, com[0], tick.realSeconds),
        ppm: framePpm(session.standingExtent, surf.height),
        groundY: surf.height * GROUND_AT,
        width: surf.width,
      };
      lastCamera = camera;
      const ghostPose = ghostFrame();
      ghostDrawn = ghost !== null && ghostPose !== null;
      drawScene(surf.ctx, {
        width: surf.width,
        height: surf.height,
        camera,
        drawing: session.drawing,
        poses,
        target: display.wireframe ? target : null,
        inputSquare: display.inputSquare ? square : null,
        input: session.input(),
        ghost: ghost && ghostPose ? { drawing: drawingOf(ghost.character), poses: ghostPose.poses } : null,
      });

      const e = session.standingExtent;
      const layoutOf = (set: DisplayedSet, more: Partial<LayoutOptions> = {}) =>
        layoutMiniatures(set.predictions, {
          square,
          spacing: set.source.spacing,
          standingHeight: e.maxY - Math.min(0, e.minY),
          mainRootX: poses[0]!,
          offset: calloutOffset(pointer?.type ?? 'mouse'),
          showFailed: p.showFailed,
          ...more,
        });
      const drawnOf = (layout: MiniatureLayout, drawn: DrawnMiniature[]) => new Map(layout.items.map((item: MiniatureItem, k) => [item.prediction, drawn[k]!]));
      // the alternates first, so the set the pointer drives now is drawn over them
      const altShown = altSwitch ? alternates.displayed() : null;
      altOnScreen = { shown: altShown, drawn: new Map() };
      if (altShown && altSwitch) {
        const layout = layoutOf(altShown, { shrink: ALT_SHRINK, beside: { dx: ALT_BESIDE * altShown.source.spacing, dy: 0 } });
        altOnScreen.drawn = drawnOf(layout, drawMiniatures(surf.ctx, session.drawing, layout, { trails: false, alternate: { marker: altSwitch.key } }));
      }
      const shown = predictions.displayed();
      let drawnNow = new Map<Prediction, DrawnMiniature>();
      if (shown && p.on) {
        const layout = layoutOf(shown);
        drawnNow = drawnOf(layout, drawMiniatures(surf.ctx, session.drawing, layout, { trails: p.trails }));
      }
      onScreen = { shown, drawn: drawnNow };
      lagNow = shown ? live.lag() : null;
      drawnLog.push({ at: began, generation: shown?.generation ?? null, generations: [...drawnNow.values()].map((d) => d.generation), lag: drawnNow.size > 0 ? (lagNow?.frames ?? null) : null, tempo: session.runningTempo });
      if (drawnLog.length > DRAWN_LOG) drawnLog.shift();
      drawOverlays(surf.ctx, overlays, { camera, square, cursor: cursor(), predictions: shown });

      meter.add(tick.realSeconds, performance.now() - began);
      showHud(now, { hash: display.hash ? session.hash() : null, failed: session.failed(), error: session.error, auto: autoHud(), replay: null, take: takeHud() });
      timeline.update(session.timeline.state(), session.dt, now);
      archive.update(session.timeline.takes.finished(), () => session.timeline.kept(), now);
  };
  requestAnimationFrame(frame);
}

start().catch(showFatal);
