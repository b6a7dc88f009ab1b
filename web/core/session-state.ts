// What window.glimpse.state() reports about the session: plain data, a fresh copy each call.
import { characterExtent } from './character';
import type { Input } from './input';
import type { Session } from './session';
import type { SessionSim } from './stepper';
import type { RecordingState } from './takes/live-take';

/** What the stage shows of the character: [x, y, angle] per link, the desired pose, the centre of mass (the camera follows it). */
export interface ShownPose {
  poses: Float64Array;
  target: Float64Array;
  com: Float64Array;
}

/** What anyone may read of the main Sim. */
export type SimReads = Pick<SessionSim, 'character' | 'dt' | 'time' | 'stepCount' | 'stateHash' | 'snapshot' | 'mappings' | 'mapping' | 'mirror' | 'input' | 'gainScale' | 'linkPoses' | 'targetPoses' | 'jointAngles' | 'com' | 'failed'>;

/** What `window.glimpse.state()` reports about the session (plain data, a fresh copy each call). */
export interface SessionState {
  character: string;
  /** the world the character is in (an id of Sim.worlds()) */
  world: string;
  characters: string[];
  mapping: string;
  mappings: string[];
  mirror: boolean;
  paused: boolean;
  /** simulated seconds per real second: the tempo the performer chose */
  tempo: number;
  /** the tempo the simulation runs at now: the chosen one, or lower while adaptive tempo holds it back */
  runningTempo: number;
  /** simulated seconds since the last reset */
  time: number;
  /** fixed steps since the last reset */
  steps: number;
  /** 16 hex digits over the whole simulation state */
  hash: string;
  /** the input the current PD targets came from */
  input: Input;
  /** actuated joint angles, radians, in the character's joint order */
  jointAngles: number[];
  /** the root link's pose: world metres, y up, radians */
  root: { x: number; y: number; angle: number };
  /** centre of mass, world metres */
  com: { x: number; y: number };
  /** height of the character's lowest drawn point, metres: > 0 means it is in the air */
  lowest: number;
  gainScale: number;
  /** the character met its failure condition (fell) */
  failed: boolean;
  /** the message of a simulation error that paused the session, else null */
  error: string | null;
  /** the mapping editor holds the Sim (nothing is recorded) */
  editing: boolean;
  /** the live take: its recording, marks, keyframes, the scrub position and the other takes */
  recording: RecordingState;
}

export function sessionState(s: Session, sim: SessionSim): SessionState {
  const p = sim.linkPoses();
  const c = sim.com();
  return {
    character: s.character,
    world: s.world,
    characters: s.characters,
    mapping: s.sim.mapping(),
    mappings: s.sim.mappings(),
    mirror: s.sim.mirror(),
    paused: s.paused,
    tempo: s.tempo,
    runningTempo: s.runningTempo,
    time: sim.time(),
    steps: sim.stepCount(),
    hash: sim.stateHash(),
    input: s.input(),
    jointAngles: Array.from(sim.jointAngles()),
    root: { x: p[0]!, y: p[1]!, angle: p[2]! },
    com: { x: c[0]!, y: c[1]! },
    lowest: characterExtent(s.drawing, p).minY,
    gainScale: s.settings.gainScale,
    failed: sim.failed(),
    error: s.error,
    editing: s.editing,
    recording: s.timeline.state(),
  };
}
