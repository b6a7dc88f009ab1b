// The first-minute guide: three short steps per character, each done by performing, not by
// clicking: take hold of the input; move through the square's directions (with what each does for
// this mapping, in the character's own words: its JSON's "perform"); try the move it was made
// for. Finished or skipped, it does not come back for that character unless asked. Pure.
import type { Input } from './input';

/** What each direction of a mapping's square does, and the move to try, in plain words. */
export interface MappingWords {
  left: string;
  right: string;
  down: string;
  up: string;
  try: string;
}

export interface PerformWords {
  /** "the lamp" */
  who: string;
  mappings: Record<string, MappingWords>;
}

/** A character JSON's "perform" block, or null when it has none (the guide then speaks generally). */
export function parsePerform(specJson: string): PerformWords | null {
  const spec = JSON.parse(specJson) as { perform?: unknown };
  const p = spec.perform;
  if (typeof p !== 'object' || p === null) return null;
  const { who, mappings } = p as Record<string, unknown>;
  if (typeof who !== 'string' || typeof mappings !== 'object' || mappings === null) throw new Error('perform: needs "who" and "mappings"');
  const out: Record<string, MappingWords> = {};
  for (const [name, m] of Object.entries(mappings as Record<string, unknown>)) {
    const w = (typeof m === 'object' && m !== null ? m : {}) as Record<string, unknown>;
    const text = (k: keyof MappingWords): string => {
      const t = w[k];
      if (typeof t !== 'string' || t.length === 0) throw new Error(`perform.mappings.${name}.${k} must be a text`);
      return t;
    };
    out[name] = { left: text('left'), right: text('right'), down: text('down'), up: text('up'), try: text('try') };
  }
  return { who, mappings: out };
}

export type CoachStepKind = 'take' | 'axes' | 'try';
export const COACH_STEPS: readonly CoachStepKind[] = ['take', 'axes', 'try'];

/** A piece of the guide's sentence; `strong` ones are what to do. */
export interface CoachPart {
  text: string;
  strong?: boolean;
}

export interface CoachView {
  character: string;
  kind: CoachStepKind;
  /** 1-based */
  step: number;
  of: number;
  parts: CoachPart[];
}

export interface CoachHost {
  character(): string;
  mapping(): string;
  words(character: string): PerformWords | null;
  /** the guide was finished or skipped for this character */
  coached(character: string): boolean;
  done(character: string): void;
  lookahead(): number;
}

/** How much of the square's width and height the input must cross for the directions to count as tried. */
export const AXES_SPAN = { u: 0.3, v: 0.5 };
/** Seconds of performing (holding the input) in the last step before the guide takes its leave. */
export const TRY_SECONDS = 8;
/** The directions step also ends after this long holding the input, whatever was tried. */
export const AXES_SECONDS = 14;

export class Coach {
  private character = '';
  private step = 0;
  private spent = 0;
  private box: { u0: number; u1: number; v0: number; v1: number } | null = null;

  constructor(private readonly host: CoachHost) {}

  /**
   * One frame: the input and whether the performer has it (the clutch engaged), `seconds` of real
   * time since the last frame. The view to show, or null when the guide is not on.
   */
  frame(input: Input, engaged: boolean, seconds: number, touch: boolean): CoachView | null {
    const c = this.host.character();
    if (c !== this.character) this.begin(c);
    if (this.host.coached(c)) return null;
    const kind = COACH_STEPS[this.step]!;
    if (kind === 'take' && engaged) this.next();
    else if (kind === 'axes' && engaged) {
      this.spent += seconds;
      const b = (this.box ??= { u0: input.u, u1: input.u, v0: input.v, v1: input.v });
      b.u0 = Math.min(b.u0, input.u);
      b.u1 = Math.max(b.u1, input.u);
      b.v0 = Math.min(b.v0, input.v);
      b.v1 = Math.max(b.v1, input.v);
      if ((b.u1 - b.u0 >= AXES_SPAN.u && b.v1 - b.v0 >= AXES_SPAN.v) || this.spent >= AXES_SECONDS) this.next();
    } else if (kind === 'try' && engaged) {
      this.spent += seconds;
      if (this.spent >= TRY_SECONDS) return this.finish();
    }
    if (this.host.coached(c)) return null;
    return this.view(c, touch);
  }

  /** "Skip the guide": done for this character. */
  skip(): void {
    this.finish();
  }

  /** The guide shows again from its first step (after the preferences forgot who was coached). */
  restart(): void {
    this.begin(this.host.character());
  }

  private begin(character: string): void {
    this.character = character;
    this.step = 0;
    this.spent = 0;
    this.box = null;
  }

  private next(): void {
    this.step = Math.min(COACH_STEPS.length - 1, this.step + 1);
    this.spent = 0;
    this.box = null;
  }

  private finish(): null {
    if (this.character) this.host.done(this.character);
    return null;
  }

  private view(character: string, touch: boolean): CoachView {
    const words = this.host.words(character);
    const who = words?.who ?? 'the character';
    const m = words?.mappings[this.host.mapping()];
    const kind = COACH_STEPS[this.step]!;
    const parts: CoachPart[] =
      kind === 'take'
        ? touch
          ? [{ text: 'Touch the square and drag', strong: true }, { text: `: ${who} follows your finger from where it is. Lift to let go.` }]
          : [{ text: 'Move the pointer onto the ring', strong: true }, { text: ` in the square to take hold of ${who}. Off the square, the input holds still.` }]
        : kind === 'axes'
          ? m
            ? [
                { text: 'Up and down', strong: true },
                { text: `: ${m.down} ↔ ${m.up}. ` },
                { text: 'Left and right', strong: true },
                { text: `: ${m.left} ↔ ${m.right}. The small figures show where each move leads in ${this.host.lookahead().toFixed(2)} s.` },
              ]
            : [{ text: 'Move around the square', strong: true }, { text: `: each place is a pose. The small figures show where each move leads in ${this.host.lookahead().toFixed(2)} s.` }]
          : [{ text: m ? (touch ? m.try.replace(/\bTab\b/g, 'Mirror') : m.try) : 'Try a quick move and watch the figures: green ones stay up.', strong: true }];
    return { character, kind, step: this.step + 1, of: COACH_STEPS.length, parts };
  }
}
