//! The whole calculation chain of one run: rail kernels (cached), roughness, the time-domain loop,
//! the frequency-domain reference model, the mechanism breakdown and the radiated sound power
//! (docs/theory.md §4–§7, §11). What `rollnoise simulate` prints and the page's Worker returns.
//!
//! Mechanisms, each on the same Welch frequency grid (docs/theory.md §6–7):
//! - (a) `freq`: linear frequency-domain model, bay-averaged complex receptance (reading A);
//! - (b) `local`: linear model with the receptance of each load position, force PSD averaged over
//!   the bay (reading B, "quasi-static parametric");
//! - (c) `time`: the full time-domain model (Hertz nonlinearity, feedback, speed, rotation);
//! - (d) `smooth`: the time-domain model on a perfectly smooth rail (pure parametric excitation).
//!
//! The report holds one [`MechanismResult`] per [`Mechanism`]; `keys` gives it its flat JSON form.

mod keys;

pub use keys::{Sequences, SpectrumForm, WithSpectra};

use crate::error::Error;
use crate::frequency_domain::{frequency_domain, ContactResponse};
use crate::json::{Level, Levels};
use crate::mechanism::{Mechanism, PerMechanism};
use crate::model::Model;
use crate::params::Params;
use crate::radiation::{radiation_efficiency, sleeper_sound_power_density, sound_power_density_with};
use crate::simulation::{run_with_kernel, History};
use crate::spectrum::{
    a_weighted_total_db, band_mean_squares, level_db, third_octave_bands, welch_frequencies_hz, welch_psd, Quantity,
    ThirdOctaveBand,
};
use crate::track::energy::Esd1Table;
use crate::track::moving::MovingIrfTable;
use crate::warnings::{self, Warning};
use crate::workspace::{Tables, Workspace, DECAY_CHECK_CONTACT_COMPLIANCE_M_PER_N, MAX_TAIL_FRACTION};
use serde::{Deserialize, Serialize};

/// Wall-clock time of each stage (s).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct SimulationTimings {
    /// Building (or reusing: ~0) the moving and stationary rail kernels.
    pub track_tables: f64,
    /// Of `track_tables`: the moving kernel with its lag-0 tail (0 if cached, or built by the page's
    /// Workers and offered).
    #[serde(default)]
    pub moving_kernel: f64,
    /// Of `track_tables`: the stationary kernel (0 if cached or offered).
    #[serde(default)]
    pub stationary_kernel: f64,
    pub roughness: f64,
    /// The time-stepping loop (rough and smooth runs).
    pub time_stepping: f64,
    /// ESD1 (cached per track).
    pub esd1: f64,
    /// Spectra, frequency-domain model, sound power.
    pub spectra: f64,
    pub total: f64,
}

/// A short excerpt of the time histories for plotting and for the page's rolling animation: the
/// first [`EXCERPT_S`] of the record, or [`EXCERPT_BAYS`] bays if that is longer (never more than the
/// record). The smooth-rail and roughness histories were added later: a run saved before them loads
/// with them empty.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct TimeExcerpt {
    pub time_s: Vec<f64>,
    pub force_n: Vec<f64>,
    pub rail_displacement_m: Vec<f64>,
    pub wheel_displacement_m: Vec<f64>,
    /// Contact force of the smooth-rail run (N), same times.
    #[serde(default)]
    pub smooth_force_n: Vec<f64>,
    /// Rail displacement under the wheel in the smooth-rail run (m, down positive).
    #[serde(default)]
    pub smooth_rail_displacement_m: Vec<f64>,
    /// Roughness under the wheel of the rough-rail run (m).
    #[serde(default)]
    pub roughness_m: Vec<f64>,
}

/// Shortest excerpt (s).
pub const EXCERPT_S: f64 = 0.05;
/// Whole bays the excerpt covers at least (so that an animation can loop over whole bays).
pub const EXCERPT_BAYS: usize = 2;

/// What `rollnoise simulate` prints: the shared axes and run statistics, and one [`MechanismResult`]
/// per mechanism (docs/theory.md §6.3). PSDs are one-sided Welch estimates (Hann, 50 % overlap, mean
/// removed) on `frequency_hz`; levels are in the third-octave bands `third_octave_hz`.
///
/// Its JSON form is flat, one key per value, and a fixed contract (the CLI adds `timings_s` beside
/// it): the shared values under their field names, a mechanism's values under
/// [`MechanismField::key`] (`lwa_time_db`, `force_psd_smooth_n2_per_hz`, …), in the order the JSON
/// has always had (`src/pipeline/keys.rs`). A run saved before `wheel_momentum_force_n`,
/// `contact_loss_fraction_smooth`, `grid` or `warnings` were reported loads with 0, 0, an all-zero
/// grid and no warnings.
#[derive(Clone, Debug)]
pub struct SimulationReport {
    pub frequency_hz: Vec<f64>,
    /// Roughness PSD after the contact filter, `S_rr(f) = S_κ(f/v)/v` (m²/Hz): the input of the
    /// frequency-domain models (docs/theory.md §6.1).
    pub roughness_psd_m2_per_hz: Vec<f64>,
    /// Bay-averaged ESD1 on `frequency_hz` (m³/N²), interpolated from a log grid.
    pub esd1_mean_m3_per_n2: Vec<f64>,
    /// Bay-averaged squared sleeper displacement summed over the supports per unit force squared,
    /// `|T_s|² Σ_n |G(nL|x0)|²` on `frequency_hz` (m²/N², docs/theory.md §7.4).
    pub sleeper_displacement_mean_m2_per_n2: Vec<f64>,
    /// Radiation efficiency of a half sleeper on `frequency_hz` (–, docs/theory.md §7.4).
    pub sleeper_radiation_efficiency: Vec<f64>,
    /// The TSI Noise pass-by limits of `pass_by.vehicle_category` at 80 km/h and 250 km/h (dB(A);
    /// the latter `null` where the category has none), for reference beside `pass_by_laeq_db`.
    pub tsi_limit_80_kmh_db: Level,
    pub tsi_limit_250_kmh_db: Level,
    /// Exact third-octave centres (Hz) and their nominal labels (Hz).
    pub third_octave_hz: Vec<f64>,
    pub third_octave_nominal_hz: Vec<f64>,
    /// What each mechanism gives ([`SimulationReport::mechanism`]).
    pub mechanisms: PerMechanism<MechanismResult>,
    /// Mean contact force of the time-domain run (c) (N).
    pub mean_force_n: f64,
    /// `M_w Δv / T − (f_N − f_0)/(2N)` (N): the wheel's momentum change over the record T (N steps),
    /// with the end term of the trapezoidal rule that the stepper integrates `P − f` by; the momentum
    /// balance makes `mean_force_n = P − wheel_momentum_force_n` exactly (to round-off,
    /// docs/theory.md §4.7).
    pub wheel_momentum_force_n: f64,
    pub max_force_n: f64,
    pub min_force_n: f64,
    pub static_rail_deflection_m: f64,
    pub static_compression_m: f64,
    pub max_newton_iterations: usize,
    pub noncausal_energy_fraction: f64,
    pub time_step_s: f64,
    pub recorded_steps: usize,
    pub sleeper_passing_hz: f64,
    /// The track's pinned–pinned frequency (Hz), found as the track report finds it (the mid-span
    /// receptance maximum, docs/theory.md §1.8): where the charts mark f_pp. 0 in a run saved before
    /// it was reported (no marker is drawn then).
    pub pinned_pinned_hz: f64,
    /// The grid the run used (automatic or overridden; the IRF length after its decay check); all
    /// zeros in a run saved before the grid was reported.
    pub grid: GridReport,
    /// Caveats on this result (contact loss, peak force, numerical limits): `{code, message}`.
    pub warnings: Vec<Warning>,
    pub excerpt: TimeExcerpt,
}

impl SimulationReport {
    /// What mechanism `m` gives.
    pub fn mechanism(&self, m: Mechanism) -> &MechanismResult {
        &self.mechanisms[m]
    }
}

/// What one mechanism gives (docs/theory.md §6.3, §7): the contact force, the vibration under the
/// contact and the rail's sound power per wheel, narrow-band on the report's `frequency_hz` and in
/// its third-octave bands. A value that a mechanism does not report ([`MechanismField::mechanisms`])
/// is `None`.
#[derive(Clone, Debug)]
pub struct MechanismResult {
    /// Contact force PSD (N²/Hz).
    pub force_psd_n2_per_hz: Vec<f64>,
    /// Rail and wheel velocity PSDs under the contact (m²/s²/Hz): for the time domain `(2πf)²` times
    /// the displacement PSDs; not for the smooth rail (d).
    pub rail_velocity_psd_m2_s2_per_hz: Option<Vec<f64>>,
    pub wheel_velocity_psd_m2_s2_per_hz: Option<Vec<f64>>,
    /// Rail sound power per wheel (W/Hz, eq. 9 without the pass-by average, docs/theory.md §7.1).
    pub sound_power_w_per_hz: Vec<f64>,
    /// Third-octave force level (dB re 1 N).
    pub force_level_third_octave_db: Levels,
    /// Third-octave rail and wheel velocity levels (dB re 10⁻⁹ m/s); for (c) and (a) only.
    pub rail_velocity_level_third_octave_db: Option<Levels>,
    pub wheel_velocity_level_third_octave_db: Option<Levels>,
    /// Third-octave sound power level per wheel (dB re 1 pW).
    pub lw_third_octave_db: Levels,
    /// A-weighted sound power level per wheel, bands 50 Hz – 5 kHz (dB(A) re 1 pW).
    pub lwa_db: Level,
    /// Eq. 9: the same per metre of track, averaged over the pass-by of `radiation.train_length_m`
    /// (dB(A) re 1 pW/m, docs/theory.md §7.1); for (c) and (a) only.
    pub lwa_per_metre_db: Option<Level>,
    /// Share of the steps without contact; for the time-domain runs (c) and (d) only.
    pub contact_loss_fraction: Option<f64>,
    /// Sleeper sound power per wheel (W/Hz, docs/theory.md §7.4).
    pub sleeper_sound_power_w_per_hz: Vec<f64>,
    /// Third-octave sleeper sound power level per wheel (dB re 1 pW).
    pub lw_third_octave_sleeper_db: Levels,
    /// Third-octave sound power level of rail and sleepers together, per wheel (dB re 1 pW).
    pub lw_third_octave_total_db: Levels,
    /// A-weighted sleeper sound power level per wheel, bands 50 Hz – 5 kHz (dB(A) re 1 pW).
    pub lwa_sleeper_db: Level,
    /// A-weighted sound power level of rail and sleepers per wheel (dB(A) re 1 pW).
    pub lwa_total_db: Level,
    /// Rail and sleeper sound power per metre of track of the whole train, `n_w W_A / L_v`
    /// (dB(A) re 1 pW/m, docs/theory.md §7.5); for (c) and (a) only.
    pub lwa_train_per_metre_db: Option<Level>,
    /// `L_pAeq,Tp` of the train at the microphone (dB(A) re 20 µPa, docs/theory.md §7.5); (c), (a).
    pub pass_by_laeq_db: Option<Level>,
    /// Transit exposure level TEL (dB(A) re 20 µPa, docs/theory.md §7.5); (c), (a).
    pub tel_db: Option<Level>,
}

/// A value of a [`MechanismResult`], by field: what the report's per-mechanism JSON keys name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MechanismField {
    ForcePsd,
    RailVelocityPsd,
    WheelVelocityPsd,
    SoundPower,
    ForceLevel,
    RailVelocityLevel,
    WheelVelocityLevel,
    SoundPowerLevel,
    Lwa,
    LwaPerMetre,
    ContactLossFraction,
    SleeperSoundPower,
    SleeperSoundPowerLevel,
    TotalSoundPowerLevel,
    LwaSleeper,
    LwaTotal,
    LwaTrainPerMetre,
    PassByLaeq,
    Tel,
}

/// A value of a [`MechanismResult`] ([`MechanismResult::get`]).
#[derive(Clone, Copy, Debug)]
pub enum FieldValue<'a> {
    /// A PSD on the report's `frequency_hz`.
    Spectrum(&'a [f64]),
    /// Levels in the report's third-octave bands `third_octave_hz`.
    Bands(&'a Levels),
    Level(Level),
    Fraction(f64),
}

impl MechanismField {
    /// Every field, in the order of [`MechanismResult`].
    pub const ALL: [MechanismField; 19] = [
        MechanismField::ForcePsd,
        MechanismField::RailVelocityPsd,
        MechanismField::WheelVelocityPsd,
        MechanismField::SoundPower,
        MechanismField::ForceLevel,
        MechanismField::RailVelocityLevel,
        MechanismField::WheelVelocityLevel,
        MechanismField::SoundPowerLevel,
        MechanismField::Lwa,
        MechanismField::LwaPerMetre,
        MechanismField::ContactLossFraction,
        MechanismField::SleeperSoundPower,
        MechanismField::SleeperSoundPowerLevel,
        MechanismField::TotalSoundPowerLevel,
        MechanismField::LwaSleeper,
        MechanismField::LwaTotal,
        MechanismField::LwaTrainPerMetre,
        MechanismField::PassByLaeq,
        MechanismField::Tel,
    ];

    /// The mechanisms that report this field: velocities are not kept for the smooth-rail run (d),
    /// band velocity levels and the per-metre L_WA are given for the two models the paper compares,
    /// (c) and (a), and contact loss only happens in the time domain.
    pub fn mechanisms(self) -> &'static [Mechanism] {
        use Mechanism::{Freq, Local, Smooth, Time};
        use MechanismField::*;
        match self {
            ForcePsd
            | SoundPower
            | ForceLevel
            | SoundPowerLevel
            | Lwa
            | SleeperSoundPower
            | SleeperSoundPowerLevel
            | TotalSoundPowerLevel
            | LwaSleeper
            | LwaTotal => &Mechanism::ALL,
            RailVelocityPsd | WheelVelocityPsd => &[Time, Freq, Local],
            RailVelocityLevel | WheelVelocityLevel | LwaPerMetre | LwaTrainPerMetre | PassByLaeq | Tel => &[Time, Freq],
            ContactLossFraction => &[Time, Smooth],
        }
    }

    /// Whether mechanism `m` reports this field.
    pub fn reported_by(self, m: Mechanism) -> bool {
        self.mechanisms().contains(&m)
    }
}

impl MechanismResult {
    /// The value of `field`; `None` if this mechanism does not report it.
    pub fn get(&self, field: MechanismField) -> Option<FieldValue<'_>> {
        use FieldValue::{Bands, Fraction, Spectrum};
        use MechanismField::*;
        match field {
            ForcePsd => Some(Spectrum(&self.force_psd_n2_per_hz)),
            RailVelocityPsd => self.rail_velocity_psd_m2_s2_per_hz.as_deref().map(Spectrum),
            WheelVelocityPsd => self.wheel_velocity_psd_m2_s2_per_hz.as_deref().map(Spectrum),
            SoundPower => Some(Spectrum(&self.sound_power_w_per_hz)),
            ForceLevel => Some(Bands(&self.force_level_third_octave_db)),
            RailVelocityLevel => self.rail_velocity_level_third_octave_db.as_ref().map(Bands),
            WheelVelocityLevel => self.wheel_velocity_level_third_octave_db.as_ref().map(Bands),
            SoundPowerLevel => Some(Bands(&self.lw_third_octave_db)),
            Lwa => Some(FieldValue::Level(self.lwa_db)),
            LwaPerMetre => self.lwa_per_metre_db.map(FieldValue::Level),
            ContactLossFraction => self.contact_loss_fraction.map(Fraction),
            SleeperSoundPower => Some(Spectrum(&self.sleeper_sound_power_w_per_hz)),
            SleeperSoundPowerLevel => Some(Bands(&self.lw_third_octave_sleeper_db)),
            TotalSoundPowerLevel => Some(Bands(&self.lw_third_octave_total_db)),
            LwaSleeper => Some(FieldValue::Level(self.lwa_sleeper_db)),
            LwaTotal => Some(FieldValue::Level(self.lwa_total_db)),
            LwaTrainPerMetre => self.lwa_train_per_metre_db.map(FieldValue::Level),
            PassByLaeq => self.pass_by_laeq_db.map(FieldValue::Level),
            Tel => self.tel_db.map(FieldValue::Level),
        }
    }
}

/// The grid of a run as reported (`grid` in the JSON): the grid the kernels were built on (after the
/// automatic IRF lengthening) and what the run derived from it.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct GridReport {
    #[serde(flatten)]
    pub grid: crate::grid::SimulationGrid,
    /// Transform step actually used, `1/(NΔt)` (Hz), ≤ `irf_frequency_step_hz`.
    pub irf_transform_step_hz: f64,
    /// Relative change that the IRF's last quarter makes ([`crate::track::moving::MovingIrfTable::tail_fraction`]).
    pub irf_tail_fraction: f64,
    /// Time step of the frequency-domain model's stationary kernel (s): Δt or a fraction of it.
    pub frequency_domain_time_step_s: f64,
    /// Upper frequency of the ESD1 table (Hz).
    pub esd1_max_frequency_hz: f64,
    pub run_in_steps: usize,
    pub recorded_steps: usize,
}

fn band_levels(freqs: &[f64], psd: &[f64], bands: &[ThirdOctaveBand], q: Quantity) -> Result<Vec<f64>, Error> {
    Ok(band_mean_squares(freqs, psd, bands)
        .map_err(|e| Error::Setup(e.to_string()))?
        .into_iter()
        .map(|ms| level_db(q, ms))
        .collect())
}

/// L_WA over the bands from 50 Hz up (dB(A)).
fn lwa(levels: &[f64], bands: &[ThirdOctaveBand]) -> f64 {
    let (l, b): (Vec<f64>, Vec<ThirdOctaveBand>) =
        levels.iter().zip(bands).filter(|(_, b)| b.nominal >= 50.0).map(|(l, b)| (*l, *b)).unzip();
    a_weighted_total_db(&l, &b).unwrap_or(f64::NEG_INFINITY)
}

/// The chain of one run (module docs) and the time each stage took, reusing the tables cached in
/// `workspace`. `progress(stage, fraction)` may cancel by returning false.
///
/// # Errors
/// [`Error`]: invalid parameters, cancellation, numerical trouble, or a result that is
/// physically implausible ([`Error::Implausible`]).
pub fn simulate(
    params: &Params,
    workspace: &mut Workspace,
    progress: &mut dyn FnMut(&str, f64) -> bool,
) -> Result<(SimulationReport, SimulationTimings), Error> {
    simulate_with_history(params, workspace, progress).map(|(r, t, _)| (r, t))
}

/// [`simulate`], also returning the recorded time histories of the time-domain run (for
/// [`crate::export`]).
///
/// # Errors
/// As [`simulate`].
pub fn simulate_with_history(
    params: &Params,
    workspace: &mut Workspace,
    progress: &mut dyn FnMut(&str, f64) -> bool,
) -> Result<(SimulationReport, SimulationTimings, History), Error> {
    let model = Model::new(params)?;
    let cost = crate::cost::estimate_run(params, crate::cost::Budget::this_platform());
    if !cost.ok {
        return Err(Error::TooExpensive(cost.message));
    }
    let t0 = crate::wall_clock_s();
    let mut timings = SimulationTimings::default();
    workspace.kernel_tables(params, progress)?;
    // The loop's expansion of the moving kernel is part of the tables' time (made at first use).
    let Some((table, _)) = workspace.rail_kernel(params) else {
        return Err(Error::Setup("the workspace lost its kernel tables".into()));
    };
    timings.track_tables = crate::wall_clock_s() - t0;
    check_kernel_decayed(params, table)?;
    [timings.moving_kernel, timings.stationary_kernel] = workspace.kernel_seconds();

    let t = crate::wall_clock_s();
    let (run_in, recorded) = model.step_counts();
    let rough = workspace.roughness_profile(&model, run_in + recorded)?;
    timings.roughness = crate::wall_clock_s() - t;

    let t = crate::wall_clock_s();
    let Some((table, kernel)) = workspace.rail_kernel(params) else {
        return Err(Error::Setup("the workspace lost its kernel tables".into()));
    };
    let h = run_with_kernel(&model, table, kernel, &rough, run_in, recorded, &mut |x| progress("rolling", 0.9 * x))?;
    // The smooth-rail run depends on no roughness parameter: a roughness-only change reuses it.
    workspace.smooth_run(&model, params, &mut |x| progress("rolling, smooth rail", 0.9 + 0.1 * x))?;
    timings.time_stepping = crate::wall_clock_s() - t;

    let t = crate::wall_clock_s();
    workspace.esd1(&model.track, progress)?;
    timings.esd1 = crate::wall_clock_s() - t;

    let spectra_start = crate::wall_clock_s();
    // What depends on the track or the radiation alone comes from the workspace (the same bits).
    let freqs = welch_frequencies_hz(1.0 / h.time_step_s, welch_segment(params, recorded));
    let derived = TrackDerived {
        pinned_pinned_hz: workspace.pinned_pinned_hz(&model.track),
        sleeper_radiation_efficiency: workspace.sleeper_radiation_efficiencies(&freqs, &params.radiation),
    };
    let (Some(Tables { moving: table, stationary, esd1: esd }), Some(hs)) =
        (workspace.cached(params), workspace.smooth_history(params))
    else {
        return Err(Error::Setup("the workspace lost its tables".into()));
    };

    let mut report = assemble(&model, &h, hs, table, stationary, esd, derived, run_in, recorded)?;
    report.warnings = plausibility(params, &report, table)?;
    timings.spectra = crate::wall_clock_s() - spectra_start;
    timings.total = crate::wall_clock_s() - t0;
    progress("done", 1.0);
    Ok((report, timings, h))
}

/// [`crate::track::moving::MovingIrfTable::tail_fraction`] above which a run is refused: the kernel
/// has not decayed at the longest IRF the grid goes to, and what it leaves out changes the force
/// by a quarter or more.
pub const MAX_TAIL_FRACTION_FOR_A_RUN: f64 = 0.25;
/// For the viscous (causal) law, kernel energy at negative lags beyond this share means the response
/// outlasted the transform's period and wrapped around: the kernel is wrong.
pub const MAX_VISCOUS_WRAPPED_FRACTION: f64 = 0.05;

/// Refuse a kernel that has not decayed within the longest IRF (docs/theory.md §8.3): a lightly damped
/// track rings for longer than the grid can hold, and the truncated kernel would give wrong forces.
fn check_kernel_decayed(params: &Params, table: &MovingIrfTable) -> Result<(), Error> {
    use crate::params::sig;
    let tail = table.tail_fraction(DECAY_CHECK_CONTACT_COMPLIANCE_M_PER_N);
    let wrapped = params.damping.model == crate::params::DampingModel::Viscous
        && table.noncausal_energy_fraction > MAX_VISCOUS_WRAPPED_FRACTION;
    if tail > MAX_TAIL_FRACTION_FOR_A_RUN || wrapped {
        return Err(Error::ModelLimit(format!(
            "the rail's moving impulse response has not decayed within {} s (its last quarter changes the contact \
             force by {} %{}): the track is too lightly damped for the time domain's longest kernel; raise \
             rail.loss_factor, support.pad_loss_factor or support.ballast_loss_factor (for the viscous law, lower \
             the damping.*_reference_hz, which lowers the damping below them), or set simulation.irf_length_s",
            sig(table.key.lags as f64 * table.key.time_step_s),
            sig(100.0 * tail),
            if wrapped {
                format!(
                    ", and {} % of it wrapped round to negative times",
                    sig(100.0 * table.noncausal_energy_fraction)
                )
            } else {
                String::new()
            }
        )));
    }
    Ok(())
}

/// Share of the steps with contact loss above which a warning is given (any loss at all).
pub const CONTACT_LOSS_WARNING_FRACTION: f64 = 0.0;
/// Peak force over the preload above which a warning is given.
pub const PEAK_FORCE_WARNING_RATIO: f64 = 3.0;
/// Over a long record the mean contact force equals the preload (the wheel's mean acceleration
/// vanishes); beyond this fraction a warning says the record is too short.
pub const MEAN_FORCE_TOLERANCE: f64 = 0.02;
/// The momentum balance `mean f + wheel_momentum_force = P` holds for any record to round-off;
/// beyond this fraction of P the step is broken.
pub const MOMENTUM_TOLERANCE: f64 = 1e-6;
/// A-weighted sound power per wheel above which a result is refused as implausible (dB(A) re 1 pW):
/// far above any measured rolling noise (about 100–120 dB(A) per wheel at 300 km/h).
pub const MAX_PLAUSIBLE_LWA_DB: f64 = 150.0;
/// Excess of the time-domain L_WA over both the frequency-domain model and the smooth rail above which
/// a result is refused (dB): parametric excitation adds a few dB, not tens.
pub const MAX_PLAUSIBLE_EXCESS_DB: f64 = 20.0;
/// Share of the hysteretic kernel's energy at negative times above which a warning is given.
pub const NONCAUSAL_WARNING_FRACTION: f64 = 0.1;
/// Excess above which a warning is given (dB).
pub const EXCESS_WARNING_DB: f64 = 6.0;

/// Checks a finished run against what a passive system can do; returns the warnings, or an error for
/// a result that cannot be physics (docs/theory.md §10.1).
fn plausibility(params: &Params, r: &SimulationReport, table: &MovingIrfTable) -> Result<Vec<Warning>, Error> {
    use crate::params::sig;
    let p = params.wheel.preload_n;
    let implausible = |what: String| {
        Err(Error::Implausible(format!(
            "{what}; this is numerical trouble, not a result (parameters: speed {} km/h, pads {} MN/m, \
             spacing {} m, grid {} steps per bay)",
            sig(params.speed_m_s * 3.6),
            sig(params.support.pad_stiffness_n_m / 1e6),
            sig(params.support.spacing_m),
            r.grid.grid.steps_per_bay
        )))
    };
    use Mechanism::{Freq, Local, Smooth, Time};
    let lwa = |m: Mechanism| r.mechanism(m).lwa_db.0;
    // Levels may be −∞ (no excitation at all: a smooth rail in the linear models); NaN and +∞ never.
    let all_finite =
        [Time, Smooth].into_iter().flat_map(|m| &r.mechanism(m).force_psd_n2_per_hz).all(|x| x.is_finite())
            && Mechanism::ALL.into_iter().map(lwa).all(|x| !x.is_nan() && x != f64::INFINITY);
    if !all_finite {
        return implausible("the spectra contain non-finite values".into());
    }
    // The momentum balance holds for any record; a violation is a broken step, not physics.
    let balance = r.mean_force_n + r.wheel_momentum_force_n - p;
    if balance.abs() > MOMENTUM_TOLERANCE * p {
        return implausible(format!(
            "the mean contact force {} N and the wheel's momentum change ({} N over the record) do not add up to \
             the preload {} N",
            sig(r.mean_force_n),
            sig(r.wheel_momentum_force_n),
            sig(p)
        ));
    }
    if lwa(Time) > MAX_PLAUSIBLE_LWA_DB || lwa(Smooth) > MAX_PLAUSIBLE_LWA_DB {
        return implausible(format!(
            "L_WA = {} dB(A) per wheel (smooth rail {} dB(A)) is above {MAX_PLAUSIBLE_LWA_DB} dB(A)",
            sig(lwa(Time)),
            sig(lwa(Smooth))
        ));
    }
    let reference = lwa(Freq).max(lwa(Local)).max(lwa(Smooth));
    let excess = lwa(Time) - reference;
    if excess > MAX_PLAUSIBLE_EXCESS_DB {
        return implausible(format!(
            "the time-domain L_WA exceeds the frequency-domain model and the smooth rail by {} dB",
            sig(excess)
        ));
    }
    let mut w = Vec::new();
    if (r.mean_force_n / p - 1.0).abs() > MEAN_FORCE_TOLERANCE {
        w.push(Warning::new(
            warnings::SHORT_RECORD,
            format!(
                "the mean contact force {} N differs from the static load {} N by {} %: over this short record the \
                 wheel's vertical momentum changed ({} N of the difference); simulate longer for steady levels",
                warnings::approx(r.mean_force_n),
                warnings::approx(p),
                warnings::approx(100.0 * (r.mean_force_n / p - 1.0)),
                warnings::approx(r.wheel_momentum_force_n)
            ),
        ));
    }
    if let Some(loss) = r.mechanism(Time).contact_loss_fraction.filter(|&x| x > CONTACT_LOSS_WARNING_FRACTION) {
        w.push(Warning::new(
            warnings::CONTACT_LOSS,
            format!(
                "the wheel lost contact in {} % of the steps: the roughness is large for this load, and the \
                 linear frequency-domain model does not apply there",
                warnings::approx(100.0 * loss)
            ),
        ));
    }
    if r.max_force_n > PEAK_FORCE_WARNING_RATIO * p {
        w.push(Warning::new(
            warnings::PEAK_FORCE,
            format!(
                "the contact force peaks at {} kN, {} times the static load {} kN",
                warnings::approx(r.max_force_n / 1e3),
                warnings::approx(r.max_force_n / p),
                warnings::approx(p / 1e3)
            ),
        ));
    }
    if excess > EXCESS_WARNING_DB {
        w.push(Warning::new(
            warnings::LARGE_TIME_DOMAIN_EXCESS,
            format!("the time-domain L_WA exceeds the frequency-domain model by {} dB(A), more than parametric excitation usually adds", warnings::approx(excess)),
        ));
    }
    if let Some(m) = roughness_coverage(params) {
        w.push(Warning::new(warnings::ROUGHNESS_RANGE, m));
    }
    w.extend(grid_warnings(params, table));
    Ok(w)
}

/// The frequencies (Hz) at speed v that the roughness spectrum's wavelength range excites,
/// `[v κ_lo, v κ_hi]` from its band edges (cycles/m); `None` for a smooth rail.
pub fn roughness_frequency_range_hz(params: &Params) -> Option<(f64, f64)> {
    let bands = params.roughness.bands().ok()?;
    let b = bands.bands();
    let (first, last) = (b.first()?.0, b.last()?.0);
    let v = params.speed_m_s;
    Some((v * crate::roughness::wavenumber_band(first).lower, v * crate::roughness::wavenumber_band(last).upper))
}

/// A sentence if the roughness spectrum leaves analysed bands (50 Hz – 5 kHz) without excitation at
/// this speed: their frequency-domain levels are then −∞ (`null`), which is the data's limit, not
/// the grid's.
fn roughness_coverage(params: &Params) -> Option<String> {
    let (lo, hi) = roughness_frequency_range_hz(params)?;
    let (band_lo, band_hi) = crate::grid::analysed_range_hz();
    (lo > band_lo || hi < band_hi).then(|| {
        format!(
            "the roughness spectrum spans wavelengths that, at {} km/h, excite {} Hz … {} Hz only: bands outside have no \
             roughness excitation (their frequency-domain levels are empty), only the parametric part",
            warnings::approx(params.speed_m_s * 3.6),
            warnings::approx(lo),
            warnings::approx(hi)
        )
    })
}

/// Warnings about the numerical grid and the operating point, shared by the track and simulation
/// reports.
pub fn grid_warnings(params: &Params, table: &MovingIrfTable) -> Vec<Warning> {
    use crate::params::sig;
    let mut w = Vec::new();
    let tail = table.tail_fraction(DECAY_CHECK_CONTACT_COMPLIANCE_M_PER_N);
    if tail > MAX_TAIL_FRACTION {
        w.push(Warning::new(
            warnings::IRF_NOT_DECAYED,
            format!(
                "the rail's moving impulse response has not decayed within {} s (its last quarter still carries {} % \
                 of the static compliance): low-frequency results are approximate",
                sig(table.key.lags as f64 * table.key.time_step_s),
                sig(100.0 * tail)
            ),
        ));
    }
    if !params.wheel.rigid {
        let (_, quasi) = crate::wheel::Wheel::new(params).split_modes(table.key.time_step_s);
        if !quasi.is_empty() {
            w.push(Warning::new(
                warnings::WHEEL_MODES_QUASI_STATIC,
                format!(
                    "{} wheel mode(s) above {} Hz (0.4 × the sampling rate) act as static compliance in the time domain",
                    quasi.len(),
                    sig(crate::wheel::MAX_DYNAMIC_MODE_FRACTION_OF_FS / table.key.time_step_s)
                ),
            ));
        }
    }
    if table.noncausal_energy_fraction > NONCAUSAL_WARNING_FRACTION {
        w.push(Warning::new(
            warnings::NONCAUSAL_KERNEL,
            format!(
                "{} % of the hysteretic rail kernel's energy lies before the impulse and is cut off (Table 1: 3 %): with \
                 loss factors this large the time-domain model departs from the hysteretic law; damping.model = viscous \
                 is causal",
                sig(100.0 * table.noncausal_energy_fraction)
            ),
        ));
    }
    let v_cr = params.critical_speed_m_s();
    if params.speed_m_s > 0.5 * v_cr {
        w.push(Warning::new(
            warnings::NEAR_CRITICAL_SPEED,
            format!(
                "the speed is {} % of the track's critical speed {} km/h: the moving response differs strongly from the stationary one",
                sig(100.0 * params.speed_m_s / v_cr),
                sig(v_cr * 3.6)
            ),
        ));
    }
    w
}

#[allow(clippy::too_many_arguments)]
/// Results of the track or of the radiation parameters alone that a run uses ([`Workspace`] keeps
/// them across runs).
struct TrackDerived {
    /// [`crate::track::Track::locate_pinned_pinned_hz`].
    pinned_pinned_hz: f64,
    /// The sleepers' radiation efficiency on the Welch grid of the run.
    sleeper_radiation_efficiency: Vec<f64>,
}

/// The Welch segment length (samples) of a run of `recorded` steps: the parameter's, at most half
/// the record's next power of two, at least 64.
fn welch_segment(params: &Params, recorded: usize) -> usize {
    params.simulation.welch_segment.min(recorded.next_power_of_two() / 2).max(64)
}

#[allow(clippy::too_many_arguments)]
fn assemble(
    model: &Model,
    h: &History,
    hs: &History,
    table: &MovingIrfTable,
    stationary: &MovingIrfTable,
    esd: &Esd1Table,
    derived: TrackDerived,
    run_in: usize,
    recorded: usize,
) -> Result<SimulationReport, Error> {
    let params = &model.params;
    let noncausal = table.noncausal_energy_fraction;
    let err = |e: crate::spectrum::SpectrumError| Error::Setup(e.to_string());
    let fs = 1.0 / h.time_step_s;
    let seg = welch_segment(params, recorded);
    let pf = welch_psd(&h.force_n, fs, seg).map_err(err)?;
    let pfs = welch_psd(&hs.force_n, fs, seg).map_err(err)?;
    let pr = welch_psd(&h.rail_displacement_m, fs, seg).map_err(err)?;
    let pw = welch_psd(&h.wheel_displacement_m, fs, seg).map_err(err)?;
    let freqs = pf.frequencies_hz.clone();
    let w2: Vec<f64> = freqs.iter().map(|f| (2.0 * std::f64::consts::PI * f).powi(2)).collect();
    let rail_v: Vec<f64> = pr.psd.iter().zip(&w2).map(|(p, w)| p * w).collect();
    let wheel_v: Vec<f64> = pw.psd.iter().zip(&w2).map(|(p, w)| p * w).collect();
    // The Welch grid is an FFT grid of `seg` points: one FFT per load position gives α_r there. The
    // stationary kernel samples M times finer (M ≥ 1): an M·seg-point FFT has the same frequencies.
    let over = (h.time_step_s / stationary.key.time_step_s).round() as usize;
    let mut local = stationary.receptance_on_fft_grid(seg * over);
    for row in &mut local {
        row.truncate(seg / 2 + 1);
    }
    let fd = frequency_domain(model, &local[..], &freqs);
    let esd_grid: Vec<f64> = freqs.iter().map(|&f| esd.at(f)).collect();
    let sleeper_grid: Vec<f64> = freqs.iter().map(|&f| esd.sleeper_displacement_at(f)).collect();
    let rad = &params.radiation;
    let sleeper_sigma = derived.sleeper_radiation_efficiency;
    if sleeper_sigma.len() != freqs.len() {
        return Err(Error::Setup("the sleepers' radiation efficiency is not on the run's Welch grid".into()));
    }
    let width = params.rail.foot_width_m;
    // The rail's radiation efficiency once per frequency, for the four mechanisms' spectra.
    let rail_sigma: Vec<f64> =
        freqs.iter().map(|&f| radiation_efficiency(rad.efficiency, f, width, rad.sound_speed_m_s)).collect();
    let power = |sff: &[f64]| -> Vec<f64> {
        (0..freqs.len())
            .map(|i| sound_power_density_with(rad, width, freqs[i], rail_sigma[i], sff[i], esd_grid[i]))
            .collect()
    };
    let sleeper_power = |sff: &[f64]| -> Vec<f64> {
        (0..freqs.len())
            .map(|i| sleeper_sound_power_density(rad, freqs[i], sleeper_sigma[i], sff[i], sleeper_grid[i]))
            .collect()
    };
    let rho_c = rad.air_density_kg_m3 * rad.sound_speed_m_s;
    let bands = third_octave_bands(25.0, 5000.0).map_err(err)?;
    let bl = |psd: &[f64], q: Quantity| band_levels(&freqs, psd, &bands, q).map(Levels);
    let per_metre = 10.0 * rad.train_length_m.log10();
    let n = h.force_n.len() as f64;
    // The force and the vibration under the contact of each mechanism; the smooth-rail run keeps its
    // force only.
    let time = ContactResponse {
        force_psd_n2_per_hz: pf.psd,
        rail_velocity_psd_m2_s2_per_hz: rail_v,
        wheel_velocity_psd_m2_s2_per_hz: wheel_v,
    };
    let response = |m: Mechanism| match m {
        Mechanism::Time => Some(&time),
        Mechanism::Freq => Some(&fd.mean_receptance),
        Mechanism::Local => Some(&fd.local_receptance),
        Mechanism::Smooth => None,
    };
    let mechanisms = PerMechanism::try_from_fn(|m| -> Result<MechanismResult, Error> {
        use MechanismField::*;
        let force = response(m).map_or(&pfs.psd, |r| &r.force_psd_n2_per_hz);
        let reported = |field: MechanismField| response(m).filter(|_| field.reported_by(m));
        let sound_power = power(force);
        let lw = bl(&sound_power, Quantity::SoundPower)?;
        let lwa_db = lwa(&lw.0, &bands);
        let sleeper_sound_power = sleeper_power(force);
        let lw_sleeper = bl(&sleeper_sound_power, Quantity::SoundPower)?;
        let total: Vec<f64> = sound_power.iter().zip(&sleeper_sound_power).map(|(r, s)| r + s).collect();
        let lw_total = bl(&total, Quantity::SoundPower)?;
        let lwa_total = lwa(&lw_total.0, &bands);
        let pass_by = LwaPerMetre
            .reported_by(m)
            .then(|| params.pass_by.levels(lwa_total, rad.train_length_m, params.speed_m_s, rho_c))
            .flatten();
        Ok(MechanismResult {
            force_psd_n2_per_hz: force.clone(),
            rail_velocity_psd_m2_s2_per_hz: reported(RailVelocityPsd).map(|r| r.rail_velocity_psd_m2_s2_per_hz.clone()),
            wheel_velocity_psd_m2_s2_per_hz: reported(WheelVelocityPsd)
                .map(|r| r.wheel_velocity_psd_m2_s2_per_hz.clone()),
            sound_power_w_per_hz: sound_power,
            force_level_third_octave_db: bl(force, Quantity::Force)?,
            rail_velocity_level_third_octave_db: reported(RailVelocityLevel)
                .map(|r| bl(&r.rail_velocity_psd_m2_s2_per_hz, Quantity::Velocity))
                .transpose()?,
            wheel_velocity_level_third_octave_db: reported(WheelVelocityLevel)
                .map(|r| bl(&r.wheel_velocity_psd_m2_s2_per_hz, Quantity::Velocity))
                .transpose()?,
            lw_third_octave_db: lw,
            lwa_db: Level(lwa_db),
            lwa_per_metre_db: LwaPerMetre.reported_by(m).then_some(Level(lwa_db - per_metre)),
            contact_loss_fraction: match m {
                Mechanism::Time => Some(h.contact_loss_steps as f64 / n),
                Mechanism::Smooth => Some(hs.contact_loss_steps as f64 / n),
                Mechanism::Freq | Mechanism::Local => None,
            },
            sleeper_sound_power_w_per_hz: sleeper_sound_power,
            lwa_sleeper_db: Level(lwa(&lw_sleeper.0, &bands)),
            lw_third_octave_sleeper_db: lw_sleeper,
            lw_third_octave_total_db: lw_total,
            lwa_total_db: Level(lwa_total),
            lwa_train_per_metre_db: LwaTrainPerMetre
                .reported_by(m)
                .then_some(Level(params.pass_by.lwa_per_metre_db(lwa_total))),
            pass_by_laeq_db: PassByLaeq.reported_by(m).then_some(Level(pass_by.map_or(f64::NAN, |l| l.laeq_tp_db))),
            tel_db: Tel.reported_by(m).then_some(Level(pass_by.map_or(f64::NAN, |l| l.tel_db))),
        })
    })?;
    let steps_per_bay = params.support.spacing_m / (params.speed_m_s * h.time_step_s);
    let excerpt_len = ((EXCERPT_S * fs).max(EXCERPT_BAYS as f64 * steps_per_bay).round() as usize).min(h.force_n.len());
    let cut = |v: &[f64]| v[..excerpt_len.min(v.len())].to_vec();
    Ok(SimulationReport {
        frequency_hz: freqs.clone(),
        roughness_psd_m2_per_hz: fd.roughness_psd_m2_per_hz,
        esd1_mean_m3_per_n2: esd_grid,
        sleeper_displacement_mean_m2_per_n2: sleeper_grid,
        sleeper_radiation_efficiency: sleeper_sigma,
        tsi_limit_80_kmh_db: Level(params.pass_by.vehicle_category.tsi_limits_db().0),
        tsi_limit_250_kmh_db: Level(params.pass_by.vehicle_category.tsi_limits_db().1.unwrap_or(f64::NAN)),
        third_octave_hz: bands.iter().map(|b| b.centre).collect(),
        third_octave_nominal_hz: bands.iter().map(|b| b.nominal).collect(),
        mechanisms,
        mean_force_n: h.force_n.iter().sum::<f64>() / n,
        wheel_momentum_force_n: params.wheel.mass_kg * h.wheel_velocity_change_m_s / (n * h.time_step_s)
            - (h.force_n.last().copied().unwrap_or(h.force_before_record_n) - h.force_before_record_n) / (2.0 * n),
        max_force_n: h.force_n.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
        min_force_n: h.force_n.iter().cloned().fold(f64::INFINITY, f64::min),
        static_rail_deflection_m: h.static_rail_deflection_m,
        static_compression_m: h.static_compression_m,
        max_newton_iterations: h.max_newton_iterations,
        noncausal_energy_fraction: noncausal,
        time_step_s: h.time_step_s,
        recorded_steps: recorded,
        sleeper_passing_hz: params.speed_m_s / params.support.spacing_m,
        pinned_pinned_hz: derived.pinned_pinned_hz,
        grid: GridReport {
            grid: crate::grid::SimulationGrid::of_key(&table.key, params.simulation.irf_length_s.is_none()),
            irf_transform_step_hz: table.key.effective_frequency_step_hz(),
            irf_tail_fraction: table.tail_fraction(DECAY_CHECK_CONTACT_COMPLIANCE_M_PER_N),
            frequency_domain_time_step_s: stationary.key.time_step_s,
            esd1_max_frequency_hz: esd.max_frequency_hz(),
            run_in_steps: run_in,
            recorded_steps: recorded,
        },
        warnings: Vec::new(),
        excerpt: TimeExcerpt {
            time_s: (0..excerpt_len).map(|k| k as f64 / fs).collect(),
            force_n: cut(&h.force_n),
            rail_displacement_m: cut(&h.rail_displacement_m),
            wheel_displacement_m: cut(&h.wheel_displacement_m),
            smooth_force_n: cut(&hs.force_n),
            smooth_rail_displacement_m: cut(&hs.rail_displacement_m),
            roughness_m: cut(&h.roughness_m),
        },
    })
}
