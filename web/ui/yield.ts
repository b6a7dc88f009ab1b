// One task's pause, without setTimeout's 4 ms clamp: what is waiting (the workers' answers) runs
// meanwhile. The manual clock yields between its frames.
const channel = new MessageChannel();
const waiters: (() => void)[] = [];
channel.port1.onmessage = () => waiters.shift()?.();

export function yieldToEvents(): Promise<void> {
  return new Promise((resolve) => {
    waiters.push(resolve);
    channel.port2.postMessage(0);
  });
}
