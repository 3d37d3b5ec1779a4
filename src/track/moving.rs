//! Moving impulse response of the rail and its causal, time-discrete form (paper eq. 5, §3.3;
//! docs/theory.md §2, §4).
//!
//! The response at the point that moves with the wheel to an impulse applied at load position ξ:
//! `h(τ; ξ) = g(ξ + vτ, ξ; τ)`, with `g(x, x0; τ)` the inverse Fourier transform of `G(x|x0; ω)`.
//! It depends on ξ modulo L; that dependence is the parametric excitation.
//!
//! # Discretisation (first-order hold)
//! The rolling loop holds the contact force linear between samples `t_k = kΔt`. Lag m then carries
//! the weight `w(m; ξ) = ∫ h(mΔt − u; ξ) Λ(u/Δt) du`, which for a fixed receiver point is exactly the
//! inverse transform of the receptance times `Δt sinc²(fΔt)`. Over one step the receiver moves by
//! only `vΔt = L/steps_per_bay`, so the receiver position is frozen at `x_m = ξ + v mΔt` for lag m:
//!
//! `w(m; ξ) = 2 Re ∫_0^{f_max} G(x_m | ξ; f) Δt sinc²(fΔt) e^{i2πf mΔt} df`,
//!
//! evaluated by the trapezoidal rule on `f = iΔf` up to `f_max = 1/Δt` (the first zero of sinc²),
//! with the f = 0 value taken at a small positive frequency (the closed forms cancel badly at DC).
//! The error of freezing x within a step is O(vΔt/λ) and vanishes with Δt; the loop's Δt-halving
//! test measures it.
//!
//! # Causality
//! `viscous` damping is exactly causal: the weights at m < 0 vanish up to the quadrature error.
//! `hysteretic` damping is not: its inverse transform has a tail at τ < 0. The construction used here
//! is **truncation**: `h_c(τ) = h(τ)` for τ ≥ 0 and 0 before. The weights of lags m ≥ 1 only see
//! τ > 0 and are kept as computed; the lag-0 weight is the causal half of the hold,
//! `∫_0^{Δt} h(τ)(1 − τ/Δt) dτ = 2 Re ∫ G(f) K₊(f) df` ([`hold_kernel_causal`]), which excludes the
//! non-causal tail just before τ = 0 (left in, that tail makes the instantaneous compliance negative
//! at small Δt); weights at m < 0 are dropped. The energy dropped, `Σ_{m<0} w² / Σ_m w²` (evaluated at mid-span and above a
//! sleeper, averaged), is reported as `noncausal_energy_fraction`. Every frequency-domain quantity
//! compared with the time domain uses [`MovingIrfTable::receptance`] — the transform of the same
//! truncated kernel — so that comparisons contain no damping artefact.

use super::Track;
use crate::error::Error;
use num_complex::Complex64;
use std::f64::consts::PI;

type C = Complex64;

/// Everything the moving-IRF table depends on. Two tables with equal keys are identical: a run that
/// changes only roughness or wheel parameters reuses the table. It serialises exactly (the page
/// sends it to the Workers that build parts of a table, [`KernelPart`]).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MovingIrfKey {
    pub track: Track,
    /// Speed v (m/s); 0 gives the stationary kernel at each load position.
    pub speed_m_s: f64,
    /// Time steps per bay (`Δt = L/(v·steps)`; for the stationary kernel, v = 0, the Δt of the moving kernel it
    /// belongs to, divided by its oversampling).
    pub steps_per_bay: usize,
    /// Load positions per bay at which the kernel is tabulated (divides `steps_per_bay`).
    pub positions_per_bay: usize,
    /// Number of lags (m = 0 … lags−1).
    pub lags: usize,
    /// Frequency step of the inverse transform (Hz).
    pub frequency_step_hz: f64,
    /// Time step Δt (s).
    pub time_step_s: f64,
}

/// The point receptances `G(ξ_q|ξ_q; f_i)` (m/N) at every load position of one frequency and the θ
/// samples of their Floquet table, where a moving table's build found them
/// ([`MovingIrfTable::point_receptances_for`]); `None` where it did not.
pub type PointReceptances = Option<(Vec<C>, usize)>;

/// The causal FOH kernel of the moving rail at `positions_per_bay` load positions.
#[derive(Clone, Debug)]
pub struct MovingIrfTable {
    pub key: MovingIrfKey,
    /// `weights[q][m]` (m/N): weight of lag m for a force applied at `ξ_q = q L / positions_per_bay`.
    pub weights: Vec<Vec<f64>>,
    /// Fraction of the kernel's energy at negative lags that truncation removed (0 for a causal law up
    /// to quadrature error).
    pub noncausal_energy_fraction: f64,
    /// Largest number of θ samples used by the Floquet transforms.
    pub max_floquet_samples: usize,
    /// The part of the lag-0 weights above `1/Δt` ([`Lag0Tail`]), kept so that a table on the same
    /// time grid (the stationary kernel when it is not oversampled) reuses it.
    pub lag0_tail: Lag0Tail,
    /// A moving table's point receptances `G(ξ_q|ξ_q; f_i)` and θ samples at the frequencies
    /// `0 … transform_points − 1` of its grid where it has them ([`BlockSums`]), kept so that the
    /// stationary kernel on the same grid takes them ([`MovingIrfTable::point_receptances_for`]);
    /// empty for a stationary table.
    point_receptances: Vec<PointReceptances>,
    /// [`MovingIrfTable::tail_fraction`] once computed, with the compliance it was computed for.
    tail_cache: std::sync::OnceLock<(f64, f64)>,
    /// The bay-averaged kernel once [`MovingIrfTable::mean_receptance`] needed it.
    mean_weights: std::sync::OnceLock<Vec<f64>>,
    /// [`MovingIrfTable::receptance_on_fft_grid`] of the first grid asked for, with its n: a rerun
    /// that keeps the track and the run's length asks for the same grid again.
    fft_grid: std::sync::OnceLock<(usize, Vec<Vec<C>>)>,
}

/// The one-sided hold kernel `K₊(f) = ∫_0^{Δt} (1 − τ/Δt) e^{i2πfτ} dτ` (s): the lag-0 weight of a
/// causal IRF is `2 Re ∫_0^∞ G(f) K₊(f) df`, the part of the hold that lies at τ ≥ 0.
/// `K₊ = Δt [i/u − (e^{iu} − 1)/u²]`, u = 2πfΔt (series `Δt(1/2 + iu/6 − u²/24)` for small u).
pub fn hold_kernel_causal(frequency_hz: f64, dt: f64) -> C {
    let u = 2.0 * PI * frequency_hz * dt;
    if u.abs() < 1e-3 {
        return dt * C::new(0.5 - u * u / 24.0, u / 6.0 - u * u * u / 120.0);
    }
    let e = C::from_polar(1.0, u);
    dt * (C::new(0.0, 1.0 / u) - (e - 1.0) / (u * u))
}

/// `sinc(x) = sin(πx)/(πx)`.
pub fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-8 {
        1.0
    } else {
        (PI * x).sin() / (PI * x)
    }
}

impl MovingIrfKey {
    /// Key for the simulation grid of a parameter set ([`crate::grid::SimulationGrid`]).
    pub fn for_params(params: &crate::params::Params) -> MovingIrfKey {
        Self::for_grid(params, &params.grid())
    }

    /// Key for a given grid of a parameter set: Δt, S and Q of the grid, lags = ⌈T/Δt⌉.
    pub fn for_grid(params: &crate::params::Params, grid: &crate::grid::SimulationGrid) -> MovingIrfKey {
        MovingIrfKey {
            track: Track::new(params),
            speed_m_s: params.speed_m_s,
            steps_per_bay: grid.steps_per_bay,
            positions_per_bay: grid.irf_positions_per_bay,
            lags: grid.irf_lags,
            frequency_step_hz: grid.irf_frequency_step_hz,
            time_step_s: grid.time_step_s,
        }
    }

    /// Number of points N of the inverse transform's frequency grid below `1/Δt`: the requested step
    /// is rounded down to `Δf = 1/(N Δt)` so that the grid is an FFT grid (`Δf Δt = 1/N`).
    pub fn transform_points(&self) -> usize {
        (1.0 / (self.time_step_s * self.frequency_step_hz)).ceil() as usize
    }

    /// The frequency step actually used, `1/(N Δt)` (Hz), ≤ `frequency_step_hz`.
    pub fn effective_frequency_step_hz(&self) -> f64 {
        1.0 / (self.time_step_s * self.transform_points() as f64)
    }

    /// The tabulated load positions `ξ_q = q L / positions_per_bay` (m), q = 0, 1, …: one expression
    /// for every table of the key, so that the point receptances of one build are those another
    /// would compute ([`MovingIrfTable::point_receptances_for`]).
    pub fn load_positions(&self) -> impl Iterator<Item = f64> {
        let (l, q_count) = (self.track.spacing_m(), self.positions_per_bay);
        (0..q_count).map(move |q| q as f64 * l / q_count as f64)
    }

    /// Number of frequencies of the inverse transform (f = 0 … 1/Δt inclusive).
    pub fn frequency_count(&self) -> usize {
        self.transform_points() + 1
    }
}

impl MovingIrfTable {
    /// Build the table (module docs). `progress(fraction)` is called every few frequencies; returning
    /// `false` cancels.
    ///
    /// # Errors
    /// [`Error::Cancelled`] if the callback asked to stop; [`Error::Setup`] if the key is not on a
    /// bay-periodic grid: `speed·Δt·steps_per_bay` must equal L (or the speed be 0), and
    /// `positions_per_bay` must divide `steps_per_bay` and there must be at least one lag
    /// ([`MovingIrfKey::for_grid`] guarantees all three).
    pub fn build(key: &MovingIrfKey, progress: &mut dyn FnMut(f64) -> bool) -> Result<MovingIrfTable, Error> {
        Self::build_reusing_tail(key, None, progress)
    }

    /// [`Self::build`], taking the lag-0 tail from `tail` if it was computed for the same track, time
    /// step, positions and frequency step ([`Lag0Tail::fits`]); the result is bit-identical to a
    /// build without it. Its units of work ([`KernelUnits`]: frequency blocks, and the tail's blocks
    /// unless the tail is taken) are split over [`crate::parallel::threads`] threads; the block
    /// sums are added in a fixed order, so the table is the same for any number of threads.
    ///
    /// # Errors
    /// As [`Self::build`].
    pub fn build_reusing_tail(
        key: &MovingIrfKey,
        tail: Option<&Lag0Tail>,
        progress: &mut dyn FnMut(f64) -> bool,
    ) -> Result<MovingIrfTable, Error> {
        check_key(key)?;
        if key.speed_m_s == 0.0 {
            return Self::build_stationary(key, Lag0Tail::given_or_computed(tail, key), None, progress);
        }
        let units = KernelUnits::of(key);
        let reused = tail.filter(|t| t.fits(key));
        // With a tail that fits, only the frequency blocks are computed.
        let count = if reused.is_some() { units.moving.len() } else { units.count() };
        let ranges = crate::parallel::split(count, crate::parallel::threads());
        let parts = crate::parallel::run_parts(&ranges, &|r, p| units.build(key, r, p), progress)?;
        progress(1.0);
        let (blocks, tail_blocks) = KernelPart::blocks(parts);
        let tail = match reused {
            Some(t) => t.clone(),
            None => Lag0Tail::from_blocks(key, &tail_blocks),
        };
        Self::assemble(key, blocks, tail)
    }

    /// The part of the moving table of `key` (v > 0) made of its units of work `units` alone
    /// ([`KernelUnits`]: frequency blocks, then blocks of the lag-0 tail), to be put together with
    /// the others by [`Self::from_parts`] (the page's Workers each build one). The table so
    /// assembled is bit-identical to [`Self::build`]'s.
    ///
    /// # Errors
    /// As [`Self::build`]; [`Error::Setup`] for v = 0 or units outside `0 … KernelUnits::count`.
    pub fn build_part(
        key: &MovingIrfKey,
        units: std::ops::Range<usize>,
        progress: &mut dyn FnMut(f64) -> bool,
    ) -> Result<KernelPart, Error> {
        check_key(key)?;
        let all = KernelUnits::of(key);
        if key.speed_m_s == 0.0 || units.is_empty() || units.end > all.count() {
            return Err(Error::Setup(format!(
                "kernel part: units {units:?} of 0..{} at {} m/s",
                all.count(),
                key.speed_m_s
            )));
        }
        all.build(key, units, progress)
    }

    /// The moving table of `key` from parts that cover its units of work ([`KernelUnits`]) each
    /// once, in any order.
    ///
    /// # Errors
    /// [`Error::Setup`] if the parts do not cover the units exactly once or do not fit the key.
    pub fn from_parts(key: &MovingIrfKey, mut parts: Vec<KernelPart>) -> Result<MovingIrfTable, Error> {
        check_key(key)?;
        let all = KernelUnits::of(key);
        parts.sort_by_key(|p| p.units.start);
        let next =
            contiguous_cover(parts.iter().map(|p| (p.units.clone(), p.fits(key, &all)))).map_err(|(units, next)| {
                Error::Setup(format!(
                    "kernel parts do not fit together: units {units:?} after {next} ({} positions, {} lags wanted)",
                    key.positions_per_bay, key.lags
                ))
            })?;
        if next != all.count() || key.speed_m_s == 0.0 {
            return Err(Error::Setup(format!("kernel parts cover {next} of {} units", all.count())));
        }
        let (blocks, tail_blocks) = KernelPart::blocks(parts);
        let tail = Lag0Tail::from_blocks(key, &tail_blocks);
        Self::assemble(key, blocks, tail)
    }

    /// The table from the sums of its frequency blocks in frequency order (added in that order)
    /// and its lag-0 tail.
    fn assemble(key: &MovingIrfKey, blocks: Vec<BlockSums>, tail: Lag0Tail) -> Result<MovingIrfTable, Error> {
        let q_count = key.positions_per_bay;
        let mut acc = vec![vec![0.0f64; key.lags]; q_count];
        let mut lag0 = vec![0.0f64; q_count];
        let mut negative = [vec![0.0f64; key.lags], vec![0.0f64; key.lags]];
        let mut max_samples = 0;
        for b in &blocks {
            for (row, add) in acc.iter_mut().zip(&b.acc) {
                add_into(row, add);
            }
            add_into(&mut lag0, &b.lag0);
            for (row, add) in negative.iter_mut().zip(&b.negative) {
                add_into(row, add);
            }
            max_samples = max_samples.max(b.max_samples);
        }
        let mut frac = 0.0;
        for (slot, &q) in probes(q_count).iter().enumerate() {
            let pos: f64 = acc[q].iter().map(|w| w * w).sum();
            let neg: f64 = negative[slot].iter().map(|w| w * w).sum();
            frac += neg / (pos + neg) / 2.0;
        }
        for ((w, a0), t) in acc.iter_mut().zip(&lag0).zip(&tail.weights) {
            w[0] = a0 + t;
        }
        let point_receptances = blocks.into_iter().flat_map(|b| b.points).collect();
        Ok(MovingIrfTable {
            key: key.clone(),
            weights: acc,
            noncausal_energy_fraction: frac,
            max_floquet_samples: max_samples,
            lag0_tail: tail,
            point_receptances,
            tail_cache: Default::default(),
            mean_weights: Default::default(),
            fft_grid: Default::default(),
        })
    }

    /// The stationary table of `key` (v = 0) of the moving table `moving`'s track: its lag-0 tail
    /// taken from `moving` where it fits ([`Lag0Tail::fits`]), and, on `moving`'s own frequency
    /// grid (the stationary kernel not oversampled), the point receptances that `moving`'s build
    /// found ([`Self::point_receptances_for`]); the rest computed. The table is bit-identical to
    /// [`Self::build`]'s.
    ///
    /// # Errors
    /// As [`Self::build`]; [`Error::Setup`] for v > 0.
    pub fn build_stationary_beside(
        key: &MovingIrfKey,
        moving: &MovingIrfTable,
        progress: &mut dyn FnMut(f64) -> bool,
    ) -> Result<MovingIrfTable, Error> {
        check_key(key)?;
        if key.speed_m_s != 0.0 {
            return Err(Error::Setup("a stationary table needs the speed 0".into()));
        }
        let tail = Lag0Tail::given_or_computed(Some(&moving.lag0_tail), key);
        Self::build_stationary(key, tail, moving.point_receptances_for(key), progress)
    }

    /// The point receptances `G(ξ_q|ξ_q; f_i)` and θ samples that this moving table's build found
    /// at the frequencies of the stationary table of `key` (where its Floquet table held the point
    /// table: [`super::FloquetTable::holds_point_table`]), if `key` is on this table's frequency
    /// grid: the same track, positions, time step and transform grid (the stationary kernel not
    /// oversampled, docs/theory.md §8.4). Those frequencies' tables and sums are then the ones a
    /// stationary build would make.
    pub fn point_receptances_for(&self, key: &MovingIrfKey) -> Option<&[PointReceptances]> {
        let k = &self.key;
        let same_grid = key.speed_m_s == 0.0
            && key.track == k.track
            && key.positions_per_bay == k.positions_per_bay
            && key.time_step_s == k.time_step_s
            && key.frequency_step_hz == k.frequency_step_hz
            && key.transform_points() == k.transform_points();
        (same_grid && self.point_receptances.len() == key.transform_points()).then_some(&self.point_receptances[..])
    }

    /// The stationary kernel (v = 0): the receiver stays at the load, so each position's weights are
    /// one inverse FFT over the frequency grid of `G(ξ_q|ξ_q; f) Δt sinc²(fΔt)`, with the point
    /// receptances of the frequencies that `known` holds taken from there. The frequencies are
    /// split over [`crate::parallel::threads`] threads; the sums over them run in frequency order
    /// afterwards, so the table is the same for any number of threads.
    fn build_stationary(
        key: &MovingIrfKey,
        tail: Lag0Tail,
        known: Option<&[PointReceptances]>,
        progress: &mut dyn FnMut(f64) -> bool,
    ) -> Result<MovingIrfTable, Error> {
        let ranges = crate::parallel::split(key.transform_points(), crate::parallel::threads());
        let per_frequency: Vec<(Vec<C>, usize)> = crate::parallel::run_parts(
            &ranges,
            &|range, progress| stationary_greens(key, range, known, progress),
            progress,
        )?
        .into_iter()
        .flatten()
        .collect();
        progress(1.0);
        Ok(Self::assemble_stationary(key, &per_frequency, tail))
    }

    /// The part of the stationary table of `key` (v = 0) for the frequencies `start … end − 1` of its
    /// grid (`0 … key.transform_points()`), to be put together with the others by
    /// [`Self::from_stationary_parts`] (the page's Workers each build one). The table so assembled
    /// is bit-identical to [`Self::build`]'s.
    ///
    /// # Errors
    /// As [`Self::build`]; [`Error::Setup`] for v > 0 or frequencies outside the grid.
    pub fn build_stationary_part(
        key: &MovingIrfKey,
        frequencies: std::ops::Range<usize>,
        progress: &mut dyn FnMut(f64) -> bool,
    ) -> Result<StationaryPart, Error> {
        check_key(key)?;
        if key.speed_m_s != 0.0 || frequencies.is_empty() || frequencies.end > key.transform_points() {
            return Err(Error::Setup(format!(
                "stationary kernel part: frequencies {frequencies:?} of 0..{} at {} m/s",
                key.transform_points(),
                key.speed_m_s
            )));
        }
        let greens = stationary_greens(key, frequencies.clone(), None, progress)?;
        Ok(StationaryPart { frequencies, greens })
    }

    /// The stationary table of `key` from parts that cover its frequencies each once, in any order,
    /// with the lag-0 tail taken from `tail` if it fits, else computed here.
    ///
    /// # Errors
    /// [`Error::Setup`] if the parts do not cover the frequencies exactly once or do not fit the key.
    pub fn from_stationary_parts(
        key: &MovingIrfKey,
        mut parts: Vec<StationaryPart>,
        tail: Option<&Lag0Tail>,
    ) -> Result<MovingIrfTable, Error> {
        check_key(key)?;
        parts.sort_by_key(|p| p.frequencies.start);
        let next = contiguous_cover(parts.iter().map(|p| {
            let fits =
                p.greens.len() == p.frequencies.len() && p.greens.iter().all(|(g, _)| g.len() == key.positions_per_bay);
            (p.frequencies.clone(), fits)
        }))
        .map_err(|(frequencies, next)| {
            Error::Setup(format!(
                "stationary kernel parts do not fit together: frequencies {frequencies:?} after {next}, {} positions wanted",
                key.positions_per_bay
            ))
        })?;
        if next != key.transform_points() || key.speed_m_s != 0.0 {
            return Err(Error::Setup(format!(
                "stationary kernel parts cover {next} of {} frequencies",
                key.transform_points()
            )));
        }
        let per_frequency: Vec<(Vec<C>, usize)> = parts.into_iter().flat_map(|p| p.greens).collect();
        Ok(Self::assemble_stationary(key, &per_frequency, Lag0Tail::given_or_computed(tail, key)))
    }

    /// The stationary table from `G(ξ_q|ξ_q; f_i)` (and the θ samples used) at every frequency of
    /// its grid, in order, and its lag-0 tail.
    fn assemble_stationary(key: &MovingIrfKey, per_frequency: &[(Vec<C>, usize)], tail: Lag0Tail) -> MovingIrfTable {
        let dt = key.time_step_s;
        let n = key.transform_points();
        let df = key.effective_frequency_step_hz();
        let q_count = key.positions_per_bay;
        let lags = key.lags.min(n / 2);
        let mut spectra = vec![vec![C::new(0.0, 0.0); n]; q_count];
        let mut lag0 = vec![0.0f64; q_count];
        let mut max_samples = 0;
        for (i, (g, samples)) in per_frequency.iter().enumerate() {
            let trapezoid = df * if i == 0 { 0.5 } else { 1.0 };
            let weight = trapezoid * 2.0 * dt * sinc(i as f64 * df * dt).powi(2);
            let k_plus = hold_kernel_causal(i as f64 * df, dt);
            max_samples = max_samples.max(*samples);
            for (q, spec) in spectra.iter_mut().enumerate() {
                spec[i] = weight * g[q];
                lag0[q] += trapezoid * 2.0 * (g[q] * k_plus).re;
            }
        }
        let ifft = crate::numerics::fft_inverse(n);
        let probe = [0usize, q_count / 2];
        let mut frac = 0.0;
        let mut weights = Vec::with_capacity(q_count);
        for (q, mut spec) in spectra.into_iter().enumerate() {
            ifft.process(&mut spec);
            // w(m) = Re Σ_i c_i e^{i2π i m/N}; index N − k holds lag −k.
            let mut w: Vec<f64> = spec[..key.lags.min(n)].iter().map(|c| c.re).collect();
            w[0] = lag0[q] + tail.weights[q];
            if probe.contains(&q) {
                let pos: f64 = spec[..lags].iter().map(|c| c.re * c.re).sum();
                let neg: f64 = spec[n - lags..].iter().map(|c| c.re * c.re).sum();
                frac += neg / (pos + neg) / probe.len() as f64;
            }
            weights.push(w);
        }
        MovingIrfTable {
            key: key.clone(),
            weights,
            noncausal_energy_fraction: frac,
            max_floquet_samples: max_samples,
            lag0_tail: tail,
            point_receptances: Vec::new(),
            tail_cache: Default::default(),
            mean_weights: Default::default(),
            fft_grid: Default::default(),
        }
    }

    /// Receptance of the causal kernel at load position `ξ_q` with the hold removed:
    /// `W(f) / sinc²(fΔt)` (m/N), `W` from [`Self::discrete_receptance`]. Equals the (moving)
    /// receptance of the causal system up to aliasing from above `1/Δt`; this is the receptance the
    /// frequency-domain model and the charts use.
    pub fn receptance(&self, q: usize, frequency_hz: f64) -> C {
        self.discrete_receptance(q, frequency_hz) / sinc(frequency_hz * self.key.time_step_s).powi(2)
    }

    /// Receptance of the discrete causal kernel, `W(f) = Σ_{m≥0} w(m; ξ_q) e^{−i2πf mΔt}` (m/N): what
    /// the time-stepping loop responds with to a sampled harmonic force.
    pub fn discrete_receptance(&self, q: usize, frequency_hz: f64) -> C {
        kernel_transform(&self.weights[q], frequency_hz, self.key.time_step_s)
    }

    /// [`Self::receptance`] of every load position at all frequencies `f = k/(nΔt)`, k = 0 … n/2 (the
    /// grid of an n-point FFT, e.g. a Welch spectrum's), by one FFT per position: `out[q][k]`. The
    /// kernel is wrapped modulo n, which leaves its transform at these frequencies exact. The first
    /// grid's result is kept, and given again (a copy) for the same n.
    pub fn receptance_on_fft_grid(&self, n: usize) -> Vec<Vec<C>> {
        let (kept, rows) = self.fft_grid.get_or_init(|| (n, self.compute_receptance_on_fft_grid(n)));
        if *kept == n {
            rows.clone()
        } else {
            self.compute_receptance_on_fft_grid(n) // another grid was kept first
        }
    }

    fn compute_receptance_on_fft_grid(&self, n: usize) -> Vec<Vec<C>> {
        let fft = crate::numerics::fft_forward(n);
        self.weights
            .iter()
            .map(|w| {
                let mut buf = vec![C::new(0.0, 0.0); n];
                for (m, &x) in w.iter().enumerate() {
                    buf[m % n] += x;
                }
                fft.process(&mut buf);
                buf.truncate(n / 2 + 1);
                for (k, b) in buf.iter_mut().enumerate() {
                    *b /= sinc(k as f64 / n as f64).powi(2);
                }
                buf
            })
            .collect()
    }

    /// Bay average of the complex receptance over the tabulated load positions (m/N): the receptance
    /// of the mean kernel `(1/Q) Σ_q w(m; ξ_q)` (the transform is linear), one sum over the lags
    /// instead of one per position.
    pub fn mean_receptance(&self, frequency_hz: f64) -> C {
        let mean = self.mean_weights.get_or_init(|| {
            let n = self.weights.len() as f64;
            (0..self.key.lags.min(self.weights[0].len()))
                .map(|m| self.weights.iter().map(|w| w[m]).sum::<f64>() / n)
                .collect()
        });
        kernel_transform(mean, frequency_hz, self.key.time_step_s) / sinc(frequency_hz * self.key.time_step_s).powi(2)
    }

    /// How far the kernel has not decayed by its last lag: the relative change of the contact's
    /// series compliance (rail plus Hertz spring) that dropping the IRF's last quarter would make, as
    /// an RMS over each third-octave band from 20 Hz to 5 kHz (8 frequencies a band), the largest over
    /// bands and tabulated positions (docs/theory.md §8.3):
    /// `max √(⟨|Σ_{m ≥ 3M/4} w(m) e^{−i2πf mΔt}|²⟩ / ⟨|Σ_m w(m) e^{−i2πf mΔt} + c_H|²⟩)`, with
    /// `c_H = contact_compliance_m_per_n`. The contact force responds to that sum. For a tail that
    /// decays within a quarter of the IRF this bounds the error of ending the IRF where it ends; a
    /// much slower decay is underestimated (docs/theory.md §8.3 says when that happens).
    pub fn tail_fraction(&self, contact_compliance_m_per_n: f64) -> f64 {
        if let Some(&(c, v)) = self.tail_cache.get() {
            if c == contact_compliance_m_per_n {
                return v;
            }
        }
        let v = self.compute_tail_fraction(contact_compliance_m_per_n);
        let _ = self.tail_cache.set((contact_compliance_m_per_n, v));
        v
    }

    fn compute_tail_fraction(&self, contact_compliance_m_per_n: f64) -> f64 {
        let dt = self.key.time_step_s;
        let lags = self.weights.iter().map(Vec::len).max().unwrap_or(0);
        // The phases e^{−i2πf mΔt} of a frequency, by the recurrence, once for all positions.
        let mut phases = vec![C::new(0.0, 0.0); lags];
        let mut worst = 0.0f64;
        for band in -17..=7 {
            let centre = 1000.0 * 10f64.powf(band as f64 / 10.0);
            let freqs: Vec<f64> = (0..8).map(|i| centre * 10f64.powf((i as f64 + 0.5) / 80.0 - 0.05)).collect();
            // Per position, the band's sums over its frequencies, in frequency order.
            let mut num = vec![0.0f64; self.weights.len()];
            let mut den = vec![0.0f64; self.weights.len()];
            for &f in &freqs {
                let step = C::from_polar(1.0, -2.0 * PI * f * dt);
                let mut ph = C::new(1.0, 0.0);
                for p in phases.iter_mut() {
                    *p = ph;
                    ph *= step;
                }
                for (q, w) in self.weights.iter().enumerate() {
                    let start = 3 * w.len() / 4;
                    let (mut head, mut tail) = (C::new(0.0, 0.0), C::new(0.0, 0.0));
                    for (&x, &ph) in w[..start].iter().zip(&phases) {
                        head += x * ph;
                    }
                    for (&x, &ph) in w[start..].iter().zip(&phases[start..]) {
                        tail += x * ph;
                    }
                    num[q] += tail.norm_sqr();
                    den[q] += (head + tail + contact_compliance_m_per_n).norm_sqr();
                }
            }
            for (n, d) in num.iter().zip(&den) {
                worst = worst.max((n / d.max(1e-300)).sqrt());
            }
        }
        worst
    }

    /// Memory held by the weights (bytes).
    pub fn memory_bytes(&self) -> usize {
        self.weights.iter().map(|w| w.len() * std::mem::size_of::<f64>()).sum()
    }

    /// The moving IRF `h(τ; ξ_q) ≈ w(m; ξ_q)/Δt` (m/(N·s)) at `τ = mΔt`.
    pub fn impulse_response(&self, q: usize) -> (Vec<f64>, Vec<f64>) {
        let dt = self.key.time_step_s;
        let t = (0..self.key.lags).map(|m| m as f64 * dt).collect();
        let h = self.weights[q].iter().map(|w| w / dt).collect();
        (t, h)
    }
}

/// The key must be on a bay-periodic grid: `speed·Δt·steps_per_bay` equal to L (or the speed 0),
/// `positions_per_bay` dividing `steps_per_bay`, and at least one lag.
fn check_key(key: &MovingIrfKey) -> Result<(), Error> {
    let grid_bay = key.speed_m_s * key.time_step_s * key.steps_per_bay as f64;
    let on_grid = key.speed_m_s == 0.0 || (grid_bay / key.track.spacing_m() - 1.0).abs() < 1e-9;
    if !on_grid
        || key.positions_per_bay == 0
        || !key.steps_per_bay.is_multiple_of(key.positions_per_bay)
        || key.lags == 0
        || !(key.time_step_s > 0.0 && key.frequency_step_hz > 0.0)
    {
        return Err(Error::Setup(format!(
            "moving IRF key off the bay grid: v·Δt·S = {grid_bay} m for L = {} m, S = {} steps, Q = {} positions, {} lags",
            key.track.spacing_m(),
            key.steps_per_bay,
            key.positions_per_bay,
            key.lags
        )));
    }
    Ok(())
}

/// The load positions whose negative-lag weights give the non-causal energy fraction: above a
/// sleeper (slot 0) and at mid-span (slot 1).
fn probes(positions_per_bay: usize) -> [usize; 2] {
    [0, positions_per_bay / 2]
}

/// Frequency blocks of a moving table at most (docs/theory.md §2.10).
const FREQUENCY_BLOCKS: usize = 12;
/// Blocks of its lag-0 tail.
const TAIL_BLOCKS: usize = 4;
/// Memory that the block sums of one table may take together (bytes): a table of more than
/// 1/12 of it is cut into fewer blocks.
const BLOCK_SUMS_BYTES: usize = 32 << 20;

/// How the frequency sums of a moving table are cut into units of work (docs/theory.md §2.10):
/// the frequencies `f = iΔf` of the main grid into contiguous blocks, each summed on its own and
/// the block sums added in frequency order, then the lag-0 tail's points into blocks likewise. The
/// cut depends on the key alone, so a table is the same bits whichever threads or Workers built
/// which units.
#[derive(Clone, Debug, PartialEq)]
pub struct KernelUnits {
    /// Blocks of the frequency indices i of the main grid (`0 … frequency_count − 1`; the last
    /// frequency, `1/Δt`, where `sinc²` vanishes, contributes nothing).
    pub moving: Vec<std::ops::Range<usize>>,
    /// Blocks of the tail's points j (`0 …= points`, [`Lag0Tail`]).
    pub tail: Vec<std::ops::Range<usize>>,
}

impl KernelUnits {
    /// The units of `key`'s table.
    pub fn of(key: &MovingIrfKey) -> KernelUnits {
        let frequencies = key.frequency_count() - 1;
        KernelUnits {
            moving: crate::parallel::split(frequencies, Self::frequency_blocks(key.positions_per_bay, key.lags)),
            tail: crate::parallel::split(Lag0Tail::points(key) + 1, TAIL_BLOCKS),
        }
    }

    /// Frequency blocks of a table of `positions` × `lags` weights: 12, fewer where their sums would
    /// take more than 32 MiB, at least one (and no more than the grid has frequencies, in
    /// [`Self::of`]). The cost model counts their memory ([`crate::cost`]).
    pub fn frequency_blocks(positions: usize, lags: usize) -> usize {
        let table_bytes = (positions * lags * std::mem::size_of::<f64>()).max(1);
        (BLOCK_SUMS_BYTES / table_bytes).clamp(1, FREQUENCY_BLOCKS)
    }

    /// Number of units: the frequency blocks, then the tail's blocks.
    pub fn count(&self) -> usize {
        self.moving.len() + self.tail.len()
    }

    /// The part made of the units `units` (within `0 … count`).
    fn build(
        &self,
        key: &MovingIrfKey,
        units: std::ops::Range<usize>,
        progress: &mut dyn FnMut(f64) -> bool,
    ) -> Result<KernelPart, Error> {
        let b = self.moving.len();
        let moving = &self.moving[units.start.min(b)..units.end.min(b)];
        let tail = &self.tail[units.start.max(b) - b..units.end.max(b) - b];
        // Progress: the frequency blocks first, the tail's after (a tail block costs about as much).
        let share = moving.len() as f64 / (moving.len() + tail.len()).max(1) as f64;
        let blocks = accumulate_blocks(key, moving, &mut |x| progress(share * x))?;
        let mut tail_blocks = Vec::with_capacity(tail.len());
        for (k, points) in tail.iter().enumerate() {
            if !progress(share + (1.0 - share) * k as f64 / tail.len() as f64) {
                return Err(Error::Cancelled);
            }
            tail_blocks.push(Lag0Tail::block(key, points.clone()));
        }
        Ok(KernelPart { units, blocks, tail: tail_blocks })
    }
}

/// The part of a moving table made of some of its units of work ([`MovingIrfTable::build_part`]),
/// and its flat form for a message between Workers ([`KernelPart::to_flat`]).
#[derive(Clone, Debug, PartialEq)]
pub struct KernelPart {
    pub units: std::ops::Range<usize>,
    /// The sums of the frequency blocks among the units, in order.
    blocks: Vec<BlockSums>,
    /// The sums of the tail's blocks among the units (one per position), in order.
    tail: Vec<Vec<f64>>,
}

impl KernelPart {
    /// `[start, end, positions, lags, frequency blocks, tail blocks, (max_samples, lag0…, negative
    /// lags at the two probes…, rows…, frequencies, (θ samples or 0 for none, (re, im) per position)
    /// per frequency…) per frequency block…, (one per position) per tail block…]`.
    pub fn to_flat(&self) -> Vec<f64> {
        let q = self.blocks.first().map_or(self.tail.first().map_or(0, Vec::len), |b| b.lag0.len());
        let lags = self.blocks.first().map_or(0, |b| b.negative[0].len());
        let mut out = vec![
            self.units.start as f64,
            self.units.end as f64,
            q as f64,
            lags as f64,
            self.blocks.len() as f64,
            self.tail.len() as f64,
        ];
        for b in &self.blocks {
            out.push(b.max_samples as f64);
            out.extend(&b.lag0);
            out.extend(b.negative.iter().flatten());
            out.extend(b.acc.iter().flatten());
            out.push(b.points.len() as f64);
            for point in &b.points {
                match point {
                    Some((g, samples)) => {
                        out.push(*samples as f64);
                        out.extend(g.iter().flat_map(|c| [c.re, c.im]));
                    }
                    None => {
                        out.push(0.0);
                        out.extend(std::iter::repeat_n(0.0, 2 * q));
                    }
                }
            }
        }
        out.extend(self.tail.iter().flatten());
        out
    }

    /// The inverse of [`Self::to_flat`].
    ///
    /// # Errors
    /// [`Error::Setup`] if the numbers are not the flat form of a part.
    pub fn from_flat(v: &[f64]) -> Result<KernelPart, Error> {
        let bad = || Error::Setup(format!("not a kernel part ({} numbers)", v.len()));
        let [start, end, q, lags, nb, nt] = flat_header(v).ok_or_else(bad)?;
        if end < start {
            return Err(bad());
        }
        let mut at = 6;
        let mut take = |n: usize| -> Result<&[f64], Error> {
            let x = v.get(at..at + n).ok_or_else(bad)?;
            at += n;
            Ok(x)
        };
        let rows = |x: &[f64], n: usize| x.chunks_exact(n.max(1)).map(<[f64]>::to_vec).collect::<Vec<_>>();
        let mut blocks = Vec::with_capacity(nb.min(v.len()));
        for _ in 0..nb {
            let max_samples = flat_count(take(1)?[0]).ok_or_else(bad)?;
            let lag0 = take(q)?.to_vec();
            let neg = take(2 * lags)?;
            let negative = [neg[..lags].to_vec(), neg[lags..].to_vec()];
            let acc = if lags == 0 { vec![Vec::new(); q] } else { rows(take(q * lags)?, lags) };
            let frequencies = flat_count(take(1)?[0]).ok_or_else(bad)?;
            let mut points = Vec::with_capacity(frequencies.min(v.len()));
            for _ in 0..frequencies {
                let samples = flat_count(take(1)?[0]).ok_or_else(bad)?;
                let g: Vec<C> = take(2 * q)?.chunks_exact(2).map(|c| C::new(c[0], c[1])).collect();
                points.push((samples > 0).then_some((g, samples)));
            }
            blocks.push(BlockSums { acc, lag0, negative, max_samples, points });
        }
        let tail = if q == 0 { vec![Vec::new(); nt] } else { rows(take(nt * q)?, q) };
        if at != v.len() {
            return Err(bad());
        }
        Ok(KernelPart { units: start..end, blocks, tail })
    }

    /// Whether the part holds the units of its range of `all`, each of `key`'s size.
    fn fits(&self, key: &MovingIrfKey, all: &KernelUnits) -> bool {
        let b = all.moving.len();
        let (q, lags) = (key.positions_per_bay, key.lags);
        self.units.end <= all.count()
            && self.blocks.len() == self.units.end.min(b) - self.units.start.min(b)
            && self.tail.len() == self.units.end.max(b) - self.units.start.max(b)
            && self.blocks.iter().zip(&all.moving[self.units.start.min(b)..]).all(|(s, frequencies)| {
                s.lag0.len() == q
                    && s.acc.len() == q
                    && s.acc.iter().all(|r| r.len() == lags)
                    && s.negative.iter().all(|r| r.len() == lags)
                    && s.points.len() == frequencies.len()
                    && s.points.iter().flatten().all(|(g, _)| g.len() == q)
            })
            && self.tail.iter().all(|t| t.len() == q)
    }

    /// The frequency blocks' sums and the tail blocks' sums of `parts`, which follow each other in
    /// unit order, in order.
    fn blocks(parts: Vec<KernelPart>) -> (Vec<BlockSums>, Vec<Vec<f64>>) {
        let mut blocks = Vec::new();
        let mut tail = Vec::new();
        for p in parts {
            blocks.extend(p.blocks);
            tail.extend(p.tail);
        }
        (blocks, tail)
    }
}

/// `acc[k] += add[k]`.
fn add_into(acc: &mut [f64], add: &[f64]) {
    for (a, x) in acc.iter_mut().zip(add) {
        *a += x;
    }
}

/// A count in a part's flat form: a whole number ≥ 0 below 10⁹, else `None`.
fn flat_count(x: f64) -> Option<usize> {
    (x >= 0.0 && x.fract() == 0.0 && x < 1e9).then_some(x as usize)
}

/// The first `N` numbers of a part's flat form as counts, or `None`.
pub(super) fn flat_header<const N: usize>(v: &[f64]) -> Option<[usize; N]> {
    let head = v.get(..N)?;
    let mut out = [0; N];
    for (o, &x) in out.iter_mut().zip(head) {
        *o = flat_count(x)?;
    }
    Some(out)
}

/// Whether parts, sorted by the start of their ranges, follow each other from 0 and each fits:
/// the end they reach, or the first range out of place and where it should have started.
fn contiguous_cover(
    parts: impl Iterator<Item = (std::ops::Range<usize>, bool)>,
) -> Result<usize, (std::ops::Range<usize>, usize)> {
    let mut next = 0;
    for (range, fits) in parts {
        if range.start != next || !fits {
            return Err((range, next));
        }
        next = range.end;
    }
    Ok(next)
}

/// `G(ξ_q|ξ_q; f_i)` of a stationary table of `key` (v = 0) at the frequencies `i ∈ range` of its
/// grid for every tabulated position, with the θ samples each used.
fn stationary_greens(
    key: &MovingIrfKey,
    range: std::ops::Range<usize>,
    known: Option<&[PointReceptances]>,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<Vec<(Vec<C>, usize)>, Error> {
    let df = key.effective_frequency_step_hz();
    let mut out = Vec::with_capacity(range.len());
    for i in range.clone() {
        if (i - range.start).is_multiple_of(64) && !progress((i - range.start) as f64 / range.len() as f64) {
            return Err(Error::Cancelled);
        }
        if let Some(Some(point)) = known.and_then(|k| k.get(i)) {
            out.push(point.clone());
            continue;
        }
        let table = key.track.at((i as f64 * df).max(0.02 * df)).floquet(0);
        let g = table.point_greens(key.load_positions());
        out.push((g, table.samples()));
    }
    Ok(out)
}

/// What the frequencies `frequencies` of a stationary table's grid contribute to it: the point
/// receptance at every tabulated position and the θ samples used ([`MovingIrfTable::build_stationary_part`]).
#[derive(Clone, Debug, PartialEq)]
pub struct StationaryPart {
    pub frequencies: std::ops::Range<usize>,
    greens: Vec<(Vec<C>, usize)>,
}

impl StationaryPart {
    /// `[start, end, positions, (samples, (re, im) per position) per frequency…]`.
    pub fn to_flat(&self) -> Vec<f64> {
        let q = self.greens.first().map_or(0, |(g, _)| g.len());
        let mut out = Vec::with_capacity(3 + self.greens.len() * (1 + 2 * q));
        out.extend([self.frequencies.start as f64, self.frequencies.end as f64, q as f64]);
        for (g, samples) in &self.greens {
            out.push(*samples as f64);
            for c in g {
                out.extend([c.re, c.im]);
            }
        }
        out
    }

    /// The inverse of [`Self::to_flat`].
    ///
    /// # Errors
    /// [`Error::Setup`] if the numbers are not the flat form of a part.
    pub fn from_flat(v: &[f64]) -> Result<StationaryPart, Error> {
        let bad = || Error::Setup(format!("not a stationary kernel part ({} numbers)", v.len()));
        let [start, end, q] = flat_header(v).ok_or_else(bad)?;
        let n = end.checked_sub(start).ok_or_else(bad)?;
        if v.len() != 3 + n * (1 + 2 * q) {
            return Err(bad());
        }
        let greens = v[3..]
            .chunks_exact(1 + 2 * q)
            .map(|row| {
                let samples = flat_count(row[0]).ok_or_else(bad)?;
                Ok((row[1..].chunks_exact(2).map(|c| C::new(c[0], c[1])).collect(), samples))
            })
            .collect::<Result<_, Error>>()?;
        Ok(StationaryPart { frequencies: start..end, greens })
    }
}

/// What one block of frequencies contributes to a moving table (module docs), at every load
/// position: the weights without the lag-0 tail (free beam included), the causal lag-0 weights
/// below `1/Δt`, and the negative-lag weights of the two probe positions ([`probes`]).
#[derive(Clone, Debug, PartialEq)]
struct BlockSums {
    acc: Vec<Vec<f64>>,
    lag0: Vec<f64>,
    negative: [Vec<f64>; 2],
    max_samples: usize,
    /// Per frequency of the block, the point receptances `G(ξ_q|ξ_q; f_i)` at every position and
    /// the θ samples, where the frequency's Floquet table holds the point table
    /// ([`super::FloquetTable::holds_point_table`]): what the stationary kernel on this grid needs
    /// ([`MovingIrfTable::point_receptances_for`]).
    points: Vec<PointReceptances>,
}

/// The frequency sums of [`MovingIrfTable::build`] over the contiguous frequency blocks `blocks`
/// ([`KernelUnits`]), one [`BlockSums`] each (docs/theory.md §2.10). Each block's sums are the same
/// whichever blocks are computed with it: the phase recurrences start at the first block by
/// running through the frequencies before it.
///
/// With the receiver at step `j = q·stride + m` (bay `j div S`, local step `j mod S`), the weight of
/// lag m sums, over the frequencies, `Re[(G∞(m vΔt) + Σ_p r_p(j) W_qp(j div S)) e^{iωmΔt}]` times the
/// frequency weight, where `r_p` are the receiver's partial-wave coefficients times −K_s and `W_q`
/// the source-folded Floquet transforms. The free beam's part does not depend on q and is summed
/// once; in the rest, `e^{iωmΔt} = e^{iωjΔt} e^{−iω q·stride Δt}`, so with `P_p(j) = r_p(j) e^{iωjΔt}`
/// (once per frequency for all positions) and `W'_qp = weight · e^{−iω q·stride Δt} W_qp` (once per
/// bay) each lag costs four real multiply–adds of `Re(W'_qp P_p(j))` per wave.
fn accumulate_blocks(
    key: &MovingIrfKey,
    blocks: &[std::ops::Range<usize>],
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<Vec<BlockSums>, Error> {
    let Some(first) = blocks.first() else { return Ok(Vec::new()) };
    let (begin, end) = (first.start, blocks.last().map_or(first.end, |b| b.end));
    let l = key.track.spacing_m();
    let dt = key.time_step_s;
    let steps = key.steps_per_bay;
    let q_count = key.positions_per_bay;
    let stride = steps / q_count;
    let lags = key.lags;
    // Negative lags for the causality report, above a sleeper and at mid-span.
    let neg = lags;
    let probe = probes(q_count);
    let dx = key.speed_m_s * dt; // receiver advance per lag (m)
    let max_offset = ((l + dx * lags as f64) / l).ceil() as usize + 1;
    let nf = key.frequency_count();
    let df = key.effective_frequency_step_hz();
    let f_dc = 0.02 * df;
    // Receiver steps j = q·stride + m reach below steps + lags.
    let span = steps + lags;

    // Phases e^{i2πf jΔt} for j = 0 … span−1 and e^{−i2πf kΔt} for the negative lags k = 1 … neg,
    // advanced by recurrence over f; separate real and imaginary arrays so that the loops vectorise.
    let phase_steps = |n: usize, sign: f64| -> (Vec<f64>, Vec<f64>) {
        (0..n).map(|i| (sign * 2.0 * PI * df * i as f64 * dt).sin_cos()).map(|(s, c)| (c, s)).unzip()
    };
    let (step_re, step_im) = phase_steps(span, 1.0);
    let (nstep_re, nstep_im): (Vec<f64>, Vec<f64>) = {
        let (r, i) = phase_steps(neg + 1, -1.0);
        (r[1..].to_vec(), i[1..].to_vec())
    };
    // Where the last frequency blocks built on this thread ended, if this part carries on there
    // (the page's Workers build the units of their share one call at a time); else from 0.
    let [mut ph_re, mut ph_im, mut nph_re, mut nph_im] = match PHASES.take() {
        Some(c) if c.next == begin && c.key == *key => c.phases,
        _ => {
            let (mut ph_re, mut ph_im) = (vec![1.0f64; span], vec![0.0f64; span]);
            let (mut nph_re, mut nph_im) = (vec![1.0f64; neg], vec![0.0f64; neg]);
            for _ in 0..begin {
                advance(&mut ph_re, &mut ph_im, &step_re, &step_im);
                advance(&mut nph_re, &mut nph_im, &nstep_re, &nstep_im);
            }
            [ph_re, ph_im, nph_re, nph_im]
        }
    };
    let mut free = vec![C::new(0.0, 0.0); lags];
    // −K_s × partial-wave coefficients of the receiver at each step position, per wave p, and the
    // same times e^{i2πf jΔt} along the receiver steps j.
    let mut rcv = vec![[C::new(0.0, 0.0); 4]; steps];
    let mut pj_re = vec![vec![0.0f64; span]; 4];
    let mut pj_im = vec![vec![0.0f64; span]; 4];
    // For the probes' negative lags: the receiver waves in reverse step order and the free beam at
    // the negative lags, real and imaginary parts apart, so that their loop runs over contiguous
    // arrays.
    let mut negative = NegativeLagWaves::new(steps, neg);
    let empty = || BlockSums {
        acc: vec![vec![0.0f64; lags]; q_count],
        lag0: vec![0.0f64; q_count],
        negative: [vec![0.0f64; neg], vec![0.0f64; neg]],
        max_samples: 0,
        points: Vec::new(),
    };
    let mut out = Vec::with_capacity(blocks.len());
    for block in blocks {
        let mut sums = empty();
        let mut free_acc = vec![0.0f64; lags];
        // Each position's source-folded transforms W(Δn) (FloquetTable::folded_source), one buffer
        // for all.
        let mut w: Vec<[C; 4]> = Vec::new();
        for i in block.clone() {
            if (i - begin).is_multiple_of(16) && !progress((i - begin) as f64 / (end - begin) as f64) {
                return Err(Error::Cancelled);
            }
            let f = (i as f64 * df).max(f_dc);
            let trapezoid = df * if i == 0 || i + 1 == nf { 0.5 } else { 1.0 };
            let weight = trapezoid * 2.0 * dt * sinc(i as f64 * df * dt).powi(2);
            let weight_causal = trapezoid * 2.0;
            let k_plus = hold_kernel_causal(i as f64 * df, dt);
            let at = key.track.at(f);
            let table = at.floquet(max_offset);
            sums.max_samples = sums.max_samples.max(table.samples());
            receiver_waves(&at, &ph_re, &ph_im, &mut rcv, &mut pj_re, &mut pj_im);
            free_beam_along(&at, dx, &mut free);
            add_free_beam(&mut free_acc, &free, weight, &ph_re, &ph_im);
            negative.fill(&rcv, &free);
            let sources: Vec<[C; 4]> = key.load_positions().map(|x| at.partial_coefficients(x)).collect();
            // The point receptances at the load positions, which the stationary kernel on this
            // grid takes instead of building the same Floquet tables again.
            sums.points.push(table.holds_point_table().then(|| {
                let g0 = at.free_beam(0.0);
                (sources.iter().map(|c| table.point_green(g0, c)).collect(), table.samples())
            }));
            for (q, src) in sources.iter().enumerate() {
                let probe_slot = probe.iter().position(|&p| p == q);
                let start = q * stride;
                // The receiver bays the lags reach: up to (start + lags − 1) div S, and for a probe
                // back to (start − neg) div S (all within the table's max_offset).
                let hi = ((start + lags - 1) / steps) as i64;
                let lo =
                    if probe_slot.is_some() { (start as i64 - neg as i64).div_euclid(steps as i64).min(0) } else { 0 };
                debug_assert!(hi < max_offset as i64 && -lo < max_offset as i64);
                table.folded_source(src, lo, hi, &mut w);
                let mut g0 = free[0];
                for p in 0..4 {
                    g0 += rcv[start % steps][p] * w[(0 - lo) as usize][p];
                }
                sums.lag0[q] += weight_causal * (g0 * k_plus).re;
                // Positive lags, one bay segment at a time: within a segment the receiver bay
                // (hence W) is fixed and the receiver steps run contiguously.
                let turn = weight * C::new(ph_re[start], -ph_im[start]);
                let inputs = LagInputs { w: &w, lo, start, steps, turn, pj_re: &pj_re, pj_im: &pj_im };
                add_lags(&mut sums.acc[q], inputs);
                if let Some(slot) = probe_slot {
                    let inputs = NegativeLagInputs {
                        w: &w,
                        lo,
                        start,
                        waves: &negative,
                        weight,
                        nph_re: &nph_re,
                        nph_im: &nph_im,
                    };
                    add_negative_lags(&mut sums.negative[slot], inputs);
                }
            }
            advance(&mut ph_re, &mut ph_im, &step_re, &step_im);
            advance(&mut nph_re, &mut nph_im, &nstep_re, &nstep_im);
        }
        for row in &mut sums.acc {
            add_into(row, &free_acc);
        }
        out.push(sums);
    }
    PHASES.set(Some(PhaseCursor { key: key.clone(), next: end, phases: [ph_re, ph_im, nph_re, nph_im] }));
    Ok(out)
}

/// The phases of [`accumulate_blocks`] (`e^{iωjΔt}` and `e^{−iωkΔt}`, real and imaginary parts) at
/// the frequency index `next` of `key`'s grid, where the last blocks built on a thread ended.
struct PhaseCursor {
    key: MovingIrfKey,
    next: usize,
    phases: [Vec<f64>; 4],
}

thread_local! {
    /// A part that begins where the last one built on this thread ended carries on from its phases
    /// instead of running the recurrences through every frequency before it again (for the last
    /// unit of Table 1's kernel about 1600 steps of 1900 complex products). They are the numbers the
    /// recurrence gives from 0, so the table is the same bits.
    static PHASES: std::cell::RefCell<Option<PhaseCursor>> = const { std::cell::RefCell::new(None) };
}

// The per-frequency and per-position pieces of `accumulate_blocks` are functions of their own
// (not inlined), called thousands of times per build: a WebAssembly engine runs a function's first
// call in its baseline tier and optimises it only for later calls, so the hot loops must not sit
// inside the one long call of the build (docs/theory.md §2.10).

/// The receiver's partial-wave coefficients times −K_s at every step position of the bay (`rcv`), and
/// those times the phase `e^{iωjΔt}` along the receiver steps j (`pj_re`, `pj_im`, per wave).
#[inline(never)]
fn receiver_waves(
    at: &super::TrackAtFrequency,
    ph_re: &[f64],
    ph_im: &[f64],
    rcv: &mut [[C; 4]],
    pj_re: &mut [Vec<f64>],
    pj_im: &mut [Vec<f64>],
) {
    let steps = rcv.len();
    for (sidx, r) in rcv.iter_mut().enumerate() {
        let c = at.partial_coefficients(sidx as f64 * at.l / steps as f64);
        *r = std::array::from_fn(|p| -at.ks * c[p]);
    }
    // `rcv[j mod S][p] · e^{iωjΔt}`, the complex product written out, one bay of steps at a time
    // and one wave at a time, so that the loop runs over contiguous arrays.
    let span = ph_re.len();
    for p in 0..4 {
        let (r_re, r_im): (Vec<f64>, Vec<f64>) = rcv.iter().map(|r| (r[p].re, r[p].im)).unzip();
        for start in (0..span).step_by(steps) {
            let len = steps.min(span - start);
            let (er, ei) = (&ph_re[start..start + len], &ph_im[start..start + len]);
            let (out_re, out_im) = (&mut pj_re[p][start..start + len], &mut pj_im[p][start..start + len]);
            for s in 0..len {
                out_re[s] = r_re[s] * er[s] - r_im[s] * ei[s];
                out_im[s] = r_re[s] * ei[s] + r_im[s] * er[s];
            }
        }
    }
}

/// The free beam's part of every lag, the same for all positions: `weight · Re(G∞(m) e^{iωmΔt})`.
#[inline(never)]
fn add_free_beam(free_acc: &mut [f64], free: &[C], weight: f64, ph_re: &[f64], ph_im: &[f64]) {
    for m in 0..free_acc.len() {
        free_acc[m] += weight * (free[m].re * ph_re[m] - free[m].im * ph_im[m]);
    }
}

/// What the lag loop reads for one position at one frequency: the source-folded transforms `w` of
/// the receiver bays `lo …`, the position's first receiver step `start` (of `steps` per bay), the
/// factor `turn` (weight · `e^{−iω start Δt}`) and the phased receiver waves `P_p(j)` (`pj_re`,
/// `pj_im`, per wave).
#[derive(Clone, Copy)]
struct LagInputs<'a> {
    w: &'a [[C; 4]],
    lo: i64,
    start: usize,
    steps: usize,
    turn: C,
    pj_re: &'a [Vec<f64>],
    pj_im: &'a [Vec<f64>],
}

/// The positive lags of one position at one frequency, one bay segment at a time: within a segment
/// the receiver bay (hence W) is fixed and the receiver steps run contiguously;
/// `acc[m] += Re Σ_p W'_p P_p(start + m)`, `W'_p = turn · W_p(bay)`.
///
/// On x86-64 processors with AVX (nearly all since 2011) the same loop is compiled a second time with
/// AVX enabled, four lags per instruction instead of two, chosen at run time. It is the same
/// arithmetic in the same order for each lag (AVX, not FMA: no fused multiply–add), so the kernel is
/// the same to the bit either way (`tests/fast/moving_irf.rs`).
#[inline(never)]
fn add_lags(acc_q: &mut [f64], x: LagInputs) {
    #[cfg(target_arch = "x86_64")]
    if lag_loop_uses_avx() {
        // SAFETY: the processor has AVX (checked just above).
        return unsafe { add_lags_avx(acc_q, x) };
    }
    add_lags_body(acc_q, x);
}

/// Whether the lag loop runs its AVX version: the processor has AVX, and `ROLLNOISE_LAG_LOOP` is not
/// `portable` (which the bit-identity test uses to run the other version).
#[cfg(target_arch = "x86_64")]
fn lag_loop_uses_avx() -> bool {
    static USE_AVX: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *USE_AVX.get_or_init(|| {
        std::arch::is_x86_feature_detected!("avx") && std::env::var("ROLLNOISE_LAG_LOOP").as_deref() != Ok("portable")
    })
}

/// [`add_lags`] compiled with AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn add_lags_avx(acc_q: &mut [f64], x: LagInputs) {
    add_lags_body(acc_q, x);
}

/// The body of [`add_lags`], inlined into each version.
#[inline(always)]
fn add_lags_body(acc_q: &mut [f64], x: LagInputs) {
    let LagInputs { w, lo, start, steps, turn, pj_re, pj_im } = x;
    let lags = acc_q.len();
    let mut m = 0usize;
    while m < lags {
        let j = start + m;
        let (nx, s0) = (j / steps, j % steps);
        let len = (steps - s0).min(lags - m);
        let wq: [C; 4] = std::array::from_fn(|p| turn * w[(nx as i64 - lo) as usize][p]);
        let a = &mut acc_q[m..m + len];
        let pr: [&[f64]; 4] = std::array::from_fn(|p| &pj_re[p][j..j + len]);
        let pi: [&[f64]; 4] = std::array::from_fn(|p| &pj_im[p][j..j + len]);
        for t in 0..len {
            a[t] += wq[0].re * pr[0][t] - wq[0].im * pi[0][t] + wq[1].re * pr[1][t] - wq[1].im * pi[1][t]
                + wq[2].re * pr[2][t]
                - wq[2].im * pi[2][t]
                + wq[3].re * pr[3][t]
                - wq[3].im * pi[3][t];
        }
        m += len;
    }
}

/// The receiver waves and the free beam as the negative-lag loop reads them at one frequency: the
/// receiver's −K_s × partial-wave coefficients in reverse step order (`rcv_re[p][S − 1 − s]` of
/// local step s, so that a segment, whose local step falls by one per lag, reads forwards) and
/// `G∞(−k vΔt)` of the negative lags k = 1, 2, …, real and imaginary parts apart.
struct NegativeLagWaves {
    rcv_re: [Vec<f64>; 4],
    rcv_im: [Vec<f64>; 4],
    free_re: Vec<f64>,
    free_im: Vec<f64>,
}

impl NegativeLagWaves {
    fn new(steps: usize, neg: usize) -> Self {
        NegativeLagWaves {
            rcv_re: std::array::from_fn(|_| vec![0.0; steps]),
            rcv_im: std::array::from_fn(|_| vec![0.0; steps]),
            free_re: vec![0.0; neg],
            free_im: vec![0.0; neg],
        }
    }

    /// From the receiver waves `rcv` (per local step) and the free beam `free` at the lags m = 0, 1,
    /// … ([`free_beam_along`]): `G∞` is even, so lag −k takes lag k's value (the last one beyond).
    #[inline(never)]
    fn fill(&mut self, rcv: &[[C; 4]], free: &[C]) {
        let steps = rcv.len();
        for (s, r) in rcv.iter().enumerate() {
            for (p, wave) in r.iter().enumerate() {
                self.rcv_re[p][steps - 1 - s] = wave.re;
                self.rcv_im[p][steps - 1 - s] = wave.im;
            }
        }
        for k in 0..self.free_re.len() {
            let g = free[(k + 1).min(free.len() - 1)];
            self.free_re[k] = g.re;
            self.free_im[k] = g.im;
        }
    }
}

/// What the negative-lag loop of a probe position reads at one frequency: the source-folded
/// transforms `w` of the receiver bays `lo …`, the position's first receiver step `start`, the
/// receiver waves and the free beam ([`NegativeLagWaves`]), the frequency weight and the phases
/// `e^{−iωkΔt}`.
#[derive(Clone, Copy)]
struct NegativeLagInputs<'a> {
    w: &'a [[C; 4]],
    lo: i64,
    start: usize,
    waves: &'a NegativeLagWaves,
    weight: f64,
    nph_re: &'a [f64],
    nph_im: &'a [f64],
}

/// The negative lags k = 1 … of a probe position at one frequency (for the non-causal energy
/// fraction): the receiver at step `j = start − k`, `acc[k−1] += weight · Re[(G∞(−k vΔt) + Σ_p
/// r_p(j mod S) W_p(j div S)) e^{−iωkΔt}]`, one bay segment at a time (within a segment the bay,
/// hence W, is fixed and the local step falls by one per lag). The sum is written out in real
/// arithmetic, each operation the one a complex product and sum would do, in the same order.
#[inline(never)]
fn add_negative_lags(acc: &mut [f64], x: NegativeLagInputs) {
    let NegativeLagInputs { w, lo, start, waves, weight, nph_re, nph_im } = x;
    let steps = waves.rcv_re[0].len();
    let n = acc.len();
    let mut k = 0usize;
    while k < n {
        let j = start as i64 - (k as i64 + 1);
        let (nx, top) = (j.div_euclid(steps as i64), j.rem_euclid(steps as i64) as usize);
        let len = (top + 1).min(n - k);
        let wq = w[(nx - lo) as usize];
        // Local step top − t is reversed index S − 1 − top + t.
        let from = steps - 1 - top;
        let rr: [&[f64]; 4] = std::array::from_fn(|p| &waves.rcv_re[p][from..from + len]);
        let ri: [&[f64]; 4] = std::array::from_fn(|p| &waves.rcv_im[p][from..from + len]);
        let (fr, fi) = (&waves.free_re[k..k + len], &waves.free_im[k..k + len]);
        let (pr, pi) = (&nph_re[k..k + len], &nph_im[k..k + len]);
        let a = &mut acc[k..k + len];
        for t in 0..len {
            let (mut gr, mut gi) = (fr[t], fi[t]);
            for p in 0..4 {
                gr += rr[p][t] * wq[p].re - ri[p][t] * wq[p].im;
                gi += rr[p][t] * wq[p].im + ri[p][t] * wq[p].re;
            }
            a[t] += weight * (gr * pr[t] - gi * pi[t]);
        }
        k += len;
    }
}

/// Multiply each phase `re + i·im` by its step.
#[inline(never)]
fn advance(re: &mut [f64], im: &mut [f64], step_re: &[f64], step_im: &[f64]) {
    for k in 0..re.len() {
        let (r, i) = (re[k], im[k]);
        re[k] = r * step_re[k] - i * step_im[k];
        im[k] = r * step_im[k] + i * step_re[k];
    }
}

/// `Σ_m w(m) e^{−i2πf mΔt}` of a kernel `w` (m/N).
fn kernel_transform(weights: &[f64], frequency_hz: f64, dt: f64) -> C {
    let step = C::from_polar(1.0, -2.0 * PI * frequency_hz * dt);
    let mut ph = C::new(1.0, 0.0);
    let mut sum = C::new(0.0, 0.0);
    for &w in weights {
        sum += w * ph;
        ph *= step;
    }
    sum
}

/// The part of the causal lag-0 weights `2 Re ∫ G(ξ_q|ξ_q; f) K₊(f) df` above `1/Δt`, per tabulated
/// position. Unlike the other lags (whose `sinc²` weight vanishes at 1/Δt) the one-sided hold kernel
/// decays only like `i/(2πf)`, so stopping at 1/Δt leaves the instantaneous compliance ~2.5 % low
/// (`tests/reference/simulation_fe.rs`). Here: the trapezoidal rule on [1/Δt, 8/Δt] with steps ≤ 40 Hz (the
/// point at 1/Δt also carries the main grid's half step `df_main`), plus the remainder beyond
/// `F = 8/Δt` from the free beam's asymptote `K₊ ≈ i/(2πf)`, `G ≈ G∞(0) ∝ f^{−3/2}`:
/// `2 Re[i G∞(0; F)]/(3π)`. It depends on the track, Δt, the positions and the main grid's step
/// only, so the moving and the stationary kernel of one time grid share it.
#[derive(Clone, Debug, PartialEq)]
pub struct Lag0Tail {
    pub track: super::Track,
    pub time_step_s: f64,
    pub positions_per_bay: usize,
    /// The main grid's frequency step `df_main` (Hz).
    pub frequency_step_hz: f64,
    /// The tail per tabulated position (m/N).
    pub weights: Vec<f64>,
}

impl Lag0Tail {
    /// Whether this tail is the one a table of `key` needs.
    pub fn fits(&self, key: &MovingIrfKey) -> bool {
        self.track == key.track
            && self.time_step_s == key.time_step_s
            && self.positions_per_bay == key.positions_per_bay
            && self.frequency_step_hz == key.effective_frequency_step_hz()
    }

    /// `tail` if it is the one a table of `key` needs ([`Self::fits`]), else that one computed.
    fn given_or_computed(tail: Option<&Lag0Tail>, key: &MovingIrfKey) -> Lag0Tail {
        match tail {
            Some(t) if t.fits(key) => t.clone(),
            _ => Self::for_key(key),
        }
    }

    /// The tail a table of `key` needs: its blocks ([`KernelUnits`]) one after another.
    pub fn for_key(key: &MovingIrfKey) -> Lag0Tail {
        let blocks: Vec<Vec<f64>> =
            KernelUnits::of(key).tail.into_iter().map(|points| Self::block(key, points)).collect();
        Self::from_blocks(key, &blocks)
    }

    /// The index of the last point of the trapezoidal rule on `[1/Δt, 8/Δt]` (steps ≤ 40 Hz).
    fn points(key: &MovingIrfKey) -> usize {
        let fs = 1.0 / key.time_step_s;
        (7.0 * fs / 40.0).ceil() as usize
    }

    /// The rule's sum over its points `points` (within `0 …= Self::points`), per position.
    fn block(key: &MovingIrfKey, points: std::ops::Range<usize>) -> Vec<f64> {
        let df_main = key.effective_frequency_step_hz();
        let dt = key.time_step_s;
        let fs = 1.0 / dt;
        let q_count = key.positions_per_bay;
        let last = Self::points(key);
        let h = 7.0 * fs / last as f64;
        let mut out = vec![0.0; q_count];
        for j in points {
            let f = fs + j as f64 * h;
            let mut wgt = if j == 0 || j == last { 0.5 * h } else { h };
            if j == 0 {
                wgt += 0.5 * df_main;
            }
            let k_plus = hold_kernel_causal(f, dt);
            let table = key.track.at(f).floquet(0);
            let greens = table.point_greens(key.load_positions());
            for (o, g) in out.iter_mut().zip(greens) {
                *o += wgt * 2.0 * (g * k_plus).re;
            }
        }
        out
    }

    /// The tail from the sums of its blocks (in order, added in that order), plus the remainder
    /// beyond `F = 8/Δt`.
    fn from_blocks(key: &MovingIrfKey, blocks: &[Vec<f64>]) -> Lag0Tail {
        let dt = key.time_step_s;
        let mut out = vec![0.0; key.positions_per_bay];
        for b in blocks {
            add_into(&mut out, b);
        }
        let fs = 1.0 / dt;
        let big_f = fs + 7.0 * fs;
        let rest = 2.0 * (C::new(0.0, 1.0) * key.track.at(big_f).free_beam(0.0)).re / (3.0 * PI);
        Lag0Tail {
            track: key.track.clone(),
            time_step_s: dt,
            positions_per_bay: key.positions_per_bay,
            frequency_step_hz: key.effective_frequency_step_hz(),
            weights: out.iter().map(|o| o + rest).collect(),
        }
    }
}

/// `G∞(m·dx)` for m = 0 … `out.len()` − 1 by recurrence of the wave factors.
fn free_beam_along(at: &super::TrackAtFrequency, dx: f64, out: &mut [C]) {
    let step = [(-at.kappa[0] * dx).exp(), (-at.kappa[1] * dx).exp()];
    let mut e = [C::new(1.0, 0.0); 2];
    for o in out.iter_mut() {
        *o = at.c[0] * e[0] + at.c[1] * e[1];
        e[0] *= step[0];
        e[1] *= step[1];
    }
}
