//! Energy spectral density of the rail's vertical vibration per unit point force (paper eq. 2):
//! `ESD1(ω; x0) = ∫ |G(x|x0; ω)|² dx` (m³/N²), and its average over load positions in a bay.
//!
//! The integral is a sum over bays of 16-point Gauss–Legendre rules (the integrand within a bay is a
//! smooth combination of `e^{±κ s}`; the 16-point rule is exact to ~1e-12 up to well above 10 kHz),
//! over the bay offsets that hold all but ~1e-7 of the energy (`ln(1e7)/(2 Re γ_min)` bays each
//! side, at most 20 000).

use super::{log_grid, Track, TrackAtFrequency};
use num_complex::Complex64;

/// Largest number of bays on each side of the load summed for ESD1.
const MAX_BAYS: usize = 20_000;

impl TrackAtFrequency {
    /// `ESD1(ω; x0)` (m³/N²) for a unit force at each of `x0` (m) (paper eq. 2), sharing one Floquet
    /// table and the quadrature nodes.
    pub fn esd1_many(&self, x0: &[f64]) -> Vec<f64> {
        // Bays on each side until the tail of Σ|G|² is below ~1e-7 of the total (|G|² decays as
        // e^{−2 Re γ n}), at most MAX_BAYS.
        let decay = self.propagation_constants()[0].re.max(1e-12);
        let bays = ((1e7f64).ln() / (2.0 * decay)).ceil().clamp(4.0, MAX_BAYS as f64) as usize;
        let table = self.floquet(bays);
        let half = bays as i64;
        let (gx, gw) = crate::numerics::gauss_legendre(16);
        let l = self.l;
        let nodes: Vec<f64> = gx.iter().map(|t| 0.5 * l * (t + 1.0)).collect();
        let rcv: Vec<[Complex64; 4]> = nodes.iter().map(|&s| self.partial_coefficients(s)).collect();
        x0.iter()
            .map(|&x0| {
                let (_, s0) = table.split(x0);
                let src = self.partial_coefficients(s0);
                let w = table.folded_source(&src, -half, half);
                // Free beam G∞(x − x0) = Σ_j c_j e^{−κ_j |x − x0|} by bay recurrence: for a node at s in
                // bay n0 + dn, |x − x0| = |dn| L ± (s − s0) once dn ≠ 0.
                let right: Vec<[Complex64; 2]> =
                    nodes.iter().map(|&s| [0, 1].map(|j| self.c[j] * (-self.kappa[j] * (s - s0)).exp())).collect();
                let left: Vec<[Complex64; 2]> =
                    nodes.iter().map(|&s| [0, 1].map(|j| self.c[j] * (self.kappa[j] * (s - s0)).exp())).collect();
                let mut total = 0.0;
                for (k, wq) in w.iter().enumerate() {
                    let dn = k as i64 - half;
                    let pow = [0, 1].map(|j| self.a[j].powi(dn.unsigned_abs() as i32));
                    let mut bay = 0.0;
                    for (i, (r, &wt)) in rcv.iter().zip(&gw).enumerate() {
                        let free = match dn.cmp(&0) {
                            std::cmp::Ordering::Equal => self.free_beam(nodes[i] - s0),
                            std::cmp::Ordering::Greater => right[i][0] * pow[0] + right[i][1] * pow[1],
                            std::cmp::Ordering::Less => left[i][0] * pow[0] + left[i][1] * pow[1],
                        };
                        let corr: Complex64 = (0..4).map(|q| r[q] * wq[q]).sum();
                        bay += wt * (free - self.ks * corr).norm_sqr();
                    }
                    total += 0.5 * l * bay;
                }
                total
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
        let v = f.iter().map(|&f| track.esd1_mean(f, 8)).collect();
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
