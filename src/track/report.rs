//! Everything the track issue reports on one frequency grid: what `rollnoise track` prints and what
//! the page's Worker returns.

use super::decay::BandDecay;
use super::Track;
use crate::error::Error;
use crate::json::Levels;
use crate::params::Params;
use serde::{Deserialize, Serialize};

/// The moving impulse response at mid-span and above a sleeper (paper Fig. 3).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct MovingIrfCurves {
    pub time_s: Vec<f64>,
    /// `h(τ; ξ = L/2)` (m/(N·s)).
    pub midspan_m_per_n_s: Vec<f64>,
    /// `h(τ; ξ = 0)` (m/(N·s)).
    pub sleeper_m_per_n_s: Vec<f64>,
}

/// Wall-clock time of each stage (s).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct TrackTimings {
    pub stationary: f64,
    pub moving_irf: f64,
    pub esd1: f64,
    pub decay: f64,
    pub total: f64,
}

/// The track report: what `rollnoise track` prints, without the stage timings (its JSON keys are a
/// fixed contract; the CLI and the page add `timings_s` beside them).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TrackReport {
    pub frequency_hz: Vec<f64>,
    pub receptance_midspan_m_per_n: Vec<f64>,
    pub receptance_sleeper_m_per_n: Vec<f64>,
    /// Receptance of the causal moving kernel for a force applied at mid-span (paper Fig. 4).
    pub moving_receptance_midspan_m_per_n: Vec<f64>,
    /// Same, for a force applied above a sleeper.
    pub moving_receptance_sleeper_m_per_n: Vec<f64>,
    /// Magnitude of the bay average of the complex moving receptance.
    pub moving_receptance_mean_m_per_n: Vec<f64>,
    /// Stationary receptance of the same causal kernel (v = 0), bay average: what the frequency-domain
    /// model uses (reading A).
    pub causal_receptance_mean_m_per_n: Vec<f64>,
    /// `ESD1` averaged over 8 load positions (m³/N², paper eq. 2).
    pub esd1_mean_m3_per_n2: Vec<f64>,
    /// `ESD1` for a force at mid-span and above a sleeper (m³/N²).
    pub esd1_midspan_m3_per_n2: Vec<f64>,
    pub esd1_sleeper_m3_per_n2: Vec<f64>,
    /// Decay rate of the least-attenuated Floquet wave (dB/m, paper eq. 3).
    pub decay_rate_db_per_m: Vec<f64>,
    /// Real and imaginary parts of both Floquet propagation constants per bay (γ1 least attenuated).
    pub gamma1_re: Vec<f64>,
    pub gamma1_im: Vec<f64>,
    pub gamma2_re: Vec<f64>,
    pub gamma2_im: Vec<f64>,
    /// EN 15461 decay-rate estimate per third-octave band (dB/m) and its band centres (Hz).
    pub decay_rate_en15461_db_per_m: Levels,
    pub decay_band_hz: Vec<f64>,
    /// ISO 3095:2013 vertical limit per band, NaN (`null`) where none is set (dB/m).
    pub iso3095_limit_db_per_m: Levels,
    /// Located maximum of the mid-span receptance near the closed-form estimate (Hz).
    pub pinned_pinned_hz: f64,
    /// `(π/(2L²))√(EI/m_r)` (Hz).
    pub pinned_pinned_estimate_hz: f64,
    /// Sleeper-passing frequency v/L (Hz).
    pub sleeper_passing_hz: f64,
    pub moving_irf: MovingIrfCurves,
    pub noncausal_energy_fraction: f64,
    pub irf_table_bytes: usize,
    /// Caveats on this result (numerical limits, operating point): `{code, message}`.
    #[serde(default)]
    pub warnings: Vec<crate::warnings::Warning>,
}

/// Third-octave centres (base 10) from `lo_hz` to `hi_hz`.
pub fn third_octave_centres(lo_hz: f64, hi_hz: f64) -> Vec<f64> {
    (-30..=20)
        .map(|n| 1000.0 * 10f64.powf(n as f64 / 10.0))
        .filter(|&f| f >= lo_hz * 0.99 && f <= hi_hz * 1.01)
        .collect()
}

impl Track {
    /// The mid-span receptance maximum within ±25 % of the closed-form pinned–pinned estimate (Hz),
    /// located by a grid search refined by golden-section search.
    pub fn locate_pinned_pinned_hz(&self) -> f64 {
        let est = self.pinned_pinned_estimate_hz();
        let mid = 0.5 * self.spacing_m();
        let mag = |f: f64| self.at(f).floquet(0).green(mid, mid).norm();
        let (lo, hi) = (0.75 * est, 1.25 * est);
        let n = 100;
        let grid: Vec<f64> = (0..=n).map(|i| lo + (hi - lo) * i as f64 / n as f64).collect();
        let best = (0..=n).max_by(|&a, &b| mag(grid[a]).total_cmp(&mag(grid[b]))).unwrap();
        let (mut a, mut b) = (grid[best.saturating_sub(1)], grid[(best + 1).min(n)]);
        let r = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..40 {
            let c = b - r * (b - a);
            let d = a + r * (b - a);
            if mag(c) > mag(d) {
                b = d;
            } else {
                a = c;
            }
        }
        0.5 * (a + b)
    }
}

/// Build the track report on `frequency_hz` (Hz, > 0) and the time each stage took, reusing the
/// kernel tables cached in `workspace`. `progress(stage, fraction)` may cancel by returning false.
///
/// # Errors
/// Invalid parameters or frequencies, a report above the platform's cost budget
/// ([`crate::cost`]), or cancellation.
pub fn track_report(
    params: &Params,
    frequency_hz: &[f64],
    workspace: &mut crate::workspace::Workspace,
    progress: &mut dyn FnMut(&str, f64) -> bool,
) -> Result<(TrackReport, TrackTimings), Error> {
    params.validate()?;
    if frequency_hz.is_empty() || frequency_hz.iter().any(|f| !(f.is_finite() && *f > 0.0 && *f <= 1e5)) {
        return Err(Error::Setup("frequencies: need at least one, each finite, > 0 and ≤ 1e5 Hz".into()));
    }
    let cost = crate::cost::estimate_track(params, frequency_hz.len(), crate::cost::Budget::this_platform());
    if !cost.ok {
        return Err(Error::TooExpensive(cost.message));
    }
    let t_start = crate::wall_clock_s();
    let track = Track::new(params);
    let l = track.spacing_m();
    let mut timings = TrackTimings::default();

    let t = crate::wall_clock_s();
    if !progress("stationary receptance", 0.0) {
        return Err(Error::Cancelled);
    }
    let slice = track.receptance_slice(frequency_hz);
    let pinned_pinned_hz = workspace.pinned_pinned_hz(&track);
    let mut gammas = [vec![], vec![], vec![], vec![]];
    let mut tdr = Vec::with_capacity(frequency_hz.len());
    for &f in frequency_hz {
        let at = track.at(f);
        let g = at.propagation_constants();
        gammas[0].push(g[0].re);
        gammas[1].push(g[0].im);
        gammas[2].push(g[1].re);
        gammas[3].push(g[1].im);
        tdr.push(at.decay_rate_db_per_m());
    }
    timings.stationary = crate::wall_clock_s() - t;

    let t = crate::wall_clock_s();
    let (table, stationary) = workspace.kernel_tables(params, progress)?;
    let q_mid = table.key.positions_per_bay / 2;
    let mut mr = [vec![], vec![], vec![], vec![]];
    for &f in frequency_hz {
        mr[0].push(table.receptance(q_mid, f).norm());
        mr[1].push(table.receptance(0, f).norm());
        mr[2].push(table.mean_receptance(f).norm());
        mr[3].push(stationary.mean_receptance(f).norm());
    }
    let (time_s, mid_h) = table.impulse_response(q_mid);
    let (_, slp_h) = table.impulse_response(0);
    timings.moving_irf = crate::wall_clock_s() - t;

    let t = crate::wall_clock_s();
    let mut esd = [vec![], vec![], vec![]];
    for (i, &f) in frequency_hz.iter().enumerate() {
        if i % 8 == 0 && !progress("ESD1", i as f64 / frequency_hz.len() as f64) {
            return Err(Error::Cancelled);
        }
        let x0: Vec<f64> = (0..8).map(|q| q as f64 * l / 8.0).collect();
        let vals = track.at(f).esd1_many(&x0);
        esd[0].push(vals.iter().sum::<f64>() / 8.0);
        esd[1].push(vals[4]);
        esd[2].push(vals[0]);
    }
    timings.esd1 = crate::wall_clock_s() - t;

    let t = crate::wall_clock_s();
    if !progress("decay rate", 0.0) {
        return Err(Error::Cancelled);
    }
    let fmin = frequency_hz.iter().cloned().fold(f64::INFINITY, f64::min);
    let fmax = frequency_hz.iter().cloned().fold(0.0, f64::max);
    let BandDecay { band_hz, decay_rate_en15461_db_per_m, iso3095_limit_db_per_m } =
        track.decay_rate_en15461(&third_octave_centres(fmin.max(50.0), fmax.min(10000.0)));
    timings.decay = crate::wall_clock_s() - t;
    timings.total = crate::wall_clock_s() - t_start;
    progress("done", 1.0);

    let [m0, m1, m2, m3] = mr;
    let [e0, e1, e2] = esd;
    let [g0, g1, g2, g3] = gammas;
    let report = TrackReport {
        frequency_hz: slice.frequency_hz,
        receptance_midspan_m_per_n: slice.receptance_midspan_m_per_n,
        receptance_sleeper_m_per_n: slice.receptance_sleeper_m_per_n,
        moving_receptance_midspan_m_per_n: m0,
        moving_receptance_sleeper_m_per_n: m1,
        moving_receptance_mean_m_per_n: m2,
        causal_receptance_mean_m_per_n: m3,
        esd1_mean_m3_per_n2: e0,
        esd1_midspan_m3_per_n2: e1,
        esd1_sleeper_m3_per_n2: e2,
        decay_rate_db_per_m: tdr,
        gamma1_re: g0,
        gamma1_im: g1,
        gamma2_re: g2,
        gamma2_im: g3,
        decay_rate_en15461_db_per_m: Levels(decay_rate_en15461_db_per_m),
        decay_band_hz: band_hz,
        iso3095_limit_db_per_m: Levels(iso3095_limit_db_per_m),
        pinned_pinned_hz,
        pinned_pinned_estimate_hz: track.pinned_pinned_estimate_hz(),
        sleeper_passing_hz: params.speed_m_s / l,
        moving_irf: MovingIrfCurves { time_s, midspan_m_per_n_s: mid_h, sleeper_m_per_n_s: slp_h },
        noncausal_energy_fraction: table.noncausal_energy_fraction,
        irf_table_bytes: table.memory_bytes(),
        warnings: crate::pipeline::grid_warnings(params, table),
    };
    Ok((report, timings))
}
