// Composition root: load the physics once, then wire pointer and keys → session → presenter.
import { CameraRig, framePpm, GROUND_AT } from './core/camera';
import { inputSquare, pointToInput, type Square } from './core/input';
import { FrameMeter } from './core/loop';
import { Session } from './core/session';
import { simPhysics } from './core/sim-physics';
import { loadSettings, saveSettings, type KeyValueStore } from './core/settings';
import { compilePhysics, initPhysics } from './physics';
import { installHandle } from './ui/automation';
import { fit, surface } from './ui/canvas';
import { Help } from './ui/help';
import { Hud } from './ui/hud';
import { bindKeys, type Action } from './ui/keys';
import { Panel } from './ui/panel';
import { trackPointer } from './ui/pointer';
import { drawScene } from './ui/presenter';
import './ui/style.css';

let compiled: WebAssembly.Module | null = null;

/** The compiled physics module, for the prediction workers (they receive it by postMessage). */
export function physicsModule(): WebAssembly.Module | null {
  return compiled;
}

const byId = <T extends HTMLElement>(id: string) => {
  const el = document.getElementById(id);
  if (!el) throw new Error(`index.html lacks #${id}`);
  return el as T;
};

// touching localStorage throws in some sandboxed and privacy modes: then settings just don't persist
function storage(): KeyValueStore | null {
  try {
    return window.localStorage;
  } catch {
    return null;
  }
}

function showFatal(e: unknown): void {
  const el = document.getElementById('fatal');
  if (el) {
    el.textContent = `Glimpse could not start: ${e instanceof Error ? e.message : String(e)}`;
    el.hidden = false;
  }
}

async function start(): Promise<void> {
  compiled = await compilePhysics();
  await initPhysics(compiled);
  const store = storage();
  const session = new Session(simPhysics, loadSettings(store));
  session.onChange(() => saveSettings(store, session.settings));

  const canvas = byId<HTMLCanvasElement>('stage');
  const surf = surface(canvas);
  const hud = new Hud(byId('hud'), byId('banner'));
  const help = new Help(byId('help'));
  byId('help-button').addEventListener('click', (e) => {
    help.toggle();
    (e.currentTarget as HTMLElement).blur();
  });
  new Panel(session, { help: () => help.toggle() });

  let square: Square = inputSquare(window.innerWidth, window.innerHeight);
  trackPointer(canvas, (x, y) => {
    const i = pointToInput(x, y, square);
    session.setInput(i.u, i.v);
  });

  const run = (a: Action) => {
    switch (a.type) {
      case 'pause': return session.togglePause();
      case 'reset': return session.reset();
      case 'tempoDown': return session.tempoDown();
      case 'tempoUp': return session.tempoUp();
      case 'character': return session.nextCharacter();
      case 'mapping': return void session.selectMapping(a.index);
      case 'mirror': return session.toggleMirror();
      case 'step': return session.stepOnce();
      case 'help': return help.toggle();
      case 'escape': return help.close();
    }
  };
  bindKeys(window, run);

  installHandle(() => ({ ...session.state(), inputSquare: { ...square }, help: help.open }));

  const rig = new CameraRig();
  const meter = new FrameMeter();
  const frame = (now: number) => {
    try {
      const began = performance.now();
      const tick = session.frame(now);
      fit(canvas, surf);
      square = inputSquare(surf.width, surf.height);
      const { poses, target, com } = session.poses();
      const display = session.settings.display;
      const camera = {
        x: rig.update(session.generation, com[0], tick.realSeconds),
        ppm: framePpm(session.standingExtent, surf.height),
        groundY: surf.height * GROUND_AT,
        width: surf.width,
      };
      drawScene(surf.ctx, {
        width: surf.width,
        height: surf.height,
        camera,
        drawing: session.drawing,
        poses,
        target: display.wireframe ? target : null,
        inputSquare: display.inputSquare ? square : null,
        input: session.input(),
      });
      meter.add(tick.realSeconds, performance.now() - began);
      hud.update(
        {
          visible: display.hud,
          fps: meter.fps,
          workMs: meter.workMs,
          time: session.time(),
          tempo: session.tempo,
          character: session.character,
          mapping: session.mapping,
          mirror: session.mirror,
          hash: display.hash ? session.hash() : null,
          paused: session.paused,
          failed: session.failed(),
          error: session.error,
        },
        now,
      );
      requestAnimationFrame(frame);
    } catch (e) {
      // a bug in drawing would repeat every frame: stop and say so once
      showFatal(e);
      throw e;
    }
  };
  requestAnimationFrame(frame);
}

start().catch(showFatal);
