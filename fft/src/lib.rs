//! rollnoise's one FFT planner: RustFFT's f64 plans behind a non-generic interface.
//!
//! RustFFT is generic over the float type, so its planner and every algorithm it can choose (the
//! scalar, SSE and AVX butterflies, for f32 and f64 alike, since its SIMD planners select at run time)
//! are compiled in the crate that first names `FftPlanner<f64>`. At opt-level 3 generic code is not
//! shared between crates, so in the main crate this was half of its LLVM IR, compiled twice by a
//! `cargo test` (the library and its unit-test build). Here it is compiled once, as a dependency, in
//! parallel with the others; callers see only `Arc<dyn Fft<f64>>`, the same plans as before, so
//! every result is the same to the last bit. Its tests are rollnoise's (`numerics`), so that a
//! `cargo test` does not compile RustFFT a second time for a test harness here.

use std::cell::RefCell;
use std::sync::Arc;

pub use rustfft::Fft;
use rustfft::FftPlanner;

thread_local! {
    /// One FFT planner per thread, so that the plan for each size is made once.
    static PLANNER: RefCell<FftPlanner<f64>> = RefCell::new(FftPlanner::new());
}

/// The forward FFT of size n (`X_k = Σ x_j e^{−2πijk/n}`, unnormalised).
pub fn forward(n: usize) -> Arc<dyn Fft<f64>> {
    PLANNER.with(|p| p.borrow_mut().plan_fft_forward(n))
}

/// The inverse FFT of size n (`x_j = Σ X_k e^{+2πijk/n}`, unnormalised).
pub fn inverse(n: usize) -> Arc<dyn Fft<f64>> {
    PLANNER.with(|p| p.borrow_mut().plan_fft_inverse(n))
}
