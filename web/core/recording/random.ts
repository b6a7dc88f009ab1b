// Generated performances, for tests and benches: they drive a live Sim through a Recorder the
// way the app does, so their final hashes come from the live path, not from the replayer.
import { type Recording } from './model';
import { Recorder } from './recorder';
import { fragmentBytes } from './link';
import { type SimLike } from './replay';

export type Random = () => number;

/** mulberry32: a small, fast, well-mixed 32-bit PRNG; uniform in [0, 1). */
export function mulberry32(seed: number): Random {
  let s = seed >>> 0;
  return () => {
    s = (s + 0x6d2b79f5) >>> 0;
    let t = s;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

export function randomInt(r: Random, lo: number, hi: number): number {
  return lo + Math.floor(r() * (hi - lo + 1));
}

function pick<T>(r: Random, xs: readonly T[]): T {
  return xs[Math.floor(r() * xs.length)];
}

function gauss(r: Random): number {
  return Math.sqrt(-2 * Math.log(1 - r())) * Math.cos(2 * Math.PI * r());
}

const NAMES = ['', 'take 1', 'Luxo hops', 'ça marche', 'двойной прыжок', '跳跃', 'flip 🤸', 'x'.repeat(80), '__proto__', 'a "quoted" <b>name</b>'];

export interface RandomPerformanceOptions {
  /** longest performance, seconds of simulated time */
  readonly maxSeconds?: number;
}

/**
 * A random performance on a fresh Sim: random start settings, then frames of 0–8 steps (paused,
 * slow tempo, frame jitter) with a random walk of the input (jumps and out-of-square values
 * included), runs of automatic control, mapping switches, mirror toggles and gain changes.
 */
export function randomPerformance(sim: SimLike, seed: number, options: RandomPerformanceOptions = {}): Recording {
  const r = mulberry32(seed);
  const maxSteps = Math.round((options.maxSeconds ?? 20) * 240);
  const endStep = randomInt(r, 1, maxSteps);
  const mappings = sim.mappings();
  sim.setGainScale(pick(r, [1, 1, 0.5, 0.75, 1.5, 2, 0.1 + r() * 3.9]));
  sim.setMapping(pick(r, mappings));
  sim.setMirror(r() < 0.3);
  const rec = new Recorder(sim);
  let u = r();
  let v = r();
  let auto = false;
  const stepsPerFrame = [0, 1, 2, 3, 4, 4, 4, 4, 6, 8];
  while (sim.stepCount() < endStep) {
    if (r() < 0.02) [u, v] = [r() * 1.2 - 0.1, r() * 1.2 - 0.1];
    else {
      u += 0.02 * gauss(r);
      v += 0.02 * gauss(r);
    }
    if (r() < 0.01) auto = !auto;
    if (r() < 0.8) rec.input(u, v, auto);
    if (r() < 0.01) rec.mapping(pick(r, mappings));
    if (r() < 0.01) rec.mirror(!sim.mirror());
    if (r() < 0.003) rec.gainScale(pick(r, [0.5, 1, 1.25, 2, 0.1 + r() * 3.9]));
    try {
      sim.step(Math.min(pick(r, stepsPerFrame), endStep - sim.stepCount()));
    } catch {
      // the physics blew up (high gains can): it keeps the last good state, and the take ends there
      break;
    }
  }
  // sometimes the take ends with events applied at its last step
  if (r() < 0.3) rec.input(r(), r(), auto);
  const a = randomInt(r, 0, endStep);
  const b = randomInt(r, 0, endStep);
  return rec.take({ name: pick(r, NAMES), marks: { in: Math.min(a, b), out: Math.max(a, b) } });
}

export interface MouseOptions {
  readonly seconds?: number;
  readonly seed?: number;
  /** the play area, CSS px */
  readonly width?: number;
  readonly height?: number;
  /** device pixels per CSS px: pointer positions are whole device pixels */
  readonly dpr?: number;
  /** pointer jitter of the hand, CSS px (standard deviation) */
  readonly tremor?: number;
}

/**
 * A performance as a mouse makes it: 60 frames a second of 4 steps each (tempo 1 at 240 Hz),
 * the input changing every frame. The pointer makes minimum-jerk reaches (0.25–1.15 s) between
 * random targets back to back with a little tremor, in whole device pixels; u = x / width,
 * v = 1 − y / height. Mappings switch every ~8 s and the mirror toggles every ~13 s.
 */
export function mousePerformance(sim: SimLike, options: MouseOptions = {}): Recording {
  const { seconds = 60, seed = 1, width = 1280, height = 720, dpr = 1, tremor = 0.4 } = options;
  const r = mulberry32(seed);
  const rec = new Recorder(sim);
  const mappings = sim.mappings();
  const frames = Math.round(seconds * 60);
  let x = width / 2;
  let y = height / 2;
  let f = 0;
  while (f < frames) {
    const duration = Math.max(6, Math.round((0.25 + 0.9 * r()) * 60));
    const tx = width * (0.1 + 0.8 * r());
    const ty = height * (0.1 + 0.8 * r());
    const x0 = x;
    const y0 = y;
    for (let i = 1; i <= duration && f < frames; i++, f++) {
      const s = i / duration;
      const m = 10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5;
      x = x0 + (tx - x0) * m;
      y = y0 + (ty - y0) * m;
      const px = Math.round((x + tremor * gauss(r)) * dpr) / dpr;
      const py = Math.round((y + tremor * gauss(r)) * dpr) / dpr;
      if (f % 480 === 479 && mappings.length > 1) rec.mapping(mappings[(Math.floor(f / 480) + 1) % mappings.length]);
      if (f % 780 === 779) rec.mirror(!sim.mirror());
      rec.input(px / width, 1 - py / height);
      sim.step(4);
    }
  }
  return rec.take({ name: `mouse ${seconds} s`, marks: { in: 0, out: sim.stepCount() } });
}

/** URL fragment size of a mouse performance (the size target: 60 s ≤ 8 KB). */
export async function mouseLinkBytes(sim: SimLike, options: MouseOptions = {}): Promise<{ bytes: number; events: number; endStep: number }> {
  const rec = mousePerformance(sim, options);
  return { bytes: await fragmentBytes(rec), events: rec.events.length, endStep: rec.endStep };
}
