// Where to draw the miniatures for a pointer that covers what it points at. The input locations
// stay where they are (the samples are simulated there); only the drawing moves, so a finger does
// not hide the predictions it is choosing between.

export interface CalloutOptions {
  /** px the miniatures are lifted for touch; a fingertip is about 10 mm ≈ 40 px tall */
  touchLiftPx?: number;
  /** lift for a pen too (a stylus hides less; off by default) */
  pen?: boolean;
  penLiftPx?: number;
}

export const DEFAULT_TOUCH_LIFT_PX = 90;
export const DEFAULT_PEN_LIFT_PX = 40;

/** Offset in px (y down) to add to every miniature's drawn position, for a PointerEvent.pointerType. */
export function calloutOffset(pointerType: string, options: CalloutOptions = {}): { dx: number; dy: number } {
  if (pointerType === 'touch') return { dx: 0, dy: -(options.touchLiftPx ?? DEFAULT_TOUCH_LIFT_PX) };
  if (pointerType === 'pen' && options.pen) return { dx: 0, dy: -(options.penLiftPx ?? DEFAULT_PEN_LIFT_PX) };
  return { dx: 0, dy: 0 };
}
