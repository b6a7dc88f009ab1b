// The settings panel: what a performer needs first (character, mapping, pause, reset, tempo,
// look-ahead, predictions, automatic control, share) always in view, the rest in folded
// sections. It edits the session through its commands and re-reads the session after every
// change, so keys and panel never disagree; every control says in plain words what it does. In
// the player it shows only what applies to playing a recording.
import type { Session } from '../core/session';
import type { DisplaySettings } from '../core/preferences';
import { physicsLimits } from '../physics';
import { FIXED_SIZE_MAX, FIXED_SIZE_MIN, SPACING_MAX_PX, SPACING_MIN_PX, SPACING_STEP_PX, WARN_WITHIN_CHOICES } from '../core/predictions/prediction-settings';
import { LOOKAHEAD_MAX_S, LOOKAHEAD_MIN_S, LOOKAHEAD_STEP_S, patternLabel, PATTERNS, type PatternName } from '../core/sampling';
import { formatTempo, TEMPO_STOPS } from '../core/tempo';
import { ControlKit, el, setOptions, type Tooltip } from './controls';

/** Automatic control as the panel edits it (main.ts adapts the AutoPilot). */
export interface AutoChoice {
  /** the current character's objectives */
  objectives(): readonly { id: string; label: string }[];
  /** the objective on, or null */
  current(): string | null;
  choose(id: string | null): void;
  /** the pattern it samples with while on (it overrides the performer's), null while off */
  pattern(): PatternName | null;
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

/** The challenges (core/challenges/live-challenge.ts owns them). */
export interface ChallengeChoice {
  list(): readonly { id: string; title: string; character: string; goal: string }[];
  /** the challenge taken up, or null */
  current(): string | null;
  choose(id: string | null): void;
  /** the best time kept for it, s */
  best(id: string): number | null;
}

export interface PanelActions {
  help(): void;
  /** opens or closes the mapping editor */
  editor(): void;
  /** the first-minute guide, from its first step */
  coach(): void;
  auto: AutoChoice;
  recording: RecordingActions;
  ghost: GhostChoice;
  challenge: ChallengeChoice;
  /** the study designer: make a study, run it, see results */
  study(): void;
  /** opens a character file of the performer's own */
  characterFile(): void;
  /** the worlds there are to perform in (physics-wasm/worlds), flat first */
  worlds(): readonly string[];
  /** the player is showing a recording: the panel shows what applies to it */
  player: { readonly active: boolean; close(): void; share(): void; download(): void };
}

const OFF = 'off';
const GHOST_OFF = '-1';
const range = (lo: number, hi: number, step: number) => Array.from({ length: Math.round((hi - lo) / step) + 1 }, (_, i) => Math.round((lo + i * step) * 1e6) / 1e6);
// read when the panel is built: the limits come from the physics, loaded by then
const gainStops = () => range(physicsLimits().gainScaleMin, physicsLimits().gainScaleMax, 0.05);

export class Panel {
  private readonly session: Session;
  private readonly actions: PanelActions;
  private readonly kit: ControlKit;
  private readonly live: HTMLElement;
  private readonly playing: HTMLElement;
  private readonly c: ReturnType<Panel['build']>;
  private readonly ch: ReturnType<Panel['buildChallenges']>;
  private readonly gallery: HTMLElement;

  constructor(session: Session, actions: PanelActions, private readonly root: HTMLElement, tips: Tooltip) {
    this.session = session;
    this.actions = actions;
    this.kit = new ControlKit(tips);
    root.classList.add('panel');
    this.playing = el('div', 'pn-part');
    this.live = el('div', 'pn-part');
    const shared = el('div', 'pn-part');
    root.append(this.playing, this.live, shared);
    this.ch = this.buildChallenges();
    this.c = this.build(shared);
    this.gallery = this.kit.section(shared, 'Gallery of performances');
    session.onChange(() => this.sync());
    session.preferences.onChange(() => this.sync());
    this.sync();
  }

  private build(shared: HTMLElement) {
    const { kit, session, actions } = this;
    const prefs = session.preferences;
    const essentials = el('div', 'pn-essentials');
    this.live.append(essentials);
    const character = kit.select(essentials, 'Character', 'Who you perform with. C switches to the next one.', (v) => session.setCharacter(v), 'C');
    const mapping = kit.select(essentials, 'Mapping', 'How the pointer in the square becomes a pose: each mapping is a different set of key poses. Keys 1–9 choose one.', (v) => session.selectMapping(v), '1–9');
    const buttons = el('div', 'pn-buttons');
    essentials.append(buttons);
    const pause = kit.button(buttons, 'Pause', 'Freeze the character. The predictions keep answering, so you can look ahead from a still moment.', () => session.togglePause(), 'Space');
    kit.button(buttons, 'Reset', 'Start again from the standing pose. A take with something in it is kept in the take list.', () => session.reset(), 'R');
    const mirror = kit.button(buttons, 'Mirror', 'Swap left and right legs (the Cossack switch). Only mappings with a left and a right side have it.', () => session.toggleMirror(), 'Tab');
    const tempo = kit.stops(essentials, 'Tempo', 'How fast the world runs: 1/3× gives you three times longer to react than real time. [ and ] step it.', TEMPO_STOPS, formatTempo, (v) => prefs.setTempo(v), '[ ]');
    const lookahead = kit.stops(essentials, 'Look-ahead', 'How far into the future the small figures show: longer sees further, shorter is more precise. The mouse wheel sets it too.', range(LOOKAHEAD_MIN_S, LOOKAHEAD_MAX_S, LOOKAHEAD_STEP_S), (v) => `${v.toFixed(2)} s`, (v) => prefs.setPrediction('lookahead', v), 'wheel');
    const predictionsOn = kit.check(essentials, 'Show predictions', 'The small figures around the input: each shows the pose you reach if you move there and hold.', (on) => prefs.setPrediction('on', on));
    const auto = kit.select(essentials, 'Automatic control', 'Let the computer steer one direction of the square to keep something true (balance, say) while you steer the other. The red dot is its choice.', (v) => actions.auto.choose(v === OFF ? null : v), 'A', true);
    const share = el('div', 'pn-buttons');
    essentials.append(share);
    kit.button(share, 'Share link', 'Copy a link that replays this take exactly, from its in mark to its out mark.', () => actions.recording.share(), 'S');
    kit.button(share, 'Help', 'How to perform, and every key.', () => actions.help(), '?');

    const pred = kit.section(this.live, 'Predictions');
    const pattern = kit.select(pred, 'Sample pattern', 'Where around the input the futures are tried: a cross of five by default. P steps through them.', (v: PatternName) => prefs.setPrediction('pattern', v), 'P', true);
    const spacing = kit.stops(pred, 'Spacing', 'How far apart the tried inputs are, in screen pixels. - and = change it.', range(SPACING_MIN_PX, SPACING_MAX_PX, SPACING_STEP_PX), (v) => `${v} px`, (v) => prefs.setPrediction('spacing', v), '- =');
    const fixedSize = kit.stops(pred, 'Fixed grid size', 'Points per side of the fixed grid pattern (it covers the whole square, whatever the pointer does).', range(FIXED_SIZE_MIN, FIXED_SIZE_MAX, 1), (v) => `${v} × ${v}`, (v) => prefs.setPrediction('fixedSize', v));
    const warnWithin = kit.stops(pred, 'Warn of falls within', 'Each future is also followed past the look-ahead to this time: a figure that falls by then is drawn amber, "about to fall". Off: only falls within the look-ahead count.', [...WARN_WITHIN_CHOICES], (v) => (v === 0 ? 'off' : `${v} s`), (v) => prefs.setPrediction('warnWithin', v));
    const motionCue = kit.check(pred, 'Motion arrows', 'An arrow on each small figure from its centre of mass: where it is heading, and how fast, at the moment shown.', (on) => prefs.setPrediction('motionCue', on));
    const showFailed = kit.check(pred, 'Show falls faintly', 'Futures in which the character falls within the look-ahead are hidden, a red ✕ left where they were; this draws them faint red instead.', (on) => prefs.setPrediction('showFailed', on));
    const trails = kit.check(pred, 'Trails', 'Each small figure also shows a few poses on its way there.', (on) => prefs.setPrediction('trails', on));
    const modePreviews = kit.check(pred, 'Mirror previews', 'Violet figures beside the others show what pressing Tab (or another mapping) now would give.', (on) => prefs.setPrediction('modePreviews', on));

    const take = kit.section(this.live, 'Take');
    const takeName = kit.text(take, 'Name', 'What this take is called in the take list and in a shared link.', (v) => actions.recording.rename(v));
    const marks = el('div', 'pn-buttons');
    take.append(marks);
    kit.button(marks, 'In here', 'A shared link starts here.', () => actions.recording.markIn(), 'I');
    kit.button(marks, 'Out here', 'A shared link ends here.', () => actions.recording.markOut(), 'O');
    kit.button(marks, 'Clear marks', 'Share the whole take again.', () => actions.recording.clearMarks());
    const ghost = kit.select(take, 'Ghost', 'An earlier take drawn faintly in step with this one, to perform against. G turns the last one on or off.', (v) => actions.ghost.choose(v === GHOST_OFF ? null : Number(v)), 'G', true);
    const files = el('div', 'pn-buttons');
    take.append(files);
    kit.button(files, 'Save file', 'Download this take as a .glimpse file; open it here later, on any machine.', () => actions.recording.download());
    kit.button(files, 'Open file…', 'Play a .glimpse file in the player.', () => actions.recording.upload());
    kit.button(files, 'Video', 'Export the take as a WebM video.', () => actions.recording.exportVideo());
    kit.button(files, 'Motion CSV', 'Export every link’s position and angle per step, for other tools.', () => actions.recording.exportCsv());
    kit.button(files, 'Motion JSON', 'The same motion data as JSON.', () => actions.recording.exportJson());

    const more = kit.section(this.live, 'More');
    const stiffness = kit.stops(more, 'Stiffness', 'How strongly every joint pulls towards its pose: softer is floppier, stiffer snappier.', gainStops(), (v) => `${v.toFixed(2)}×`, (v) => session.setGainScale(v));
    const world = kit.select(more, 'World', 'What the character stands on: the flat ground, or terrain (steps, a box, ramps and a gap). A challenge chooses its own.', (v) => session.chooseWorld(v));
    const adaptive = kit.check(more, 'Slow down to keep up', 'When the predictions cannot keep pace on this computer, the world runs slower instead of showing stale futures.', (on) => prefs.setAdaptiveTempo(on));
    const moreButtons = el('div', 'pn-buttons');
    more.append(moreButtons);
    kit.button(moreButtons, 'Step', 'One step of 1/60 s while paused.', () => session.stepOnce(), '.');
    kit.button(moreButtons, 'Mapping editor', 'Make your own mapping: pose the character at each corner of the square.', () => actions.editor(), 'E');
    kit.button(moreButtons, 'Character file…', 'Perform with a character of your own: a JSON file in Glimpse’s character format (links, joints, gains, contact points, mappings). It joins the character list, and every take of it carries it in its link.', () => actions.characterFile());
    kit.button(moreButtons, 'Guide again', 'Show the first-minute guide again.', () => actions.coach());
    kit.button(moreButtons, 'Study…', 'Run a user study: choose challenges and conditions (predictions off and on, say), share the design as a link, collect every attempt and plot the results. Nothing leaves the browser unless you download it.', () => actions.study());

    const playerPart = el('div', 'pn-essentials');
    this.playing.append(playerPart);
    const playerButtons = el('div', 'pn-buttons');
    playerPart.append(playerButtons);
    kit.button(playerButtons, 'Back to performing', 'Leave the player; your own take is where you left it.', () => actions.player.close(), 'Esc');
    kit.button(playerButtons, 'Share link', 'Copy the link to this recording.', () => actions.player.share(), 'S');
    kit.button(playerButtons, 'Save file', 'Download this recording as a .glimpse file.', () => actions.player.download());

    const display = kit.section(shared, 'Display');
    const toggle = (key: keyof DisplaySettings, name: string, tip: string) => kit.check(display, name, tip, (on) => prefs.setDisplay(key, on));
    const checks = {
      wireframe: toggle('wireframe', 'Desired pose', 'The pose the mapping asks for, drawn as a blue outline over the character.'),
      inputSquare: toggle('inputSquare', 'Input square', 'The square’s outline and its edge labels.'),
      keyPoses: toggle('keyPoses', 'Key poses on the square', 'The mapping’s key poses drawn faintly where they are on the square.'),
      legend: toggle('legend', 'Colour legend', 'What the small figures’ colours mean, under the status box.'),
      hud: toggle('hud', 'Status box', 'Character, mapping, tempo, look-ahead and recording, top left.'),
      details: toggle('details', 'Performance figures', 'Frame rate and what the predictions cost, in the status box.'),
      hash: toggle('hash', 'State hash', 'A fingerprint of the exact simulation state, to check that a replay matches.'),
    };
    return { character, mapping, pause, mirror, tempo, lookahead, predictionsOn, auto, pattern, spacing, fixedSize, warnWithin, motionCue, showFailed, trails, modePreviews, takeName, ghost, stiffness, world, adaptive, checks };
  }

  // goals to beat: a challenge is chosen here; R is another attempt
  private buildChallenges() {
    const { kit, actions } = this;
    const section = kit.section(this.live, 'Challenges');
    const pick = kit.select(section, 'Challenge', 'A goal to beat with one of the characters, against the clock. Choosing one starts an attempt; R starts the next. A link to a completed attempt proves it: whoever opens it sees the replay judged again.', (v) => actions.challenge.choose(v === OFF ? null : v), 'R again', true);
    const goal = el('p', 'pn-note');
    section.append(goal);
    return { section, pick, goal };
  }

  private syncChallenges(): void {
    const { pick, goal } = this.ch;
    const ch = this.actions.challenge;
    const current = ch.current();
    const best = (id: string) => {
      const b = ch.best(id);
      return b === null ? '' : ` · best ${b.toFixed(2)} s`;
    };
    setOptions(pick, [{ value: OFF, label: 'none: free performance' }, ...ch.list().map((c) => ({ value: c.id, label: `${c.title} (${c.character})${best(c.id)}` }))], current ?? OFF);
    const info = ch.list().find((c) => c.id === current);
    goal.textContent = info ? info.goal : 'Eight goals across the three characters, each judged from the simulation itself.';
  }

  /** Lists the gallery's pieces, each a button that opens it in the player. */
  setGallery(entries: readonly { title: string; character: string }[], open: (index: number) => void): void {
    this.gallery.replaceChildren();
    const list = el('div', 'pn-list');
    this.gallery.append(list);
    entries.forEach((e, i) => this.kit.button(list, `${e.title} (${e.character})`, `Play “${e.title}” in the player, exactly as it was performed.`, () => open(i)));
  }

  /** Says in the gallery section why it is empty. */
  galleryUnavailable(why: string): void {
    const p = el('p', 'pn-note');
    p.textContent = `The gallery is unavailable: ${why}`;
    this.gallery.replaceChildren(p);
  }

  /** Re-reads the session into the controls. */
  sync(): void {
    const { session: s, actions, c } = this;
    const player = actions.player.active;
    this.live.hidden = player;
    this.playing.hidden = !player;
    this.root.dataset.mode = player ? 'player' : 'live';
    const set = s.settings;
    setOptions(c.character, s.characters.map((n) => ({ value: n, label: n })), s.character);
    setOptions(c.world, actions.worlds().map((w) => ({ value: w, label: w === 'flat' ? 'flat ground' : w })), s.world);
    // "1 · squat": the label teaches the number keys
    setOptions(c.mapping, s.sim.mappings().map((n, i) => ({ value: n, label: i < 9 ? `${i + 1} · ${n}` : n })), s.sim.mapping());
    c.pause.firstChild!.textContent = s.paused ? 'Play' : 'Pause';
    c.pause.setAttribute('aria-pressed', String(s.paused));
    const mirrors = s.catalog.get(s.character).mirrored.has(s.sim.mapping());
    c.mirror.disabled = !mirrors || s.editing;
    c.mirror.setAttribute('aria-pressed', String(s.sim.mirror()));
    c.tempo.set(s.tempo);
    c.lookahead.set(set.predictions.lookahead);
    c.predictionsOn.checked = set.predictions.on;
    setOptions(c.auto, [{ value: OFF, label: 'off' }, ...actions.auto.objectives().map((o) => ({ value: o.id, label: o.label }))], actions.auto.current() ?? OFF);
    // while automatic control is on it samples along its own axis: say so instead of showing a pattern it is not using
    const forced = actions.auto.pattern();
    setOptions(c.pattern, PATTERNS.map((p) => ({ value: p, label: forced === p ? `${patternLabel(p)} (automatic control)` : patternLabel(p) })), forced ?? set.predictions.pattern);
    c.pattern.disabled = forced !== null;
    c.spacing.set(set.predictions.spacing);
    c.fixedSize.set(set.predictions.fixedSize);
    c.fixedSize.input.closest('.pn-row')!.toggleAttribute('hidden', set.predictions.pattern !== 'fixed');
    c.warnWithin.set(set.predictions.warnWithin);
    c.motionCue.checked = set.predictions.motionCue;
    c.showFailed.checked = set.predictions.showFailed;
    c.trails.checked = set.predictions.trails;
    c.modePreviews.checked = set.predictions.modePreviews;
    if (document.activeElement !== c.takeName) c.takeName.value = actions.recording.name();
    setOptions(c.ghost, [{ value: GHOST_OFF, label: 'none' }, ...actions.ghost.takes().map((t) => ({ value: String(t.id), label: t.label }))], String(actions.ghost.current() ?? GHOST_OFF));
    c.stiffness.set(set.gainScale);
    c.adaptive.checked = set.adaptiveTempo;
    for (const [key, box] of Object.entries(c.checks)) box.checked = set.display[key as keyof DisplaySettings];
    c.checks.details.disabled = !set.display.hud;
    this.syncChallenges();
  }
}
