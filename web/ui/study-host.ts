// The study's hold on the page (core/study/run.ts StudyHost): a condition set as the performer's
// own settings would be (predictions, pattern, look-ahead, tempo, automatic control), the
// challenge taken up, the settings and the take list out of reach while a participant performs.
import type { LiveChallenge } from '../core/challenges/live-challenge';
import type { AutoPilot } from '../core/control/auto-pilot';
import type { Session } from '../core/session';
import type { Condition } from '../core/study/design';
import { DEFAULT_PATTERN, LOOKAHEAD_DEFAULT_S } from '../core/sampling';
import { TEMPO_DEFAULT } from '../core/tempo';
import { StudyView } from './study';

export interface StudyParts {
  root: HTMLElement;
  app: HTMLElement;
  session: Session;
  challenge: LiveChallenge;
  autopilot: AutoPilot;
  shareUrl(): Promise<string>;
  problem(message: string): void;
  /** after the settings changed under the panel */
  changed(): void;
}

export function studyMode(p: StudyParts): StudyView {
  const prefs = p.session.preferences;
  let condition: Condition | null = null;
  const view = new StudyView(
    p.root,
    {
      // unset options are the page's defaults, not whatever this browser's performer chose
      apply: (c) => {
        condition = c;
        prefs.setPrediction('on', c.predictions);
        prefs.setPrediction('pattern', c.pattern ?? DEFAULT_PATTERN);
        prefs.setPrediction('lookahead', c.lookahead ?? LOOKAHEAD_DEFAULT_S);
        prefs.setTempo(c.tempo ?? TEMPO_DEFAULT);
      },
      start: (id) => {
        p.challenge.choose(id);
        // automatic control is the character's: once the challenge has put it on stage
        p.autopilot.choose(condition?.auto ?? null);
        if (p.session.paused) p.session.setPaused(false);
        p.changed();
      },
      challenge: () => p.challenge.state(),
      takeSeconds: () => p.session.sim.time(),
      link: () => p.shareUrl(),
      lock: (on) => {
        p.app.dataset.study = on ? 'running' : '';
        p.changed();
      },
    },
    p.problem,
  );
  const open = () => view.openFragment(location.hash);
  window.addEventListener('hashchange', open);
  open();
  return view;
}
