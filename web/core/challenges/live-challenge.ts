// A challenge on the live screen: choosing one puts its character in its mapping and starts an
// attempt; every reset (R) is the next attempt, judged after each of its steps. The take is an
// attempt from its step 0, and its recording says so, so a shared link is judged again by whoever
// opens it. Best times are kept per challenge in the browser's storage. No DOM.
import type { KeyValueStore } from '../preferences';
import type { Session, SessionSim } from '../session';
import { Attempt, challengeInfo, challenges, type ChallengeInfo, type ChallengeStatus, type ChallengeVerdict, type JudgedSim } from './challenge';

export const BEST_KEY = 'glimpse.challenges.v1';

/** What state() and the HUD report of the challenge on the live screen. */
export interface ChallengeState {
  id: string;
  title: string;
  goal: string;
  /** the world it is performed in */
  world: string;
  /** attempts at it since it was chosen, this one included; 0 before the first begins */
  attempt: number;
  /** simulated s of the attempt judged so far */
  elapsed: number;
  limit: number;
  /** 'interrupted': scrubbed back or another take taken up; R starts a judged attempt again */
  verdict: ChallengeVerdict | 'interrupted';
  progress: ChallengeStatus['progress'];
  stage: number;
  stages: number;
  /** the best time kept for it, s; null before a success */
  best: number | null;
  /** the finish line, world x, for a distance goal */
  finishX: number | null;
}

type Watched = JudgedSim;

export class LiveChallenge {
  private info: ChallengeInfo | null = null;
  private attempt: Attempt | null = null;
  private attempts = 0;
  /** the Sim the attempt runs on (a reset installs a new one: the next attempt), and where its centre of mass started */
  private sim: SessionSim | null = null;
  private startX = 0;
  private interrupted = false;
  private choosing = false;
  private readonly best: Record<string, number>;

  constructor(
    private readonly session: Session,
    private readonly store: KeyValueStore | null,
  ) {
    this.best = readBest(store);
    session.onChange(() => this.follow());
  }

  get current(): ChallengeInfo | null {
    return this.info;
  }

  list(): readonly ChallengeInfo[] {
    return challenges();
  }

  bestOf(id: string): number | null {
    return this.best[id] ?? null;
  }

  /** Takes up challenge `id` (null leaves it): its character in its world, in its mapping, from a reset. */
  choose(id: string | null): void {
    this.end();
    this.attempts = 0;
    this.sim = null;
    const info = id === null ? null : challengeInfo(id);
    if (id !== null && !info) throw new Error(`There is no challenge ${JSON.stringify(id)}.`);
    this.info = info;
    // leaving one: the take stays what it was, an attempt from its start
    if (!info) return;
    // the switches reset on their own, the reset makes sure the attempt starts from the start; what
    // they report on the way (the character before its mapping) is not a performer's change
    this.choosing = true;
    try {
      this.session.setCharacter(info.character, info.world);
      this.session.selectMapping(info.mapping);
      this.session.reset();
    } finally {
      this.choosing = false;
    }
    this.follow();
  }

  /** After each step of the main Sim while an attempt runs. */
  observe = (sim: Watched): void => {
    const a = this.attempt;
    if (!a || a.verdict !== 'running') return;
    if (a.observe(sim) === 'done') this.keepBest(a.status().seconds);
  };

  state(): ChallengeState | null {
    const info = this.info;
    if (!info) return null;
    const s = this.attempt?.status();
    return {
      id: info.id,
      title: info.title,
      goal: info.goal,
      world: info.world,
      attempt: this.attempts,
      elapsed: s?.seconds ?? 0,
      limit: info.seconds,
      verdict: this.interrupted ? 'interrupted' : (s?.verdict ?? 'running'),
      progress: s?.progress ?? { done: 0, of: 0, unit: '' },
      stage: s?.stage ?? 0,
      stages: s?.stages ?? 1,
      best: this.bestOf(info.id),
      finishX: info.finish === null ? null : this.startX + info.finish,
    };
  }

  dispose(): void {
    this.end();
  }

  // after every change the session reports: a fresh take at step 0 in the challenge's character and
  // mapping is the next attempt; another character, world or mapping leaves the challenge; a take taken
  // up or scrubbed back is no longer judged live
  private follow(): void {
    const info = this.info;
    if (!info || this.choosing) return;
    const { session } = this;
    const sim = session.liveSim;
    if (sim.character !== info.character || session.world !== info.world || (sim.stepCount() === 0 && sim.mapping() !== info.mapping)) {
      this.end();
      this.info = null;
      return;
    }
    if (sim !== this.sim && sim.stepCount() === 0) return this.begin(sim);
    if (this.attempt && (sim !== this.sim || session.timeline.scrubbing)) {
      this.end();
      this.interrupted = true;
    }
  }

  private begin(sim: SessionSim): void {
    this.end();
    this.interrupted = false;
    this.attempt = new Attempt(this.info!, sim, ++this.attempts);
    this.sim = sim;
    this.startX = sim.com()[0]!;
    this.session.timeline.challenge = this.info!.id;
    this.session.stepper.watch = this.observe;
  }

  private end(): void {
    if (this.session.stepper.watch === this.observe) this.session.stepper.watch = null;
    this.attempt?.free();
    this.attempt = null;
  }

  private keepBest(seconds: number): void {
    const id = this.info!.id;
    const was = this.best[id];
    if (was !== undefined && was <= seconds) return;
    this.best[id] = seconds;
    try {
      this.store?.setItem(BEST_KEY, JSON.stringify(this.best));
    } catch {
      // a full or refused storage keeps the best time for this visit only
    }
  }
}

function readBest(store: KeyValueStore | null): Record<string, number> {
  const out: Record<string, number> = {};
  let raw: unknown = null;
  try {
    raw = JSON.parse(store?.getItem(BEST_KEY) ?? 'null');
  } catch {
    return out;
  }
  if (typeof raw !== 'object' || raw === null) return out;
  for (const [k, v] of Object.entries(raw)) if (typeof v === 'number' && Number.isFinite(v) && v > 0) out[k] = v;
  return out;
}

/**
 * The HUD's line for a challenge state: what, which attempt, the clock or the verdict, the best.
 * `touch`: a finger performs, and the line names the settings' buttons instead of the keys.
 */
export function challengeLine(c: ChallengeState, touch = false): { text: string; kind: 'run' | 'done' | 'fail' } {
  const best = c.best === null ? '' : ` · best ${c.best.toFixed(2)} s`;
  const head = `${c.title} · attempt ${c.attempt}`;
  const [r, s] = touch ? ['Reset', 'Share link'] : ['R', 'S'];
  switch (c.verdict) {
    case 'done':
      return { text: `✓ ${c.title} in ${c.elapsed.toFixed(2)} s${best} — ${s} shares it, ${r} again`, kind: 'done' };
    case 'fell':
      return { text: `✗ ${head}: fell at ${c.elapsed.toFixed(2)} s — ${r} again`, kind: 'fail' };
    case 'timeUp':
      return { text: `✗ ${head}: time up (${c.limit} s) — ${r} again`, kind: 'fail' };
    case 'interrupted':
      return { text: `${head}: not judged after going back — ${r} for a new attempt`, kind: 'fail' };
    default: {
      const p = c.progress;
      const part = p.unit === 'times' ? ` · ${p.done} of ${p.of}` : p.unit === 's' ? ` · held ${p.done.toFixed(1)} of ${p.of} s` : '';
      return { text: `${head} · ${c.elapsed.toFixed(1)} / ${c.limit} s${part}${best}`, kind: 'run' };
    }
  }
}
