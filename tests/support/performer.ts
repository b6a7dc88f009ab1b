// A scripted performer, as the gallery and the challenges' recordings are made: the input moved
// smoothly between holds at one step per frame (tempo 1/3 at 60 Hz), with automatic balance from
// predictions where a piece asks for it, recorded by the app's own Recorder.
import { Sim } from '../../web/physics';
import { Recorder } from '../../web/core/recording/recorder';
import type { Recording } from '../../web/core/recording/model';
import { parseControlBody, patternFor, solve } from '../../web/core/control/autocontrol';
import { decodeRollout } from '../../web/core/predictions/predictions';
import { inputToPx, samplesFor, type Rect } from '../../web/core/sampling';

const AREA: Rect = { x: 0, y: 0, width: 450, height: 450 };

/** (u, v, seconds, ramp): move the cursor there over `ramp` seconds (smoothly, as a hand does;
 * 0 jumps), and hold it for the rest of `seconds` */
export type Hold = [number, number, number, number?];
export interface Piece {
  file: string;
  title: string;
  character: string;
  mapping?: string;
  balance: boolean;
  /** the automatic-control objective (an id in the character's control.objectives); 'balance' if not given */
  objective?: string;
  /** the objective while mirrored (Tab), for a piece whose support leg swaps with the mirror */
  mirroredObjective?: string;
  /** the challenge the performance is an attempt at (its recording says so) */
  challenge?: string;
  /** the world it is performed in (physics-wasm/worlds), flat if not given */
  world?: string;
  /** holds; a 'tab' entry toggles the mirror, an `objective` entry chooses another objective (as the panel does) from then on */
  script: (Hold | 'tab' | { objective: string })[];
}

/** Performs a piece at one step per frame (tempo ⅓ at 60 Hz); returns its recording. */
export function perform(piece: Piece): Recording {
  const sim = Sim.withWorld(piece.character, piece.world ?? 'flat');
  const scout = Sim.withWorld(piece.character, piece.world ?? 'flat');
  try {
    if (piece.mapping) sim.setMapping(piece.mapping);
    const rec = new Recorder(sim);
    const body = parseControlBody(Sim.characterSpec(piece.character));
    let chosen = piece.objective ?? 'balance';
    const objective = (mirrored: boolean) => {
      const id = (mirrored && piece.mirroredObjective) || chosen;
      const found = body.objectives.find((o) => o.id === id);
      if (!found) throw new Error(`${piece.character} has no objective "${id}"`);
      return found;
    };
    let auto: { u: number; v: number } | null = null;
    let from = { u: sim.input()[0]!, v: sim.input()[1]! };
    for (const part of piece.script) {
      if (part === 'tab') {
        rec.mirror(!sim.mirror());
        continue;
      }
      if (!Array.isArray(part)) {
        chosen = part.objective;
        continue;
      }
      const [tu, tv, seconds, ramp = 0] = part;
      const start = from;
      from = { u: tu, v: tv };
      for (let i = 0, n = Math.round(seconds / sim.dt); i < n; i++) {
        const a = ramp > 0 ? Math.min(1, (i * sim.dt) / ramp) : 1;
        const k = a * a * (3 - 2 * a);
        const u = start.u + k * (tu - start.u);
        const v = start.v + k * (tv - start.v);
        if (piece.balance) {
          // last frame's predictions along the ankle axis, around the cursor
          if (auto) rec.input(auto.u, auto.v, true);
          else rec.input(u, v);
          const snapshot = sim.snapshot();
          const balance = objective(sim.mirror());
          const samples = samplesFor(patternFor(balance), inputToPx(u, v, AREA), 75, AREA).map((s) => {
            scout.restore(snapshot);
            const r = decodeRollout(scout.rollout(s.u, s.v, 0.35, 0));
            return { u: s.u, v: s.v, failed: r.failed, pose: r.final };
          });
          auto = solve(balance, body, samples, { u, v });
        } else {
          rec.input(u, v);
        }
        sim.step(1);
      }
    }
    return rec.take({ name: piece.title, ...(piece.challenge !== undefined && { challenge: piece.challenge }) });
  } finally {
    sim.free();
    scout.free();
  }
}

