//! Invariants and limits of the time-stepping loop (docs/theory.md §4, §12.3).

// Native only: for wasm32 (`wasm-pack test`, scripts/test-wasm.sh) this file compiles to nothing;
// the browser tests are tests/wasm.rs.
#![cfg(not(target_arch = "wasm32"))]

use rollnoise::model::Model;
use rollnoise::params::Params;
use rollnoise::simulation::{run, History};
use rollnoise::track::moving::{MovingIrfKey, MovingIrfTable};
use std::f64::consts::PI;

fn table(p: &Params) -> MovingIrfTable {
    MovingIrfTable::build(&MovingIrfKey::for_params(p), &mut |_| true).unwrap()
}

/// A position-independent ("uniformly supported") kernel: every load position gets the weights of
/// the bay average, so nothing varies along the track.
fn uniform(mut t: MovingIrfTable) -> MovingIrfTable {
    let n = t.weights.len();
    let lags = t.weights[0].len();
    let mean: Vec<f64> = (0..lags).map(|m| t.weights.iter().map(|w| w[m]).sum::<f64>() / n as f64).collect();
    for w in &mut t.weights {
        w.clone_from(&mean);
    }
    t
}

fn smooth_run(p: &Params, t: &MovingIrfTable, run_in: usize, recorded: usize) -> History {
    let rough = vec![0.0; run_in + recorded];
    run(&Model::new(p).unwrap().with_rigid_wheel(), t, &rough, run_in, recorded, &mut |_| true).unwrap()
}

fn rigid() -> Params {
    let mut p = Params::default();
    p.wheel.rigid = true;
    p
}

/// Mean contact force over whole bays equals the preload within 0.1 %, smooth and rough.
#[test]
fn mean_force_equals_preload_over_whole_bays() {
    let p = rigid();
    let t = table(&p);
    let (run_in, recorded) = Model::new(&p).unwrap().step_counts();
    let h = smooth_run(&p, &t, run_in, recorded);
    let mean = h.force_n.iter().sum::<f64>() / h.force_n.len() as f64;
    assert!((mean / p.wheel.preload_n - 1.0).abs() < 1e-3, "mean {mean}");
    let rough = Model::new(&p).unwrap().roughness_profile(run_in + recorded).unwrap();
    let h = run(&Model::new(&p).unwrap().with_rigid_wheel(), &t, &rough, run_in, recorded, &mut |_| true).unwrap();
    let mean = h.force_n.iter().sum::<f64>() / h.force_n.len() as f64;
    assert!((mean / p.wheel.preload_n - 1.0).abs() < 1e-3, "rough mean {mean}");
}

/// A smooth rail on a uniform track gives a constant force (to 1e-9 P): parametric excitation comes
/// only from the variation along the bay.
#[test]
fn smooth_rail_on_uniform_track_gives_constant_force() {
    let p = rigid();
    let t = uniform(table(&p));
    let h = smooth_run(&p, &t, 10 * 128, 20 * 128);
    let dev = h.force_n.iter().map(|f| (f - p.wheel.preload_n).abs()).fold(0.0, f64::max);
    assert!(dev < 1e-9 * p.wheel.preload_n, "max deviation {dev} N");
}

/// On the periodic track a smooth rail gives a steady, exactly bay-periodic force after the run-in:
/// its spectrum has only lines at v/L and harmonics (paper Fig. 7's lines at ≈139 Hz).
#[test]
fn smooth_rail_response_is_bay_periodic_after_run_in() {
    let p = rigid();
    let t = table(&p);
    let s = p.grid().steps_per_bay;
    let h = smooth_run(&p, &t, 35 * s, 20 * s);
    let amp = h.force_n.iter().map(|f| (f - p.wheel.preload_n).abs()).fold(0.0, f64::max);
    assert!(amp > 100.0, "parametric excitation must vary the force: {amp} N");
    let mismatch = (0..h.force_n.len() - s).map(|k| (h.force_n[k + s] - h.force_n[k]).abs()).fold(0.0, f64::max);
    assert!(mismatch < 1e-3 * amp, "not periodic: {mismatch} N vs amplitude {amp} N");
    // Energy at the harmonics of v/L: a DFT over whole bays puts it in bins that are multiples of
    // the bay count; everything else must be negligible.
    let n = h.force_n.len();
    let bays = n / s;
    let mean = h.force_n.iter().sum::<f64>() / n as f64;
    let (mut on, mut off) = (0.0, 0.0);
    for bin in 1..n / 2 {
        let (mut re, mut im) = (0.0, 0.0);
        for (k, f) in h.force_n.iter().enumerate() {
            let ph = 2.0 * PI * (bin * k) as f64 / n as f64;
            re += (f - mean) * ph.cos();
            im -= (f - mean) * ph.sin();
        }
        let e = re * re + im * im;
        if bin % bays == 0 {
            on += e
        } else {
            off += e
        }
    }
    assert!(off < 1e-6 * on, "off-harmonic energy fraction {}", off / on);
}

/// Linear limit: a tiny sinusoidal roughness on a uniform track gives the force amplitude of the
/// linear receptance formula `R/(α_r + α_w + 1/k_H)` with `α_w = −1/(M_w ω²)` (rigid wheel) and α_r
/// the receptance of the same causal kernel, within 0.5 dB.
#[test]
fn tiny_sinusoidal_roughness_matches_linear_receptance_formula() {
    let p = rigid();
    let t = uniform(table(&p));
    let s = p.grid().steps_per_bay;
    let dt = t.key.time_step_s;
    let recorded = 64 * s;
    let run_in = 35 * s;
    let hertz = rollnoise::contact::HertzContact::new(
        p.contact.youngs_modulus_pa,
        p.contact.poisson_ratio,
        p.wheel.radius_m,
        p.contact.rail_head_radius_m,
    )
    .unwrap();
    let k_h = hertz.linear_stiffness(p.wheel.preload_n);
    for cycles in [40usize, 320, 900, 2000] {
        let f = cycles as f64 / (recorded as f64 * dt);
        let amp = 1e-10;
        let rough: Vec<f64> = (0..run_in + recorded).map(|k| amp * (2.0 * PI * f * k as f64 * dt).sin()).collect();
        let h = run(&Model::new(&p).unwrap().with_rigid_wheel(), &t, &rough, run_in, recorded, &mut |_| true).unwrap();
        let (mut re, mut im) = (0.0, 0.0);
        for (k, fk) in h.force_n.iter().enumerate() {
            let ph = 2.0 * PI * (cycles * k) as f64 / recorded as f64;
            re += (fk - p.wheel.preload_n) * ph.cos();
            im += (fk - p.wheel.preload_n) * ph.sin();
        }
        let got = 2.0 * (re * re + im * im).sqrt() / recorded as f64;
        let omega = 2.0 * PI * f;
        let alpha_r = t.receptance(0, f);
        let alpha_w = -1.0 / (p.wheel.mass_kg * omega * omega);
        let want = amp / (alpha_r + alpha_w + 1.0 / k_h).norm();
        let d = 20.0 * (got / want).log10();
        assert!(d.abs() < 0.5, "f = {f:.0} Hz: {got:.4e} N vs linear {want:.4e} N ({d:.2} dB)");
    }
}

/// Results do not depend on the run-in: with 35 and 60 bays of run-in and the same roughness under
/// the recorded part, the recorded forces agree to 1e-4 P.
#[test]
fn results_do_not_depend_on_run_in() {
    let p = rigid();
    let t = table(&p);
    let s = p.grid().steps_per_bay;
    let recorded = 30 * s;
    let base = Model::new(&p).unwrap().roughness_profile(35 * s + recorded).unwrap();
    let mut longer = vec![0.0; 25 * s];
    longer.extend_from_slice(&base);
    let a = run(&Model::new(&p).unwrap().with_rigid_wheel(), &t, &base, 35 * s, recorded, &mut |_| true).unwrap();
    let b = run(&Model::new(&p).unwrap().with_rigid_wheel(), &t, &longer, 60 * s, recorded, &mut |_| true).unwrap();
    let dev = a.force_n.iter().zip(&b.force_n).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    assert!(dev < 1e-4 * p.wheel.preload_n, "max difference {dev} N");
}

/// Loss of contact for the whole run is reported as an error, not as a plot of zeros: a roughness
/// that drops away by 1 m after the run-in: the wheel, falling under P, cannot catch up within the
/// recorded 10 bays (≈ 0.07 s).
#[test]
fn loss_of_contact_is_reported() {
    let p = rigid();
    let t = table(&p);
    let s = p.grid().steps_per_bay;
    let rough: Vec<f64> = (0..12 * s).map(|k| if k < 2 * s { 0.0 } else { -1.0 }).collect();
    let e = run(&Model::new(&p).unwrap().with_rigid_wheel(), &t, &rough, 2 * s, 10 * s, &mut |_| true).unwrap_err();
    assert!(e.to_string().contains("lost contact"), "{e}");
}
