// The Gamepad API on the page: polled once an animation frame (the API has no events for axes,
// and `gamepadconnected` only fires after a button press, so polling is also how a pad is seen).
// The first pad that reports is the one that performs; core/gamepad.ts does the rest.
import { PadButtons, PadStick, type PadAction, type PadHost, type PadReading } from '../core/gamepad';

export interface PadState {
  /** the pad performing, null while none is connected */
  id: string | null;
  /** its stick holds the input */
  holding: boolean;
}

export interface PadOptions extends PadHost {
  /** a button pressed: the same dispatch as the keys */
  act(a: PadAction): void;
  /** the stick took hold: the mouse lets go (else the next mouse move would take it back) */
  took(): void;
  /** a pad came or went (the help lists its buttons while one is there) */
  changed(id: string | null): void;
}

function readPad(nav: Navigator): PadReading | null {
  // a browser without the API, or a frame whose permissions policy denies it, throws here
  let pads: readonly (Gamepad | null)[];
  try {
    pads = nav.getGamepads?.() ?? [];
  } catch {
    return null;
  }
  for (const p of pads) {
    if (p && p.connected) return { id: p.id, axes: p.axes, pressed: p.buttons.map((b) => b.pressed) };
  }
  return null;
}

export class GamepadInput {
  private readonly stick: PadStick;
  private readonly buttons = new PadButtons();
  private id: string | null = null;
  private lastMs: number | null = null;

  constructor(private readonly o: PadOptions) {
    this.stick = new PadStick(o);
    const tick = (ms: number) => {
      this.poll(ms);
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  }

  state(): PadState {
    return { id: this.id, holding: this.id !== null && this.stick.holding };
  }

  private poll(ms: number): void {
    const pad = readPad(navigator);
    const id = pad?.id ?? null;
    if (id !== this.id) {
      this.id = id;
      this.o.changed(id);
    }
    // frames can stall (a hidden tab): a glide resumes at its own pace rather than jumping
    const dt = this.lastMs === null ? 0 : Math.min(0.1, (ms - this.lastMs) / 1000);
    this.lastMs = ms;
    if (!pad) {
      this.stick.update(0, 0, dt);
      return;
    }
    if (this.stick.update(pad.axes[0] ?? 0, pad.axes[1] ?? 0, dt)) this.o.took();
    for (const a of this.buttons.update(pad.pressed)) this.o.act(a);
  }
}
