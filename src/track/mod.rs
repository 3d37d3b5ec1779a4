//! The rail on periodic pad–sleeper–ballast supports: exact stationary Green's function by Floquet
//! theory (paper §2.1, eqs. 1–3; docs/theory.md §1).
//!
//! # Model
//! The rail is an Euler beam `EI* y'''' − m_r ω² y = F δ(x − x0)` with supports (pad K_p*, half-sleeper
//! mass M_s, ballast K_b*) at `x = nL`. Time dependence `e^{iωt}`, displacement positive downward.
//!
//! Free beam (docs/theory.md §1): `G∞(u) = Σ_j c_j e^{−κ_j |u|}` with `κ_1 = ik`, `κ_2 = k`,
//! `c_1 = −i/(4EI*k³)`, `c_2 = −1/(4EI*k³)`, `k = (m_r ω²/EI*)^{1/4}` (Re k > 0, Im k < 0).
//!
//! Periodic track: `G(x|x0) = G∞(x−x0) − K_s Σ_n y_n G∞(x−nL)`, `y_n = G(nL|x0)`. With the bay
//! transform `z = e^{iθ}` the lattice sums have closed forms,
//! `B(θ; x0) = Σ_m G∞(mL−x0) z^{−m}`, `C(θ; x) = Σ_n G∞(x−nL) z^{n}`, `Ĝ(θ) = Σ_p G∞(pL) z^{−p}`,
//! and the Toeplitz system is solved exactly: `Y(θ) = B/(1 + K_s Ĝ)` (paper eq. 1). Hence
//!
//! `G(x|x0) = G∞(x−x0) − (K_s/2π) ∫ B(θ; x0) C(θ; x) / D(θ) dθ`,  `D = 1 + K_s Ĝ(θ)`.
//!
//! Writing `x0 = n0 L + s0`, `x = nx L + s` (0 ≤ s, s0 < L), `B` and `C` split into four terms each,
//! `c_j e^{±κ_j s0} Φ(z)` and `c_i e^{±κ_i s} Ψ(z)` with rational Φ, Ψ, so the integral is a sum of 16
//! bay-index transforms `M_pq(Δn)`, `Δn = nx − n0`, that do not depend on s or s0 ([`FloquetTable`]).
//! Each `M_pq` is the inverse bay transform of a rational function of z whose only poles are the
//! four Floquet poles of `1/D` (`z = e^{∓γ_1}, e^{∓γ_2}`) and, for two of the 16 pairs, a free-beam
//! pole (`z = e^{−κ_j L}` or its inverse) that `1/D` does not cancel. All of them are subtracted and
//! transformed analytically (a pole r/(z − z_p) inside the unit circle gives `r z_p^{Δn−1}` for
//! Δn ≥ 1, outside it `−r z_p^{Δn−1}` for Δn ≤ 0; Floquet residues `Φ_p Ψ_q / D'`); what remains is
//! bounded on the whole Riemann sphere, hence a constant, and a trapezoidal rule on N points in θ
//! (an inverse FFT) gives it exactly. So the result is exact however slowly the waves decay. Only if
//! the Floquet poles nearly coincide (ill-conditioned residues) are they left in, and N is chosen
//! from the least-attenuated wave, error `~e^{−(N−|Δn|) Re γ}`.
//!
//! # Sign of γ
//! `γ_1, γ_2` are the two Floquet propagation constants with `Re γ ≥ 0` (waves `e^{−γ n}` to the
//! right); they satisfy `cosh γ = c` with c the roots of
//! `D = 1 + ψ[sin kL/(cos kL − c) − sinh kL/(cosh kL − c)] = 0`, `ψ = K_s/(4EI*k³)`.

use crate::damping::stiffness_factor;
use crate::params::{DampingParams, Params, RailParams, SupportParams};
use num_complex::Complex64;
use std::f64::consts::PI;

pub mod decay;
pub mod deflection;
pub mod energy;
pub mod moving;
pub mod report;

type C = Complex64;
const I: C = C::new(0.0, 1.0);

/// Relative amplitude of the aliasing error tolerated in the Floquet transforms.
pub const FLOQUET_TOLERANCE: f64 = 1e-8;
/// Smallest and largest number of θ samples.
const N_MIN: usize = 32;
const N_MAX: usize = 1 << 16;

/// Rail, support and damping parameters: everything the track's dynamics depends on.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Track {
    pub rail: RailParams,
    pub support: SupportParams,
    pub damping: DampingParams,
}

impl Track {
    /// The track of a validated parameter set.
    pub fn new(params: &Params) -> Track {
        Track { rail: params.rail.clone(), support: params.support.clone(), damping: params.damping.clone() }
    }

    /// Sleeper spacing L (m).
    pub fn spacing_m(&self) -> f64 {
        self.support.spacing_m
    }

    /// Closed-form pinned–pinned estimate `f_pp = (π/(2L²)) √(EI/m_r)` (Hz): the rail's first bending
    /// mode between two pinned supports one bay apart (docs/theory.md §2). ≈ 1110 Hz for Table 1.
    pub fn pinned_pinned_estimate_hz(&self) -> f64 {
        let l = self.support.spacing_m;
        PI / (2.0 * l * l)
            * (self.rail.youngs_modulus_pa * self.rail.moment_of_inertia_m4 / self.rail.mass_per_length_kg_m).sqrt()
    }

    /// Complex bending stiffness `EI*` (N·m²) at `frequency_hz` under the chosen damping law.
    pub fn bending_stiffness(&self, frequency_hz: f64) -> C {
        let d = &self.damping;
        self.rail.youngs_modulus_pa
            * self.rail.moment_of_inertia_m4
            * stiffness_factor(d.model, self.rail.loss_factor, frequency_hz, d.rail_reference_hz)
    }

    /// Dynamic stiffness of one support seen by the rail (N/m):
    /// `K_s = K_p*(K_b* − ω² M_s)/(K_p* + K_b* − ω² M_s)` (docs/theory.md §1).
    pub fn support_stiffness(&self, frequency_hz: f64) -> C {
        let (kp, kbm) = self.pad_and_sleeper_on_ballast(frequency_hz);
        kp * kbm / (kp + kbm)
    }

    /// Sleeper displacement per unit rail displacement above it,
    /// `T_s = K_p*/(K_p* + K_b* − ω² M_s)` (–): the pad and the sleeper on its ballast in series
    /// (docs/theory.md §7.4).
    pub fn sleeper_transfer(&self, frequency_hz: f64) -> C {
        let (kp, kbm) = self.pad_and_sleeper_on_ballast(frequency_hz);
        kp / (kp + kbm)
    }

    /// `(K_p*, K_b* − ω² M_s)` (N/m) at `frequency_hz` under the chosen damping law.
    fn pad_and_sleeper_on_ballast(&self, frequency_hz: f64) -> (C, C) {
        let d = &self.damping;
        let s = &self.support;
        let w2 = (2.0 * PI * frequency_hz).powi(2);
        let kp = s.pad_stiffness_n_m * stiffness_factor(d.model, s.pad_loss_factor, frequency_hz, d.pad_reference_hz);
        let kb = s.ballast_stiffness_n_m
            * stiffness_factor(d.model, s.ballast_loss_factor, frequency_hz, d.ballast_reference_hz);
        (kp, kb - w2 * s.sleeper_mass_kg)
    }

    /// Everything that depends on frequency alone, at `frequency_hz` > 0.
    pub fn at(&self, frequency_hz: f64) -> TrackAtFrequency {
        TrackAtFrequency::new(self, frequency_hz)
    }
}

/// Frequency-dependent quantities of the track at one frequency `ω > 0`.
#[derive(Clone, Debug)]
pub struct TrackAtFrequency {
    /// Angular frequency ω (rad/s).
    pub omega: f64,
    /// Free-beam wavenumber k (1/m), Re k > 0, Im k < 0.
    pub k: C,
    /// Support dynamic stiffness K_s (N/m).
    pub ks: C,
    /// Sleeper spacing L (m).
    pub l: f64,
    /// Decay exponents of the free beam's two waves, `κ_1 = ik`, `κ_2 = k` (1/m).
    pub kappa: [C; 2],
    /// Amplitudes of the free beam's two waves, `c_1 = −i/(4EI*k³)`, `c_2 = −1/(4EI*k³)` (m/N).
    pub c: [C; 2],
    /// `a_j = e^{−κ_j L}`, |a_j| < 1.
    pub a: [C; 2],
}

impl TrackAtFrequency {
    fn new(track: &Track, frequency_hz: f64) -> Self {
        let omega = 2.0 * PI * frequency_hz;
        let ei = track.bending_stiffness(frequency_hz);
        let m = track.rail.mass_per_length_kg_m;
        // Principal fourth root: arg(k⁴) ∈ (−π/2, 0] gives arg k ∈ (−π/8, 0]: Re k > 0, Im k ≤ 0.
        let k = (C::from(m * omega * omega) / ei).powf(0.25);
        let l = track.support.spacing_m;
        let kappa = [I * k, k];
        let c0 = C::from(-1.0) / (4.0 * ei * k * k * k);
        let c = [I * c0, c0];
        let a = [(-kappa[0] * l).exp(), (-kappa[1] * l).exp()];
        TrackAtFrequency { omega, k, ks: track.support_stiffness(frequency_hz), l, kappa, c, a }
    }

    /// Free-beam Green's function `G∞(u)` (m/N) at distance u (m) from the force.
    pub fn free_beam(&self, u: f64) -> C {
        let u = u.abs();
        self.c[0] * (-self.kappa[0] * u).exp() + self.c[1] * (-self.kappa[1] * u).exp()
    }

    /// `D(z) = 1 + K_s Ĝ(θ)` at `z = e^{iθ}`, `Ĝ = Σ_j c_j (1 − a_j²)/((1 − a_j z)(1 − a_j/z))`.
    fn dispersion(&self, z: C) -> C {
        let mut g = C::from(0.0);
        for j in 0..2 {
            let a = self.a[j];
            g += self.c[j] * (1.0 - a * a) / ((1.0 - a * z) * (1.0 - a / z));
        }
        1.0 + self.ks * g
    }

    /// `dD/dz`: `D' = −K_s Σ_j c_j (1 − a_j²) a_j (1/z² − 1) / ((1 − a_j z)(1 − a_j/z))²`.
    fn dispersion_derivative(&self, z: C) -> C {
        let mut g = C::from(0.0);
        for j in 0..2 {
            let a = self.a[j];
            let u = (1.0 - a * z) * (1.0 - a / z);
            g += self.c[j] * (1.0 - a * a) * a * (1.0 / (z * z) - 1.0) / (u * u);
        }
        -self.ks * g
    }

    /// The two Floquet propagation constants γ (per bay, dimensionless) with `Re γ ≥ 0`, ordered by
    /// increasing `Re γ` (the first is the least attenuated wave). A wave travels as `e^{−γ n}` over
    /// bays n (paper eq. 1).
    pub fn propagation_constants(&self) -> [C; 2] {
        let kl = self.k * self.l;
        let psi = self.ks * (-self.c[1]); // K_s/(4EI*k³)
        let (a1, s1) = (kl.cos(), kl.sin());
        let (a2, s2) = (kl.cosh(), kl.sinh());
        // c² − B c + C0 = 0
        let b = a1 + a2 + psi * (s1 - s2);
        let c0 = a1 * a2 + psi * (s1 * a2 - s2 * a1);
        let disc = (b * b - 4.0 * c0).sqrt();
        let r1 = if (b + disc).norm() >= (b - disc).norm() { (b + disc) / 2.0 } else { (b - disc) / 2.0 };
        let r2 = c0 / r1;
        let mut g = [cosh_inverse_decaying(r1), cosh_inverse_decaying(r2)];
        if g[1].re < g[0].re {
            g.swap(0, 1);
        }
        g
    }

    /// Track decay rate of the least-attenuated Floquet wave, `TDR = (20/ln 10) Re γ / L` (dB/m,
    /// paper eq. 3).
    pub fn decay_rate_db_per_m(&self) -> f64 {
        20.0 / std::f64::consts::LN_10 * self.propagation_constants()[0].re / self.l
    }

    /// The Floquet poles `z = e^{∓γ_w}` of `1/D`, if they are well separated from each other and from
    /// the free-beam poles `a_j^{±1}` (then their residues are well conditioned and they are
    /// subtracted analytically).
    fn floquet_poles(&self) -> Option<[C; 4]> {
        let g = self.propagation_constants();
        let inside = [(-g[0]).exp(), (-g[1]).exp()];
        let poles = [inside[0], 1.0 / inside[0], inside[1], 1.0 / inside[1]];
        let sep = |a: C, b: C| (a - b).norm() / a.norm().max(b.norm());
        if sep(inside[0], inside[1]) < 1e-4 || poles.iter().any(|p| !p.is_finite()) {
            return None;
        }
        for p in poles {
            for a in self.a {
                if sep(p, a) < 1e-9 || sep(p, 1.0 / a) < 1e-9 {
                    return None;
                }
            }
        }
        Some(poles)
    }

    /// Number of θ samples for bay offsets up to `max_offset`. With the Floquet poles subtracted
    /// (the regular case) the remaining integrand is a constant and any N resolves it; N is then the
    /// smallest power of two ≥ max(32, 2·max_offset + 2). Otherwise N must resolve the least
    /// attenuated wave: `N ≥ 2 max_offset + ln(1/tol)/Re γ_min`; beyond `N_MAX` samples the table
    /// reports [`FloquetTable::accurate`] = false.
    pub fn samples_needed(&self, max_offset: usize) -> usize {
        self.samples_for(self.floquet_poles().is_some(), max_offset)
    }

    /// [`Self::samples_needed`] once the Floquet poles are known (`regular`: they are subtracted).
    fn samples_for(&self, regular: bool, max_offset: usize) -> usize {
        let base = 2.0 * (max_offset as f64 + 1.0);
        let want = if regular {
            base
        } else {
            let decay = self.propagation_constants()[0].re.max(1e-300);
            base + (1.0 / FLOQUET_TOLERANCE).ln() / decay
        };
        let want = if want.is_finite() { want.min(2.0 * N_MAX as f64) as usize } else { 2 * N_MAX };
        want.next_power_of_two().max(N_MIN)
    }

    /// Bay-index transforms for source and receiver bays up to `max_offset` bays apart; accurate to
    /// [`FLOQUET_TOLERANCE`] for `|Δn| ≤ max_offset` (see the module docs) unless
    /// [`FloquetTable::accurate`] says otherwise.
    pub fn floquet(&self, max_offset: usize) -> FloquetTable {
        // The poles once: both the number of samples and the table depend on them.
        let poles = self.floquet_poles();
        let n = self.samples_for(poles.is_some(), max_offset);
        let mut t = FloquetTable::new(self, n.min(N_MAX), poles, max_offset);
        t.accurate = n <= N_MAX;
        t
    }

    /// [`Self::floquet`] for tables read at offsets far from the load (the EN 15461 decay rate's, up
    /// to 67 bays): with the Floquet poles subtracted the remainder of the integrand is a constant
    /// (docs/theory.md §1.6), so it is taken from `N_MIN` θ samples whatever `max_offset` is, and
    /// the analytic pole terms carry every offset; [`Self::floquet`] samples it at `N ≥ 2
    /// max_offset + 2` points (256 for 67 bays). The transforms are the same but for the remainder's
    /// round-off, which a table of N samples spreads over its offsets and this one leaves out. Where
    /// the Floquet poles are left in the integrand (nearly coinciding poles) it is [`Self::floquet`].
    pub fn floquet_far(&self, max_offset: usize) -> FloquetTable {
        let poles = self.floquet_poles();
        if poles.is_none() {
            return self.floquet(max_offset);
        }
        let n = self.samples_for(true, max_offset);
        let mut t = FloquetTable::with_samples(self, n.min(N_MAX), poles, max_offset, N_MIN.min(n));
        t.accurate = n <= N_MAX;
        t
    }

    /// Source function `Φ_p(z)` of the bay transform (module docs); p = 2j + (0 for '+', 1 for '−').
    pub(crate) fn source_function(&self, p: usize, z: C) -> C {
        let a = self.a[p / 2];
        if p.is_multiple_of(2) {
            a / (z - a)
        } else {
            1.0 / (1.0 - a * z)
        }
    }

    /// Receiver function `Ψ_q(z)` of the bay transform (module docs); q = 2j + (0 for '+', 1 for '−').
    pub(crate) fn receiver_function(&self, q: usize, z: C) -> C {
        let a = self.a[q / 2];
        if q.is_multiple_of(2) {
            a * z / (1.0 - a * z)
        } else {
            z / (z - a)
        }
    }

    /// Coefficients `c_j e^{σ κ_j s}` of the four partial waves at local position s (0 ≤ s < L), in the
    /// order (j=1,+), (j=1,−), (j=2,+), (j=2,−).
    pub(crate) fn partial_coefficients(&self, s: f64) -> [C; 4] {
        let e0 = (self.kappa[0] * s).exp();
        let e1 = (self.kappa[1] * s).exp();
        [self.c[0] * e0, self.c[0] / e0, self.c[1] * e1, self.c[1] / e1]
    }
}

/// Bay index and local position of x (m) on supports L (m) apart: `x = n L + s`, 0 ≤ s < L.
pub(crate) fn split_position(x: f64, l: f64) -> (i64, f64) {
    let n = (x / l).floor();
    let s = (x - n * l).clamp(0.0, l);
    (n as i64, s)
}

/// `γ` with `cosh γ = c` and `Re γ ≥ 0`, computed without cancellation: `e^{γ} = c ± √(c²−1)`
/// (the root of larger modulus).
fn cosh_inverse_decaying(c: C) -> C {
    let s = (c * c - 1.0).sqrt();
    let w = if (c + s).norm() >= (c - s).norm() { c + s } else { c - s };
    w.ln()
}

/// The θ samples `z_k = e^{i2πk/N}`, k = 0 … N−1, computed once per N on each thread (a table is
/// built at thousands of frequencies with a few sizes N).
fn roots_of_unity(n: usize) -> std::rc::Rc<[C]> {
    thread_local! {
        static ROOTS: std::cell::RefCell<Vec<std::rc::Rc<[C]>>> = const { std::cell::RefCell::new(Vec::new()) };
    }
    ROOTS.with(|cache| {
        let mut cache = cache.borrow_mut();
        if let Some(z) = cache.iter().find(|z| z.len() == n) {
            return z.clone();
        }
        let z: std::rc::Rc<[C]> = (0..n).map(|kk| C::from_polar(1.0, 2.0 * PI * kk as f64 / n as f64)).collect();
        cache.push(z.clone());
        z
    })
}

/// The 16 bay-index transforms `M_pq(Δn)` at one frequency (module docs), for the bay offsets
/// `|Δn| ≤ max_offset` it was built for (`max_offset < N/2`, or the table is not
/// [`FloquetTable::accurate`]), stored in FFT order of its N samples.
#[derive(Clone, Debug)]
pub struct FloquetTable {
    at: TrackAtFrequency,
    n: usize,
    /// The largest bay offset `|Δn|` the table is built for ([`TrackAtFrequency::floquet`]).
    max_offset: usize,
    /// `M_pq(Δn)` at `m[(4p + q) N + (Δn mod N)]`: one array, each pair's N transforms contiguous.
    m: Vec<C>,
    /// False if the least-attenuated wave needed more than `N_MAX` samples (degenerate Floquet
    /// poles and almost no attenuation): results then miss the stated tolerance.
    accurate: bool,
    /// Whether the Floquet poles were subtracted (the regular case).
    regular: bool,
}

impl FloquetTable {
    /// The table of `n` θ samples for the bay offsets `|Δn| ≤ max_offset`; `floquet_poles` is
    /// [`TrackAtFrequency::floquet_poles`]. The poles' analytic transforms are added at those offsets
    /// only: the entries beyond hold the remainder's transform alone, and are never read.
    fn new(at: &TrackAtFrequency, n: usize, floquet_poles: Option<[C; 4]>, max_offset: usize) -> FloquetTable {
        Self::with_samples(at, n, floquet_poles, max_offset, n)
    }

    /// [`Self::new`] with the remainder of the integrand sampled at `samples` θ points: `n` (every
    /// offset resolved in the samples), or fewer in the regular case ([`TrackAtFrequency::floquet_far`]:
    /// the remainder is a constant, kept at Δn = 0 only). The transforms are stored on `n` offsets.
    fn with_samples(
        at: &TrackAtFrequency,
        n: usize,
        floquet_poles: Option<[C; 4]>,
        max_offset: usize,
        samples: usize,
    ) -> FloquetTable {
        debug_assert!(samples == n || (samples < n && floquet_poles.is_some()));
        let ifft = crate::numerics::fft_inverse(samples);
        let ks = at.ks;
        let mut m = vec![C::from(0.0); 16 * n];
        let mut remainder = vec![C::from(0.0); if samples < n { samples } else { 0 }];
        let zs = roots_of_unity(samples);
        let inv_d: Vec<C> = zs.iter().map(|&z| 1.0 / at.dispersion(z)).collect();
        let phi = |p: usize, z: C| at.source_function(p, z);
        let psi = |q: usize, z: C| at.receiver_function(q, z);
        let phis: Vec<Vec<C>> = (0..4).map(|p| zs.iter().map(|&z| phi(p, z)).collect()).collect();
        let psis: Vec<Vec<C>> = (0..4).map(|q| zs.iter().map(|&z| psi(q, z)).collect()).collect();
        let d_prime: Vec<C> =
            floquet_poles.map_or(vec![], |ps| ps.iter().map(|&z| at.dispersion_derivative(z)).collect());
        // Whether each Floquet pole is inside the unit circle, once for the 16 pairs.
        let inside: Vec<bool> = floquet_poles.map_or(vec![], |ps| ps.iter().map(|z| z.norm() < 1.0).collect());
        for (p, phi_p) in phis.iter().enumerate() {
            for (q, psi_q) in psis.iter().enumerate() {
                // Poles subtracted from the integrand and transformed analytically, (z_p, residue):
                // the uncancelled free-beam pole of (j+, j−) at z = a_j, residue a_j/(K_s c_j), and of
                // (j−, j+) at z = 1/a_j, residue −1/(a_j K_s c_j) (module docs); and, in the regular
                // case, the four Floquet poles of 1/D, residue Φ_p Ψ_q / D'.
                // (z_p, residue, |z_p| < 1), at most five.
                let mut pole_list = [(C::from(0.0), C::from(0.0), false); 5];
                let mut count = 0;
                if p / 2 == q / 2 && p != q {
                    let j = p / 2;
                    let a = at.a[j];
                    let (zp, r) =
                        if p % 2 == 0 { (a, a / (ks * at.c[j])) } else { (1.0 / a, -1.0 / (a * ks * at.c[j])) };
                    pole_list[count] = (zp, r, zp.norm() < 1.0);
                    count += 1;
                }
                if let Some(ps) = floquet_poles {
                    for ((zp, dp), inside) in ps.iter().zip(&d_prime).zip(&inside) {
                        pole_list[count] = (*zp, phi(p, *zp) * psi(q, *zp) / dp, *inside);
                        count += 1;
                    }
                }
                let poles = &pole_list[..count];
                let pq = 4 * p + q;
                let buf = &mut m[pq * n..(pq + 1) * n];
                let samples_buf = if samples < n { &mut remainder[..] } else { &mut buf[..] };
                let scale = 1.0 / samples as f64;
                for kk in 0..samples {
                    let mut v = phi_p[kk] * psi_q[kk] * inv_d[kk];
                    for &(zp, r, _) in poles {
                        v -= r / (zs[kk] - zp);
                    }
                    samples_buf[kk] = v * scale;
                }
                ifft.process(samples_buf);
                if samples < n {
                    // The constant remainder (its transform at Δn = 0); the rest is round-off.
                    buf[0] = remainder[0];
                }
                for &(zp, r, inside) in poles {
                    // Inverse bay transform of r/(z − zp): r zp^{Δn−1} for Δn ≥ 1 if |zp| < 1;
                    // −r zp^{Δn−1} for Δn ≤ 0 if |zp| > 1.
                    // At the offsets up to `max_offset` only (within the table's N/2).
                    let (half, max) = ((n / 2) as i64, max_offset as i64);
                    if inside {
                        let mut pw = C::from(1.0); // zp^{Δn−1}, Δn = 1, 2, …
                        for dn in 1..=max.min(half - 1) {
                            buf[dn as usize] += r * pw;
                            pw *= zp;
                        }
                    } else {
                        let inv = 1.0 / zp;
                        let mut pw = inv; // zp^{Δn−1}, Δn = 0, −1, …
                        for dn in 0..=max.min(half) {
                            let idx = (-dn).rem_euclid(n as i64) as usize;
                            buf[idx] -= r * pw;
                            pw *= inv;
                        }
                    }
                }
            }
        }
        FloquetTable { at: at.clone(), n, max_offset, m, accurate: true, regular: floquet_poles.is_some() }
    }

    /// Whether the stated tolerance is met (false only in degenerate, almost undamped cases).
    pub fn accurate(&self) -> bool {
        self.accurate
    }

    /// Number of θ samples N.
    pub fn samples(&self) -> usize {
        self.n
    }

    /// The frequency-dependent quantities this table was built from.
    pub fn track_at(&self) -> &TrackAtFrequency {
        &self.at
    }

    /// Whether the table holds bay offset `dn`: `|Δn| ≤` the offset it was built for.
    fn holds(&self, dn: i64) -> bool {
        dn.unsigned_abs() <= self.max_offset as u64
    }

    /// `M_pq(Δn)` for `|Δn| ≤ max_offset`.
    fn transform(&self, pq: usize, dn: i64) -> C {
        debug_assert!(self.holds(dn), "bay offset {dn} beyond the table's {}", self.max_offset);
        let idx = dn.rem_euclid(self.n as i64) as usize;
        self.m[pq * self.n + idx]
    }

    /// Source-folded transforms `W_q(Δn) = Σ_p src_p M_pq(Δn)` for `Δn = lo … hi` into `out` (cleared
    /// first), where `src` are the partial-wave coefficients of the source's local position. Then
    /// `G(x|x0) = G∞(x−x0) − K_s Σ_q rcv_q(s) W_q(Δn)`.
    ///
    /// Not inlined: the moving kernel's build calls it for each position at each frequency, and a
    /// WebAssembly engine optimises a function for its later calls, not within one long call
    /// (docs/theory.md §2.10).
    #[inline(never)]
    pub(crate) fn folded_source(&self, src: &[C; 4], lo: i64, hi: i64, out: &mut Vec<[C; 4]>) {
        debug_assert!(
            self.holds(lo) && self.holds(hi),
            "bay offsets {lo} … {hi} beyond the table's {}",
            self.max_offset
        );
        out.clear();
        for dn in lo..=hi {
            // The 16 transforms at this offset (its index as in `transform`), each read once.
            let idx = dn.rem_euclid(self.n as i64) as usize;
            let m: [C; 16] = std::array::from_fn(|pq| self.m[pq * self.n + idx]);
            let mut w = [C::from(0.0); 4];
            for (q, wq) in w.iter_mut().enumerate() {
                for (p, sp) in src.iter().enumerate() {
                    *wq += sp * m[4 * p + q];
                }
            }
            out.push(w);
        }
    }

    /// Split a position x (m) into bay index and local position `x = n L + s`, 0 ≤ s < L.
    pub fn split(&self, x: f64) -> (i64, f64) {
        split_position(x, self.at.l)
    }

    /// Stationary Green's function (receptance) `G(x|x0)` (m/N): displacement at x (m) for a unit
    /// harmonic force at x0 (m); sleepers at `x = nL`. Accurate to [`FLOQUET_TOLERANCE`] relative
    /// while `|bay(x) − bay(x0)|` is within the offset the table was built for.
    pub fn green(&self, x: f64, x0: f64) -> C {
        let (nx, s) = self.split(x);
        let (n0, s0) = self.split(x0);
        let src = self.at.partial_coefficients(s0);
        let rcv = self.at.partial_coefficients(s);
        let dn = nx - n0;
        let mut sum = C::from(0.0);
        for (p, s) in src.iter().enumerate() {
            let mut inner = C::from(0.0);
            for (q, r) in rcv.iter().enumerate() {
                inner += r * self.transform(4 * p + q, dn);
            }
            sum += s * inner;
        }
        self.at.free_beam(x - x0) - self.at.ks * sum
    }

    /// The point receptances `G(x|x)` (m/N) at the positions `xs` (m): [`Self::green`]`(x, x)` for
    /// each, the same bits, with the partial-wave coefficients of each position taken once (source
    /// and receiver coincide) and the free beam's `G∞(0)` once for all.
    pub fn point_greens(&self, xs: impl Iterator<Item = f64>) -> Vec<C> {
        let free = self.at.free_beam(0.0);
        xs.map(|x| {
            let (_, s) = self.split(x);
            self.point_green(free, &self.at.partial_coefficients(s))
        })
        .collect()
    }

    /// The point receptance `G(x|x)` (m/N) of a position whose partial-wave coefficients are `c`
    /// ([`TrackAtFrequency::partial_coefficients`] of its local position), `free` = `G∞(0)`: the
    /// sum of [`Self::point_greens`].
    pub(crate) fn point_green(&self, free: C, c: &[C; 4]) -> C {
        let mut sum = C::from(0.0);
        for (p, sp) in c.iter().enumerate() {
            let mut inner = C::from(0.0);
            for (q, r) in c.iter().enumerate() {
                inner += r * self.m[(4 * p + q) * self.n];
            }
            sum += sp * inner;
        }
        free - self.at.ks * sum
    }

    /// Whether this table's transforms at Δn = 0 are those of the point table at its frequency
    /// (`floquet(0)`), to the bit: it has the same number of θ samples (in the regular case 32 for
    /// up to 15 bays), and its entries at Δn = 0 take the same pole terms. Then its
    /// [`Self::point_greens`] are the point table's.
    pub fn holds_point_table(&self) -> bool {
        self.n == self.at.samples_for(self.regular, 0).min(N_MAX)
    }
}

/// Point receptance magnitudes at mid-span and above a sleeper (m/N) on a frequency grid: the first
/// output slice (paper Fig. 2).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ReceptanceSlice {
    pub frequency_hz: Vec<f64>,
    pub receptance_midspan_m_per_n: Vec<f64>,
    pub receptance_sleeper_m_per_n: Vec<f64>,
}

/// Log-spaced frequency grid of `points` values from `fmin_hz` to `fmax_hz` inclusive.
pub fn log_grid(fmin_hz: f64, fmax_hz: f64, points: usize) -> Vec<f64> {
    if points < 2 {
        return vec![fmin_hz];
    }
    let r = (fmax_hz / fmin_hz).ln();
    (0..points).map(|i| fmin_hz * (r * i as f64 / (points - 1) as f64).exp()).collect()
}

impl Track {
    /// Point receptances `|G(L/2|L/2)|` and `|G(0|0)|` (m/N) at each frequency (Hz, > 0).
    pub fn receptance_slice(&self, frequency_hz: &[f64]) -> ReceptanceSlice {
        let l = self.spacing_m();
        let mut mid = Vec::with_capacity(frequency_hz.len());
        let mut slp = Vec::with_capacity(frequency_hz.len());
        for &f in frequency_hz {
            let table = self.at(f).floquet(0);
            mid.push(table.green(0.5 * l, 0.5 * l).norm());
            slp.push(table.green(0.0, 0.0).norm());
        }
        ReceptanceSlice {
            frequency_hz: frequency_hz.to_vec(),
            receptance_midspan_m_per_n: mid,
            receptance_sleeper_m_per_n: slp,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table1() -> Track {
        Track::new(&Params::default())
    }

    #[test]
    fn free_beam_point_mobility_is_one_minus_i_over_four_m_cb() {
        let t = table1();
        let a = t.at(500.0);
        let cb = a.omega / a.k; // complex bending wave speed
        let want = (C::new(1.0, -1.0)) / (4.0 * 60.0 * cb);
        let got = I * a.omega * a.free_beam(0.0);
        assert!((got - want).norm() / want.norm() < 1e-12);
    }

    #[test]
    fn point_greens_are_the_point_receptances_to_the_bit() {
        let t = table1();
        let l = t.spacing_m();
        for f in [0.4, 30.0, 1110.0, 8000.0, 60_000.0] {
            for offset in [0, 3] {
                let table = t.at(f).floquet(offset);
                let xs: Vec<f64> = (0..13).map(|q| q as f64 * l / 13.0 + if q == 12 { 2.0 * l } else { 0.0 }).collect();
                let got = table.point_greens(xs.iter().copied());
                for (x, g) in xs.iter().zip(got) {
                    let want = table.green(*x, *x);
                    assert_eq!(
                        (g.re.to_bits(), g.im.to_bits()),
                        (want.re.to_bits(), want.im.to_bits()),
                        "f = {f}, x = {x}"
                    );
                }
            }
        }
    }

    /// A far table (the remainder from 32 θ samples, the pole terms at every offset) gives the
    /// receptances of the table that samples the remainder at every offset it holds (256 points for
    /// 67 bays) to round-off of the load point's (at most 1.2e-12 of it here): from the load to 66
    /// bays away, at frequencies in pass and stop bands, on soft and stiff pads. (Pole terms added
    /// only within 16 bays fail it.)
    #[test]
    fn far_tables_give_the_receptances_of_fully_sampled_ones() {
        for pad in [1e9, 1e8, 3e9] {
            let mut p = Params::default();
            p.support.pad_stiffness_n_m = pad;
            let t = Track::new(&p);
            let l = t.spacing_m();
            for f in [20.0, 150.0, 800.0, 1110.0, 3000.0, 8000.0] {
                let at = t.at(f);
                let (full, far) = (at.floquet(67), at.floquet_far(67));
                assert_eq!((full.samples(), far.samples()), (256, 256), "both hold the offsets up to 67");
                let x0 = 0.5 * l;
                let scale = full.green(x0, x0).norm();
                for d in [0.0, 0.25, 1.0, 3.5, 10.0, 30.0, 66.0] {
                    let (a, b) = (full.green(x0 + d * l, x0), far.green(x0 + d * l, x0));
                    assert!((a - b).norm() <= 1e-11 * scale, "pads {pad}, f = {f}, {d} bays: {a} vs {b}");
                }
            }
        }
    }

    #[test]
    fn pinned_pinned_estimate_is_1110_hz_for_table_one() {
        let f = table1().pinned_pinned_estimate_hz();
        assert!((f - 1110.0).abs() < 5.0, "{f}");
    }

    #[test]
    fn propagation_constants_make_the_dispersion_vanish() {
        let t = table1();
        for f in [30.0, 300.0, 1000.0, 1110.0, 3000.0, 8000.0] {
            let a = t.at(f);
            for g in a.propagation_constants() {
                assert!(g.re >= 0.0);
                let d = a.dispersion((-g).exp());
                assert!(d.norm() < 1e-6, "f = {f}: |D| = {}", d.norm());
            }
        }
    }
}
