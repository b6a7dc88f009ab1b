// What the presenter needs from a character's JSON (Sim.characterSpec): per-link drawing shapes in
// link-local metres, which links are on the far side, and where the visible joint pins are.
// Parsed once per character so drawing never touches JSON or the simulation.

export type Vec2 = readonly [number, number];

export type Shape =
  | { kind: 'poly'; points: readonly Vec2[] }
  | { kind: 'capsule'; a: Vec2; b: Vec2; r: number }
  | { kind: 'bulb'; c: Vec2; r: number }
  | { kind: 'head'; c: Vec2; r: number };

export interface LinkDrawing {
  name: string;
  shapes: readonly Shape[];
  /** drawn behind and darker (the biped's far leg) */
  far: boolean;
}

export interface Pin {
  /** link index the pin moves with */
  link: number;
  /** link-local position, metres */
  at: Vec2;
}

/** The looks a character's data may ask for; the painter has one palette per name. */
export const CHARACTER_STYLES = ['paper', 'skin'] as const;
export type CharacterStyleName = (typeof CHARACTER_STYLES)[number];

export interface CharacterDrawing {
  name: string;
  /** the painter's style, display.style in the JSON; 'paper' when the JSON names none */
  style: CharacterStyleName;
  /** in the simulation's link order, so index i matches poses[3i .. 3i+2] */
  links: readonly LinkDrawing[];
  /** link indices, back to front */
  order: readonly number[];
  /** joints drawn as pins (luxo's hinges) */
  pins: readonly Pin[];
}

function fail(name: string, what: string): never {
  throw new Error(`character "${name}": ${what}`);
}

function vec(name: string, x: unknown, what: string): Vec2 {
  if (!Array.isArray(x) || x.length !== 2 || !x.every((n) => typeof n === 'number' && Number.isFinite(n))) {
    return fail(name, `${what} must be [x, y]`);
  }
  return [x[0] as number, x[1] as number];
}

function num(name: string, x: unknown, what: string): number {
  if (typeof x !== 'number' || !Number.isFinite(x)) fail(name, `${what} must be a number`);
  return x as number;
}

function shape(name: string, raw: Record<string, unknown>, where: string): Shape | null {
  switch (raw.kind) {
    case 'poly': {
      if (!Array.isArray(raw.points) || raw.points.length < 3) fail(name, `${where}: poly needs ≥ 3 points`);
      return { kind: 'poly', points: (raw.points as unknown[]).map((p, i) => vec(name, p, `${where}.points[${i}]`)) };
    }
    case 'capsule':
      return { kind: 'capsule', a: vec(name, raw.a, `${where}.a`), b: vec(name, raw.b, `${where}.b`), r: num(name, raw.r, `${where}.r`) };
    case 'bulb':
    case 'head':
      return { kind: raw.kind, c: vec(name, raw.c, `${where}.c`), r: num(name, raw.r, `${where}.r`) };
    default:
      // a newer shape kind than this presenter knows: leave it out rather than refuse the character
      return null;
  }
}

/** Parses Sim.characterSpec(name) into drawing data. */
export function parseCharacterDrawing(json: string): CharacterDrawing {
  const spec = JSON.parse(json) as Record<string, unknown>;
  const name = typeof spec.name === 'string' ? spec.name : '?';
  if (!Array.isArray(spec.links)) fail(name, 'links missing');
  const linkNames = (spec.links as { name: unknown }[]).map((l, i) =>
    typeof l.name === 'string' ? l.name : fail(name, `links[${i}].name missing`),
  );
  const display = (spec.display ?? {}) as Record<string, unknown>;
  const shapes = (display.shapes ?? {}) as Record<string, unknown>;
  const far = new Set(Array.isArray(display.far) ? (display.far as unknown[]) : []);

  const links: LinkDrawing[] = linkNames.map((link) => {
    const list = shapes[link];
    const parsed = Array.isArray(list)
      ? (list as Record<string, unknown>[]).map((s, i) => shape(name, s, `display.shapes.${link}[${i}]`)).filter((s): s is Shape => s !== null)
      : [];
    return { name: link, shapes: parsed, far: far.has(link) };
  });

  // far links first, otherwise the simulation's order (parents before children)
  const order = links.map((_, i) => i).sort((a, b) => Number(links[b].far) - Number(links[a].far) || a - b);

  const pins: Pin[] = [];
  const pinNames = new Set(Array.isArray(display.joints) ? (display.joints as unknown[]) : []);
  for (const j of Array.isArray(spec.joints) ? (spec.joints as Record<string, unknown>[]) : []) {
    if (!pinNames.has(j.name)) continue;
    const link = linkNames.indexOf(String(j.child));
    if (link < 0) fail(name, `joint ${String(j.name)}: unknown child`);
    pins.push({ link, at: vec(name, j.childAnchor, `joint ${String(j.name)}.childAnchor`) });
  }
  const style = display.style ?? 'paper';
  if (!CHARACTER_STYLES.includes(style as CharacterStyleName)) {
    fail(name, `display.style ${JSON.stringify(style)} is not one of ${CHARACTER_STYLES.join(', ')}`);
  }
  return { name, style: style as CharacterStyleName, links, order, pins };
}

/** World position of link-local point `p` of link `i` in `poses` ([x, y, angle] per link). */
export function toWorld(poses: ArrayLike<number>, i: number, p: Vec2): [number, number] {
  const x = poses[3 * i], y = poses[3 * i + 1], a = poses[3 * i + 2];
  const c = Math.cos(a), s = Math.sin(a);
  return [x + c * p[0] - s * p[1], y + s * p[0] + c * p[1]];
}

export interface Extent {
  minX: number;
  maxX: number;
  minY: number;
  maxY: number;
}

/** The world-space box around every shape of the character at `poses`. */
export function characterExtent(drawing: CharacterDrawing, poses: ArrayLike<number>): Extent {
  const e: Extent = { minX: Infinity, maxX: -Infinity, minY: Infinity, maxY: -Infinity };
  const add = (i: number, p: Vec2, r = 0) => {
    const [x, y] = toWorld(poses, i, p);
    e.minX = Math.min(e.minX, x - r);
    e.maxX = Math.max(e.maxX, x + r);
    e.minY = Math.min(e.minY, y - r);
    e.maxY = Math.max(e.maxY, y + r);
  };
  drawing.links.forEach((link, i) => {
    for (const s of link.shapes) {
      if (s.kind === 'poly') s.points.forEach((p) => add(i, p));
      else if (s.kind === 'capsule') {
        add(i, s.a, s.r);
        add(i, s.b, s.r);
      } else add(i, s.c, s.r);
    }
  });
  return e;
}
