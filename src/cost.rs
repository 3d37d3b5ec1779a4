//! The cost of a run, estimated from its grid before any work is done, and the budget it must fit
//! (docs/theory.md §10.2). Every accepted input then finishes in bounded time and memory: a run whose
//! estimate exceeds the budget is refused with a message that says which settings to lower.
//!
//! The estimate counts the floating-point operations and the largest allocations of each stage, with
//! the constants of the implementation:
//! - moving kernel: per transform frequency (`N_f = 1/(Δt Δf)`), one Floquet table (~2·10⁴ flops), the
//!   receiver coefficients at the S step positions (~60 flops each) and `Q · M` lag updates (~20
//!   flops each, M lags); its causal lag-0 tail (`7 f_s / 40 Hz` Floquet tables);
//! - stationary kernel: `f_s,FD/Δf` frequencies × (Floquet table + Q Green's functions);
//! - the loop's kernel layout: `S · M` weights, each interpolated from Q positions; the loop itself
//!   `2 (run-in + recorded) · M` multiply–adds;
//! - ESD1 (fixed grid) and the spectra: small, counted as constants.
//!
//! Calibration (this machine, one core): the default run counts 1.5·10⁹ flops and takes 0.6 s, i.e.
//! 2.5 Gflop/s; the estimate divides by 1 Gflop/s natively and 0.5 Gflop/s in the browser, so it
//! over-estimates time by about 2.5× (a refusal is never a surprise). `tests/fast/cost.rs` drives the
//! model to the ends of every grid setting's range and checks that the memory estimate covers the
//! tables a run holds; `rollnoise bench` prints the measured times.

use crate::grid::SimulationGrid;
use crate::params::{sig, Params};
use crate::workspace::FD_MIN_SAMPLING_RATE_HZ;

/// Estimated operations and memory of one run.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CostEstimate {
    /// Floating-point operations (flops).
    pub operations: f64,
    /// Largest memory held at once (bytes).
    pub memory_bytes: f64,
    /// `operations` / the platform's assumed rate (s): an over-estimate.
    pub seconds_estimate: f64,
    /// The budget it is checked against.
    pub budget: Budget,
    /// Whether it fits.
    pub ok: bool,
    /// Empty if it fits; otherwise what is over and which settings to lower.
    pub message: String,
}

/// What one run may cost on a platform.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Budget {
    pub max_seconds: f64,
    pub max_memory_bytes: f64,
    /// Assumed sustained rate (flop/s) for `seconds_estimate`.
    pub flops_per_second: f64,
}

impl Budget {
    /// The command line: 30 s and 1 GB.
    pub const NATIVE: Budget = Budget { max_seconds: 30.0, max_memory_bytes: 1e9, flops_per_second: 1e9 };
    /// The browser (one Worker, a 32-bit wasm memory shared with everything else): 30 s at half the
    /// native rate, and 400 MB.
    pub const BROWSER: Budget = Budget { max_seconds: 30.0, max_memory_bytes: 4e8, flops_per_second: 5e8 };

    /// The budget of the platform this code was compiled for.
    pub fn this_platform() -> Budget {
        if cfg!(target_arch = "wasm32") {
            Budget::BROWSER
        } else {
            Budget::NATIVE
        }
    }
}

/// Floquet table of one frequency (flops).
const FLOQUET_FLOPS: f64 = 2e4;
/// Largest number of track-report frequencies (points) accepted.
pub const MAX_TRACK_POINTS: usize = 20_000;
/// Track report cost per frequency point (flops): receptances, moving receptances (3 × Q·M), Floquet
/// constants, ESD1 at 8 positions.
const TRACK_POINT_FLOPS: f64 = 2e6;

/// Stage costs of a grid (flops, bytes).
fn run_cost(params: &Params, g: &SimulationGrid) -> (f64, f64) {
    let fs = g.sampling_rate_hz;
    let s = g.steps_per_bay as f64;
    let q = g.irf_positions_per_bay as f64;
    let m = g.irf_lags as f64;
    let nf = fs / g.irf_frequency_step_hz;
    let moving = nf * (FLOQUET_FLOPS + 60.0 * s + 20.0 * q * m);
    let tail = 7.0 * fs / 40.0 * (FLOQUET_FLOPS + 100.0 * q);
    let fd_rate = fs * (FD_MIN_SAMPLING_RATE_HZ / fs).ceil().max(1.0);
    let stationary = fd_rate / g.irf_frequency_step_hz * (FLOQUET_FLOPS + 100.0 * q) + tail;
    let layout = 2.0 * s * m * q;
    let bays = (params.simulation.duration_s * params.speed_m_s / params.support.spacing_m).ceil().max(1.0);
    let steps = (params.simulation.run_in_bays as f64 + bays) * s;
    let looping = 2.0 * steps * (2.0 * m + 200.0);
    let esd1 = 640.0 * 8.0 * 2e4;
    let ops = moving + tail + stationary + layout + looping + esd1 + 50.0 * steps;
    // Memory: the loop's kernel rows, the tables, the moving kernel's block sums while it is built
    // (one table per frequency block, `KernelUnits::frequency_blocks`), the frequency-domain FFTs,
    // the roughness synthesis (complex, next power of two), the histories (force, displacements,
    // roughness), and the stationary spectra (Q × N complex).
    let fd_lags = (g.irf_length_s * fd_rate).ceil();
    let blocks = crate::track::moving::KernelUnits::frequency_blocks(g.irf_positions_per_bay, g.irf_lags);
    let block_sums = 8.0 * q * m * blocks as f64;
    let mem = 8.0 * s * m
        + 8.0 * q * (m + fd_lags)
        + block_sums
        + 16.0 * q * (fd_rate / g.irf_frequency_step_hz)
        + 16.0 * 2.0 * steps.max(2.0).log2().ceil().exp2()
        + 8.0 * 8.0 * steps
        + 16.0 * q * (params.simulation.welch_segment as f64) * (fd_rate / fs).ceil();
    (ops, mem)
}

fn verdict(ops: f64, mem: f64, budget: Budget, lower: &str) -> CostEstimate {
    let seconds = ops / budget.flops_per_second;
    let mut over = Vec::new();
    if seconds > budget.max_seconds {
        over.push(format!("about {} s of computing (budget {} s)", sig(seconds), sig(budget.max_seconds)));
    }
    if mem > budget.max_memory_bytes {
        over.push(format!("about {} MB of memory (budget {} MB)", sig(mem / 1e6), sig(budget.max_memory_bytes / 1e6)));
    }
    let message = if over.is_empty() {
        String::new()
    } else {
        format!("this run would need {}; lower {lower}", over.join(" and "))
    };
    CostEstimate { operations: ops, memory_bytes: mem, seconds_estimate: seconds, budget, ok: over.is_empty(), message }
}

/// The cost of a simulation run of validated `params` (with the IRF length its grid starts with;
/// the automatic lengthening checks the budget again before each doubling).
pub fn estimate_run(params: &Params, budget: Budget) -> CostEstimate {
    estimate_grid(params, &params.grid(), budget)
}

/// The cost of a run on a given grid.
pub fn estimate_grid(params: &Params, grid: &SimulationGrid, budget: Budget) -> CostEstimate {
    let (ops, mem) = run_cost(params, grid);
    verdict(
        ops,
        mem,
        budget,
        "simulation.irf_length_s, simulation.irf_positions_per_bay or simulation.steps_per_bay (or leave them \
         empty for the automatic grid), simulation.irf_frequency_step_hz, simulation.duration_s or \
         simulation.run_in_bays",
    )
}

/// The cost of a track report on `points` frequencies (its kernels are a run's).
pub fn estimate_track(params: &Params, points: usize, budget: Budget) -> CostEstimate {
    let (ops, mem) = run_cost(params, &params.grid());
    let ops = ops + points as f64 * TRACK_POINT_FLOPS;
    let mut e = verdict(ops, mem, budget, "the number of frequency points or the simulation grid settings");
    if points > MAX_TRACK_POINTS {
        e.ok = false;
        e.message = format!("{points} frequency points is more than the {MAX_TRACK_POINTS} a track report may have");
    }
    e
}
