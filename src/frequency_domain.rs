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

/// Spectra of the frequency-domain model on one frequency grid (PSDs, unit²/Hz).
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct FrequencyDomainSpectra {
    pub roughness_psd_m2_per_hz: Vec<f64>,
    /// Reading A, mechanism (a).
    pub force_psd_freq_n2_per_hz: Vec<f64>,
    pub rail_velocity_psd_freq_m2_s2_per_hz: Vec<f64>,
    pub wheel_velocity_psd_freq_m2_s2_per_hz: Vec<f64>,
    /// Reading B, mechanism (b).
    pub force_psd_local_n2_per_hz: Vec<f64>,
    pub rail_velocity_psd_local_m2_s2_per_hz: Vec<f64>,
    pub wheel_velocity_psd_local_m2_s2_per_hz: Vec<f64>,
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
            for v in [
                &mut out.force_psd_freq_n2_per_hz,
                &mut out.rail_velocity_psd_freq_m2_s2_per_hz,
                &mut out.wheel_velocity_psd_freq_m2_s2_per_hz,
                &mut out.force_psd_local_n2_per_hz,
                &mut out.rail_velocity_psd_local_m2_s2_per_hz,
                &mut out.wheel_velocity_psd_local_m2_s2_per_hz,
            ] {
                v.push(0.0);
            }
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
        out.force_psd_freq_n2_per_hz.push(sff);
        out.rail_velocity_psd_freq_m2_s2_per_hz.push(w2 * mean.norm_sqr() * sff);
        out.wheel_velocity_psd_freq_m2_s2_per_hz.push(w2 * alpha_w.norm_sqr() * sff);
        let (mut fl, mut rl, mut wl) = (0.0, 0.0, 0.0);
        for a in &at_f {
            let s = s_rr / (a + alpha_w + alpha_c).norm_sqr();
            fl += s;
            rl += w2 * a.norm_sqr() * s;
            wl += w2 * alpha_w.norm_sqr() * s;
        }
        let n = q_count as f64;
        out.force_psd_local_n2_per_hz.push(fl / n);
        out.rail_velocity_psd_local_m2_s2_per_hz.push(rl / n);
        out.wheel_velocity_psd_local_m2_s2_per_hz.push(wl / n);
        out.roughness_psd_m2_per_hz.push(s_rr);
    }
    out
}
