// Stand-ins for the browser's localStorage: one that keeps what it is given (and counts writes),
// and one that refuses everything, like a sandboxed iframe or a full quota.
import type { KeyValueStore } from '../../web/core/preferences';

export class MemoryStorage implements KeyValueStore {
  readonly data = new Map<string, string>();
  writes = 0;
  getItem(key: string): string | null {
    return this.data.get(key) ?? null;
  }
  setItem(key: string, value: string): void {
    this.writes++;
    this.data.set(key, String(value));
  }
}

export const refusingStorage: KeyValueStore = {
  getItem() {
    throw new Error('SecurityError');
  },
  setItem() {
    throw new Error('QuotaExceededError');
  },
};
