// The page's frame, one call per animation frame: the canvas fitted to the window, then either the
// player (a recording on the stage; the live take waits where it was) or the live frame (core/
// live.ts, drawn by LiveView), and around them the HUD, the timeline and the kept takes.
import { challengeLine, type ChallengeState } from '../core/challenges/live-challenge';
import type { AutoPilot } from '../core/control/auto-pilot';
import { CARD_ROOM, stageLayout, type StageLayout } from '../core/stage-layout';
import type { FrameData, LiveLoop } from '../core/live';
import { FrameMeter } from '../core/loop';
import type { PredictionDriver } from '../core/predictions/prediction-driver';
import type { Session } from '../core/session';
import type { TakeArchive } from '../core/takes/take-archive';
import { fit, type Surface } from './canvas';
import type { AutoHud, Hud, HudInfo, PredictionHud } from './hud';
import type { Coach } from '../core/coach';
import type { CoachCard } from './coach-card';
import { drawnLegend, type Legend } from './legend';
import type { LiveView } from './live-view';
import type { PlayerMode } from './player-mode';
import type { TimelineBar } from './timeline-bar';

export interface ScreenParts {
  /** the challenge taken up on the live screen, null for a free performance */
  challenge: () => ChallengeState | null;
  canvas: HTMLCanvasElement;
  surf: Surface;
  session: Session;
  live: LiveLoop;
  view: LiveView;
  player: PlayerMode;
  hud: Hud;
  timeline: TimelineBar;
  archive: TakeArchive;
  predictions: PredictionDriver;
  autopilot: AutoPilot;
  /** rollout workers of the ordinary set */
  workers(): number;
  /** the pointer in CSS px once it moved since the state last jumped, else null; and its kind */
  pointer(): { at: { x: number; y: number } | null; type: string };
  /** where the clutch holds the input, null while the pointer has it */
  held(): { x: number; y: number } | null;
  legend: Legend;
  /** the first-minute guide and its card; `active`: not while the help, the editor or the player has the screen */
  coach: { guide: Coach; card: CoachCard; active(): boolean; touch(): boolean };
  /** the player took the stage: whatever edits the live Sim (the mapping editor) lets go of it */
  onPlayer(): void;
  /** the player took the stage or gave it back: the panel shows what applies */
  playerChanged(): void;
}

export class Screen {
  /** where the character, the ground and the input square stand, CSS px */
  stage: StageLayout = stageLayout(window.innerWidth, window.innerHeight);
  /** the last live frame drawn */
  last: FrameData | null = null;
  readonly meter = new FrameMeter();
  private lastNow: number | null = null;
  private playerWasActive = false;
  private cardsAt = '';
  private statusAt = { size: '', px: 0 };
  /** the stage's bottom bar and top-left column, whose sizes as drawn the layout keeps clear of */
  private readonly bar: HTMLElement | null;
  private readonly column: HTMLElement | null;

  constructor(private readonly p: ScreenParts) {
    const area = p.canvas.parentElement;
    this.bar = area?.querySelector<HTMLElement>('.bottom') ?? null;
    this.column = area?.querySelector<HTMLElement>('.top-left') ?? null;
  }

  /** One animation frame at rAF's `now`. */
  frame(now: number): void {
    const { p } = this;
    const began = performance.now();
    const realSeconds = this.lastNow === null ? 0 : Math.max(0, (now - this.lastNow) / 1000);
    this.lastNow = now;
    fit(p.canvas, p.surf);
    // the bar at the bottom grows a row when it wraps (the player on a phone): keep clear of it as drawn
    this.stage = stageLayout(p.surf.width, p.surf.height, this.bar ? this.bar.offsetHeight + 18 : undefined, this.statusRoom(), p.player.active ? 0 : CARD_ROOM);
    p.live.square = this.stage.square;
    this.placeCards();
    p.timeline.visible = !p.player.active;
    if (p.player.active) this.playerFrame(now, began, realSeconds);
    else this.present(p.live.frame(now, p.pointer().at), began, now);
    if (this.playerWasActive !== p.player.active) p.playerChanged();
    this.playerWasActive = p.player.active;
  }

  // The bottom of the status box and legend as drawn, the most it has been at this stage size: a
  // line more (a challenge's goal, a lowered tempo) moves the ground at most once, never back and forth.
  private statusRoom(): number {
    const size = `${this.p.surf.width}x${this.p.surf.height}`;
    if (size !== this.statusAt.size) this.statusAt = { size, px: 0 };
    if (this.column) this.statusAt.px = Math.max(this.statusAt.px, this.column.offsetTop + this.column.offsetHeight);
    return this.statusAt.px;
  }

  // the guide, the banner and the notices stand over the square, where the performer looks
  private placeCards(): void {
    const sq = this.stage.square;
    const key = `${Math.round(sq.x)}|${Math.round(sq.size)}`;
    if (key === this.cardsAt) return;
    this.cardsAt = key;
    const area = this.p.canvas.parentElement!;
    area.style.setProperty('--focus-x', `${Math.round(sq.x + sq.size / 2)}px`);
    area.style.setProperty('--focus-left', `${Math.round(sq.x)}px`);
    area.style.setProperty('--focus-w', `${Math.round(Math.max(300, sq.size))}px`);
  }

  /** A live frame drawn, with its HUD, timeline and kept takes (the manual clock's frames come here too). */
  present(f: FrameData, began: number, now: number): void {
    const { p } = this;
    this.last = f;
    const touch = p.coach.touch();
    p.view.draw(f, this.stage, { type: p.pointer().type, held: p.held(), touch }, began);
    this.meter.add(f.tick.realSeconds, performance.now() - began);
    const display = p.session.settings.display;
    const ch = p.challenge();
    this.showHud(now, { hash: display.hash ? p.session.sim.stateHash() : null, failed: p.session.sim.failed(), error: p.session.error, auto: this.autoHud(f), replay: null, take: this.takeHud(), challenge: ch ? challengeLine(ch, touch) : null, touch });
    p.legend.update({
      visible: display.legend,
      ...drawnLegend(p.view.onScreen),
      alternate: p.view.altOnScreen.drawn.size > 0 ? (p.view.altMarker?.key ?? null) : null,
      auto: f.auto !== null,
      held: p.held() === null ? null : touch ? 'touch' : 'pickup',
    });
    const c = p.coach;
    c.card.show(c.active() ? c.guide.frame(p.session.stepper.performerInput(), p.held() === null, f.tick.realSeconds, touch) : null);
    p.timeline.update(p.session.timeline.state(), p.session.sim.dt, now);
    p.archive.update(p.session.timeline.takes.finished(), () => p.session.timeline.kept(), now);
  }

  /** A frame of the manual clock: its steps were taken by the test; the rest of the frame, as 1/60 s of wall time. */
  presentManual(): void {
    const t = performance.now();
    const f = this.p.live.frame(t, this.p.pointer().at);
    this.present({ ...f, tick: { ...f.tick, realSeconds: 1 / 60 } }, t, t);
  }

  /** The paper's budget and the predictions' freshness, for the HUD and state(). */
  predictionHud(): PredictionHud {
    const { session, predictions } = this.p;
    const pr = session.settings.predictions;
    const shown = this.p.view.onScreen.shown;
    const K = this.meter.fps > 0 ? 1 / this.meter.fps : 1 / 60;
    const R = session.paused ? 0 : session.runningTempo;
    const b = predictions.budget(K, R);
    return {
      // while the editor holds the Sim no predictions run: the HUD says they are off
      on: pr.on && !session.editing,
      pattern: predictions.pattern ?? pr.pattern,
      n: predictions.samples.length,
      l: pr.lookahead,
      workers: this.p.workers(),
      A: predictions.scheduler.cost.A,
      K,
      R,
      generationMs: b ? b.generationWall * 1000 : null,
      age: shown?.age ?? null,
      refreshFrames: predictions.refreshFrames,
      current: shown?.current ?? false,
    };
  }

  private autoHud(f: FrameData): AutoHud | null {
    const o = this.p.autopilot.objective(this.p.session.character);
    if (!o) return null;
    return { objective: o.id, label: o.label, axis: o.axis, u: f.auto?.u ?? null, v: f.auto?.v ?? null, saturated: f.auto?.saturated ?? false };
  }

  private takeHud(): string | null {
    const { session, live } = this.p;
    if (session.editing) return '✎ mapping editor · not recording';
    const r = session.timeline.state();
    const dt = session.sim.dt;
    const mark = (m: number | null) => (m === null ? '–' : (m * dt).toFixed(1));
    const marks = r.marks.in === null && r.marks.out === null ? '' : ` · in ${mark(r.marks.in)} out ${mark(r.marks.out)}`;
    const shown = live.ghost.shown();
    const g = shown ? ` · ghost ${session.timeline.takes.info(0).find((t) => t.id === shown.ghost.take)?.name ?? ''}` : '';
    return (r.scrub === null ? `● rec ${r.name} · ${session.sim.time().toFixed(2)} s${marks}` : `◀ ${r.name} at ${(r.scrub * dt).toFixed(2)} s${marks}`) + g;
  }

  // the player's frame: the replay on the stage; the live take waits where it was
  private playerFrame(now: number, began: number, realSeconds: number): void {
    const { p } = this;
    if (!this.playerWasActive) {
      p.onPlayer();
      // nothing computed for the live state is drawn over a replay, or after it
      p.live.invalidate();
      p.view.clear();
    }
    const display = p.session.settings.display;
    p.coach.card.show(null);
    p.player.frame(p.surf.ctx, p.surf.width, p.surf.height, realSeconds, display, this.stage);
    // a viewer of a link sees the performer's predictions: the same colours, the same words
    p.legend.update({ visible: display.legend, ...drawnLegend(p.player.onScreen()), alternate: null, auto: p.player.player?.auto ?? false, held: null });
    this.meter.add(realSeconds, performance.now() - began);
    const s = p.player.state();
    const replay = s ? { name: s.name, character: s.character, time: s.time, duration: s.duration, speed: s.speed, playing: s.playing } : null;
    this.showHud(now, { hash: display.hash && p.player.player ? p.player.player.sim.stateHash() : null, failed: false, error: null, auto: null, replay, take: null, challenge: null, touch: p.coach.touch() });
  }

  // the HUD's lines; the player and the live frame differ only in what `own` says
  private showHud(now: number, own: Pick<HudInfo, 'hash' | 'failed' | 'error' | 'auto' | 'replay' | 'take' | 'challenge' | 'touch'>): void {
    const { session, player, live } = this.p;
    this.p.hud.update(
      {
        visible: session.settings.display.hud,
        details: session.settings.display.details,
        fps: this.meter.fps,
        workMs: this.meter.workMs,
        time: session.sim.time(),
        tempo: session.tempo,
        runningTempo: player.active ? session.tempo : session.runningTempo,
        behind: live.adaptive.reason,
        character: session.character,
        mapping: session.sim.mapping(),
        mirror: session.sim.mirror(),
        paused: session.paused,
        predictions: this.predictionHud(),
        ...own,
      },
      now,
    );
  }
}

/** Draws `screen` every animation frame. A bug in drawing would repeat every frame: stop and say so once. */
export function runFrames(screen: Screen, fatal: (e: unknown) => void): void {
  const frame = (now: number) => {
    try {
      screen.frame(now);
      requestAnimationFrame(frame);
    } catch (e) {
      fatal(e);
      throw e;
    }
  };
  requestAnimationFrame(frame);
}
