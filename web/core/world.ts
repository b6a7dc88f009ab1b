// The world a simulation is in, as the page draws it: the outline the physics gives
// (Sim.worldOutline(): the ground between the gaps, each gap's pit, each piece's polygon and μ),
// read once per world. The flat ground has none: the stage's own ground line is that world.
import type { PhysicsSim } from './physics-port';

export interface WorldPolygon {
  kind: string;
  /** counter-clockwise, world metres */
  points: [number, number][];
  /** the piece's own friction coefficient; null: the character's */
  mu: number | null;
}

export interface WorldShape {
  id: string;
  description: string;
  /** ground level (y = 0) from..to */
  ground: [number, number][];
  /** a gap's pit: from, to, floor depth below the ground */
  pits: [number, number, number][];
  polygons: WorldPolygon[];
}

/** What a world is read from: a Sim, or a stand-in that has no worlds. */
export type WorldSource = Partial<Pick<PhysicsSim, 'world' | 'worldOutline'>>;

const shapes = new Map<string, WorldShape>();

const pairs = (v: unknown): [number, number][] => (Array.isArray(v) ? v.filter((p): p is [number, number] => Array.isArray(p) && p.length === 2 && p.every(Number.isFinite)) : []);

function parse(json: string): WorldShape {
  const o = JSON.parse(json) as Partial<Record<keyof WorldShape, unknown>>;
  const polygons = Array.isArray(o.polygons) ? (o.polygons as Record<string, unknown>[]) : [];
  return {
    id: String(o.id),
    description: typeof o.description === 'string' ? o.description : '',
    ground: pairs(o.ground),
    pits: Array.isArray(o.pits) ? o.pits.filter((p): p is [number, number, number] => Array.isArray(p) && p.length === 3 && p.every(Number.isFinite)) : [],
    polygons: polygons.map((p) => ({ kind: String(p.kind), points: pairs(p.points), mu: typeof p.mu === 'number' ? p.mu : null })),
  };
}

/** The world `sim` is in, null for the flat ground (or a Sim that knows no worlds). */
export function worldShape(sim: WorldSource): WorldShape | null {
  const id = sim.world;
  if (id === undefined || id === 'flat' || !sim.worldOutline) return null;
  let shape = shapes.get(id);
  if (!shape) {
    shape = parse(sim.worldOutline());
    shapes.set(id, shape);
  }
  return shape;
}

/** The height of the surface under world x, m: a piece's top, a pit's floor, else the ground (0). */
export function surfaceAt(shape: WorldShape | null, x: number): number {
  if (!shape) return 0;
  let top = Number.NEGATIVE_INFINITY;
  for (const p of shape.polygons) {
    const n = p.points.length;
    for (let i = 0; i < n; i++) {
      const [ax, ay] = p.points[i]!;
      const [bx, by] = p.points[(i + 1) % n]!;
      // upper edges run right to left in a counter-clockwise polygon
      if (bx < ax && x >= bx && x <= ax) top = Math.max(top, by + ((x - bx) / (ax - bx)) * (ay - by));
    }
  }
  if (top > Number.NEGATIVE_INFINITY) return top;
  const pit = shape.pits.find(([a, b]) => x > a && x < b);
  return pit ? -pit[2] : 0;
}

/**
 * The highest surface anywhere between world x `from` and `to`, m. The surface is piecewise linear,
 * so its highest point is at an end or at a corner of a piece or a pit's edge in between.
 */
export function surfaceUnder(shape: WorldShape | null, from: number, to: number): number {
  if (!shape) return 0;
  const lo = Math.min(from, to), hi = Math.max(from, to);
  let top = Math.max(surfaceAt(shape, lo), surfaceAt(shape, hi));
  const inside = (x: number) => x > lo && x < hi;
  for (const p of shape.polygons) for (const [x] of p.points) if (inside(x)) top = Math.max(top, surfaceAt(shape, x));
  // at its edges a pit is ground level (surfaceAt counts only its inside as the floor)
  for (const [a, b] of shape.pits) for (const x of [a, b]) if (inside(x)) top = Math.max(top, surfaceAt(shape, x));
  return top;
}
