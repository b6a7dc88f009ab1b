import { describe, expect, test } from 'vitest';
import { FixedStepLoop, FrameMeter } from '../web/core/loop';
import { clampTempo, formatTempo, TEMPO_DEFAULT, TEMPO_MAX, TEMPO_MIN, tempoDown, tempoUp } from '../web/core/tempo';

const DT = 1 / 240;

/** A fake requestAnimationFrame clock: feeds the loop timestamps `ms` apart and sums the steps. */
function run(loop: FixedStepLoop, frames: number, ms: number, tempo: number, start = 0, paused = false) {
  let steps = 0;
  const perFrame: number[] = [];
  for (let k = 0; k < frames; k++) {
    const n = loop.frame(start + k * ms, tempo, paused).steps;
    perFrame.push(n);
    steps += n;
  }
  return { steps, perFrame, end: start + (frames - 1) * ms };
}

describe('FixedStepLoop', () => {
  test('the first frame only starts the clock', () => {
    const loop = new FixedStepLoop({ dt: DT });
    expect(loop.frame(12_345, 1, false)).toEqual({ steps: 0, realSeconds: 0 });
  });

  test('real time at 60 Hz is exactly 4 steps of 1/240 s per frame, with no drift', () => {
    const loop = new FixedStepLoop({ dt: DT });
    const { steps, perFrame } = run(loop, 601, 1000 / 60, 1);
    expect(new Set(perFrame.slice(1))).toEqual(new Set([4]));
    expect(steps).toBe(2400);
  });

  test('tempo 1/3 takes a third of the steps, spread evenly (never two frames apart by more than one step)', () => {
    const loop = new FixedStepLoop({ dt: DT });
    const { steps, perFrame } = run(loop, 601, 1000 / 60, 1 / 3);
    expect(steps).toBeGreaterThanOrEqual(799);
    expect(steps).toBeLessThanOrEqual(800);
    const later = perFrame.slice(1);
    expect(Math.max(...later) - Math.min(...later)).toBeLessThanOrEqual(1);
  });

  test('simulated time tracks real time × tempo for irregular frame intervals', () => {
    const loop = new FixedStepLoop({ dt: DT });
    let t = 0;
    let steps = 0;
    loop.frame(t, 0.5, false);
    // a jittery 50–90 ms frame rhythm, all below the clamp
    for (let k = 0; k < 500; k++) {
      t += 50 + ((k * 37) % 41);
      steps += loop.frame(t, 0.5, false).steps;
    }
    const simulated = steps * DT;
    expect(Math.abs(simulated - (t / 1000) * 0.5)).toBeLessThan(DT);
  });

  test('a long frame is clamped, not caught up in a burst', () => {
    const loop = new FixedStepLoop({ dt: DT, maxFrameSeconds: 0.1 });
    loop.frame(0, 1, false);
    const long = loop.frame(2000, 1, false);
    expect(long.realSeconds).toBeCloseTo(2, 9);
    expect(long.steps).toBe(24); // 0.1 s × 240 Hz, not 480
    // and the next ordinary frame is ordinary again: nothing was owed
    expect(loop.frame(2000 + 1000 / 60, 1, false).steps).toBe(4);
  });

  test('paused frames take no steps and resuming owes nothing from the pause', () => {
    const loop = new FixedStepLoop({ dt: DT });
    run(loop, 10, 1000 / 60, 1);
    const paused = run(loop, 120, 1000 / 60, 1, 200, true);
    expect(paused.steps).toBe(0);
    const resumed = loop.frame(paused.end + 1000 / 60, 1, false);
    expect(resumed.steps).toBe(4);
  });

  test('reset forgets the last timestamp', () => {
    const loop = new FixedStepLoop({ dt: DT });
    loop.frame(0, 1, false);
    loop.reset();
    expect(loop.frame(5000, 1, false).steps).toBe(0);
  });

  test('a clock that runs backwards takes no steps', () => {
    const loop = new FixedStepLoop({ dt: DT });
    loop.frame(1000, 1, false);
    expect(loop.frame(900, 1, false).steps).toBe(0);
  });

  test('refuses a non-positive dt', () => {
    expect(() => new FixedStepLoop({ dt: 0 })).toThrow(/dt/);
  });
});

describe('FrameMeter', () => {
  test('converges on the frame rate and work time', () => {
    const m = new FrameMeter(0.2);
    for (let k = 0; k < 100; k++) m.add(1 / 50, 3);
    expect(m.fps).toBeCloseTo(50, 6);
    expect(m.workMs).toBeCloseTo(3, 6);
  });
});

describe('tempo', () => {
  test('defaults to a third of real time and stays within 1/8 … 1', () => {
    expect(TEMPO_DEFAULT).toBeCloseTo(1 / 3, 12);
    expect(clampTempo(0)).toBe(TEMPO_MIN);
    expect(clampTempo(5)).toBe(TEMPO_MAX);
    expect(clampTempo(Number.NaN)).toBe(TEMPO_DEFAULT);
  });

  test('[ and ] walk the stops and stop at the ends', () => {
    expect(tempoUp(1 / 3)).toBeCloseTo(1 / 2, 12);
    expect(tempoDown(1 / 3)).toBeCloseTo(1 / 4, 12);
    expect(tempoUp(1)).toBe(1);
    expect(tempoDown(1 / 8)).toBe(1 / 8);
    // from between two stops, to the neighbouring stop
    expect(tempoUp(0.4)).toBeCloseTo(1 / 2, 12);
    expect(tempoDown(0.4)).toBeCloseTo(1 / 3, 12);
  });

  test('reads as a fraction', () => {
    expect(formatTempo(1 / 3)).toBe('1/3×');
    expect(formatTempo(0.3334)).toBe('1/3×');
    expect(formatTempo(1)).toBe('1×');
    expect(formatTempo(1 / 8)).toBe('1/8×');
    expect(formatTempo(0.41)).toBe('0.41×');
  });
});
