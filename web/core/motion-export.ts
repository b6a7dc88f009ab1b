// Motion data of a performance for other tools (a spreadsheet, Blender, a plot): the take replayed
// into a fresh Sim, and every frame's link poses and joint angles written out as JSON or CSV.
// No DOM; the page saves the text as a file.
import { Replayer, type Recording, type SimLike } from './recording';
import type { PhysicsSim } from './physics-port';

/** What the export reads of the Sim besides the replay's needs. */
export type MotionSim = SimLike & Pick<PhysicsSim, 'dt' | 'linkPoses' | 'jointAngles'>;

export interface MotionFrame {
  step: number;
  /** simulated seconds */
  time: number;
  /** [x, y, angle] per link: world metres (y up), radians counter-clockwise */
  poses: number[];
  /** actuated joint angles, radians, in `joints` order */
  jointAngles: number[];
}

export interface MotionData {
  format: 'glimpse-motion';
  version: 1;
  character: string;
  name: string;
  /** simulation step, s */
  dt: number;
  /** steps between frames */
  frameSteps: number;
  links: string[];
  joints: string[];
  /** the take's marks, in steps */
  marks: { in: number; out: number };
  finalHash: string;
  frames: MotionFrame[];
}

/** Link and joint names from Sim.characterSpec(name). */
export function bodyNames(specJson: string): { links: string[]; joints: string[] } {
  const spec = JSON.parse(specJson) as { links?: { name?: unknown }[]; joints?: { name?: unknown }[] };
  const names = (xs: { name?: unknown }[] | undefined, what: string) => (xs ?? []).map((x, i) => (typeof x.name === 'string' ? x.name : `${what}${i}`));
  return { links: names(spec.links, 'link'), joints: names(spec.joints, 'joint') };
}

/**
 * Replays `rec` into `sim` (fresh, of its character; the caller frees it) and samples a frame
 * every `frameSteps` steps from 0 to the end, the end included.
 */
export function motionData(rec: Recording, sim: MotionSim, names: { links: string[]; joints: string[] }, frameSteps = 3): MotionData {
  if (!(Number.isInteger(frameSteps) && frameSteps > 0)) throw new RangeError(`motionData: frameSteps must be a whole number > 0, got ${frameSteps}`);
  const replayer = new Replayer(rec, sim, { keyframeEvery: 0 });
  const frames: MotionFrame[] = [];
  const sample = () => frames.push({ step: replayer.step, time: replayer.step * sim.dt, poses: Array.from(sim.linkPoses()), jointAngles: Array.from(sim.jointAngles()) });
  sample();
  while (!replayer.done) {
    replayer.advance(Math.min(rec.endStep, replayer.step + frameSteps));
    sample();
  }
  return {
    format: 'glimpse-motion',
    version: 1,
    character: rec.character,
    name: rec.name,
    dt: sim.dt,
    frameSteps,
    links: names.links,
    joints: names.joints,
    marks: { ...rec.marks },
    finalHash: rec.finalHash,
    frames,
  };
}

export function motionJson(m: MotionData): string {
  return JSON.stringify(m);
}

/** One header row, then a row a frame: step, time, x/y/angle per link, then each joint angle. */
export function motionCsv(m: MotionData): string {
  const header = ['step', 'time'];
  for (const l of m.links) header.push(`${l}_x`, `${l}_y`, `${l}_angle`);
  for (const j of m.joints) header.push(j);
  const rows = [header.map(csvField).join(',')];
  // String(x) is the shortest text that reads back to exactly the same double
  const num = (x: number) => (Number.isFinite(x) ? String(x) : '');
  for (const f of m.frames) rows.push([String(f.step), num(f.time), ...f.poses.map(num), ...f.jointAngles.map(num)].join(','));
  return rows.join('\n') + '\n';
}

// names are data: quote anything a spreadsheet could misread (and a leading =, +, -, @ as a formula)
function csvField(s: string): string {
  const t = /^[=+\-@]/.test(s) ? `'${s}` : s;
  return /[",\n\r]/.test(t) ? `"${t.replace(/"/g, '""')}"` : t;
}
