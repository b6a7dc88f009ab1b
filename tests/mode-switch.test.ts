import { beforeAll, describe, expect, it } from 'vitest';
import { Sim } from '../web/physics';
import { alternateMode, fingerSwitch, mirroredMappings } from '../web/core/predictions/mode-previews';
import { loadWasm } from './support/wasm';

beforeAll(loadWasm);

describe('which mode switch to preview', () => {
  it('the biped mirrors its legs in all three mappings: Tab', () => {
    const mirrored = mirroredMappings(Sim.characterSpec('biped'));
    expect([...mirrored].sort()).toEqual(['cossack', 'squat', 'step']);
    expect(alternateMode(['squat', 'cossack'], 'cossack', false, mirrored)).toEqual({ mode: { mirror: true }, key: 'Tab', label: 'Tab: swap legs' });
    expect(alternateMode(['squat', 'cossack'], 'cossack', true, mirrored)?.mode).toEqual({ mirror: false });
    expect(alternateMode(['squat', 'cossack', 'step'], 'step', false, mirrored)).toEqual({ mode: { mirror: true }, key: 'Tab', label: 'Tab: swap legs' });
  });

  it('Luxo has no mirror and one mapping: nothing to preview; with a custom mapping, the next one', () => {
    const mirrored = mirroredMappings(Sim.characterSpec('luxo'));
    expect(mirrored.size).toBe(0);
    expect(alternateMode(['hop'], 'hop', false, mirrored)).toBeNull();
    expect(alternateMode(['hop', 'nod'], 'hop', false, mirrored)).toEqual({ mode: { mapping: 'nod' }, key: '2', label: '2: nod' });
    expect(alternateMode(['hop', 'nod'], 'nod', false, mirrored)?.mode).toEqual({ mapping: 'hop' });
  });

  it('for a finger, the marker names the control instead of the key, and the switch is the same', () => {
    const mirrored = mirroredMappings(Sim.characterSpec('biped'));
    const tab = alternateMode(['squat', 'cossack'], 'squat', false, mirrored)!;
    expect(fingerSwitch(tab)).toEqual({ mode: tab.mode, key: 'Mirror', label: 'Mirror: swap legs' });
    expect(fingerSwitch(alternateMode(['squat', 'cossack'], 'squat', true, mirrored)!).label).toBe('Mirror: legs back');
    const next = alternateMode(['bound', 'trot'], 'bound', false, new Set())!;
    // the Mapping list writes its entries "2 · trot"
    expect(fingerSwitch(next)).toEqual({ mode: { mapping: 'trot' }, key: 'Mapping', label: 'Mapping: 2 · trot' });
  });
});
