//! Checks of the sound-power chain and of the model comparison (docs/theory.md §6, §7).

// Native only: for wasm32 (`wasm-pack test`, scripts/test-wasm.sh) this file compiles to nothing;
// the browser tests are tests/wasm.rs.
#![cfg(not(target_arch = "wasm32"))]

use num_complex::Complex64;
use rollnoise::mechanism::Mechanism;
use rollnoise::params::{DampingModel, Params};
use rollnoise::pipeline::simulate;
use rollnoise::radiation::{radiation_efficiency, sound_power_density, Efficiency, RadiationParams};
use rollnoise::track::energy::Esd1Table;
use rollnoise::track::Track;
use rollnoise::workspace::Workspace;
use std::f64::consts::PI;

/// ESD1 of a free beam in closed form: with `G∞(u) = c1 e^{−ik|u|} + c2 e^{−k|u|}`,
/// `∫|G∞|² dx = 2[|c1|²/(−2 Im k) + |c2|²/(2 Re k) + 2 Re(c1 c̄2/(ik + k̄))]`.
fn free_beam_esd1(ei: Complex64, m: f64, f: f64) -> f64 {
    let w = 2.0 * PI * f;
    let k = (Complex64::from(m * w * w) / ei).powf(0.25);
    let c0 = -1.0 / (4.0 * ei * k * k * k);
    let c1 = Complex64::i() * c0;
    let c2 = c0;
    2.0 * (c1.norm_sqr() / (-2.0 * k.im)
        + c2.norm_sqr() / (2.0 * k.re)
        + 2.0 * (c1 * c2.conj() / (Complex64::i() * k + k.conj())).re)
}

/// With negligible supports ESD1 is the free beam's closed form (0.1 %), and on the Table 1 track it
/// equals an independent composite-Simpson quadrature of |G(x|x0)|² over ±150 m (0.1 %).
#[test]
fn esd1_matches_free_beam_closed_form_and_brute_quadrature() {
    let mut p = Params::default();
    p.support.pad_stiffness_n_m = 1.0;
    let t = Track::new(&p);
    for f in [100.0, 1000.0, 3000.0] {
        let got = t.at(f).esd1(0.3);
        let want = free_beam_esd1(t.bending_stiffness(f), p.rail.mass_per_length_kg_m, f);
        assert!((got / want - 1.0).abs() < 1e-3, "free beam f={f}: {got:e} vs {want:e}");
    }
    let t = Track::new(&Params::default());
    for (f, x0) in [(300.0, 0.0), (1110.0, 0.3), (2500.0, 0.1)] {
        let at = t.at(f);
        let table = at.floquet(260);
        let (a, b, n) = (-150.0, 150.0, 60_000);
        let h = (b - a) / n as f64;
        let mut sum = 0.0;
        for i in 0..=n {
            let x = x0 + a + i as f64 * h;
            let wgt = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            sum += wgt * table.green(x, x0).norm_sqr();
        }
        let brute = sum * h / 3.0;
        let got = at.esd1(x0);
        assert!((got / brute - 1.0).abs() < 1e-3, "f={f} x0={x0}: {got:e} vs {brute:e}");
    }
}

/// Eq. 9 against a brute-force radiated power: a harmonic force `F0 cos ωt` at mid-span; the rail
/// velocity `v(x, t) = Re(iω G(x|x0) F0 e^{iωt})` sampled in time (16 phases, averaged) and along
/// ±30 m of rail (3 mm steps, trapezoid), radiating from a strip of width w with unit efficiency:
/// `P = ρ0 c0 w ∫⟨v²⟩ dx`. The implementation's `W` (W/Hz) times the bin width of a one-bin PSD of
/// mean square F0²/2 must give the same power (0.1 %: the trapezoid and the truncation at ±30 m,
/// where the 800 Hz wave has decayed by ≫ 60 dB).
#[test]
fn sound_power_density_matches_a_brute_force_radiated_power() {
    let rad = RadiationParams { efficiency: Efficiency::Unity, ..RadiationParams::default() };
    let (w, f, f0, df) = (0.15, 800.0, 1000.0, 4.0);
    let track = Track::new(&Params::default());
    let l = track.spacing_m();
    let x0 = 0.5 * l;
    let at = track.at(f);
    let table = at.floquet(60);
    let omega = 2.0 * PI * f;
    let dx = 0.003;
    let n = (30.0 / dx) as i64;
    let mut integral = 0.0;
    for i in -n..=n {
        let x = x0 + i as f64 * dx;
        let v = Complex64::new(0.0, omega) * table.green(x, x0) * f0;
        let mean_square: f64 = (0..16)
            .map(|k| {
                let phase = 2.0 * PI * k as f64 / 16.0;
                (v * Complex64::new(phase.cos(), phase.sin())).re.powi(2)
            })
            .sum::<f64>()
            / 16.0;
        integral += mean_square * dx * if i.abs() == n { 0.5 } else { 1.0 };
    }
    let want = rad.air_density_kg_m3 * rad.sound_speed_m_s * w * integral;
    let psd = f0 * f0 / 2.0 / df; // N²/Hz in one bin of width df
    let got = sound_power_density(&rad, w, f, psd, at.esd1(x0)) * df;
    assert!((got / want - 1.0).abs() < 1e-3, "eq. 9 {got:.6e} W vs brute force {want:.6e} W");
    // The cylinder efficiency is below unity at 800 Hz (ka = 1.1) and tends to 1 for ka ≫ 1.
    let sigma = radiation_efficiency(Efficiency::Cylinder, f, w, rad.sound_speed_m_s);
    assert!(sigma > 0.1 && sigma < 1.0, "σ(800 Hz) = {sigma}");
    assert!((radiation_efficiency(Efficiency::Cylinder, 2e5, w, rad.sound_speed_m_s) - 1.0).abs() < 0.01);
}

/// The closed form per bay (docs/theory.md §1.10) against brute force: `|G(x|x0)|²` from the
/// Floquet receptance `green`, integrated by a 24-point Gauss–Legendre rule on every bay, the load's
/// bay split at the load (where G∞ has its kink), over the bays that hold all but 1e-14 of the
/// energy. Within 1e-9 relative, from 10 Hz to 10 kHz and in a stop band, at six load positions, on
/// Table 1, soft and stiff pads, both damping laws and 0.8 m spacing (the quadrature itself is good
/// to ~1e-13 per bay; the closed form's rounding is ~1e-12).
#[test]
fn esd1_and_support_sum_in_closed_form_equal_brute_force_sums_of_the_receptance() {
    let (gx, gw) = rollnoise::numerics::gauss_legendre(24);
    let integrate = |f: &dyn Fn(f64) -> f64, a: f64, b: f64| -> f64 {
        gx.iter().zip(&gw).map(|(x, w)| 0.5 * (b - a) * w * f(a + 0.5 * (b - a) * (x + 1.0))).sum()
    };
    let mut tracks = vec![Params::default()];
    for (pad, model, spacing) in [
        (1e8, DampingModel::Hysteretic, 0.6),
        (2e9, DampingModel::Viscous, 0.6),
        (1e9, DampingModel::Viscous, 0.6),
        (2e9, DampingModel::Hysteretic, 0.8),
    ] {
        let mut p = Params::default();
        p.support.pad_stiffness_n_m = pad;
        p.damping.model = model;
        p.support.spacing_m = spacing;
        tracks.push(p);
    }
    let (mut worst, mut worst_support) = (0.0f64, 0.0f64);
    for p in &tracks {
        let track = Track::new(p);
        let l = track.spacing_m();
        // 1228.74 Hz on the 0.8 m track: a stop band (22 dB/m), where few bays hold the energy.
        for f in [10.0, 63.0, 250.0, 700.0, 1110.0, 1228.74, 2000.0, 4500.0, 10_000.0] {
            let at = track.at(f);
            let x0s: Vec<f64> = [0.0, 0.05, 0.2, 0.3, 0.45, 0.59].iter().map(|s| s * l / 0.6).collect();
            let energies = at.energies_many(&x0s);
            let got: Vec<f64> = energies.iter().map(|e| e.esd1_m3_per_n2).collect();
            // Bays until |G|² has decayed by 1e-14 (the closed form sums all of them).
            let decay = at.propagation_constants()[0].re.max(1e-12);
            let bays = ((1e14f64).ln() / (2.0 * decay)).ceil().clamp(8.0, 40_000.0) as i64;
            // One bay more than the sums reach: the support at −bays·L may fall, by the rounding
            // of its bay index, on the far end of bay −bays − 1.
            let table = at.floquet(bays as usize + 1);
            for (&x0, &got) in x0s.iter().zip(&got) {
                let g2 = |x: f64| table.green(x, x0).norm_sqr();
                let mut brute = integrate(&g2, 0.0, x0) + integrate(&g2, x0, l);
                for dn in (-bays..=bays).filter(|&d| d != 0) {
                    brute += integrate(&g2, dn as f64 * l, (dn + 1) as f64 * l);
                }
                let rel = (got / brute - 1.0).abs();
                worst = worst.max(rel);
                assert!(
                    rel < 1e-9,
                    "pads {} N/m, {:?}, f = {f} Hz, x0 = {x0}: {got:e} vs {brute:e}",
                    p.support.pad_stiffness_n_m,
                    p.damping.model
                );
            }
            // The support sum Σ_n |G(nL|x0)|² (docs/theory.md §7.4) against the receptance summed
            // support by support over the same bays.
            for (&x0, e) in x0s.iter().zip(&energies) {
                let brute: f64 = (-bays..=bays).map(|dn| table.green(dn as f64 * l, x0).norm_sqr()).sum();
                let rel = (e.support_sum_m2_per_n2 / brute - 1.0).abs();
                worst_support = worst_support.max(rel);
                assert!(
                    rel < 1e-9,
                    "support sum, pads {} N/m, {:?}, f = {f} Hz, x0 = {x0}: {:e} vs {brute:e}",
                    p.support.pad_stiffness_n_m,
                    p.damping.model,
                    e.support_sum_m2_per_n2
                );
            }
        }
    }
    println!("largest relative difference of ESD1 from the quadrature: {worst:e}");
    println!("largest relative difference of the support sum from the direct sum: {worst_support:e}");
}

/// The ESD1 table's log–log interpolation agrees with direct evaluation within 0.1 dB between its
/// nodes (checked at mid-points of the grid, including around f_pp).
#[test]
fn esd1_interpolation_is_within_a_tenth_of_a_db() {
    let track = Track::new(&Params::default());
    let table = Esd1Table::build(&track, 5000.0);
    for i in (40..table.frequency_hz.len() - 1).step_by(5) {
        let f = (table.frequency_hz[i] * table.frequency_hz[i + 1]).sqrt();
        let d = 10.0 * (table.at(f) / track.esd1_mean(f, 8)).log10();
        assert!(d.abs() < 0.1, "f = {f:.0} Hz: {d:.3} dB");
    }
}

/// Soft pads (100 MN/m): parametric excitation is negligible (Nordborg & Koh 2016), so the time- and
/// frequency-domain models agree within 0.5 dB(A), for either frequency-domain reading.
#[test]
fn soft_pads_time_and_frequency_domain_agree_within_half_a_dba() {
    for model in [DampingModel::Hysteretic, DampingModel::Viscous] {
        let mut p = Params::default();
        p.support.pad_stiffness_n_m = 1e8;
        p.damping.model = model;
        let (r, _) = simulate(&p, &mut Workspace::new(), &mut |_, _| true).unwrap();
        let [time, freq, local] = [Mechanism::Time, Mechanism::Freq, Mechanism::Local].map(|m| r.mechanism(m).lwa_db.0);
        eprintln!("{model:?}: L_WA time {time:.2}, freq {freq:.2}, local {local:.2}");
        assert!((time - freq).abs() < 0.5, "{model:?}: {time} vs {freq}");
        assert!((time - local).abs() < 0.5);
    }
}

/// A nearly uniform track and small roughness (TSI − 20 dB): models (a), (b) and (c) coincide —
/// L_WA within 0.5 dB(A), (a) and (b) within 0.05 dB(A). Within the accepted ranges the track closest
/// to uniform has the closest sleepers (0.3 m), the softest pads (10 MN/m) and the stiffest rail
/// section (I = 1e-4 m⁴): the pinned–pinned frequency is 10.3 kHz, above every band, and the
/// receptance barely varies along the bay (measured: (a) − (b) < 1e-6 dB(A), (c) − (a) 0.015 dB(A)).
#[test]
fn uniform_track_and_small_roughness_make_the_models_coincide() {
    let mut p = Params::default();
    p.support.spacing_m = 0.3;
    p.support.pad_stiffness_n_m = 1e7;
    p.rail.moment_of_inertia_m4 = 1e-4;
    p.simulation.run_in_bays = 100;
    p.roughness.offset_db = -20.0;
    let (r, _) = simulate(&p, &mut Workspace::new(), &mut |_, _| true).unwrap();
    let [time, freq, local] = [Mechanism::Time, Mechanism::Freq, Mechanism::Local].map(|m| r.mechanism(m).lwa_db.0);
    eprintln!("uniform: L_WA time {time:.3}, freq {freq:.3}, local {local:.3}");
    assert!((freq - local).abs() < 0.05);
    assert!((time - freq).abs() < 0.5);
}

/// Changing only roughness or wheel parameters reuses the cached rail kernels and ESD1; changing
/// the pad stiffness rebuilds them. The workspace counts its builds, and says beforehand what a run
/// would rebuild.
#[test]
fn roughness_and_wheel_changes_do_not_recompute_the_track() {
    use rollnoise::workspace::{Builds, Stale};
    let mut p = Params::default();
    p.simulation.duration_s = 0.1;
    let mut workspace = Workspace::new();
    assert_eq!(workspace.stale(&p), Stale { kernel_tables: true, esd1: true });
    let (_, t) = simulate(&p, &mut workspace, &mut |_, _| true).unwrap();
    assert_eq!(
        workspace.builds(),
        Builds { kernel_tables: 2, esd1_tables: 1, smooth_runs: 1, roughness_profiles: 1 },
        "one moving, one stationary, one ESD1, one smooth-rail run, one roughness profile"
    );
    // The stage timings: the two kernels are parts of the track tables, built here.
    assert!(t.moving_kernel > 0.0 && t.stationary_kernel > 0.0, "{t:?}");
    assert!(t.moving_kernel + t.stationary_kernel <= t.track_tables && t.track_tables <= t.total, "{t:?}");
    p.roughness.offset_db = -10.0;
    p.roughness.seed = 7;
    p.wheel.mass_kg = 700.0;
    p.wheel.rigid = true;
    assert_eq!(workspace.stale(&p), Stale { kernel_tables: false, esd1: false });
    let (_, t) = simulate(&p, &mut workspace, &mut |_, _| true).unwrap();
    assert_eq!(
        workspace.builds(),
        Builds { kernel_tables: 2, esd1_tables: 1, smooth_runs: 2, roughness_profiles: 2 },
        "track tables were rebuilt"
    );
    assert_eq!((t.moving_kernel, t.stationary_kernel), (0.0, 0.0), "kernels reused: {t:?}");
    p.support.pad_stiffness_n_m = 5e8;
    assert_eq!(workspace.stale(&p), Stale { kernel_tables: true, esd1: true });
    simulate(&p, &mut workspace, &mut |_, _| true).unwrap();
    assert_eq!(
        workspace.builds(),
        Builds { kernel_tables: 4, esd1_tables: 2, smooth_runs: 3, roughness_profiles: 3 },
        "a track change must rebuild every table"
    );
    // A speed change keeps the track (ESD1) but not the moving kernel.
    p.speed_m_s = 40.0;
    assert_eq!(workspace.stale(&p), Stale { kernel_tables: true, esd1: false });
}

/// The smooth-rail run (mechanism (d)) depends on no roughness parameter: a change of the roughness
/// alone reuses it, and the report is the one a fresh workspace gives, to the bit.
#[test]
fn a_roughness_change_reuses_the_smooth_rail_run_bit_for_bit() {
    let mut p = Params::default();
    p.simulation.duration_s = 0.1;
    let mut workspace = Workspace::new();
    simulate(&p, &mut workspace, &mut |_, _| true).unwrap();
    let mut q = p.clone();
    q.roughness.offset_db = -7.0;
    q.roughness.seed = 11;
    q.roughness.contact_filter = rollnoise::roughness::ContactFilterKind::Analytic;
    let (reused, _) = simulate(&q, &mut workspace, &mut |_, _| true).unwrap();
    assert_eq!(workspace.builds().smooth_runs, 1, "the smooth-rail run was repeated for a roughness change");
    let (fresh, _) = simulate(&q, &mut Workspace::new(), &mut |_, _| true).unwrap();
    assert_eq!(serde_json::to_string(&reused).unwrap(), serde_json::to_string(&fresh).unwrap());
    // Anything else (here the wheel load) runs it again.
    q.wheel.preload_n = 70e3;
    simulate(&q, &mut workspace, &mut |_, _| true).unwrap();
    assert_eq!(workspace.builds().smooth_runs, 2);
    // The sleepers' radiation efficiency and f_pp are kept too, and renewed when what they depend on
    // changes: a run after a change of the sleeper's size is a fresh run's, to the bit.
    q.radiation.sleeper_length_m *= 0.8;
    let (after, _) = simulate(&q, &mut workspace, &mut |_, _| true).unwrap();
    let (fresh, _) = simulate(&q, &mut Workspace::new(), &mut |_, _| true).unwrap();
    assert_eq!(serde_json::to_string(&after).unwrap(), serde_json::to_string(&fresh).unwrap());
    assert_ne!(after.sleeper_radiation_efficiency, reused.sleeper_radiation_efficiency);
}

/// A change of the roughness offset alone scales the kept 0 dB profile instead of synthesising it
/// again, and the report is a fresh workspace's to the bit. The kept profile is the model's own
/// ([`Model::roughness_profile`]): its 0 dB synthesis times `10^(offset/20)`, which is, to rounding,
/// the profile synthesised directly from the spectrum with the offset in its bands (checked
/// against `RoughnessPsd::synthesize`, to 1e-12 of the profile's peak).
#[test]
fn an_offset_change_scales_the_kept_roughness_profile() {
    use rollnoise::model::Model;
    let mut p = Params::default();
    p.simulation.duration_s = 0.1;
    let mut workspace = Workspace::new();
    simulate(&p, &mut workspace, &mut |_, _| true).unwrap();
    assert_eq!(workspace.builds().roughness_profiles, 1);
    for offset_db in [-10.0, 7.5, 3.0] {
        let mut q = p.clone();
        q.roughness.offset_db = offset_db;
        let (reused, _) = simulate(&q, &mut workspace, &mut |_, _| true).unwrap();
        assert_eq!(workspace.builds().roughness_profiles, 1, "the profile was synthesised again for an offset change");
        let (fresh, _) = simulate(&q, &mut Workspace::new(), &mut |_, _| true).unwrap();
        assert_eq!(serde_json::to_string(&reused).unwrap(), serde_json::to_string(&fresh).unwrap());
        // The profile against a direct synthesis of the offset spectrum.
        let model = Model::new(&q).unwrap();
        let (run_in, recorded) = model.step_counts();
        let steps = run_in + recorded;
        let kept = workspace.roughness_profile(&model, steps).unwrap();
        assert_eq!(kept, model.roughness_profile(steps).unwrap());
        let dx = q.speed_m_s * model.grid.time_step_s;
        let direct = model.roughness.as_ref().unwrap().synthesize(dx, steps, q.roughness.seed).unwrap();
        let peak = kept.iter().fold(0.0f64, |a, r| a.max(r.abs()));
        let worst = kept.iter().enumerate().fold(0.0f64, |a, (j, r)| a.max((r - direct.at(j)).abs()));
        assert!(peak > 0.0 && worst <= 1e-12 * peak, "offset {offset_db} dB: {worst:e} m against a peak of {peak:e} m");
    }
    // Another seed makes a new profile.
    let mut q = p.clone();
    q.roughness.seed = 9;
    simulate(&q, &mut workspace, &mut |_, _| true).unwrap();
    assert_eq!(workspace.builds().roughness_profiles, 2);
}

/// The workspace's pinned–pinned frequency is the track's own, for each of two tracks in turn.
#[test]
fn the_workspace_keeps_the_pinned_pinned_frequency_of_its_track() {
    let mut workspace = Workspace::new();
    let a = Track::new(&Params::default());
    let mut p = Params::default();
    p.support.spacing_m = 0.7;
    let b = Track::new(&p);
    let (fa, fb) = (a.locate_pinned_pinned_hz(), b.locate_pinned_pinned_hz());
    assert!((fa - fb).abs() > 50.0, "{fa} {fb}");
    for _ in 0..2 {
        assert_eq!(workspace.pinned_pinned_hz(&a), fa);
        assert_eq!(workspace.pinned_pinned_hz(&b), fb);
    }
}

/// Which page reports a change makes stale, from the cache keys: roughness and wheel changes keep the
/// track report, a wheel change (not a roughness change) renews the wheel report, a speed change
/// renews both, a grid override renews the track report.
#[test]
fn parts_to_recompute_follow_the_cache_keys() {
    use rollnoise::workspace::{parts_to_recompute, PartsToRecompute};
    let p = Params::default();
    let part = |f: &dyn Fn(&mut Params)| {
        let mut q = p.clone();
        f(&mut q);
        q.validate().unwrap();
        parts_to_recompute(&p, &q)
    };
    let pr = |track, wheel, simulation| PartsToRecompute { track, wheel, simulation };
    assert_eq!(part(&|_| ()), pr(false, false, false));
    assert_eq!(part(&|q| q.roughness.offset_db = 0.0), pr(false, false, true));
    assert_eq!(part(&|q| q.wheel.mass_kg = 700.0), pr(false, true, true));
    assert_eq!(part(&|q| q.speed_m_s = 40.0), pr(true, true, true));
    assert_eq!(part(&|q| q.support.pad_stiffness_n_m = 5e8), pr(true, false, true));
    assert_eq!(part(&|q| q.simulation.irf_length_s = Some(0.1)), pr(true, false, true));
    assert_eq!(part(&|q| q.simulation.duration_s = 0.5), pr(false, false, true));
}
