// The rollout worker: a thin adapter from self.onmessage to handleRequest (rollout.ts), which the
// Node tests call directly. One wasm instance and one Sim per character live here.
import { createContext, handleRequest } from './rollout';

const context = createContext();

self.onmessage = (event: MessageEvent<unknown>) => {
  void handleRequest(event.data, context).then(({ reply, transfer }) => self.postMessage(reply, transfer));
};
