//! # rollnoise
//!
//! A time-domain rail/wheel rolling-noise calculator after A. Nordborg, "Rail/wheel rolling noise
//! generation due to parametric excitation", J. Vibration and Control (2020). The physics is restated
//! in `docs/theory.md`; each module names the equations it implements.
//!
//! The numerical core (`params`, `damping`, `track`, …) is plain Rust with no web dependency. The
//! wasm boundary (`wasm`) is compiled for `wasm32` only; charts (`charts`) are generic over plotters'
//! `DrawingBackend`, so the page draws them to canvas and the command line to SVG.

pub mod charts;
pub mod contact;
pub mod cost;
pub mod damping;
pub mod error;
pub mod frequency_domain;
pub mod fuzz;
pub mod grid;
pub mod input;
pub mod json;
pub mod model;
pub mod numerics;
pub mod params;
pub mod pipeline;
pub mod radiation;
pub mod roughness;
pub mod simulation;
pub mod spectrum;
pub mod sweep;
pub mod track;
pub mod warnings;
pub mod wheel;
pub mod workspace;

#[cfg(target_arch = "wasm32")]
pub mod wasm;

pub use error::Error;
pub use params::{ParamError, Params};

/// Wall-clock time in seconds, for the stage timings of reports (the browser's clock in wasm).
pub(crate) fn wall_clock_s() -> f64 {
    #[cfg(not(target_arch = "wasm32"))]
    {
        use std::time::{SystemTime, UNIX_EPOCH};
        SystemTime::now().duration_since(UNIX_EPOCH).map(|d| d.as_secs_f64()).unwrap_or(0.0)
    }
    #[cfg(target_arch = "wasm32")]
    {
        js_sys::Date::now() / 1000.0
    }
}
