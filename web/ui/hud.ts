// The heads-up display (fps, frame time, simulated time, tempo, optional state hash) and the
// status banner (paused, fallen, simulation error). Plain DOM text, updated a few times a second
// so the numbers are readable; state changes show at once.
import { formatTempo } from '../core/tempo';

export interface HudInfo {
  visible: boolean;
  fps: number;
  workMs: number;
  time: number;
  tempo: number;
  character: string;
  mapping: string;
  mirror: boolean;
  /** null hides the hash line */
  hash: string | null;
  paused: boolean;
  failed: boolean;
  error: string | null;
}

const REFRESH_MS = 250;

export class Hud {
  private readonly root: HTMLElement;
  private readonly banner: HTMLElement;
  private readonly lines: Record<'title' | 'rate' | 'time' | 'hash', HTMLElement>;
  private lastAt = -Infinity;
  private lastKey = '';

  constructor(root: HTMLElement, banner: HTMLElement) {
    this.root = root;
    this.banner = banner;
    const line = (name: string) => {
      const el = document.createElement('div');
      el.className = `hud-${name}`;
      root.append(el);
      return el;
    };
    this.lines = { title: line('title'), rate: line('rate'), time: line('time'), hash: line('hash') };
  }

  update(info: HudInfo, nowMs: number): void {
    // what the performer just changed shows this frame; the running numbers only a few times a second
    const key = [info.visible, info.tempo, info.character, info.mapping, info.mirror, info.hash !== null, info.paused, info.failed, info.error].join('|');
    if (key === this.lastKey && nowMs - this.lastAt < REFRESH_MS) return;
    this.lastKey = key;
    this.lastAt = nowMs;

    this.root.hidden = !info.visible;
    this.lines.title.textContent = `${info.character} · ${info.mapping}${info.mirror ? ' · mirrored' : ''}`;
    this.lines.rate.textContent = `${info.fps.toFixed(0)} fps · frame ${info.workMs.toFixed(1)} ms`;
    this.lines.time.textContent = `t ${info.time.toFixed(2)} s · tempo ${formatTempo(info.tempo)}`;
    this.lines.hash.hidden = info.hash === null;
    this.lines.hash.textContent = info.hash === null ? '' : `hash ${info.hash}`;

    let text = '';
    let kind = '';
    if (info.error) {
      text = `Simulation error: ${info.error} — press R to reset`;
      kind = 'error';
    } else if (info.paused) {
      text = 'Paused — Space resumes, . steps';
      kind = 'paused';
    } else if (info.failed) {
      text = 'Fallen — press R to reset';
      kind = 'failed';
    }
    this.banner.textContent = text;
    this.banner.hidden = text === '';
    this.banner.dataset.kind = kind;
  }
}
