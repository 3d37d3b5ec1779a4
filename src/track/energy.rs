//! Energy spectral density of the rail's vertical vibration per unit point force (paper eq. 2):
//! `ESD1(ω; x0) = ∫ |G(x|x0; ω)|² dx` (m³/N²), and its average over load positions in a bay.
//!
//! Closed form per bay (docs/theory.md §1.10). Within bay Δn from the load's, the receptance is a
//! combination of the four partial waves, `G(x|x0) = Σ_q A_q φ_q(s)` with `φ_q(s) = c_j e^{σκ_j s}`
//! (`TrackAtFrequency::partial_coefficients`), and the coefficients are linear in the source's own
//! partial-wave coefficients `σ_p(s0)`: `A_q = Σ_p σ_p T_pq(Δn)`, `T = −K_s M(Δn) + F(Δn)` with `M`
//! the Floquet transforms and `F` the free beam's `a_j^{|Δn|}/c_j` (on `(j+, j−)` for Δn > 0, on
//! `(j−, j+)` for Δn < 0). So `∫_bay |G|² ds = A^H R A` with the 4×4 Gram matrix
//! `R_qq' = ∫_0^L φ̄_q φ_q' ds` in closed form, and the sum over all bays but the load's is
//! `σ^H H σ` with `H = Σ_{Δn≠0} T̄ R Tᵀ`, one matrix per frequency for every load position. The load's
//! own bay has the free beam's kink at s0 and is integrated in two closed-form pieces, `[0, s0]` and
//! `[s0, L]`. The sum runs over the bay offsets that hold all but ~1e-7 of the energy
//! (`ln(1e7)/(2 Re γ_min)` bays each side, at most 20 000).

use super::{log_grid, Track, TrackAtFrequency};
use num_complex::Complex64;

type C = Complex64;
type Mat4 = [[C; 4]; 4];

/// Largest number of bays on each side of the load summed for ESD1.
const MAX_BAYS: usize = 20_000;

/// `∫_a^b e^{βs} ds = e^{βa} (b − a) E(β(b − a))` with `E(z) = (e^z − 1)/z`, by its series for small
/// |z| (where `e^z − 1` would cancel).
fn integral_of_exp(beta: C, a: f64, b: f64) -> C {
    let z = beta * (b - a);
    let e = if z.norm() < 1e-3 { 1.0 + z * (0.5 + z * (1.0 / 6.0 + z / 24.0)) } else { (z.exp() - 1.0) / z };
    (beta * a).exp() * (b - a) * e
}

impl TrackAtFrequency {
    /// Exponents `σκ_j` of the four partial waves `φ_q(s) = c_j e^{σκ_j s}`, in the order of
    /// [`TrackAtFrequency::partial_coefficients`].
    fn partial_exponents(&self) -> [C; 4] {
        [self.kappa[0], -self.kappa[0], self.kappa[1], -self.kappa[1]]
    }

    /// Gram matrix of the partial waves over `[a, b]` ⊂ [0, L]: `R_qq' = ∫_a^b φ̄_q(s) φ_q'(s) ds` (m³/N²).
    fn partial_wave_gram(&self, a: f64, b: f64) -> Mat4 {
        let e = self.partial_exponents();
        let c = [self.c[0], self.c[0], self.c[1], self.c[1]];
        std::array::from_fn(|q| std::array::from_fn(|r| c[q].conj() * c[r] * integral_of_exp(e[q].conj() + e[r], a, b)))
    }

    /// `ESD1(ω; x0)` (m³/N²) for a unit force at each of `x0` (m) (paper eq. 2), sharing one Floquet
    /// table and one sum over the bays (module docs).
    pub fn esd1_many(&self, x0: &[f64]) -> Vec<f64> {
        // Bays on each side until the tail of Σ|G|² is below ~1e-7 of the total (|G|² decays as
        // e^{−2 Re γ n}), at most MAX_BAYS.
        let decay = self.propagation_constants()[0].re.max(1e-12);
        let bays = ((1e7f64).ln() / (2.0 * decay)).ceil().clamp(4.0, MAX_BAYS as f64) as i64;
        let table = self.floquet(bays as usize);
        let l = self.l;
        let r_bay = self.partial_wave_gram(0.0, l);
        // T(Δn) = −K_s M(Δn) + F(Δn): coefficients of the receiver's partial waves per unit source
        // partial-wave coefficient (module docs).
        let transfer = |dn: i64| -> Mat4 {
            let mut t: Mat4 =
                std::array::from_fn(|p| std::array::from_fn(|q| -self.ks * table.transform(4 * p + q, dn)));
            if dn != 0 {
                for j in 0..2 {
                    let free = self.a[j].powi(dn.unsigned_abs() as i32) / self.c[j];
                    if dn > 0 {
                        t[2 * j][2 * j + 1] += free;
                    } else {
                        t[2 * j + 1][2 * j] += free;
                    }
                }
            }
            t
        };
        // H = Σ_{Δn≠0} T̄ R Tᵀ: H_pp' = Σ_q T̄_pq Σ_q' R_qq' T_p'q'.
        let mut h: Mat4 = [[C::new(0.0, 0.0); 4]; 4];
        for dn in (-bays..=bays).filter(|&d| d != 0) {
            let t = transfer(dn);
            let rt: Mat4 =
                std::array::from_fn(|q| std::array::from_fn(|p2| (0..4).map(|r| r_bay[q][r] * t[p2][r]).sum()));
            for (p, hp) in h.iter_mut().enumerate() {
                for (p2, hpp) in hp.iter_mut().enumerate() {
                    *hpp += (0..4).map(|q| t[p][q].conj() * rt[q][p2]).sum::<C>();
                }
            }
        }
        let t0 = transfer(0);
        let quadratic = |m: &Mat4, u: &[C; 4], v: &[C; 4]| -> f64 {
            (0..4).map(|q| u[q].conj() * (0..4).map(|r| m[q][r] * v[r]).sum::<C>()).sum::<C>().re
        };
        x0.iter()
            .map(|&x0| {
                let (_, s0) = table.split(x0);
                let src = self.partial_coefficients(s0);
                let far = quadratic(&h, &src, &src);
                // The load's bay: A = σᵀT(0) plus the free beam, `c_j e^{−κ_j |s − s0|}`, which is
                // the wave (j+) times e^{−κ_j s0} left of the load and (j−) times e^{κ_j s0} right of it.
                let base: [C; 4] = std::array::from_fn(|q| (0..4).map(|p| src[p] * t0[p][q]).sum());
                let (mut left, mut right) = (base, base);
                for j in 0..2 {
                    left[2 * j] += (-self.kappa[j] * s0).exp();
                    right[2 * j + 1] += (self.kappa[j] * s0).exp();
                }
                let near = quadratic(&self.partial_wave_gram(0.0, s0), &left, &left)
                    + quadratic(&self.partial_wave_gram(s0, l), &right, &right);
                far + near
            })
            .collect()
    }

    /// `ESD1(ω; x0)` (m³/N²) for a unit force at x0 (m) (paper eq. 2).
    pub fn esd1(&self, x0: f64) -> f64 {
        self.esd1_many(&[x0])[0]
    }
}

impl Track {
    /// `ESD1` averaged over `positions` equally spaced load positions in a bay (m³/N²). docs/theory.md §7:
    /// it varies by ~15 dB along the bay near f_pp, so use at least 8 positions.
    pub fn esd1_mean(&self, frequency_hz: f64, positions: usize) -> f64 {
        let l = self.spacing_m();
        let x0: Vec<f64> = (0..positions).map(|q| q as f64 * l / positions as f64).collect();
        self.at(frequency_hz).esd1_many(&x0).iter().sum::<f64>() / positions as f64
    }
}

/// Bay-averaged ESD1 (8 load positions) on a log grid of 480 points from 10 Hz to `fmax_hz` (steps of
/// (fmax/10 Hz)^(1/479): 1.34 % for the workspace's 6 kHz) refined around the pinned–pinned peaks n² f_pp, and its values at any frequency by linear
/// interpolation of log ESD1 in log f (constant below 10 Hz, log–log extrapolation above the grid);
/// `tests/fast/pipeline.rs` checks the interpolation against direct evaluation (≤ 0.1 dB).
#[derive(Clone, Debug, PartialEq)]
pub struct Esd1Table {
    pub track: Track,
    pub frequency_hz: Vec<f64>,
    pub esd1_m3_per_n2: Vec<f64>,
}

impl Esd1Table {
    pub fn build(track: &Track, fmax_hz: f64) -> Esd1Table {
        let mut f = log_grid(10.0, fmax_hz.max(20.0), 480);
        // ESD1 peaks sharply at the pinned–pinned frequencies n² f_pp: 160 more points across
        // 0.85–1.2 of each below fmax.
        let fpp = track.pinned_pinned_estimate_hz();
        for n in 1..=3 {
            let centre = (n * n) as f64 * fpp;
            if 0.9 * centre < fmax_hz {
                f.extend(log_grid(0.85 * centre, (1.2 * centre).min(fmax_hz), 160));
            }
        }
        f.sort_by(f64::total_cmp);
        // Points within rounding of each other (a refinement range ending at fmax) would make the
        // interpolation divide 0/0: keep one of each cluster.
        f.dedup_by(|b, a| (*b - *a).abs() <= 1e-9 * a.abs());
        // Frequencies are independent: split over the threads, in order (the same table for any number).
        let v = crate::parallel::map(f.len(), &|i| track.esd1_mean(f[i], 8));
        Esd1Table { track: track.clone(), frequency_hz: f, esd1_m3_per_n2: v }
    }

    /// The upper frequency of the table (Hz).
    pub fn max_frequency_hz(&self) -> f64 {
        *self.frequency_hz.last().unwrap_or(&0.0)
    }

    /// ESD1 at `f` (Hz) by log–log interpolation (extrapolation beyond the last point).
    pub fn at(&self, f: f64) -> f64 {
        let g = &self.frequency_hz;
        let v = &self.esd1_m3_per_n2;
        if f <= g[0] || g.len() < 2 {
            return v[0];
        }
        let i = g.partition_point(|&x| x <= f).min(g.len() - 1).max(1);
        let t = (f.ln() - g[i - 1].ln()) / (g[i].ln() - g[i - 1].ln());
        (v[i - 1].ln() * (1.0 - t) + v[i].ln() * t).exp()
    }
}
