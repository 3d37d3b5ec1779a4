//! The one cache of the expensive tables, owned by the caller (the pattern of RustFFT's planner): the
//! moving and stationary rail kernels of a track and time grid, the bay-averaged ESD1 of a track,
//! the smooth-rail run (which no roughness parameter changes), and two small results that a
//! roughness or wheel change would otherwise recompute ([`Workspace::pinned_pinned_hz`],
//! [`Workspace::sleeper_radiation_efficiencies`]).
//!
//! A sequence of runs (the page's Worker, a sweep, a test) keeps one [`Workspace`] and passes it to
//! [`crate::pipeline::simulate`] and [`crate::track::report::track_report`]; a run that changes only
//! roughness or wheel parameters finds both tables here. Every table is returned exactly when a
//! fresh build would give it (each is stored with the key it was requested with), so a cached result
//! is bit-identical to a fresh one (`tests/reference/parameter_space.rs`). [`Workspace::stale`] and
//! [`parts_to_recompute`] say, without computing, what a parameter change makes stale: the page asks
//! them instead of re-implementing the keys.

use crate::error::Error;
use crate::model::Model;
use crate::params::Params;
use crate::simulation::{History, RailKernel};
use crate::track::energy::{Esd1Part, Esd1Table};
use crate::track::moving::{MovingIrfKey, MovingIrfTable, StationaryPart};
use crate::track::Track;
use serde::{Deserialize, Serialize};

/// Largest [`MovingIrfTable::tail_fraction`] accepted by the automatic grid: dropping the IRF's last
/// quarter may change the band-RMS series compliance by at most 5 % (docs/theory.md §8.3). Table 1
/// at 0.05 s: 2.6 % (and doubling the length changes its band force levels by ≤ 0.01 dB,
/// `tests/reference/convergence.rs`); 10 MN/m pads: 6.8 % at 0.05 s, 0.4 % at 0.1 s.
pub const MAX_TAIL_FRACTION: f64 = 5e-2;

/// The Hertz compliance used in the decay check (m/N): that of the stiffest contact the accepted
/// inputs allow (4 GN/m: 300 kN on the stiffest steel and smallest radii), so that the check is
/// conservative for every wheel and depends on the track alone (a wheel change never changes the
/// grid, hence never rebuilds the track tables).
pub const DECAY_CHECK_CONTACT_COMPLIANCE_M_PER_N: f64 = 2.5e-10;

/// Oversampling of the frequency-domain model's stationary kernel relative to the time grid, so that
/// its receptance is free of the time grid's aliasing at every band (docs/theory.md §8.4): the
/// smallest integer M with `M f_s ≥ FD_MIN_SAMPLING_RATE_HZ`.
pub const FD_MIN_SAMPLING_RATE_HZ: f64 = 16_000.0;

/// Upper frequency of the ESD1 table (Hz): just above the top band's upper edge (5.62 kHz), the same
/// for every time grid, so ESD1 depends on the track alone (docs/theory.md §8.5). Above it (the
/// Welch grid reaches f_s/2 ≥ 8.4 kHz) ESD1 is extrapolated log–log; no band level uses that part.
pub const ESD1_MAX_FREQUENCY_HZ: f64 = 6_000.0;

/// The key of the kernel tables of a parameter set: the moving kernel's key on the automatic or
/// overridden grid, and whether the IRF length is automatic (then the build may lengthen it).
fn tables_key(params: &Params) -> (MovingIrfKey, bool) {
    let grid = params.grid();
    (MovingIrfKey::for_grid(params, &grid), grid.irf_length_auto)
}

/// The key of the stationary kernel (v = 0) that belongs to the moving kernel of `moving` on an IRF
/// of `irf_length_s`: the same track, positions and frequency step, the time step divided by the
/// oversampling that brings the sampling rate to at least [`FD_MIN_SAMPLING_RATE_HZ`].
fn stationary_key(moving: &MovingIrfKey, irf_length_s: f64) -> MovingIrfKey {
    let mut skey = moving.clone();
    let over = (FD_MIN_SAMPLING_RATE_HZ * skey.time_step_s).ceil().max(1.0) as usize;
    skey.speed_m_s = 0.0;
    skey.steps_per_bay *= over;
    skey.time_step_s /= over as f64;
    skey.lags = (irf_length_s / skey.time_step_s).ceil() as usize;
    skey
}

/// How many tables a workspace has built (for reports and tests of the cache).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Builds {
    /// Moving and stationary kernel tables (a lengthened IRF counts each length).
    pub kernel_tables: usize,
    pub esd1_tables: usize,
    /// Smooth-rail runs of the loop ([`Workspace::smooth_run`]).
    pub smooth_runs: usize,
    /// Roughness profiles synthesised or resampled ([`Workspace::roughness_profile`]).
    pub roughness_profiles: usize,
}

/// What a run of some parameters would rebuild in a workspace.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Stale {
    pub kernel_tables: bool,
    pub esd1: bool,
}

/// The cached tables (module docs).
#[derive(Clone, Debug, Default)]
pub struct Workspace {
    moving: Option<MovingIrfTable>,
    stationary: Option<MovingIrfTable>,
    /// The key the cached kernel tables were requested with.
    requested: Option<(MovingIrfKey, bool)>,
    /// The moving table expanded for the loop (it checks that it is of that table), made when a run
    /// first asks for it ([`Workspace::rail_kernel`]): a track report, on a helper Worker of the
    /// page, never does.
    rail_kernel: std::sync::OnceLock<RailKernel>,
    esd1: Option<Esd1Table>,
    /// The smooth-rail run and the parameters it was run for, roughness left out ([`smooth_key`]).
    smooth: Option<(Params, History)>,
    /// A moving kernel built elsewhere ([`Workspace::offer_moving_table`]), taken by the next
    /// [`Workspace::kernel_tables`] whose build needs that key.
    offered: Option<MovingIrfTable>,
    /// Likewise its stationary kernel ([`Workspace::offer_stationary_table`]).
    offered_stationary: Option<MovingIrfTable>,
    /// The located pinned–pinned frequency (Hz) of a track.
    pinned_pinned: Option<(Track, f64)>,
    /// The sleepers' radiation efficiencies on a frequency grid, with what they depend on.
    sleeper_efficiency: Option<(SleeperEfficiencyKey, Vec<f64>)>,
    /// The roughness profile before its gain ([`Model::roughness_profile_at_0_db`]), the parameters it
    /// was made for with the offset left out ([`roughness_key`]), and its length in steps.
    roughness: Option<(Params, usize, Vec<f64>)>,
    builds: Builds,
    /// Wall time (s) of the moving and the stationary kernel in the last [`Workspace::kernel_tables`]
    /// (each 0 if it was cached or offered).
    kernel_seconds: [f64; 2],
}

/// What [`crate::radiation::baffled_rectangle_efficiencies`] depends on: the frequencies (Hz), the
/// sleeper's length and width (m) and the speed of sound (m/s).
type SleeperEfficiencyKey = (Vec<f64>, f64, f64, f64);

/// What the smooth-rail run depends on: every parameter but the roughness (its profile is zero, so
/// the spectrum, offset, seed and contact filter do not enter it).
fn smooth_key(params: &Params) -> Params {
    Params { roughness: crate::roughness::RoughnessParams::default(), ..params.clone() }
}

/// What [`Model::roughness_profile_at_0_db`] depends on: every parameter but the roughness offset,
/// which is its gain ([`Model::roughness_gain`]).
fn roughness_key(params: &Params) -> Params {
    Params {
        roughness: crate::roughness::RoughnessParams { offset_db: 0.0, ..params.roughness.clone() },
        ..params.clone()
    }
}

impl Workspace {
    pub fn new() -> Workspace {
        Workspace::default()
    }

    /// Wall time (s) of the moving kernel (with its longer IRFs and tail checks) and of the
    /// stationary kernel in the last [`Workspace::kernel_tables`]; 0 for one that was cached, or
    /// offered by the page's Workers.
    pub fn kernel_seconds(&self) -> [f64; 2] {
        self.kernel_seconds
    }

    /// How many tables this workspace has built.
    pub fn builds(&self) -> Builds {
        self.builds
    }

    /// What a run of `params` (valid) would rebuild here.
    pub fn stale(&self, params: &Params) -> Stale {
        Stale {
            kernel_tables: self.requested.as_ref() != Some(&tables_key(params)),
            esd1: !self.esd1.as_ref().is_some_and(|e| e.track == Track::new(params)),
        }
    }

    /// The moving kernel and the stationary (v = 0, oversampled) kernel of `params` (valid), reusing
    /// the cached ones when their key matches. The automatic grid lengthens the IRF (doubling, up to
    /// [`crate::grid::IRF_LENGTH_MAX_S`] and within the cost budget) while its tail has not decayed
    /// (docs/theory.md §8.3). `progress(stage, fraction)` may cancel by returning false.
    ///
    /// # Errors
    /// [`Error::Cancelled`], or a key off the bay grid ([`Error::Setup`]).
    pub fn kernel_tables(
        &mut self,
        params: &Params,
        progress: &mut dyn FnMut(&str, f64) -> bool,
    ) -> Result<(&MovingIrfTable, &MovingIrfTable), Error> {
        let wanted = tables_key(params);
        self.kernel_seconds = [0.0; 2];
        if self.requested.as_ref() != Some(&wanted) || self.moving.is_none() || self.stationary.is_none() {
            let t0 = crate::wall_clock_s();
            self.moving = None;
            self.stationary = None;
            self.requested = None;
            self.rail_kernel = std::sync::OnceLock::new();
            let mut g = params.grid();
            let auto = g.irf_length_auto;
            let mut table = match self.offered.take() {
                Some(t) if t.key == wanted.0 => t,
                _ => MovingIrfTable::build(&wanted.0, &mut |x| progress("moving impulse response", x))?,
            };
            self.builds.kernel_tables += 1;
            while auto
                && table.tail_fraction(DECAY_CHECK_CONTACT_COMPLIANCE_M_PER_N) > MAX_TAIL_FRACTION
                && 2.0 * g.irf_length_s <= crate::grid::IRF_LENGTH_MAX_S * (1.0 + 1e-9)
                && crate::cost::estimate_grid(params, &g.with_longer_irf(params), crate::cost::Budget::this_platform())
                    .ok
            {
                g = g.with_longer_irf(params);
                let longer = MovingIrfKey::for_grid(params, &g);
                table = MovingIrfTable::build(&longer, &mut |x| progress("moving impulse response (longer)", x))?;
                self.builds.kernel_tables += 1;
            }
            let t1 = crate::wall_clock_s();
            let skey = stationary_key(&table.key, g.irf_length_s);
            // Not oversampled (over = 1, e.g. Table 1 at 300 km/h), it is on the moving kernel's time
            // grid and takes that kernel's lag-0 tail instead of computing it again.
            let stationary = match self.offered_stationary.take() {
                Some(t) if t.key == skey => t,
                _ => MovingIrfTable::build_stationary_beside(&skey, &table, &mut |x| {
                    progress("causal stationary receptance", x)
                })?,
            };
            self.builds.kernel_tables += 1;
            self.kernel_seconds = [t1 - t0, crate::wall_clock_s() - t1];
            self.moving = Some(table);
            self.stationary = Some(stationary);
            self.requested = Some(wanted);
        }
        Ok((self.moving.as_ref().unwrap(), self.stationary.as_ref().unwrap()))
    }

    /// The key of the moving kernel that a run of `params` (valid) would build first here, or `None`
    /// if its kernel tables are cached. The page builds that kernel in parts on several Workers
    /// ([`MovingIrfTable::build_part`]) and offers it ([`Workspace::offer_moving_table`]).
    /// A run above the platform's cost budget gets `None` too: its run refuses it before any work
    /// ([`crate::cost`]), and no part of its kernel should be built meanwhile.
    pub fn moving_key_to_build(&self, params: &Params) -> Option<MovingIrfKey> {
        let wanted = tables_key(params);
        let affordable = crate::cost::estimate_grid(params, &params.grid(), crate::cost::Budget::this_platform()).ok;
        (affordable && (self.requested.as_ref() != Some(&wanted) || self.moving.is_none())).then_some(wanted.0)
    }

    /// The key of the stationary kernel that a run of `params` (valid) would build next here, if its
    /// moving kernel is the one offered ([`Workspace::offer_moving_table`]), needs no longer IRF and
    /// does not hold the stationary kernel's point receptances (it does on its own grid:
    /// [`MovingIrfTable::point_receptances_for`], and the rest is one FFT per position), or `None`.
    /// The page builds it in parts on several Workers ([`MovingIrfTable::build_stationary_part`])
    /// and offers it ([`Workspace::offer_stationary_table`]), which takes the moving kernel's lag-0
    /// tail where it fits, as a build here would.
    pub fn stationary_key_to_build(&self, params: &Params) -> Option<MovingIrfKey> {
        let (wanted, auto) = tables_key(params);
        let table = self.offered.as_ref().filter(|t| t.key == wanted)?;
        let longer = auto && table.tail_fraction(DECAY_CHECK_CONTACT_COMPLIANCE_M_PER_N) > MAX_TAIL_FRACTION;
        let skey = stationary_key(&wanted, params.grid().irf_length_s);
        // On the moving kernel's own grid the stationary kernel takes its point receptances
        // (MovingIrfTable::build_stationary_beside): nothing is left worth building in parts.
        (!longer && table.point_receptances_for(&skey).is_none()).then_some(skey)
    }

    /// Hold the stationary kernel of `key` ([`Workspace::stationary_key_to_build`]) put together from
    /// `parts` built elsewhere, with the offered moving kernel's lag-0 tail where it fits (else the
    /// tail is computed here), for the next [`Workspace::kernel_tables`] that needs it.
    ///
    /// # Errors
    /// [`Error::Setup`] if the parts do not make the table of `key`.
    pub fn offer_stationary_table(&mut self, key: &MovingIrfKey, parts: Vec<StationaryPart>) -> Result<(), Error> {
        let tail = self.offered.as_ref().map(|t| &t.lag0_tail);
        self.offered_stationary = Some(MovingIrfTable::from_stationary_parts(key, parts, tail)?);
        Ok(())
    }

    /// Hold `table`, built elsewhere for [`Workspace::moving_key_to_build`], for the next
    /// [`Workspace::kernel_tables`] that needs its key (it is then used exactly as if built there:
    /// a table from parts is bit-identical to one built whole).
    pub fn offer_moving_table(&mut self, table: MovingIrfTable) {
        self.offered = Some(table);
    }

    /// The track whose ESD1 table a run of `params` (valid) would build here, or `None` if it is
    /// cached. The page builds it in parts on several Workers ([`Esd1Table::build_part`]) and
    /// offers it ([`Workspace::offer_esd1`]).
    pub fn esd1_track_to_build(&self, params: &Params) -> Option<Track> {
        self.stale(params).esd1.then(|| Track::new(params))
    }

    /// Hold the ESD1 table of `track` up to [`ESD1_MAX_FREQUENCY_HZ`] put together from `parts`
    /// built elsewhere ([`Esd1Table::from_parts`]: the same numbers as a build here), for the runs
    /// of that track.
    ///
    /// # Errors
    /// [`Error::Setup`] if the parts do not make the table.
    pub fn offer_esd1(&mut self, track: &Track, parts: &[Esd1Part]) -> Result<(), Error> {
        self.esd1 = Some(Esd1Table::from_parts(track, ESD1_MAX_FREQUENCY_HZ, parts)?);
        self.builds.esd1_tables += 1;
        Ok(())
    }

    /// The bay-averaged ESD1 table of `track` up to [`ESD1_MAX_FREQUENCY_HZ`], reusing the cached
    /// one of the same track.
    ///
    /// # Errors
    /// [`Error::Cancelled`] if `progress` asked to stop before the build.
    pub fn esd1(&mut self, track: &Track, progress: &mut dyn FnMut(&str, f64) -> bool) -> Result<&Esd1Table, Error> {
        if !self.esd1.as_ref().is_some_and(|e| e.track == *track) {
            if !progress("ESD1", 0.0) {
                return Err(Error::Cancelled);
            }
            self.esd1 = Some(Esd1Table::build(track, ESD1_MAX_FREQUENCY_HZ));
            self.builds.esd1_tables += 1;
        }
        Ok(self.esd1.as_ref().unwrap())
    }
}

impl Workspace {
    /// Run `model` (of `params`) on a perfectly smooth rail, mechanism (d) of docs/theory.md §6, on
    /// the cached moving kernel of `params` ([`Workspace::kernel_tables`] first), unless the cached
    /// smooth run is of the same parameters but the roughness: it is the same computation on the same
    /// inputs, so the cached history is bit-identical to a fresh one (`tests/fast/pipeline.rs`).
    /// [`Workspace::smooth_history`] gives it.
    ///
    /// # Errors
    /// [`Error::Setup`] if the kernel tables of `params` are not here; as [`crate::simulation::run`].
    pub fn smooth_run(
        &mut self,
        model: &Model,
        params: &Params,
        progress: &mut dyn FnMut(f64) -> bool,
    ) -> Result<(), Error> {
        let key = smooth_key(params);
        if self.smooth.as_ref().is_some_and(|(k, _)| *k == key) {
            return Ok(());
        }
        self.smooth = None;
        let Some((table, kernel)) = self.rail_kernel(params) else {
            return Err(Error::Setup("the smooth-rail run needs the kernel tables of its parameters".into()));
        };
        let (run_in, recorded) = model.step_counts();
        let zero = vec![0.0; run_in + recorded];
        let h = crate::simulation::run_with_kernel(model, table, kernel, &zero, run_in, recorded, progress)?;
        self.builds.smooth_runs += 1;
        self.smooth = Some((key, h));
        Ok(())
    }

    /// The roughness under the wheel at `steps` steps of `model` ([`Model::roughness_profile`], the
    /// same bits): its profile before the gain is kept, so that a run that changes only the
    /// roughness offset scales the kept one instead of synthesising it again (about 2 ms in wasm).
    ///
    /// # Errors
    /// As [`Model::roughness_profile`].
    pub fn roughness_profile(&mut self, model: &Model, steps: usize) -> Result<Vec<f64>, Error> {
        let key = roughness_key(&model.params);
        if !self.roughness.as_ref().is_some_and(|(k, n, _)| *n == steps && *k == key) {
            self.roughness = None;
            let profile = model.roughness_profile_at_0_db(steps)?;
            self.builds.roughness_profiles += 1;
            self.roughness = Some((key, steps, profile));
        }
        let (_, _, profile) = self.roughness.as_ref().expect("kept just above");
        Ok(model.scale_roughness_profile(profile))
    }

    /// The cached moving kernel table of `params` and its [`RailKernel`] (expanded at the first
    /// call for the table), if the table is here ([`Workspace::kernel_tables`]).
    pub fn rail_kernel(&self, params: &Params) -> Option<(&MovingIrfTable, &RailKernel)> {
        if self.requested.as_ref() != Some(&tables_key(params)) {
            return None;
        }
        let table = self.moving.as_ref()?;
        Some((table, self.rail_kernel.get_or_init(|| RailKernel::new(table))))
    }

    /// The cached smooth-rail run of `params`, if it is here ([`Workspace::smooth_run`]).
    pub fn smooth_history(&self, params: &Params) -> Option<&History> {
        self.smooth.as_ref().filter(|(k, _)| *k == smooth_key(params)).map(|(_, h)| h)
    }
}

/// The tables a run uses, borrowed from a workspace.
pub struct Tables<'a> {
    pub moving: &'a MovingIrfTable,
    pub stationary: &'a MovingIrfTable,
    pub esd1: &'a Esd1Table,
}

impl Workspace {
    /// [`Track::locate_pinned_pinned_hz`] of `track`, from the last call if it was of the same track
    /// (the same computation on the same inputs: the same bits).
    pub fn pinned_pinned_hz(&mut self, track: &Track) -> f64 {
        match &self.pinned_pinned {
            Some((t, f)) if t == track => *f,
            _ => {
                let f = track.locate_pinned_pinned_hz();
                self.pinned_pinned = Some((track.clone(), f));
                f
            }
        }
    }

    /// [`crate::radiation::baffled_rectangle_efficiencies`] of the sleepers of `radiation` on
    /// `frequencies_hz`, from the last call if it was of the same inputs.
    pub fn sleeper_radiation_efficiencies(
        &mut self,
        frequencies_hz: &[f64],
        radiation: &crate::radiation::RadiationParams,
    ) -> Vec<f64> {
        let key =
            (frequencies_hz.to_vec(), radiation.sleeper_length_m, radiation.sleeper_width_m, radiation.sound_speed_m_s);
        if let Some((k, sigma)) = &self.sleeper_efficiency {
            if *k == key {
                return sigma.clone();
            }
        }
        let sigma = crate::radiation::baffled_rectangle_efficiencies(&key.0, key.1, key.2, key.3);
        self.sleeper_efficiency = Some((key, sigma.clone()));
        sigma
    }

    /// The cached tables of `params` (valid), if all are here ([`Workspace::kernel_tables`] and
    /// [`Workspace::esd1`] put them here).
    pub fn cached(&self, params: &Params) -> Option<Tables<'_>> {
        let stale = self.stale(params);
        if stale.kernel_tables || stale.esd1 {
            return None;
        }
        Some(Tables { moving: self.moving.as_ref()?, stationary: self.stationary.as_ref()?, esd1: self.esd1.as_ref()? })
    }
}

/// Which of the page's reports a change from `old` to `new` (both valid) makes stale: the track
/// report (its kernels and receptances: track, speed, grid) and the wheel report (wheel, speed). The
/// simulation is stale after any change.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct PartsToRecompute {
    pub track: bool,
    pub wheel: bool,
    pub simulation: bool,
}

/// See [`PartsToRecompute`].
pub fn parts_to_recompute(old: &Params, new: &Params) -> PartsToRecompute {
    PartsToRecompute {
        track: Track::new(old) != Track::new(new) || tables_key(old) != tables_key(new),
        wheel: crate::wheel::Wheel::new(old) != crate::wheel::Wheel::new(new),
        simulation: old != new,
    }
}
