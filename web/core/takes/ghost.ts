// The ghost of an earlier take (issue 7): while performing, a finished take is replayed in step
// with the live one, so the performer sees where they were at this moment last time and can
// match it or beat it. In step means at the same step count: a take starts at step 0 after a reset,
// and a re-take continues the step count of the take it branched from. The replay is the
// reference Replayer on a Sim of its own, so the ghost is exactly the take (its final hash is the
// take's). No DOM.
import { RecordingError, Replayer, type Recording, type SimLike } from '../recording';
import type { PhysicsSim } from '../physics-port';

/** What the ghost looks like now. */
export interface GhostPose {
  /** the step shown: the live step, or the take's end once the live one has gone past it */
  step: number;
  /** [x, y, angle] per link, world metres (Sim.linkPoses()) */
  poses: Float64Array;
  /** the live take has gone past the end of the ghost's take: it stands at its last pose */
  ended: boolean;
}

/** Keyframes every half second: following a scrub back costs at most that much replay. */
const GHOST_KEYFRAME_STEPS = 90;

export type GhostSim = SimLike & Pick<PhysicsSim, 'linkPoses' | 'free'>;

export class Ghost {
  private readonly replayer: Replayer;
  private shown: GhostPose | null = null;

  /** Throws a RecordingError when the take cannot be replayed into `sim` (which it then frees). */
  constructor(
    /** the take's id in Takes */
    readonly take: number,
    readonly recording: Recording,
    private readonly sim: GhostSim,
  ) {
    try {
      this.replayer = new Replayer(recording, sim, { keyframeEvery: GHOST_KEYFRAME_STEPS });
    } catch (e) {
      sim.free();
      throw e;
    }
  }

  get character(): string {
    return this.recording.character;
  }

  /**
   * The ghost at the live take's step `liveStep`. Forward is a few steps per frame; back (the
   * performer scrubbed, or took up another take) restores a keyframe. Throws the Replayer's
   * RecordingError if the physics refuses the replay, and a RecordingError at the take's end if
   * the replay did not reproduce it (a take kept from another version of the physics): what was
   * shown until then was not that take.
   */
  at(liveStep: number): GhostPose {
    const step = Math.min(Math.max(0, Math.floor(liveStep)), this.recording.endStep);
    if (this.shown && this.shown.step === step) return { ...this.shown, ended: liveStep > this.recording.endStep };
    this.replayer.seek(step);
    if (step === this.recording.endStep && this.replayer.hash() !== this.recording.finalHash) {
      throw new RecordingError('replay', `Replayed here it ends in state ${this.replayer.hash()}, not the recorded ${this.recording.finalHash}: it was recorded by another version of Glimpse's physics.`);
    }
    this.shown = { step, poses: this.sim.linkPoses(), ended: liveStep > this.recording.endStep };
    return this.shown;
  }

  /** The ghost Sim's state hash at the step last shown. */
  hash(): string {
    return this.replayer.hash();
  }

  free(): void {
    this.sim.free();
  }
}

/** What the ghost track reads of the live take. */
export interface GhostHost {
  /** the finished takes that can be ghosted: id, name, character, length in steps */
  finished(): readonly { id: number; name: string; character: string; steps: number }[];
  /** the recording of take `id`, null when it is gone or is the live one */
  recording(id: number): Recording | null;
  /** a Sim of `character` in `world` for the ghost's own replay */
  sim(character: string, world: string): GhostSim;
  /** fixed step of the live take, s (for the labels) */
  dt(): number;
}

/** What G says when there is no finished take to ghost. */
export const NO_GHOST = 'There is no finished take to ghost yet: perform, press R to start a new take, then G.';

/**
 * The ghost the performer chose: which take (G ghosts the last finished one; the panel chooses
 * any), its replay built when first shown, and where it stands at the live step. No DOM.
 */
export class GhostTrack {
  private choice: number | null = null;
  private ghost: Ghost | null = null;
  private now: GhostPose | null = null;

  constructor(private readonly host: GhostHost) {}

  /** the take chosen, null while off */
  get current(): number | null {
    return this.choice;
  }

  /** the takes to choose from, with labels */
  takes(): { id: number; label: string }[] {
    const dt = this.host.dt();
    return this.host.finished().filter((t) => t.steps > 0).map((t) => ({ id: t.id, label: `${t.name} (${t.character}, ${(t.steps * dt).toFixed(1)} s)` }));
  }

  choose(id: number | null): void {
    this.ghost?.free();
    this.ghost = null;
    this.now = null;
    this.choice = id;
  }

  /** `G`: off ⇄ the last finished take. False when there is none to ghost (say NO_GHOST). */
  toggle(): boolean {
    if (this.choice !== null) {
      this.choose(null);
      return true;
    }
    const last = this.takes().at(-1);
    if (!last) return false;
    this.choose(last.id);
    return true;
  }

  /**
   * The ghost at the live step, null while off. A take that is gone (or live now) turns it off;
   * one that cannot be replayed throws after turning it off, so the caller can say why.
   */
  at(liveStep: number): GhostPose | null {
    if (this.choice === null) return null;
    const rec = this.host.recording(this.choice);
    if (!rec) {
      this.choose(null);
      return null;
    }
    try {
      this.ghost ??= new Ghost(this.choice, rec, this.host.sim(rec.character, rec.world ?? 'flat'));
      return (this.now = this.ghost.at(liveStep));
    } catch (e) {
      this.choose(null);
      throw e;
    }
  }

  /** The ghost last shown and where, null while off. */
  shown(): { ghost: Ghost; pose: GhostPose } | null {
    return this.ghost && this.now ? { ghost: this.ghost, pose: this.now } : null;
  }
}
