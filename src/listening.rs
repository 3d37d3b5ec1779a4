//! Listening: the rail's radiated sound power of a run as signals to play (docs/theory.md §7.7).
//!
//! Each signal `s(t)` (unit √W) is periodic with the record length T and its mean square is the
//! rail's radiated sound power per wheel in the played third-octave bands:
//! `⟨s²⟩ = ∫_{f_lo}^{f_hi} W(f) df`, `W(f) = S_FF(f) R(f)`, `R(f) = ρ0 c0 σ(f) w ω² ESD1(f)`
//! ([`radiation_transfer`], the same transfer as the report's `sound_power_*_w_per_hz`).
//!
//! - Time domain (c) and smooth rail (d): the recorded contact force, made into a loop by a one-bay
//!   crossfade of its ends ([`looped`]), mean removed, through `√R(f)` bin by bin on the loop's own
//!   FFT grid, zero outside `[f_lo, f_hi)` ([`filtered_history`]).
//! - Frequency-domain models (a) and (b): random phases (fixed seed) on bin magnitudes that give
//!   the one-sided PSD `W(f) = S_FF(f) R(f)` exactly ([`synthesised`]), with `S_FF` interpolated
//!   from the report's Welch grid onto the record's grid.
//!
//! One calibration maps sound power to a digital level for every signal of every run
//! ([`CALIBRATION_LEVEL_DB`] ↔ [`CALIBRATION_RMS`]), so the level differences heard are the computed
//! ones. Plain Rust, no web dependency: the page gets the samples through `src/wasm.rs`.

use crate::error::Error;
use crate::mechanism::{Mechanism, PerMechanism};
use crate::params::Params;
use crate::pipeline::SimulationReport;
use crate::radiation::sound_power_density;
use crate::roughness::SplitMix64;
use crate::simulation::History;
use crate::spectrum::{third_octave_bands, ThirdOctaveBand};
use crate::track::energy::Esd1Table;
use crate::workspace::Workspace;
use num_complex::Complex64;

/// The sound power level that plays at [`CALIBRATION_RMS`] (dB re 1 pW): 120 dB = 1 W.
pub const CALIBRATION_LEVEL_DB: f64 = 120.0;
/// The digital RMS (full scale ±1) of a signal whose sound power is [`CALIBRATION_LEVEL_DB`].
pub const CALIBRATION_RMS: f64 = 0.05;
/// The lowest played band (nominal centre, Hz).
pub const LOWEST_PLAYED_NOMINAL_HZ: f64 = 50.0;
/// A band is played if its upper edge lies below this fraction of the Nyquist frequency.
pub const NYQUIST_FRACTION: f64 = 0.9;
/// The sample rates an `AudioBuffer` accepts (Hz, Web Audio).
pub const MIN_SAMPLE_RATE_HZ: f64 = 3000.0;
pub const MAX_SAMPLE_RATE_HZ: f64 = 768_000.0;
/// The sample rate a run's signals are re-synthesised at when its own `1/Δt` is outside the
/// accepted range (Hz).
pub const FALLBACK_SAMPLE_RATE_HZ: f64 = 48_000.0;
/// The seed of the random phases of the frequency-domain signals.
pub const PHASE_SEED: u64 = 0x5EED_50D5;
/// Fewest recorded samples a history must have to be played.
pub const MIN_SAMPLES: usize = 64;

/// The digital amplitude per √W: `CALIBRATION_RMS / √(1 pW · 10^(L_cal/10))`.
pub fn calibration_gain_per_sqrt_w() -> f64 {
    CALIBRATION_RMS / (1e-12 * 10f64.powf(CALIBRATION_LEVEL_DB / 10.0)).sqrt()
}

/// One mechanism's signal.
#[derive(Clone, Debug)]
pub struct ListeningSignal {
    pub mechanism: Mechanism,
    /// `s(t)` at [`ListeningSignals::sample_rate_hz`] (√W), one period.
    pub samples_sqrt_w: Vec<f32>,
    /// `⟨s²⟩` (W): the sound power in the played bands.
    pub mean_square_w: f64,
    /// `10 lg(⟨s²⟩ / 1 pW)` (dB re 1 pW).
    pub lw_played_db: f64,
    /// The report's band levels summed over the played bands, `10 lg Σ 10^(L_W,n/10)` (dB re 1 pW).
    pub lw_report_db: f64,
}

/// The signals of one run (module docs).
#[derive(Clone, Debug)]
pub struct ListeningSignals {
    /// Sample rate of every signal (Hz): `1/Δt` of the run, or [`FALLBACK_SAMPLE_RATE_HZ`].
    pub sample_rate_hz: f64,
    /// Length of one period (s): the record less one bay (the loop's crossfade).
    pub duration_s: f64,
    /// Lower edge of the lowest and upper edge of the highest played band (Hz).
    pub band_lo_hz: f64,
    pub band_hi_hz: f64,
    /// Nominal centres of the played bands (Hz).
    pub played_nominal_hz: Vec<f64>,
    pub signals: PerMechanism<ListeningSignal>,
}

/// `R(f) = ρ0 c0 σ(f) w ω² ESD1(f)` (W per N²): the rail's sound power per unit force squared,
/// bay-averaged (docs/theory.md §7.1), so that `W(f) = S_FF(f) R(f)`.
pub fn radiation_transfer(params: &Params, esd: &Esd1Table, frequency_hz: f64) -> f64 {
    sound_power_density(&params.radiation, params.rail.foot_width_m, frequency_hz, 1.0, esd.at(frequency_hz))
}

/// The samples and sample rate of one period of T = `recorded`·Δt: `(recorded, 1/Δt)` when `1/Δt`
/// is within Web Audio's range, else `(N', N'/T)` with `N' = round(T · 48 kHz)` (the same bins
/// `k/T`, fewer or more of them).
pub fn playback_grid(recorded: usize, time_step_s: f64) -> (usize, f64) {
    let fs = 1.0 / time_step_s;
    if (MIN_SAMPLE_RATE_HZ..=MAX_SAMPLE_RATE_HZ).contains(&fs) {
        return (recorded, fs);
    }
    let t = recorded as f64 * time_step_s;
    let n = (t * FALLBACK_SAMPLE_RATE_HZ).round().max(2.0) as usize;
    (n, n as f64 / t)
}

/// The bands played at sample rate `fs` (Hz): nominal centre ≥ 50 Hz, upper edge below
/// `0.9 fs/2`, out of `bands`.
pub fn played_bands(bands: &[ThirdOctaveBand], sample_rate_hz: f64) -> Vec<ThirdOctaveBand> {
    let top = NYQUIST_FRACTION * 0.5 * sample_rate_hz;
    bands.iter().copied().filter(|b| b.nominal >= LOWEST_PLAYED_NOMINAL_HZ && b.upper < top).collect()
}

/// Checks a recorded force history: at least [`MIN_SAMPLES`] samples, all finite.
fn check_history(what: &str, h: &History) -> Result<(), Error> {
    if h.force_n.len() < MIN_SAMPLES {
        return Err(Error::Setup(format!(
            "listening: the {what} force history has {} samples, fewer than {MIN_SAMPLES}: nothing to play",
            h.force_n.len()
        )));
    }
    if let Some(i) = h.force_n.iter().position(|x| !x.is_finite()) {
        return Err(Error::Setup(format!(
            "listening: the {what} force history holds a non-finite value at sample {i}"
        )));
    }
    if !(h.time_step_s.is_finite() && h.time_step_s > 0.0) {
        return Err(Error::Setup(format!(
            "listening: the {what} history's time step {} s is not positive",
            h.time_step_s
        )));
    }
    Ok(())
}

/// The real signal of length `n` whose bins `k` (one-sided, `0 < k < n/2`) are `bins[k]`:
/// `s_j = (1/n) Σ_k (Y_k e^{2πijk/n} + conj)`.
fn real_signal(bins: &[Complex64], n: usize) -> Vec<f64> {
    let mut buf = vec![Complex64::new(0.0, 0.0); n];
    for (k, y) in bins.iter().enumerate().take(n.div_ceil(2)).skip(1) {
        buf[k] = *y;
        buf[n - k] = y.conj();
    }
    crate::numerics::fft_inverse(n).process(&mut buf);
    buf.iter().map(|c| c.re / n as f64).collect()
}

/// The played bins of a period of `n_record` samples at `fs` (Hz): `k` with `f_lo ≤ k fs/n < f_hi`.
fn in_band(k: usize, df_hz: f64, lo_hz: f64, hi_hz: f64) -> bool {
    let f = k as f64 * df_hz;
    f >= lo_hz && f < hi_hz
}

/// One loop of a record `x` of N samples with a crossfade of `m` samples: `N' = N − m` samples,
/// `y_j = x_j` for `m ≤ j < N'` and `y_j = (j/m) x_j + (1 − j/m) x_{N'+j}` for `j < m`. Its periodic
/// continuation steps from `y_{N'−1} = x_{N'−1}` to `y_0 = x_{N'}`, a step of the record itself, so
/// it loops without the record's end jump; with `m` one bay, `N'` stays whole bays and a
/// bay-periodic part passes unchanged (docs/theory.md §7.7).
pub fn looped(x: &[f64], m: usize) -> Vec<f64> {
    let n = x.len();
    let m = m.min(n / 2);
    let n_loop = n - m;
    (0..n_loop)
        .map(|j| {
            if j >= m {
                return x[j];
            }
            let t = j as f64 / m as f64;
            t * x[j] + (1.0 - t) * x[n_loop + j]
        })
        .collect()
}

/// The force `f_j` of one loop ([`looped`], mean removed) through the radiation transfer:
/// `S_k = X_k √R(f_k)` for `f_lo ≤ f_k < f_hi`, 0 elsewhere, `X = DFT(f)`, inverse DFT of length
/// `n_out`. With the periodogram `P_k = 2|X_k|²/(N f_s)` its mean square is `Σ_k P_k R(f_k) Δf`
/// (Parseval), `Δf = 1/T` (docs/theory.md §7.7).
pub fn filtered_history(
    force_n: &[f64],
    time_step_s: f64,
    n_out: usize,
    lo_hz: f64,
    hi_hz: f64,
    transfer: &dyn Fn(f64) -> f64,
) -> Vec<f64> {
    let n = force_n.len();
    let mean = force_n.iter().sum::<f64>() / n as f64;
    let mut x: Vec<Complex64> = force_n.iter().map(|f| Complex64::new(f - mean, 0.0)).collect();
    crate::numerics::fft_forward(n).process(&mut x);
    let df = 1.0 / (n as f64 * time_step_s);
    // Bins of the output: the same frequencies k/T, scaled by n_out/n so that amplitudes keep.
    let scale = n_out as f64 / n as f64;
    let bins: Vec<Complex64> = (0..n.div_ceil(2).min(n_out.div_ceil(2)))
        .map(|k| {
            if k == 0 || !in_band(k, df, lo_hz, hi_hz) {
                return Complex64::new(0.0, 0.0);
            }
            x[k] * transfer(k as f64 * df).max(0.0).sqrt() * scale
        })
        .collect();
    real_signal(&bins, n_out)
}

/// A signal of `n` samples at `fs` (Hz) with the one-sided PSD `W(f_k)` (W/Hz) exactly on the bins
/// `f_k = k fs/n` in `[f_lo, f_hi)`: `Y_k = n √(W(f_k) Δf / 2) e^{iφ_k}`, φ_k uniform from
/// [`SplitMix64`] seeded with `seed` (one draw per bin in order). Its mean square is `Σ_k W(f_k) Δf`
/// and its periodogram `2|Y_k|²/(n f_s) = W(f_k)` (docs/theory.md §7.7).
pub fn synthesised(
    n: usize,
    sample_rate_hz: f64,
    lo_hz: f64,
    hi_hz: f64,
    seed: u64,
    power_density: &dyn Fn(f64) -> f64,
) -> Vec<f64> {
    let df = sample_rate_hz / n as f64;
    let mut rng = SplitMix64::new(seed);
    let bins: Vec<Complex64> = (0..n.div_ceil(2))
        .map(|k| {
            let phase = 2.0 * std::f64::consts::PI * rng.next_f64();
            if k == 0 || !in_band(k, df, lo_hz, hi_hz) {
                return Complex64::new(0.0, 0.0);
            }
            let w = power_density(k as f64 * df).max(0.0);
            Complex64::from_polar(n as f64 * (w * df / 2.0).sqrt(), phase)
        })
        .collect();
    real_signal(&bins, n)
}

/// Linear interpolation of `y(x)` at `x0` on increasing `x` (held flat beyond the ends).
fn interpolate(x: &[f64], y: &[f64], x0: f64) -> f64 {
    let i = x.partition_point(|&v| v <= x0);
    if i == 0 {
        return y.first().copied().unwrap_or(0.0);
    }
    if i >= x.len() {
        return y.last().copied().unwrap_or(0.0);
    }
    let t = (x0 - x[i - 1]) / (x[i] - x[i - 1]);
    y[i - 1] + t * (y[i] - y[i - 1])
}

/// `10 lg Σ 10^(L_n/10)` over the bands of `levels` (on `nominal_hz`) whose nominal centre is in
/// `played` (dB); empty bands (−∞ or NaN) add nothing.
fn band_sum_db(levels: &[f64], nominal_hz: &[f64], played: &[f64]) -> f64 {
    let power: f64 = levels
        .iter()
        .zip(nominal_hz)
        .filter(|(l, f)| played.contains(f) && l.is_finite())
        .map(|(l, _)| 10f64.powf(l / 10.0))
        .sum();
    10.0 * power.log10()
}

/// The signals of a run from its report, its time-domain history `rough`, the smooth-rail history
/// `smooth` and the bay-averaged ESD1 table (module docs).
///
/// # Errors
/// [`Error::Setup`] for an empty or short history, a non-finite sample, mismatched records, or a run
/// whose sample rate leaves no band to play.
pub fn build(
    params: &Params,
    esd: &Esd1Table,
    report: &SimulationReport,
    rough: &History,
    smooth: &History,
) -> Result<ListeningSignals, Error> {
    check_history("time-domain", rough)?;
    check_history("smooth-rail", smooth)?;
    if smooth.force_n.len() != rough.force_n.len() || smooth.time_step_s != rough.time_step_s {
        return Err(Error::Setup("listening: the smooth-rail and the time-domain records differ in length".into()));
    }
    // One bay of crossfade: the loops stay whole bays.
    let bay_steps = (params.support.spacing_m / (params.speed_m_s * rough.time_step_s)).round().max(1.0) as usize;
    let rough_loop = looped(&rough.force_n, bay_steps);
    let smooth_loop = looped(&smooth.force_n, bay_steps);
    let n = rough_loop.len();
    let (n_out, fs) = playback_grid(n, rough.time_step_s);
    let all = third_octave_bands(25.0, 5000.0).map_err(|e| Error::Setup(e.to_string()))?;
    let bands = played_bands(&all, fs.min(1.0 / rough.time_step_s));
    let (Some(first), Some(last)) = (bands.first(), bands.last()) else {
        return Err(Error::Setup(format!(
            "listening: at a sample rate of {} Hz no band from {LOWEST_PLAYED_NOMINAL_HZ} Hz up lies below 0.9 × Nyquist",
            crate::params::sig(fs)
        )));
    };
    let (lo, hi) = (first.lower, last.upper);
    let played: Vec<f64> = bands.iter().map(|b| b.nominal).collect();
    // The four signals ask for R(f) on the same bins (the two of the loop, and the two synthesised,
    // each pair at bitwise the same f): each value is computed once.
    let known = std::cell::RefCell::new(std::collections::HashMap::<u64, f64>::new());
    let transfer =
        |f: f64| *known.borrow_mut().entry(f.to_bits()).or_insert_with(|| radiation_transfer(params, esd, f));
    let freqs = &report.frequency_hz;
    let signal = |m: Mechanism, seed: u64| -> Vec<f64> {
        match m {
            Mechanism::Time => filtered_history(&rough_loop, rough.time_step_s, n_out, lo, hi, &transfer),
            Mechanism::Smooth => filtered_history(&smooth_loop, smooth.time_step_s, n_out, lo, hi, &transfer),
            Mechanism::Freq | Mechanism::Local => {
                let sff = &report.mechanism(m).force_psd_n2_per_hz;
                synthesised(n_out, fs, lo, hi, seed, &|f| interpolate(freqs, sff, f) * transfer(f))
            }
        }
    };
    let signals = PerMechanism::try_from_fn(|m| -> Result<ListeningSignal, Error> {
        let seed = PHASE_SEED ^ (m as u64);
        let s = signal(m, seed);
        if s.iter().any(|x| !x.is_finite()) {
            return Err(Error::Setup(format!("listening: the {} signal is not finite", m.key())));
        }
        let mean_square_w = s.iter().map(|x| x * x).sum::<f64>() / s.len() as f64;
        let r = report.mechanism(m);
        Ok(ListeningSignal {
            mechanism: m,
            samples_sqrt_w: s.iter().map(|&x| x as f32).collect(),
            mean_square_w,
            lw_played_db: 10.0 * (mean_square_w / 1e-12).log10(),
            lw_report_db: band_sum_db(&r.lw_third_octave_db.0, &report.third_octave_nominal_hz, &played),
        })
    })?;
    Ok(ListeningSignals {
        sample_rate_hz: fs,
        duration_s: n as f64 * rough.time_step_s,
        band_lo_hz: lo,
        band_hi_hz: hi,
        played_nominal_hz: played,
        signals,
    })
}

/// [`build`] with the ESD1 table and the smooth-rail history of `workspace` (after
/// [`crate::pipeline::simulate_with_history`] of `params`).
///
/// # Errors
/// As [`build`]; [`Error::Setup`] if the workspace no longer holds the run's tables.
pub fn from_workspace(
    params: &Params,
    workspace: &Workspace,
    report: &SimulationReport,
    rough: &History,
) -> Result<ListeningSignals, Error> {
    let (Some(tables), Some(smooth)) = (workspace.cached(params), workspace.smooth_history(params)) else {
        return Err(Error::Setup("listening: the workspace no longer holds this run's tables".into()));
    };
    build(params, tables.esd1, report, rough, smooth)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_playback_grid_keeps_an_accepted_rate_and_replaces_others() {
        assert_eq!(playback_grid(3560, 1.0 / 17_800.0), (3560, 1.0 / (1.0 / 17_800.0)));
        // 1 MHz for 0.01 s: 480 samples at 48 kHz.
        let (n, fs) = playback_grid(10_000, 1e-6);
        assert_eq!(n, 480);
        assert!((fs - 48_000.0).abs() < 1e-6, "{fs}");
        let (n, fs) = playback_grid(100, 1.0 / 1000.0);
        assert_eq!(n, 4800);
        assert!((MIN_SAMPLE_RATE_HZ..=MAX_SAMPLE_RATE_HZ).contains(&fs));
    }

    #[test]
    fn the_calibration_maps_120_db_to_an_rms_of_0_05() {
        // 1 W (120 dB re 1 pW) has √W RMS 1.
        assert!((calibration_gain_per_sqrt_w() - 0.05).abs() < 1e-15);
    }

    #[test]
    fn synthesis_has_the_mean_square_of_its_psd() {
        let (n, fs) = (4000, 16_000.0);
        let s = synthesised(n, fs, 100.0, 2000.0, 7, &|f| 1e-3 / f);
        let ms = s.iter().map(|x| x * x).sum::<f64>() / n as f64;
        let df = fs / n as f64;
        let want: f64 =
            (1..n / 2).map(|k| k as f64 * df).filter(|f| (100.0..2000.0).contains(f)).map(|f| 1e-3 / f * df).sum();
        assert!((ms / want - 1.0).abs() < 1e-12, "{ms} vs {want}");
    }
}
