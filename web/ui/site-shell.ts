// The page's glue around the app that main.ts wires: the shipped site's shell (the offline worker,
// the embeddable player's chrome), the gamepad on the session's input, and keeping a recording's
// mappings from the player.
import { isEmbed } from '../core/embed';
import { keptMessage, type CustomMappings } from '../core/mapping/store';
import type { Session } from '../core/session';
import { embedChrome } from './embed';
import { GamepadInput, type PadOptions } from './gamepad';
import type { Notice } from './notice';
import { byId } from './page';
import { offlineAndUpdates } from './updates';

/** What the shipped site adds around the app: the offline worker, and on ?embed the embeddable player's chrome (ui/embed.ts). */
export function siteShell(notice: Notice) {
  const problem = (m: string) => notice.show('error', m);
  offlineAndUpdates(byId('update'), problem);
  const embed = isEmbed(location.search);
  const app = byId('app');
  if (embed) embedChrome(app, byId<HTMLAnchorElement>('open-in-glimpse'), problem);
  return { embed, app };
}

/** The gamepad performs on the session's input, like the pointer. */
export function gamepad(session: Session, o: Pick<PadOptions, 'held' | 'act' | 'took' | 'changed'>): GamepadInput {
  return new GamepadInput({ input: () => session.stepper.performerInput(), setInput: (u, v) => session.setInput(u, v), generation: () => session.generation, ...o });
}

/** "Keep its mappings" in the player: the recording's custom mappings become the performer's own, said in a notice. */
export function keeper(mappings: CustomMappings, notice: Notice, sync: () => void) {
  return (rec: { character: string; mappings: readonly { name: string; custom?: string }[] }) => {
    const m = keptMessage(mappings.keepFrom(rec), rec.character);
    notice.show(m.kind, m.text);
    sync();
  };
}
