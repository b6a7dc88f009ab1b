// Takes kept across a reload: what the archive writes, a new session started from it has in its
// take list, and each such take is the take (taken up again, it replays to its own hash); a
// damaged entry is left out with a message and the rest load; a storage that refuses to write says
// so once and nothing else changes.
import { afterEach, beforeAll, describe, expect, test } from 'vitest';
import { Session } from '../web/core/session';
import { defaultSettings, type KeyValueStore, Preferences } from '../web/core/preferences';
import { simPhysics } from '../web/core/sim-physics';
import { LIVE_EVERY_MS, loadTakes, TakeArchive, TAKES_KEY } from '../web/core/takes/take-archive';
import { Sim } from '../web/physics';
import { MemoryStorage } from './support/storage';
import { loadWasm } from './support/wasm';

beforeAll(loadWasm);

const sessions: Session[] = [];
afterEach(() => {
  while (sessions.length) sessions.pop()!.dispose();
});


const FRAME_MS = 1000 / 60;

/** A luxo session performing `frames` frames of a wandering pointer per call. */
function performer(takes?: Awaited<ReturnType<typeof loadTakes>>['takes']) {
  const s = new Session(simPhysics, new Preferences({ ...defaultSettings(), character: 'luxo', tempo: 1 }), { takes });
  sessions.push(s);
  let ms = 0, k = 0;
  const perform = (frames: number) => {
    for (let i = 0; i < frames; i++, k++) {
      s.setInput(0.5 + 0.3 * Math.sin(k / 11), 0.5 + 0.4 * Math.sin(k / 17));
      s.frame(ms);
      ms += FRAME_MS;
    }
  };
  return { s, perform, now: () => ms };
}

describe('takes across a reload', () => {
  test('finished takes and the live one come back with their names, marks and lineage, and replay exactly', async () => {
    const store = new MemoryStorage();
    const { s, perform, now } = performer();
    perform(70);
    s.timeline.mark('in');
    perform(70);
    s.timeline.rename('first <try>');
    s.reset();
    perform(150);
    s.setPaused(true);
    s.scrubTo(60);
    s.setPaused(false); // a re-take: the whole take before it is kept as a branch
    perform(100);
    const archive = new TakeArchive(store, () => expect.unreachable());
    archive.update(s.timeline.takes.finished(), () => s.timeline.kept(), now() + LIVE_EVERY_MS);
    await archive.flush();
    const before = s.timeline.state().takes;
    expect(before.map((t) => t.live)).toEqual([false, false, true]);
    const liveHash = s.sim.stateHash();

    const loaded = await loadTakes(store, Sim.characters());
    expect(loaded.problems).toEqual([]);
    expect(loaded.takes.map((t) => [t.id, t.name, t.marks, t.parent, t.from, t.recording.endStep])).toEqual(
      before.map((t) => [t.id, t.name, t.marks, t.parent, t.from, t.steps]),
    );
    // the new page: the kept takes first, then its own live take
    const again = performer(loaded.takes).s;
    const after = again.timeline.state().takes;
    expect(after.slice(0, 3).map((t) => [t.id, t.name, t.live])).toEqual(before.map((t) => [t.id, t.name, false]));
    expect(after[3]!.live).toBe(true);
    expect(after[3]!.id).toBeGreaterThan(Math.max(...before.map((t) => t.id)));
    // the live take from before, taken up again, is where it was left
    again.switchTake(before[2]!.id);
    expect(again.error).toBeNull();
    expect(again.sim.stateHash()).toBe(liveHash);
    // and the first one replays to its own end
    again.switchTake(before[0]!.id);
    expect(again.error).toBeNull();
    expect(again.sim.stepCount()).toBe(before[0]!.steps);
  });

  test('the live take is written at most every few seconds, and only once it is long enough to keep', async () => {
    const store = new MemoryStorage();
    let writes = 0;
    const counting: KeyValueStore = { getItem: (k) => store.getItem(k), setItem: (k, v) => (writes++, store.setItem(k, v)) };
    const { s, perform, now } = performer();
    const archive = new TakeArchive(counting, () => expect.unreachable());
    perform(10);
    archive.update(s.timeline.takes.finished(), () => s.timeline.kept(), now());
    await archive.flush();
    // 10 frames: too short to be a take
    expect(JSON.parse(store.getItem(TAKES_KEY)!).takes).toEqual([]);
    perform(125);
    for (let i = 0; i < 30; i++) archive.update(s.timeline.takes.finished(), () => s.timeline.kept(), now());
    await archive.flush();
    expect(writes).toBe(1);
    archive.update(s.timeline.takes.finished(), () => s.timeline.kept(), now() + LIVE_EVERY_MS);
    await archive.flush();
    expect(writes).toBe(2);
    expect(JSON.parse(store.getItem(TAKES_KEY)!).takes).toHaveLength(1);
  });

  test('damaged entries are left out with a message each; the rest load', async () => {
    const store = new MemoryStorage();
    const { s, perform, now } = performer();
    perform(125);
    s.reset();
    perform(125);
    const archive = new TakeArchive(store, () => expect.unreachable());
    archive.update(s.timeline.takes.finished(), () => s.timeline.kept(), now() + LIVE_EVERY_MS);
    await archive.flush();
    const good = JSON.parse(store.getItem(TAKES_KEY)!);
    expect(good.takes).toHaveLength(2);
    const [a, b] = good.takes;
    const broken = [
      { ...a, data: a.data.slice(0, 40) },
      { ...b, marks: { in: 99999, out: null } },
      { ...b, id: -4 },
      'take',
      { ...b, data: b.data.replace(/^./, (c: string) => (c === 'A' ? 'B' : 'A')) },
      { ...b },
      { ...b, id: b.id },
    ];
    store.setItem(TAKES_KEY, JSON.stringify({ v: 1, takes: broken }));
    const loaded = await loadTakes(store, Sim.characters());
    // only the intact copy of b loads; its repeat is refused
    expect(loaded.takes.map((t) => t.id)).toEqual([b.id]);
    expect(loaded.problems).toHaveLength(6);
    expect(loaded.problems.join('\n')).toMatch(/left out/);
    expect(loaded.problems.some((p) => /repeats/.test(p))).toBe(true);
    expect(loaded.problems.some((p) => /marks/.test(p))).toBe(true);
    for (const text of ['{', '[]', '{"v":2,"takes":[]}', '{"v":1}']) {
      store.setItem(TAKES_KEY, text);
      const r = await loadTakes(store, Sim.characters());
      expect(r.takes).toEqual([]);
      expect(r.problems).toHaveLength(1);
    }
    // a take of a character this version lacks
    store.setItem(TAKES_KEY, JSON.stringify(good));
    const without = await loadTakes(store, ['biped']);
    expect(without.takes).toEqual([]);
    expect(without.problems).toHaveLength(2);
  });

  test('a storage that refuses to write says so once; one that cannot be read loads nothing and says why', async () => {
    const messages: string[] = [];
    const full: KeyValueStore = {
      getItem: () => null,
      setItem: () => {
        throw new Error('QuotaExceededError');
      },
    };
    const { s, perform, now } = performer();
    perform(120);
    const archive = new TakeArchive(full, (m) => messages.push(m));
    archive.update(s.timeline.takes.finished(), () => s.timeline.kept(), now() + LIVE_EVERY_MS);
    await archive.flush();
    s.reset();
    archive.update(s.timeline.takes.finished(), () => s.timeline.kept(), now() + 2 * LIVE_EVERY_MS);
    await archive.flush();
    expect(messages).toHaveLength(1);
    expect(messages[0]).toMatch(/can no longer be kept.*QuotaExceededError/);
    const unreadable: KeyValueStore = {
      getItem: () => {
        throw new Error('SecurityError');
      },
      setItem: () => {},
    };
    const r = await loadTakes(unreadable, Sim.characters());
    expect(r.takes).toEqual([]);
    expect(r.problems[0]).toMatch(/SecurityError/);
    expect(await loadTakes(null, Sim.characters())).toEqual({ takes: [], problems: [] });
  });
});
