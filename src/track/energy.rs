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
//! `[s0, L]`. Beyond the load's bay only the two Floquet waves of each side remain (the free beam's
//! own wave cancels), so in the regular case `H` is a pair of geometric series over all bays in
//! closed form; where the Floquet poles nearly coincide it is summed bay by bay over the offsets
//! that hold all but ~1e-12 of the energy (`ln(1e12)/(2 Re γ_min)` bays each side, at most 20 000).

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

/// `h += w · A̅ R Bᵀ`: `h_pp' += w Σ_q Ā_pq Σ_q' R_qq' B_p'q'`.
fn add_hermitian_form(h: &mut Mat4, w: C, a: &Mat4, r: &Mat4, b: &Mat4) {
    let rb: Mat4 = std::array::from_fn(|q| std::array::from_fn(|p2| (0..4).map(|q2| r[q][q2] * b[p2][q2]).sum()));
    for (p, hp) in h.iter_mut().enumerate() {
        for (p2, hpp) in hp.iter_mut().enumerate() {
            *hpp += w * (0..4).map(|q| a[p][q].conj() * rb[q][p2]).sum::<C>();
        }
    }
}

/// The rail's vibration energies for a unit point force at one position and frequency
/// ([`TrackAtFrequency::energies_many`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Energies {
    /// `ESD1 = ∫ |G(x|x0)|² dx` (m³/N², paper eq. 2).
    pub esd1_m3_per_n2: f64,
    /// `Σ_n |G(nL|x0)|²` (m²/N²): the rail's squared displacement above every support.
    pub support_sum_m2_per_n2: f64,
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

    /// `ESD1(ω; x0)` (m³/N²) for a unit force at each of `x0` (m) (paper eq. 2), sharing one sum over
    /// the bays (module docs).
    pub fn esd1_many(&self, x0: &[f64]) -> Vec<f64> {
        self.energies_many(x0).into_iter().map(|e| e.esd1_m3_per_n2).collect()
    }

    /// ESD1 and the rail's mean-square displacement summed over the supports, `Σ_n |G(nL|x0)|²`
    /// (m²/N², docs/theory.md §7.4), for a unit force at each of `x0` (m). The support sum is the same
    /// Hermitian form as ESD1 with the bay's Gram matrix replaced by the rank-one `φ̄_q(0) φ_q'(0)`
    /// of the partial waves at the bay's support (s = 0).
    pub fn energies_many(&self, x0: &[f64]) -> Vec<Energies> {
        let l = self.l;
        let c = [self.c[0], self.c[0], self.c[1], self.c[1]];
        let r_bay = self.partial_wave_gram(0.0, l);
        let r_support: Mat4 = std::array::from_fn(|q| std::array::from_fn(|r| c[q].conj() * c[r]));
        let grams = [r_bay, r_support];
        let (h, t0) = self.floquet_wave_sums(&grams).unwrap_or_else(|| self.bay_sums(&grams));
        let quadratic = |m: &Mat4, u: &[C; 4], v: &[C; 4]| -> f64 {
            (0..4).map(|q| u[q].conj() * (0..4).map(|r| m[q][r] * v[r]).sum::<C>()).sum::<C>().re
        };
        x0.iter()
            .map(|&x0| {
                let (_, s0) = super::split_position(x0, l);
                let src = self.partial_coefficients(s0);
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
                // The load's bay's own support is at s = 0, left of (or at) the load.
                let own_support: C = (0..4).map(|q| left[q] * c[q]).sum();
                Energies {
                    esd1_m3_per_n2: quadratic(&h[0], &src, &src) + near,
                    support_sum_m2_per_n2: quadratic(&h[1], &src, &src) + own_support.norm_sqr(),
                }
            })
            .collect()
    }

    /// `(H, T(0))` in the regular case (the Floquet poles well separated, [`Self::floquet_poles`]):
    /// beyond the load's bay `T(Δn)` holds only the two Floquet waves of each side (the free beam's
    /// own wave cancels between `−K_s M` and `F`), `T(Δn) = Σ_w τ_w ρ_w^{|Δn|}` with `ρ_w = e^{−γ_w}`,
    /// so `H = Σ_side Σ_{w,w'} τ̄_w R τ_w'ᵀ x/(1 − x)`, `x = ρ̄_w ρ_w'`: the geometric series over all
    /// bays in closed form (docs/theory.md §1.10). Right of the load (Δn ≥ 1) the poles inside the unit
    /// circle give `τ_w = −K_s r_w/ρ_w`; left of it the poles `1/ρ_w` give `τ_w = K_s r_w ρ_w`; the
    /// residues `r_w = Φ_p Ψ_q / D'` at the pole. `T(0)` from a Floquet table of offset 0.
    fn floquet_wave_sums<const G: usize>(&self, grams: &[Mat4; G]) -> Option<([Mat4; G], Mat4)> {
        let poles = self.floquet_poles()?;
        let gamma = self.propagation_constants();
        let table = self.floquet(0);
        let t0: Mat4 = std::array::from_fn(|p| std::array::from_fn(|q| -self.ks * table.transform(4 * p + q, 0)));
        let mut hs = [[[C::new(0.0, 0.0); 4]; 4]; G];
        for side in 0..2 {
            // Pole of wave w on this side: poles[2w] = ρ_w inside (right), poles[2w + 1] = 1/ρ_w (left).
            let amplitudes: [Mat4; 2] = std::array::from_fn(|w| {
                let zp = poles[2 * w + side];
                let rho = poles[2 * w];
                let dp = self.dispersion_derivative(zp);
                let factor = if side == 0 { -self.ks / rho } else { self.ks * rho };
                std::array::from_fn(|p| {
                    std::array::from_fn(|q| factor * self.source_function(p, zp) * self.receiver_function(q, zp) / dp)
                })
            });
            for w in 0..2 {
                for w2 in 0..2 {
                    // Σ_{n≥1} x^n = x/(1 − x), x = ρ̄_w ρ_w' = e^{z}, z = −(γ̄_w + γ_w'); 1 − x = −expm1(z).
                    let z = -(gamma[w].conj() + gamma[w2]);
                    let series = z.exp() / -crate::numerics::expm1(z);
                    let (a, b) = (&amplitudes[w], &amplitudes[w2]);
                    for (h, r_bay) in hs.iter_mut().zip(grams) {
                        add_hermitian_form(h, series, a, r_bay, b);
                    }
                }
            }
        }
        Some((hs, t0))
    }

    /// `(H, T(0))` when the Floquet poles nearly coincide: `H = Σ_{Δn≠0} T̄ R Tᵀ` summed bay by bay
    /// from a Floquet table, over the bays that hold all but ~1e-12 of the energy (|G|² decays as
    /// `e^{−2 Re γ n}`), at most `MAX_BAYS` each side.
    fn bay_sums<const G: usize>(&self, grams: &[Mat4; G]) -> ([Mat4; G], Mat4) {
        let decay = self.propagation_constants()[0].re.max(1e-12);
        let bays = ((1e12f64).ln() / (2.0 * decay)).ceil().clamp(4.0, MAX_BAYS as f64) as i64;
        let table = self.floquet(bays as usize);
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
        let mut hs = [[[C::new(0.0, 0.0); 4]; 4]; G];
        for dn in (-bays..=bays).filter(|&d| d != 0) {
            let t = transfer(dn);
            for (h, r_bay) in hs.iter_mut().zip(grams) {
                add_hermitian_form(h, C::from(1.0), &t, r_bay, &t);
            }
        }
        (hs, transfer(0))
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
        self.energies_mean(frequency_hz, positions).esd1_m3_per_n2
    }

    /// ESD1 and the support sum ([`Energies`]) averaged over `positions` equally spaced load
    /// positions in a bay.
    pub fn energies_mean(&self, frequency_hz: f64, positions: usize) -> Energies {
        let l = self.spacing_m();
        let x0: Vec<f64> = (0..positions).map(|q| q as f64 * l / positions as f64).collect();
        let e = self.at(frequency_hz).energies_many(&x0);
        let n = positions as f64;
        Energies {
            esd1_m3_per_n2: e.iter().map(|e| e.esd1_m3_per_n2).sum::<f64>() / n,
            support_sum_m2_per_n2: e.iter().map(|e| e.support_sum_m2_per_n2).sum::<f64>() / n,
        }
    }
}

/// Bay-averaged ESD1 and support sum (8 load positions) on a log grid of 480 points from 10 Hz to
/// `fmax_hz` (steps of (fmax/10 Hz)^(1/479): 1.34 % for the workspace's 6 kHz) refined around the
/// pinned–pinned peaks n² f_pp, and their values at any frequency by linear interpolation of the
/// logarithm in log f (constant below 10 Hz, log–log extrapolation above the grid);
/// `tests/fast/pipeline.rs` checks the interpolation against direct evaluation (≤ 0.1 dB).
#[derive(Clone, Debug, PartialEq)]
pub struct Esd1Table {
    pub track: Track,
    pub frequency_hz: Vec<f64>,
    pub esd1_m3_per_n2: Vec<f64>,
    /// Bay-averaged `Σ_n |G(nL|x0)|²` (m²/N²) on `frequency_hz` ([`Energies`]).
    pub support_sum_m2_per_n2: Vec<f64>,
}

impl Esd1Table {
    pub fn build(track: &Track, fmax_hz: f64) -> Esd1Table {
        let f = Self::frequencies(track, fmax_hz);
        // Frequencies are independent: split over the threads, in order (the same table for any number).
        let e = crate::parallel::map(f.len(), &|i| track.energies_mean(f[i], 8));
        Self::from_energies(track, f, &e)
    }

    /// The table's frequencies (Hz) for `track` up to `fmax_hz` (see the type's docs).
    pub fn frequencies(track: &Track, fmax_hz: f64) -> Vec<f64> {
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
        f
    }

    fn from_energies(track: &Track, frequency_hz: Vec<f64>, e: &[Energies]) -> Esd1Table {
        Esd1Table {
            track: track.clone(),
            frequency_hz,
            esd1_m3_per_n2: e.iter().map(|e| e.esd1_m3_per_n2).collect(),
            support_sum_m2_per_n2: e.iter().map(|e| e.support_sum_m2_per_n2).collect(),
        }
    }

    /// The part of the table of `track` up to `fmax_hz` made of its frequencies `first`, `first +
    /// stride`, … (interleaved, as the threads of [`Esd1Table::build`] share them: the cost falls with
    /// frequency), for [`Esd1Table::from_parts`] on another Worker.
    pub fn build_part(track: &Track, fmax_hz: f64, first: usize, stride: usize) -> Esd1Part {
        let f = Self::frequencies(track, fmax_hz);
        let stride = stride.max(1);
        Esd1Part {
            first,
            stride,
            energies: (first..f.len()).step_by(stride).map(|i| track.energies_mean(f[i], 8)).collect(),
        }
    }

    /// The table of `track` up to `fmax_hz` put together from `parts` ([`Esd1Table::build_part`])
    /// that cover its frequencies once each: the same numbers as [`Esd1Table::build`], each
    /// frequency's computed alone.
    ///
    /// # Errors
    /// [`crate::Error::Setup`] if the parts miss a frequency, give one twice, or reach beyond the grid.
    pub fn from_parts(track: &Track, fmax_hz: f64, parts: &[Esd1Part]) -> Result<Esd1Table, crate::Error> {
        let f = Self::frequencies(track, fmax_hz);
        let mut e: Vec<Option<Energies>> = vec![None; f.len()];
        for part in parts {
            for (k, x) in part.energies.iter().enumerate() {
                let i = part.first + k * part.stride;
                let slot = e.get_mut(i).ok_or_else(|| {
                    crate::Error::Setup(format!("an ESD1 part reaches beyond the table's {} frequencies", f.len()))
                })?;
                if slot.replace(*x).is_some() {
                    return Err(crate::Error::Setup(format!("ESD1 parts give frequency {i} twice")));
                }
            }
        }
        let e: Vec<Energies> = e
            .into_iter()
            .enumerate()
            .map(|(i, x)| x.ok_or_else(|| crate::Error::Setup(format!("the ESD1 parts miss frequency {i}"))))
            .collect::<Result<_, _>>()?;
        Ok(Self::from_energies(track, f, &e))
    }

    /// The upper frequency of the table (Hz).
    pub fn max_frequency_hz(&self) -> f64 {
        *self.frequency_hz.last().unwrap_or(&0.0)
    }

    /// ESD1 at `f` (Hz) by log–log interpolation (extrapolation beyond the last point).
    pub fn at(&self, f: f64) -> f64 {
        log_log_interpolate(&self.frequency_hz, &self.esd1_m3_per_n2, f)
    }

    /// The sleepers' squared displacement summed over all supports per unit force squared,
    /// `|T_s(f)|² Σ_n |G(nL|x0)|²` (m²/N², bay-averaged; docs/theory.md §7.4): the support sum by
    /// log–log interpolation, the sleeper transfer `T_s` exact at `f` (Hz).
    pub fn sleeper_displacement_at(&self, f: f64) -> f64 {
        let t = self.track.sleeper_transfer(f.max(f64::MIN_POSITIVE));
        t.norm_sqr() * log_log_interpolate(&self.frequency_hz, &self.support_sum_m2_per_n2, f)
    }
}

/// What the frequencies `first`, `first + stride`, … of an ESD1 table contribute to it
/// ([`Esd1Table::build_part`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Esd1Part {
    pub first: usize,
    pub stride: usize,
    energies: Vec<Energies>,
}

impl Esd1Part {
    /// `[first, stride, (ESD1, support sum) per frequency…]`.
    pub fn to_flat(&self) -> Vec<f64> {
        let mut out = Vec::with_capacity(2 + 2 * self.energies.len());
        out.extend([self.first as f64, self.stride as f64]);
        for e in &self.energies {
            out.extend([e.esd1_m3_per_n2, e.support_sum_m2_per_n2]);
        }
        out
    }

    /// The inverse of [`Self::to_flat`].
    ///
    /// # Errors
    /// [`crate::Error::Setup`] if the numbers are not the flat form of a part.
    pub fn from_flat(v: &[f64]) -> Result<Esd1Part, crate::Error> {
        let bad = || crate::Error::Setup(format!("not an ESD1 part ({} numbers)", v.len()));
        let [first, stride] = super::moving::flat_header(v).ok_or_else(bad)?;
        if stride == 0 || !v.len().is_multiple_of(2) {
            return Err(bad());
        }
        let energies =
            v[2..].chunks_exact(2).map(|c| Energies { esd1_m3_per_n2: c[0], support_sum_m2_per_n2: c[1] }).collect();
        Ok(Esd1Part { first, stride, energies })
    }
}

/// `v(f)` from samples `v` on the increasing grid `g` (Hz) by linear interpolation of ln v in ln f:
/// `v[0]` at and below the first point, extrapolated beyond the last.
fn log_log_interpolate(g: &[f64], v: &[f64], f: f64) -> f64 {
    if f <= g[0] || g.len() < 2 {
        return v[0];
    }
    let i = g.partition_point(|&x| x <= f).min(g.len() - 1).max(1);
    let t = (f.ln() - g[i - 1].ln()) / (g[i].ln() - g[i - 1].ln());
    (v[i - 1].ln() * (1.0 - t) + v[i].ln() * t).exp()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Params;

    /// The table put together from interleaved parts, in any order, is the table built whole,
    /// number for number; parts that miss a frequency, give one twice or reach beyond the grid are
    /// refused, and a part survives its flat form.
    #[test]
    fn an_esd1_table_from_parts_is_the_table_built_whole() {
        let track = Track::new(&Params::default());
        let fmax = 2_000.0;
        let whole = Esd1Table::build(&track, fmax);
        let parts: Vec<Esd1Part> = [2, 0, 1].map(|first| Esd1Table::build_part(&track, fmax, first, 3)).to_vec();
        for p in &parts {
            assert_eq!(&Esd1Part::from_flat(&p.to_flat()).unwrap(), p);
        }
        assert_eq!(Esd1Table::from_parts(&track, fmax, &parts).unwrap(), whole);
        let err = |parts: &[Esd1Part]| Esd1Table::from_parts(&track, fmax, parts).unwrap_err().to_string();
        assert!(err(&parts[..2]).contains("miss frequency 1"), "{}", err(&parts[..2]));
        assert!(err(&[parts[0].clone(), parts[1].clone(), parts[2].clone(), parts[0].clone()]).contains("twice"));
        let n = Esd1Table::frequencies(&track, fmax).len();
        let beyond = Esd1Part::from_flat(&[n as f64 - 1.0, 1.0, 1.0, 1.0, 2.0, 2.0]).unwrap();
        assert!(err(&[beyond]).contains("beyond"));
        assert!(Esd1Part::from_flat(&[0.0, 0.0]).is_err(), "a stride of 0");
        assert!(Esd1Part::from_flat(&[0.0, 1.0, 1.0]).is_err(), "half a frequency");
    }

    /// The bay-by-bay sum (used where the Floquet poles nearly coincide) and the closed-form
    /// geometric series agree where both apply: H and T(0) within 1e-9 of H's largest entry, on
    /// Table 1 and soft pads, from 20 Hz to 8 kHz.
    #[test]
    fn bay_sums_equal_the_floquet_wave_series() {
        for pad in [1e9, 1e8] {
            let mut p = Params::default();
            p.support.pad_stiffness_n_m = pad;
            let track = Track::new(&p);
            for f in [20.0, 150.0, 800.0, 1110.0, 3000.0, 8000.0] {
                let at = track.at(f);
                let r = [at.partial_wave_gram(0.0, at.l)];
                let (h1, t1) = at.floquet_wave_sums(&r).expect("regular poles");
                let (h2, t2) = at.bay_sums(&r);
                let (h1, h2) = (h1[0], h2[0]);
                let scale = h1.iter().flatten().fold(0.0f64, |m, x| m.max(x.norm()));
                let tscale = t1.iter().flatten().fold(0.0f64, |m, x| m.max(x.norm()));
                for (a, b) in h1.iter().flatten().zip(h2.iter().flatten()) {
                    assert!((a - b).norm() <= 1e-9 * scale, "H at {f} Hz, pads {pad}: {a} vs {b}");
                }
                for (a, b) in t1.iter().flatten().zip(t2.iter().flatten()) {
                    assert!((a - b).norm() <= 1e-9 * tscale, "T(0) at {f} Hz, pads {pad}: {a} vs {b}");
                }
            }
        }
    }
}
