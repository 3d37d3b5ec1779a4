//! Rail/wheel roughness: band spectra, contact filters, profile synthesis (docs/theory.md §0.3, §5; paper §2.4).
//!
//! **Bands.** Roughness is given in third-octave wavelength bands, levels `L` in dB re 1 µm. Bands are
//! base 10 in wavenumber `κ = 1/λ` (cycles/m): band n has centre `κ_c = 10^(n/10)` m⁻¹ and edges
//! `κ_c·10^(±1/20)`; the nominal wavelengths are the preferred numbers (n = −3 is "2000 mm",
//! κ_c = 0.501 m⁻¹; n = 31 is "0.8 mm"). Only n = −3 … 31 (2000 mm … 0.8 mm) are used.
//!
//! **Spectra.** [`RoughnessBands::iso3095`]: the ISO 3095:2013 / TSI limit with an offset (default
//! +3 dB), 17.1 dB flat from 2000 mm to 400 mm and the CNOSSOS-EU class E extension to 0.8 mm, exactly
//! as docs/theory.md §0.3; [`RoughnessBands::smooth`]; [`RoughnessBands::from_wavelengths_mm`] (user bands).
//!
//! **Contact filters** ([`ContactFilter`], applied to the roughness *level*, i.e. to the PSD in dB):
//! none; the CNOSSOS-EU A3 contact filter of a 920 mm wheel, interpolated linearly in load (in dB);
//! and the analytic `H(ka) = 3 j1(ka)/(ka) = 3(sin x − x cos x)/x³`, `x = ka`, `k = 2πκ`, the
//! roughness averaged over the Hertz half-length `a` along the rail at the preload (the
//! transform of the parabolic weight `(3/4a)(1 − s²/a²)`, |s| < a), applied as `|H|²` to the PSD.
//!
//! **PSD** ([`RoughnessPsd`], docs/theory.md §5): each band's mean square `10^(L/10)` µm² spread evenly
//! over its wavenumber width, nothing outside the bands (in particular nothing beyond the 2000 mm
//! band), times the contact filter: `S_κ(κ)` in m²/(cycle/m) = m³, one-sided. In frequency at speed
//! v, `S_rr(f) = S_κ(f/v)/v` (m²/Hz); the band mean square at `f_c = v/λ_c` is the same number.
//!
//! **Synthesis** ([`RoughnessPsd::synthesize`]): a profile sampled at `dx = vΔt`, periodic over a
//! power-of-two FFT length, with deterministic bin amplitudes (the PSD integrated over each bin)
//! and random phases from a seeded [`SplitMix64`]; inverse FFT; metres, positive where material
//! stands up (docs/theory.md §0.1).

use crate::spectrum::{self, Quantity};
use num_complex::Complex64;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::fmt;

/// First and last wavenumber band numbers used: n = −3 (2000 mm) … 31 (0.8 mm).
pub const FIRST_BAND: i32 = -3;
/// Last wavenumber band number used (0.8 mm).
pub const LAST_BAND: i32 = 31;

/// An invalid roughness input.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum RoughnessError {
    /// A scalar argument out of range.
    InvalidArgument { name: &'static str, unit: &'static str, value: f64, allowed: &'static str },
    /// A user band spectrum that cannot be used.
    InvalidSpectrum { message: String },
}

impl fmt::Display for RoughnessError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RoughnessError::InvalidArgument { name, unit, value, allowed } => {
                let value = crate::input::display_number(*value);
                write!(f, "{name} = {value} {unit} is out of range: allowed {allowed}")
            }
            RoughnessError::InvalidSpectrum { message } => write!(f, "roughness spectrum: {message}"),
        }
    }
}

impl std::error::Error for RoughnessError {}

/// One third-octave wavenumber band (cycles/m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WavenumberBand {
    /// Band number n: `κ_c = 10^(n/10)` m⁻¹.
    pub index: i32,
    /// Centre wavenumber κ_c (cycles/m).
    pub centre: f64,
    /// Lower edge `κ_c 10^(−1/20)` (cycles/m).
    pub lower: f64,
    /// Upper edge `κ_c 10^(1/20)` (cycles/m).
    pub upper: f64,
    /// Nominal wavelength (mm): 2000, 1600, …, 3.15, …, 0.8.
    pub nominal_wavelength_mm: f64,
}

/// Wavenumber band number n (`κ_c = 10^(n/10)` cycles/m).
pub fn wavenumber_band(index: i32) -> WavenumberBand {
    let centre = 10f64.powf(index as f64 / 10.0);
    WavenumberBand {
        index,
        centre,
        lower: centre * 10f64.powf(-0.05),
        upper: centre * 10f64.powf(0.05),
        nominal_wavelength_mm: spectrum::preferred_nominal(1000.0 / centre),
    }
}

/// The band number of a (nominal or exact) wavelength in mm: `round(10 lg(1000/λ_mm))`.
///
/// # Errors
/// A wavelength that is not finite and positive, or more than 0.1 band (≈ 2.3 %) from a band centre.
pub fn wavenumber_band_index(wavelength_mm: f64) -> Result<i32, RoughnessError> {
    if !(wavelength_mm.is_finite() && wavelength_mm > 0.0) {
        return Err(RoughnessError::InvalidArgument {
            name: "wavelength",
            unit: "mm",
            value: wavelength_mm,
            allowed: "> 0",
        });
    }
    let x = 10.0 * (1000.0 / wavelength_mm).log10();
    let n = x.round();
    if (x - n).abs() > 0.1 {
        return Err(RoughnessError::InvalidSpectrum {
            message: format!("{} mm is not a third-octave wavelength band centre", crate::input::display_number(wavelength_mm)),
        });
    }
    Ok(n as i32)
}

/// ISO 3095:2013 / TSI limit, dB re 1 µm, bands n = −3 (2000 mm) … 31 (0.8 mm), docs/theory.md §0.3:
/// 17.1 dB flat 2000 … 400 mm, the ISO 3095 table 315 … 3.15 mm, the CNOSSOS-EU class E
/// extension 2.5 … 0.8 mm. (The same numbers are CNOSSOS-EU Table G-1b column "E" as replaced by
/// Delegated Directive (EU) 2021/1226.)
pub const ISO3095_LIMIT_DB: [f64; 35] = [
    17.1, 17.1, 17.1, 17.1, 17.1, 17.1, 17.1, 17.1, // 2000, 1600, 1250, 1000, 800, 630, 500, 400
    15.0, 13.0, 11.0, 9.0, 7.0, 4.9, 2.9, 0.9, // 315, 250, 200, 160, 125, 100, 80, 63
    -1.1, -3.2, -5.0, -5.6, -6.2, -6.8, -7.4, -8.0, // 50, 40, 31.5, 25, 20, 16, 12.5, 10
    -8.6, -9.2, -9.8, -10.4, -11.0, // 8, 6.3, 5, 4, 3.15
    -11.6, -12.2, -12.8, -13.4, -14.0, -14.0, // 2.5, 2, 1.6, 1.25, 1, 0.8 (CNOSSOS-EU class E)
];

/// CNOSSOS-EU A3 contact filter for a 920 mm wheel (dB), bands n = −3 (2000 mm) … 31 (0.8 mm), rows
/// for wheel loads 25, 50 and 100 kN.
///
/// Source: Commission Directive (EU) 2015/996, Annex II, Appendix G, contact-filter table (A_3,i),
/// **as replaced by Commission Delegated Directive (EU) 2021/1226** (Annex point (20)(b), which reads
/// "wheel load" where 2015/996 read "axle load", re-ordered the columns and changed the values, and
/// numbers the table G-2 in the consolidated text 02002L0049). The numbers were transcribed from two
/// independent public machine-readable copies that agree digit for digit: Université Gustave Eiffel,
/// NoiseModelling, `noisemodelling-emission/src/main/resources/org/noise_planet/noisemodelling/
/// emission/railway/RailwayCnossosEU_2020.json` (`Vehicle.ContactFilter` entries "Wheel load 25kN /
/// 50kN / 100kN wheel diameter 920mm", wavelengths 2000 → 0.8 mm), and the CNOSSOS-EU railway
/// emission module of jmrplens/phonometry (`_TABLE_G2`, keyed by (wheel load kN, diameter mm)). The
/// original 2015/996 values (before the 2021 replacement) were not available and are not used.
pub const CNOSSOS_A3_920MM_DB: [(f64, [f64; 35]); 3] = [
    (
        25e3,
        [
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, //
            -0.1, -0.3, -0.5, -1.1, -1.8, -3.3, -5.3, -7.9, -12.8, -16.8, -17.7, -18.2, -20.5, -22.0,
            -22.8, -24.2, -24.5, -25.0, -27.4, -28.2, -29.0,
        ],
    ),
    (
        50e3,
        [
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, //
            -0.1, -0.1, -0.3, -0.6, -1.1, -1.3, -3.5, -5.3, -8.0, -12.0, -16.8, -17.7, -18.0, -21.5,
            -21.8, -22.8, -24.0, -24.5, -25.0, -27.3, -28.1, -28.9, -29.7,
        ],
    ),
    (
        100e3,
        [
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, //
            -0.1, -0.2, -0.3, -0.6, -1.0, -1.8, -3.2, -5.4, -8.7, -12.2, -16.7, -17.7, -17.8, -20.7,
            -22.1, -22.8, -24.0, -24.5, -24.7, -27.0, -27.8, -28.6, -29.4, -30.2,
        ],
    ),
];

/// CNOSSOS-EU A3 contact filter (dB, ≤ 0) of a 920 mm wheel at wheel load `wheel_load_n` (N) in band n:
/// linear interpolation in load, in dB, between the tabulated 25, 50 and 100 kN rows (docs/theory.md §0.3:
/// the 50 and 100 kN rows for the default 85 kN, `A = A50 + (A100 − A50)(P − 50 kN)/50 kN`), held
/// constant below 25 kN and above 100 kN (no extrapolation). `None` outside n = −3 … 31.
pub fn cnossos_contact_filter_db(wheel_load_n: f64, band_index: i32) -> Option<f64> {
    if !(FIRST_BAND..=LAST_BAND).contains(&band_index) {
        return None;
    }
    let i = (band_index - FIRST_BAND) as usize;
    let rows = &CNOSSOS_A3_920MM_DB;
    let p = wheel_load_n.clamp(rows[0].0, rows[rows.len() - 1].0);
    for w in rows.windows(2) {
        let ((p0, r0), (p1, r1)) = (&w[0], &w[1]);
        if p <= *p1 {
            let t = (p - p0) / (p1 - p0);
            return Some(r0[i] + t * (r1[i] - r0[i]));
        }
    }
    Some(rows[rows.len() - 1].1[i])
}

/// The analytic contact-filter amplitude `3 j1(x)/x = 3(sin x − x cos x)/x³` (–), `x = ka`; 1 at
/// x = 0 (power series `1 − x²/10 + x⁴/280 − x⁶/15120 + x⁸/1330560` for |x| < 0.3).
pub fn analytic_contact_filter_amplitude(x: f64) -> f64 {
    if x.abs() < 0.3 {
        let x2 = x * x;
        1.0 - x2 / 10.0 + x2 * x2 / 280.0 - x2 * x2 * x2 / 15120.0 + x2 * x2 * x2 * x2 / 1_330_560.0
    } else {
        3.0 * (x.sin() - x * x.cos()) / (x * x * x)
    }
}

/// Which contact filter, as a parameter (docs/theory.md §0.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ContactFilterKind {
    /// No filter (0 dB).
    None,
    /// CNOSSOS-EU A3, 920 mm wheel, interpolated in load (default).
    Cnossos,
    /// `|3 j1(ka)/(ka)|²` with the Hertz half-length a along the rail at the preload.
    Analytic,
}

/// A contact filter ready to apply.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ContactFilter {
    /// 0 dB.
    None,
    /// CNOSSOS-EU A3 of a 920 mm wheel at this wheel load (N); constant within each band.
    Cnossos { wheel_load_n: f64 },
    /// Analytic averaging over the Hertz half-length a (m) along the rail.
    Analytic { half_length_m: f64 },
}

impl ContactFilter {
    /// The filter of a kind at wheel load `wheel_load_n` (N) with contact half-length along the rail
    /// `half_length_m` (m, used by `Analytic` only; [`crate::contact::HertzContact::ellipse`] at the
    /// preload).
    pub fn from_kind(kind: ContactFilterKind, wheel_load_n: f64, half_length_m: f64) -> Self {
        match kind {
            ContactFilterKind::None => ContactFilter::None,
            ContactFilterKind::Cnossos => ContactFilter::Cnossos { wheel_load_n },
            ContactFilterKind::Analytic => ContactFilter::Analytic { half_length_m },
        }
    }

    /// Power gain (–) at wavenumber κ (cycles/m) inside band n: 1; `10^(A_n/10)`; `|H(2πκa)|²`.
    fn gain_in_band(&self, band_index: i32, kappa: f64) -> f64 {
        match *self {
            ContactFilter::None => 1.0,
            ContactFilter::Cnossos { wheel_load_n } => {
                10f64.powf(cnossos_contact_filter_db(wheel_load_n, band_index).unwrap_or(0.0) / 10.0)
            }
            ContactFilter::Analytic { half_length_m } => {
                let h = analytic_contact_filter_amplitude(2.0 * PI * kappa * half_length_m);
                h * h
            }
        }
    }

    /// Power gain at wavenumber κ (cycles/m) (–); outside bands −3 … 31 the CNOSSOS filter is 1.
    pub fn power_gain(&self, kappa: f64) -> f64 {
        let n = (10.0 * kappa.log10()).round() as i32;
        self.gain_in_band(n, kappa)
    }

    /// `∫_{lo}^{hi} gain dκ` within band n (cycles/m): exact for the band-constant filters, composite
    /// 8-point Gauss–Legendre with `Δ(ka) ≤ 0.5` per panel for the analytic one (relative error
    /// < 1e-12).
    fn gain_integral(&self, band_index: i32, lo: f64, hi: f64) -> f64 {
        match *self {
            ContactFilter::None | ContactFilter::Cnossos { .. } => self.gain_in_band(band_index, lo) * (hi - lo),
            ContactFilter::Analytic { half_length_m } => {
                let span = 2.0 * PI * (hi - lo) * half_length_m;
                let panels = ((span / 0.5).ceil() as usize).max(1);
                let h = (hi - lo) / panels as f64;
                (0..panels)
                    .map(|p| crate::numerics::integrate_gauss_legendre_8(|k| self.gain_in_band(band_index, k), lo + p as f64 * h, lo + (p + 1) as f64 * h))
                    .sum()
            }
        }
    }

    /// Band value in dB (≤ 0): for the analytic filter the band mean of `|H|²` over the band's
    /// wavenumber width (which is what the band level of a filtered, evenly spread band sees).
    pub fn band_attenuation_db(&self, band_index: i32) -> f64 {
        let b = wavenumber_band(band_index);
        10.0 * (self.gain_integral(band_index, b.lower, b.upper) / (b.upper - b.lower)).log10()
    }
}

/// A roughness spectrum in third-octave wavenumber bands, levels in dB re 1 µm (docs/theory.md §0.3).
#[derive(Clone, Debug, PartialEq)]
pub struct RoughnessBands {
    /// (band number n, level dB re 1 µm), n ascending (wavelength descending), unique.
    bands: Vec<(i32, f64)>,
}

impl RoughnessBands {
    /// The ISO 3095:2013 / TSI limit plus `offset_db` in every band ([`ISO3095_LIMIT_DB`]); the
    /// paper uses +3 dB (default) and −10 dB.
    pub fn iso3095(offset_db: f64) -> Self {
        Self {
            bands: ISO3095_LIMIT_DB
                .iter()
                .enumerate()
                .map(|(i, l)| (FIRST_BAND + i as i32, l + offset_db))
                .collect(),
        }
    }

    /// A perfectly smooth rail: no bands, zero PSD.
    pub fn smooth() -> Self {
        Self { bands: Vec::new() }
    }

    /// A user spectrum: wavelength band centres (mm, nominal or exact) and levels (dB re 1 µm).
    /// Bands may come in any order and need not be contiguous; missing bands carry nothing.
    ///
    /// # Errors
    /// Different lengths; a non-finite level; a wavelength that is not a band centre; a band
    /// outside 2000 mm … 0.8 mm (docs/theory.md §5: nothing beyond the 2000 mm band); a repeated band.
    pub fn from_wavelengths_mm(wavelengths_mm: &[f64], levels_db: &[f64]) -> Result<Self, RoughnessError> {
        if wavelengths_mm.len() != levels_db.len() {
            return Err(RoughnessError::InvalidSpectrum {
                message: format!("{} wavelengths but {} levels", wavelengths_mm.len(), levels_db.len()),
            });
        }
        let mut bands = Vec::with_capacity(levels_db.len());
        for (&w, &l) in wavelengths_mm.iter().zip(levels_db) {
            let n = wavenumber_band_index(w)?;
            if !(FIRST_BAND..=LAST_BAND).contains(&n) {
                return Err(RoughnessError::InvalidSpectrum {
                    message: format!("band {} mm is outside 2000 mm … 0.8 mm", crate::input::display_number(w)),
                });
            }
            if !l.is_finite() {
                return Err(RoughnessError::InvalidSpectrum { message: format!("level at {w} mm is not finite") });
            }
            bands.push((n, l));
        }
        bands.sort_by_key(|b| b.0);
        if let Some(w) = bands.windows(2).find(|w| w[0].0 == w[1].0) {
            return Err(RoughnessError::InvalidSpectrum {
                message: format!("band {} mm given twice", wavenumber_band(w[0].0).nominal_wavelength_mm),
            });
        }
        Ok(Self { bands })
    }

    /// (band number, level dB re 1 µm) pairs, wavelength descending.
    pub fn bands(&self) -> &[(i32, f64)] {
        &self.bands
    }

    /// Nominal wavelengths (mm) of the bands, descending.
    pub fn wavelengths_mm(&self) -> Vec<f64> {
        self.bands.iter().map(|b| wavenumber_band(b.0).nominal_wavelength_mm).collect()
    }

    /// Levels (dB re 1 µm), in the order of [`RoughnessBands::wavelengths_mm`].
    pub fn levels_db(&self) -> Vec<f64> {
        self.bands.iter().map(|b| b.1).collect()
    }
}

/// The one-sided wavenumber PSD of a band spectrum after a contact filter (docs/theory.md §5).
#[derive(Clone, Debug, PartialEq)]
pub struct RoughnessPsd {
    /// (band, unfiltered density m³ = m²/(cycle/m)), wavelength descending.
    bands: Vec<(WavenumberBand, f64)>,
    filter: ContactFilter,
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
            .collect();
        Self { bands, filter }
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
            .filter_map(|(b, s)| {
                let (a, c) = (lo.max(b.lower), hi.min(b.upper));
                (c > a).then(|| s * self.filter.gain_integral(b.index, a, c))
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

/// Which band spectrum, as a parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RoughnessSpectrumKind {
    /// ISO 3095:2013 / TSI limit plus `offset_db` (default).
    Iso3095,
    /// A perfectly smooth rail.
    Smooth,
    /// `custom_wavelengths_mm` / `custom_levels_db`.
    Custom,
}

/// Roughness parameters (the `roughness` section of `Params`; docs/theory.md §0.3, §5).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RoughnessParams {
    /// `iso3095` (default), `smooth` or `custom`.
    pub spectrum: RoughnessSpectrumKind,
    /// Offset added to the ISO 3095 limit (dB); docs/theory.md §0.3 default +3 (the paper also uses −10).
    /// Not applied to a custom spectrum.
    pub offset_db: f64,
    /// Custom spectrum: wavelength band centres (mm), 2000 … 0.8.
    pub custom_wavelengths_mm: Vec<f64>,
    /// Custom spectrum: levels (dB re 1 µm), one per wavelength.
    pub custom_levels_db: Vec<f64>,
    /// `cnossos` (default), `analytic` or `none`.
    pub contact_filter: ContactFilterKind,
    /// Seed of the random phases.
    pub seed: u64,
}

impl Default for RoughnessParams {
    fn default() -> Self {
        Self {
            spectrum: RoughnessSpectrumKind::Iso3095,
            offset_db: 3.0,
            custom_wavelengths_mm: Vec::new(),
            custom_levels_db: Vec::new(),
            contact_filter: ContactFilterKind::Cnossos,
            seed: 1,
        }
    }
}

impl RoughnessParams {
    /// The band spectrum these parameters select.
    ///
    /// # Errors
    /// A non-finite offset (`roughness.offset_db`, outside ±60 dB); an invalid custom spectrum.
    pub fn bands(&self) -> Result<RoughnessBands, RoughnessError> {
        if !(self.offset_db.is_finite() && self.offset_db.abs() <= 60.0) {
            return Err(RoughnessError::InvalidArgument {
                name: "roughness.offset_db",
                unit: "dB",
                value: self.offset_db,
                allowed: "−60 … 60",
            });
        }
        Ok(match self.spectrum {
            RoughnessSpectrumKind::Iso3095 => RoughnessBands::iso3095(self.offset_db),
            RoughnessSpectrumKind::Smooth => RoughnessBands::smooth(),
            RoughnessSpectrumKind::Custom => {
                RoughnessBands::from_wavelengths_mm(&self.custom_wavelengths_mm, &self.custom_levels_db)?
            }
        })
    }

    /// Check the parameters ([`RoughnessParams::bands`]).
    ///
    /// # Errors
    /// As [`RoughnessParams::bands`].
    pub fn validate(&self) -> Result<(), RoughnessError> {
        self.bands().map(|_| ())
    }

    /// The filtered PSD at wheel load `wheel_load_n` (N) with contact half-length along the rail
    /// `half_length_m` (m) at that load.
    ///
    /// # Errors
    /// As [`RoughnessParams::bands`].
    pub fn psd(&self, wheel_load_n: f64, half_length_m: f64) -> Result<RoughnessPsd, RoughnessError> {
        let filter = ContactFilter::from_kind(self.contact_filter, wheel_load_n, half_length_m);
        Ok(RoughnessPsd::new(&self.bands()?, filter))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix64_matches_the_reference_sequence_for_seed_zero() {
        let mut r = SplitMix64::new(0);
        assert_eq!(r.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(r.next_u64(), 0x6E78_9E6A_A1B9_65F4);
    }

    #[test]
    fn nominal_wavelengths_run_from_2000_to_0_8_mm() {
        let got: Vec<f64> = (FIRST_BAND..=LAST_BAND).map(|n| wavenumber_band(n).nominal_wavelength_mm).collect();
        assert_eq!(got[0], 2000.0);
        assert_eq!(got[8], 315.0);
        assert_eq!(got[28], 3.15);
        assert_eq!(got[34], 0.8);
        assert_eq!(wavenumber_band_index(31.5).unwrap(), 15);
    }
}
