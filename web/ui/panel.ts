// The settings panel (lil-gui). It edits the session through its commands and re-reads the
// session after every change, so keys and panel never disagree. Styles come from lil-gui's own
// stylesheet, imported as a file (no <style> injection: the site's CSP forbids inline styles).
import GUI, { type Controller } from 'lil-gui';
import 'lil-gui/dist/lil-gui.css';
import type { Session } from '../core/session';
import type { DisplaySettings } from '../core/preferences';
import { physicsLimits } from '../physics';
import { FIXED_SIZE_MAX, FIXED_SIZE_MIN, SPACING_MAX_PX, SPACING_MIN_PX, type PredictionSettings } from '../core/predictions/prediction-settings';
import { LOOKAHEAD_MAX_S, LOOKAHEAD_MIN_S, patternLabel, PATTERNS, type PatternName } from '../core/sampling';
import { TEMPO_MAX, TEMPO_MIN } from '../core/tempo';

/** Automatic control as the panel edits it (main.ts adapts the AutoPilot). */
export interface AutoChoice {
  /** the current character's objectives */
  objectives(): readonly { id: string; label: string }[];
  /** the objective on, or null */
  current(): string | null;
  choose(id: string | null): void;
}

/** The take: its name and marks, sharing, files and exports (main.ts does the work). */
export interface RecordingActions {
  /** the live take's name */
  name(): string;
  rename(name: string): void;
  markIn(): void;
  markOut(): void;
  clearMarks(): void;
  share(): void;
  download(): void;
  upload(): void;
  exportVideo(): void;
  exportCsv(): void;
  exportJson(): void;
}

/** The ghost of an earlier take (main.ts owns it). */
export interface GhostChoice {
  /** the takes that can be ghosted: the finished ones */
  takes(): readonly { id: number; label: string }[];
  /** the take shown as a ghost, or null */
  current(): number | null;
  choose(id: number | null): void;
}

export interface PanelActions {
  help(): void;
  /** opens or closes the mapping editor */
  editor(): void;
  auto: AutoChoice;
  recording: RecordingActions;
  ghost: GhostChoice;
}

const AUTO_OFF = 'off';
const GHOST_OFF = -1;

// "1 · squat" labels teach the number keys
const mappingOptions = (names: string[]) => Object.fromEntries(names.map((n, i) => [i < 9 ? `${i + 1} · ${n}` : n, n]));

const patternOptions = Object.fromEntries(PATTERNS.map((p) => [patternLabel(p), p]));

// the prediction settings under panel-unique names (display already has its own keys)
const predictionModel = (p: PredictionSettings) => ({
  predictionsOn: p.on,
  pattern: p.pattern,
  spacing: p.spacing,
  lookahead: p.lookahead,
  fixedSize: p.fixedSize,
  showFailed: p.showFailed,
  trails: p.trails,
  modePreviews: p.modePreviews,
});

// a panel control keeps focus after a click; give it back to the page so Space, Tab… perform
const release = () => {
  const el = document.activeElement;
  if (el instanceof HTMLElement && !(el instanceof HTMLInputElement && el.type === 'text')) el.blur();
};

export class Panel {
  readonly gui: GUI;
  private readonly session: Session;
  private readonly model;
  private readonly characterFolder: GUI;
  private mappingCtl: Controller;
  private mappingFor = '';
  private readonly autoFolder: GUI;
  private autoCtl: Controller;
  private autoFor = '';
  private readonly actions: PanelActions;
  private readonly galleryFolder: GUI;
  private readonly recordingFolder: GUI;
  private ghostCtl: Controller;
  private ghostFor = '';

  constructor(session: Session, actions: PanelActions, container?: HTMLElement) {
    this.session = session;
    this.actions = actions;
    const s = session.settings;
    this.model = {
      character: s.character,
      mapping: session.sim.mapping(),
      mirror: session.sim.mirror(),
      paused: session.paused,
      tempo: s.tempo,
      adaptiveTempo: s.adaptiveTempo,
      gainScale: s.gainScale,
      ...s.display,
      ...predictionModel(s.predictions),
      step: () => session.stepOnce(),
      reset: () => session.reset(),
      help: () => actions.help(),
      editor: () => actions.editor(),
      ghost: actions.ghost.current() ?? GHOST_OFF,
      auto: actions.auto.current() ?? AUTO_OFF,
      takeName: actions.recording.name(),
      // bound, not spread: the actions may be a class instance whose methods live on its prototype
      markIn: () => actions.recording.markIn(),
      markOut: () => actions.recording.markOut(),
      clearMarks: () => actions.recording.clearMarks(),
      share: () => actions.recording.share(),
      download: () => actions.recording.download(),
      upload: () => actions.recording.upload(),
      exportVideo: () => actions.recording.exportVideo(),
      exportCsv: () => actions.recording.exportCsv(),
      exportJson: () => actions.recording.exportJson(),
    };
    this.gui = new GUI({ title: 'Settings', injectStyles: false, container, width: 250 });
    this.characterFolder = this.gui.addFolder('Character');
    this.mappingCtl = this.addCharacter();
    this.addPerformance();
    this.addDisplay();
    this.addPredictions();
    this.autoFolder = this.gui.addFolder('Automatic control');
    this.autoCtl = this.addAuto();
    this.recordingFolder = this.gui.addFolder('Recording');
    this.ghostCtl = this.addRecording();
    this.galleryFolder = this.gui.addFolder('Gallery');
    this.gui.add(this.model, 'help').name('keyboard shortcuts (?)').onFinishChange(release);
    session.onChange(() => this.sync());
    session.preferences.onChange(() => this.sync());
  }

  private addCharacter(): Controller {
    const { session, model: m } = this;
    this.characterFolder.add(m, 'character', session.characters).onChange((v: string) => session.setCharacter(v)).onFinishChange(release);
    this.characterFolder.add(m, 'mirror').name('mirror legs (Tab)').onChange((v: boolean) => session.setMirror(v)).onFinishChange(release);
    this.characterFolder.add(m, 'editor').name('mapping editor (E)').onFinishChange(release);
    // last in its folder: options() rebuilds the controller at the end of its parent
    return this.addMapping();
  }

  private addPerformance(): void {
    const { session, model: m } = this;
    const perf = this.gui.addFolder('Performance');
    perf.add(m, 'paused').name('paused (Space)').onChange((v: boolean) => session.setPaused(v)).onFinishChange(release);
    perf.add(m, 'step').name('single step (.)').onFinishChange(release);
    perf.add(m, 'reset').name('reset (R)').onFinishChange(release);
    perf.add(m, 'tempo', TEMPO_MIN, TEMPO_MAX, 0.005).name('tempo ([ ])').decimals(3).onChange((v: number) => session.preferences.setTempo(v)).onFinishChange(release);
    perf.add(m, 'adaptiveTempo').name('adaptive tempo').onChange((v: boolean) => session.preferences.setAdaptiveTempo(v)).onFinishChange(release);
    perf.add(m, 'gainScale', physicsLimits().gainScaleMin, physicsLimits().gainScaleMax, 0.05).name('PD gain scale').onChange((v: number) => session.setGainScale(v)).onFinishChange(release);
  }

  private addDisplay(): void {
    const { session, model: m } = this;
    // closed by default: set once, rarely changed, and the panel is long
    const display = this.gui.addFolder('Display').close();
    const toggle = (key: keyof DisplaySettings, name: string) =>
      display.add(m, key).name(name).onChange((v: boolean) => session.preferences.setDisplay(key, v)).onFinishChange(release);
    toggle('wireframe', 'desired pose');
    toggle('inputSquare', 'input square');
    toggle('hud', 'HUD');
    toggle('hash', 'state hash');
  }

  private addPredictions(): void {
    const { session, model: m } = this;
    const pred = this.gui.addFolder('Predictions');
    pred.add(m, 'predictionsOn').name('predictions').onChange((v: boolean) => session.preferences.setPrediction('on', v)).onFinishChange(release);
    pred.add(m, 'pattern', patternOptions).name('pattern (P, ⇧P)').onChange((v: PatternName) => session.preferences.setPrediction('pattern', v)).onFinishChange(release);
    pred.add(m, 'spacing', SPACING_MIN_PX, SPACING_MAX_PX, 1).name('spacing px (- =)').onChange((v: number) => session.preferences.setPrediction('spacing', v)).onFinishChange(release);
    pred.add(m, 'lookahead', LOOKAHEAD_MIN_S, LOOKAHEAD_MAX_S, 0.01).name('look-ahead s (wheel)').decimals(2).onChange((v: number) => session.preferences.setPrediction('lookahead', v)).onFinishChange(release);
    pred.add(m, 'fixedSize', FIXED_SIZE_MIN, FIXED_SIZE_MAX, 1).name('fixed grid per side').onChange((v: number) => session.preferences.setPrediction('fixedSize', v)).onFinishChange(release);
    pred.add(m, 'showFailed').name('show failed faint').onChange((v: boolean) => session.preferences.setPrediction('showFailed', v)).onFinishChange(release);
    pred.add(m, 'trails').name('trails (strobe)').onChange((v: boolean) => session.preferences.setPrediction('trails', v)).onFinishChange(release);
    pred.add(m, 'modePreviews').name('mode-change previews').onChange((v: boolean) => session.preferences.setPrediction('modePreviews', v)).onFinishChange(release);
  }

  private addRecording(): Controller {
    const { actions, model: m } = this;
    const rec = this.recordingFolder;
    rec.add(m, 'takeName').name('take name').onFinishChange((v: string) => actions.recording.rename(v));
    rec.add(m, 'markIn').name('in mark here (I)').onFinishChange(release);
    rec.add(m, 'markOut').name('out mark here (O)').onFinishChange(release);
    rec.add(m, 'clearMarks').name('clear marks').onFinishChange(release);
    rec.add(m, 'share').name('share link (S)').onFinishChange(release);
    rec.add(m, 'download').name('download recording (.glimpse)').onFinishChange(release);
    rec.add(m, 'upload').name('open recording file…').onFinishChange(release);
    rec.add(m, 'exportVideo').name('export video (WebM)').onFinishChange(release);
    rec.add(m, 'exportCsv').name('export motion (CSV)').onFinishChange(release);
    rec.add(m, 'exportJson').name('export motion (JSON)').onFinishChange(release);
    // last in its folder: it is rebuilt whenever the takes change
    return this.addGhost();
  }

  // the dropdown is rebuilt when the character or its mapping list (saved custom ones) changes
  private mappingKey(): string {
    return `${this.session.character}|${this.session.sim.mappings().join('\u0000')}`;
  }

  private addMapping(): Controller {
    this.mappingFor = this.mappingKey();
    return this.characterFolder
      .add(this.model, 'mapping', mappingOptions(this.session.sim.mappings()))
      .onChange((v: string) => this.session.selectMapping(v))
      .onFinishChange(release);
  }

  // off, then the character's objectives ("balance — centre of mass over the feet")
  private addAuto(): Controller {
    this.autoFor = this.session.character;
    const options: Record<string, string> = { off: AUTO_OFF };
    for (const o of this.actions.auto.objectives()) options[`${o.id} — ${o.label}`] = o.id;
    this.model.auto = this.actions.auto.current() ?? AUTO_OFF;
    return this.autoFolder
      .add(this.model, 'auto', options)
      .name('objective (A)')
      .onChange((v: string) => this.actions.auto.choose(v === AUTO_OFF ? null : v))
      .onFinishChange(release);
  }

  private ghostKey(): string {
    return this.actions.ghost
      .takes()
      .map((t) => `${t.id}:${t.label}`)
      .join('\u0000');
  }

  // none, then every finished take ("take 3 (biped, 12.5 s)")
  private addGhost(): Controller {
    this.ghostFor = this.ghostKey();
    const options: Record<string, number> = { none: GHOST_OFF };
    for (const t of this.actions.ghost.takes()) options[t.label] = t.id;
    this.model.ghost = this.actions.ghost.current() ?? GHOST_OFF;
    return this.recordingFolder
      .add(this.model, 'ghost', options)
      .name('ghost of take (G)')
      .onChange((v: number) => this.actions.ghost.choose(v === GHOST_OFF ? null : v))
      .onFinishChange(release);
  }

  /** Lists the gallery's pieces, each a button that opens it in the player. */
  setGallery(entries: readonly { title: string; character: string }[], open: (index: number) => void): void {
    for (const c of [...this.galleryFolder.controllers]) c.destroy();
    entries.forEach((e, i) => {
      const o = { open: () => open(i) };
      this.galleryFolder.add(o, 'open').name(`${e.title} (${e.character})`).onFinishChange(release);
    });
  }

  /** Says in the gallery folder why it is empty. */
  galleryUnavailable(why: string): void {
    for (const c of [...this.galleryFolder.controllers]) c.destroy();
    const o = { why };
    this.galleryFolder.add(o, 'why').name('unavailable').disable();
  }

  /** Re-reads the session into the controls. */
  sync(): void {
    const s = this.session;
    Object.assign(this.model, {
      character: s.character,
      mapping: s.sim.mapping(),
      mirror: s.sim.mirror(),
      paused: s.paused,
      tempo: s.tempo,
      adaptiveTempo: s.settings.adaptiveTempo,
      gainScale: s.settings.gainScale,
      ...s.settings.display,
      ...predictionModel(s.settings.predictions),
    });
    if (this.mappingFor !== this.mappingKey()) {
      this.mappingCtl.destroy();
      this.mappingCtl = this.addMapping();
    }
    this.model.auto = this.actions.auto.current() ?? AUTO_OFF;
    this.model.takeName = this.actions.recording.name();
    if (this.autoFor !== s.character) {
      this.autoCtl.destroy();
      this.autoCtl = this.addAuto();
    }
    this.model.ghost = this.actions.ghost.current() ?? GHOST_OFF;
    if (this.ghostFor !== this.ghostKey()) {
      this.ghostCtl.destroy();
      this.ghostCtl = this.addGhost();
    }
    for (const c of this.gui.controllersRecursive()) c.updateDisplay();
  }
}
