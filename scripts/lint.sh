#!/usr/bin/env bash
# Code checks of `npm test`: formatting (rustfmt.toml), clippy with warnings as errors on every
# target, and the API docs without warnings (broken intra-doc links fail). Native only.
# rustfmt and clippy are rustup components; a toolchain without one gets a loud SKIPPED line for that
# check (nothing can be downloaded here), never a silent pass.
set -euo pipefail
cd "$(dirname "$0")/.."
if cargo fmt --version >/dev/null 2>&1; then
  echo "lint: cargo fmt --check"
  cargo fmt --all -- --check
else
  echo "lint: SKIPPED cargo fmt --check: rustfmt is not installed in this toolchain" >&2
fi
if cargo clippy --version >/dev/null 2>&1; then
  echo "lint: cargo clippy --all-targets --test reference -- -D warnings"
  cargo clippy --all-targets --test reference -- -D warnings
  echo "lint: cargo clippy -p rollnoise-fft -- -D warnings"
  cargo clippy -p rollnoise-fft -- -D warnings
else
  echo "lint: SKIPPED cargo clippy: clippy is not installed in this toolchain" >&2
fi
echo "lint: cargo doc --no-deps --lib (warnings are errors)"
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --lib
