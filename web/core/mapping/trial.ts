// Try: the draft with physics, on a Sim of its own. Posing is kinematic (while the editor is open
// the body never moves by physics), so it cannot say what the character will do with a key pose;
// Try answers that: a fresh Sim of the character, from its standing start, holds the selected key
// pose for a few simulated seconds. That Sim is never the live one, so nothing it does reaches the
// performance or its recording. No DOM.
import type { PhysicsSim } from '../physics-port';
import type { MappingDraft } from './draft';
import { PREVIEW_NAME } from './spec';

/** What Try uses of its Sim. */
export type TrialSim = Pick<PhysicsSim, 'addMapping' | 'setMapping' | 'setInput' | 'step' | 'linkPoses' | 'targetPoses' | 'failed' | 'dt' | 'free'>;

/** Simulated seconds a try runs; its last moment then stays on screen until the performer poses again. */
export const TRIAL_SECONDS = 2;

/** Longest real interval one frame may account for, as in the live loop: a hidden tab does not fast-forward. */
const MAX_FRAME_SECONDS = 0.1;

/** How a try went so far. */
export interface TrialState {
  /** simulated seconds run */
  seconds: number;
  /** when the character met its failure condition (fell), null while it has not */
  fellAt: number | null;
  /** TRIAL_SECONDS have run */
  done: boolean;
}

export class Trial {
  private steps = 0;
  private owed = 0;
  private fell: number | null = null;
  private readonly total: number;
  /** the try's Sim starts where the character starts; it is shown where the edited key pose stands */
  private readonly dx: number;

  /** Holds the draft's selected key pose on `sim` (a fresh one, freed here); throws if the Sim refuses the draft. */
  constructor(
    private readonly sim: TrialSim,
    draft: MappingDraft,
    x: number,
  ) {
    try {
      sim.addMapping(draft.jsonAs(PREVIEW_NAME));
      sim.setMapping(PREVIEW_NAME);
      const [u, v] = draft.inputOf();
      sim.setInput(u, v);
      this.total = Math.round(TRIAL_SECONDS / sim.dt);
      this.dx = x - sim.linkPoses()[0]!;
    } catch (e) {
      sim.free();
      throw e;
    }
  }

  /** One frame of `realSeconds` at `tempo` (simulated seconds per real second). Throws if the physics fails. */
  advance(realSeconds: number, tempo: number): void {
    if (this.steps >= this.total) return;
    this.owed += Math.min(Math.max(0, realSeconds), MAX_FRAME_SECONDS) * Math.max(0, tempo);
    const n = Math.min(this.total - this.steps, Math.floor(this.owed / this.sim.dt + 1e-9));
    if (n <= 0) return;
    this.owed -= n * this.sim.dt;
    this.sim.step(n);
    this.steps += n;
    if (this.fell === null && this.sim.failed()) this.fell = this.steps * this.sim.dt;
  }

  state(): TrialState {
    return { seconds: this.steps * this.sim.dt, fellAt: this.fell, done: this.steps >= this.total };
  }

  /** Link poses now, where the edited key pose stands. */
  poses(): Float64Array {
    return this.shifted(this.sim.linkPoses());
  }

  /** The pose the try's actuators pull towards, likewise. */
  target(): Float64Array {
    return this.shifted(this.sim.targetPoses());
  }

  free(): void {
    this.sim.free();
  }

  private shifted(p: Float64Array): Float64Array {
    for (let i = 0; i < p.length; i += 3) p[i] += this.dx;
    return p;
  }
}

/**
 * The editor's try, if one is on: at most one at a time. Who shows it hears when a try falls or
 * ends (news()), not at every frame.
 */
export class Trying {
  private trial: Trial | null = null;
  /** the try's state as it was last told */
  private said = '';

  /** The try on screen, null while posing. */
  get now(): Trial | null {
    return this.trial;
  }

  /** Starts a try of the draft's selected key pose on `sim`, shown at `x`; throws as Trial does. */
  start(sim: TrialSim, draft: MappingDraft, x: number): void {
    this.trial = new Trial(sim, draft, x);
    this.said = '';
  }

  /** Ends the try, if one is on; true if one was. */
  stop(): boolean {
    const t = this.trial;
    if (!t) return false;
    this.trial = null;
    this.said = '';
    t.free();
    return true;
  }

  /** True once each time the try falls or ends. */
  news(): boolean {
    const t = this.trial;
    if (!t) return false;
    const st = t.state();
    const said = `${st.fellAt}|${st.done}`;
    if (said === this.said) return false;
    this.said = said;
    return true;
  }
}
