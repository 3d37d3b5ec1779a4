//! Tests of `spectrum`: A-weighting against IEC 61672-1, Welch normalisation (Parseval), band levels
//! of a sinusoid, energy conservation from narrow band to third octaves.

// Native only: for wasm32 (`wasm-pack test`, scripts/test-wasm.sh) this file compiles to nothing;
// the browser tests are tests/wasm.rs.
#![cfg(not(target_arch = "wasm32"))]

use rollnoise::roughness::SplitMix64;
use rollnoise::spectrum::*;
use std::f64::consts::PI;

/// Uniform white noise in [−1, 1) from a fixed seed.
fn noise(n: usize, seed: u64) -> Vec<f64> {
    let mut r = SplitMix64::new(seed);
    (0..n).map(|_| 2.0 * r.next_f64() - 1.0).collect()
}

/// IEC 61672-1:2013 Table 3, A-weighting (dB) at the nominal frequencies 10 Hz … 20 kHz. The
/// standard computes them at the exact base-10 frequencies `1000·10^(n/10)` and rounds to 0.1 dB, so
/// the formula must agree within 0.05 dB, plus 0.001 dB because A1000 = −2.000 dB is itself rounded
/// to three decimals (160 Hz sits at −13.3500, exactly on a rounding boundary). This fails on any
/// wrong pole frequency or normalisation constant (a 1 % error in f4 moves A(10 kHz) by ~0.1 dB).
#[test]
fn a_weighting_matches_iec_61672_table_within_rounding() {
    let table: [(i32, f64); 34] = [
        (-20, -70.4),
        (-19, -63.4),
        (-18, -56.7),
        (-17, -50.5),
        (-16, -44.7),
        (-15, -39.4),
        (-14, -34.6),
        (-13, -30.2),
        (-12, -26.2),
        (-11, -22.5),
        (-10, -19.1),
        (-9, -16.1),
        (-8, -13.4),
        (-7, -10.9),
        (-6, -8.6),
        (-5, -6.6),
        (-4, -4.8),
        (-3, -3.2),
        (-2, -1.9),
        (-1, -0.8),
        (0, 0.0),
        (1, 0.6),
        (2, 1.0),
        (3, 1.2),
        (4, 1.3),
        (5, 1.2),
        (6, 1.0),
        (7, 0.5),
        (8, -0.1),
        (9, -1.1),
        (10, -2.5),
        (11, -4.3),
        (12, -6.6),
        (13, -9.3),
    ];
    let mut worst = 0.0f64;
    for (n, want) in table {
        let got = a_weighting_db(third_octave_centre_hz(n));
        worst = worst.max((got - want).abs());
        assert!((got - want).abs() <= 0.051, "A({} Hz) = {got:.3}, IEC {want}", third_octave_band(n).nominal);
    }
    // The brief's spot values, explicitly.
    for (f, want) in [(50.0, -30.2), (100.0, -19.1), (1000.0, 0.0), (4000.0, 1.0), (10000.0, -2.5)] {
        let n = third_octave_index(f).unwrap();
        assert!((a_weighting_db(third_octave_centre_hz(n)) - want).abs() <= 0.051);
    }
    // A1000 = −2.000 dB is the normalisation: A(1 kHz) = 0 to the constant's 3 decimals.
    assert!(a_weighting_db(1000.0).abs() < 5e-4);
    println!("A-weighting: worst deviation from IEC 61672-1 Table 3 = {worst:.4} dB");
}

/// Base-10 band geometry: edges `f_c 10^(±1/20)`, contiguous, centre 1000·10^(n/10).
#[test]
fn third_octave_bands_are_base_ten_and_contiguous() {
    for n in -20..=13 {
        let b = third_octave_band(n);
        let next = third_octave_band(n + 1);
        assert!((b.upper / next.lower - 1.0).abs() < 1e-14);
        assert!((b.upper / b.lower - 10f64.powf(0.1)).abs() < 1e-14);
        assert!((b.centre - 1000.0 * 10f64.powf(n as f64 / 10.0)).abs() < 1e-12 * b.centre);
    }
    let lwa = third_octave_bands(50.0, 5000.0).unwrap();
    assert_eq!(lwa.len(), 21);
    assert_eq!(lwa[0].nominal, 50.0);
    assert_eq!(lwa[20].nominal, 5000.0);
}

/// Parseval for the estimator: `Σ PSD_k Δf` equals the mean over segments of `Σ (x w)² / Σ w²`
/// computed directly in the time domain. This is an exact identity of the normalisation, so the
/// tolerance is round-off (1e-12 relative); a missing factor 2, a wrong window power or a wrong
/// segment count breaks it by O(1).
#[test]
fn welch_satisfies_parseval_exactly_per_segment() {
    let n_seg = 1024;
    let x = noise(50_000, 7);
    let fs = 12_800.0;
    let psd = welch_psd(&x, fs, n_seg).unwrap();
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let w: Vec<f64> = (0..n_seg).map(|i| 0.5 * (1.0 - (2.0 * PI * i as f64 / n_seg as f64).cos())).collect();
    let w2: f64 = w.iter().map(|v| v * v).sum();
    let hop = n_seg / 2;
    let k = (x.len() - n_seg) / hop + 1;
    assert_eq!(psd.segments, k);
    let direct: f64 =
        (0..k).map(|s| (0..n_seg).map(|i| ((x[s * hop + i] - mean) * w[i]).powi(2)).sum::<f64>() / w2).sum::<f64>()
            / k as f64;
    let rel = (psd.total_power() - direct).abs() / direct;
    assert!(rel < 1e-12, "relative Parseval error {rel:e}");
    // And statistically it is the variance: for 96 segments of white noise the estimate scatters
    // by about 1 %; 3 % is a 3σ bound that a wrong normalisation (factors of 2, 8/3, 1.5) exceeds.
    let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / x.len() as f64;
    assert!((psd.total_power() / var - 1.0).abs() < 0.03, "{} vs {var}", psd.total_power());
}

/// A sinusoid with an integer number of cycles per segment (≥ 2 bins) has, under the Hann window,
/// exactly its mean square A²/2 in `Σ PSD Δf` (the window's second harmonic is orthogonal to it):
/// tolerance round-off.
#[test]
fn welch_of_a_bin_centred_sinusoid_integrates_to_its_mean_square() {
    let (fs, n_seg, amp) = (8192.0, 512usize, 3.0);
    let f0 = 37.0 * fs / n_seg as f64;
    let x: Vec<f64> = (0..16 * n_seg).map(|i| amp * (2.0 * PI * f0 * i as f64 / fs + 0.4).sin()).collect();
    let p = welch_psd(&x, fs, n_seg).unwrap();
    assert!((p.total_power() / (amp * amp / 2.0) - 1.0).abs() < 1e-12);
}

/// The band level of a sinusoid (not on a bin centre) read from a Welch PSD: the 1 kHz band holds
/// 20 lg(A/√2) within 0.05 dB (the Hann main lobe is 4 bins = 25 Hz wide, far inside the 231 Hz band,
/// so only sidelobe leakage below −50 dB escapes), and the neighbouring bands are more than 50 dB down.
#[test]
fn welch_sinusoid_gives_the_right_band_level() {
    let (fs, n_seg, amp) = (25_600.0, 4096usize, 2.0e-3);
    let f0 = 1012.3;
    let x: Vec<f64> = (0..40 * n_seg).map(|i| amp * (2.0 * PI * f0 * i as f64 / fs).cos()).collect();
    let p = welch_psd(&x, fs, n_seg).unwrap();
    let bands: Vec<ThirdOctaveBand> = (-2..=2).map(third_octave_band).collect();
    let ms = band_mean_squares(&p.frequencies_hz, &p.psd, &bands).unwrap();
    let levels: Vec<f64> = ms.iter().map(|m| level_db(Quantity::Velocity, *m)).collect();
    let want = amplitude_level_db(Quantity::Velocity, amp / 2f64.sqrt());
    println!(
        "sinusoid {f0} Hz: 1 kHz band {:.4} dB, expected {want:.4} dB; neighbours {:.1}, {:.1} dB",
        levels[2], levels[1], levels[3]
    );
    assert!((levels[2] - want).abs() < 0.05);
    assert!(levels[1] < want - 50.0 && levels[3] < want - 50.0);
}

/// Narrow band → third octaves conserves energy: contiguous bands from 1 Hz to 12.5 kHz plus the
/// remainder below 1 Hz reproduce `Σ PSD Δf` of a broadband Welch PSD. With partial-bin weighting
/// this is exact up to round-off, so the test tolerance is 1e-12 relative (1e-11 dB), far inside the
/// 0.1 dB that was asked for; assigning each bin wholly to one band would still pass this sum but
/// fails the per-band check below.
#[test]
fn third_octave_bands_conserve_narrow_band_energy() {
    let fs = 25_600.0;
    let x = noise(200_000, 11);
    let p = welch_psd(&x, fs, 4096).unwrap();
    let bands: Vec<ThirdOctaveBand> = (-30..=11).map(third_octave_band).collect();
    assert!(bands.last().unwrap().upper > fs / 2.0 + p.resolution_hz / 2.0);
    let ms = band_mean_squares(&p.frequencies_hz, &p.psd, &bands).unwrap();
    let below = integrate_psd(&p.frequencies_hz, &p.psd, -1e9, bands[0].lower).unwrap();
    let total: f64 = ms.iter().sum::<f64>() + below;
    let rel = (total / p.total_power() - 1.0).abs();
    let levels: Vec<f64> = ms.iter().map(|m| level_db(Quantity::Force, *m)).collect();
    let db = energetic_sum_db(&levels) - level_db(Quantity::Force, p.total_power() - below);
    println!("band energy conservation: relative {rel:e}, {db:e} dB");
    assert!(rel < 1e-12);
    assert!(db.abs() < 0.1);
    // Partial bins: a band whose edge cuts bin k takes exactly the overlapped fraction of it.
    let b = third_octave_band(0);
    let k = (b.lower / p.resolution_hz).round() as usize;
    let cell_hi = (k as f64 + 0.5) * p.resolution_hz;
    let part = integrate_psd(&p.frequencies_hz, &p.psd, b.lower, cell_hi).unwrap();
    assert!((part - p.psd[k] * (cell_hi - b.lower)).abs() < 1e-15 * p.psd[k] * p.resolution_hz + 1e-300);
}

/// The periodogram of a record that is exactly periodic has no leakage: two harmonics land in
/// exactly two bins with their mean squares, to round-off.
#[test]
fn periodogram_of_a_periodic_record_puts_each_harmonic_in_its_bin() {
    let n = 1000;
    let fs = 1000.0;
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            1.5 * (2.0 * PI * 50.0 * t).sin() + 0.5 * (2.0 * PI * 120.0 * t + 1.0).cos() + 7.0
        })
        .collect();
    let p = periodogram_psd(&x, fs).unwrap();
    assert!((p.psd[50] * p.resolution_hz - 1.125).abs() < 1e-12);
    assert!((p.psd[120] * p.resolution_hz - 0.125).abs() < 1e-12);
    assert!((p.total_power() - 1.25).abs() < 1e-12);
}

/// A-weighted total of single-band and flat spectra, by hand.
#[test]
fn a_weighted_total_adds_weights_at_exact_centres() {
    let b = third_octave_bands(50.0, 5000.0).unwrap();
    let levels = vec![80.0; b.len()];
    let want = 10.0 * b.iter().map(|x| 10f64.powf((80.0 + a_weighting_db(x.centre)) / 10.0)).sum::<f64>().log10();
    assert!((a_weighted_total_db(&levels, &b).unwrap() - want).abs() < 1e-12);
    assert!((a_weighted_total_db(&[94.0], &[third_octave_band(0)]).unwrap() - 94.0).abs() < 1e-3);
    assert!(a_weighted_total_db(&[94.0], &b).is_err());
}

#[test]
fn invalid_inputs_are_errors() {
    assert!(matches!(welch_psd(&[0.0; 10], 100.0, 16), Err(SpectrumError::TooShort { .. })));
    assert!(matches!(welch_psd(&[0.0; 100], 100.0, 15), Err(SpectrumError::InvalidSegment { .. })));
    assert!(welch_psd(&[0.0; 100], 0.0, 16).is_err());
    assert!(integrate_psd(&[1.0, 1.0], &[1.0, 2.0], 0.0, 1.0).is_err());
}
