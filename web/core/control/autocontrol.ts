// Automatic control from predictions (paper §4). The predictions along one input axis form a
// local model of the control space: where an objective measured on the predicted poses crosses
// its target, linear interpolation between the bracketing samples gives the input that meets it.
// That input drives the controlled axis; the performer keeps the other. Objectives are data in
// the character's JSON (`control.objectives`), so a new character brings its own.

export type Axis = 'u' | 'v';

export type Measure =
  /** mass-weighted COM x minus the mean x of the named links (COM over the feet / over the base) */
  | { kind: 'comOverLinks'; links: readonly number[] }
  /** a link's angle from upright, radians (counter-clockwise positive) */
  | { kind: 'linkAngle'; link: number };

export interface Objective {
  id: string;
  label: string;
  /** the input axis it drives (the biped's balance: u, which leans on the ankles) */
  axis: Axis;
  target: number;
  measure: Measure;
}

export interface ControlBody {
  /** link masses, in the simulation's link order */
  masses: readonly number[];
  objectives: readonly Objective[];
}

/** One prediction as the controller sees it. */
export interface AxisSample {
  u: number;
  v: number;
  failed: boolean;
  /** final link poses [x, y, angle] × links; null when the rollout gave nothing */
  pose: ArrayLike<number> | null;
}

export interface AutoInput {
  objective: string;
  u: number;
  v: number;
  /** no pair of usable samples brackets the target: clamped to the best sample */
  saturated: boolean;
}

function fail(name: string, what: string): never {
  throw new Error(`character "${name}": control: ${what}`);
}

/** Reads masses and `control.objectives` from Sim.characterSpec(name). */
export function parseControlBody(json: string): ControlBody {
  const spec = JSON.parse(json) as Record<string, unknown>;
  const name = typeof spec.name === 'string' ? spec.name : '?';
  const links = Array.isArray(spec.links) ? (spec.links as Record<string, unknown>[]) : fail(name, 'links missing');
  const names = links.map((l) => String(l.name));
  const masses = links.map((l, i) => (typeof l.mass === 'number' && l.mass > 0 ? l.mass : fail(name, `links[${i}].mass`)));
  const linkIndex = (n: unknown): number => {
    const i = names.indexOf(String(n));
    return i >= 0 ? i : fail(name, `no link "${String(n)}"`);
  };
  const control = (spec.control ?? {}) as Record<string, unknown>;
  const raw = Array.isArray(control.objectives) ? (control.objectives as Record<string, unknown>[]) : [];
  const objectives = raw.map((o, i): Objective => {
    const id = typeof o.id === 'string' && o.id ? o.id : fail(name, `objectives[${i}].id`);
    const axis = o.axis === 'u' || o.axis === 'v' ? o.axis : fail(name, `objective ${id}: axis must be "u" or "v"`);
    const target = typeof o.target === 'number' && Number.isFinite(o.target) ? o.target : 0;
    let measure: Measure;
    if (o.kind === 'comOverLinks' && Array.isArray(o.links) && o.links.length > 0) measure = { kind: 'comOverLinks', links: o.links.map(linkIndex) };
    else if (o.kind === 'linkAngle') measure = { kind: 'linkAngle', link: linkIndex(o.link) };
    else return fail(name, `objective ${id}: unknown kind "${String(o.kind)}"`);
    return { id, label: typeof o.label === 'string' ? o.label : id, axis, target, measure };
  });
  return { masses, objectives };
}

/** The objective's value on a pose [x, y, angle] × links. */
export function measure(objective: Objective, body: ControlBody, pose: ArrayLike<number>): number {
  const m = objective.measure;
  if (m.kind === 'linkAngle') {
    // wrapped to (−π, π] so a full flip counts as upright again
    const a = pose[3 * m.link + 2];
    return a - 2 * Math.PI * Math.round(a / (2 * Math.PI));
  }
  let mass = 0;
  let x = 0;
  body.masses.forEach((mi, i) => {
    mass += mi;
    x += mi * pose[3 * i];
  });
  let support = 0;
  for (const l of m.links) support += pose[3 * l];
  return x / mass - support / m.links.length;
}

/**
 * The input on the objective's axis that meets its target, by linear interpolation between the
 * two usable samples that bracket it (nearest the cursor first); failed samples are not used.
 * With no bracket, the sample whose value is closest to the target, flagged saturated. With no
 * usable sample at all, the cursor itself, saturated.
 */
export function solve(objective: Objective, body: ControlBody, samples: readonly AxisSample[], cursor: { u: number; v: number }): AutoInput {
  const axis = objective.axis;
  const along = (s: { u: number; v: number }) => (axis === 'u' ? s.u : s.v);
  const usable = samples
    .filter((s) => !s.failed && s.pose !== null)
    .map((s) => ({ at: along(s), value: measure(objective, body, s.pose as ArrayLike<number>) - objective.target }))
    .filter((s) => Number.isFinite(s.value))
    .sort((a, b) => a.at - b.at);
  const result = (at: number, saturated: boolean): AutoInput =>
    axis === 'u' ? { objective: objective.id, u: at, v: cursor.v, saturated } : { objective: objective.id, u: cursor.u, v: at, saturated };
  if (usable.length === 0) return result(along(cursor), true);
  const brackets: { at: number; distance: number }[] = [];
  for (let i = 0; i + 1 < usable.length; i++) {
    const a = usable[i];
    const b = usable[i + 1];
    if (a.value === 0) brackets.push({ at: a.at, distance: Math.abs(a.at - along(cursor)) });
    else if (Math.sign(a.value) !== Math.sign(b.value)) {
      const at = b.value === 0 ? b.at : a.at + (0 - a.value) * ((b.at - a.at) / (b.value - a.value));
      brackets.push({ at, distance: Math.abs(at - along(cursor)) });
    }
  }
  const last = usable[usable.length - 1];
  if (last.value === 0) brackets.push({ at: last.at, distance: Math.abs(last.at - along(cursor)) });
  if (brackets.length > 0) {
    brackets.sort((a, b) => a.distance - b.distance);
    return result(Math.min(1, Math.max(0, brackets[0].at)), false);
  }
  const best = usable.reduce((a, b) => (Math.abs(b.value) < Math.abs(a.value) ? b : a));
  return result(best.at, true);
}

/** The sample pattern an objective needs: three collinear samples along its axis. */
export function patternFor(objective: Objective): 'line3h' | 'line3v' {
  return objective.axis === 'u' ? 'line3h' : 'line3v';
}
