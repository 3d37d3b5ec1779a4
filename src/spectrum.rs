//! Spectral estimation, third-octave bands, A-weighting and levels (docs/theory.md §0.1, §7).
//!
//! - [`welch_psd`]: one-sided Welch PSD (Hann window, 50 % overlap, record mean removed), normalised so
//!   that `Σ_k PSD_k Δf = variance` (Parseval); [`periodogram_psd`]: the same with one rectangular
//!   segment over the whole record, exact for a signal that is periodic over the record (a synthesised
//!   roughness profile, a steady periodic response).
//! - Third-octave bands, base 10 (IEC 61260-1): centre `f_c = 1000·10^(n/10)` Hz, edges
//!   `f_c·10^(±1/20)`; [`band_mean_squares`] integrates a narrow-band PSD over the band edges with
//!   partial-bin weighting, so that contiguous bands conserve energy exactly.
//! - [`a_weighting_db`]: IEC 61672-1 Annex E, `A(f) = 20 lg R_A(f) − A1000`.
//! - [`level_db`] / [`from_level_db`] with the references of docs/theory.md §0.1, and [`energetic_sum_db`].
//!
//! The band functions do not care what the axis is: the same code serves frequency (Hz) and
//! wavenumber (cycles/m, roughness, see `roughness`).

use num_complex::Complex64;
use std::fmt;

/// An input that the spectral functions cannot use.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum SpectrumError {
    /// The record is shorter than one segment.
    TooShort { samples: usize, segment: usize },
    /// A segment length that is odd or below 4.
    InvalidSegment { segment: usize },
    /// A sampling rate or other scalar that is not finite and positive.
    InvalidScalar { what: &'static str, value: f64 },
    /// Arrays of different lengths, an empty array, a non-finite value or an axis that does not
    /// increase strictly.
    InvalidArray { what: &'static str, message: String },
}

impl fmt::Display for SpectrumError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SpectrumError::TooShort { samples, segment } => {
                write!(f, "record of {samples} samples is shorter than one segment of {segment}")
            }
            SpectrumError::InvalidSegment { segment } => {
                write!(f, "segment length {segment} must be even and at least 4")
            }
            SpectrumError::InvalidScalar { what, value } => {
                write!(f, "{what} = {value} must be finite and positive")
            }
            SpectrumError::InvalidArray { what, message } => write!(f, "{what}: {message}"),
        }
    }
}

impl std::error::Error for SpectrumError {}

/// A one-sided power spectral density on the uniform grid `f_k = k·Δf`, `k = 0 … ⌊N/2⌋`.
///
/// Convention (as scipy.signal.welch): every bin except DC and (for even N) Nyquist is doubled, so
/// `Σ_k psd[k]·resolution_hz` is the variance of the (windowed) record; each bin stands for the
/// interval `[f_k − Δf/2, f_k + Δf/2]` in [`band_mean_squares`].
#[derive(Clone, Debug, PartialEq)]
pub struct Psd {
    /// Bin frequencies `k·fs/N` (Hz, or cycles/m when the "sampling rate" is 1/dx).
    pub frequencies_hz: Vec<f64>,
    /// One-sided PSD (unit²/Hz).
    pub psd: Vec<f64>,
    /// Bin spacing Δf = fs/N (Hz).
    pub resolution_hz: f64,
    /// Number of averaged segments.
    pub segments: usize,
}

impl Psd {
    /// `Σ_k PSD_k Δf` (unit²): the variance for a mean-removed record (Parseval).
    pub fn total_power(&self) -> f64 {
        self.psd.iter().sum::<f64>() * self.resolution_hz
    }
}

fn check_signal(signal: &[f64], sample_rate_hz: f64) -> Result<(), SpectrumError> {
    if !(sample_rate_hz.is_finite() && sample_rate_hz > 0.0) {
        return Err(SpectrumError::InvalidScalar { what: "sample_rate_hz", value: sample_rate_hz });
    }
    if let Some(i) = signal.iter().position(|x| !x.is_finite()) {
        return Err(SpectrumError::InvalidArray { what: "signal", message: format!("sample {i} is not finite") });
    }
    Ok(())
}

/// One-sided Welch PSD estimate (docs/theory.md §0.1).
///
/// The record mean is removed; the record is cut into segments of `segment_len` samples with 50 %
/// overlap (hop `segment_len/2`, a trailing partial segment is dropped); each is multiplied by the
/// periodic Hann window `w_n = ½(1 − cos(2πn/N))` and transformed, and
///
/// `PSD_k = c_k / (fs Σ_n w_n²) · (1/K) Σ_s |X_{s,k}|²`, `c_k = 1` at DC and Nyquist, 2 otherwise,
///
/// so that `Σ_k PSD_k Δf` is the mean over segments of `Σ_n (x_n w_n)² / Σ_n w_n²`, which for a
/// stationary signal is its variance (Parseval). Units: `signal` in any unit u, `sample_rate_hz` in
/// Hz; the PSD is in u²/Hz on `f_k = k·fs/N`, `k = 0 … N/2`.
///
/// # Errors
/// [`SpectrumError::InvalidSegment`] for an odd `segment_len` or one below 4;
/// [`SpectrumError::TooShort`] if the record is shorter than one segment; invalid scalars or
/// non-finite samples.
pub fn welch_psd(signal: &[f64], sample_rate_hz: f64, segment_len: usize) -> Result<Psd, SpectrumError> {
    check_signal(signal, sample_rate_hz)?;
    if segment_len < 4 || !segment_len.is_multiple_of(2) {
        return Err(SpectrumError::InvalidSegment { segment: segment_len });
    }
    if signal.len() < segment_len {
        return Err(SpectrumError::TooShort { samples: signal.len(), segment: segment_len });
    }
    let n = segment_len;
    let mean = signal.iter().sum::<f64>() / signal.len() as f64;
    let window: Vec<f64> =
        (0..n).map(|i| 0.5 * (1.0 - (2.0 * std::f64::consts::PI * i as f64 / n as f64).cos())).collect();
    let window_power: f64 = window.iter().map(|w| w * w).sum();
    let hop = n / 2;
    let segments = (signal.len() - n) / hop + 1;
    let fft = crate::numerics::fft_forward(n);
    let mut acc = vec![0.0; n / 2 + 1];
    let mut buf = vec![Complex64::new(0.0, 0.0); n];
    for s in 0..segments {
        let seg = &signal[s * hop..s * hop + n];
        for ((b, x), w) in buf.iter_mut().zip(seg).zip(&window) {
            *b = Complex64::new((x - mean) * w, 0.0);
        }
        fft.process(&mut buf);
        for (a, b) in acc.iter_mut().zip(&buf) {
            *a += b.norm_sqr();
        }
    }
    let norm = 1.0 / (sample_rate_hz * window_power * segments as f64);
    let psd: Vec<f64> =
        acc.iter().enumerate().map(|(k, a)| a * norm * if k == 0 || k == n / 2 { 1.0 } else { 2.0 }).collect();
    Ok(Psd {
        frequencies_hz: welch_frequencies_hz(sample_rate_hz, segment_len),
        psd,
        resolution_hz: sample_rate_hz / n as f64,
        segments,
    })
}

/// The frequencies (Hz) of [`welch_psd`] with segments of `segment_len` (even) samples at
/// `sample_rate_hz`: `k f_s/n`, k = 0 … n/2.
pub fn welch_frequencies_hz(sample_rate_hz: f64, segment_len: usize) -> Vec<f64> {
    let df = sample_rate_hz / segment_len as f64;
    (0..=segment_len / 2).map(|k| k as f64 * df).collect()
}

/// One-sided periodogram of the whole record with a rectangular window (record mean removed),
/// `PSD_k = c_k |X_k|² / (fs N)` with `c_k` as in [`welch_psd`] (no Nyquist bin for odd N).
///
/// For a record that is exactly periodic over its length (a synthesised roughness profile, a steady
/// response over whole periods) there is no leakage: each bin holds exactly the power of its
/// harmonic, and `Σ_k PSD_k Δf` equals the variance exactly. Units as [`welch_psd`].
///
/// # Errors
/// Fewer than 2 samples ([`SpectrumError::TooShort`]); invalid scalars or non-finite samples.
pub fn periodogram_psd(signal: &[f64], sample_rate_hz: f64) -> Result<Psd, SpectrumError> {
    check_signal(signal, sample_rate_hz)?;
    let n = signal.len();
    if n < 2 {
        return Err(SpectrumError::TooShort { samples: n, segment: 2 });
    }
    let mean = signal.iter().sum::<f64>() / n as f64;
    let mut buf: Vec<Complex64> = signal.iter().map(|x| Complex64::new(x - mean, 0.0)).collect();
    crate::numerics::fft_forward(n).process(&mut buf);
    let norm = 1.0 / (sample_rate_hz * n as f64);
    let last = n / 2;
    let psd: Vec<f64> = (0..=last)
        .map(|k| {
            let single = k == 0 || (n.is_multiple_of(2) && k == last);
            buf[k].norm_sqr() * norm * if single { 1.0 } else { 2.0 }
        })
        .collect();
    let df = sample_rate_hz / n as f64;
    Ok(Psd { frequencies_hz: (0..=last).map(|k| k as f64 * df).collect(), psd, resolution_hz: df, segments: 1 })
}

/// One third-octave band, base 10 (docs/theory.md §0.1): band number n, centre `r·10^(n/10)` for the
/// axis' reference r, edges `centre·10^(±1/20)`. The one band type of the crate: frequency bands
/// ([`third_octave_band`], Hz, r = 1 kHz) and the roughness' wavenumber bands
/// ([`crate::roughness::wavenumber_band`], cycles/m, r = 1 m⁻¹).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThirdOctaveBand {
    /// Band number n (frequency: n = 0 is 1 kHz, n = −13 is 50 Hz; wavenumber: n = −3 is 2000 mm).
    pub index: i32,
    /// Exact centre, in the axis' unit (Hz or cycles/m).
    pub centre: f64,
    /// Lower edge `centre·10^(−1/20)`.
    pub lower: f64,
    /// Upper edge `centre·10^(1/20)`.
    pub upper: f64,
    /// Nominal centre: the preferred number of IEC 61260-1 nearest the exact centre (50, 63, 80,
    /// 100, …, 1000, 1250, … Hz for frequency bands).
    pub nominal: f64,
}

impl ThirdOctaveBand {
    /// Band n of an axis whose band 0 is centred on `reference` (1000 Hz, or 1 cycle/m).
    pub fn new(index: i32, reference: f64) -> ThirdOctaveBand {
        let centre = reference * 10f64.powf(index as f64 / 10.0);
        ThirdOctaveBand {
            index,
            centre,
            lower: centre * 10f64.powf(-0.05),
            upper: centre * 10f64.powf(0.05),
            nominal: preferred_nominal(centre),
        }
    }

    /// For a wavenumber band (cycles/m): its nominal wavelength in mm, the preferred number nearest
    /// `1000/centre` (2000, 1600, …, 3.15, …, 0.8), as roughness spectra are tabulated.
    pub fn nominal_wavelength_mm(&self) -> f64 {
        preferred_nominal(1000.0 / self.centre)
    }
}

/// The frequency band number n (`f_c = 1000·10^(n/10)` Hz).
pub fn third_octave_band(index: i32) -> ThirdOctaveBand {
    ThirdOctaveBand::new(index, 1000.0)
}

/// Exact band centre `1000·10^(n/10)` Hz (docs/theory.md §0.1).
pub fn third_octave_centre_hz(index: i32) -> f64 {
    1000.0 * 10f64.powf(index as f64 / 10.0)
}

/// The band number whose nominal (or exact) centre is `frequency_hz`: `round(10 lg(f/1000))`.
///
/// # Errors
/// A frequency that is not finite and positive, or one more than 0.1 band (≈ 2.3 %) away from any
/// band centre (so that 1000 Hz and 1 kHz's nominal neighbours map, but 1100 Hz does not).
pub fn third_octave_index(frequency_hz: f64) -> Result<i32, SpectrumError> {
    if !(frequency_hz.is_finite() && frequency_hz > 0.0) {
        return Err(SpectrumError::InvalidScalar { what: "frequency_hz", value: frequency_hz });
    }
    let x = 10.0 * (frequency_hz / 1000.0).log10();
    let n = x.round();
    if (x - n).abs() > 0.1 {
        return Err(SpectrumError::InvalidArray {
            what: "frequency_hz",
            message: format!("{frequency_hz} is not a third-octave band centre"),
        });
    }
    Ok(n as i32)
}

/// The bands whose nominal centres run from `lowest_nominal_hz` to `highest_nominal_hz` inclusive
/// (e.g. 50 Hz … 5 kHz for L_WA, docs/theory.md §7).
///
/// ```
/// let bands = rollnoise::spectrum::third_octave_bands(50.0, 5000.0).unwrap();
/// assert_eq!(bands.len(), 21);
/// assert_eq!((bands[0].nominal, bands[20].nominal), (50.0, 5000.0));
/// assert!((bands[10].centre - 501.19).abs() < 0.01); // exact base-10 centre of "500 Hz"
/// ```
///
/// # Errors
/// As [`third_octave_index`] for either end; the lower end above the upper.
pub fn third_octave_bands(
    lowest_nominal_hz: f64,
    highest_nominal_hz: f64,
) -> Result<Vec<ThirdOctaveBand>, SpectrumError> {
    let lo = third_octave_index(lowest_nominal_hz)?;
    let hi = third_octave_index(highest_nominal_hz)?;
    if lo > hi {
        return Err(SpectrumError::InvalidArray {
            what: "band range",
            message: format!("{lowest_nominal_hz} is above {highest_nominal_hz}"),
        });
    }
    Ok((lo..=hi).map(third_octave_band).collect())
}

/// The preferred (nominal) value of IEC 61260-1 / ISO 266 closest to `x` on a log scale, from the
/// series 1, 1.25, 1.6, 2, 2.5, 3.15, 4, 5, 6.3, 8 × 10^k: 1000·10^(−13/10) = 50.12 → 50,
/// 10^(5/10)·1000 = 3162 → 3150. Used for frequency (Hz) and wavelength (mm) labels alike.
pub fn preferred_nominal(x: f64) -> f64 {
    const SERIES: [f64; 11] = [1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0, 10.0];
    if !(x.is_finite() && x > 0.0) {
        return f64::NAN;
    }
    let decade = x.log10().floor();
    let scale = 10f64.powf(decade);
    let m = x / scale;
    let best = SERIES
        .iter()
        .copied()
        .min_by(|a, b| (m / a).ln().abs().total_cmp(&(m / b).ln().abs()))
        .expect("non-empty series");
    // Round away the representation error of 10^k (e.g. 0.8 rather than 0.8000000000000002).
    let v = best * scale;
    let digits = 4 - v.log10().floor() as i32;
    let q = 10f64.powi(digits);
    (v * q).round() / q
}

/// A short label for a nominal value: "50", "31.5", "1k", "1.25k", "12.5k", "0.8".
pub fn nominal_label(nominal: f64) -> String {
    fn trim(x: f64) -> String {
        let s = format!("{x:.3}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    }
    if nominal >= 1000.0 {
        format!("{}k", trim(nominal / 1000.0))
    } else {
        trim(nominal)
    }
}

/// Check a strictly increasing, finite axis with matching values.
fn check_axis(axis: &[f64], values: &[f64]) -> Result<(), SpectrumError> {
    if axis.is_empty() || axis.len() != values.len() {
        return Err(SpectrumError::InvalidArray {
            what: "frequencies/psd",
            message: format!("lengths {} and {} must be equal and non-zero", axis.len(), values.len()),
        });
    }
    if axis.iter().chain(values).any(|x| !x.is_finite()) {
        return Err(SpectrumError::InvalidArray { what: "frequencies/psd", message: "non-finite value".into() });
    }
    if axis.windows(2).any(|w| w[1] <= w[0]) {
        return Err(SpectrumError::InvalidArray { what: "frequencies", message: "must increase strictly".into() });
    }
    Ok(())
}

/// Cell edges of a narrow-band grid: midpoints between neighbours, the outer cells symmetric about
/// their points (a uniform grid `k·Δf` gives `[f_k − Δf/2, f_k + Δf/2]` for every bin).
fn cell_edges(axis: &[f64]) -> Vec<f64> {
    let n = axis.len();
    let mut edges = Vec::with_capacity(n + 1);
    if n == 1 {
        // A single point: a cell of zero width carries nothing.
        edges.push(axis[0]);
        edges.push(axis[0]);
        return edges;
    }
    edges.push(axis[0] - 0.5 * (axis[1] - axis[0]));
    for w in axis.windows(2) {
        edges.push(0.5 * (w[0] + w[1]));
    }
    edges.push(axis[n - 1] + 0.5 * (axis[n - 1] - axis[n - 2]));
    edges
}

/// `∫_{lo}^{hi} PSD df` of a narrow-band PSD with partial-bin weighting: each bin k is the cell
/// around `f_k` (midpoints to its neighbours; on a uniform grid `[f_k − Δf/2, f_k + Δf/2]`) with
/// constant density `psd[k]`, and contributes `psd[k]·|cell ∩ [lo, hi]|`. Summing contiguous bands
/// therefore reproduces `Σ_k psd_k Δf` exactly. Units: `psd` in u²/Hz → result in u².
///
/// # Errors
/// Mismatched or empty arrays, non-finite values, an axis that does not increase strictly, or
/// `lo > hi`.
pub fn integrate_psd(frequencies_hz: &[f64], psd: &[f64], lo: f64, hi: f64) -> Result<f64, SpectrumError> {
    check_axis(frequencies_hz, psd)?;
    if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
        return Err(SpectrumError::InvalidArray {
            what: "band edges",
            message: format!("[{lo}, {hi}] is not an interval"),
        });
    }
    Ok(integrate_cells(&cell_edges(frequencies_hz), psd, lo, hi))
}

fn integrate_cells(edges: &[f64], psd: &[f64], lo: f64, hi: f64) -> f64 {
    // First cell whose upper edge lies above lo.
    let start = edges.partition_point(|e| *e <= lo).saturating_sub(1);
    let mut sum = 0.0;
    for k in start..psd.len() {
        let (a, b) = (edges[k], edges[k + 1]);
        if a >= hi {
            break;
        }
        let overlap = b.min(hi) - a.max(lo);
        if overlap > 0.0 {
            sum += psd[k] * overlap;
        }
    }
    sum
}

/// Band mean squares (u²) of a narrow-band PSD (u²/Hz) in each band: [`integrate_psd`] over the
/// band edges `[lower, upper]` (Hz). Convert to levels with [`level_db`].
///
/// # Errors
/// As [`integrate_psd`].
pub fn band_mean_squares(
    frequencies_hz: &[f64],
    psd: &[f64],
    bands: &[ThirdOctaveBand],
) -> Result<Vec<f64>, SpectrumError> {
    check_axis(frequencies_hz, psd)?;
    let edges = cell_edges(frequencies_hz);
    Ok(bands.iter().map(|b| integrate_cells(&edges, psd, b.lower, b.upper)).collect())
}

/// IEC 61672-1 A-weighting (Annex E) in dB at frequency `f` (Hz):
///
/// `R_A(f) = f4² f⁴ / [(f² + f1²) √((f² + f2²)(f² + f3²)) (f² + f4²)]`, `A(f) = 20 lg R_A(f) − A1000`,
///
/// f1 = 20.598997, f2 = 107.65265, f3 = 737.86223, f4 = 12194.217 Hz, A1000 = −2.000 dB
/// (docs/theory.md §0.1). `A(1000) = 0.000`; at f = 0 the result is −∞. Negative f is treated as |f|.
///
/// ```
/// use rollnoise::spectrum::a_weighting_db;
/// assert!(a_weighting_db(1000.0).abs() < 1e-3);
/// assert!((a_weighting_db(100.0) + 19.1).abs() < 0.05); // IEC 61672-1 table: −19.1 dB
/// assert!((a_weighting_db(4000.0) - 1.0).abs() < 0.05); // +1.0 dB
/// ```
pub fn a_weighting_db(frequency_hz: f64) -> f64 {
    const F1: f64 = 20.598997;
    const F2: f64 = 107.65265;
    const F3: f64 = 737.86223;
    const F4: f64 = 12194.217;
    const A1000: f64 = -2.000;
    let f2 = frequency_hz * frequency_hz;
    let ra = F4 * F4 * f2 * f2 / ((f2 + F1 * F1) * ((f2 + F2 * F2) * (f2 + F3 * F3)).sqrt() * (f2 + F4 * F4));
    20.0 * ra.log10() - A1000
}

/// Energetic sum `10 lg Σ 10^(L_i/10)` (dB) of levels in dB; −∞ for no levels (or all −∞).
pub fn energetic_sum_db(levels_db: &[f64]) -> f64 {
    10.0 * levels_db.iter().map(|l| 10f64.powf(l / 10.0)).sum::<f64>().log10()
}

/// A-weighted total `10 lg Σ 10^((L_n + A(f_c,n))/10)` with A at the exact band centres
/// (docs/theory.md §7). `levels_db[i]` belongs to `bands[i]`.
///
/// # Errors
/// Arrays of different lengths.
pub fn a_weighted_total_db(levels_db: &[f64], bands: &[ThirdOctaveBand]) -> Result<f64, SpectrumError> {
    if levels_db.len() != bands.len() {
        return Err(SpectrumError::InvalidArray {
            what: "levels/bands",
            message: format!("lengths {} and {} differ", levels_db.len(), bands.len()),
        });
    }
    let weighted: Vec<f64> = levels_db.iter().zip(bands).map(|(l, b)| l + a_weighting_db(b.centre)).collect();
    Ok(energetic_sum_db(&weighted))
}

/// What a level refers to (docs/theory.md §0.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// Force, dB re 1 N.
    Force,
    /// Velocity, dB re 1e-9 m/s.
    Velocity,
    /// Displacement, dB re 1e-12 m.
    Displacement,
    /// Receptance magnitude, dB re 1 m/N.
    Receptance,
    /// Roughness, dB re 1 µm (1e-6 m) (docs/theory.md §0.3).
    Roughness,
    /// Sound power, dB re 1e-12 W (a power quantity).
    SoundPower,
}

impl Quantity {
    /// The reference value in SI units (N, m/s, m, m/N, m, W).
    pub fn reference(self) -> f64 {
        match self {
            Quantity::Force => 1.0,
            Quantity::Velocity => 1e-9,
            Quantity::Displacement => 1e-12,
            Quantity::Receptance => 1.0,
            Quantity::Roughness => 1e-6,
            Quantity::SoundPower => 1e-12,
        }
    }

    /// True for a power quantity (sound power), whose level is `10 lg(W/W_ref)`.
    pub fn is_power(self) -> bool {
        matches!(self, Quantity::SoundPower)
    }

    /// The reference of a squared (or power) value: `ref²` for field quantities, `ref` for power.
    pub fn power_reference(self) -> f64 {
        let r = self.reference();
        if self.is_power() {
            r
        } else {
            r * r
        }
    }
}

/// Level in dB of a mean square (field quantities: N², (m/s)², m², (m/N)², m²) or of a power
/// (sound power, W): `10 lg(value / ref²)`, resp. `10 lg(W / 1e-12 W)`. A PSD (unit²/Hz) gives a
/// spectral level "dB re ref²/Hz". Zero gives −∞.
pub fn level_db(quantity: Quantity, mean_square_or_power: f64) -> f64 {
    10.0 * (mean_square_or_power / quantity.power_reference()).log10()
}

/// Inverse of [`level_db`]: the mean square (or power) of a level in dB.
pub fn from_level_db(quantity: Quantity, level_db: f64) -> f64 {
    quantity.power_reference() * 10f64.powf(level_db / 10.0)
}

/// Level in dB of an amplitude (e.g. a receptance magnitude): `20 lg(|a| / ref)`.
pub fn amplitude_level_db(quantity: Quantity, amplitude: f64) -> f64 {
    20.0 * (amplitude.abs() / quantity.reference()).log10()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nominal_centres_follow_the_preferred_series() {
        let got: Vec<f64> = (-13..=7).map(|n| third_octave_band(n).nominal).collect();
        let want = [
            50.0, 63.0, 80.0, 100.0, 125.0, 160.0, 200.0, 250.0, 315.0, 400.0, 500.0, 630.0, 800.0, 1000.0, 1250.0,
            1600.0, 2000.0, 2500.0, 3150.0, 4000.0, 5000.0,
        ];
        assert_eq!(got, want);
        assert_eq!(nominal_label(31.5), "31.5");
        assert_eq!(nominal_label(1250.0), "1.25k");
        assert_eq!(preferred_nominal(0.7943), 0.8);
        assert_eq!(third_octave_index(63.0).unwrap(), -12);
        assert!(third_octave_index(1100.0).is_err());
    }

    #[test]
    fn partial_bin_integration_splits_a_bin_by_overlap() {
        let f = [0.0, 1.0, 2.0, 3.0];
        let p = [1.0, 2.0, 4.0, 8.0];
        // Cells: [-.5,.5] [.5,1.5] [1.5,2.5] [2.5,3.5]; [1.0, 2.0] takes half of cells 1 and 2.
        assert!((integrate_psd(&f, &p, 1.0, 2.0).unwrap() - 3.0).abs() < 1e-15);
        assert!((integrate_psd(&f, &p, -10.0, 10.0).unwrap() - 15.0).abs() < 1e-15);
    }

    #[test]
    fn levels_use_the_model_references() {
        assert!((level_db(Quantity::Velocity, 1e-18) - 0.0).abs() < 1e-12);
        assert!((level_db(Quantity::SoundPower, 1e-2) - 100.0).abs() < 1e-12);
        assert!((from_level_db(Quantity::Roughness, 20.0) - 1e-10).abs() < 1e-24);
        assert!((amplitude_level_db(Quantity::Displacement, 1e-9) - 60.0).abs() < 1e-12);
        assert!((energetic_sum_db(&[90.0, 90.0]) - 93.0103).abs() < 1e-4);
    }
}
