//! The slow reference checks: rollnoise against independent computations written in the tests
//! (finite-element track and rolling models, brute-force quadrature), numerical convergence, and the
//! sweep and random sets over the parameter space (docs/theory.md §12). Minutes, not seconds: not run
//! by a plain `cargo test`; `cargo test --test reference` runs them, and `npm test` does so as its
//! second native stage.

// Native only (see tests/fast/main.rs).
#![cfg(not(target_arch = "wasm32"))]

#[path = "../common/mod.rs"]
mod common;

mod convergence;
mod frequency_domain_fe;
mod golden;
mod parameter_space;
mod simulation_fe;
mod track_brute_force;
