// What loads before the page is built: the physics, the performer's stored things, the session
// and the rollout workers. main.ts builds the page on them.
import { CharacterCatalog } from './core/characters';
import { CustomMappings } from './core/mapping/store';
import { loadSettings, Preferences, saveSettings } from './core/preferences';
import { PoolLanes } from './core/predictions/pool-lanes';
import { PredictionDriver } from './core/predictions/prediction-driver';
import { Session } from './core/session';
import { simPhysics } from './core/sim-physics';
import { loadTakes } from './core/takes/take-archive';
import { TrackedWorkers } from './debug/tracked-workers';
import { initPhysics } from './physics';
import { restoreCharacterFiles } from './core/character-files';
import { messageOf } from './core/text';
import { storage } from './ui/page';
import { poolSize, RolloutPool } from './workers/pool';

/** What every part reads: the physics' catalog, the performer's stored things and the session. */
export async function loadSession(compiled: WebAssembly.Module) {
  await initPhysics(compiled);
  const store = storage();
  // characters opened from files before, then those the kept takes carry
  const fileProblems = restoreCharacterFiles(store, simPhysics);
  const catalog = new CharacterCatalog((c) => simPhysics.characterSpec(c));
  // the performer's own mappings: every main Sim gets them after its built-in ones (on 1–9, in every take)
  const mappings = new CustomMappings(store, (c) => catalog.get(c).json);
  const kept = await loadTakes(store, simPhysics.characters());
  kept.problems.unshift(...fileProblems, ...adoptCarried(kept.takes));
  const preferences = new Preferences(loadSettings(store));
  preferences.onChange(() => saveSettings(store, preferences.settings));
  const session = new Session(simPhysics, preferences, {
    takes: kept.takes,
    catalog,
    customMappings: (sim) => new Map(mappings.applyTo(sim).map((n) => [n, mappings.json(sim.character, n)!])),
  });
  return { store, catalog, mappings, kept, preferences, session };
}

/** Registers the characters from files that kept takes carry; a sentence for each that could not be. */
function adoptCarried(takes: readonly { character: string; recording: { characterJson?: string } }[]): string[] {
  const problems: string[] = [];
  for (const t of takes) {
    if (t.recording.characterJson === undefined) continue;
    try {
      simPhysics.adopt(t.character, t.recording.characterJson);
    } catch (e) {
      problems.push(`A kept take’s character “${t.character}”: ${messageOf(e)}`);
    }
  }
  return problems;
}

/** The workers get the module compiled once; the previews run on a pool of their own, resting
 * longer when over budget so they never starve the ordinary set. The player's predictions share
 * the ordinary pool: the live screen asks nothing while a recording plays. */
export function startWorkers(compiled: WebAssembly.Module) {
  const workers = new TrackedWorkers();
  // a character opened from a file goes to the workers with every request for it
  const characterJson = (c: string) => simPhysics.fileJson(c);
  const pool = new RolloutPool({ size: poolSize(navigator.hardwareConcurrency), module: compiled, createWorker: workers.create, characterJson });
  const lanes = new PoolLanes(pool);
  const predictions = new PredictionDriver(lanes.lane());
  const alternates = new PredictionDriver(new RolloutPool({ size: 1, module: compiled, createWorker: new TrackedWorkers().create, characterJson }), { rest: 2 });
  const replays = new PredictionDriver(lanes.lane());
  return { workers, pool, predictions, alternates, replays };
}
