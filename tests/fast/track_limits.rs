//! Closed-form limits and exact properties of the Floquet Green's function of `rollnoise::track`
//! (docs/theory.md §1). Every expected value is computed here from its formula; the crate contributes only
//! the damping law `stiffness_factor` (via tests/common) and the quantities under test.

// Native only: for wasm32 (`wasm-pack test`, scripts/test-wasm.sh) this file compiles to nothing;
// the browser tests are tests/wasm.rs.
#![cfg(not(target_arch = "wasm32"))]

use crate::common::*;
use rollnoise::params::{DampingModel, Params};
use rollnoise::track::Track;
use std::f64::consts::PI;

const L: f64 = 0.6;

fn both_laws() -> [DampingModel; 2] {
    [DampingModel::Hysteretic, DampingModel::Viscous]
}

/// Free beam `G∞(u) = −(i e^{−ik|u|} + e^{−k|u|}) / (4 EI* k³)` (docs/theory.md §1), k the fourth root of
/// `m ω² / EI*` with Re k > 0, Im k ≤ 0.
fn free_beam(r: &Reference, u: f64) -> C {
    let i = C::new(0.0, 1.0);
    let u = u.abs();
    -(i * (-i * r.k * u).exp() + (-r.k * u).exp()) / (4.0 * r.ei * r.k * r.k * r.k)
}

// ---------------------------------------------------------------------------------------------------
// (a) Free-beam limit
// ---------------------------------------------------------------------------------------------------

/// Table 1 with the damping law and the pad stiffness set directly. The limits below go outside
/// the calculator's accepted ranges on purpose (pads of 1 N/m, supports every 5 cm, loss factors of
/// 1e-6): `Track` is defined for any positive, finite parameters, and these are limits of its
/// model, not inputs a user can give, so the parameter sets are not validated.
fn with_pad(model: DampingModel, kp: f64) -> Params {
    let mut p = Params::default();
    p.damping.model = model;
    p.support.pad_stiffness_n_m = kp;
    p
}

const FREE_BEAM_FREQS: [f64; 6] = [20.0, 90.0, 400.0, 1110.0, 2500.0, 5000.0];
const FREE_BEAM_POSITIONS: [(f64, f64); 6] =
    [(0.0, 0.0), (0.3, 0.3), (0.1, 0.45), (1.9, 0.2), (-2.75, 0.0), (3.3, 0.3)];

/// Accuracy floor of the crate's Floquet transforms: `FLOQUET_TOLERANCE` = 1e-8 relative, applied to
/// intermediate terms of the size of |G∞(0)| (with weak supports the pole part and the rest of the
/// support sum are each of that size and cancel); 2× for margin. Measured ≤ 6e-9.
const TRANSFORM_FLOOR: f64 = 2e-8;

/// Born-series bookkeeping for weak supports, all from the free beam (positions in m):
/// `S(x) = Σ_n |G∞(x − nL)|`, `β = |K_s| max(S(0), S(x0))` (the contraction factor of the support
/// system `y = y⁰ − K_s T y`), `Y0 = max_n |G∞(nL − x0)|`, and the first Born term
/// `B1 = Σ_n G∞(nL − x0) G∞(x − nL)`. The sums are truncated where the terms fall below e^{−32}.
struct Born {
    beta: f64,
    s_x: f64,
    y0: f64,
    b1: C,
}

fn born(r: &Reference, x: f64, x0: f64) -> Born {
    let decay_per_bay = (C::new(0.0, 1.0) * r.k).re.min(r.k.re) * L;
    let nmax = (32.0 / decay_per_bay).ceil() as i64 + 10;
    let ns = || (-nmax..=nmax).map(|n| n as f64 * L);
    let s_at = |u: f64| ns().map(|nl| free_beam(r, u - nl).norm()).sum::<f64>();
    Born {
        beta: r.ks.norm() * s_at(0.0).max(s_at(x0)),
        s_x: s_at(x),
        y0: ns().map(|nl| free_beam(r, nl - x0).norm()).fold(0.0, f64::max),
        b1: ns().map(|nl| free_beam(r, nl - x0) * free_beam(r, x - nl)).sum(),
    }
}

/// Supports made negligible (K_p = 1 N/m, set directly): the Floquet Green's function must reduce to
/// the free beam of docs/theory.md §1. Rigorous bound on the support correction: with `y_n = G(nL|x0)`,
/// `|y|∞ ≤ Y0/(1 − β)`, so `|G − G∞| = |K_s Σ y_n G∞(x − nL)| ≤ |K_s| S(x) Y0/(1 − β)`; allowed that
/// plus the transforms' floor. Measured ≤ ~1e-6 of |G∞(0)| (at 20 Hz); the bound is ≤ ~1e-4.
/// This limit exercises the analytic treatment of the free-beam poles that `1/D` does not cancel:
/// their residues grow like 1/K_s, and a wrong residue would leave an error of the order of G∞.
///
/// The viscous law is checked from 90 Hz up here; from 20 Hz, where the least attenuated wave
/// decays by only 4e-5 Np per bay, in `free_beam_limit_holds_when_the_least_attenuated_wave_barely_decays`.
#[test]
fn negligible_supports_give_the_free_beam() {
    free_beam_limit(&[(DampingModel::Hysteretic, 20.0), (DampingModel::Viscous, 90.0)]);
}

/// Viscous law, K_p = 1 N/m, 20 Hz: Re γ1 = 4.2e-5 per bay. A θ grid that had to resolve this
/// wave would need ~4.4e5 samples (an earlier version capped N at 65536 and was 9.4 % of |G∞(0)|
/// off); the Floquet poles are now subtracted analytically, so the limit must hold here too:
/// G(0|0) = −1.8544e-7 − 1.8540e-7i m/N (free beam), support correction bounded by 0.9 %.
#[test]
fn free_beam_limit_holds_when_the_least_attenuated_wave_barely_decays() {
    free_beam_limit(&[(DampingModel::Viscous, 20.0)]);
}

/// The free-beam check for each (damping law, lowest frequency) pair, over `FREE_BEAM_FREQS` from
/// that frequency up.
fn free_beam_limit(laws: &[(DampingModel, f64)]) {
    let mut worst = 0.0f64;
    for &(model, f_lowest) in laws {
        let p = with_pad(model, 1.0);
        let track = Track::new(&p);
        for &f in FREE_BEAM_FREQS.iter().filter(|&&f| f >= f_lowest) {
            let r = Reference::new(&p, f);
            let table = track.at(f).floquet(6);
            let scale = free_beam(&r, 0.0).norm();
            for &(x, x0) in &FREE_BEAM_POSITIONS {
                let b = born(&r, x, x0);
                assert!(b.beta < 0.5, "{model:?} {f} Hz: supports not weak (β = {})", b.beta);
                let g = table.green(x, x0);
                let g0 = free_beam(&r, x - x0);
                let bound = r.ks.norm() * b.s_x * b.y0 / (1.0 - b.beta) + TRANSFORM_FLOOR * scale;
                let e = (g - g0).norm() / scale;
                worst = worst.max(e);
                assert!(
                    (g - g0).norm() <= bound && e < 1e-3,
                    "{model:?} {f} Hz, G({x}|{x0}) = {g} vs free beam {g0} ({e:.1e} of |G∞(0)|, bound {:.1e})",
                    bound / scale
                );
            }
        }
    }
    println!("free-beam limit (K_p = 1 N/m): max |G − G∞|/|G∞(0)| = {worst:.2e}");
}

/// Weak supports (K_p = 1e3 N/m): the deviation from the free beam must be the first Born term
/// `G_B1 = G∞(x − x0) − K_s B1`, summed directly here. Rigorous bound on the rest (the second and
/// higher Born terms): `δ = y − y⁰` has `|δ|∞ ≤ β Y0/(1 − β)`, so
/// `|G − G_B1| = |K_s Σ δ_n G∞(x − nL)| ≤ |K_s| S(x) β Y0/(1 − β)`; allowed that plus the
/// transforms' floor. Where this allowance is below a tenth of the Born term itself (β small enough:
/// above ~300 Hz here, ≥ 20 of the 66 checks), the test proves the support sum (its size, phase and
/// dependence on source and receiver position), not just the free-beam term; elsewhere it is the
/// weaker bound above.
#[test]
fn weak_supports_give_free_beam_plus_first_born_term() {
    let mut worst = 0.0f64;
    let mut meaningful = 0;
    // Viscous from 90 Hz up: at 20 Hz its rail barely damps (β ≈ 9 > 1, no bound), and the Born sums
    // would need ~1e6 bays.
    for (model, f_lowest) in [(DampingModel::Hysteretic, 20.0), (DampingModel::Viscous, 90.0)] {
        let p = with_pad(model, 1e3);
        let track = Track::new(&p);
        for &f in FREE_BEAM_FREQS.iter().filter(|&&f| f >= f_lowest) {
            let r = Reference::new(&p, f);
            let table = track.at(f).floquet(6);
            let scale = free_beam(&r, 0.0).norm();
            for &(x, x0) in &FREE_BEAM_POSITIONS {
                let b = born(&r, x, x0);
                if b.beta >= 0.5 {
                    continue;
                }
                let g = table.green(x, x0);
                let g0 = free_beam(&r, x - x0);
                let g1 = g0 - r.ks * b.b1;
                let allowed = r.ks.norm() * b.s_x * b.beta * b.y0 / (1.0 - b.beta) + TRANSFORM_FLOOR * scale;
                let e = (g - g1).norm() / (g1 - g0).norm();
                if allowed < 0.1 * (g1 - g0).norm() {
                    meaningful += 1;
                    worst = worst.max(e);
                }
                assert!(
                    (g - g1).norm() <= allowed,
                    "{model:?} {f} Hz, G({x}|{x0}): Floquet {g}, free beam {g0}, first Born {g1}: \
                     |G − G_B1| / |G_B1 − G∞| = {e:.2e}, allowed {:.2e}",
                    allowed / (g1 - g0).norm()
                );
            }
        }
    }
    println!("weak supports (K_p = 1e3 N/m): {meaningful} checks resolve the Born term; there max |G − G_B1|/|G_B1 − G∞| = {worst:.2e}");
    assert!(meaningful >= 20, "only {meaningful} checks resolve the Born term");
}

// ---------------------------------------------------------------------------------------------------
// (b) Uniform-support (Winkler) limit
// ---------------------------------------------------------------------------------------------------

/// Winkler beam `EI* y'''' + (s − m ω²) y = δ(x − x0)`: `G_W(u) = −(i e^{−iλ|u|} + e^{−λ|u|}) /
/// (4 EI* λ³)` with `λ⁴ = (m ω² − s)/EI*` and λ the root with Re λ > 0, Im λ < 0 (both waves decay
/// away from the force). Derivation: for u ≠ 0 the solutions are `e^{±iλu}, e^{±λu}`; evenness gives
/// `y'(0+) = 0`, i.e. `−iλA − λB = 0`, and the force gives the shear jump `2 EI* y'''(0+) = 1`,
/// i.e. `2EI*(iλ³A − λ³B) = 1`, so `A = −i/(4EI*λ³)`, `B = −1/(4EI*λ³)`.
fn winkler(ei: C, m: f64, s: C, omega: f64, u: f64) -> C {
    let lam = decaying_fourth_root((m * omega * omega - s) / ei);
    let i = C::new(0.0, 1.0);
    let u = u.abs();
    -(i * (-i * lam * u).exp() + (-lam * u).exp()) / (4.0 * ei * lam * lam * lam)
}

/// Table 1 with the supports smeared to spacing `l`: K_p/L, K_b/L and M_s/L held at their Table-1
/// values per metre.
fn smeared(model: DampingModel, l: f64) -> Params {
    let mut p = Params::default();
    p.damping.model = model;
    let r = l / p.support.spacing_m;
    p.support.spacing_m = l;
    p.support.pad_stiffness_n_m *= r;
    p.support.ballast_stiffness_n_m *= r;
    p.support.sleeper_mass_kg *= r;
    p
}

/// Largest relative difference between the Floquet and the Winkler Green's function for supports at
/// spacing l, over 20 Hz–1 kHz and a few source/receiver pairs (positions in units of l).
fn winkler_error(model: DampingModel, l: f64) -> (f64, f64) {
    let p = smeared(model, l);
    let track = Track::new(&p);
    let mut worst = (0.0f64, 0.0);
    for &f in &log_frequencies(20.0, 1000.0, 25) {
        let r = Reference::new(&p, f);
        let s = r.ks / l;
        let omega = 2.0 * PI * f;
        let table = track.at(f).floquet(12);
        let scale = winkler(r.ei, r.m, s, omega, 0.0).norm();
        for &(x, x0) in &[(0.0, 0.0), (0.5, 0.5), (0.25, 0.25), (3.5, 0.5), (-6.0, 0.0), (10.25, 0.0)] {
            let (x, x0) = (x * l, x0 * l);
            let g = table.green(x, x0);
            let w = winkler(r.ei, r.m, s, omega, x - x0);
            let e = (g - w).norm() / scale;
            if e > worst.0 {
                worst = (e, f);
            }
        }
    }
    worst
}

/// Supports at L = 0.05 m (the smallest allowed) with the Table-1 support per metre: the periodic
/// Green's function approaches the Winkler beam with foundation stiffness `s(ω) = K_s(ω)/L`.
/// Discreteness error: the support sum `Σ_n K_s y_n G∞(x − nL)` is the trapezoidal rule for
/// `∫ s y(ξ) G∞(x − ξ) dξ`, whose integrand is smooth except for jumps in its third derivative (at
/// the source and the receiver), so by Euler–Maclaurin the error is O((λL)⁴) — measured 2.8e-5 of
/// |G_W(0)| at L = 0.05 m (λL ≤ 0.25 below 1 kHz). Tolerance 3e-4; and halving L from 0.1 to 0.05 m
/// must reduce the error at least 8× (16× expected; measured 16.6×), which a constant offset (a
/// wrong K_s/L scaling, a missing support, a wrong branch of λ) cannot do.
#[test]
fn dense_supports_approach_the_winkler_beam() {
    for model in both_laws() {
        let (e05, f05) = winkler_error(model, 0.05);
        let (e10, f10) = winkler_error(model, 0.10);
        println!("{model:?}: Winkler limit, max |G − G_W|/|G_W(0)|: L = 0.10 m {e10:.2e} ({f10:.0} Hz), L = 0.05 m {e05:.2e} ({f05:.0} Hz), ratio {:.2}", e10 / e05);
        assert!(
            e05 < 3e-4,
            "{model:?}: L = 0.05 m differs from the Winkler beam by {e05:.2e} of |G_W(0)| at {f05:.0} Hz"
        );
        assert!(e10 / e05 > 8.0, "{model:?}: halving L reduced the discreteness error only {:.2}×", e10 / e05);
    }
}

// ---------------------------------------------------------------------------------------------------
// (c) Static limit
// ---------------------------------------------------------------------------------------------------

/// Nearly static (0.5 Hz, all loss factors 1e-6, hysteretic): the point receptances above a sleeper
/// and at mid-span must equal the static deflection of a beam on discrete springs
/// `K = K_p K_b/(K_p + K_b)`. Reference: the same beam solved statically with Hermite cubic elements,
/// which is *exact* at the nodes for a static beam with nodal loads and springs (the exact solution
/// is piecewise cubic); 2 and 8 elements per bay agree to ~1e-12, which the test also checks. 150
/// bays: the static decay is ~1 Np per bay. Dynamic corrections at 0.5 Hz are m_r ω²/(8EIβ⁴·…) ~ 1e-5
/// (rail mass) and M_s ω²/K_b ~ 1.4e-5 (sleeper mass): tolerance 2e-4 relative.
///
/// The Winkler value 1/(8EIβ³), β = (K/(4 EI L))^{1/4}, is *not* the static value here (βL ≈ 1.06,
/// the supports are far from continuous): the two point receptances must bracket it, within 5 %
/// (measured: sleeper −1.3 %, mid-span +2.4 % for stiff pads; −0.7 %, +1.3 % for soft pads). With
/// L = 0.05 m and the supports smeared as in (b), βL ≈ 0.09 and the Winkler value must hold within
/// 3e-4 (measured 1.2e-5: the dynamic correction; the discreteness error ~(βL)⁴/…, is smaller).
#[test]
fn low_frequency_receptance_equals_static_discrete_support_beam() {
    for kp in [1e9, 1e8] {
        let mut p = Params::default();
        p.support.pad_stiffness_n_m = kp;
        p.rail.loss_factor = 1e-6;
        p.support.pad_loss_factor = 1e-6;
        p.support.ballast_loss_factor = 1e-6;
        let track = Track::new(&p);
        let table = track.at(0.5).floquet(0);
        let g_sleeper = table.green(0.0, 0.0);
        let g_mid = table.green(0.5 * L, 0.5 * L);

        let mut stat = p.clone();
        stat.rail.loss_factor = 0.0;
        stat.support.pad_loss_factor = 0.0;
        stat.support.ballast_loss_factor = 0.0;
        let fe = |ne: usize| {
            let t = FiniteTrack { bays: 150, elements_per_bay: ne, absorb_bays: 0, absorb_loss: 0.0 };
            let a = t.receptances(&stat, 0.0, &[0.0], &[0.0])[0][0];
            let b = t.receptances(&stat, 0.0, &[0.5 * L], &[0.5 * L])[0][0];
            (a, b)
        };
        let (s2, m2) = fe(2);
        let (s8, m8) = fe(8);
        assert!((s2 - s8).norm() / s8.norm() < 1e-9 && (m2 - m8).norm() / m8.norm() < 1e-9, "static FE not exact");

        let ei = p.rail.youngs_modulus_pa * p.rail.moment_of_inertia_m4;
        let k_static = kp * p.support.ballast_stiffness_n_m / (kp + p.support.ballast_stiffness_n_m);
        let beta = (k_static / L / (4.0 * ei)).powf(0.25);
        let w = 1.0 / (8.0 * ei * beta.powi(3));
        let e_s = (g_sleeper - s8).norm() / s8.norm();
        let e_m = (g_mid - m8).norm() / m8.norm();
        println!(
            "K_p = {kp:e}: 0.5 Hz sleeper {:.5e} vs static {:.5e} ({e_s:.1e}); mid-span {:.5e} vs {:.5e} ({e_m:.1e}); Winkler {w:.5e} (βL = {:.3}; sleeper/W = {:.3}, mid/W = {:.3})",
            g_sleeper.norm(), s8.re, g_mid.norm(), m8.re, beta * L, s8.re / w, m8.re / w
        );
        assert!(e_s < 2e-4, "K_p = {kp:e}: above-sleeper receptance at 0.5 Hz {g_sleeper} vs static {s8}");
        assert!(e_m < 2e-4, "K_p = {kp:e}: mid-span receptance at 0.5 Hz {g_mid} vs static {m8}");
        assert!(s8.re < w && m8.re > w, "the Winkler value should lie between the sleeper and mid-span values");
        assert!((s8.re / w - 1.0).abs() < 0.05 && (m8.re / w - 1.0).abs() < 0.05, "Winkler value {w} vs {s8}, {m8}");
    }
    // Dense supports: the Winkler static value itself.
    for model in both_laws() {
        let mut p = smeared(model, 0.05);
        p.rail.loss_factor = 1e-6;
        p.support.pad_loss_factor = 1e-6;
        p.support.ballast_loss_factor = 1e-6;
        let track = Track::new(&p);
        let g = track.at(0.5).floquet(0).green(0.0, 0.0);
        let ei = p.rail.youngs_modulus_pa * p.rail.moment_of_inertia_m4;
        let (kp, kb) = (p.support.pad_stiffness_n_m, p.support.ballast_stiffness_n_m);
        let beta = (kp * kb / (kp + kb) / p.support.spacing_m / (4.0 * ei)).powf(0.25);
        let w = 1.0 / (8.0 * ei * beta.powi(3));
        println!(
            "{model:?}, L = 0.05 m: 0.5 Hz point receptance {:.5e}, Winkler static {w:.5e} ({:+.2e})",
            g.norm(),
            g.norm() / w - 1.0
        );
        assert!((g - w).norm() / w < 3e-4, "{model:?}: {g} vs Winkler static {w}");
    }
}

// ---------------------------------------------------------------------------------------------------
// (d) Pinned–pinned frequency
// ---------------------------------------------------------------------------------------------------

/// `f_pp = (π/(2L²))√(EI/m_r)` = 1110.3 Hz for Table 1 (docs/theory.md §2). With rigid-like supports
/// (K_p = K_b = 1e12 N/m) the periodic track has the free mode `sin(πx/L)` that does not move the
/// supports at all, so the mid-span receptance must peak at f_pp. On the crate's receptance slice
/// (0.5 Hz grid) within 0.1 %; refined by golden section within 5e-4 (measured +1.8e-4 hysteretic,
/// +0.9e-4 viscous: the resonant mode sits exactly at f_pp, the small offset of the *maximum of |G|*
/// comes from the non-resonant background of the other Floquet waves and, for the viscous law, from
/// the loss growing with frequency).
#[test]
fn pinned_pinned_frequency_matches_closed_form_and_rigid_support_peak() {
    let p = Params::default();
    let ei = p.rail.youngs_modulus_pa * p.rail.moment_of_inertia_m4;
    let f_pp = PI / (2.0 * L * L) * (ei / p.rail.mass_per_length_kg_m).sqrt();
    assert!((f_pp - 1110.0).abs() < 1.0, "closed form {f_pp}");
    let est = Track::new(&p).pinned_pinned_estimate_hz();
    assert!((est / f_pp - 1.0).abs() < 1e-12, "pinned_pinned_estimate_hz = {est} vs {f_pp}");
    let mut q = p.clone();
    q.support.spacing_m = 0.5;
    let est_q = Track::new(&q).pinned_pinned_estimate_hz();
    assert!((est_q / (f_pp * 0.36 / 0.25) - 1.0).abs() < 1e-12, "f_pp must scale as 1/L²: {est_q}");

    for model in both_laws() {
        let mut r = p.clone();
        r.damping.model = model;
        r.support.pad_stiffness_n_m = 1e12;
        r.support.ballast_stiffness_n_m = 1e12;
        let freqs: Vec<f64> = (0..=400).map(|i| 1010.0 + 0.5 * i as f64).collect();
        let slice = Track::new(&r).receptance_slice(&freqs);
        let imax = (0..freqs.len())
            .max_by(|&a, &b| slice.receptance_midspan_m_per_n[a].total_cmp(&slice.receptance_midspan_m_per_n[b]))
            .unwrap();
        let f_grid = freqs[imax];
        let track = Track::new(&r);
        let f_peak =
            golden_max(f_grid - 0.5, f_grid + 0.5, 30, |f| track.at(f).floquet(0).green(0.5 * L, 0.5 * L).norm());
        println!("{model:?}, rigid-like supports: mid-span peak {f_peak:.3} Hz (slice grid {f_grid} Hz) vs f_pp {f_pp:.3} Hz ({:+.2e})", f_peak / f_pp - 1.0);
        assert!((f_grid / f_pp - 1.0).abs() < 1e-3, "{model:?}: slice peak {f_grid} Hz vs f_pp {f_pp} Hz");
        assert!((f_peak / f_pp - 1.0).abs() < 5e-4, "{model:?}: peak {f_peak} Hz vs f_pp {f_pp} Hz");
    }
}

// ---------------------------------------------------------------------------------------------------
// (e) Reciprocity, periodicity, mirror symmetry
// ---------------------------------------------------------------------------------------------------

/// Deterministic xorshift64* generator (fixed seed), uniform in [0, 1).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Relative difference of two Green's function values, measured against the larger of their own
/// size and 1e-6 of the point receptance `scale` (so that a deep transfer notch is not judged by its
/// own tiny magnitude).
fn rel(a: C, b: C, scale: f64) -> f64 {
    (a - b).norm() / a.norm().max(b.norm()).max(1e-6 * scale)
}

/// Reciprocity `G(x|x0) = G(x0|x)` for 60 random pairs within ±4 bays at each of several
/// frequencies, both damping laws and both pad stiffnesses, to 1e-6 relative (the transforms are
/// accurate to 1e-8; reciprocity is not built into the evaluation, which treats source and receiver
/// with different partial-wave functions Φ and Ψ). Periodicity `G(x + nL|x0 + nL) = G(x|x0)` for
/// n = 1, 3, −7, and mirror symmetry about a sleeper `G(−x|−x0) = G(x|x0)`, to the same tolerance.
#[test]
fn green_function_is_reciprocal_periodic_and_mirror_symmetric() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut worst = [0.0f64; 3];
    for model in both_laws() {
        for kp in [1e9, 1e8] {
            let p = params_with(model, kp);
            let track = Track::new(&p);
            for &f in &[20.0, 117.0, 350.0, 918.0, 1110.0, 1705.0, 4300.0] {
                let table = track.at(f).floquet(16);
                let scale = table.green(0.0, 0.0).norm();
                for _ in 0..60 {
                    let x0 = (rng.next() - 0.5) * 8.0 * L;
                    let x = (rng.next() - 0.5) * 8.0 * L;
                    let g = table.green(x, x0);
                    let checks = [
                        (0, table.green(x0, x), "reciprocity"),
                        (1, table.green(x + L, x0 + L), "shift +L"),
                        (1, table.green(x + 3.0 * L, x0 + 3.0 * L), "shift +3L"),
                        (1, table.green(x - 7.0 * L, x0 - 7.0 * L), "shift −7L"),
                        (2, table.green(-x, -x0), "mirror"),
                    ];
                    for (k, h, name) in checks {
                        let e = rel(g, h, scale);
                        worst[k] = worst[k].max(e);
                        assert!(
                            e < 1e-6,
                            "{model:?}, K_p {kp:e}, {f} Hz, x = {x}, x0 = {x0}: {name}: {g} vs {h} ({e:.1e})"
                        );
                    }
                }
            }
        }
    }
    println!(
        "worst relative error: reciprocity {:.1e}, periodicity {:.1e}, mirror {:.1e}",
        worst[0], worst[1], worst[2]
    );
}

// ---------------------------------------------------------------------------------------------------
// (f) Propagation constants and decay rate from the Green's function far from the source
// ---------------------------------------------------------------------------------------------------

/// Far from the source the least attenuated Floquet wave dominates, so the bay-to-bay ratio
/// `G((n+1)L + s|x0) / G(nL + s|x0)` tends to `e^{−γ1}` with an error ~ `e^{−n(Re γ2 − Re γ1)}`
/// (the second wave's relative weight); checked at the n in 5…20 where that bound is smallest, with
/// tolerance 1e-4 + 10× the bound, wherever the bound is below 1e-3. And the slope of
/// `20 log10 |G(nL + s|x0)|` against distance, by least squares over n = 10…20, must equal
/// `−decay_rate_db_per_m()` within 1 % where the second wave is negligible there.
#[test]
fn far_field_bay_ratio_and_decay_slope_match_least_attenuated_wave() {
    let mut checked_ratio = 0;
    let mut checked_slope = 0;
    let mut worst_ratio = 0.0f64;
    let mut worst_slope = 0.0f64;
    for model in both_laws() {
        for kp in [1e9, 1e8] {
            let p = params_with(model, kp);
            let track = Track::new(&p);
            for &f in &log_frequencies(20.0, 5000.0, 30) {
                let at = track.at(f);
                let g = at.propagation_constants();
                let gap = g[1].re - g[0].re;
                let table = at.floquet(24);
                for &(s, x0) in &[(0.3, 0.0), (0.1, 0.3)] {
                    // n with the smallest contamination bound that keeps |G| far above the
                    // transforms' 1e-8 accuracy floor (|e^{−γ1 n}| > 1e-5).
                    let n_floor = (11.5 / g[0].re.max(1e-9)).floor() as i64;
                    let n = 20.min(n_floor);
                    if n < 5 {
                        continue;
                    }
                    let bound = (-(n as f64) * gap).exp();
                    if bound < 1e-3 {
                        let ratio = table.green((n + 1) as f64 * L + s, x0) / table.green(n as f64 * L + s, x0);
                        let want = (-g[0]).exp();
                        let e = (ratio - want).norm() / want.norm();
                        worst_ratio = worst_ratio.max(e);
                        assert!(e < 1e-4 + 10.0 * bound, "{model:?} K_p {kp:e} {f:.0} Hz n = {n}: ratio {ratio} vs e^(−γ1) {want} ({e:.1e}, bound {bound:.1e})");
                        checked_ratio += 1;
                    }
                    if gap * 10.0 > 7.0 && 20.0 * g[0].re < 11.5 {
                        let pts: Vec<(f64, f64)> = (10..=20)
                            .map(|n| {
                                let x = n as f64 * L + s;
                                (x - x0, db(table.green(x, x0)))
                            })
                            .collect();
                        let nn = pts.len() as f64;
                        let (sx, sy) = pts.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
                        let (mx, my) = (sx / nn, sy / nn);
                        let slope = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>()
                            / pts.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>();
                        let tdr = at.decay_rate_db_per_m();
                        let want_tdr = 20.0 / std::f64::consts::LN_10 * g[0].re / L;
                        assert!(
                            (tdr / want_tdr - 1.0).abs() < 1e-12,
                            "decay_rate_db_per_m {tdr} vs (20/ln10) Re γ1 / L = {want_tdr}"
                        );
                        worst_slope = worst_slope.max((-slope / tdr - 1.0).abs());
                        assert!(
                            (-slope / tdr - 1.0).abs() < 0.01,
                            "{model:?} K_p {kp:e} {f:.0} Hz: slope of 20log|G| = {slope:.4} dB/m vs TDR {tdr:.4} dB/m"
                        );
                        checked_slope += 1;
                    }
                }
            }
        }
    }
    println!("bay-ratio checks: {checked_ratio} (worst rel. error {worst_ratio:.1e}), slope checks: {checked_slope} (worst rel. error {worst_slope:.1e})");
    assert!(
        checked_ratio >= 100 && checked_slope >= 60,
        "too few frequencies with a dominant wave: {checked_ratio}, {checked_slope}"
    );
}

// ---------------------------------------------------------------------------------------------------
// (g) Propagation constants against an independent dispersion relation
// ---------------------------------------------------------------------------------------------------

/// `cosh γ` of both Floquet waves against the eigenvalues of the exact bay transfer matrix (Krylov
/// functions and the support's shear jump, tests/common `Reference::cosh_gammas`), matched as sets,
/// to 1e-9 relative (measured 1e-13; the Krylov functions lose ~2 digits to cancellation at
/// kL ≈ 0.4, 20 Hz, and the quadratic's roots a few more where they nearly coincide); and
/// `propagation_constants()` must return Re γ ≥ 0, least attenuated first.
#[test]
fn propagation_constants_match_bay_transfer_matrix_eigenvalues() {
    let mut worst = 0.0f64;
    for model in both_laws() {
        for kp in [1e9, 1e8] {
            let p = params_with(model, kp);
            let track = Track::new(&p);
            for &f in &log_frequencies(20.0, 5000.0, 60) {
                let g = track.at(f).propagation_constants();
                assert!(g[0].re >= 0.0 && g[1].re >= g[0].re, "{model:?} {f} Hz: {g:?} not ordered / not decaying");
                let got = [g[0].cosh(), g[1].cosh()];
                let want = Reference::new(&p, f).cosh_gammas();
                let e_direct = (got[0] - want[0]).norm() / want[0].norm() + (got[1] - want[1]).norm() / want[1].norm();
                let e_swap = (got[0] - want[1]).norm() / want[1].norm() + (got[1] - want[0]).norm() / want[0].norm();
                let e = e_direct.min(e_swap);
                worst = worst.max(e);
                assert!(e < 1e-9, "{model:?} K_p {kp:e} {f:.1} Hz: cosh γ = {got:?}, transfer matrix {want:?}");
                // And Re γ ordering against the reference's own γ.
                let mut gr = [acosh_decaying(want[0]), acosh_decaying(want[1])];
                if gr[1].re < gr[0].re {
                    gr.swap(0, 1);
                }
                assert!(
                    (g[0].re - gr[0].re).abs() < 1e-6 * (1.0 + gr[0].re),
                    "{model:?} {f} Hz: Re γ1 {} vs {}",
                    g[0].re,
                    gr[0].re
                );
            }
        }
    }
    println!("propagation constants: worst relative cosh γ mismatch {worst:.1e}");
}
