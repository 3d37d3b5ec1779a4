//! Damping laws: how a loss factor η enters a complex stiffness (docs/theory.md §0.3).
//!
//! - `hysteretic`: `K* = K(1 + iη)` for ω > 0, extended to ω < 0 by Hermitian symmetry
//!   (`K*(−ω) = conj K*(ω)`) so that impulse responses are real.
//! - `viscous`: `K* = K(1 + iη f/f_ref)`, a dashpot `c = ηK/(2π f_ref)` in parallel with K: exactly
//!   causal, and equal to the hysteretic value at `f = f_ref`.
//!
//! Time dependence `e^{iωt}` throughout (docs/theory.md §0.1).

use crate::params::DampingModel;
use num_complex::Complex64;

/// The complex factor multiplying a real stiffness: `1 + iη` (hysteretic) or `1 + iη f/f_ref`
/// (viscous). `frequency_hz` must be ≥ 0; the caller mirrors negative frequencies.
pub fn stiffness_factor(model: DampingModel, loss_factor: f64, frequency_hz: f64, reference_hz: f64) -> Complex64 {
    match model {
        DampingModel::Hysteretic => Complex64::new(1.0, loss_factor),
        DampingModel::Viscous => Complex64::new(1.0, loss_factor * frequency_hz / reference_hz),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viscous_equals_hysteretic_at_reference_frequency() {
        let h = stiffness_factor(DampingModel::Hysteretic, 0.25, 1000.0, 1000.0);
        let v = stiffness_factor(DampingModel::Viscous, 0.25, 1000.0, 1000.0);
        assert!((h - v).norm() < 1e-15);
        let v2 = stiffness_factor(DampingModel::Viscous, 0.25, 500.0, 1000.0);
        assert!((v2.im - 0.125).abs() < 1e-15);
    }
}
