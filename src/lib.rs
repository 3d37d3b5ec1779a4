//! # rollnoise
//!
//! A time-domain rail/wheel rolling-noise calculator after A. Nordborg, "Rail/wheel rolling noise
//! generation due to parametric excitation", J. Vibration and Control (2020). The physics is restated
//! in `docs/theory.md`; each module names the equations it implements.
//!
//! The numerical core (`params`, `damping`, `track`, …) is plain Rust with no web dependency. The
//! wasm boundary (`wasm`) is compiled for `wasm32` only; charts (`charts`) are generic over plotters'
//! `DrawingBackend`, so the page draws them to canvas and the command line to SVG.
//!
//! The layers: [`params`] (validated inputs) → [`model`] (the components of one run: track, wheel,
//! contact, roughness, grid) → [`simulation`] (the time-domain loop) and [`frequency_domain`] (the
//! linear reference), side by side → [`pipeline`] (spectra, sound power, the report). The expensive
//! rail kernels and ESD1 live in a [`workspace::Workspace`] that the caller owns and passes along.
//!
//! ```
//! use rollnoise::model::Model;
//! use rollnoise::workspace::{parts_to_recompute, Workspace};
//! use rollnoise::Params;
//!
//! let p = Params::default(); // Table 1 of the paper, 300 km/h
//! let model = Model::new(&p)?;
//! assert_eq!(model.grid.steps_per_bay, 128); // 0.6 m bays, sampled at 17.8 kHz
//! // A roughness change keeps the rail kernels; a pad change does not.
//! let mut q = p.clone();
//! q.roughness.offset_db = -10.0;
//! assert!(!parts_to_recompute(&p, &q).track);
//! q.support.pad_stiffness_n_m = 5e8;
//! assert!(parts_to_recompute(&p, &q).track);
//! // A new workspace holds nothing: the first run builds every table.
//! assert!(Workspace::new().stale(&p).kernel_tables);
//! # Ok::<(), rollnoise::Error>(())
//! ```

pub mod charts;
pub mod contact;
pub mod cost;
pub mod damping;
pub mod error;
pub mod export;
pub mod frequency_domain;
pub mod fuzz;
pub mod grid;
pub mod input;
pub mod json;
pub mod listening;
pub mod mechanism;
pub mod model;
pub mod numerics;
pub mod parallel;
pub mod params;
pub mod passby;
pub mod pipeline;
pub mod presets;
pub mod radiation;
pub mod roughness;
pub mod schema;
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
