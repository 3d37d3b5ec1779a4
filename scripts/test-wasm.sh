#!/usr/bin/env bash
# The wasm32 side of `npm test`, by the path setup.sh chose (scripts/wasm-env.sh):
#   1. build every test target for wasm32 (`cargo test --no-run`: lib and bin unit tests, tests/*.rs,
#      examples), as `wasm-pack test` does, so that a native-only test that is not gated with
#      `#![cfg(not(target_arch = "wasm32"))]` fails here and not only for wasm-pack users;
#   2. run tests/wasm.rs (wasm_bindgen_test, run_in_browser) in headless Chromium through ChromeDriver.
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck source=scripts/wasm-env.sh
. scripts/wasm-env.sh

export CHROMEDRIVER="${CHROMEDRIVER:-/usr/bin/chromedriver}"
# wasm-bindgen-test-runner starts Chrome with --headless --no-sandbox --disable-dev-shm-usage itself
# (so it runs as root); a webdriver.json in the repository root could add more arguments.
export CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner
# The runner gives up when the page does not answer within this many seconds (default 20). A test is
# synchronous wasm on the page's main thread; on a loaded 2-core machine loading the test module and
# one test's computation took longer than 20 s once. This bounds a hang, it does not time the tests.
export WASM_BINDGEN_TEST_TIMEOUT="${WASM_BINDGEN_TEST_TIMEOUT:-300}"

# The release profile's fat LTO in one codegen unit (Cargo.toml) is for the page's bundle and the
# CLI; linking each of the many test targets so would take minutes. The tests check results, which
# LTO does not change (the same arithmetic, inlined differently).
export CARGO_PROFILE_RELEASE_LTO=false CARGO_PROFILE_RELEASE_CODEGEN_UNITS=16

echo "test-wasm: cargo test --release --no-run (every test target for wasm32, $WASM_PATH path)"
if ! wasm_cargo test --release --no-run; then
  echo "test-wasm: a test target does not compile for wasm32 (wasm-pack test builds them all);" \
       "gate native-only tests with #![cfg(not(target_arch = \"wasm32\"))]" >&2
  exit 1
fi
echo "test-wasm: cargo test --release --test wasm (wasm32, $WASM_PATH path, headless Chromium)"
wasm_cargo test --release --test wasm
