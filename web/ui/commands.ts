// What each key (ui/keys.ts Action) does, in one place: while the player shows a recording the
// keys drive the player and the live take waits; while the mapping editor is open the live take
// stands still (the session ignores what would change it) and R puts the key pose being edited
// back; otherwise they drive the live take. A gamepad's buttons come here too. The embeddable
// player (?embed) is only a player: nothing there closes it or reaches the live take behind it.
import type { Session } from '../core/session';
import type { Action } from './keys';

export interface CommandTargets {
  session: Session;
  player: { readonly active: boolean; toggle(): void; seek(step: number): void; close(): void; inStep(): number; togglePredictions(): void };
  editor: { readonly isOpen: boolean; close(): void; putBack(): void };
  help: { readonly open: boolean; toggle(): void; close(): void };
  shareBox: { readonly open: boolean; hide(): void };
  /** the settings panel; Escape closes it where it is a drawer over the stage's room */
  dock: { readonly open: boolean; readonly drawer: boolean; close(): void };
  share(): void;
  toggleEditor(): void;
  toggleGhost(): void;
  toggleAuto(): void;
  /** the page is the embeddable player */
  embed: boolean;
}

/** The dispatch: give it to bindKeys. */
export function commands(t: CommandTargets): (a: Action) => void {
  const { session, player, editor, help, shareBox } = t;
  const runPlayer = (a: Action): void => {
    switch (a.type) {
      case 'pause': return player.toggle();
      case 'reset': return player.seek(player.inStep());
      case 'share': return t.share();
      case 'help': return help.toggle();
      case 'predictions': return player.togglePredictions();
      case 'escape':
        if (help.open) return help.close();
        if (shareBox.open) return shareBox.hide();
        return player.close();
    }
  };
  const runEmbed = (a: Action): void => {
    if (player.active && (a.type === 'pause' || a.type === 'reset' || a.type === 'predictions')) runPlayer(a);
  };
  return (a) => {
    if (t.embed) return runEmbed(a);
    if (player.active) return runPlayer(a);
    switch (a.type) {
      case 'pause': return session.togglePause();
      case 'reset': return editor.isOpen ? editor.putBack() : session.reset();
      case 'tempoDown': return session.preferences.tempoDown();
      case 'tempoUp': return session.preferences.tempoUp();
      case 'character': return session.nextCharacter();
      case 'mapping': return void (editor.isOpen || session.selectMapping(a.index));
      case 'mirror': return editor.isOpen ? undefined : session.toggleMirror();
      case 'step': return session.stepOnce();
      case 'pattern': return session.preferences.cyclePattern(a.step);
      case 'spacing': return session.preferences.stepSpacing(a.step);
      case 'auto': return t.toggleAuto();
      case 'markIn': return session.timeline.mark('in');
      case 'markOut': return session.timeline.mark('out');
      case 'share': return t.share();
      case 'editor': return t.toggleEditor();
      case 'ghost': return t.toggleGhost();
      case 'help': return help.toggle();
      case 'predictions': return session.preferences.setPrediction('on', !session.settings.predictions.on);
      case 'escape':
        if (help.open) return help.close();
        if (shareBox.open) return shareBox.hide();
        if (editor.isOpen) return editor.close();
        if (t.dock.drawer && t.dock.open) return t.dock.close();
        return;
    }
  };
}
