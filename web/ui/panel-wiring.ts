// The settings panel on the page's parts (main.ts builds them): each of its actions is one of theirs.
import type { LiveChallenge } from '../core/challenges/live-challenge';
import type { AutoPilot } from '../core/control/auto-pilot';
import type { LiveLoop } from '../core/live';
import type { Session } from '../core/session';
import { simPhysics } from '../core/sim-physics';
import { NO_GHOST } from '../core/takes/ghost';
import type { Tooltip } from './controls';
import type { Notice } from './notice';
import { byId } from './page';
import { Panel } from './panel';
import type { PlayerMode } from './player-mode';
import type { RecordingDesk } from './recording-desk';

export interface PanelDeps {
  session: Session;
  help: { toggle(): void };
  toggleEditor: () => void;
  again: () => void;
  live: LiveLoop;
  notice: Notice;
  autopilot: AutoPilot;
  desk: RecordingDesk;
  challenge: LiveChallenge;
  player: PlayerMode;
  tips: Tooltip;
  characterFile: { pick(): void };
  /** made after the panel (it must bind its keys before the page's) */
  study: () => { openDesigner(): void };
}

/** The settings panel on the page's parts: each of its actions is one of theirs. */
export function settingsPanel(d: PanelDeps): Panel {
  const { session, live, notice, autopilot, desk, challenge, player } = d;
  const panel: Panel = new Panel(
    session,
    {
      help: () => d.help.toggle(),
      editor: d.toggleEditor,
      coach: d.again,
      ghost: { takes: () => live.ghost.takes(), current: () => live.ghost.current, choose: (id) => (live.ghost.choose(id), id !== null && notice.withdraw(NO_GHOST), panel.sync()) },
      auto: { objectives: () => autopilot.objectives(session.character), current: () => autopilot.objective(session.character)?.id ?? null, choose: (id) => (autopilot.choose(id), panel.sync()), pattern: () => autopilot.pattern(session.character) },
      recording: desk,
      study: () => d.study().openDesigner(),
      characterFile: () => d.characterFile.pick(),
      worlds: () => ['flat', ...simPhysics.worlds().filter((w) => w !== 'flat')],
      challenge: { list: () => challenge.list(), current: () => challenge.current?.id ?? null, choose: (id) => (challenge.choose(id), panel.sync()), best: (id) => challenge.bestOf(id) },
      player: { get active() { return player.active; }, close: () => player.close(), share: () => desk.share(), download: () => desk.download() },
    },
    byId('panel'),
    d.tips,
  );
  return panel;
}
