//! The fast integration tests (seconds each): closed-form limits, invariants, the cache, the CLI's
//! input handling and JSON contract, chart robustness. `cargo test` runs them with the unit tests.
//! The slow reference checks (independent FE and brute-force computations, convergence, the
//! parameter-space sweep) are the `reference` test target, `cargo test --test reference`, run by
//! `npm test` as its second native stage (docs/theory.md §12).
//!
//! One test binary instead of one per file: the crate is linked once, which halves a cold build.

// Native only: for wasm32 (`wasm-pack test`, scripts/test-wasm.sh) this target compiles to nothing;
// the browser tests are tests/wasm.rs.
#![cfg(not(target_arch = "wasm32"))]

#[path = "../common/mod.rs"]
mod common;

mod charts_captions;
mod charts_hostile;
mod charts_layout;
mod cli;
mod cli_contract;
mod cli_input;
mod cost;
mod deflection;
mod export;
mod listening;
mod measured_profile;
mod moving_irf;
mod pipeline;
mod presets;
mod roughness_import;
mod schema;
mod simulation;
mod sleeper_passby;
mod spectrum;
mod track_limits;
mod track_properties;
mod wheel_contact_roughness;
