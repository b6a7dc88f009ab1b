#!/usr/bin/env bash
# Builds physics-wasm/pkg with wasm-pack (target web; wasm-pack's own wasm-opt off: it would be
# downloaded), then optimises the module with wasm-opt from the `binaryen` npm package (installed
# by npm ci, nothing downloaded here). Skips what is already done: the cargo build when nothing
# under physics-wasm changed since the last one, the optimisation when its flags did not change.
#
# The flags: -O3, no fast-math. Binaryen's default passes keep IEEE float semantics (no
# reassociation, no fused ops), so the physics gives bit-identical states; the tests' state hashes
# check it. GLIMPSE_WASM_OPT=off leaves the module as wasm-pack made it (to compare).
set -euo pipefail
cd "$(dirname "$0")/../physics-wasm"
export PATH="$HOME/.cargo/bin:$PATH"
out=pkg/physics_wasm_bg.wasm
plain=pkg/physics_wasm_bg.plain.wasm
flags="-O3"
[ "${GLIMPSE_WASM_OPT:-on}" = off ] && flags="off"

if [ ! -f "$plain" ] || [ -n "$(find src characters challenges worlds build.rs Cargo.toml Cargo.lock -newer "$plain" 2>/dev/null | head -n 1)" ]; then
  echo "[setup] building physics-wasm (wasm-pack --target web)"
  if ! log=$(wasm-pack build --target web --release --no-opt --no-pack 2>&1); then
    printf '%s\n' "$log" >&2
    echo "[setup] wasm build failed" >&2
    exit 1
  fi
  printf '%s\n' "$log" | grep -v 'failed to get wasm-pack version' | tail -n 3
  mv "$out" "$plain"
  rm -f pkg/.wasm-opt
fi

if [ "$(cat pkg/.wasm-opt 2>/dev/null)" != "$flags" ] || [ ! -f "$out" ]; then
  if [ "$flags" = off ]; then
    cp "$plain" "$out"
  else
    wasm_opt=../node_modules/.bin/wasm-opt
    if [ ! -x "$wasm_opt" ]; then
      echo "[setup] wasm-opt missing: run npm ci first (it comes with the binaryen package)" >&2
      exit 1
    fi
    echo "[setup] wasm-opt $flags ($(stat -c %s "$plain") bytes before)"
    "$wasm_opt" $flags "$plain" -o "$out"
  fi
  printf '%s' "$flags" > pkg/.wasm-opt
fi
