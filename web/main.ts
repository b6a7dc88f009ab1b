// Composition root: on what boot.ts loads (the physics, the session, the workers), build the
// page's parts, wire them and start the frames. What a frame does is core/live.ts (the simulation
// side) and ui/screen.ts (the page around it); what a key does is ui/commands.ts; window.glimpse
// is ui/automation.ts.
import { loadSession, startWorkers } from './boot';
import { AutoPilot } from './core/control/auto-pilot';
import { pointToInput } from './core/input';
import { LiveLoop } from './core/live';
import { keptMessage } from './core/mapping/store';
import { simPhysics } from './core/sim-physics';
import { NO_GHOST } from './core/takes/ghost';
import { TakeArchive } from './core/takes/take-archive';
import { benchRecording } from './debug/recording-bench';
import { compilePhysics, Sim } from './physics';
import { autoDotLayer } from './ui/auto-dot';
import { debugHooks, glimpseState, installHandle } from './ui/automation';
import { surface } from './ui/canvas';
import { commands } from './ui/commands';
import { CursorLabel } from './ui/cursor-label';
import { wireGallery } from './ui/gallery';
import { Help } from './ui/help';
import { Hud } from './ui/hud';
import { bindKeys } from './ui/keys';
import { LiveView } from './ui/live-view';
import { editorOnStage } from './ui/mapping-editor/stage';
import { Notice } from './ui/notice';
import { Panel } from './ui/panel';
import { forgetLink, PlayerMode } from './ui/player-mode';
import { PerformerPointer, trackWheel } from './ui/pointer';
import { byId, showFatal } from './ui/page';
import { RecordingDesk } from './ui/recording-desk';
import { Screen } from './ui/screen';
import { ShareBox } from './ui/share-box';
import { TimelineBar } from './ui/timeline-bar';
import { yieldToEvents } from './ui/yield';
import './ui/style.css';

async function start(): Promise<void> {
  const compiled = await compilePhysics();
  const { store, catalog, mappings, kept, preferences, session } = await loadSession(compiled);
  const { workers, pool, predictions, alternates, replays } = startWorkers(compiled);
  const autopilot = new AutoPilot((name) => catalog.get(name).json);
  const notice = new Notice(byId('notice'));
  if (kept.problems.length > 0) notice.show('error', kept.problems.join(' '));
  const live = new LiveLoop({ session, predictions, alternates, autopilot, ghostSims: (c) => new Sim(c), now: () => performance.now(), yieldToEvents, onProblem: (m) => (notice.show('error', m), panel.sync()) });

  const canvas = byId<HTMLCanvasElement>('stage');
  const help = new Help(byId('help'));
  const label = new CursorLabel(byId('cursor-label'));
  byId('help-button').addEventListener('click', (e) => (help.toggle(), (e.currentTarget as HTMLElement).blur()));
  const shareBox = new ShareBox(byId('share'));
  const timeline = new TimelineBar(byId('timeline'), { scrubTo: (s) => session.scrubTo(s), backToNow: () => session.endScrub(), switchTake: (id) => session.switchTake(id) });
  const keepMappings = (rec: { character: string; mappings: readonly { name: string; custom?: string }[] }) => {
    const m = keptMessage(mappings.keepFrom(rec), rec.character);
    notice.show(m.kind, m.text);
    panel.sync();
  };
  const player = new PlayerMode(simPhysics, byId('player'), notice, forgetLink, keepMappings, { driver: replays, settings: () => session.settings.predictions });
  const desk = new RecordingDesk({ session, physics: simPhysics, player, share: shareBox, notice, wireframe: () => session.settings.display.wireframe });

  // layers over the scene and the miniatures: automatic control's dot, the mapping editor
  const view = new LiveView(surface(canvas), session, [autoDotLayer(() => live.autoNow), (ctx, f) => onStage.layer(ctx, f)]);
  // the mapping editor (paper §3.5): while it is open the Sim stands still and the stage shows the key pose being edited
  const onStage = editorOnStage({ container: byId('mapping-editor'), canvas, session, mappings, camera: () => view.camera, square: () => live.square });
  const { editor, toggle: toggleEditor } = onStage;
  const toggleGhost = () => {
    if (live.ghost.toggle()) notice.withdraw(NO_GHOST);
    else notice.show('info', NO_GHOST);
    panel.sync();
  };
  const panel = new Panel(session, {
    help: () => help.toggle(),
    editor: toggleEditor,
    ghost: { takes: () => live.ghost.takes(), current: () => live.ghost.current, choose: (id) => (live.ghost.choose(id), id !== null && notice.withdraw(NO_GHOST), panel.sync()) },
    auto: { objectives: () => autopilot.objectives(session.character), current: () => autopilot.objective(session.character)?.id ?? null, choose: (id) => autopilot.choose(id) },
    recording: desk,
  });
  player.followLinks();
  wireGallery(panel, async (fragment, title) => void (await player.openFragment(fragment, title)), (m) => notice.show('error', m));

  const pointer = new PerformerPointer(canvas, {
    generation: () => session.generation,
    // the editor holds the input at the key pose being edited
    held: () => editor.isOpen,
    input: (x, y) => (({ u, v }) => session.setInput(u, v))(pointToInput(x, y, live.square)),
    moved: (x, y) => label.follow(x, y),
  });
  const screen = new Screen({
    canvas, surf: view.surface, session, live, view, player, timeline, predictions, autopilot,
    hud: new Hud(byId('hud'), byId('banner')),
    archive: new TakeArchive(store, (m) => notice.show('error', m)),
    workers: () => pool.size,
    pointer: () => pointer.now(),
    // a link opened while editing: the editor cancels (it edits the live Sim, not a replay)
    onPlayer: () => editor.isOpen && editor.close(),
  });

  trackWheel(canvas, (notches) => {
    preferences.stepLookahead(notches);
    const at = live.cursor(pointer.now().at);
    label.show(`look-ahead ${preferences.settings.predictions.lookahead.toFixed(2)} s`, at.x, at.y);
  });
  const toggleAuto = () => (autopilot.toggle(session.character), live.gate.reset(), panel.sync());
  bindKeys(window, commands({ session, player, editor, help, shareBox, share: () => desk.share(), toggleEditor, toggleGhost, toggleAuto }));

  const parts = {
    session, live, view, screen, predictions, player, notice, shareBox, help, editor, workers, pool,
    exporting: () => desk.exporting,
    lookaheadLabel: () => label.text,
    pointerType: () => pointer.type,
    editorOverlay: () => onStage.drawn(),
    bench: (frames?: number) => benchRecording(simPhysics, session.character, frames),
  };
  installHandle(() => glimpseState(parts), () => desk.shareUrl(), debugHooks(parts));
  runFrames(screen);
}

/** A bug in drawing would repeat every frame: stop and say so once. */
function runFrames(screen: Screen): void {
  const frame = (now: number) => {
    try {
      screen.frame(now);
      requestAnimationFrame(frame);
    } catch (e) {
      showFatal(e);
      throw e;
    }
  };
  requestAnimationFrame(frame);
}

start().catch(showFatal);
