#!/usr/bin/env bash
# Builds physics-wasm/pkg with wasm-pack (target web, wasm-opt off: it would be downloaded),
# skipping the build when nothing under physics-wasm changed since the last one.
set -euo pipefail
cd "$(dirname "$0")/../physics-wasm"
export PATH="$HOME/.cargo/bin:$PATH"
stamp=pkg/physics_wasm_bg.wasm
if [ -f "$stamp" ] && [ -z "$(find src characters Cargo.toml Cargo.lock -newer "$stamp" 2>/dev/null | head -n 1)" ]; then
  exit 0
fi
echo "[setup] building physics-wasm (wasm-pack --target web)"
if ! out=$(wasm-pack build --target web --release --no-opt --no-pack 2>&1); then
  printf '%s\n' "$out" >&2
  echo "[setup] wasm build failed" >&2
  exit 1
fi
printf '%s\n' "$out" | grep -v 'failed to get wasm-pack version' | tail -n 3
touch "$stamp"
