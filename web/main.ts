// Composition root: on what boot.ts loads (the physics, the session, the workers), build the
// page's parts, wire them and start the frames. What a frame does is core/live.ts (the simulation
// side) and ui/screen.ts (the page around it); what a key does is ui/commands.ts; window.glimpse
// is ui/automation.ts.
import { loadSession, startWorkers } from './boot';
import { LiveChallenge } from './core/challenges/live-challenge';
import { AutoPilot } from './core/control/auto-pilot';
import { LiveLoop } from './core/live';
import { simPhysics } from './core/sim-physics';
import { CharacterOpener } from './ui/character-opener';
import { NO_GHOST } from './core/takes/ghost';
import { TakeArchive } from './core/takes/take-archive';
import { benchRecording } from './debug/recording-bench';
import { compilePhysics } from './physics';
import { autoDotLayer } from './ui/auto-dot';
import { finishLine } from './ui/challenge-view';
import { debugHooks, glimpseState, installHandle } from './ui/automation';
import { surface } from './ui/canvas';
import { commands } from './ui/commands';
import { CursorLabel } from './ui/cursor-label';
import { firstMinute } from './ui/first-minute';
import { wireGallery } from './ui/gallery';
import { Hud } from './ui/hud';
import { bindKeys } from './ui/keys';
import { LiveView } from './ui/live-view';
import { editorOnStage } from './ui/mapping-editor/stage';
import { Notice } from './ui/notice';
import { gamepad, keeper, siteShell } from './ui/site-shell';
import { studyMode } from './ui/study-host';
import { Tooltip } from './ui/controls';
import { Legend } from './ui/legend';
import { settingsPanel } from './ui/panel-wiring';
import { PanelDock } from './ui/panel-dock';
import { forgetLink, PlayerMode } from './ui/player-mode';
import { stagePointer } from './ui/pointer';
import { byId, showFatal } from './ui/page';
import { RecordingDesk } from './ui/recording-desk';
import { runFrames, Screen } from './ui/screen';
import { ShareBox } from './ui/share-box';
import { TimelineBar } from './ui/timeline-bar';
import { yieldToEvents } from './ui/yield';
import './ui/style.css';
import './ui/ship.css';

async function start(): Promise<void> {
  const compiled = await compilePhysics();
  const { store, catalog, mappings, kept, preferences, session } = await loadSession(compiled);
  const { workers, pool, predictions, alternates, replays } = startWorkers(compiled);
  const autopilot = new AutoPilot((name) => catalog.get(name).json);
  const challenge = new LiveChallenge(session, store);
  const notice = new Notice(byId('notice'));
  if (kept.problems.length > 0) notice.show('error', kept.problems.join(' '));
  const { embed, app } = siteShell(notice);
  const live = new LiveLoop({ session, predictions, alternates, autopilot, ghostSims: (c, w) => simPhysics.create(c, w), now: () => performance.now(), yieldToEvents, onProblem: (m) => (notice.show('error', m), panel.sync()) });

  const canvas = byId<HTMLCanvasElement>('stage');
  const { guide, card: coachCard, help, again, keyPoses } = firstMinute(session, catalog, preferences, () => pad.state().id);
  const label = new CursorLabel(byId('cursor-label'));
  const shareBox = new ShareBox(byId('share'));
  const timeline = new TimelineBar(byId('timeline'), { scrubTo: (s) => session.scrubTo(s), backToNow: () => session.endScrub(), switchTake: (id) => session.switchTake(id) });
  const player = new PlayerMode(simPhysics, byId('player'), notice, forgetLink, keeper(mappings, notice, () => panel.sync()), { driver: replays, settings: () => session.settings.predictions });
  const desk = new RecordingDesk({ session, physics: simPhysics, player, share: shareBox, notice, wireframe: () => session.settings.display.wireframe });

  // layers over the scene and the miniatures: automatic control's dot, the mapping editor; under the miniatures, the key poses
  const view = new LiveView(surface(canvas), session, [autoDotLayer(() => live.autoNow), (ctx, f) => onStage.layer(ctx, f)], [keyPoses, finishLine(() => challenge.state())]);
  // the mapping editor (paper §3.5): while it is open the Sim stands still and the stage shows the key pose being edited
  const onStage = editorOnStage({ container: byId('mapping-editor'), canvas, session, mappings, camera: () => view.camera, square: () => live.square });
  const { editor, toggle: toggleEditor } = onStage;
  const toggleGhost = () => (live.ghost.toggle() ? notice.withdraw(NO_GHOST) : notice.show('info', NO_GHOST), panel.sync());
  const tips = new Tooltip(byId('tip'));
  const dock = new PanelDock(app, byId<HTMLButtonElement>('panel-button'), byId('panel'), tips);
  const characterFile = new CharacterOpener({ files: simPhysics, store, notice, choose: (name) => (session.setCharacter(name), panel.sync()) });
  const panel = settingsPanel({ session, help, toggleEditor, again, live, notice, autopilot, desk, challenge, player, tips, characterFile, study: () => study });
  player.followLinks();
  wireGallery(panel, async (fragment, title) => void (await player.openFragment(fragment, title)), (m) => notice.show('error', m));

  // the editor holds the input at the key pose edited; the player's stage is not the live take's; a stick holding it leaves the mouse only looking
  const held = () => editor.isOpen || player.active || embed;
  const pointer = stagePointer(canvas, { session, live, label, held: () => held() || pad.state().holding });
  const screen = new Screen({
    canvas, surf: view.surface, session, live, view, player, timeline, predictions, autopilot,
    hud: new Hud(byId('hud'), byId('banner'), (command) => run({ type: command })),
    archive: new TakeArchive(store, (m) => notice.show('error', m)),
    workers: () => pool.size,
    legend: new Legend(byId('legend')),
    challenge: () => challenge.state(),
    coach: { guide, card: coachCard, active: () => !help.open && !editor.isOpen && !player.active && !embed && !study.active, touch: () => pointer.touch() },
    pointer: () => pointer.now(),
    held: () => pointer.heldAt(),
    // a link opened while editing: the editor cancels (it edits the live Sim, not a replay)
    onPlayer: () => editor.isOpen && editor.close(),
    playerChanged: () => (panel.sync(), (app.dataset.mode = player.active ? 'player' : 'live')),
  });

  const toggleAuto = () => (autopilot.toggle(session.character), live.gate.reset(), panel.sync());
  // before the page's keys: during a study only the keys a participant needs act
  const study = studyMode({ root: byId('study'), app, session, challenge, autopilot, shareUrl: () => desk.shareUrl(), problem: (m) => notice.show('error', m), changed: () => panel.sync() });
  const run = commands({ session, player, editor, help, shareBox, dock, share: () => desk.share(), toggleEditor, toggleGhost, toggleAuto, embed });
  bindKeys(window, run);
  const pad = gamepad(session, { held, act: run, took: () => pointer.clutch.leave(false), changed: () => help.padChanged() });

  const parts = {
    session, live, view, screen, predictions, player, notice, shareBox, help, editor, workers, pool,
    exporting: () => desk.exporting,
    lookaheadLabel: () => label.text,
    pointerType: () => pointer.type,
    clutch: () => pointer.view(),
    gamepad: () => pad.state(),
    challenge: () => challenge.state(),
    study: () => study.state(),
    coach: () => coachCard.shown,
    dock,
    editorOverlay: () => onStage.drawn(),
    bench: (frames?: number) => benchRecording(simPhysics, session.character, frames),
  };
  installHandle(() => glimpseState(parts), () => desk.shareUrl(), debugHooks(parts));
  runFrames(screen, showFatal);
}

start().catch(showFatal);
