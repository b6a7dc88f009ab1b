#!/usr/bin/env bash
# Idempotent set-up for a fresh machine: every step checks before it acts, so a warm re-run
# takes seconds. `--test` adds what only the tests need (Debian's chromium).
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"

want_test=0
[ "${1:-}" = "--test" ] && want_test=1
say() { printf '[setup] %s\n' "$*"; }

# rust target for the browser build
if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  say "adding rust target wasm32-unknown-unknown"
  rustup target add wasm32-unknown-unknown
fi

# wasm-pack; --locked keeps its own dependency set reproducible
if ! command -v wasm-pack >/dev/null 2>&1; then
  say "installing wasm-pack (cargo, ~2 min)"
  cargo install wasm-pack --locked
fi

# wasm-bindgen-cli must match the crate exactly, or wasm-pack would try to download one (no network here).
# Not --locked: that tool's lock file names a crate version this registry does not serve.
bindgen_version=$(sed -n 's/^wasm-bindgen *= *{ *version *= *"=\([0-9.]*\)".*/\1/p; s/^wasm-bindgen *= *"=\([0-9.]*\)".*/\1/p' physics-wasm/Cargo.toml | head -n 1)
if [ -z "$bindgen_version" ]; then
  echo "[setup] physics-wasm/Cargo.toml must pin wasm-bindgen with '=' (e.g. \"=0.2.130\")" >&2
  exit 1
fi
if [ "$(wasm-bindgen --version 2>/dev/null | awk '{print $2}')" != "$bindgen_version" ]; then
  say "installing wasm-bindgen-cli $bindgen_version (cargo, ~3 min)"
  cargo install wasm-bindgen-cli --version "=$bindgen_version" --force
fi

# npm packages: reinstall only when package-lock.json changed since the last install
if [ ! -f node_modules/.package-lock.json ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  say "installing npm packages"
  npm ci --no-audit --no-fund
fi

# the one wasm build that browser, workers and Node tests share
bash scripts/build-wasm.sh

if [ "$want_test" = 1 ] && [ ! -x /usr/bin/chromium ]; then
  say "installing Debian's chromium for the browser tests"
  if [ "$(id -u)" = 0 ]; then apt-get update -q && apt-get install -y -q chromium
  else sudo apt-get update -q && sudo apt-get install -y -q chromium; fi
fi
exit 0
