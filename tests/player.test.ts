// The player (play, speed, scrub, loop, the end verdict) and the motion export, headless with the
// real wasm, on a take recorded by a live session; and the player's predictions, recomputed from
// the replay on the real RolloutPool running the worker's own code, against the ones the live
// screen (LiveLoop) computed during the same performance.
import { afterEach, beforeAll, describe, expect, test } from 'vitest';
import { bodyNames, motionCsv, motionData } from '../web/core/motion-export';
import { Player } from '../web/core/player';
import { PoolLanes } from '../web/core/predictions/pool-lanes';
import { PredictionDriver, type DisplayedSet } from '../web/core/predictions/prediction-driver';
import { defaultPredictionSettings, type PredictionSettings } from '../web/core/predictions/prediction-settings';
import { ReplayPredictions } from '../web/core/predictions/replay-predictions';
import { quantise, type Recording } from '../web/core/recording';
import { mulberry32 } from '../web/core/recording/random';
import { Session } from '../web/core/session';
import { defaultSettings, Preferences } from '../web/core/preferences';
import { simPhysics } from '../web/core/sim-physics';
import { Sim } from '../web/physics';
import { RolloutPool } from '../web/workers/pool';
import { compiledPhysics, DelayedWorkers } from './support/delayed-workers';
import { DESKTOP_SQUARE, liveRig, type LiveRig } from './support/live-harness';
import { loadWasm } from './support/wasm';

let module: WebAssembly.Module;
beforeAll(async () => {
  await loadWasm();
  module = await compiledPhysics();
});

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

// ---- the player's predictions ----------------------------------------------------------------

/** Not the defaults: a replay's predictions take the viewer's settings, whatever they are. */
const VIEWER: PredictionSettings = { ...defaultPredictionSettings(), pattern: 'grid9', spacing: 60, lookahead: 0.5 };

/** A performer whose inputs lie on the recording's grid (as a mouse's do), well inside the square. */
const weave = (t: number) => ({ u: quantise(0.5 + 0.22 * Math.sin(2 * Math.PI * 0.7 * t)), v: quantise((t * 0.8) % 1 < 0.55 ? 0.22 : 0.78) });

interface Pools {
  driver: PredictionDriver;
  workers: DelayedWorkers;
  pool: RolloutPool;
}

let disposers: (() => void)[] = [];
afterEach(() => {
  for (const d of disposers.splice(0)) d();
});

/** A driver of the player's own on the real pool, its replies `delay` ticks late. */
async function replayPools(delay: () => number = () => 0): Promise<Pools> {
  const workers = new DelayedWorkers(delay);
  const pool = new RolloutPool({ size: 2, module, createWorker: workers.create, minTimeoutMs: 1e9, initTimeoutMs: 1e9 });
  await workers.tick();
  await pool.ready();
  disposers.push(() => pool.dispose());
  let ms = 0;
  return { driver: new PredictionDriver(pool, { now: () => (ms += 16) }), workers, pool };
}

async function live(character: string): Promise<LiveRig> {
  const r = await liveRig(module, { character, script: weave, tempo: 1, settings: { predictions: VIEWER } });
  r.live.square = DESKTOP_SQUARE;
  disposers.push(() => r.dispose());
  return r;
}

/** rollout hash by sample input, for comparing two sets sample by sample */
const byInput = (set: DisplayedSet) => Object.fromEntries(set.predictions.map((q) => [`${q.u},${q.v}`, q.result?.hash ?? q.verdict]));

/** The live screen's set for its state now: its frames ask (centred on the input, the pointer still) until the set answers exactly that. */
async function liveSetNow(r: LiveRig): Promise<DisplayedSet> {
  for (let k = 0; k < 200; k++) {
    r.live.ask(r.live.cursor(null), r.clock.ms);
    const shown = r.driver.displayed();
    if (shown?.current) return shown;
    await r.workers.tick();
  }
  throw new Error('the live predictions never answered');
}

/** The player's set at its step now: its frames ask until the set answers exactly that. */
async function replaySetNow(rp: ReplayPredictions, player: Player, pools: Pools): Promise<DisplayedSet> {
  for (let k = 0; k < 200; k++) {
    rp.frame(player, DESKTOP_SQUARE, VIEWER, k);
    const shown = rp.shown(player);
    if (shown?.current) return shown;
    await pools.workers.tick();
  }
  throw new Error('the replay predictions never answered');
}

describe("the player's predictions", () => {
  for (const character of ['luxo', 'biped']) {
    test(`${character}: at each step the player shows exactly what the live screen computed at that step from the same input`, async () => {
      const r = await live(character);
      // steps between control points, where the input in force is the one the recording holds there
      const checkpoints = [100, 221, 302, 404];
      const seen = new Map<number, { set: DisplayedSet; hash: string; input: number[] }>();
      for (const s of checkpoints) {
        await r.advance({ steps: s - r.session.sim.stepCount() });
        expect(r.session.sim.stepCount()).toBe(s);
        seen.set(s, { set: await liveSetNow(r), hash: r.session.sim.stateHash(), input: Array.from(r.session.sim.input()) });
      }
      const rec = r.session.timeline.recording();

      // the replay's pool answers unevenly late: what it shows does not depend on when
      const rand = mulberry32(7);
      const pools = await replayPools(() => Math.floor(rand() * 3));
      const rp = new ReplayPredictions(pools.driver);
      const player = open(rec);
      // out of order: scrubbing back and forth lands on the same answers
      for (const s of [302, 100, 404, 221]) {
        player.seek(s);
        const want = seen.get(s)!;
        expect(player.sim.stateHash()).toBe(want.hash);
        expect(Array.from(player.sim.input())).toEqual(want.input);
        const got = await replaySetNow(rp, player, pools);
        expect(got.source.steps).toBe(s);
        expect(got.source.stateHash).toBe(want.hash);
        // the same nine samples (grid9 at 60 px), each with the same rollout, to the state hash
        expect(got.predictions).toHaveLength(9);
        expect(byInput(got)).toEqual(byInput(want.set));
        for (const [i, q] of got.predictions.entries()) {
          const w = want.set.predictions.find((x) => x.u === q.u && x.v === q.v)!;
          expect(q.verdict).toBe(w.verdict);
          expect(Array.from(q.result!.final)).toEqual(Array.from(w.result!.final));
          expect(q.result!.stepsTaken, `sample ${i}`).toBe(w.result!.stepsTaken);
        }
        // and the inputs differ enough to give different futures: this compares something
        expect(new Set(got.predictions.map((q) => q.result!.hash)).size).toBe(9);
      }
    }, 60_000);
  }

  test('paused, a frozen moment is answered once; a scrub asks again, and nothing asked before it is ever drawn after it', async () => {
    const rec = luxoTake();
    // every reply 3 ticks late: the answers for the step left behind come back after the scrub
    const pools = await replayPools(() => 3);
    const rp = new ReplayPredictions(pools.driver);
    const player = open(rec);
    player.seek(150);
    const at150 = await replaySetNow(rp, player, pools);
    expect(at150.source.steps).toBe(150);
    // still paused, still the same input: nothing more is asked
    const issued = pools.driver.issuedGeneration;
    for (let k = 0; k < 10; k++) {
      rp.frame(player, DESKTOP_SQUARE, VIEWER, k);
      await pools.workers.tick();
      expect(rp.shown(player)?.generation).toBe(at150.generation);
    }
    expect(pools.driver.issuedGeneration).toBe(issued);

    // a scrub to 200 asks; another, to 260, before that answer is back
    player.seek(200);
    rp.frame(player, DESKTOP_SQUARE, VIEWER, 0);
    const asked200 = pools.driver.issuedGeneration;
    expect(asked200).toBeGreaterThan(issued);
    expect(rp.shown(player)).toBeNull();
    await pools.workers.tick();
    player.seek(260);
    let at260: DisplayedSet | null = null;
    for (let k = 0; k < 50 && !at260?.current; k++) {
      rp.frame(player, DESKTOP_SQUARE, VIEWER, k);
      const shown = rp.shown(player);
      // only ever the set of the step on screen
      if (shown) expect(shown.source.steps).toBe(260);
      at260 = shown;
      await pools.workers.tick();
    }
    expect(at260?.current).toBe(true);
    // the answer for step 200 did come back, and was dropped
    const late = pools.driver.answers().find((a) => a.generation === asked200);
    expect(late).toBeDefined();
    expect(late!.accepted).toBe(false);
  });

  test('while playing, the set drawn is never from a later step than the one on screen, and playing on it catches up when paused', async () => {
    const rec = luxoTake();
    const pools = await replayPools(() => 1);
    const rp = new ReplayPredictions(pools.driver);
    const player = open(rec);
    player.play();
    const sources = new Set<number>();
    for (let f = 0; f < 40; f++) {
      player.frame(1 / 60);
      rp.frame(player, DESKTOP_SQUARE, VIEWER, f);
      const shown = rp.shown(player);
      if (shown) {
        expect(shown.source.steps).toBeLessThanOrEqual(player.step);
        sources.add(shown.source.steps);
      }
      await pools.workers.tick();
    }
    // sets of many steps were drawn as it played
    expect(sources.size).toBeGreaterThan(5);
    player.pause();
    const still = await replaySetNow(rp, player, pools);
    expect(still.source.steps).toBe(player.step);
  });

  test('the toggle off asks nothing and shows nothing; on again, it asks for the step on screen', async () => {
    const rec = luxoTake();
    const pools = await replayPools();
    const rp = new ReplayPredictions(pools.driver);
    const player = open(rec);
    player.seek(120);
    await replaySetNow(rp, player, pools);
    rp.on = false;
    const issued = pools.driver.issuedGeneration;
    player.seek(180);
    for (let k = 0; k < 5; k++) {
      rp.frame(player, DESKTOP_SQUARE, VIEWER, k);
      expect(rp.shown(player)).toBeNull();
      await pools.workers.tick();
    }
    expect(pools.driver.issuedGeneration).toBe(issued);
    expect(pools.driver.displayed()).toBeNull();
    rp.on = true;
    const back = await replaySetNow(rp, player, pools);
    expect(back.source.steps).toBe(180);
    expect(pools.driver.issuedGeneration).toBeGreaterThan(issued);
  });

  test("another recording opened: nothing computed for the first is shown over it", async () => {
    const pools = await replayPools(() => 2);
    const rp = new ReplayPredictions(pools.driver);
    const first = open(luxoTake());
    first.seek(90);
    await replaySetNow(rp, first, pools);
    // the same take again, at the same step: the same state, yet another recording opened
    const second = open(luxoTake());
    second.seek(90);
    expect(second.sim.stateHash()).toBe(first.sim.stateHash());
    rp.frame(second, DESKTOP_SQUARE, VIEWER, 0);
    expect(rp.shown(second)).toBeNull();
    expect(rp.shown(first)).toBeNull();
    expect((await replaySetNow(rp, second, pools)).source.steps).toBe(90);
  });
});

describe('one pool for the live screen and the player (PoolLanes)', () => {
  test('two drivers numbering their own generations share it; each hears its own answers; a lane cancels only its own job', async () => {
    const workers = new DelayedWorkers(() => 2);
    const pool = new RolloutPool({ size: 1, module, createWorker: workers.create, minTimeoutMs: 1e9, initTimeoutMs: 1e9 });
    await workers.tick();
    await pool.ready();
    disposers.push(() => pool.dispose());
    const lanes = new PoolLanes(pool);
    const liveLane = lanes.lane(), playerLane = lanes.lane();
    const sim = new Sim('luxo');
    disposers.push(() => sim.free());
    const job = (generation: number) => ({ generation, character: 'luxo', snapshot: sim.snapshot(), samples: [{ u: 0.3, v: 0.6 }], seconds: 0.2, verdictSeconds: 0.2, strobeEvery: 0 });
    const liveFirst = liveLane.run(job(5));
    // the player's driver starts at 1: below the pool's last number, which the pool would refuse
    const playerFirst = playerLane.run(job(1));
    // the live job was superseded by the player's (one pool runs one job)
    expect(await liveFirst).toMatchObject({ generation: 5, superseded: true });
    // the live lane letting go does not cancel the player's job
    liveLane.cancel();
    let answer: Awaited<typeof playerFirst> | null = null;
    void playerFirst.then((a) => (answer = a));
    for (let k = 0; k < 5 && !answer; k++) await workers.tick();
    expect(answer).toMatchObject({ generation: 1, superseded: false });
    expect(answer!.answers[0]!.status).toBe('ok');
    // the player's lane cancels its own job
    const playerSecond = playerLane.run(job(2));
    playerLane.cancel();
    expect(await playerSecond).toMatchObject({ generation: 2, superseded: true });
    // and the live driver goes on with its own numbers
    const liveNext = liveLane.run(job(6));
    for (let k = 0; k < 5; k++) await workers.tick();
    expect(await liveNext).toMatchObject({ generation: 6, superseded: false });
  });
});

describe('Player.stepBy (the manual clock\'s frames)', () => {
  test('takes exactly the steps asked while playing, none while paused; at the end it pauses, or loops back to the in mark', () => {
    const rec = luxoTake();
    const p = open(rec);
    expect(p.stepBy(5)).toBe(0);
    p.play();
    expect(p.stepBy(7)).toBe(7);
    expect(p.step).toBe(rec.marks.in + 7);
    const jumps = p.jumps;
    p.seek(rec.endStep - 2);
    expect(p.jumps).toBe(jumps + 1);
    p.play();
    expect(p.stepBy(10)).toBe(2);
    expect(p.playing).toBe(false);
    expect(p.state().verdict).toBe('exact');
    p.loop = true;
    p.seek(rec.endStep - 2);
    p.play();
    p.stepBy(10);
    expect(p.playing).toBe(true);
    expect(p.step).toBe(rec.marks.in);
  });
});
