//! The frequency-domain reference model (Nordborg & Koh 2016, as in paper §3.1; docs/theory.md §6).
//!
//! Linear system, linearised contact stiffness `k_H = 1.5 C_H^{2/3} P^{1/3}`, no speed effects:
//! `F(ω) = R(ω)/(α_r + α_w + 1/k_H)`, hence `S_FF = S_rr/|α_r + α_w + 1/k_H|²`, with
//! `α_w = −1/(M_w ω²) + Σ_r H_r(ω)` the stationary wheel receptance and `S_rr(f) = S_κ(f/v)/v` the
//! roughness PSD after the contact filter. Rail and wheel responses are `|α|² S_FF`, velocities
//! `ω²|α|² S_FF`.
//!
//! The rail receptance α_r is the receptance of the *same causal kernel* the time-domain loop uses
//! (the stationary, v = 0, kernel of [`crate::track::moving`], hold removed), so a time-minus-
//! frequency difference contains no damping-construction artefact. It varies along the bay; two
//! readings are offered (docs/theory.md §6):
//! - reading A ("freq", mechanism (a)): α_r is the bay average of the complex receptance;
//! - reading B ("local", mechanism (b), quasi-static parametric): the force PSD is averaged over
//!   load positions, each with its own α_r(ξ).

use crate::model::Model;
use crate::track::moving::MovingIrfTable;
use num_complex::Complex64;
use std::f64::consts::PI;

/// The contact force and the vibration under the contact of one reading, on the model's frequency
/// grid (PSDs).
#[derive(Clone, Debug, Default)]
pub struct ContactResponse {
    /// Contact force PSD (N²/Hz).
    pub force_psd_n2_per_hz: Vec<f64>,
    /// Rail and wheel velocity PSDs (m²/s²/Hz).
    pub rail_velocity_psd_m2_s2_per_hz: Vec<f64>,
    pub wheel_velocity_psd_m2_s2_per_hz: Vec<f64>,
}

impl ContactResponse {
    fn push(&mut self, force: f64, rail_velocity: f64, wheel_velocity: f64) {
        self.force_psd_n2_per_hz.push(force);
        self.rail_velocity_psd_m2_s2_per_hz.push(rail_velocity);
        self.wheel_velocity_psd_m2_s2_per_hz.push(wheel_velocity);
    }
}

/// Spectra of the frequency-domain model on one frequency grid.
#[derive(Clone, Debug, Default)]
pub struct FrequencyDomainSpectra {
    /// Roughness PSD after the contact filter (m²/Hz).
    pub roughness_psd_m2_per_hz: Vec<f64>,
    /// Reading A, mechanism (a) ([`crate::mechanism::Mechanism::Freq`]).
    pub mean_receptance: ContactResponse,
    /// Reading B, mechanism (b) ([`crate::mechanism::Mechanism::Local`]).
    pub local_receptance: ContactResponse,
}

/// The stationary causal receptances `out[q][i]` of every load position of `stationary` (built with
/// speed 0) at `frequency_hz` (direct transform of the kernel; see
/// [`MovingIrfTable::receptance_on_fft_grid`] for FFT grids).
pub fn local_receptances(stationary: &MovingIrfTable, frequency_hz: &[f64]) -> Vec<Vec<Complex64>> {
    (0..stationary.weights.len()).map(|q| frequency_hz.iter().map(|&f| stationary.receptance(q, f)).collect()).collect()
}

/// Evaluate the frequency-domain model at `frequency_hz` (Hz; values ≤ 0 give zeros), with
/// `local[q][i]` the stationary causal rail receptance of load position q at `frequency_hz[i]`
/// ([`local_receptances`]).
///
pub fn frequency_domain(model: &Model, local: &[Vec<Complex64>], frequency_hz: &[f64]) -> FrequencyDomainSpectra {
    let k_h = model.contact_stiffness_n_per_m();
    let psd = &model.roughness;
    let speed = model.speed_m_s();
    let q_count = local.len();
    let mut out = FrequencyDomainSpectra::default();
    for (i, &f) in frequency_hz.iter().enumerate() {
        let s_rr = match (&psd, f > 0.0) {
            (Some(p), true) => p.frequency_density(f, speed),
            _ => 0.0,
        };
        if f <= 0.0 {
            out.mean_receptance.push(0.0, 0.0, 0.0);
            out.local_receptance.push(0.0, 0.0, 0.0);
            out.roughness_psd_m2_per_hz.push(s_rr);
            continue;
        }
        let omega = 2.0 * PI * f;
        let w2 = omega * omega;
        let alpha_w = model.wheel.point_receptance(omega);
        let alpha_c = Complex64::new(1.0 / k_h, 0.0);
        let at_f: Vec<Complex64> = local.iter().map(|row| row[i]).collect();
        let mean = at_f.iter().sum::<Complex64>() / q_count as f64;
        let sff = s_rr / (mean + alpha_w + alpha_c).norm_sqr();
        out.mean_receptance.push(sff, w2 * mean.norm_sqr() * sff, w2 * alpha_w.norm_sqr() * sff);
        let (mut fl, mut rl, mut wl) = (0.0, 0.0, 0.0);
        for a in &at_f {
            let s = s_rr / (a + alpha_w + alpha_c).norm_sqr();
            fl += s;
            rl += w2 * a.norm_sqr() * s;
            wl += w2 * alpha_w.norm_sqr() * s;
        }
        let n = q_count as f64;
        out.local_receptance.push(fl / n, rl / n, wl / n);
        out.roughness_psd_m2_per_hz.push(s_rr);
    }
    out
}
