// Adaptive tempo's policy, frame by frame: down one stop when the simulation is held too often,
// up one stop when nothing held it for a while and the next stop up has room; never above the
// tempo chosen, never two changes within the dwell, nothing while off, paused or warming up.
import { describe, expect, it } from 'vitest';
import { ADAPTIVE_MIN, ADAPTIVE_STOPS, AdaptiveTempo, type AdaptiveFrame } from '../web/core/adaptive-tempo';

const run = (a: AdaptiveTempo, frames: number, f: Partial<AdaptiveFrame> = {}) => {
  const seen: number[] = [];
  for (let i = 0; i < frames; i++) seen.push(a.frame({ chosen: 1 / 3, running: true, held: null, load: 0.2, epoch: 0, ...f }));
  return seen;
};

describe('adaptive tempo', () => {
  it('runs at the tempo chosen while nothing holds the simulation', () => {
    const a = new AdaptiveTempo();
    expect(new Set(run(a, 600))).toEqual(new Set([1 / 3]));
    expect(a.reason).toBeNull();
  });

  it('steps down one stop at a time while held, with a dwell between steps, and says why', () => {
    const a = new AdaptiveTempo({ warmup: 0 });
    const seen = run(a, 300, { held: 'predictions', load: 1, loadOf: 'predictions' });
    const distinct = [...new Set(seen)];
    // each stop in order, none skipped
    const from = ADAPTIVE_STOPS.indexOf(1 / 3);
    expect(distinct).toEqual(ADAPTIVE_STOPS.slice(0, from + 1).reverse().slice(0, distinct.length));
    // no two changes closer than the dwell (30 frames)
    const changes = seen.flatMap((t, i) => (i > 0 && t !== seen[i - 1] ? [i] : []));
    for (let k = 1; k < changes.length; k++) expect(changes[k]! - changes[k - 1]!).toBeGreaterThanOrEqual(30);
    expect(a.tempo).toBe(ADAPTIVE_MIN);
    expect(a.reason).toBe('predictions');
  });

  it('a few held frames do not change it; a fifth of half a second does', () => {
    const a = new AdaptiveTempo({ warmup: 0 });
    for (let i = 0; i < 300; i++) a.frame({ chosen: 1 / 3, running: true, held: i % 10 === 0 ? 'control' : null, load: 0.5, epoch: 0 });
    expect(a.tempo).toBe(1 / 3);
    for (let i = 0; i < 25; i++) a.frame({ chosen: 1 / 3, running: true, held: i % 4 === 0 ? 'control' : null, load: 0.9, epoch: 0 });
    expect(a.tempo).toBe(1 / 4);
    expect(a.reason).toBe('control');
  });

  it('climbs back one stop at a time when the next stop up has room, never above the tempo chosen', () => {
    const a = new AdaptiveTempo({ warmup: 0 });
    run(a, 100, { held: 'predictions', load: 1 });
    const low = a.tempo;
    expect(low).toBeLessThan(1 / 6);
    // load 0.5 at the tempo now: the next stop up would be at 0.5 × up/now
    const seen = run(a, 2000, { load: 0.3 });
    expect(seen.every((t) => t <= 1 / 3)).toBe(true);
    expect(a.tempo).toBe(1 / 3);
    expect(a.reason).toBeNull();
    const ups = [...new Set(seen)];
    expect(ups).toEqual(ADAPTIVE_STOPS.filter((t) => t >= low && t <= 1 / 3));
  });

  it('does not climb where the next stop up would be near its limit', () => {
    const a = new AdaptiveTempo({ warmup: 0 });
    run(a, 10, { held: 'predictions', load: 1 });
    expect(a.tempo).toBe(1 / 4);
    // at 1/4 the load is 0.6: at 1/3 it would be 0.8, over the 0.75 allowed
    run(a, 1000, { load: 0.6 });
    expect(a.tempo).toBe(1 / 4);
  });

  it('off, paused or warming up after a jump, it decides nothing', () => {
    const off = new AdaptiveTempo({ warmup: 0 });
    off.setEnabled(false);
    expect(new Set(run(off, 300, { held: 'predictions', load: 1 }))).toEqual(new Set([1 / 3]));
    const paused = new AdaptiveTempo({ warmup: 0 });
    expect(new Set(run(paused, 300, { running: false, held: 'control', load: 1 }))).toEqual(new Set([1 / 3]));
    const warming = new AdaptiveTempo();
    // the default warm-up is a second: the first 59 frames of held decide nothing
    run(warming, 59, { held: 'predictions', load: 1 });
    expect(warming.tempo).toBe(1 / 3);
    run(warming, 1, { held: 'predictions', load: 1 });
    expect(warming.tempo).toBe(1 / 4);
    // a jump (reset, another character) warms up again
    run(warming, 59, { held: 'predictions', load: 1, epoch: 1 });
    expect(warming.tempo).toBe(1 / 4);
  });

  it('the performer choosing a tempo applies it at once; one between stops steps to its neighbours', () => {
    const a = new AdaptiveTempo({ warmup: 0 });
    run(a, 100, { held: 'predictions', load: 1 });
    expect(a.frame({ chosen: 1, running: true, held: null, load: 0, epoch: 0 })).toBe(1);
    run(a, 10, { chosen: 0.41, held: 'predictions', load: 1 });
    expect(a.tempo).toBe(1 / 3);
  });
});
