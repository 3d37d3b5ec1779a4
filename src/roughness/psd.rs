//! The filtered wavenumber PSD, its frequency form, and the synthesis of a profile (docs/theory.md §5.3, §5.5–§5.6).

use super::*;

/// The one-sided wavenumber PSD of a band spectrum after a contact filter (docs/theory.md §5).
#[derive(Clone, Debug, PartialEq)]
pub struct RoughnessPsd {
    /// (band, unfiltered density m³ = m²/(cycle/m)), wavelength descending.
    bands: Vec<(ThirdOctaveBand, f64)>,
    filter: ContactFilter,
    /// The filter's gain in each band where it is constant there ([`ContactFilter::band_gain`]),
    /// computed once: [`Self::integral`] runs for every bin of a synthesis.
    band_gains: Vec<Option<f64>>,
}

impl RoughnessPsd {
    /// Spread each band's mean square `10^(L/10)·1e-12 m²` evenly over its width
    /// (`S = ms/(κ_hi − κ_lo)`) and apply `filter`.
    pub fn new(bands: &RoughnessBands, filter: ContactFilter) -> Self {
        let bands = bands
            .bands()
            .iter()
            .map(|&(n, l)| {
                let b = wavenumber_band(n);
                (b, spectrum::from_level_db(Quantity::Roughness, l) / (b.upper - b.lower))
            })
            .collect::<Vec<_>>();
        let band_gains = bands.iter().map(|(b, _)| filter.band_gain(b.index)).collect();
        Self { bands, filter, band_gains }
    }

    /// The contact filter in use.
    pub fn filter(&self) -> ContactFilter {
        self.filter
    }

    /// `S_κ(κ)` (m³, i.e. m² per cycle/m) at wavenumber κ ≥ 0 (cycles/m); 0 outside the bands. At a
    /// band edge the upper band's value.
    pub fn density(&self, kappa: f64) -> f64 {
        self.bands
            .iter()
            .find(|(b, _)| kappa >= b.lower && kappa < b.upper)
            .map(|(b, s)| s * self.filter.gain_in_band(b.index, kappa))
            .unwrap_or(0.0)
    }

    /// `∫_{lo}^{hi} S_κ dκ` (m²) for wavenumbers in cycles/m (exact for the band-constant filters).
    pub fn integral(&self, lo: f64, hi: f64) -> f64 {
        if lo.is_nan() || hi.is_nan() || hi <= lo {
            return 0.0;
        }
        self.bands
            .iter()
            .zip(&self.band_gains)
            .filter_map(|((b, s), gain)| {
                // Only the bands that overlap [lo, hi] (for the others c ≤ a below), and max/min by
                // comparison (nothing here is NaN): wasm has no instruction for f64::max/min.
                if hi <= b.lower || lo >= b.upper {
                    return None;
                }
                let a = if lo > b.lower { lo } else { b.lower };
                let c = if hi < b.upper { hi } else { b.upper };
                (c > a).then(|| {
                    s * match gain {
                        Some(g) => g * (c - a),
                        None => self.filter.gain_integral(b.index, a, c),
                    }
                })
            })
            .sum()
    }

    /// Filtered mean square of wavenumber band n (m²).
    pub fn band_mean_square(&self, band_index: i32) -> f64 {
        let b = wavenumber_band(band_index);
        self.integral(b.lower, b.upper)
    }

    /// Filtered band levels (band number, dB re 1 µm) of the bands that carry roughness: the target
    /// that a synthesised profile must reproduce.
    pub fn band_levels_db(&self) -> Vec<(i32, f64)> {
        self.bands
            .iter()
            .map(|(b, _)| (b.index, spectrum::level_db(Quantity::Roughness, self.band_mean_square(b.index))))
            .collect()
    }

    /// Roughness PSD in frequency at speed v (m/s): `S_rr(f) = S_κ(f/v)/v` (m²/Hz), f ≥ 0 in Hz
    /// (docs/theory.md §5, for the frequency-domain model §8).
    pub fn frequency_density(&self, frequency_hz: f64, speed_m_s: f64) -> f64 {
        self.density(frequency_hz / speed_m_s) / speed_m_s
    }

    /// `∫_{f_lo}^{f_hi} S_rr df` (m²) at speed v: the same number as the wavenumber integral over
    /// `[f_lo/v, f_hi/v]`.
    pub fn frequency_band_mean_square(&self, lo_hz: f64, hi_hz: f64, speed_m_s: f64) -> f64 {
        self.integral(lo_hz / speed_m_s, hi_hz / speed_m_s)
    }

    /// Synthesise a profile (docs/theory.md §5) at spacing `dx_m` (m; `vΔt` for the simulation) with at
    /// least `min_samples` samples.
    ///
    /// The FFT length is `N = max(min_samples, 2).next_power_of_two()`; the profile is periodic over
    /// `N·dx`. Bin m (`κ_m = m/(N dx)`, `Δκ = 1/(N dx)`, 1 ≤ m < N/2) gets the deterministic energy
    /// `E_m = ∫_{κ_m−Δκ/2}^{κ_m+Δκ/2} S_κ dκ` (partial-bin weighting at band edges; total energy is
    /// conserved apart from what lies below `Δκ/2` or above `(N/2 − ½)Δκ` — wavelengths longer than
    /// about twice the profile, or shorter than about 2dx, cannot be represented) and a phase φ_m
    /// uniform in [0, 2π) from [`SplitMix64`] seeded with `seed` (one draw per bin in order, so
    /// the phases do not depend on the spectrum), and
    ///
    /// `r(x_j) = Σ_m √(2E_m) cos(2π m j/N + φ_m)` (inverse FFT), metres.
    ///
    /// # Errors
    /// A non-positive or non-finite `dx_m`; `min_samples` above 2^26.
    pub fn synthesize(&self, dx_m: f64, min_samples: usize, seed: u64) -> Result<RoughnessProfile, RoughnessError> {
        if !(dx_m.is_finite() && dx_m > 0.0) {
            return Err(RoughnessError::InvalidArgument { name: "dx", unit: "m", value: dx_m, allowed: "> 0" });
        }
        if min_samples > 1 << 26 {
            return Err(RoughnessError::InvalidArgument {
                name: "min_samples",
                unit: "",
                value: min_samples as f64,
                allowed: "≤ 2^26",
            });
        }
        let n = min_samples.max(2).next_power_of_two();
        let dk = 1.0 / (n as f64 * dx_m);
        let mut rng = SplitMix64::new(seed);
        let mut spec = vec![Complex64::new(0.0, 0.0); n];
        for m in 1..n / 2 {
            let phase = 2.0 * PI * rng.next_f64();
            let k = m as f64 * dk;
            let energy = self.integral(k - 0.5 * dk, k + 0.5 * dk);
            if energy > 0.0 {
                // x_j = Σ_m X_m e^{2πimj/N} (rustfft inverse, unnormalised); X_m = (A/2)e^{iφ},
                // X_{N−m} = conj → A cos(2πmj/N + φ) with A = √(2E).
                let half = 0.5 * (2.0 * energy).sqrt();
                let x = Complex64::from_polar(half, phase);
                spec[m] = x;
                spec[n - m] = x.conj();
            }
        }
        crate::numerics::fft_inverse(n).process(&mut spec);
        Ok(RoughnessProfile { dx_m, samples_m: spec.iter().map(|c| c.re).collect() })
    }
}

/// A synthesised roughness profile, periodic over `samples_m.len()·dx_m`.
#[derive(Clone, Debug, PartialEq)]
pub struct RoughnessProfile {
    /// Sample spacing dx (m).
    pub dx_m: f64,
    /// Roughness r(j·dx) (m), positive where material stands up; a power-of-two count.
    pub samples_m: Vec<f64>,
}

impl RoughnessProfile {
    /// Period `N·dx` (m).
    pub fn period_m(&self) -> f64 {
        self.samples_m.len() as f64 * self.dx_m
    }

    /// Sample j, wrapping periodically (m).
    pub fn at(&self, j: usize) -> f64 {
        self.samples_m[j % self.samples_m.len()]
    }

    /// The profile's own third-octave levels (dB re 1 µm) in wavenumber bands `indices`: one-sided
    /// periodogram over the whole (periodic, so leakage-free) profile ([`spectrum::periodogram_psd`]
    /// with "sampling rate" 1/dx, so the axis is cycles/m) integrated over the band edges with
    /// partial-bin weighting ([`spectrum::integrate_psd`]).
    ///
    /// # Errors
    /// Never for a profile made by [`RoughnessPsd::synthesize`]; a spectral error otherwise.
    pub fn band_levels_db(&self, indices: &[i32]) -> Result<Vec<f64>, spectrum::SpectrumError> {
        let psd = spectrum::periodogram_psd(&self.samples_m, 1.0 / self.dx_m)?;
        indices
            .iter()
            .map(|&n| {
                let b = wavenumber_band(n);
                spectrum::integrate_psd(&psd.frequencies_hz, &psd.psd, b.lower, b.upper)
                    .map(|ms| spectrum::level_db(Quantity::Roughness, ms))
            })
            .collect()
    }
}

/// The splitmix64 generator (S. Vigna, public domain reference `splitmix64.c`): a 64-bit state
/// advanced by the golden-ratio increment and mixed; deterministic on every platform (native and
/// wasm), used for the random phases of the profile.
#[derive(Clone, Debug)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator with this seed.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// Next 64-bit output.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1) with 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}
