// The predictions a performer saw, recomputed while a recording plays (a shared link, a gallery
// piece, a file). At each replayed step the player holds the exact state the live Sim had and the
// input in force; the samples are placed around that input's point exactly as the live screen
// places them around its pointer (the same PredictionDriver, the same pattern, spacing and
// look-ahead), and the rollouts start from a snapshot of the replay's Sim. So a prediction shown
// at step s is, to the bit, the one the live screen computes at step s of the same performance
// from the same input.
//
// A recording stores no prediction settings (its body is the character, the start, the events and
// the hash: docs/recording-format.md), so a replay's predictions use the viewer's settings now.
// No DOM.
import { inputToPoint, type Input, type Square } from '../input';
import { verdictSeconds, type PredictionSettings } from './prediction-settings';
import type { DisplayedSet, FrameQuestion, PredictionDriver } from './prediction-driver';
import type { Player } from '../player';

/** What a replay's question takes from the viewer's prediction settings. */
export type ReplaySettings = Pick<PredictionSettings, 'pattern' | 'spacing' | 'lookahead' | 'warnWithin' | 'fixedSize'>;

/** The player as the predictions read it. */
export type ReplaySource = Pick<Player, 'recording' | 'sim' | 'step' | 'jumps' | 'customMappings'>;

export class ReplayPredictions {
  /** the player bar's toggle: asked and drawn at all */
  on = true;
  private readonly driver: PredictionDriver;
  private source: ReplaySource | null = null;
  /** bumped for every recording opened, so nothing computed for one is drawn over another */
  private opened = 0;

  constructor(driver: PredictionDriver) {
    this.driver = driver;
  }

  /** The recorded input in force at the player's step: where the performer's pointer was. */
  static inputOf(p: ReplaySource): Input {
    const i = p.sim.input();
    return { u: i[0]!, v: i[1]! };
  }

  /**
   * The question about the player's state now: the samples centred on the recorded input's point
   * in `square`. Its epoch changes at every jump (a seek, a loop back), a mapping or mirror switch
   * and another recording, so nothing asked before one is ever drawn after it.
   */
  question(p: ReplaySource, square: Square, s: ReplaySettings): FrameQuestion {
    if (p !== this.source) {
      this.source = p;
      this.opened++;
    }
    const sim = p.sim;
    return {
      on: this.on,
      epoch: `replay|${this.opened}|${p.jumps}|${sim.mapping()}|${sim.mirror()}`,
      character: p.recording.character,
      world: p.recording.world ?? 'flat',
      stateHash: sim.stateHash(),
      steps: sim.stepCount(),
      snapshot: () => sim.snapshot(),
      cursor: inputToPoint(ReplayPredictions.inputOf(p), square),
      square,
      pattern: s.pattern,
      spacing: s.spacing,
      lookahead: s.lookahead,
      verdictSeconds: verdictSeconds(s),
      fixedSize: s.fixedSize,
      customMappings: p.customMappings,
    };
  }

  /** Once per animation frame, after the player's steps: asks the driver when the question changed. */
  frame(p: ReplaySource, square: Square, s: ReplaySettings, nowMs: number): FrameQuestion {
    const q = this.question(p, square, s);
    this.driver.frame(q, nowMs);
    return q;
  }

  /**
   * The set to draw at the player's step: the driver's displayed set (one generation, all from one
   * state), never one predicted from a later step than the one on screen; null while off or
   * before the first set of this epoch is back.
   */
  shown(p: ReplaySource): DisplayedSet | null {
    if (!this.on || p !== this.source) return null;
    const set = this.driver.displayed();
    return set && set.source.steps <= p.step ? set : null;
  }

  /** The player closed: cancel what is out, keep nothing. */
  stop(): void {
    this.source = null;
    this.driver.invalidate();
  }
}
