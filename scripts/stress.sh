#!/usr/bin/env bash
# The browser tests with one core kept busy by a spinning process, as on a loaded 2-core machine:
# the tests must pass the same (they drive simulated time themselves and assert no wall-clock
# figures). `npm run test:stress` runs them once; STRESS_RUNS=3 runs them three times in a row.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${STRESS_RUNS:-1}
node -e 'for (;;) {}' &
spinner=$!
trap 'kill "$spinner" 2>/dev/null || true' EXIT
echo "[stress] one core kept busy by process $spinner; $(nproc) cores; $runs run(s)"
for k in $(seq 1 "$runs"); do
  echo "[stress] run $k of $runs (load average $(cut -d' ' -f1 /proc/loadavg))"
  npx vitest run -c tests/e2e/vitest.e2e.config.ts
done
