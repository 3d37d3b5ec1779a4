//! The listening signals (docs/theory.md §7.7): their power is the computed sound power in the played
//! bands, the synthesised frequency-domain signal has its PSD, they are deterministic and loop
//! without a seam, and bad histories are refused.

// Native only: for wasm32 (`wasm-pack test`, scripts/test-wasm.sh) this file compiles to nothing;
// the browser tests are tests/wasm.rs.
#![cfg(not(target_arch = "wasm32"))]

use rollnoise::listening::{self, ListeningSignals, MAX_SAMPLE_RATE_HZ, MIN_SAMPLE_RATE_HZ};
use rollnoise::mechanism::Mechanism;
use rollnoise::params::Params;
use rollnoise::pipeline::{simulate_with_history, SimulationReport};
use rollnoise::radiation::sound_power_density;
use rollnoise::simulation::History;
use rollnoise::spectrum::{band_mean_squares, third_octave_bands, ThirdOctaveBand};
use rollnoise::workspace::Workspace;
use std::f64::consts::PI;

struct Run {
    params: Params,
    ws: Workspace,
    report: SimulationReport,
    rough: History,
}

/// The page's default run: Table 1, 0.2 s.
fn run() -> Run {
    let mut params = Params::default();
    params.simulation.duration_s = 0.2;
    let mut ws = Workspace::new();
    let (report, _, rough) = simulate_with_history(&params, &mut ws, &mut |_, _| true).expect("run");
    Run { params, ws, report, rough }
}

fn signals(r: &Run) -> ListeningSignals {
    listening::from_workspace(&r.params, &r.ws, &r.report, &r.rough).expect("signals")
}

/// The loop's seam |s_0 − s_{N−1}| and the RMS of the steps s_{j+1} − s_j inside it.
fn seam(s: Vec<f64>) -> (f64, f64) {
    let steps: Vec<f64> = s.windows(2).map(|w| w[1] - w[0]).collect();
    let rms_step = (steps.iter().map(|d| d * d).sum::<f64>() / steps.len() as f64).sqrt();
    ((s[0] - s[s.len() - 1]).abs(), rms_step)
}

fn mean_square(s: &[f32]) -> f64 {
    s.iter().map(|&x| (x as f64).powi(2)).sum::<f64>() / s.len() as f64
}

/// One-sided periodogram `2|X_k|²/(N f_s)` of `x` (mean removed) by a direct DFT, k = 0 … N/2 − 1.
fn periodogram(x: &[f64], fs: f64) -> Vec<f64> {
    let n = x.len();
    let mean = x.iter().sum::<f64>() / n as f64;
    (0..n / 2)
        .map(|k| {
            let (mut re, mut im) = (0.0, 0.0);
            for (j, v) in x.iter().enumerate() {
                let a = -2.0 * PI * ((k * j) % n) as f64 / n as f64;
                re += (v - mean) * a.cos();
                im += (v - mean) * a.sin();
            }
            2.0 * (re * re + im * im) / (n as f64 * fs)
        })
        .collect()
}

/// The bands the signals play: nominal 50 Hz up, as they report.
fn played(s: &ListeningSignals) -> Vec<ThirdOctaveBand> {
    third_octave_bands(25.0, 5000.0).unwrap().into_iter().filter(|b| s.played_nominal_hz.contains(&b.nominal)).collect()
}

/// `R(f)` written out here: eq. 9 per unit force PSD.
fn transfer(r: &Run, f: f64) -> f64 {
    let esd = r.ws.cached(&r.params).expect("tables").esd1;
    sound_power_density(&r.params.radiation, r.params.rail.foot_width_m, f, 1.0, esd.at(f))
}

/// The report's sound power of `m` integrated over the played bands (W), from its narrow-band PSD.
fn report_power_w(r: &Run, s: &ListeningSignals, m: Mechanism) -> f64 {
    let w = &r.report.mechanism(m).sound_power_w_per_hz;
    band_mean_squares(&r.report.frequency_hz, w, &played(s)).unwrap().iter().sum()
}

#[test]
fn the_signals_play_the_computed_sound_power() {
    let r = run();
    let s = signals(&r);
    let fs = s.sample_rate_hz;
    // The page default's grid: 17.8 kHz, every band 50 Hz … 5 kHz played (5.6 kHz < 0.9 × 8.9 kHz).
    assert!((MIN_SAMPLE_RATE_HZ..=MAX_SAMPLE_RATE_HZ).contains(&fs), "{fs}");
    assert!((fs * r.report.time_step_s - 1.0).abs() < 1e-12);
    assert_eq!(s.played_nominal_hz.first(), Some(&50.0));
    assert_eq!(s.played_nominal_hz.last(), Some(&5000.0));
    assert!(s.band_hi_hz < 0.9 * fs / 2.0);
    // The loop: the record less one bay (128 steps at the default), its ends crossfaded over the bay.
    let m = r.report.grid.grid.steps_per_bay;
    let rec = &r.rough.force_n;
    let n = rec.len() - m;
    let matched: Vec<f64> = (0..n)
        .map(|j| if j >= m { rec[j] } else { (j as f64 * rec[j] + (m - j) as f64 * rec[n + j]) / m as f64 })
        .collect();
    assert_eq!(s.signals[Mechanism::Time].samples_sqrt_w.len(), n);
    let df = fs / n as f64;

    // (c) Parseval, against an independent direct DFT of the loop: Σ P_k R(f_k) Δf over the played
    // bins, tight (f32 samples: 1e-6).
    let p = periodogram(&matched, fs);
    let want: f64 = (1..n / 2)
        .map(|k| k as f64 * df)
        .zip(&p[1..])
        .filter(|(f, _)| (s.band_lo_hz..s.band_hi_hz).contains(f))
        .map(|(f, pk)| pk * transfer(&r, f) * df)
        .sum();
    let time = &s.signals[Mechanism::Time];
    let got = mean_square(&time.samples_sqrt_w);
    assert!((got / want - 1.0).abs() < 1e-6, "time: {got} vs periodogram {want}");
    assert!((time.mean_square_w / want - 1.0).abs() < 1e-9);

    // Against the report's Welch spectrum integrated over the played bands. The two are different
    // estimates of one PSD: a periodogram of the whole loop against two Hann segments of 2048 steps
    // that weight the middle of the record. Here the loop is 0.48 dB above the report; 1 dB is the
    // page's criterion for the heard level differences.
    let welch = report_power_w(&r, &s, Mechanism::Time);
    let diff_db = 10.0 * (got / welch).log10();
    println!(
        "time: signal {:.3} dB, report {:.3} dB, difference {diff_db:+.3} dB",
        time.lw_played_db, time.lw_report_db
    );
    assert!(diff_db.abs() < 1.0, "time-domain signal vs the report: {diff_db} dB");
    assert!((time.lw_report_db - 10.0 * (welch / 1e-12).log10()).abs() < 1e-6, "the band sum of the report");

    // (d) The smooth rail: lines at the harmonics of v/L, on bins (the record is whole bays).
    let smooth = &s.signals[Mechanism::Smooth];
    let welch = report_power_w(&r, &s, Mechanism::Smooth);
    let diff_db = 10.0 * (smooth.mean_square_w / welch).log10();
    println!(
        "smooth: signal {:.3} dB, report {:.3} dB, difference {diff_db:+.3} dB",
        smooth.lw_played_db, smooth.lw_report_db
    );
    // The smooth rail's force is lines, which both estimates catch whole: 0.004 dB here.
    assert!(diff_db.abs() < 0.1, "smooth-rail signal vs the report: {diff_db} dB");
    assert!(smooth.lw_played_db < time.lw_played_db - 30.0, "the smooth rail is far quieter");
}

#[test]
fn the_frequency_domain_signal_has_its_psd() {
    let r = run();
    let s = signals(&r);
    let fs = s.sample_rate_hz;
    for m in [Mechanism::Freq, Mechanism::Local] {
        let sig = &s.signals[m];
        let n = sig.samples_sqrt_w.len();
        let df = fs / n as f64;
        // W on the record's grid: the report's S_FF interpolated linearly, times R(f).
        let (fw, sff) = (&r.report.frequency_hz, &r.report.mechanism(m).force_psd_n2_per_hz);
        let w = |f: f64| {
            let i = fw.partition_point(|&x| x <= f);
            let t = (f - fw[i - 1]) / (fw[i] - fw[i - 1]);
            (sff[i - 1] + t * (sff[i] - sff[i - 1])) * transfer(&r, f)
        };
        let bins: Vec<f64> = (0..n / 2).map(|k| k as f64 * df).collect();
        let inside = |f: &f64| (s.band_lo_hz..s.band_hi_hz).contains(f) && *f > 0.0;
        let want: f64 = bins.iter().filter(|f| inside(f)).map(|&f| w(f) * df).sum();
        let got = mean_square(&sig.samples_sqrt_w);
        assert!((got / want - 1.0).abs() < 1e-6, "{m:?}: mean square {got} vs Σ W Δf {want}");
        // Its periodogram is W bin by bin, so band by band (f32 rounding: 1e-4 in the quietest band).
        let x: Vec<f64> = sig.samples_sqrt_w.iter().map(|&v| v as f64).collect();
        let p = periodogram(&x, fs);
        for b in played(&s) {
            let sel = |f: &f64| (b.lower..b.upper).contains(f) && inside(f);
            let got: f64 = bins.iter().zip(&p).filter(|(f, _)| sel(f)).map(|(_, pk)| pk).sum();
            let want: f64 = bins.iter().filter(|f| sel(f)).map(|&f| w(f)).sum();
            assert!((got / want - 1.0).abs() < 1e-4, "{m:?} band {}: {got} vs {want}", b.nominal);
        }
        // And its level is the report's over the played bands: on 5 Hz bins against the report's
        // 8.7 Hz Welch cells the band integrals differ in their edges only (0.1 dB allowed).
        println!("{m:?}: signal {:.3} dB, report {:.3} dB", sig.lw_played_db, sig.lw_report_db);
        assert!(
            (sig.lw_played_db - sig.lw_report_db).abs() < 0.1,
            "{m:?}: {} vs {}",
            sig.lw_played_db,
            sig.lw_report_db
        );
    }
}

#[test]
fn the_signals_are_deterministic_and_loop_without_a_seam() {
    let r = run();
    let (a, b) = (signals(&r), signals(&r));
    for m in Mechanism::ALL {
        let s = &a.signals[m].samples_sqrt_w;
        assert_eq!(s, &b.signals[m].samples_sqrt_w, "{m:?}: the same run gives the same samples");
        assert_eq!(
            s.len(),
            r.rough.force_n.len() - r.report.grid.grid.steps_per_bay,
            "{m:?}: one period is the record less a bay"
        );
        // The step from the last sample to the first is like any other step of the signal (the
        // signal is periodic with the loop): within 4 × the RMS step.
        let (wrap, rms_step) = seam(s.iter().map(|&v| v as f64).collect());
        assert!(wrap < 4.0 * rms_step, "{m:?}: seam {wrap} against the RMS step {rms_step}");
    }
    // The check can fail: a record of 10.5 cycles of a cosine ends at −1 where it starts at +1. As
    // recorded it loops with that jump (ringing at the seam after the band filter); made a loop by
    // the crossfade it does not.
    let (n, m, fs) = (3584usize, 128usize, 17_800.0);
    let x: Vec<f64> = (0..n).map(|j| (2.0 * PI * 10.5 * j as f64 / n as f64).cos()).collect();
    let band = |x: &[f64]| listening::filtered_history(x, 1.0 / fs, x.len(), 20.0, 5000.0, &|_| 1.0);
    let (wrap, rms_step) = seam(band(&x));
    assert!(wrap > 4.0 * rms_step, "as recorded: seam {wrap} against the RMS step {rms_step}");
    let (wrap, rms_step) = seam(band(&listening::looped(&x, m)));
    assert!(wrap < 4.0 * rms_step, "looped: seam {wrap} against the RMS step {rms_step}");
    // Another phase seed gives another signal of the same power.
    let n = 4000;
    let x = listening::synthesised(n, 16_000.0, 100.0, 2000.0, 1, &|_| 1e-4);
    let y = listening::synthesised(n, 16_000.0, 100.0, 2000.0, 2, &|_| 1e-4);
    assert_ne!(x, y);
    let ms = |v: &[f64]| v.iter().map(|a| a * a).sum::<f64>() / v.len() as f64;
    assert!((ms(&x) / ms(&y) - 1.0).abs() < 1e-12);
}

#[test]
fn bad_histories_are_refused_with_a_message() {
    let r = run();
    let smooth = r.ws.smooth_history(&r.params).expect("smooth").clone();
    let esd = r.ws.cached(&r.params).expect("tables").esd1;
    let mut nan = r.rough.clone();
    nan.force_n[100] = f64::NAN;
    let e = listening::build(&r.params, esd, &r.report, &nan, &smooth).expect_err("NaN").to_string();
    assert!(e.contains("time-domain force history holds a non-finite value at sample 100"), "{e}");
    let mut empty = smooth.clone();
    empty.force_n.clear();
    let e = listening::build(&r.params, esd, &r.report, &r.rough, &empty).expect_err("empty").to_string();
    assert!(e.contains("smooth-rail force history has 0 samples"), "{e}");
    let mut short = smooth.clone();
    short.force_n.truncate(1000);
    let e = listening::build(&r.params, esd, &r.report, &r.rough, &short).expect_err("short").to_string();
    assert!(e.contains("differ in length"), "{e}");
    let mut inf = r.rough.clone();
    inf.force_n[0] = f64::INFINITY;
    assert!(listening::build(&r.params, esd, &r.report, &inf, &smooth).is_err());
}
