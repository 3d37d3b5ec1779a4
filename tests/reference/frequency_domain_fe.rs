#![cfg(not(target_arch = "wasm32"))]
//! The frequency-domain model (a) of `rollnoise::pipeline::simulate` (`force_level_third_octave_freq_db`;
//! `src/frequency_domain.rs`, reading A: `F = R/(α_r + α_w + 1/k_H)` with α_r the bay-averaged causal
//! receptance of the stationary kernel) against the same formula with α_r from an independent finite
//! track.
//!
//! # Reference
//! - α_r: the complex point receptance of the finite-element track of `tests/common` (400 bays, 16
//!   Hermite elements per bay, absorbing end zones; the same model `tests/reference/track_brute_force.rs` checks
//!   against the Floquet receptance to ≤ 0.005 dB), with the viscous laws `K(1 + iη f/f_ref)`,
//!   averaged over the 16 element nodes of the centre bay (trapezoidal rule on the periodic
//!   position dependence; the 8-node average is printed alongside to show that the quadrature is
//!   converged).
//! - α_w, k_H and the roughness PSD `S_rr(f) = S_κ(f/v)/v`: the crate's definitions of the wheel
//!   (`wheel::point_receptance` with `simulation::wheel_modes`), of the Hertz law
//!   (`HertzContact::linear_stiffness` at the preload) and of the roughness spectrum, shared on
//!   purpose: what is tested is α_r (the stationary causal kernel: its length, time step, hold
//!   removal, transform) and the band integration of the model's PSD.
//! - Band levels: the reference PSD on the report's own Welch frequency grid, banded with the crate's
//!   `spectrum::band_mean_squares` (the band definition), so that both sides integrate the same bins.
//!
//! Tolerance: 0.2 dB in every third-octave band 50 Hz–5 kHz, at 300 km/h (Table 1), 80, 140 and
//! 350 km/h, and at 0.65 and 0.8 m sleeper spacing (300 km/h); viscous damping, elastic wheel (and
//! the rigid wheel at 300 km/h). `simulation.duration_s = 0.2` (model (a) does not depend on the
//! run). Measured: ≤ 0.033 dB everywhere except 0.8 m (0.060 dB at 630 Hz, from the 0.1 s IRF of the
//! automatic grid; 0.2 s: ≤ 0.02 dB). The residual that grows towards 5 kHz (0.02–0.03 dB) is the
//! stationary kernel's sampling (17.8–20.7 kHz here): it is smaller where the time grid is finer, and
//! at 300 km/h with `steps_per_bay` = 256 (35.6 kHz) every band is within 0.003 dB.

use crate::common::*;
use rollnoise::mechanism::Mechanism;
use rollnoise::model::Model;
use rollnoise::params::{DampingModel, Params};
use rollnoise::pipeline::simulate;
use rollnoise::spectrum::{band_mean_squares, level_db, third_octave_bands, Quantity};
use rollnoise::wheel::point_receptance;
use rollnoise::workspace::Workspace;
use std::f64::consts::PI;
use std::time::Instant;

/// The finite track used as the reference (as in `tests/reference/track_brute_force.rs`).
const FE: FiniteTrack = FiniteTrack { bays: 400, elements_per_bay: 16, absorb_bays: 40, absorb_loss: 1.0 };

/// Band-level tolerance (dB).
const TOLERANCE_DB: f64 = 0.2;

/// Lowest and highest compared bands (nominal Hz).
const LOWEST_BAND_HZ: f64 = 50.0;
const HIGHEST_BAND_HZ: f64 = 5000.0;

/// Viscous Table 1 at `speed_kmh` and sleeper spacing `spacing_m`, elastic or rigid wheel, 0.2 s.
fn case_params(speed_kmh: f64, spacing_m: f64, rigid_wheel: bool) -> Params {
    let mut p = Params::default();
    p.damping.model = DampingModel::Viscous;
    p.speed_m_s = speed_kmh / 3.6;
    p.support.spacing_m = spacing_m;
    p.wheel.rigid = rigid_wheel;
    p.simulation.duration_s = 0.2;
    p.validate().expect("test parameters are valid");
    p
}

/// Load positions per bay of the reference's bay average (the element nodes of a bay).
const POSITIONS: usize = 16;

/// The complex point receptances (m/N) of `track` at `frequency_hz` at [`POSITIONS`] equally spaced
/// points of bay 0, from one factorisation.
fn fe_point_receptances(track: &FiniteTrack, p: &Params, frequency_hz: f64) -> Vec<C> {
    assert!(track.elements_per_bay.is_multiple_of(POSITIONS));
    let l = p.support.spacing_m;
    let xs: Vec<f64> = (0..POSITIONS).map(|q| q as f64 * l / POSITIONS as f64).collect();
    let u = track.receptances(p, frequency_hz, &xs, &xs);
    (0..POSITIONS).map(|q| u[q][q]).collect()
}

/// Bay averages of point receptances at equally spaced positions: all of them, and every second one.
fn bay_means(g: &[C]) -> (C, C) {
    let all = g.iter().sum::<C>() / g.len() as f64;
    let half = g.iter().step_by(2).sum::<C>() / g.len().div_ceil(2) as f64;
    (all, half)
}

/// Model (a)'s force PSD (N²/Hz) with rail receptance `alpha_r` at `frequency_hz`.
fn model_a_force_psd(p: &Params, frequency_hz: f64, alpha_r: C) -> f64 {
    let k_h = Model::new(p).unwrap().contact.linear_stiffness(p.wheel.preload_n);
    let s_rr = Model::new(p).unwrap().roughness.expect("rough rail").frequency_density(frequency_hz, p.speed_m_s);
    let alpha_w = point_receptance(p.wheel.mass_kg, &rollnoise::wheel::Wheel::new(p).modes, 2.0 * PI * frequency_hz);
    s_rr / (alpha_r + alpha_w + 1.0 / k_h).norm_sqr()
}

/// One compared band: nominal centre (Hz), rollnoise and reference levels (dB re 1 N), and the
/// reference level with the 8-position bay average.
struct BandRow {
    nominal_hz: f64,
    rollnoise_db: f64,
    fe_db: f64,
    fe8_db: f64,
}

/// Run `simulate` for `p`, build the reference band levels on its Welch grid, print the table and
/// return the rows 50 Hz–5 kHz.
fn compare_model_a(label: &str, p: &Params) -> Vec<BandRow> {
    let t = Instant::now();
    let (report, _) = simulate(p, &mut Workspace::new(), &mut |_, _| true).unwrap();
    let t_sim = t.elapsed().as_secs_f64();
    let bands = third_octave_bands(25.0, 5000.0).unwrap();
    assert_eq!(bands.len(), report.mechanism(Mechanism::Freq).force_level_third_octave_db.0.len());
    let freqs = &report.frequency_hz;
    let df = freqs[1] - freqs[0];
    // Bins whose cells can reach a compared band; the rest contribute to no compared band.
    let lo = bands.iter().find(|b| b.nominal >= LOWEST_BAND_HZ).unwrap().lower - df;
    let hi = bands.last().unwrap().upper + df;
    let t = Instant::now();
    let (mut psd16, mut psd8) = (vec![0.0; freqs.len()], vec![0.0; freqs.len()]);
    for (i, &f) in freqs.iter().enumerate() {
        if f < lo || f > hi || f <= 0.0 {
            continue;
        }
        let (a16, a8) = bay_means(&fe_point_receptances(&FE, p, f));
        psd16[i] = model_a_force_psd(p, f, a16);
        psd8[i] = model_a_force_psd(p, f, a8);
    }
    let t_fe = t.elapsed().as_secs_f64();
    let levels = |psd: &[f64]| -> Vec<f64> {
        band_mean_squares(freqs, psd, &bands).unwrap().into_iter().map(|ms| level_db(Quantity::Force, ms)).collect()
    };
    let (fe16, fe8) = (levels(&psd16), levels(&psd8));
    eprintln!(
        "{label}: model (a) force levels, rollnoise vs finite track (Welch grid Δf = {df:.2} Hz; simulate {t_sim:.1} s, FE {t_fe:.1} s)"
    );
    eprintln!("   band (Hz)  rollnoise (dB re 1 N)  FE (dB)  diff (dB)  FE 8-pt − 16-pt (dB)");
    let rows: Vec<BandRow> = bands
        .iter()
        .enumerate()
        .filter(|(_, b)| b.nominal >= LOWEST_BAND_HZ && b.nominal <= HIGHEST_BAND_HZ)
        .map(|(k, b)| BandRow {
            nominal_hz: b.nominal,
            rollnoise_db: report.mechanism(Mechanism::Freq).force_level_third_octave_db.0[k],
            fe_db: fe16[k],
            fe8_db: fe8[k],
        })
        .collect();
    for r in &rows {
        eprintln!(
            "  {:8.0} {:16.3} {:14.3} {:+10.3} {:+14.4}",
            r.nominal_hz,
            r.rollnoise_db,
            r.fe_db,
            r.rollnoise_db - r.fe_db,
            r.fe8_db - r.fe_db
        );
    }
    rows
}

/// [`compare_model_a`] for one case, asserting every band within [`TOLERANCE_DB`].
fn check_case(speed_kmh: f64, spacing_m: f64, rigid_wheel: bool) {
    let p = case_params(speed_kmh, spacing_m, rigid_wheel);
    let wheel = if rigid_wheel { "rigid wheel" } else { "elastic wheel" };
    let rows = compare_model_a(&format!("{speed_kmh} km/h, L = {spacing_m} m, viscous, {wheel}"), &p);
    assert_eq!(rows.len(), 21);
    let worst = rows.iter().map(|r| (r.rollnoise_db - r.fe_db).abs()).fold(0.0, f64::max);
    eprintln!("  worst |diff| {worst:.3} dB");
    let failures: Vec<String> = rows
        .iter()
        .filter(|r| (r.rollnoise_db - r.fe_db).is_nan() || (r.rollnoise_db - r.fe_db).abs() > TOLERANCE_DB)
        .map(|r| format!("{} Hz: {:+.3} dB", r.nominal_hz, r.rollnoise_db - r.fe_db))
        .collect();
    assert!(
        failures.is_empty(),
        "model (a) differs from the finite track by more than {TOLERANCE_DB} dB: {failures:?}"
    );
}

/// Table 1 at 300 km/h (elastic wheel). Measured: ≤ 0.031 dB (5 kHz; ≤ 0.001 dB below 1 kHz).
#[test]
fn model_a_matches_finite_track_at_300_kmh() {
    check_case(300.0, 0.6, false);
}

/// As [`model_a_matches_finite_track_at_300_kmh`] with the rigid wheel. Measured: ≤ 0.028 dB.
#[test]
fn model_a_matches_finite_track_at_300_kmh_rigid_wheel() {
    check_case(300.0, 0.6, true);
}

/// 80 km/h. Measured: ≤ 0.033 dB (5 kHz).
#[test]
fn model_a_matches_finite_track_at_80_kmh() {
    check_case(80.0, 0.6, false);
}

/// 140 km/h. Measured: ≤ 0.027 dB (5 kHz).
#[test]
fn model_a_matches_finite_track_at_140_kmh() {
    check_case(140.0, 0.6, false);
}

/// 350 km/h (time grid 20.7 kHz). Measured: ≤ 0.018 dB (4 kHz).
#[test]
fn model_a_matches_finite_track_at_350_kmh() {
    check_case(350.0, 0.6, false);
}

/// 0.65 m sleeper spacing, 300 km/h. Measured: ≤ 0.018 dB (4 kHz).
#[test]
fn model_a_matches_finite_track_at_0_65_m_spacing() {
    check_case(300.0, 0.65, false);
}

/// 0.8 m sleeper spacing, 300 km/h (the automatic grid doubles the IRF to 0.1 s). Measured:
/// ≤ 0.060 dB (630 Hz), the largest of the cases, from the IRF length: with `irf_length_s` = 0.2 s
/// every band is within 0.02 dB.
#[test]
fn model_a_matches_finite_track_at_0_8_m_spacing() {
    check_case(300.0, 0.8, false);
}

/// The reference is converged at the largest spacing (0.8 m: the longest elements, 50 mm, and the
/// longest track): on 24 frequencies 50 Hz–5.6 kHz, 32 instead of 16 elements per bay and 600
/// instead of 400 bays change model (a)'s force level by < 0.005 dB (measured: see the printout).
/// (`tests/reference/track_brute_force.rs` checks the same track at 0.6 m against the Floquet receptance.)
#[test]
fn finite_track_reference_is_converged_at_0_8_m_spacing() {
    let p = case_params(300.0, 0.8, false);
    let fine = FiniteTrack { elements_per_bay: 32, ..FE };
    let longer = FiniteTrack { bays: 600, ..FE };
    let level = |track: &FiniteTrack, f: f64| {
        10.0 * model_a_force_psd(&p, f, bay_means(&fe_point_receptances(track, &p, f)).0).log10()
    };
    let mut worst = [0.0f64; 2];
    for &f in &log_frequencies(50.0, 5600.0, 24) {
        let base = level(&FE, f);
        let d = [level(&fine, f) - base, level(&longer, f) - base];
        eprintln!("  {f:7.1} Hz: 32 el/bay {:+.5} dB, 600 bays {:+.5} dB", d[0], d[1]);
        for k in 0..2 {
            worst[k] = worst[k].max(d[k].abs());
        }
    }
    eprintln!("worst: 16 → 32 elements/bay {:.5} dB, 400 → 600 bays {:.5} dB", worst[0], worst[1]);
    assert!(worst[0] < 0.005 && worst[1] < 0.005, "finite-track reference not converged: {worst:?}");
}
