//! Tests of `contact` (Hertz, Johnson's elliptic solution, the step solver), `wheel` (receptances,
//! rotation, the exact first-order-hold recursion) and `roughness` (tables, filters, synthesis).

// Native only: for wasm32 (`wasm-pack test`, scripts/test-wasm.sh) this file compiles to nothing;
// the browser tests are tests/wasm.rs.
#![cfg(not(target_arch = "wasm32"))]

use num_complex::Complex64;
use rollnoise::contact::*;
use rollnoise::roughness::*;
use rollnoise::spectrum;
use rollnoise::wheel::*;
use std::f64::consts::PI;

const E: f64 = 210e9;
const NU: f64 = 0.3;
const RW: f64 = 0.46;
const RR: f64 = 0.30;
const P: f64 = 85e3;
const V: f64 = 300.0 / 3.6;

fn default_contact() -> HertzContact {
    HertzContact::new(E, NU, RW, RR).unwrap()
}

/// 8-point Gauss–Legendre on [a, b].
fn gl8(f: &dyn Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    const X: [f64; 4] =
        [0.183_434_642_495_649_8, 0.525_532_409_916_329, 0.796_666_477_413_626_7, 0.960_289_856_497_536_3];
    const W: [f64; 4] =
        [0.362_683_783_378_362, 0.313_706_645_877_887_3, 0.222_381_034_453_374_5, 0.101_228_536_290_376_3];
    let (c, h) = (0.5 * (a + b), 0.5 * (b - a));
    h * X.iter().zip(&W).map(|(x, w)| w * (f(c - h * x) + f(c + h * x))).sum::<f64>()
}

fn composite(f: &dyn Fn(f64) -> f64, a: f64, b: f64, panels: usize) -> f64 {
    let h = (b - a) / panels as f64;
    (0..panels).map(|i| gl8(f, a + i as f64 * h, a + (i + 1) as f64 * h)).sum()
}

// ----------------------------------------------------------------------------------------------
// Contact
// ----------------------------------------------------------------------------------------------

/// The AGM elliptic integrals against reference values (K, E at m = ½ from Γ(¼): Abramowitz &
/// Stegun Table 17.1), Legendre's relation `E K' + E' K − K K' = π/2` (an identity that an error in
/// either integral violates), and the small-m series of (K − E)/m. Tolerance 1e-12 as asked; the
/// AGM reaches ~1e-15.
#[test]
fn elliptic_integrals_match_reference_values_and_legendre_relation() {
    let el = complete_elliptic_integrals(0.5).unwrap();
    assert!((el.k - 1.854_074_677_301_371_9).abs() < 1e-12);
    assert!((el.e - 1.350_643_881_047_675_5).abs() < 1e-12);
    let mut worst = 0.0f64;
    for m in [1e-8, 0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99, 0.9999, 1.0 - 1e-8] {
        let a = complete_elliptic_integrals(m).unwrap();
        let b = complete_elliptic_integrals(1.0 - m).unwrap();
        let legendre = a.e * b.k + b.e * a.k - a.k * b.k;
        worst = worst.max((legendre - PI / 2.0).abs());
        assert!((legendre - PI / 2.0).abs() < 1e-12, "m = {m}: {legendre}");
        assert!((a.k - a.e - a.k_minus_e).abs() < 1e-14 * a.k);
    }
    let m = 1e-6;
    let s = complete_elliptic_integrals(m).unwrap().k_minus_e_over_m;
    let series = PI / 4.0 * (1.0 + 3.0 * m / 8.0 + 15.0 * m * m / 64.0);
    assert!((s / series - 1.0).abs() < 1e-14);
    println!("Legendre relation: worst error {worst:e}");
}

/// docs/theory.md §0.3: C_H ≈ 9.44e10 N/m^1.5 and k_H = 1.5 C_H^{2/3} P^{1/3} ≈ 1.37 GN/m at 85 kN, both
/// within 1 % (the model page quotes three significant figures).
#[test]
fn hertz_constant_and_linear_stiffness_match_model_defaults_within_one_percent() {
    let c = default_contact();
    let k_h = c.linear_stiffness(P);
    let el = c.ellipse(P);
    println!(
        "C_H = {:.6e} N/m^1.5, k_H(85 kN) = {:.6e} N/m, e² = {:.6}, a (along rail) = {:.4} mm, \
         b = {:.4} mm, p0 = {:.4} GPa, δ = {:.4} µm",
        c.constant(),
        k_h,
        c.eccentricity_squared(),
        el.half_length_along_rail_m * 1e3,
        el.half_width_across_rail_m * 1e3,
        el.max_pressure_pa * 1e-9,
        el.compression_m * 1e6
    );
    assert!((c.constant() / 9.44e10 - 1.0).abs() < 0.01);
    assert!((k_h / 1.37e9 - 1.0).abs() < 0.01);
    // Consistency: k_H is the slope of the Hertz law at δ(P), by central difference.
    let d = c.compression(P);
    let h = 1e-6 * d;
    let slope = (c.force(d + h) - c.force(d - h)) / (2.0 * h);
    assert!((slope / k_h - 1.0).abs() < 1e-8);
    // The wheel radius is larger than the rail-head radius, so the ellipse is longer along the rail.
    assert!(el.half_length_along_rail_m > el.half_width_across_rail_m);
}

/// Equal radii make a circular contact: two crossed cylinders of radius R are a sphere of radius R on
/// a plane, `f = (4/3) E* √R δ^{3/2}`, `a = (3PR/(4E*))^{1/3}` (Johnson eq. 4.22). Exact to round-off.
#[test]
fn circular_contact_reduces_to_sphere_on_a_plane() {
    let r = 0.4;
    let c = HertzContact::new(E, NU, r, r).unwrap();
    let e_star = E / (2.0 * (1.0 - NU * NU));
    assert!((c.constant() / (4.0 / 3.0 * e_star * r.sqrt()) - 1.0).abs() < 1e-12);
    let el = c.ellipse(P);
    let a = (3.0 * P * r / (4.0 * e_star)).cbrt();
    assert!((el.half_length_along_rail_m / a - 1.0).abs() < 1e-12);
    assert!((el.half_width_across_rail_m / a - 1.0).abs() < 1e-12);
}

/// An independent check of the elliptic solution without elliptic integrals: for the Hertz pressure
/// `p0 √(1 − x²/a² − y²/b²)` the surface approach and the curvatures of the gap are (Love's
/// potential, Johnson §3.7)
/// `δ = (p0 a b/2E*) ∫_0^∞ dw/√((a²+w)(b²+w)w)`, `A = (p0 a b/2E*) ∫_0^∞ dw/((a²+w)√((a²+w)(b²+w)w))`,
/// `B` likewise with `(b²+w)`. Evaluated by quadrature (w = s², s = b tan φ) from the computed a, b,
/// p0, they must return the input curvatures `1/(2R_w)`, `1/(2R_r)` and the computed δ, and
/// `P = (2/3)π a b p0`. Tolerance 1e-9 relative (the quadrature converges to ~1e-13).
#[test]
fn contact_ellipse_satisfies_the_hertz_displacement_integrals() {
    for (rw, rr) in [(RW, RR), (0.25, 0.8), (0.46, 0.12)] {
        let c = HertzContact::new(E, NU, rw, rr).unwrap();
        let el = c.ellipse(P);
        let (a, b) = (el.half_length_along_rail_m, el.half_width_across_rail_m);
        let e_star = c.effective_modulus();
        let k = el.max_pressure_pa * a * b / (2.0 * e_star);
        // ∫_0^∞ g(w) dw/√w = 2∫_0^∞ g(s²) ds, s = b tan φ.
        let int = |g: &dyn Fn(f64) -> f64| {
            let f = |phi: f64| {
                let s = b * phi.tan();
                2.0 * g(s * s) * b / (phi.cos() * phi.cos())
            };
            composite(&f, 0.0, PI / 2.0, 400)
        };
        let delta = k * int(&|w| 1.0 / ((a * a + w) * (b * b + w)).sqrt());
        let ca = k * int(&|w| 1.0 / ((a * a + w) * ((a * a + w) * (b * b + w)).sqrt()));
        let cb = k * int(&|w| 1.0 / ((b * b + w) * ((a * a + w) * (b * b + w)).sqrt()));
        assert!((delta / el.compression_m - 1.0).abs() < 1e-9, "δ {delta} vs {}", el.compression_m);
        assert!((ca * 2.0 * rw - 1.0).abs() < 1e-9, "A {ca} vs {}", 0.5 / rw);
        assert!((cb * 2.0 * rr - 1.0).abs() < 1e-9, "B {cb} vs {}", 0.5 / rr);
        assert!((2.0 / 3.0 * PI * a * b * el.max_pressure_pa / P - 1.0).abs() < 1e-12);
    }
}

/// Reference solution of `f = C_H (δ_free − α f)^{3/2}` by plain bisection on f ∈ [0, C_H δ_free^{3/2}].
fn bisect_step(c: &HertzContact, d_free: f64, alpha: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, c.force(d_free));
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid - c.force(d_free - alpha * mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The Newton step converges for every α0 ≥ 0 (from rigid to very soft surroundings), from no guess
/// and from bad guesses, to the bisection reference within twice the tolerance 1e-9·P (the stopping
/// test is on the last change, and Newton here converges quadratically, so the true error is far
/// smaller), within 30 iterations; and the returned compression satisfies `δ = δ_free − α0 f` (to
/// 1e-9 δ_free plus what the force tolerance allows), also where the force is far below the
/// tolerance (soft surroundings, tiny δ_free).
#[test]
fn contact_step_converges_for_any_compliance_and_matches_bisection() {
    let c = default_contact();
    let tol = 1e-9 * P;
    let mut max_it = 0;
    for alpha in [0.0, 1e-13, 1e-11, 1e-10, 7.3e-10, 1e-9, 1e-8, 1e-6, 1e-3] {
        for d_free in [1e-8, 1e-6, 3e-5, 9e-5, 2e-4, 1e-3] {
            // Guessed compressions: none, of a tiny force, of the preload, of an enormous force.
            for guess in [None, Some(1e-6), Some(P), Some(1e12)].map(|f| f.map(|f| c.compression(f))) {
                let s = c.solve_step(d_free, alpha, guess, tol, 30).unwrap();
                let reference = bisect_step(&c, d_free, alpha);
                assert!(s.in_contact);
                assert!(
                    (s.force_n - reference).abs() <= 2.0 * tol,
                    "α {alpha} δ {d_free}: {} vs {reference}",
                    s.force_n
                );
                assert!((s.compression_m - (d_free - alpha * s.force_n)).abs() <= alpha * 2.0 * tol + 1e-9 * d_free);
                max_it = max_it.max(s.iterations);
            }
        }
    }
    println!("contact step: at most {max_it} Newton iterations");
}

/// Loss of contact: δ_free ≤ 0 gives f = 0 without iterating; an impossible iteration budget is a
/// reported error, not a silent wrong force; invalid inputs are errors.
#[test]
fn loss_of_contact_and_failures_are_reported() {
    let c = default_contact();
    for d in [0.0, -1e-6] {
        let s = c.solve_step(d, 1e-9, Some(c.compression(P)), 1e-9 * P, 20).unwrap();
        assert_eq!((s.force_n, s.iterations, s.in_contact), (0.0, 0, false));
    }
    let e = c.solve_step(1e-3, 1e-6, None, 1e-12, 1).unwrap_err();
    assert!(matches!(e, ContactError::NotConverged { iterations: 1, .. }), "{e}");
    assert!(c.solve_step(1e-4, -1.0, None, 1.0, 10).is_err());
    assert!(c.solve_step(f64::NAN, 1e-9, None, 1.0, 10).is_err());
    assert!(HertzContact::new(E, 0.6, RW, RR).is_err());
    assert!(HertzContact::new(E, NU, -1.0, RR).is_err());
    assert_eq!(c.force(-1e-6), 0.0);
    assert!((c.force(c.compression(P)) / P - 1.0).abs() < 1e-14);
}

// ----------------------------------------------------------------------------------------------
// Wheel
// ----------------------------------------------------------------------------------------------

fn rotation() -> f64 {
    rotation_rad_s(V, RW)
}

/// FOH weight of lag m for an impulse response h: `∫ h(τ) Λ((mΔt − τ)/Δt) dτ`, by Gauss–Legendre on
/// each half of the hat (h is smooth there; 4 panels of 8 points per half resolve it to ~1e-16).
fn foh_weight(h: &dyn Fn(f64) -> f64, m: usize, dt: f64) -> f64 {
    let t = m as f64 * dt;
    let right = |tau: f64| h(tau) * (1.0 - (tau - t) / dt);
    let mut w = composite(&right, t, t + dt, 4);
    if m > 0 {
        let left = |tau: f64| h(tau) * (1.0 - (t - tau) / dt);
        w += composite(&left, t - dt, t, 4);
    }
    w
}

/// The exact modal recursion against direct convolution of a random force with the first-order-hold
/// weights of the analytic rotating IRF `Σ h_r(τ) cos(nΩτ)` (independent: closed-form complex
/// exponentials vs quadrature of the real formula). 3000 steps of Δt = L/(128 v); required 1e-9
/// relative to the response maximum (the recursion's round-off is ~1e-14).
#[test]
fn recursive_update_reproduces_direct_convolution_with_the_analytic_irf() {
    let modes = WheelModeTable::indicative().modes;
    let dt = 0.6 / (128.0 * V);
    let omega = rotation();
    let steps = 3000;
    let mut rng = SplitMix64::new(42);
    let force: Vec<f64> = (0..steps).map(|_| P * (1.0 + 0.2 * (rng.next_f64() - 0.5))).collect();
    let h = |tau: f64| rotating_elastic_irf(&modes, tau, omega);
    let weights: Vec<f64> = (0..steps).map(|m| foh_weight(&h, m, dt)).collect();
    let mut stepper = ElasticWheelStepper::new(&modes, omega, dt, 0.0).unwrap();
    assert!((stepper.instantaneous_compliance() / weights[0] - 1.0).abs() < 1e-10);
    let mut worst: f64 = 0.0;
    let mut peak: f64 = 0.0;
    for k in 0..steps {
        let predicted = stepper.history() + stepper.instantaneous_compliance() * force[k];
        let u = stepper.advance(force[k]);
        assert!((predicted - u).abs() <= 1e-12 * u.abs().max(1e-20));
        let direct: f64 = (0..=k).map(|m| weights[m] * force[k - m]).sum();
        worst = worst.max((u - direct).abs());
        peak = peak.max(direct.abs());
    }
    println!("modal recursion vs direct FOH convolution: max error / max response = {:e}", worst / peak);
    assert!(worst / peak < 1e-9);
}

/// Started in the rolling static state (f = P forever), the recursion stays exactly there, at
/// `P Σ_r Re H_r(nΩ)` — the zero-frequency value of the rotating receptance.
#[test]
fn static_rolling_state_is_a_fixed_point_of_the_recursion() {
    let modes = WheelModeTable::indicative().modes;
    let dt = 0.6 / (128.0 * V);
    let mut s = ElasticWheelStepper::new(&modes, rotation(), dt, P).unwrap();
    let u0 = rotating_elastic_receptance(&modes, 0.0, rotation()).re * P;
    assert!((s.displacement() / u0 - 1.0).abs() < 1e-12);
    for _ in 0..10_000 {
        s.advance(P);
    }
    assert!((s.displacement() / u0 - 1.0).abs() < 1e-11, "{} vs {u0}", s.displacement());
}

/// The rigid-mass FOH integration is exact for a linear force: against the closed-form motion under
/// `f(t) = P + g t` (`ÿ = −g t/M`, `y = −g t³/(6M)`), to round-off.
#[test]
fn rigid_mass_integration_is_exact_for_a_linear_force() {
    let (m, dt, g) = (600.0, 1e-4, 3e6);
    let mut w = RigidWheelStepper::new(m, P, dt, 0.0).unwrap();
    for k in 1..=500 {
        let t = k as f64 * dt;
        let predicted = w.history() + w.instantaneous_coefficient() * (P + g * t);
        let y = w.advance(P + g * t);
        assert!((predicted - y).abs() < 1e-18);
        // f = P before t = 0 and linear from there: y(t) = −g t³/(6M), v = −g t²/(2M).
        let exact = -g * t * t * t / (6.0 * m);
        assert!((y - exact).abs() < 1e-12 * exact.abs().max(1e-12), "{y} vs {exact}");
        assert!((w.velocity() + g * t * t / (2.0 * m)).abs() < 1e-12 * (g * t * t / (2.0 * m)));
    }
    assert!((w.instantaneous_coefficient() + dt * dt / (6.0 * m)).abs() < 1e-24);
}

/// Local maximum of |F| on [lo, hi] by a grid scan and golden-section refinement (Hz).
fn peak_in(f: &dyn Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    let n = 4000;
    let step = (hi - lo) / n as f64;
    let best = (0..=n).map(|i| lo + i as f64 * step).max_by(|a, b| f(*a).total_cmp(&f(*b))).unwrap();
    let (mut a, mut b) = (best - step, best + step);
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..100 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if f(c) > f(d) {
            b = d;
        } else {
            a = c;
        }
    }
    0.5 * (a + b)
}

/// Rotation splits each radial mode with n nodal diameters into two peaks at `f_r ± nΩ/2π`
/// (paper Fig. 6; nΩ/2π = n·28.8 Hz at 300 km/h): the peaks of |rotating receptance| are found
/// numerically within ±10 Hz of the prediction and must lie within a tenth of the mode's half-power
/// bandwidth `2ζ_r f_r` (0.19 … 0.94 Hz) of it: the damping shift `f_r(1 − √(1−2ζ²))` is < 0.01 Hz,
/// and the smooth background of the other modes and of the other half moves a peak by a small
/// fraction of its bandwidth, while the splitting itself is ≥ 28.8 Hz, 30 to 150 bandwidths. The
/// stationary receptance has its peak at f_r instead (same tolerance), and the n = 0 mode does not
/// split.
#[test]
fn rotating_receptance_peaks_split_by_plus_minus_n_omega() {
    let modes = WheelModeTable::indicative().modes;
    let omega = rotation();
    let split_hz = omega / (2.0 * PI);
    let rot = |f: f64| rotating_elastic_receptance(&modes, 2.0 * PI * f, omega).norm();
    let stat = |f: f64| elastic_receptance(&modes, 2.0 * PI * f).norm();
    let mut worst = 0.0f64;
    for m in &modes {
        let n = m.nodal_diameters as f64;
        for sign in [-1.0, 1.0] {
            let want = m.frequency_hz + sign * n * split_hz;
            let got = peak_in(&rot, want - 10.0, want + 10.0);
            let tol = 0.1 * 2.0 * m.damping_ratio * m.frequency_hz;
            worst = worst.max((got - want).abs() / tol);
            println!("n = {n}: peak {got:.4} Hz, expected {want:.4} Hz (tolerance {tol:.3} Hz)");
            assert!((got - want).abs() < tol, "n = {n}: peak {got} Hz, expected {want} Hz");
        }
        let got = peak_in(&stat, m.frequency_hz - 10.0, m.frequency_hz + 10.0);
        assert!((got - m.frequency_hz).abs() < 0.1 * 2.0 * m.damping_ratio * m.frequency_hz);
        if m.nodal_diameters > 0 {
            // Rotation removes the stationary peak: at f_r the rotating receptance is far below.
            assert!(rot(m.frequency_hz) < 0.1 * stat(m.frequency_hz));
        }
    }
    println!("rotating peaks: split n·{split_hz:.3} Hz, worst peak offset {worst:.3} of its tolerance");
}

/// The FFT of the sampled rotating impulse response equals the rotating receptance (the transform
/// pair of docs/theory.md §3). h is sampled at 262 144 Hz for 4 s (2^20 samples; the slowest mode decays
/// by e^{−23}). Since h(0) = 0 the rectangle rule is the trapezoid rule, and by Euler–Maclaurin
/// `Δτ Σ_j g(jΔτ) = ∫_0^∞ g − (Δτ²/12) g'(0) + (Δτ⁴/720) g'''(0) − …` for `g = h e^{−iωτ}`; the two
/// endpoint terms are added back with the Taylor coefficients of each mode's IRF at τ = 0
/// (`h_r cos(nΩτ) = τ/m − aτ²/m + (a²/2 − ω_d²/6 − n²Ω²/2)τ³/m + …`, `a = ζω_r`), written out
/// here independently of the library. Required: `|H_fft − H| ≤ 1e-7 |H|` from 50 Hz to 8 kHz,
/// including peaks and antiresonances: the next Euler–Maclaurin term, `(Δτ⁶/30240)·5ω⁴ Σ 1/m_r`, is
/// about 1e-8 |H| at 8 kHz (without the endpoint terms the error is 3 % at the deepest
/// antiresonance; with the first only, 1e-5). A wrong sign of nΩ, a missing ½ or a wrong pole
/// breaks it by O(1).
#[test]
fn fft_of_rotating_irf_matches_rotating_receptance() {
    let modes = WheelModeTable::indicative().modes;
    let omega = rotation();
    let n = 1usize << 20;
    let fs = 262_144.0;
    let dtau = 1.0 / fs;
    let mut buf: Vec<Complex64> =
        (0..n).map(|j| Complex64::new(rotating_elastic_irf(&modes, j as f64 * dtau, omega) * dtau, 0.0)).collect();
    rollnoise::numerics::fft_forward(n).process(&mut buf);
    // Taylor coefficients at τ = 0: h' (= Σ 1/m), h'', h'''.
    let (mut d1, mut d2, mut d3) = (0.0, 0.0, 0.0);
    for m in &modes {
        let a = m.damping_ratio * 2.0 * PI * m.frequency_hz;
        let b = m.omega_damped();
        let s = m.nodal_diameters as f64 * omega;
        d1 += 1.0 / m.modal_mass_kg;
        d2 += -2.0 * a / m.modal_mass_kg;
        d3 += (3.0 * a * a - b * b - 3.0 * s * s) / m.modal_mass_kg;
    }
    let correction = |w: f64| {
        let g3 = Complex64::new(d3 - 3.0 * w * w * d1, -3.0 * w * d2);
        dtau * dtau / 12.0 * d1 - dtau.powi(4) / 720.0 * g3
    };
    let df = fs / n as f64;
    let mut worst = 0.0f64;
    let mut worst_raw = 0.0f64;
    for k in ((50.0 / df) as usize..=(8000.0 / df) as usize).step_by(3) {
        let f = k as f64 * df;
        let h = rotating_elastic_receptance(&modes, 2.0 * PI * f, omega);
        worst_raw = worst_raw.max((buf[k] - h).norm() / h.norm());
        let err = (buf[k] + correction(2.0 * PI * f) - h).norm() / h.norm();
        worst = worst.max(err);
    }
    println!(
        "FFT of rotating IRF vs receptance: worst relative error {worst:e} ({worst_raw:e} before the endpoint terms)"
    );
    assert!(worst < 1e-7);
}

/// The elastic wheel below 1.5 kHz (docs/theory.md §0.3, paper §4.1: "below 1500 Hz … the frequency response
/// for the wheel is flat, where a lumped mass model of the wheel probably also would work fine").
///
/// With radial modes from 1.85 kHz and modal masses of hundreds of kg (the indicative set), the
/// elastic part is *not* small against the mass line `1/(M_w ω²)` all the way to 1.5 kHz (it crosses
/// it near 800 Hz); what holds, and what the lumped-mass argument needs, is: (1) no resonance below
/// 1.5 kHz: |α_el| rises monotonically and stays within 6 dB of its static value; (2) it stays below
/// 20 % of the contact-spring compliance 1/k_H, the smallest compliance it is added to in
/// `α_r + α_w + 1/k_H`; (3) below 250 Hz it is below 10 % of the mass line (mass-like).
#[test]
fn elastic_wheel_is_flat_and_small_below_1500_hz() {
    let modes = WheelModeTable::indicative().modes;
    let k_h = default_contact().linear_stiffness(P);
    let m_w = 600.0;
    let static_c = elastic_receptance(&modes, 0.0).re;
    let mut prev = 0.0;
    let mut worst_vs_contact = 0.0f64;
    let mut crossover = None;
    for i in 1..=1500 {
        let f = i as f64;
        let w = 2.0 * PI * f;
        let a = elastic_receptance(&modes, w).norm();
        let mass = 1.0 / (m_w * w * w);
        assert!(a >= prev, "not monotonic at {f} Hz");
        assert!(a < 2.0 * static_c, "more than 6 dB above static at {f} Hz");
        worst_vs_contact = worst_vs_contact.max(a * k_h);
        if f <= 250.0 {
            assert!(a < 0.1 * mass, "not mass-like at {f} Hz");
        }
        if crossover.is_none() && a > mass {
            crossover = Some(f);
        }
        prev = a;
    }
    assert!(worst_vs_contact < 0.2);
    let at = |f: f64| elastic_receptance(&modes, 2.0 * PI * f).norm();
    println!(
        "elastic wheel: static {static_c:.3e} m/N; at 1.5 kHz {:.3e} m/N = {:.3} of 1/k_H and {:.2} of the mass line; \
         elastic part exceeds the mass line from {:?} Hz",
        at(1500.0),
        at(1500.0) * k_h,
        at(1500.0) * m_w * (2.0 * PI * 1500.0f64).powi(2),
        crossover
    );
    // The full stationary receptance is the sum (rigid + elastic), as docs/theory.md §6 uses it.
    let w = 2.0 * PI * 700.0;
    let total = point_receptance(m_w, &modes, w);
    assert!((total - rigid_receptance(m_w, w) - elastic_receptance(&modes, w)).norm() < 1e-25);
}

// ----------------------------------------------------------------------------------------------
// Roughness
// ----------------------------------------------------------------------------------------------

fn dx() -> f64 {
    0.6 / 128.0
}

/// The ISO 3095 / TSI spectrum is the table of docs/theory.md §0.3, with its offset, flat 17.1 dB from 2000
/// to 400 mm and the CNOSSOS class E extension.
#[test]
fn iso3095_spectrum_is_the_model_table_with_offset() {
    let b = RoughnessBands::iso3095(3.0);
    let w = b.wavelengths_mm();
    let l = b.levels_db();
    assert_eq!(w.len(), 35);
    let want = [
        (2000.0, 20.1),
        (400.0, 20.1),
        (315.0, 18.0),
        (100.0, 7.9),
        (31.5, -2.0),
        (10.0, -5.0),
        (3.15, -8.0),
        (2.5, -8.6),
        (1.0, -11.0),
        (0.8, -11.0),
    ];
    for (wl, lev) in want {
        let i = w.iter().position(|x| *x == wl).unwrap();
        assert!((l[i] - lev).abs() < 1e-12, "{wl} mm: {} vs {lev}", l[i]);
    }
    assert!(RoughnessBands::smooth().bands().is_empty());
}

/// CNOSSOS-EU A3 (920 mm): the tabulated rows at 50 and 100 kN, linear interpolation in dB between
/// them (85 kN = 0.3·A50 + 0.7·A100), held beyond the table; spot values of the transcription.
#[test]
fn cnossos_filter_interpolates_linearly_in_load_between_the_50_and_100_kn_rows() {
    let band = |mm: f64| wavenumber_band_index(mm).unwrap();
    assert_eq!(cnossos_contact_filter_db(50e3, band(16.0)), Some(-12.0));
    assert_eq!(cnossos_contact_filter_db(100e3, band(16.0)), Some(-16.7));
    assert_eq!(cnossos_contact_filter_db(100e3, band(0.8)), Some(-30.2));
    assert_eq!(cnossos_contact_filter_db(50e3, band(2000.0)), Some(0.0));
    assert_eq!(cnossos_contact_filter_db(25e3, band(10.0)), Some(-16.8));
    let got = cnossos_contact_filter_db(85e3, band(16.0)).unwrap();
    assert!((got - (0.3 * -12.0 + 0.7 * -16.7)).abs() < 1e-12);
    assert_eq!(cnossos_contact_filter_db(150e3, band(16.0)), Some(-16.7));
    assert_eq!(cnossos_contact_filter_db(85e3, 40), None);
    // Monotone in load and never positive, at every band.
    for n in FIRST_BAND..=LAST_BAND {
        let a50 = cnossos_contact_filter_db(50e3, n).unwrap();
        let a85 = cnossos_contact_filter_db(85e3, n).unwrap();
        let a100 = cnossos_contact_filter_db(100e3, n).unwrap();
        assert!(a100 <= a85 + 1e-12 && a85 <= a50 + 1e-12 && a50 <= 0.0);
    }
}

/// The analytic filter `3 j1(x)/x`: 1 at x → 0, equal to the closed form on both sides of the series
/// switch, zero at the first root of tan x = x (4.493409457909064), and its band value is the band
/// mean of |H|².
#[test]
fn analytic_contact_filter_is_three_j1_over_x() {
    let closed = |x: f64| 3.0 * (x.sin() - x * x.cos()) / (x * x * x);
    for x in [0.2999, 0.3001, 1.0, 5.0, 20.0] {
        assert!((analytic_contact_filter_amplitude(x) - closed(x)).abs() < 1e-12);
    }
    assert!((analytic_contact_filter_amplitude(1e-9) - 1.0).abs() < 1e-15);
    assert!(analytic_contact_filter_amplitude(4.493_409_457_909_064).abs() < 1e-14);
    let a = default_contact().ellipse(P).half_length_along_rail_m;
    let f = ContactFilter::Analytic { half_length_m: a };
    let b = wavenumber_band(wavenumber_band_index(10.0).unwrap());
    let mean = composite(&|k: f64| analytic_contact_filter_amplitude(2.0 * PI * k * a).powi(2), b.lower, b.upper, 200)
        / (b.upper - b.lower);
    assert!((f.band_attenuation_db(b.index) - 10.0 * mean.log10()).abs() < 1e-9);
    println!(
        "analytic filter (a = {:.3} mm): 100 mm {:.2} dB, 31.5 mm {:.2} dB, 10 mm {:.2} dB; CNOSSOS 85 kN: {:.2}, {:.2}, {:.2} dB",
        a * 1e3,
        f.band_attenuation_db(wavenumber_band_index(100.0).unwrap()),
        f.band_attenuation_db(wavenumber_band_index(31.5).unwrap()),
        f.band_attenuation_db(b.index),
        cnossos_contact_filter_db(P, wavenumber_band_index(100.0).unwrap()).unwrap(),
        cnossos_contact_filter_db(P, wavenumber_band_index(31.5).unwrap()).unwrap(),
        cnossos_contact_filter_db(P, b.index).unwrap(),
    );
}

/// Each band's mean square `10^(L/10)` µm² is spread evenly over its wavenumber width: the density is
/// constant inside, zero outside the 2000 … 0.8 mm bands, and integrates back to the band mean square
/// (exact to round-off with no filter; with CNOSSOS the band level drops by exactly A_n).
#[test]
fn band_mean_square_is_spread_evenly_over_the_band() {
    let bands = RoughnessBands::iso3095(3.0);
    let psd = RoughnessPsd::new(&bands, ContactFilter::None);
    for (n, l) in bands.bands() {
        let b = wavenumber_band(*n);
        let ms = spectrum::from_level_db(spectrum::Quantity::Roughness, *l);
        assert!((psd.band_mean_square(*n) / ms - 1.0).abs() < 1e-12);
        let d0 = psd.density(b.lower * 1.0001);
        let d1 = psd.density(b.upper * 0.9999);
        assert!((d0 - d1).abs() <= 1e-15 * d0 && (d0 * (b.upper - b.lower) / ms - 1.0).abs() < 1e-12);
    }
    let first = wavenumber_band(FIRST_BAND);
    assert_eq!(psd.density(first.lower * 0.999), 0.0, "nothing beyond the 2000 mm band");
    assert_eq!(psd.density(wavenumber_band(LAST_BAND).upper * 1.001), 0.0);
    let filtered = RoughnessPsd::new(&bands, ContactFilter::Cnossos { wheel_load_n: P });
    for (n, l) in filtered.band_levels_db() {
        let l0 = bands.bands().iter().find(|b| b.0 == n).unwrap().1;
        assert!((l - (l0 + cnossos_contact_filter_db(P, n).unwrap())).abs() < 1e-10);
    }
}

/// `S_rr(f) = S_κ(f/v)/v`: the frequency PSD integrated over `[v κ_lo, v κ_hi]` on a fine grid
/// returns the band mean square (midpoint rule on a piecewise-smooth density; 1e-6 relative with
/// 20 000 points per band), and the band mean square at f_c = v/λ_c is the same number.
#[test]
fn frequency_psd_is_wavenumber_psd_over_speed() {
    let c = default_contact();
    let a = c.ellipse(P).half_length_along_rail_m;
    for filter in
        [ContactFilter::None, ContactFilter::Cnossos { wheel_load_n: P }, ContactFilter::Analytic { half_length_m: a }]
    {
        let psd = RoughnessPsd::new(&RoughnessBands::iso3095(3.0), filter);
        for mm in [1000.0, 63.0, 20.0] {
            let b = wavenumber_band(wavenumber_band_index(mm).unwrap());
            let (lo, hi) = (V * b.lower, V * b.upper);
            let n = 20_000;
            let h = (hi - lo) / n as f64;
            let sum: f64 = (0..n).map(|i| psd.frequency_density(lo + (i as f64 + 0.5) * h, V) * h).sum();
            let ms = psd.band_mean_square(b.index);
            assert!((sum / ms - 1.0).abs() < 1e-6, "{mm} mm: {sum} vs {ms}");
            assert!((psd.frequency_band_mean_square(lo, hi, V) / ms - 1.0).abs() < 1e-12);
            assert!((psd.frequency_density(V * b.centre, V) - psd.density(b.centre) / V).abs() < 1e-30);
        }
    }
}

/// A synthesised profile reproduces the filtered target band levels within ±0.5 dB in every band the
/// run resolves (wavelength between 4 dx and length/8), for short (19 m) and long (614 m) profiles
/// and all three filters; its variance equals the PSD integrated over the represented wavenumbers
/// (energy conservation of the partial-bin weighting, 1e-10); amplitudes are deterministic, so a
/// different seed changes the samples but not the band levels (1e-9 dB).
#[test]
fn synthesised_profile_reproduces_target_band_levels_within_half_db() {
    let c = default_contact();
    let a = c.ellipse(P).half_length_along_rail_m;
    for samples in [1usize << 12, 1 << 14, 1 << 17] {
        for filter in [
            ContactFilter::None,
            ContactFilter::Cnossos { wheel_load_n: P },
            ContactFilter::Analytic { half_length_m: a },
        ] {
            let psd = RoughnessPsd::new(&RoughnessBands::iso3095(3.0), filter);
            let prof = psd.synthesize(dx(), samples, 7).unwrap();
            assert_eq!(prof.samples_m.len(), samples);
            let length = prof.period_m();
            let target = psd.band_levels_db();
            let resolved: Vec<(i32, f64)> = target
                .iter()
                .copied()
                .filter(|(n, _)| {
                    let lambda = 1.0 / wavenumber_band(*n).centre;
                    lambda >= 4.0 * dx() && lambda <= length / 8.0
                })
                .collect();
            let idx: Vec<i32> = resolved.iter().map(|b| b.0).collect();
            let got = prof.band_levels_db(&idx).unwrap();
            let mut worst = 0.0f64;
            for ((n, want), g) in resolved.iter().zip(&got) {
                worst = worst.max((g - want).abs());
                assert!((g - want).abs() <= 0.5, "N = {samples}, {filter:?}, band {n}: {g:.3} vs {want:.3} dB");
            }
            println!(
                "profile N = {samples} ({length:.1} m), {filter:?}: {} bands {:.0}…{:.1} mm, worst band error {worst:.3} dB",
                idx.len(),
                wavenumber_band(idx[0]).nominal_wavelength_mm(),
                wavenumber_band(*idx.last().unwrap()).nominal_wavelength_mm()
            );
            // Parseval / energy: variance = ∫ S over [Δκ/2, (N/2 − ½)Δκ].
            let dk = 1.0 / length;
            let var = prof.samples_m.iter().map(|r| r * r).sum::<f64>() / samples as f64;
            let want = psd.integral(0.5 * dk, (samples as f64 / 2.0 - 0.5) * dk);
            assert!((var / want - 1.0).abs() < 1e-10, "variance {var} vs {want}");
            // Deterministic amplitudes: another seed, other samples, the same band levels.
            let other = psd.synthesize(dx(), samples, 8).unwrap();
            assert!(other.samples_m != prof.samples_m);
            for (g1, g2) in got.iter().zip(other.band_levels_db(&idx).unwrap()) {
                assert!((g1 - g2).abs() < 1e-9);
            }
        }
    }
}

/// The same seed gives the same profile (reproducible runs); a smooth rail gives zeros.
#[test]
fn synthesis_is_reproducible_and_smooth_rail_is_zero() {
    let psd = RoughnessParams::default().psd(P, default_contact().ellipse(P).half_length_along_rail_m).unwrap();
    let a = psd.synthesize(dx(), 5000, 3).unwrap();
    let b = psd.synthesize(dx(), 5000, 3).unwrap();
    assert_eq!(a, b);
    assert_eq!(a.samples_m.len(), 8192);
    let smooth = RoughnessParams { spectrum: RoughnessSpectrumKind::Smooth, ..Default::default() };
    let z = smooth.psd(P, 0.007).unwrap().synthesize(dx(), 1024, 3).unwrap();
    assert!(z.samples_m.iter().all(|r| *r == 0.0));
}

/// User spectra: bands map to wavelength band numbers, order does not matter, and bad input is named.
#[test]
fn custom_spectrum_is_validated() {
    let b = RoughnessBands::from_wavelengths_mm(&[10.0, 100.0, 31.5], &[-5.0, 5.0, 0.0]).unwrap();
    assert_eq!(b.wavelengths_mm(), vec![100.0, 31.5, 10.0]);
    assert!(RoughnessBands::from_wavelengths_mm(&[3000.0], &[0.0]).is_err(), "beyond 2000 mm");
    assert!(RoughnessBands::from_wavelengths_mm(&[110.0], &[0.0]).is_err(), "not a band centre");
    assert!(RoughnessBands::from_wavelengths_mm(&[100.0, 100.0], &[0.0, 1.0]).is_err());
    assert!(RoughnessBands::from_wavelengths_mm(&[100.0], &[]).is_err());
    let p = RoughnessParams { offset_db: f64::NAN, ..Default::default() };
    assert!(p.validate().unwrap_err().to_string().contains("roughness.offset_db"));
    let json = serde_json::to_string(&RoughnessParams::default()).unwrap();
    assert!(json.contains("\"contact_filter\":\"cnossos\"") && json.contains("\"spectrum\":\"iso3095\""), "{json}");
}
