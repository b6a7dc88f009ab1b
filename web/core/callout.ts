// Where to draw the miniatures for a pointer that covers what it points at. The input locations
// stay where they are (the samples are simulated there); only the drawing moves, and a leader
// line joins each input to its miniatures.
//
// A finger is not lifted over. It drags the input from wherever it touched down (core/clutch.ts),
// so it rests where the performer put it, not on the samples, and keeping it off the miniatures
// being read is the performer's own choice: lift, touch down elsewhere, and the input holds. A
// fixed lift would only take every miniature off its input — and on a phone, where the square
// stands under the ground, carry the top row onto the character.
//
// A pen steers where its tip is (the clutch hands it the input, like a mouse), so the hand holding
// it does sit on the samples: it may lift them, off by default (a stylus hides less than a finger).

export interface CalloutOptions {
  /** lift for a pen */
  pen?: boolean;
  penLiftPx?: number;
}

export const DEFAULT_PEN_LIFT_PX = 40;

/** Offset in px (y down) to add to every miniature's drawn position, for a PointerEvent.pointerType. */
export function calloutOffset(pointerType: string, options: CalloutOptions = {}): { dx: number; dy: number } {
  if (pointerType === 'pen' && options.pen) return { dx: 0, dy: -(options.penLiftPx ?? DEFAULT_PEN_LIFT_PX) };
  return { dx: 0, dy: 0 };
}
