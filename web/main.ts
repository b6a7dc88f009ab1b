// Composition root: on what boot.ts loads (the physics, the session, the workers), build the
// page's parts, wire them and start the frames. What a frame does is core/live.ts (the simulation
// side) and ui/screen.ts (the page around it); what a key does is ui/commands.ts; window.glimpse
// is ui/automation.ts.
import { loadSession, startWorkers } from './boot';
import { LiveChallenge } from './core/challenges/live-challenge';
import { AutoPilot } from './core/control/auto-pilot';
import { LiveLoop } from './core/live';
import type { Session } from './core/session';
import { keptMessage, type CustomMappings } from './core/mapping/store';
import { simPhysics } from './core/sim-physics';
import { NO_GHOST } from './core/takes/ghost';
import { TakeArchive } from './core/takes/take-archive';
import { benchRecording } from './debug/recording-bench';
import { compilePhysics, Sim } from './physics';
import { isEmbed } from './core/embed';
import { autoDotLayer } from './ui/auto-dot';
import { finishLine } from './ui/challenge-view';
import { debugHooks, glimpseState, installHandle } from './ui/automation';
import { surface } from './ui/canvas';
import { commands } from './ui/commands';
import { CursorLabel } from './ui/cursor-label';
import { embedChrome } from './ui/embed';
import { firstMinute } from './ui/first-minute';
import { GamepadInput, type PadOptions } from './ui/gamepad';
import { wireGallery } from './ui/gallery';
import { Hud } from './ui/hud';
import { bindKeys } from './ui/keys';
import { LiveView } from './ui/live-view';
import { editorOnStage } from './ui/mapping-editor/stage';
import { Notice } from './ui/notice';
import { Tooltip } from './ui/controls';
import { Legend } from './ui/legend';
import { Panel } from './ui/panel';
import { PanelDock } from './ui/panel-dock';
import { forgetLink, PlayerMode } from './ui/player-mode';
import { stagePointer } from './ui/pointer';
import { byId, showFatal } from './ui/page';
import { RecordingDesk } from './ui/recording-desk';
import { runFrames, Screen } from './ui/screen';
import { ShareBox } from './ui/share-box';
import { TimelineBar } from './ui/timeline-bar';
import { offlineAndUpdates } from './ui/updates';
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
  const live = new LiveLoop({ session, predictions, alternates, autopilot, ghostSims: (c) => new Sim(c), now: () => performance.now(), yieldToEvents, onProblem: (m) => (notice.show('error', m), panel.sync()) });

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
  const panel = new Panel(
    session,
    {
      help: () => help.toggle(),
      editor: toggleEditor,
      coach: again,
      ghost: { takes: () => live.ghost.takes(), current: () => live.ghost.current, choose: (id) => (live.ghost.choose(id), id !== null && notice.withdraw(NO_GHOST), panel.sync()) },
      auto: { objectives: () => autopilot.objectives(session.character), current: () => autopilot.objective(session.character)?.id ?? null, choose: (id) => (autopilot.choose(id), panel.sync()), pattern: () => autopilot.pattern(session.character) },
      recording: desk,
      challenge: { list: () => challenge.list(), current: () => challenge.current?.id ?? null, choose: (id) => (challenge.choose(id), panel.sync()), best: (id) => challenge.bestOf(id) },
      player: { get active() { return player.active; }, close: () => player.close(), share: () => desk.share(), download: () => desk.download() },
    },
    byId('panel'),
    tips,
  );
  player.followLinks();
  wireGallery(panel, async (fragment, title) => void (await player.openFragment(fragment, title)), (m) => notice.show('error', m));

  // the editor holds the input at the key pose edited; the player's stage is not the live take's; a stick holding it leaves the mouse only looking
  const held = () => editor.isOpen || player.active || embed;
  const pointer = stagePointer(canvas, { session, live, label, held: () => held() || pad.state().holding });
  const screen = new Screen({
    canvas, surf: view.surface, session, live, view, player, timeline, predictions, autopilot,
    hud: new Hud(byId('hud'), byId('banner')),
    archive: new TakeArchive(store, (m) => notice.show('error', m)),
    workers: () => pool.size,
    legend: new Legend(byId('legend')),
    challenge: () => challenge.state(),
    coach: { guide, card: coachCard, active: () => !help.open && !editor.isOpen && !player.active && !embed, touch: () => pointer.touch() },
    pointer: () => pointer.now(),
    held: () => pointer.heldAt(),
    // a link opened while editing: the editor cancels (it edits the live Sim, not a replay)
    onPlayer: () => editor.isOpen && editor.close(),
    playerChanged: () => (panel.sync(), (app.dataset.mode = player.active ? 'player' : 'live')),
  });

  const toggleAuto = () => (autopilot.toggle(session.character), live.gate.reset(), panel.sync());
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
    coach: () => coachCard.shown,
    dock,
    editorOverlay: () => onStage.drawn(),
    bench: (frames?: number) => benchRecording(simPhysics, session.character, frames),
  };
  installHandle(() => glimpseState(parts), () => desk.shareUrl(), debugHooks(parts));
  runFrames(screen, showFatal);
}

/** What the shipped site adds around the app: the offline worker, and on ?embed the embeddable player's chrome (ui/embed.ts). */
function siteShell(notice: Notice) {
  const problem = (m: string) => notice.show('error', m);
  offlineAndUpdates(byId('update'), problem);
  const embed = isEmbed(location.search);
  const app = byId('app');
  if (embed) embedChrome(app, byId<HTMLAnchorElement>('open-in-glimpse'), problem);
  return { embed, app };
}

/** The gamepad performs on the session's input, like the pointer. */
function gamepad(session: Session, o: Pick<PadOptions, 'held' | 'act' | 'took' | 'changed'>): GamepadInput {
  return new GamepadInput({ input: () => session.stepper.performerInput(), setInput: (u, v) => session.setInput(u, v), generation: () => session.generation, ...o });
}

/** "Keep its mappings" in the player: the recording's custom mappings become the performer's own, said in a notice. */
function keeper(mappings: CustomMappings, notice: Notice, sync: () => void) {
  return (rec: { character: string; mappings: readonly { name: string; custom?: string }[] }) => {
    const m = keptMessage(mappings.keepFrom(rec), rec.character);
    notice.show(m.kind, m.text);
    sync();
  };
}

start().catch(showFatal);
