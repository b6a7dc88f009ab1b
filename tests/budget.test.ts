// The paper's budget relation (§3.4) and the live measurement of A.
import { describe, expect, it } from 'vitest';
import { CostMeter, Ema, budget } from '../web/core/predictions/budget';

describe('budget', () => {
  it('reproduces the paper\'s single-processor relation n·l = K(1/A − R)', () => {
    // 30 fps, one third real time, A = 0.05: n·l = (1/30)(20 − 1/3) ≈ 0.6556
    const K = 1 / 30, R = 1 / 3, A = 0.05;
    const b = budget({ A, n: 5, l: 0.35, K, R, workers: 0 });
    expect(b.singleProcessorNL).toBeCloseTo(K * (1 / A - R), 12);
    expect(b.Tp).toBeCloseTo(R * A * K, 12); // T_p = R·A·K
    expect(b.L).toBeCloseTo(A * 0.35, 12);
    // K = T_p + n·L: 5 × 0.35 = 1.75 s of look-ahead > 0.6556 fits, so it is exceeded…
    expect(b.generationWall).toBeCloseTo(b.Tp + 5 * b.L, 12);
    expect(b.exceeded).toBe(true);
    expect(b.refreshEveryFrames).toBe(Math.ceil(b.generationWall / K));
    // …and what fits: floor((K − T_p)/L) samples
    expect(b.maxSamples).toBe(Math.floor((K - b.Tp) / b.L));
    expect(budget({ A, n: 1, l: 0.35, K, R, workers: 0 }).exceeded).toBe(false);
  });

  it('divides the predictions among workers: the busiest one sets the pace', () => {
    const K = 1 / 60;
    const fast = budget({ A: 0.004, n: 5, l: 0.35, K, R: 1, workers: 2 });
    expect(fast.perWorker).toBe(3);
    expect(fast.generationWall).toBeCloseTo(3 * 0.004 * 0.35, 12); // 4.2 ms
    expect(fast).toMatchObject({ exceeded: false, refreshEveryFrames: 1, mainExceeded: false });
    expect(fast.maxSamples).toBe(2 * Math.floor(K / (0.004 * 0.35)));
    expect(fast.maxLookahead).toBeCloseTo(K / (0.004 * 3), 12);

    // five times dearer: three 7 ms rollouts in a row miss a 16.7 ms frame, so refresh every 2nd frame
    const slow = budget({ A: 0.02, n: 5, l: 0.35, K, R: 1, workers: 2 });
    expect(slow).toMatchObject({ exceeded: true, refreshEveryFrames: 2 });
    // more workers bring it back
    expect(budget({ A: 0.02, n: 5, l: 0.35, K, R: 1, workers: 5 }).exceeded).toBe(false);
    // and the per-generation overhead counts
    expect(budget({ A: 0.004, n: 5, l: 0.35, K, R: 1, workers: 2, overhead: 0.015 }).exceeded).toBe(true);
  });

  it('flags a tempo the main thread cannot keep up with', () => {
    expect(budget({ A: 2, n: 0, l: 0.35, K: 1 / 60, R: 1, workers: 1 }).mainExceeded).toBe(true);
    expect(budget({ A: 2, n: 0, l: 0.35, K: 1 / 60, R: 0.4, workers: 1 }).mainExceeded).toBe(false);
  });

  it('rejects measurements that are not numbers', () => {
    expect(() => budget({ A: NaN, n: 5, l: 0.35, K: 1 / 60, R: 1, workers: 1 })).toThrow(/A must be/);
    expect(() => budget({ A: 0.01, n: 5, l: 0.35, K: 0, R: 1, workers: 1 })).toThrow(/K must be > 0/);
  });
});

describe('measuring A', () => {
  it('weighs rollouts by what they simulated: wall over simulated time', () => {
    const m = new CostMeter(1); // alpha 1: only the last sample counts, so the ratio is exact
    expect(m.A).toBeNull();
    m.record(3.5, 0.35);
    expect(m.A).toBeCloseTo(0.01, 12);
    const avg = new CostMeter(0.5);
    avg.record(1, 0.1); // an early failure: short and cheap
    avg.record(7, 0.35);
    // (0.5·1 + 0.5·7) ms / (0.5·0.1 + 0.5·0.35) s, not the mean of the two ratios
    expect(avg.A).toBeCloseTo((0.001 + 0.5 * (0.007 - 0.001)) / (0.1 + 0.5 * (0.35 - 0.1)), 12);
    avg.record(5, 0); // nothing simulated: ignored
    expect(avg.A).toBeCloseTo((0.001 + 0.5 * (0.007 - 0.001)) / (0.1 + 0.5 * (0.35 - 0.1)), 12);
  });

  it('averages exponentially', () => {
    const e = new Ema(0.5);
    e.add(4);
    e.add(8);
    e.add(Infinity);
    expect(e.value).toBe(6);
    expect(() => new Ema(0)).toThrow();
  });
});
