// Automatic control in the app (paper §4): which objective is on, the sample pattern it needs, and
// each frame the input it chooses from the predictions on screen. The solving itself is
// autocontrol.ts; this is the per-frame policy around it. No DOM.
//
// Only a set sampled with the objective's own pattern is used (three collinear samples along the
// controlled axis): just after switching on, or after a jump, there is none yet and the
// performer's input applies until one arrives, a frame or two later.
import { parseControlBody, patternFor, solve, type AutoInput, type ControlBody, type Objective } from './autocontrol';
import type { Input } from '../input';
import type { DisplayedSet } from '../predictions/prediction-driver';
import { quantise } from '../recording/model';
import type { PatternName } from '../sampling';

export class AutoPilot {
  private readonly bodies = new Map<string, ControlBody>();
  /** the objective chosen (by id), null: off */
  private chosen: string | null = null;
  /** what A turns back on */
  private remembered: string | null = null;
  private readonly spec: (character: string) => string;

  /** `spec` gives a character's JSON (Sim.characterSpec), read once per character. */
  constructor(spec: (character: string) => string) {
    this.spec = spec;
  }

  private body(character: string): ControlBody {
    let b = this.bodies.get(character);
    if (!b) {
      b = parseControlBody(this.spec(character));
      this.bodies.set(character, b);
    }
    return b;
  }

  /** the character's objectives, from its data (none for a character without `control`) */
  objectives(character: string): readonly Objective[] {
    return this.body(character).objectives;
  }

  /** The objective in force for this character, or null (off, or the character lacks it). */
  objective(character: string): Objective | null {
    if (this.chosen === null) return null;
    return this.objectives(character).find((o) => o.id === this.chosen) ?? null;
  }

  /** the chosen objective's id whatever the character, null: off */
  get choice(): string | null {
    return this.chosen;
  }

  choose(id: string | null): void {
    this.chosen = id;
    if (id !== null) this.remembered = id;
  }

  /** `A`: off ⇄ the last objective chosen (the character's first if it lacks that one). */
  toggle(character: string): void {
    if (this.objective(character)) return this.choose(null);
    const all = this.objectives(character);
    const pick = all.find((o) => o.id === this.remembered) ?? all[0];
    this.choose(pick ? pick.id : null);
  }

  /** The pattern the predictions must use while the objective is on, else null (the performer's). */
  pattern(character: string): PatternName | null {
    const o = this.objective(character);
    return o ? patternFor(o) : null;
  }

  /**
   * The input for this frame from the set on screen, quantised as the Sim will receive it; the
   * other axis is the performer's (`cursor`). Null while off or before a set of the right
   * pattern has arrived.
   */
  solve(character: string, shown: DisplayedSet | null, cursor: Input): AutoInput | null {
    const objective = this.objective(character);
    if (!objective || !shown || shown.source.pattern !== patternFor(objective)) return null;
    const samples = shown.predictions
      .filter((p) => p.verdict !== 'missing')
      .map((p) => ({ u: p.u, v: p.v, failed: p.failed, pose: p.result?.final ?? null }));
    const a = solve(objective, this.body(character), samples, cursor);
    return { ...a, u: quantise(a.u), v: quantise(a.v) };
  }
}
