// Where things stand on the stage: the character, the ground and the input square. The square
// stands beside the character, never on it, so the miniatures drawn in it (each at the input that
// would produce it) never hide the body they predict: to its right on a wide screen, below the
// ground on a tall one (a phone in the hand, the square under the thumb). Pure; CSS px.
import type { Extent } from './character';
import type { Square } from './input';

export interface StageLayout {
  /** the input square */
  square: Square;
  /** screen x the camera keeps the character's centre of mass at */
  characterX: number;
  /** screen y of the ground line */
  groundY: number;
  /** share of the stage height the standing character takes, at most */
  characterShare: number;
  /** px from characterX to the nearest thing the character must not reach (the square, the edge) */
  characterRoom: number;
  height: number;
}

/** Room kept clear at the bottom for the timeline or the player bar, and at the edges. */
export const BAR_ROOM = 56;
/** On a tall stage, room between the square and the bar for the guide's card and the banner. */
export const CARD_ROOM = 72;
const EDGE = 16;
/** On a tall stage, the height the top-left column (status box and legend) takes in a challenge. */
const HUD_ROOM = 180;

/** The stage is "tall" (the square goes under the ground) when it is this much higher than wide. */
const TALL = 1.15;

/** The least share of a tall stage's height the standing character takes. */
const TALL_SHARE = 0.2;
/** The least share of a tall stage's width the square keeps when the ground goes lower. */
const TALL_SQUARE = 0.55;
/** The least share of a tall stage's height the standing character takes to fit under the status column. */
const TALL_LEAST = 0.14;

/**
 * `bar`: px kept clear at the bottom (the bar's height as drawn; BAR_ROOM by default). `top`: the
 * bottom of the status box and legend as drawn, px from the stage's top (0: not known). `card`: on
 * a tall stage, the room under the square for the guide's card and the banner (the player, which
 * shows neither, keeps none).
 */
export function stageLayout(width: number, height: number, bar = BAR_ROOM, top = 0, card = CARD_ROOM): StageLayout {
  const w = Math.max(1, width), h = Math.max(1, height);
  const barRoom = Math.max(BAR_ROOM, bar);
  if (h > TALL * w) {
    // the character in the upper part, the square below the ground line, both centred, and under
    // the square the guide's card, clear of both. On a small phone the status box and legend wrap
    // to more lines than the character's least share leaves room for: the ground goes lower, so
    // the character stands whole under them, as far as the square keeps TALL_SQUARE of the width.
    const lowest = h - barRoom - card - 2 * EDGE - TALL_SQUARE * w;
    const groundY = Math.round(Math.max(h * 0.42, Math.min(top + EDGE + TALL_SHARE * h, lowest)));
    const room = h - groundY - barRoom - card - 2 * EDGE;
    const size = Math.max(1, Math.min(w - 2 * EDGE, room));
    // the status box and the legend stand over the character's place on a phone: the character
    // standing (Luxo stretched up) stays under them where the stage is tall enough, and where the
    // ground could go no lower (a small phone's square at its least) it stands smaller, under the
    // column as drawn, down to TALL_LEAST
    const under = top > 0 ? (groundY - top - EDGE / 2) / h : Infinity;
    const share = Math.max(TALL_LEAST, Math.min(0.28, Math.max(TALL_SHARE, (groundY - HUD_ROOM - EDGE) / h), under));
    return { square: { x: (w - size) / 2, y: groundY + EDGE, size }, characterX: w / 2, groundY, characterShare: share, characterRoom: w / 2 - EDGE, height: h };
  }
  // the character in the left part, the square in the right part, the square's foot near the
  // ground; the ground above the bar, where a low stage's bar (an embedded player's two rows at
  // 480 × 300) would otherwise cover the character's feet
  const groundY = Math.round(Math.min(h * 0.8, h - barRoom));
  const size = Math.max(1, Math.min(h * 0.62, w * 0.44, groundY - EDGE, h - barRoom - EDGE));
  const right = w * 0.5;
  const x = Math.min(w - EDGE - size, right + (w - right - size) / 2);
  // centred in the height, but under the status column where the square's foot can still reach
  // the ground (a phone's short stage above its open settings drawer: the column spans its width)
  const y = Math.max(EDGE, Math.min(Math.max((h - size) / 2, top + EDGE / 2), groundY - size, h - barRoom - size));
  const characterX = Math.max(w * 0.25, Math.min(w * 0.34, x - size * 0.45));
  return { square: { x, y, size }, characterX, groundY, characterShare: 0.42, characterRoom: Math.min(characterX, x - characterX) - EDGE, height: h };
}

/**
 * Pixels per metre for a character whose standing box is `extent`: its share of the stage height,
 * unless that would make it wider than its room (the cat is long and low). The half-width allows
 * for a centre of mass up to a tenth of the width off the box's middle.
 */
export function characterPpm(layout: StageLayout, extent: Extent): number {
  const standing = Math.max(0.05, extent.maxY - Math.min(0, extent.minY));
  const halfWidth = Math.max(0.05, 0.6 * (extent.maxX - extent.minX));
  return Math.min((layout.characterShare * layout.height) / standing, Math.max(1, layout.characterRoom) / halfWidth);
}
