//! The Floquet Green's function of `rollnoise::track` against a brute-force finite track
//! (docs/theory.md §1: "either must be shown to agree with an independent brute-force finite-track solve").
//!
//! Reference (tests/common): a 400-bay (240 m) rail of Hermite cubic Euler–Bernoulli elements
//! (16 per bay, consistent mass), a pad spring K_p*, a half-sleeper mass M_s as its own degree of
//! freedom and a ballast spring K_b* at every sleeper `x = nL`, extra rail loss ramped up over the
//! last 40 bays at each end to absorb what reaches them, solved directly with a complex banded LU
//! (partial pivoting) for a unit force near the middle. Nothing in it uses the crate except the
//! damping law `stiffness_factor` (the definition of `K(1+iη)` / `K(1+iη f/f_ref)`).
//!
//! Why reflections are negligible: the least track decay over 20 Hz–5 kHz is 0.37 dB/m (soft pads,
//! hysteretic, ~1.1 kHz); from the source and receivers (within 8 bays of the centre) to the
//! absorbing zones is ≥ (200 − 40 − 8)·0.6 m ≈ 91 m, so a reflection has lost ≥ 2·91·0.37 ≈ 67 dB
//! (amplitude ≤ 5e-4, ≤ 0.004 dB) before the absorbing zone adds its own loss.
//! `finite_track_is_long_enough_and_fine_enough` checks this (600 bays change nothing).
//!
//! Cases: both damping laws × stiff (1000 MN/m, Table 1) and soft (100 MN/m) pads.

// Native only: for wasm32 (`wasm-pack test`, scripts/test-wasm.sh) this file compiles to nothing;
// the browser tests are tests/wasm.rs.
#![cfg(not(target_arch = "wasm32"))]

use crate::common::*;
use rollnoise::params::{DampingModel, Params};
use rollnoise::track::Track;

/// The finite track used as the reference.
const FE: FiniteTrack = FiniteTrack { bays: 400, elements_per_bay: 16, absorb_bays: 40, absorb_loss: 1.0 };

/// Sleeper spacing of Table 1 (m); all cases keep it.
const L: f64 = 0.6;

/// Receiver offsets from the source, in bays: the point receptance, transfers 1, 3 and 8 bays to the
/// right, 2 bays to the left, and 1.25 bays (a receiver at a different position in its bay).
const RECEIVER_OFFSETS_BAYS: [f64; 6] = [0.0, 1.0, 3.0, 8.0, -2.0, 1.25];
/// Floquet tables are built for bay offsets up to this (≥ max |offset| + 1).
const MAX_BAY_OFFSET: usize = 10;

/// Sources: above sleeper 0 and at mid-span of bay 0.
const SOURCES: [(&str, f64); 2] = [("above sleeper", 0.0), ("mid-span", 0.5 * L)];

fn cases() -> Vec<(String, Params)> {
    let mut v = Vec::new();
    for model in [DampingModel::Hysteretic, DampingModel::Viscous] {
        for (name, kp) in [("stiff pads 1000 MN/m", 1e9), ("soft pads 100 MN/m", 1e8)] {
            v.push((format!("{model:?}, {name}"), params_with(model, kp)));
        }
    }
    v
}

/// dB-comparison rule for sharp minima: skip a grid point when the Floquet level there is more than
/// 15 dB below its own maximum over the ±5 neighbouring grid points (±0.12 decade on the 100-point
/// 20 Hz–5 kHz grid). Deep interference notches appear in the far transfer receptances; there a
/// relative error far below 1e-3 of the neighbourhood level can still be several dB.
const NOTCH_HALF_WIDTH: usize = 5;
const NOTCH_DEPTH_DB: f64 = 15.0;

/// Tolerance of the level comparison. The acceptance criterion is 0.5 dB; the measured worst case is
/// ~0.005 dB (at ~4.5 kHz, stiff pads, hysteretic), which is the element discretisation error of the
/// 16-element-per-bay reference (32 elements per bay bring it to ~0.0004 dB, see
/// `finite_track_is_long_enough_and_fine_enough`). 0.05 dB leaves an 8× margin over that and still
/// fails for any real defect of the Floquet sums (aliasing, a wrong pole residue, a wrong branch).
const LEVEL_TOLERANCE_DB: f64 = 0.05;

/// Companion check at *every* grid point, notches included, on the complex value (magnitude and
/// phase): `|G_FE − G_Floquet|` divided by the largest `|G_Floquet|` over the same ±5-point
/// neighbourhood. 6e-3 is the relative size of 0.05 dB; measured worst ~7e-4 (the same
/// discretisation error).
const COMPLEX_TOLERANCE: f64 = 6e-3;

#[test]
fn point_and_transfer_receptances_match_finite_track_within_five_hundredths_db() {
    let freqs = log_frequencies(20.0, 5000.0, 100);
    let mut failures = Vec::new();
    for (case, p) in cases() {
        let track = Track::new(&p);
        for (sname, x0) in SOURCES {
            let receivers: Vec<f64> = RECEIVER_OFFSETS_BAYS.iter().map(|d| x0 + d * L).collect();
            // fe[r][i], fl[r][i]
            let mut fe = vec![Vec::new(); receivers.len()];
            let mut fl = vec![Vec::new(); receivers.len()];
            for &f in &freqs {
                let u = FE.receptances(&p, f, &[x0], &receivers);
                let table = track.at(f).floquet(MAX_BAY_OFFSET);
                for (r, &x) in receivers.iter().enumerate() {
                    fe[r].push(u[0][r]);
                    fl[r].push(table.green(x, x0));
                }
            }
            for (r, off) in RECEIVER_OFFSETS_BAYS.iter().enumerate() {
                let ref_db: Vec<f64> = fl[r].iter().map(|&g| db(g)).collect();
                let skip = near_sharp_minimum(&ref_db, NOTCH_HALF_WIDTH, NOTCH_DEPTH_DB);
                let mut worst = (0.0f64, 0.0f64);
                let mut worst_complex = (0.0f64, 0.0f64);
                for i in 0..freqs.len() {
                    // Complex error relative to the neighbourhood's largest |G|: defined at notches too.
                    let lo = i.saturating_sub(NOTCH_HALF_WIDTH);
                    let hi = (i + NOTCH_HALF_WIDTH).min(freqs.len() - 1);
                    let scale = fl[r][lo..=hi].iter().map(|g| g.norm()).fold(0.0, f64::max);
                    let e = (fe[r][i] - fl[r][i]).norm() / scale;
                    if e > worst_complex.0 {
                        worst_complex = (e, freqs[i]);
                    }
                    if skip[i] {
                        continue;
                    }
                    let d = db(fe[r][i]) - ref_db[i];
                    if d.abs() > worst.0.abs() {
                        worst = (d, freqs[i]);
                    }
                }
                let skipped = skip.iter().filter(|&&s| s).count();
                println!(
                    "{case}, source {sname}, receiver {off:+} bays: worst FE − Floquet = {:+.4} dB at {:.0} Hz \
                     ({skipped} notch points skipped); worst complex error / local max = {:.1e} at {:.0} Hz",
                    worst.0, worst.1, worst_complex.0, worst_complex.1
                );
                if worst.0.abs() > LEVEL_TOLERANCE_DB {
                    failures.push(format!("{case}, {sname}, {off:+} bays: {:+.4} dB at {:.0} Hz", worst.0, worst.1));
                }
                if worst_complex.0 > COMPLEX_TOLERANCE {
                    failures.push(format!(
                        "{case}, {sname}, {off:+} bays: complex error {:.1e} of the local maximum at {:.0} Hz",
                        worst_complex.0, worst_complex.1
                    ));
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "Floquet receptance differs from the finite track by more than {LEVEL_TOLERANCE_DB} dB:\n{}",
        failures.join("\n")
    );
}

/// Tolerance of peak frequencies: the acceptance criterion, 0.5 %. Measured differences are ≤ 2e-5
/// (see the printed table); a wrong support stiffness or a wrong wavenumber branch moves peaks by
/// percent.
const PEAK_TOLERANCE: f64 = 0.005;

/// Peak frequency of `level_db` refined from the coarse-grid maximum at `freqs[i]` by golden section
/// over the neighbouring grid points (28 steps: bracket 11 % → < 1e-6 relative).
fn refine_peak(freqs: &[f64], i: usize, level_db: impl FnMut(f64) -> f64) -> f64 {
    golden_max(freqs[i - 1], freqs[i + 1], 28, level_db)
}

#[test]
fn receptance_peak_frequencies_match_finite_track_within_half_percent() {
    let freqs = log_frequencies(20.0, 5000.0, 100);
    let mut failures = Vec::new();
    let mut checked = 0;
    for (case, p) in cases() {
        let track = Track::new(&p);
        for (sname, x0) in SOURCES {
            let coarse: Vec<f64> = freqs.iter().map(|&f| db(track.at(f).floquet(0).green(x0, x0))).collect();
            for i in local_maxima(&coarse) {
                let f_floquet = refine_peak(&freqs, i, |f| db(track.at(f).floquet(0).green(x0, x0)));
                let f_fe = refine_peak(&freqs, i, |f| db(FE.receptances(&p, f, &[x0], &[x0])[0][0]));
                let rel = f_fe / f_floquet - 1.0;
                println!(
                    "{case}, {sname} point receptance peak: Floquet {f_floquet:.2} Hz, FE {f_fe:.2} Hz ({:+.2e})",
                    rel
                );
                checked += 1;
                if rel.abs() > PEAK_TOLERANCE {
                    failures.push(format!("{case}, {sname}: Floquet {f_floquet:.2} Hz vs FE {f_fe:.2} Hz"));
                }
            }
        }
    }
    // Every case has at least the pad resonance in both receptances and the pinned–pinned peak at
    // mid-span, so fewer than 3 peaks per case would mean the curves lost their structure.
    assert!(checked >= 12, "only {checked} peaks found");
    assert!(failures.is_empty(), "peak frequencies differ by more than 0.5 %:\n{}", failures.join("\n"));
}

/// The pinned–pinned peak (docs/theory.md §1, §12.4): located on the crate's own receptance slice within
/// ±5 % of 1110 Hz (the closed-form estimate `(π/(2L²))√(EI/m_r)` for Table 1; the supports' finite
/// stiffness moves the true peak a little), within 0.5 % of the finite track's mid-span peak, and
/// there the mid-span receptance stands more than 10 dB above the above-sleeper one.
#[test]
fn pinned_pinned_peak_near_1110_hz_matches_finite_track_and_stands_above_the_sleeper_receptance() {
    let mut failures = Vec::new();
    for (case, p) in cases() {
        let track = Track::new(&p);
        // 1 Hz steps from 900 to 1400 Hz: grid resolution < 0.1 %.
        let freqs: Vec<f64> = (0..=500).map(|i| 900.0 + i as f64).collect();
        let slice = track.receptance_slice(&freqs);
        let (imax, _) =
            slice
                .receptance_midspan_m_per_n
                .iter()
                .enumerate()
                .fold((0, 0.0), |acc, (i, &v)| if v > acc.1 { (i, v) } else { acc });
        assert!(imax > 0 && imax < freqs.len() - 1, "{case}: mid-span maximum at the edge of 900–1400 Hz");
        let f_pp = freqs[imax];
        let f_fe = golden_max(freqs[imax] - 2.0, freqs[imax] + 2.0, 25, |f| {
            db(FE.receptances(&p, f, &[0.5 * L], &[0.5 * L])[0][0])
        });
        let gap_db = 20.0 * (slice.receptance_midspan_m_per_n[imax] / slice.receptance_sleeper_m_per_n[imax]).log10();
        println!("{case}: f_pp (slice, 1 Hz grid) = {f_pp:.0} Hz, FE peak {f_fe:.2} Hz ({:+.2e}); mid-span − sleeper = {gap_db:.1} dB", f_fe / f_pp - 1.0);
        if (f_pp / 1110.0 - 1.0).abs() > 0.05 {
            failures.push(format!("{case}: f_pp = {f_pp} Hz not within 5 % of 1110 Hz"));
        }
        // Grid resolution 1 Hz (0.09 %) plus the 0.5 % tolerance.
        if (f_fe / f_pp - 1.0).abs() > PEAK_TOLERANCE + 1.0 / f_pp {
            failures.push(format!("{case}: f_pp = {f_pp} Hz vs FE {f_fe:.2} Hz"));
        }
        if gap_db <= 10.0 {
            failures.push(format!("{case}: mid-span only {gap_db:.1} dB above the sleeper receptance at f_pp"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The reference itself: element count and track length are converged. At the top of the range
/// (2–5 kHz, a bending wavelength ~ one bay) 16 → 32 elements per bay changes the point and transfer
/// receptances by < 0.02 dB, and the change from 8 → 16 is ≥ 8× larger than from 16 → 32 (Hermite
/// cubics converge as h⁴: 16× expected), so 16 elements per bay is in the asymptotic range. 400 → 600
/// bays changes nothing (< 0.002 dB: reflections from the ends are negligible).
#[test]
fn finite_track_is_long_enough_and_fine_enough() {
    let coarse = FiniteTrack { elements_per_bay: 8, ..FE };
    let fine = FiniteTrack { elements_per_bay: 32, ..FE };
    let longer = FiniteTrack { bays: 600, ..FE };
    let mut worst = [0.0f64; 3]; // |8−16|, |16−32|, |400−600 bays|
    for (case, p) in cases() {
        let x0 = 0.5 * L;
        let receivers = [x0, x0 + L, x0 + 3.0 * L];
        let mut case_worst = [0.0f64; 3];
        // 24 frequencies: the discretisation error grows with frequency (largest at 4–5 kHz), the
        // reflections are largest where the decay is least (~1.1 kHz soft pads, ~4.3 kHz stiff pads).
        for &f in &log_frequencies(20.0, 5000.0, 24) {
            let a = FE.receptances(&p, f, &[x0], &receivers);
            let b = coarse.receptances(&p, f, &[x0], &receivers);
            let c = fine.receptances(&p, f, &[x0], &receivers);
            let d = longer.receptances(&p, f, &[x0], &receivers);
            for r in 0..receivers.len() {
                let base = db(a[0][r]);
                case_worst[0] = case_worst[0].max((db(b[0][r]) - base).abs());
                case_worst[1] = case_worst[1].max((db(c[0][r]) - base).abs());
                case_worst[2] = case_worst[2].max((db(d[0][r]) - base).abs());
            }
        }
        println!(
            "{case}: |8−16 el/bay| ≤ {:.2e} dB, |16−32 el/bay| ≤ {:.2e} dB, |400−600 bays| ≤ {:.2e} dB",
            case_worst[0], case_worst[1], case_worst[2]
        );
        for k in 0..3 {
            worst[k] = worst[k].max(case_worst[k]);
        }
    }
    assert!(worst[1] < 0.02, "16 → 32 elements per bay changes the receptance by {:.3} dB", worst[1]);
    assert!(worst[0] > 8.0 * worst[1], "element convergence is not h⁴-like: {:.2e} vs {:.2e} dB", worst[0], worst[1]);
    assert!(worst[2] < 0.002, "400 → 600 bays changes the receptance by {:.4} dB", worst[2]);
}

/// The finite track's own bay-to-bay ratio of the transfer receptance far from the source tends to
/// `e^{−γ1}` of the least attenuated Floquet wave, so `propagation_constants()` must reproduce it.
/// Receivers at mid-span of bays 15 and 16 from an above-sleeper source. Frequencies chosen where the
/// second wave is at least 1.5 Np per bay more attenuated than the first, so that after 15 bays its
/// contamination is < e^{−22}; tolerance 1e-4 relative (FE discretisation of the wavenumber is
/// ~1e-5 at these frequencies with 16 elements per bay).
#[test]
fn least_attenuated_propagation_constant_matches_finite_track_bay_ratio() {
    let mut checked = 0;
    for (case, p) in cases() {
        let track = Track::new(&p);
        for &f in &[50.0, 200.0, 700.0, 1500.0, 3000.0] {
            let at = track.at(f);
            let g = at.propagation_constants();
            if g[1].re - g[0].re < 1.5 {
                continue;
            }
            let u = FE.receptances(&p, f, &[0.0], &[15.5 * L, 16.5 * L]);
            let ratio = u[0][1] / u[0][0];
            let want = (-g[0]).exp();
            let rel = (ratio - want).norm() / want.norm();
            println!("{case}, {f} Hz: γ1 = {:.5}, FE ratio rel. error {rel:.1e}", g[0]);
            assert!(rel < 1e-4, "{case}, {f} Hz: FE bay ratio {ratio} vs e^(−γ1) = {want}");
            checked += 1;
        }
    }
    assert!(checked >= 8, "only {checked} frequencies had a dominant wave");
}
