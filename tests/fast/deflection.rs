//! The rail's deflection line around the wheel (docs/theory.md §1.12) against independent
//! computations: the finite-element track, the continuous Winkler beam, and a brute-force minimum of
//! the bending waves' phase speed.

use crate::common::FiniteTrack;
use rollnoise::params::Params;
use rollnoise::track::deflection::{critical_speed_m_s, DeflectionTable, HALF_SPAN_BAYS, QUASI_STATIC_FREQUENCY_HZ};

/// A finite track long enough that the static line has vanished at its ends (it decays as e^{−1.8 x}
/// for Table 1: e^{−20} at 20 bays); no absorbing zones (nothing propagates at or near 0 Hz).
const FE: FiniteTrack = FiniteTrack { bays: 40, elements_per_bay: 8, absorb_bays: 0, absorb_loss: 0.0 };

/// Params with every loss factor zero: the elastic track the table is built on.
fn elastic(mut p: Params) -> Params {
    p.rail.loss_factor = 0.0;
    p.support.pad_loss_factor = 0.0;
    p.support.ballast_loss_factor = 0.0;
    p
}

/// Largest |table − FE| over every tabulated position and offset, relative to the largest FE value.
fn worst_against_fe(p: &Params, frequency_hz: f64) -> f64 {
    let table = DeflectionTable::new(p, 8, 8);
    let fe_params = elastic(p.clone());
    let mut worst: f64 = 0.0;
    for (q, &xi) in table.positions_m.iter().enumerate() {
        let receivers: Vec<f64> = table.offsets_m.iter().map(|d| xi + d).collect();
        let fe = &FE.receptances(&fe_params, frequency_hz, &[xi], &receivers)[0];
        let peak = fe.iter().map(|z| z.re.abs()).fold(0.0, f64::max);
        for (j, z) in fe.iter().enumerate() {
            let ours = table.shape[q][j] * table.point_compliance_m_per_n[q];
            worst = worst.max((ours - z.re).abs() / peak);
        }
    }
    worst
}

/// The FE beam's Hermite elements are exact for a static beam loaded at nodes; at the table's own
/// frequency and zero loss the two must agree to the O(η²) = 1e-6 that the table's 1e-3 loss factor
/// leaves (1e-5 of the peak), on Table 1, soft pads and 0.8 m bays. Against the static (0 Hz) FE the difference is the
/// inertia left at 1 Hz (~6e-5 of the ballast stiffness): within 1e-3.
#[test]
fn the_line_matches_a_finite_element_track() {
    let mut cases = vec![Params::default()];
    let mut soft = Params::default();
    soft.support.pad_stiffness_n_m = 120e6;
    cases.push(soft);
    let mut wide = Params::default();
    wide.support.spacing_m = 0.8;
    cases.push(wide);
    for p in &cases {
        let same = worst_against_fe(p, QUASI_STATIC_FREQUENCY_HZ);
        let stat = worst_against_fe(p, 0.0);
        println!(
            "pads {:e} N/m, L = {} m: {same:e} (FE at 1 Hz), {stat:e} (FE at 0 Hz)",
            p.support.pad_stiffness_n_m, p.support.spacing_m
        );
        assert!(same < 1e-5, "against the FE at 1 Hz: {same:e}");
        assert!(stat < 1e-3, "against the static FE: {stat:e}");
    }
}

/// Closely spaced supports (L = 0.05 m, the support stiffness per metre of Table 1 kept) approach the
/// continuous Winkler beam: `w(d) = (β/2s) e^{−β|d|}(cos β|d| + sin β|d|)` per newton,
/// `β = (s/4EI)^{1/4}`. βL = 0.09 here; the discrete supports differ by O((βL)⁴) (measured 5e-5):
/// within 1e-3 of the peak.
#[test]
fn closely_spaced_supports_give_the_winkler_line() {
    let base = Params::default();
    let mut p = base.clone();
    let l = 0.05;
    p.support.spacing_m = l;
    p.support.pad_stiffness_n_m *= l / base.support.spacing_m;
    p.support.ballast_stiffness_n_m *= l / base.support.spacing_m;
    p.support.sleeper_mass_kg *= l / base.support.spacing_m;
    let table = DeflectionTable::new(&p, 4, 4);
    let (kp, kb) = (p.support.pad_stiffness_n_m, p.support.ballast_stiffness_n_m);
    let s = kp * kb / (kp + kb) / l;
    let ei = p.rail.youngs_modulus_pa * p.rail.moment_of_inertia_m4;
    let beta = (s / (4.0 * ei)).powf(0.25);
    let winkler =
        |d: f64| beta / (2.0 * s) * (-beta * d.abs()).exp() * ((beta * d.abs()).cos() + (beta * d.abs()).sin());
    let peak = winkler(0.0);
    let mut worst: f64 = 0.0;
    for q in 0..table.positions_m.len() {
        for (j, &d) in table.offsets_m.iter().enumerate() {
            let ours = table.shape[q][j] * table.point_compliance_m_per_n[q];
            worst = worst.max((ours - winkler(d)).abs() / peak);
        }
    }
    println!("βL = {:.3}: largest difference from the Winkler line {worst:e} of its peak", beta * l);
    assert!(worst < 1e-3, "Winkler limit: {worst:e}");
    // ±3 bays of 5 cm is only 0.15 m: the table spans exactly that.
    assert!((table.offsets_m.last().unwrap() - HALF_SPAN_BAYS as f64 * l).abs() < 1e-12);
}

/// `c_min` is the minimum over k of `c(k) = √((EI k² + s/k²)/m)`, found here by brute force on a
/// fine log grid of k (within 1e-6 relative), for Table 1 and two other tracks.
#[test]
fn the_critical_speed_is_the_slowest_bending_wave() {
    let mut soft = Params::default();
    soft.support.pad_stiffness_n_m = 120e6;
    soft.rail.moment_of_inertia_m4 = 1.6e-5;
    let mut wide = Params::default();
    wide.support.spacing_m = 0.8;
    for p in [Params::default(), soft, wide] {
        let sp = &p.support;
        let s = sp.pad_stiffness_n_m * sp.ballast_stiffness_n_m
            / (sp.pad_stiffness_n_m + sp.ballast_stiffness_n_m)
            / sp.spacing_m;
        let ei = p.rail.youngs_modulus_pa * p.rail.moment_of_inertia_m4;
        let m = p.rail.mass_per_length_kg_m + sp.sleeper_mass_kg / sp.spacing_m;
        let brute = (0..200_000)
            .map(|i| 10f64.powf(-2.0 + 4.0 * i as f64 / 200_000.0))
            .map(|k| ((ei * k * k + s / (k * k)) / m).sqrt())
            .fold(f64::INFINITY, f64::min);
        let ours = critical_speed_m_s(&p);
        println!("c_min {ours:.3} m/s, brute force {brute:.3} m/s");
        assert!((ours - brute).abs() / brute < 1e-6, "{ours} vs {brute}");
    }
    assert!((critical_speed_m_s(&Params::default()) - 403.0).abs() < 1.0, "Table 1: about 403 m/s");
}

/// The line is 1 under the wheel, symmetric above a sleeper and at mid-span, mirror-symmetric
/// between ξ and L − ξ, and the wheel sees the track stiffest above a sleeper and softest at
/// mid-span.
#[test]
fn the_line_has_the_bays_symmetries() {
    let p = Params::default();
    let q_count = 16;
    let table = DeflectionTable::new(&p, q_count, 24);
    let j0 = table.offsets_m.len() / 2;
    assert_eq!(table.offsets_m[j0], 0.0);
    let n = table.offsets_m.len();
    for q in 0..q_count {
        assert!((table.shape[q][j0] - 1.0).abs() < 1e-12);
        // ξ_q and L − ξ_q are mirror images: S(d; ξ) = S(−d; L − ξ).
        let mirror = (q_count - q) % q_count;
        for j in 0..n {
            let (a, b) = (table.shape[q][j], table.shape[mirror][n - 1 - j]);
            assert!((a - b).abs() < 1e-9, "q = {q}, j = {j}: {a} vs {b}");
        }
    }
    let g = &table.point_compliance_m_per_n;
    let (sleeper, mid) = (g[0], g[q_count / 2]);
    assert!(g.iter().all(|&x| x >= sleeper - 1e-18 && x <= mid + 1e-18), "{g:?}");
    println!("static point compliance: {sleeper:e} m/N above a sleeper, {mid:e} m/N at mid-span");
    assert!(mid > 1.02 * sleeper, "mid-span is softer: {mid:e} vs {sleeper:e}");
}
