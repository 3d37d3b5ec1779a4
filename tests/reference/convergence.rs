//! Numerical convergence of the rolling simulation (docs/theory.md §12.3): halving the time step and doubling the
//! IRF length leave the third-octave contact-force levels unchanged within the stated tolerances.
//! Rough rail (TSI + 3 dB, seed 1), elastic rotating wheel: the reference run.

// Native only: for wasm32 (`wasm-pack test`, scripts/test-wasm.sh) this file compiles to nothing;
// the browser tests are tests/wasm.rs.
#![cfg(not(target_arch = "wasm32"))]

use rollnoise::model::Model;
use rollnoise::params::Params;
use rollnoise::simulation::run;
use rollnoise::spectrum::{band_mean_squares, level_db, third_octave_bands, welch_psd, Quantity};
use rollnoise::track::moving::{MovingIrfKey, MovingIrfTable};

/// Third-octave force levels (dB re 1 N) and band centres of one run; the Welch segment spans the
/// same time (4096 samples at 128 steps per bay) whatever the step.
fn force_bands(p: &Params) -> Vec<(f64, f64)> {
    let table = MovingIrfTable::build(&MovingIrfKey::for_params(p), &mut |_| true).unwrap();
    let (run_in, recorded) = Model::new(p).unwrap().step_counts();
    let rough = Model::new(p).unwrap().roughness_profile(run_in + recorded).unwrap();
    let h = run(&Model::new(p).unwrap(), &table, &rough, run_in, recorded, &mut |_| true).unwrap();
    let seg = 4096 * p.grid().steps_per_bay / 128;
    let psd = welch_psd(&h.force_n, 1.0 / h.time_step_s, seg).unwrap();
    let bands = third_octave_bands(100.0, 5000.0).unwrap();
    let ms = band_mean_squares(&psd.frequencies_hz, &psd.psd, &bands).unwrap();
    bands.iter().zip(ms).map(|(b, m)| (b.nominal, level_db(Quantity::Force, m))).collect()
}

fn worst(a: &[(f64, f64)], b: &[(f64, f64)], fmax: f64) -> (f64, f64) {
    a.iter().zip(b).filter(|(x, _)| x.0 <= fmax).map(|(x, y)| (x.0, (x.1 - y.1).abs())).fold((0.0, 0.0), |acc, v| {
        if v.1 > acc.1 {
            v
        } else {
            acc
        }
    })
}

/// Halving Δt (256 instead of 128 steps per bay; the roughness is the same realisation because its
/// bins lie at the same wavenumbers) changes the levels by ≤ 0.5 dB below 3 kHz.
#[test]
fn halving_the_time_step_changes_force_levels_less_than_half_a_db_below_3_khz() {
    let p = Params::default();
    let mut fine = p.clone();
    fine.simulation.steps_per_bay = Some(256);
    let (a, b) = (force_bands(&p), force_bands(&fine));
    let (f, d) = worst(&a, &b, 3000.0);
    eprintln!("Δt halving: worst {d:.3} dB at {f} Hz\n128: {a:?}\n256: {b:?}");
    assert!(d <= 0.5, "{d:.3} dB at {f} Hz");
}

/// Doubling the IRF length (0.05 → 0.1 s, transform step 10 → 5 Hz) changes the levels by ≤ 0.2 dB
/// from 100 Hz to 5 kHz (measured ≤ 0.01 dB).
#[test]
fn doubling_the_irf_length_changes_force_levels_less_than_a_fifth_of_a_db() {
    let p = Params::default();
    let mut long = p.clone();
    long.simulation.irf_length_s = Some(2.0 * p.grid().irf_length_s);
    long.simulation.irf_frequency_step_hz = Some(0.5 * p.grid().irf_frequency_step_hz);
    let (a, b) = (force_bands(&p), force_bands(&long));
    let (f, d) = worst(&a, &b, 5000.0);
    eprintln!("IRF doubling: worst {d:.3} dB at {f} Hz");
    assert!(d <= 0.2, "{d:.3} dB at {f} Hz");
}
