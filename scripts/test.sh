#!/usr/bin/env bash
# Every test, in order of speed: Rust natively, the same Rust tests in wasm under Node, vitest
# (TypeScript with the real wasm), then the browser tests against the production build.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"
step() { printf '\n==> %s\n' "$*"; }

step "cargo test (native)"
(cd physics-wasm && cargo test --release)

step "wasm-pack test --node (the same tests compiled to wasm)"
(cd physics-wasm && wasm-pack test --node --release 2>&1 | grep -v 'failed to get wasm-pack version')

step "typecheck"
npx tsc -p tsconfig.json
npx tsc -p web/workers/tsconfig.json

step "vitest"
npx vitest run

if [ -d tests/e2e ] && ls tests/e2e/*.e2e.ts >/dev/null 2>&1; then
  # its global setup builds dist/ and serves it with `vite preview` under the production CSP
  step "browser tests (headless Chromium against the production build)"
  npx vitest run -c tests/e2e/vitest.e2e.config.ts
fi
