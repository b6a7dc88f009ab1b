// Challenges as the page sees them: the embedded list (physics-wasm/challenges/*.json), one
// attempt judged live after every step, and a recording judged again from its replay. The judge
// itself is the physics' (Judge in physics-wasm/src/challenge.rs): it reads the Sim's link poses,
// centre of mass, failure and highlight criteria, so a replay anywhere gets the verdict the
// performance got. No DOM.
import { Judge, Sim } from '../../physics';
import type { PhysicsSim } from '../physics-port';
import { Replayer } from '../recording/replay';
import { worldOf, type Recording } from '../recording/model';
import { messageOf } from '../text';

export interface ChallengeInfo {
  id: string;
  title: string;
  character: string;
  mapping: string;
  /** the attempt's time limit, simulated s */
  seconds: number;
  /** what to do, in the performer's words */
  goal: string;
  /** a distance goal's finish line, m from the start's centre of mass; null for others */
  finish: number | null;
  /** the world it is performed in (physics-wasm/worlds), flat unless it says */
  world: string;
}

export type ChallengeVerdict = 'running' | 'done' | 'fell' | 'timeUp';

/** The judge's account of an attempt so far. */
export interface ChallengeStatus {
  id: string;
  verdict: ChallengeVerdict;
  /** steps judged: to the verdict once given */
  steps: number;
  seconds: number;
  limit: number;
  /** the goal's parts met, of `stages` */
  stage: number;
  stages: number;
  /** the current part's progress: s held, or times done, of how many */
  progress: { done: number; of: number; unit: '' | 's' | 'times' };
}

/** What the judge reads of a Sim. */
export type JudgedSim = Pick<PhysicsSim, 'linkPoses' | 'com' | 'failed' | 'good'>;

const VERDICTS: readonly ChallengeVerdict[] = ['running', 'done', 'fell', 'timeUp'];

let catalog: ChallengeInfo[] | null = null;

/** Every embedded challenge, by id (read once). */
export function challenges(): readonly ChallengeInfo[] {
  return (catalog ??= Judge.challenges().map((id) => infoOf(JSON.parse(Judge.challengeSpec(id)) as Record<string, unknown>)));
}

export function challengeInfo(id: string): ChallengeInfo | null {
  return challenges().find((c) => c.id === id) ?? null;
}

function infoOf(j: Record<string, unknown>): ChallengeInfo {
  const str = (k: string) => {
    const v = j[k];
    if (typeof v !== 'string') throw new Error(`challenge ${String(j.id)}: ${k} must be a string`);
    return v;
  };
  const finish = j.finish;
  return {
    id: str('id'),
    title: str('title'),
    character: str('character'),
    mapping: str('mapping'),
    seconds: Number(j.seconds),
    goal: str('goal'),
    finish: typeof finish === 'number' ? finish : null,
    world: typeof j.world === 'string' ? j.world : 'flat',
  };
}

/** One attempt: judged from the state `sim` is in now, then after every step. Free it when done. */
export class Attempt {
  private readonly judge: Judge;
  private verdictNow: ChallengeVerdict = 'running';

  constructor(
    readonly info: ChallengeInfo,
    sim: JudgedSim,
    /** which attempt at this challenge this is, from 1 */
    readonly number = 1,
  ) {
    this.judge = new Judge(info.id);
    try {
      this.judge.begin(sim.linkPoses(), sim.com());
    } catch (e) {
      this.judge.free();
      throw e;
    }
  }

  get verdict(): ChallengeVerdict {
    return this.verdictNow;
  }

  /** After one step of `sim`; the verdict (it stays once given). */
  observe(sim: JudgedSim): ChallengeVerdict {
    if (this.verdictNow !== 'running') return this.verdictNow;
    const code = this.judge.observe(sim.linkPoses(), sim.com(), sim.failed(), sim.good());
    this.verdictNow = VERDICTS[code] ?? 'running';
    return this.verdictNow;
  }

  status(): ChallengeStatus {
    return JSON.parse(this.judge.status()) as ChallengeStatus;
  }

  free(): void {
    this.judge.free();
  }
}

/** A recording's verdict on the challenge it names, judged again step by step from its replay. */
export type Judged = { status: ChallengeStatus; info: ChallengeInfo } | { error: string };

/** A judged recording in the performer's words: "✓ verified: Hop a metre in 4.20 s", or why not. */
export function verdictText(j: Judged): { text: string; ok: boolean } {
  if ('error' in j) return { text: `✗ ${j.error}`, ok: false };
  const { status: s, info } = j;
  switch (s.verdict) {
    case 'done':
      return { text: `✓ verified: ${info.title} in ${s.seconds.toFixed(2)} s`, ok: true };
    case 'fell':
      return { text: `✗ ${info.title} not completed: fell at ${s.seconds.toFixed(2)} s`, ok: false };
    case 'timeUp':
      return { text: `✗ ${info.title} not completed in its ${info.seconds} s`, ok: false };
    default:
      return { text: `✗ ${info.title} not completed: the recording ends at ${s.seconds.toFixed(2)} s`, ok: false };
  }
}

export function judgeRecording(rec: Recording): Judged | null {
  if (rec.challenge === undefined) return null;
  const info = challengeInfo(rec.challenge);
  if (!info) return { error: `This link names a challenge this version does not have (${rec.challenge}).` };
  if (info.character !== rec.character) return { error: `The challenge ${info.title} is for ${info.character}; this recording is of ${rec.character}.` };
  if (info.world !== worldOf(rec)) return { error: `The challenge ${info.title} is in the world ${info.world}; this recording was performed in ${worldOf(rec)}.` };
  const sim = Sim.withWorld(rec.character, info.world);
  let attempt: Attempt | null = null;
  try {
    const player = new Replayer(rec, sim);
    if (sim.mapping() !== info.mapping) return { error: `${info.title} is performed in the ${info.mapping} mapping; this recording starts in ${sim.mapping()}.` };
    attempt = new Attempt(info, sim);
    // the live judge sees the Sim after every step from the reset: so does this one
    while (!player.done) {
      player.advance(player.step + 1);
      if (attempt.observe(sim) !== 'running') break;
    }
    return { status: attempt.status(), info };
  } catch (e) {
    return { error: `The replay could not be judged: ${messageOf(e)}` };
  } finally {
    attempt?.free();
    sim.free();
  }
}
