// The gallery (public/gallery): performances made with Glimpse's own code — a scripted performer
// moving the input, with automatic balance from predictions where the piece says so. Each must
// replay bit-exactly from its link and look like what it is named. Regenerate deliberately with
// UPDATE_GALLERY=1 (after a physics change the hashes move and this test says so).
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { beforeAll, describe, expect, it } from 'vitest';
import { Sim } from '../web/physics';
import { fromFragment, toFragment } from '../web/core/recording/link';
import { Replayer } from '../web/core/recording/replay';
import type { Recording } from '../web/core/recording/model';
import { loadWasm } from './support/wasm';
import { perform, type Hold, type Piece } from './support/performer';

const DIR = fileURLToPath(new URL('../public/gallery/', import.meta.url));

/** One Cossack kick: sink onto the support leg while the other tucks and kicks out, hold the
 * deepest squat with the leg out, rise, stand a moment. */
const KICK: Hold[] = [[0.5, 0.0, 1.0, 1.0], [0.5, 0.0, 0.4], [0.5, 1.0, 1.0, 1.0], [0.5, 1.0, 0.4]];

const PIECES: Piece[] = [
  { file: 'luxo-hop', title: 'Luxo hops', character: 'luxo', balance: false,
    script: [[0.5, 0.5, 0.5], [0.5, 0.0, 0.6], [0.5, 1.0, 0.15], [0.5, 0.0, 0.5], [0.5, 0.5, 0.6], [0.5, 0.0, 0.6], [0.5, 1.0, 0.15], [0.5, 0.0, 0.5], [0.5, 0.5, 1.5]] },
  { file: 'luxo-backflip', title: 'Luxo backflip, landed on its base', character: 'luxo', balance: false,
    script: [[0.5, 0.5, 0.5], [1.0, 0.0, 0.6], [0.0, 1.0, 0.2], [0.5, 0.0, 0.9], [0.5, 0.5, 1.5]] },
  // Automatic balance throughout (COM over the feet, 75 px samples, 0.35 s look-ahead). The
  // performer sinks into the deepest squat with the cursor eased left (the deep squat balances a
  // little behind the middle), holds it, then springs up in one move with the cursor to the right
  // (a forward lean); at the top of the flight pulls the legs up to land in a crouch (v = 0.7),
  // and stands up slowly.
  { file: 'biped-squat-jump', title: 'Biped squat and jump, automatic balance', character: 'biped', balance: true,
    script: [[0.5, 1.0, 0.8], [0.35, 0.0, 1.5, 1.2], [0.35, 0.0, 0.6], [0.65, 1.0, 0.35], [0.65, 0.7, 0.3, 0.1], [0.65, 1.0, 1.7, 1.0]] },
  // Automatic balance over the support foot: in a Cossack kick the COM stays over the one foot
  // on the ground, so the piece balances over the left foot and, mirrored (Tab), over the right
  // (objectives balanceLeft / balanceRight; COM over both feet would aim between the support foot
  // and the kicking one). Four kicks, the legs swapped with Tab while standing between them.
  { file: 'biped-cossack', title: 'Cossack dance, automatic balance', character: 'biped', mapping: 'cossack', balance: true,
    objective: 'balanceLeft', mirroredObjective: 'balanceRight',
    script: [[0.5, 1.0, 0.8], ...KICK, 'tab', ...KICK, 'tab', ...KICK, 'tab', ...KICK, [0.5, 1.0, 1.0]] },
];

interface Watch {
  failed: boolean;
  lift: number;
  turned: number;
  landedGood: boolean;
  airborneSteps: number;
  minComY: number;
  kicks: [number, number];
}

/** Replays a recording step by step and watches what the character does. */
function watch(rec: Recording): Watch {
  const sim = new Sim(rec.character);
  try {
    const player = new Replayer(rec, sim);
    const w: Watch = { failed: false, lift: 0, turned: 0, landedGood: false, airborneSteps: 0, minComY: Infinity, kicks: [0, 0] };
    let last = sim.linkPoses()[2]!;
    const restY = sim.linkPoses()[1]!;
    while (!player.done) {
      player.advance(player.step + 1);
      const p = sim.linkPoses();
      w.failed ||= sim.failed();
      w.lift = Math.max(w.lift, p[1]! - restY);
      let d = p[2]! - last;
      d -= 2 * Math.PI * Math.round(d / (2 * Math.PI));
      w.turned += d;
      last = p[2]!;
      // both feet clear of the ground (a standing foot's centre is 2.5 cm up; Luxo's base 1.5 cm)
      const feet = rec.character === 'biped' ? [p[10]!, p[19]!] : [p[1]!];
      if (Math.min(...feet) > 0.05) w.airborneSteps++;
      w.minComY = Math.min(w.minComY, sim.com()[1]!);
      if (rec.character === 'biped') {
        const j = sim.jointAngles();
        // a kick: a hip flexed past 60° while its knee is nearly straight
        if (j[0]! > 1.05 && j[1]! > -0.5) w.kicks[0]++;
        if (j[3]! > 1.05 && j[4]! > -0.5) w.kicks[1]++;
      }
    }
    w.landedGood = sim.good();
    expect(player.hash()).toBe(rec.finalHash);
    return w;
  } finally {
    sim.free();
  }
}

beforeAll(async () => {
  await loadWasm();
  if (process.env.UPDATE_GALLERY || !existsSync(`${DIR}index.json`)) {
    const index = [];
    for (const piece of PIECES) {
      const link = await toFragment(perform(piece));
      writeFileSync(`${DIR}${piece.file}.link`, `${link}\n`);
      index.push({ file: `${piece.file}.link`, title: piece.title, character: piece.character });
    }
    writeFileSync(`${DIR}index.json`, `${JSON.stringify(index, null, 2)}\n`);
  }
});

async function load(file: string): Promise<Recording> {
  return fromFragment(readFileSync(`${DIR}${file}.link`, 'utf8').trim(), { characters: Sim.characters() });
}

describe('gallery', () => {
  it('lists every piece', () => {
    const index = JSON.parse(readFileSync(`${DIR}index.json`, 'utf8')) as { file: string; title: string }[];
    expect(index.map((e) => e.file)).toEqual(PIECES.map((p) => `${p.file}.link`));
  });

  it('Luxo hops: off the ground and back on its base, twice, without turning over', async () => {
    const w = watch(await load('luxo-hop'));
    expect(w.failed).toBe(false);
    expect(w.lift).toBeGreaterThan(0.04);
    expect(Math.abs(w.turned)).toBeLessThan(0.5);
    expect(w.landedGood).toBe(true);
  });

  it('Luxo backflip: one turn backwards, landed on its base', async () => {
    const w = watch(await load('luxo-backflip'));
    expect(w.failed).toBe(false);
    expect(w.turned).toBeGreaterThan(2 * Math.PI - 0.5);
    expect(w.turned).toBeLessThan(2 * Math.PI + 0.5);
    expect(w.landedGood).toBe(true);
  });

  it('biped squat and jump with automatic balance: down, off the ground, and standing again', async () => {
    const rec = await load('biped-squat-jump');
    expect(rec.events.some((e) => e.kind === 'input' && e.auto)).toBe(true);
    const w = watch(rec);
    expect(w.failed).toBe(false);
    expect(w.minComY).toBeLessThan(0.5);
    expect(w.airborneSteps).toBeGreaterThan(10);
    expect(w.landedGood).toBe(true);
  });

  it('Cossack dance with automatic balance: kicks with each leg in turn, never falls', async () => {
    const rec = await load('biped-cossack');
    expect(rec.mappings[rec.startMapping]!.name).toBe('cossack');
    expect(rec.events.filter((e) => e.kind === 'mirror').length).toBeGreaterThanOrEqual(3);
    const w = watch(rec);
    expect(w.failed).toBe(false);
    expect(w.kicks[0]).toBeGreaterThan(30);
    expect(w.kicks[1]).toBeGreaterThan(30);
  });
});
