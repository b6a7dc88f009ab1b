// One participant running a study: the screens in order (about the study, a practice attempt,
// each block's condition stated before it, the attempts, a break between blocks, the end), the
// condition applied before each block and the settings out of reach meanwhile, and one result row
// per attempt. The page draws the screens (ui/study.ts) and calls tick() every frame. No DOM.
import type { ChallengeState } from '../challenges/live-challenge';
import { trialsFor, type Condition, type StudyDesign, type Trial } from './design';
import type { ResultRow } from './results';

export type Screen =
  | { kind: 'intro' }
  | { kind: 'practice' }
  | { kind: 'block'; block: number; of: number; condition: Condition }
  | { kind: 'trial'; trial: Trial; of: number; practice: boolean }
  | { kind: 'result'; row: ResultRow | null; practice: boolean }
  | { kind: 'break'; done: number; of: number }
  | { kind: 'end' };

/** What a run needs of the page. */
export interface StudyHost {
  /** the condition's settings, before its block (predictions, pattern, look-ahead, automatic control, tempo) */
  apply(condition: Condition, challenge: string): void;
  /** takes up the challenge: its character and mapping, a fresh attempt */
  start(challenge: string): void;
  /** the challenge on the live screen now */
  challenge(): ChallengeState | null;
  /** the live take's simulated seconds (the attempt's, since its reset) */
  takeSeconds(): number;
  /** a link that replays the live take */
  link(): Promise<string>;
  /** the settings are locked (true) or given back (false) */
  lock(on: boolean): void;
}

export class StudyRun {
  readonly trials: Trial[];
  readonly rows: ResultRow[] = [];
  private at = 0;
  private screenNow: Screen = { kind: 'intro' };
  /** the attempt number on screen when the trial started, and the seconds spent in attempts before this one */
  private firstAttempt = 0;
  private spentBefore = 0;
  private lastAttempt = 0;
  /** the live take's seconds at the last frame: what an attempt took when R replaced it */
  private lastSeconds = 0;
  private finishing = false;

  constructor(
    readonly design: StudyDesign,
    readonly participant: number,
    private readonly host: StudyHost,
  ) {
    if (!(Number.isInteger(participant) && participant >= 1 && participant <= 9999)) throw new RangeError('The participant number must be a whole number from 1 to 9999.');
    this.trials = trialsFor(design, participant);
  }

  get screen(): Screen {
    return this.screenNow;
  }

  /** The participant read the screen and goes on (the screen's button). */
  next(): void {
    const s = this.screenNow;
    switch (s.kind) {
      case 'intro':
        this.host.lock(true);
        return this.show(this.design.practice ? { kind: 'practice' } : this.blockScreen(this.trials[0]!));
      case 'practice':
        this.host.apply({ id: 'practice', label: 'Practice', predictions: true }, this.design.challenges[0]!);
        return this.begin({ index: 0, block: 0, condition: { id: 'practice', label: 'Practice', predictions: true }, challenge: this.design.challenges[0]!, attempt: 1 }, true);
      case 'block':
        return this.begin(this.trials[this.at]!, false);
      case 'result': {
        if (s.practice) return this.show(this.blockScreen(this.trials[0]!));
        const t = this.trials[this.at];
        if (!t) return this.finish();
        const prev = this.trials[this.at - 1]!;
        if (t.block !== prev.block) return this.show({ kind: 'break', done: prev.block, of: this.design.conditions.length });
        return this.begin(t, false);
      }
      case 'break':
        return this.show(this.blockScreen(this.trials[this.at]!));
      default:
        return;
    }
  }

  /** Every frame: ends the attempt on screen when the judge says done, or its time is spent. */
  tick(): void {
    const s = this.screenNow;
    if (s.kind !== 'trial' || this.finishing) return;
    const c = this.host.challenge();
    if (!c || c.id !== s.trial.challenge) return;
    if (c.attempt !== this.lastAttempt) {
      // R started the attempt again: what the one before took counts against the limit
      this.spentBefore += this.lastSeconds;
      this.lastAttempt = c.attempt;
    }
    this.lastSeconds = this.host.takeSeconds();
    const spent = this.spentBefore + this.lastSeconds;
    const limit = Math.min(this.design.limit, c.limit);
    if (c.verdict === 'done') return void this.end(s, c, true, c.elapsed);
    if (spent >= limit) void this.end(s, c, false, Math.min(spent, limit));
  }

  private blockScreen(t: Trial): Screen {
    return { kind: 'block', block: t.block, of: this.design.conditions.length, condition: t.condition };
  }

  private begin(t: Trial, practice: boolean): void {
    // before every attempt: taking up the challenge may change the character, and a condition's
    // automatic control is the character's
    if (!practice) this.host.apply(t.condition, t.challenge);
    this.host.start(t.challenge);
    const c = this.host.challenge();
    this.firstAttempt = c?.attempt ?? 1;
    this.lastAttempt = this.firstAttempt;
    this.spentBefore = 0;
    this.lastSeconds = 0;
    this.show({ kind: 'trial', trial: t, of: this.trials.length, practice });
  }

  private async end(s: Extract<Screen, { kind: 'trial' }>, c: ChallengeState, success: boolean, seconds: number): Promise<void> {
    this.finishing = true;
    try {
      const link = await this.host.link();
      const t = s.trial;
      const row: ResultRow = {
        study: this.design.title, participant: this.participant, trial: t.index, block: t.block, condition: t.condition.id, challenge: t.challenge, attempt: t.attempt,
        success, seconds, resets: c.attempt - this.firstAttempt, verdict: success ? 'done' : c.verdict === 'running' ? 'timeUp' : c.verdict, link,
      };
      if (!s.practice) {
        this.rows.push(row);
        this.at++;
      }
      this.show({ kind: 'result', row, practice: s.practice });
    } finally {
      this.finishing = false;
    }
  }

  private finish(): void {
    this.host.lock(false);
    this.show({ kind: 'end' });
  }

  private show(s: Screen): void {
    this.screenNow = s;
  }
}
