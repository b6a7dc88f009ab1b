// The player (play, speed, scrub, loop, the end verdict) and the motion export, headless with the
// real wasm, on a take recorded by a live session.
import { afterEach, beforeAll, describe, expect, test } from 'vitest';
import { bodyNames, motionCsv, motionData } from '../web/core/motion-export';
import { Player } from '../web/core/player';
import type { Recording } from '../web/core/recording';
import { Session } from '../web/core/session';
import { defaultSettings, Preferences } from '../web/core/preferences';
import { simPhysics } from '../web/core/sim-physics';
import { Sim } from '../web/physics';
import { loadWasm } from './support/wasm';

beforeAll(loadWasm);

let players: Player[] = [];
afterEach(() => {
  players.forEach((p) => p.dispose());
  players = [];
});

/** ~2 s of Luxo at tempo 1 with an in mark at 0.5 s. */
function luxoTake(): Recording {
  const s = new Session(simPhysics, new Preferences({ ...defaultSettings(), tempo: 1 }));
  try {
    for (let f = 0; f < 120; f++) {
      s.setInput(0.5 + 0.2 * Math.sin(f / 10), f % 40 < 20 ? 0.1 : 0.9);
      s.frame((f * 1000) / 60);
      if (f === 30) s.timeline.mark('in');
    }
    return s.timeline.shareable();
  } finally {
    s.dispose();
  }
}

const open = (rec: Recording) => {
  const p = new Player(rec, new Sim(rec.character));
  players.push(p);
  return p;
};

describe('Player', () => {
  test('opens paused at the in mark; plays at its speed; reaches the end with the exact verdict', () => {
    const rec = luxoTake();
    const p = open(rec);
    expect(p.state()).toMatchObject({ step: rec.marks.in, playing: false, verdict: null });
    p.play();
    p.frame(0.05); // 1× : 0.05 s = 9 steps at 180 Hz
    expect(p.step).toBe(rec.marks.in + 9);
    p.setSpeed(4);
    p.frame(0.05);
    expect(p.step).toBe(rec.marks.in + 9 + 36);
    while (p.playing) p.frame(0.1);
    expect(p.atEnd).toBe(true);
    expect(p.state()).toMatchObject({ verdict: 'exact', endHash: rec.finalHash, playing: false });
  });

  test('scrubbing back and forth lands on the same states; play from the end starts over at the in mark', () => {
    const rec = luxoTake();
    const p = open(rec);
    p.seek(rec.endStep);
    expect(p.state().verdict).toBe('exact');
    p.seek(100);
    const at100 = p.sim.stateHash();
    p.seek(300);
    p.seek(100);
    expect(p.sim.stateHash()).toBe(at100);
    p.seek(rec.endStep);
    p.play();
    expect(p.step).toBe(rec.marks.in);
  });

  test('loop goes back to the in mark at the end and keeps playing', () => {
    const rec = luxoTake();
    const p = open(rec);
    p.loop = true;
    p.seek(rec.endStep - 3);
    p.play();
    p.frame(0.1);
    expect(p.playing).toBe(true);
    expect(p.step).toBe(rec.marks.in);
    expect(p.state().verdict).toBe('exact');
  });

  test('a recording whose hash does not match is reported as a mismatch', () => {
    const rec = { ...luxoTake(), finalHash: '0123456789abcdef' };
    const p = open(rec);
    p.seek(rec.endStep);
    expect(p.state().verdict).toBe('mismatch');
    expect(p.state().endHash).not.toBe(rec.finalHash);
  });
});

describe('motion export', () => {
  test('one frame every 3 steps from 0 to the end, poses and joints per frame, as CSV', () => {
    const rec = luxoTake();
    const sim = new Sim('luxo');
    const names = bodyNames(Sim.characterSpec('luxo'));
    const m = motionData(rec, sim, names);
    sim.free();
    expect(names).toEqual({ links: ['base', 'lower', 'upper', 'head'], joints: ['hinge', 'elbow', 'neck'] });
    expect(m.frames[0]!.step).toBe(0);
    expect(m.frames.at(-1)!.step).toBe(rec.endStep);
    expect(m.frames).toHaveLength(Math.ceil(rec.endStep / 3) + 1);
    expect(m.frames[1]!.poses).toHaveLength(12);
    expect(m.frames[1]!.jointAngles).toHaveLength(3);
    const csv = motionCsv(m).trimEnd().split('\n');
    expect(csv[0]).toBe('step,time,base_x,base_y,base_angle,lower_x,lower_y,lower_angle,upper_x,upper_y,upper_angle,head_x,head_y,head_angle,hinge,elbow,neck');
    expect(csv).toHaveLength(m.frames.length + 1);
    // the numbers read back exactly
    const last = csv.at(-1)!.split(',').map(Number);
    expect(last.slice(2, 14)).toEqual(m.frames.at(-1)!.poses);
  });
});
