// The mapping's key poses, drawn faintly on the input square where they are: each grid point of
// the mapping is the input at which the character is asked for exactly that pose, so a newcomer
// sees at a glance that the top of the square stretches and the bottom crouches.
import { characterExtent, type CharacterDrawing } from '../core/character';
import { inputToPoint, type Square } from '../core/input';
import { standingPoses } from '../core/mapping/posing';
import type { EditorSpec, MappingJson } from '../core/mapping/spec';
import type { Session } from '../core/session';
import { drawCharacter, mapAround, tintStyle } from './character-painter';
import type { OverlayLayer } from './presenter';

const KEY_POSE_STYLE = { ...tintStyle('#ffe3a8', 0.3), outline: 'rgba(20, 16, 8, 0.35)' };

/** The mapping called `name`: a built-in one from the character's JSON, else a custom one's JSON. */
export function mappingNamed(characterJson: string, custom: readonly string[], name: string): MappingJson | null {
  const all = [...((JSON.parse(characterJson) as { mappings?: MappingJson[] }).mappings ?? []), ...custom.map((c) => JSON.parse(c) as MappingJson)];
  return all.find((m) => m.name === name) ?? null;
}

/** The key poses' angles with the mirror switch applied: each pair of joints swapped. */
function mirrored(spec: EditorSpec, m: MappingJson, angles: readonly number[]): number[] {
  const out = [...angles];
  const index = (name: string) => spec.joints.find((j) => j.name === name)?.index ?? -1;
  for (const [a, b] of m.mirror ?? []) {
    const i = index(a), j = index(b);
    if (i >= 0 && j >= 0) [out[i], out[j]] = [angles[j]!, angles[i]!];
  }
  return out;
}

export interface KeyPoseFrame {
  drawing: CharacterDrawing;
  spec: EditorSpec;
  mapping: MappingJson;
  mirror: boolean;
  square: Square;
}

export function drawKeyPoses(ctx: CanvasRenderingContext2D, f: KeyPoseFrame): void {
  const { mapping: m, square: sq } = f;
  const cells = Math.max(m.nu, m.nv) - 1;
  // a pose a little under half a grid cell tall, so neighbours never touch
  const tall = Math.min(90, (sq.size / Math.max(1, cells)) * 0.42);
  ctx.save();
  for (let j = 0; j < m.nv; j++) {
    for (let i = 0; i < m.nu; i++) {
      const raw = m.posesDeg[j]?.[i];
      if (!raw) continue;
      const angles = f.mirror ? mirrored(f.spec, m, raw) : raw;
      const poses = standingPoses(f.spec, 0, angles);
      const e = characterExtent(f.drawing, poses);
      const height = Math.max(0.05, e.maxY - e.minY, (e.maxX - e.minX) * 0.6);
      const at = inputToPoint({ u: m.nu > 1 ? i / (m.nu - 1) : 0.5, v: m.nv > 1 ? j / (m.nv - 1) : 0.5 }, sq);
      const scale = tall / height;
      // inside the square: a corner's pose stands in the corner, not half outside it
      const hw = ((e.maxX - e.minX) * scale) / 2 + 3, hh = ((e.maxY - e.minY) * scale) / 2 + 3;
      const x = Math.min(sq.x + sq.size - hw, Math.max(sq.x + hw, at.x));
      const y = Math.min(sq.y + sq.size - hh, Math.max(sq.y + hh, at.y));
      const map = mapAround([(e.minX + e.maxX) / 2, (e.minY + e.maxY) / 2], { x, y }, scale);
      drawCharacter(ctx, f.drawing, poses, map, KEY_POSE_STYLE);
    }
  }
  ctx.restore();
}

/** The key poses as a layer of the live view, while `on()`: the session's character, mapping and mirror. */
export function keyPoseLayer(session: Pick<Session, 'catalog' | 'character' | 'sim' | 'customMappings' | 'drawing' | 'editing'>, on: () => boolean): OverlayLayer {
  return (ctx, f) => {
    if (!on() || session.editing) return;
    const entry = session.catalog.get(session.character);
    const mapping = mappingNamed(entry.json, session.customMappings, session.sim.mapping());
    if (mapping) drawKeyPoses(ctx, { drawing: session.drawing, spec: entry.editor, mapping, mirror: session.sim.mirror(), square: f.square });
  };
}
