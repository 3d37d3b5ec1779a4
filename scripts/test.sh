#!/usr/bin/env bash
# `npm test`: set-up, the code checks (fmt, clippy, doc), the fast native tests, the slow native
# reference checks, the page's unit tests (node), wasm tests in headless Chromium, the wasm build, and
# the page's end-to-end test in headless Chromium. Stops at the first failure.
set -euo pipefail
cd "$(dirname "$0")/.."

t_all=$(date +%s)
summary=()
step() {
  local name="$1"; shift
  local t0; t0=$(date +%s)
  printf '\n==== %s: %s\n' "$name" "$*"
  "$@"
  summary+=("$(printf '%-34s %4d s' "$name" $(( $(date +%s) - t0 )))")
}

step "setup" bash scripts/setup.sh
step "code checks (fmt, clippy, doc)" bash scripts/lint.sh
step "native tests (cargo test)" cargo test
step "native reference checks" cargo test --test reference
step "page unit tests (node)" node --test tests/unit/
step "wasm tests (headless Chromium)" bash scripts/test-wasm.sh
step "wasm build" bash scripts/build-wasm.sh
step "page end-to-end (headless Chromium)" node --test tests/e2e/

printf '\n==== npm test: every step passed\n'
printf '  %s\n' "${summary[@]}"
printf '  %-34s %4d s\n' "total" $(( $(date +%s) - t_all ))
