#!/usr/bin/env bash
# Build the wasm32 library (release) by the path setup.sh chose, then generate the JS bindings for
# the page into www/pkg (gitignored) and print the bundle size.
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck source=scripts/wasm-env.sh
. scripts/wasm-env.sh

t0=$(date +%s)
echo "build-wasm: cargo build --release --lib (wasm32, $WASM_PATH path)"
wasm_cargo build --release --lib
wasm="${CARGO_TARGET_DIR:-target}/wasm32-unknown-unknown/release/rollnoise.wasm"
echo "build-wasm: wasm-bindgen --target web --out-dir www/pkg $wasm"
wasm-bindgen --target web --out-dir www/pkg "$wasm"
bytes=$(stat -c %s www/pkg/rollnoise_bg.wasm)
js=$(stat -c %s www/pkg/rollnoise.js)
echo "build-wasm: bundle www/pkg/rollnoise_bg.wasm = $bytes bytes ($(( bytes / 1024 )) KiB), rollnoise.js = $js bytes; $(( $(date +%s) - t0 )) s"
