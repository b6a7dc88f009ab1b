// The challenges (physics-wasm/challenges): each ships with a recording that completes it
// (public/challenges/<id>.link), made by the scripted performer with the app's own Recorder. The
// judge, run again over the replay as a player does, must say done for it and not done for a
// performance that stands still, and every recording must replay to its hash. Regenerate
// deliberately with UPDATE_CHALLENGES=1 after a physics change.
import { existsSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { beforeAll, describe, expect, it } from 'vitest';
import { challenges, judgeRecording, verdictText } from '../web/core/challenges/challenge';
import { fromFragment, toFragment } from '../web/core/recording/link';
import type { Recording } from '../web/core/recording/model';
import { perform, type Hold, type Piece } from './support/performer';
import { loadWasm } from './support/wasm';

const DIR = fileURLToPath(new URL('../public/challenges/', import.meta.url));
// the tests are listed before the wasm loads: from the files the crate embeds
const IDS = readdirSync(fileURLToPath(new URL('../physics-wasm/challenges/', import.meta.url))).filter((f) => f.endsWith('.json')).map((f) => f.slice(0, -5)).sort();

/** Circles of the input around the square's middle, clockwise (+1) or not, `hz` turns a second. */
function circles(seconds: number, hz: number, r = 0.42, clockwise = true): Hold[] {
  const per = 16;
  const n = Math.round(seconds * hz * per);
  return Array.from({ length: n }, (_, k): Hold => {
    const a = (clockwise ? -1 : 1) * (2 * Math.PI * k) / per;
    return [0.5 + r * Math.cos(a), 0.5 + r * Math.sin(a), 1 / (hz * per), 1 / (hz * per)];
  });
}

const repeat = <T,>(times: number, parts: T[]): T[] => Array.from({ length: times }, () => parts).flat();

/**
 * Luxo's hops, each (u, top, flick, landing u): crouch at u, flick up to `top` for `flick` s, land
 * crouched leaning to the landing u, then stand a moment before the next.
 */
const hops = (list: [number, number, number, number][]): Hold[] =>
  list.flatMap(([u, top, flick, land]): Hold[] => [[u, 0.0, 0.5, 0.2], [u, top, flick], [land, 0.0, 0.45], [0.5, 0.4, 0.8, 0.3]]);

/** A Cossack kick (as the gallery's): sink onto the support leg, the other kicks out, rise. */
const KICK: Hold[] = [[0.5, 0.0, 1.0, 1.0], [0.5, 0.0, 0.4], [0.5, 1.0, 1.0, 1.0], [0.5, 1.0, 0.4]];

export const ATTEMPTS: Record<string, Omit<Piece, 'file' | 'title' | 'character' | 'mapping' | 'challenge'>> = {
  'luxo-hop-forward': { balance: false, script: [[0.5, 0.5, 0.5], ...repeat(8, [[0.62, 0.0, 0.5, 0.2], [0.62, 1.0, 0.15], [0.62, 0.0, 0.45]] as Hold[])] },
  'luxo-high-hop': { balance: false, script: [[0.5, 0.5, 0.5], [0.5, 0.0, 0.6], [0.5, 1.0, 0.15], [0.5, 0.0, 0.5], [0.5, 0.5, 2.0]] },
  // the gallery's backflip timing: under issue 15's physics (second-order integrator, torque limits
  // within the step) the old kick (0.18 s, tuck at u = 0.75) falls at 1.78 s; this one lands
  'luxo-backflip': { balance: false, script: [[0.5, 0.5, 0.5], [1.0, 0.0, 0.6], [0.0, 1.0, 0.2], [0.5, 0.0, 0.9], [0.5, 0.5, 1.5]] },
  'biped-five-squats': { balance: true, script: [[0.5, 1.0, 0.8], ...repeat(5, [[0.5, 0.0, 1.4, 1.2], [0.5, 1.0, 1.4, 1.2]] as Hold[]), [0.5, 1.0, 1.0]] },
  'biped-cossack': { balance: true, objective: 'balanceLeft', mirroredObjective: 'balanceRight', script: [[0.5, 1.0, 0.8], ...KICK, 'tab', ...KICK, 'tab', ...KICK, 'tab', ...KICK, [0.5, 1.0, 1.0]] },
  // three hops, each up one 6 cm step (found by trying hops ahead, as a performer does with predictions), then a
  // stand; each also climbs with its input taken only at the live control points (every 3 steps), as
  // the browser test of the risen view performs it
  'luxo-steps': { balance: false, script: [[0.5, 0.5, 0.5], [0.65, 0, 0.5, 0.2], [0.65, 0.7, 0.12], [0.5, 0, 0.45], [0.5, 0.4, 0.8, 0.3], [0.6, 0, 0.5, 0.2], [0.6, 0.7, 0.12], [0.4, 0, 0.45], [0.5, 0.4, 0.8, 0.3], [0.55, 0, 0.5, 0.2], [0.55, 1, 0.18], [0.5, 0, 0.45], [0.5, 0.4, 0.8, 0.3], [0.35, 0, 0.5, 0.2], [0.35, 1, 0.12], [0.5, 0, 0.45], [0.5, 0.4, 0.8, 0.3], [0.5, 0.5, 1.5]] },
  // nine hops, each chosen from a handful ahead as a performer does with predictions: up the
  // ramp, two long hops along the plateau and down the slippery ramp, over the gap, then a stand
  // (the seventh lands leaning less since the corrector became a re-solve: leaning as the
  // others, it carried Luxo into the gap; and it crouches at 0.55 since an impact step's
  // sub-steps became first order in the smooth forces: from 0.6 it fell at 13.24 s)
  'luxo-ramp-gap': {
    balance: false,
    script: [
      [0.5, 0.5, 0.5],
      ...hops([[0.6, 1, 0.18, 0.5], [0.6, 1, 0.18, 0.5], [0.6, 1, 0.18, 0.4], [0.6, 1, 0.18, 0.4], [0.8, 1, 0.15, 0.4], [0.8, 1, 0.15, 0.4], [0.55, 1, 0.18, 0.4], [0.6, 1, 0.18, 0.5], [0.55, 0.7, 0.12, 0.4]]),
      [0.5, 0.5, 1.5],
    ],
  },
  // the step mapping walked slowly down its rows (found by trying paces ahead, as a performer does
  // with predictions): balanced over the left foot while the right one goes up, then over the right
  // (1.7 s a row, moved over 1.5 s, since an impact step's sub-steps became first order in the
  // smooth forces: at 1.6 s over 1.3 s it fell at 6.84 s, and every pace tried over 1.3 s fell)
  'biped-box': { balance: true, objective: 'balanceLeft', script: [[0.5, 1.0, 0.8], [0.5, 0.8, 1.7, 1.5], [0.5, 0.6, 1.7, 1.5], { objective: 'balanceRight' }, [0.5, 0.4, 1.7, 1.5], [0.5, 0.2, 1.7, 1.5], [0.5, 0.0, 1.7, 1.5], [0.5, 0.0, 1.5]] },
  'biped-one-foot': { balance: true, objective: 'balanceLeft', script: [[0.5, 1.0, 0.8], [0.5, 0.0, 1.0, 1.0], [0.5, 0.0, 4.0]] },
  'cat-bound': { balance: false, script: [[0.5, 0.5, 0.5], ...circles(11, 1.2)] },
  'cat-trot': { balance: false, script: [[0.5, 0.5, 0.5], ...circles(14, 1.2)] },
};

function attempt(id: string, stand = false): Recording {
  const info = challenges().find((c) => c.id === id)!;
  const how = ATTEMPTS[id]!;
  return perform({ file: id, title: info.title, character: info.character, mapping: info.mapping, world: info.world, challenge: id, ...how, script: stand ? [[0.5, 0.5, Math.min(info.seconds, 3)]] : how.script });
}

beforeAll(loadWasm);

describe('challenges', () => {
  it('there are eleven, across the three characters, three on terrain, each with an attempt that completes it', () => {
    const list = challenges();
    expect(list).toHaveLength(11);
    expect(list.filter((c) => c.world !== 'flat').map((c) => [c.id, c.world])).toEqual([['biped-box', 'box'], ['luxo-ramp-gap', 'ramp-gap'], ['luxo-steps', 'steps']]);
    expect(new Set(list.map((c) => c.character))).toEqual(new Set(['luxo', 'biped', 'cat']));
    expect(Object.keys(ATTEMPTS).sort()).toEqual(list.map((c) => c.id).sort());
    expect(list.map((c) => c.id)).toEqual(IDS);
  });

  for (const id of IDS) {
    it(`${id}: its recording replays to its hash, and the judge says done; standing still is not done`, async () => {
      const info = challenges().find((c) => c.id === id)!;
      const file = `${DIR}${info.id}.link`;
      if (process.env.UPDATE_CHALLENGES || !existsSync(file)) {
        const rec = attempt(info.id);
        const j = judgeRecording(rec)!;
        expect(j, verdictText(j).text).toMatchObject({ status: { verdict: 'done' } });
        writeFileSync(file, `${await toFragment(rec)}\n`);
      }
      const rec = await fromFragment(readFileSync(file, 'utf8').trim());
      expect(rec.challenge).toBe(info.id);
      const j = judgeRecording(rec)!;
      expect('error' in j ? j.error : j.status.verdict, verdictText(j).text).toBe('done');
      if (!('error' in j)) expect(j.status.seconds).toBeLessThanOrEqual(info.seconds);
      const still = judgeRecording(attempt(info.id, true))!;
      expect('status' in still && still.status.verdict).not.toBe('done');
    });
  }
});
