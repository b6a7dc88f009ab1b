// The performer's status box (character and mapping, tempo and look-ahead, automatic control,
// the take being recorded; on request the budget figures and the state hash) and the banner
// (fallen, paused, simulation error; on a touch screen with the button that moves on, where a
// keyboard's performer has a key). Plain DOM text, updated a few times a second so the numbers
// are readable; state changes show at once.
import { formatTempo } from '../core/tempo';

/** The paper's budget (§3.4), measured live, and how fresh the drawn predictions are. */
export interface PredictionHud {
  on: boolean;
  pattern: string;
  /** samples per generation */
  n: number;
  /** look-ahead, simulated s */
  l: number;
  workers: number;
  /** wall s per simulated s, from the workers; null before the first rollout */
  A: number | null;
  /** measured frame period, wall s */
  K: number;
  /** tempo, simulated s per wall s */
  R: number;
  /** predicted wall ms per generation on the busiest worker, budget().generationWall */
  generationMs: number | null;
  /** frames the drawn set lags the current question */
  age: number | null;
  /** frames between refreshes, measured */
  refreshFrames: number | null;
  /** the drawn set answers exactly the current question (paused, pointer still): nothing to refresh */
  current: boolean;
}

export interface HudInfo {
  visible: boolean;
  /** the budget figures too */
  details: boolean;
  fps: number;
  workMs: number;
  time: number;
  /** the tempo chosen */
  tempo: number;
  /** the tempo the simulation runs at (below `tempo` while adaptive tempo holds it back) */
  runningTempo: number;
  /** what holds it back: the predictions, or automatic control's */
  behind: 'predictions' | 'control' | null;
  character: string;
  mapping: string;
  mirror: boolean;
  /** null hides the hash line */
  hash: string | null;
  paused: boolean;
  failed: boolean;
  error: string | null;
  predictions: PredictionHud;
  /** automatic control: null while off */
  auto: AutoHud | null;
  /** the player is showing a recording: the HUD describes the replay instead of the live screen */
  replay: ReplayHud | null;
  /** the live take: recording on, its time, marks; null hides the line */
  take: string | null;
  /** the challenge being attempted: its line (core/challenges/live-challenge.ts challengeLine); null hides it */
  challenge: { text: string; kind: 'run' | 'done' | 'fail' } | null;
  /** a finger performs: the banner offers its way on as a button instead of naming a key */
  touch: boolean;
}

/** What the banner says about the stage's state, and on a touch screen the button that moves on. */
export interface Banner {
  text: string;
  kind: '' | 'error' | 'failed' | 'paused';
  action: { label: string; command: 'reset' | 'pause' } | null;
}

export function bannerFor(info: Pick<HudInfo, 'error' | 'failed' | 'paused' | 'touch'>): Banner {
  const t = info.touch;
  if (info.error) return { text: t ? `Simulation error: ${info.error}` : `Simulation error: ${info.error} — press R to reset`, kind: 'error', action: t ? { label: 'Reset', command: 'reset' } : null };
  if (info.failed) return { text: t ? 'Fallen' : 'Fallen — press R to start again', kind: 'failed', action: t ? { label: 'Start again', command: 'reset' } : null };
  if (info.paused) return { text: t ? 'Paused; the predictions keep answering' : 'Paused — Space plays; the predictions keep answering', kind: 'paused', action: t ? { label: 'Play', command: 'pause' } : null };
  return { text: '', kind: '', action: null };
}

export interface ReplayHud {
  name: string;
  character: string;
  time: number;
  duration: number;
  speed: number;
  playing: boolean;
}

/** What the HUD says about automatic control while it is on. */
export interface AutoHud {
  objective: string;
  label: string;
  /** the chosen input, null while waiting for a set of the right pattern */
  u: number | null;
  v: number | null;
  axis: 'u' | 'v';
  saturated: boolean;
}

const REFRESH_MS = 250;

/** Predictions count as degraded when they refresh every 1.5 frames or less often. */
export const DEGRADED_REFRESH_FRAMES = 1.5;

/**
 * Measured, not predicted: the refresh period and the age the performer actually gets. A set that
 * answers the current question exactly (paused, pointer still) is never degraded, however long ago
 * the last refresh was measured.
 */
export function predictionsDegraded(p: PredictionHud): boolean {
  return p.on && !p.current && ((p.refreshFrames ?? 1) >= DEGRADED_REFRESH_FRAMES || (p.age ?? 0) > 2);
}

const plural = (n: number, one: string) => `${n} ${one}${n === 1 ? '' : 's'}`;

/** "tempo 1/3×", or while adaptive tempo holds it back "tempo 1/3 → 1/4 for the predictions". */
export function tempoText(info: Pick<HudInfo, 'tempo' | 'runningTempo' | 'behind'>): string {
  if (!(info.runningTempo < info.tempo)) return `tempo ${formatTempo(info.tempo)}`;
  const bare = (t: number) => formatTempo(t).replace('×', '');
  const why = info.behind === 'control' ? 'for automatic control' : 'for the predictions';
  return `tempo ${bare(info.tempo)} → ${bare(info.runningTempo)} ${why}`;
}

/** Real seconds after a start in which the budget figures settle: no freshness warning then. */
const WARM_UP_MS = 2500;

export class Hud {
  private readonly root: HTMLElement;
  private readonly banner: HTMLElement;
  private readonly lines: Record<'title' | 'challenge' | 'time' | 'auto' | 'take' | 'hash' | 'figures', HTMLElement>;
  private lastAt = -Infinity;
  private lastKey = '';
  private startedAt: number | null = null;

  private bannerKey = '';

  /** `act`: runs the banner button's command (the keys' own: R's reset, Space's pause) */
  constructor(root: HTMLElement, banner: HTMLElement, private readonly act: (command: 'reset' | 'pause') => void) {
    this.root = root;
    this.banner = banner;
    const line = (name: string) => {
      const el = document.createElement('div');
      el.className = `hud-${name}`;
      root.append(el);
      return el;
    };
    this.lines = { title: line('title'), challenge: line('challenge'), time: line('time'), auto: line('auto'), take: line('take'), hash: line('hash'), figures: line('figures') };
  }

  update(info: HudInfo, nowMs: number): void {
    const p = info.predictions;
    this.startedAt ??= nowMs;
    // what the performer just changed shows this frame; the running numbers only a few times a second
    const a = info.auto;
    const r = info.replay;
    const key = [info.visible, info.details, info.tempo, info.runningTempo, info.character, info.mapping, info.mirror, info.hash !== null, info.paused, info.failed, info.error, p.on, p.pattern, p.n, p.l, a?.objective, a?.saturated, a?.u === null, r?.name, r?.playing, r?.speed, info.take, info.challenge?.kind].join('|');
    if (key === this.lastKey && nowMs - this.lastAt < REFRESH_MS) return;
    this.lastKey = key;
    this.lastAt = nowMs;

    this.root.hidden = !info.visible;
    const { title, time, hash, figures } = this.lines;
    hash.hidden = info.hash === null;
    hash.textContent = info.hash === null ? '' : `hash ${info.hash}`;
    figures.hidden = !info.details;
    if (r) return this.showReplay(info, r);
    title.textContent = `${info.character} · ${info.mapping}${info.mirror ? ' · mirrored' : ''}`;
    time.textContent = `${tempoText(info)} · look-ahead ${p.on ? `${p.l.toFixed(2)} s` : 'off'}`;
    this.showAuto(info.auto);
    const ch = this.lines.challenge;
    ch.hidden = info.challenge === null;
    ch.textContent = info.challenge?.text ?? '';
    ch.className = `hud-challenge hud-challenge-${info.challenge?.kind ?? 'run'}`;
    this.lines.take.hidden = info.take === null;
    this.lines.take.textContent = info.take ?? '';
    this.lines.take.className = info.take?.startsWith('●') ? 'hud-take hud-rec' : 'hud-take';
    if (info.details) figures.textContent = this.figures(info, nowMs);
    this.showBanner(info);
  }

  // rebuilt only when it changes: a button replaced every frame would lose the finger's tap
  private showBanner(info: HudInfo): void {
    const b = bannerFor(info);
    const key = `${b.kind}|${b.text}|${b.action?.label ?? ''}`;
    if (key === this.bannerKey) return;
    this.bannerKey = key;
    this.banner.replaceChildren(b.text);
    if (b.action) {
      const { command } = b.action;
      const button = document.createElement('button');
      button.type = 'button';
      button.className = 'banner-action';
      button.textContent = b.action.label;
      button.addEventListener('click', () => this.act(command));
      this.banner.append(' ', button);
    }
    this.banner.hidden = b.text === '';
    this.banner.dataset.kind = b.kind;
  }

  // a replay: what is playing and where; the live screen's lines and banner are not about it
  private showReplay(info: HudInfo, r: ReplayHud): void {
    const { title, time, auto, take, figures, challenge } = this.lines;
    auto.hidden = take.hidden = challenge.hidden = true;
    title.textContent = `replay · ${r.name || 'untitled'} · ${r.character}`;
    time.textContent = `t ${r.time.toFixed(2)} / ${r.duration.toFixed(2)} s · ${r.playing ? 'playing' : 'paused'} at ${r.speed}×`;
    if (info.details) figures.textContent = `${info.fps.toFixed(0)} fps · frame ${info.workMs.toFixed(1)} ms`;
    this.banner.replaceChildren();
    this.bannerKey = '';
    this.banner.hidden = true;
    this.banner.dataset.kind = '';
  }

  private showAuto(a: AutoHud | null): void {
    const el = this.lines.auto;
    el.hidden = a === null;
    if (!a) return;
    const at = a.axis === 'u' ? a.u : a.v;
    const value = at === null ? 'waiting for predictions' : a.saturated ? `${a.axis} ${at.toFixed(2)} · saturated` : `${a.axis} ${at.toFixed(2)}`;
    el.textContent = `auto ${a.objective} (${a.label}) · ${value}`;
    el.classList.toggle('hud-warn', a.saturated);
  }

  // the budget behind the predictions (paper §3.4), for whoever asks for it
  private figures(info: HudInfo, nowMs: number): string {
    const p = info.predictions;
    const lines = [`${info.fps.toFixed(0)} fps · frame ${info.workMs.toFixed(1)} ms · t ${info.time.toFixed(2)} s`];
    if (!p.on) return [...lines, 'predictions off'].join('\n');
    lines.push(`predict ${p.pattern} ×${p.n} · l ${p.l.toFixed(2)} s · ${plural(p.workers, 'worker')}`);
    const A = p.A === null ? 'A –' : `A ${p.A.toPrecision(2)}`;
    const gen = p.generationMs === null ? '' : ` · gen ${p.generationMs.toFixed(1)} ms`;
    lines.push(`${A} · K ${(p.K * 1000).toFixed(1)} ms · R ${formatTempo(p.R)}${gen}`);
    const age = p.age === null ? 'age –' : `age ${plural(p.age, 'frame')}`;
    const every = Math.max(1, Math.round(p.refreshFrames ?? 1));
    // the degradation policy made visible, once the first seconds' figures have settled
    const degraded = predictionsDegraded(p) && nowMs - (this.startedAt ?? nowMs) > WARM_UP_MS;
    lines.push(degraded ? `refresh every ${plural(every, 'frame')} · ${age}` : age);
    this.lines.figures.classList.toggle('hud-warn', degraded);
    return lines.join('\n');
  }
}
