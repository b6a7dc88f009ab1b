// Mode-change previews (paper §5.2) through the worker's code path: a prediction made with the
// mode switched is exactly what the main simulation does when the performer switches (Tab, or
// the next mapping) and holds the input; custom mappings travel to the workers with the job.
import { describe, expect, it } from 'vitest';
import { Sim } from '../web/physics';
import { decodeRollout } from '../web/core/predictions/predictions';
import { handleRequest } from '../web/workers/rollout';
import type { Mode, ResultsReply, WireResult } from '../web/workers/protocol';
import { rolloutHarness } from './support/rollout-harness';

const { ctx, track } = rolloutHarness();

let id = 100;
async function predict(character: string, snapshot: Uint8Array, u: number, v: number, mode?: Mode, customMappings?: string[]) {
  const out = await handleRequest({ id: id++, type: 'rollout', generation: 1, character, snapshot, seconds: 0.4, strobeEvery: 0, samples: [{ index: 0, u, v }], mode, customMappings }, ctx());
  expect(out.reply.type).toBe('results');
  const r = (out.reply as ResultsReply).results[0] as Extract<WireResult, { raw: Float64Array }>;
  expect('raw' in r).toBe(true);
  return { hash: r.hash, steps: decodeRollout(r.raw).stepsTaken };
}

describe('mode-change previews', () => {
  it('Tab: the mirrored prediction is what pressing Tab then holding gives', async () => {
    const main = track(new Sim('biped'));
    main.setMapping('cossack');
    main.setInput(0.5, 0.4);
    main.step(120);
    const snap = main.snapshot();
    const switched = await predict('biped', snap, 0.5, 0.3, { mirror: !main.mirror() });
    const plain = await predict('biped', snap, 0.5, 0.3);
    expect(switched.hash).not.toBe(plain.hash);
    main.setMirror(!main.mirror());
    main.setInput(0.5, 0.3);
    main.step(switched.steps);
    expect(main.stateHash()).toBe(switched.hash);
  });

  it('the next mapping: the preview is what switching mapping then holding gives', async () => {
    const main = track(new Sim('biped'));
    main.setInput(0.5, 0.8);
    main.step(90);
    const snap = main.snapshot();
    const next = await predict('biped', snap, 0.5, 0.5, { mapping: 'cossack' });
    main.setMapping('cossack');
    main.setInput(0.5, 0.5);
    main.step(next.steps);
    expect(main.stateHash()).toBe(next.hash);
  });

  it('custom mappings go with the job, so a snapshot of a Sim that has one restores in the worker', async () => {
    const nod = '{"name":"nod","nu":2,"nv":1,"posesDeg":[[[30,-70,-60],[30,-70,60]]]}';
    const main = track(new Sim('luxo'));
    main.addMapping(nod);
    main.setMapping('nod');
    main.step(30);
    const snap = main.snapshot();
    const out = await handleRequest({ id: id++, type: 'rollout', generation: 2, character: 'luxo', snapshot: snap, seconds: 0.3, strobeEvery: 0, samples: [{ index: 0, u: 1, v: 0 }] }, ctx());
    expect(out.reply.type, 'without the mapping the worker refuses the snapshot').toBe('error');
    const p = await predict('luxo', snap, 1, 0, undefined, [nod]);
    main.setInput(1, 0);
    main.step(p.steps);
    expect(main.stateHash()).toBe(p.hash);
  });
});
