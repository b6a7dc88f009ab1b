// node bench/recording-bench.mjs: the recording core, one JSON line per measurement.
//   url      fragment bytes of a 60 s mouse performance (input on every 60 Hz frame), target ≤ 8192
//   record   Recorder cost per frame while performing (quantise, compare, append), physics excluded
//   encode   toFragment of the 60 s recording (serialise, deflate, base64url), and per frame
//   decode   fromFragment of it; replay: the 60 s replay in wasm
// The TypeScript is loaded through Vite's SSR module loader, so nothing is built first.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import os from 'node:os';
import { createServer } from 'vite';

const root = fileURLToPath(new URL('..', import.meta.url));
const server = await createServer({
  configFile: false,
  root,
  logLevel: 'error',
  appType: 'custom',
  server: { middlewareMode: true, hmr: false, ws: false },
  optimizeDeps: { noDiscovery: true, include: [] },
});
try {
  const physics = await server.ssrLoadModule('/web/physics.ts');
  const rec = await server.ssrLoadModule('/web/core/recording/index.ts');
  const random = await server.ssrLoadModule('/web/core/recording/random.ts');
  await physics.initPhysics(readFileSync(new URL('../physics-wasm/pkg/physics_wasm_bg.wasm', import.meta.url)));
  const { Sim } = physics;

  const machine = `${os.cpus()[0]?.model ?? 'cpu'} ×${os.cpus().length}, node ${process.version}`;
  const emit = (o) => console.log(JSON.stringify({ ...o, machine }));
  const now = () => performance.now();
  /** runs fn at least `ms` and 3 times; returns mean ms per call */
  async function timed(fn, ms) {
    let n = 0;
    const t0 = now();
    while (n < 3 || now() - t0 < ms) {
      await fn();
      n++;
    }
    return (now() - t0) / n;
  }
  const withSim = (name, f) => {
    const s = new Sim(name);
    try {
      return f(s);
    } finally {
      s.free();
    }
  };

  const SECONDS = 60;
  const FRAMES = SECONDS * 60;
  for (const character of ['biped', 'luxo']) {
    for (const [width, height, dpr] of [[1280, 720, 1], [1280, 720, 2], [1920, 1080, 1]]) {
      for (const seed of [1, 2, 3]) {
        const r = withSim(character, (s) => random.mousePerformance(s, { seconds: SECONDS, seed, width, height, dpr }));
        const fragment = await rec.toFragment(r);
        emit({ bench: 'url', character, seconds: SECONDS, width, height, dpr, seed, events: r.events.length, fragment_bytes: fragment.length, target_bytes: 8192, ok: fragment.length <= 8192 });
      }
    }
  }

  // a stand-in Sim that does nothing, so only the recorder's own work is measured
  const stub = {
    character: 'biped',
    steps: 0,
    mappings: () => ['squat', 'cossack'],
    mapping: () => 'squat',
    mirror: () => false,
    input: () => [0.5, 1],
    gainScale: () => 1,
    stepCount() {
      return this.steps;
    },
    setMapping() {},
    setMirror() {},
    setInput() {},
    setGainScale() {},
    step(n) {
      this.steps += n;
    },
    stateHash: () => '0123456789abcdef',
    snapshot: () => new Uint8Array(0),
    restore() {},
  };
  const path = Array.from({ length: FRAMES }, (_, f) => [0.5 + 0.4 * Math.sin(f / 37), 0.5 + 0.4 * Math.cos(f / 53)]);
  const recordMs = await timed(() => {
    stub.steps = 0;
    const recorder = new rec.Recorder(stub);
    for (let f = 0; f < FRAMES; f++) {
      recorder.input(path[f][0], path[f][1]);
      stub.step(4);
    }
    return recorder.take();
  }, 1000);
  emit({ bench: 'record', frames: FRAMES, us_per_frame: (recordMs * 1000) / FRAMES });

  const perf = withSim('biped', (s) => random.mousePerformance(s, { seconds: SECONDS, seed: 1 }));
  let fragment = '';
  const encodeMs = await timed(async () => {
    fragment = await rec.toFragment(perf);
  }, 2000);
  emit({ bench: 'encode', seconds: SECONDS, events: perf.events.length, fragment_bytes: fragment.length, ms_each: encodeMs, us_per_frame: (encodeMs * 1000) / FRAMES });
  const decodeMs = await timed(() => rec.fromFragment(fragment, { characters: Sim.characters() }), 2000);
  emit({ bench: 'decode', seconds: SECONDS, fragment_bytes: fragment.length, ms_each: decodeMs });
  const replayMs = await timed(() => withSim('biped', (s) => {
    if (!rec.replay(perf, s).matched) throw new Error('the 60 s replay did not match');
  }), 2000);
  emit({ bench: 'replay', character: 'biped', seconds: SECONDS, steps: perf.endStep, ms_each: replayMs, realtime_factor: (SECONDS * 1000) / replayMs });
} finally {
  await server.close();
}
