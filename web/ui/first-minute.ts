// What teaches a newcomer: the guide's card (core/coach.ts), the help, and the key poses drawn on
// the square while the guide is showing (or whenever the performer asks for them).
import type { CharacterCatalog } from '../core/characters';
import { Coach } from '../core/coach';
import type { Preferences } from '../core/preferences';
import type { Session } from '../core/session';
import { CoachCard } from './coach-card';
import { Help } from './help';
import { keyPoseLayer } from './key-poses';
import { byId } from './page';

/** `pad`: the gamepad connected, for the help (null while none is). */
export function firstMinute(session: Session, catalog: CharacterCatalog, preferences: Preferences, pad: () => string | null) {
  const guide = new Coach({
    character: () => session.character,
    mapping: () => session.sim.mapping(),
    words: (c) => catalog.get(c).perform,
    coached: (c) => preferences.settings.coached.includes(c),
    done: (c) => preferences.coachedOn(c),
    lookahead: () => preferences.settings.predictions.lookahead,
  });
  const card = new CoachCard(byId('coach'), () => guide.skip());
  const again = () => (preferences.coachAgain(), guide.restart());
  const words = () => {
    const perform = catalog.get(session.character).perform;
    return { who: perform?.who ?? session.character, mapping: session.sim.mapping(), m: perform?.mappings[session.sim.mapping()] ?? null };
  };
  const help = new Help(byId('help'), { words, coachAgain: again, pad });
  byId('help-button').addEventListener('click', (e) => (help.toggle(), (e.currentTarget as HTMLElement).blur()));
  const keyPoses = keyPoseLayer(session, () => preferences.settings.display.keyPoses || card.shown !== null);
  return { guide, card, help, again, keyPoses };
}
