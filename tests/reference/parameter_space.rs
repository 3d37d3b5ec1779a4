//! The model across the parameter space, not at the default: speed × spacing × wheel × damping
//! sweeps, random parameter sets over the validated ranges, and caches that never change a result.
#![cfg(not(target_arch = "wasm32"))]

use rollnoise::fuzz::{check_report, random_params, run_one, Outcome};
use rollnoise::mechanism::Mechanism;
use rollnoise::params::{DampingModel, Params};
use rollnoise::pipeline::simulate;
use rollnoise::workspace::Workspace;

/// Run `f` on every item across the machine's cores (results in input order). Items are handed out
/// one at a time, so that a few slow sets do not leave one core with a long tail while the other idles.
fn parallel<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(items.len().max(1));
    let next = AtomicUsize::new(0);
    let results: std::sync::Mutex<Vec<Option<R>>> = std::sync::Mutex::new((0..items.len()).map(|_| None).collect());
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(item) = items.get(i) else { break };
                let r = f(item);
                results.lock().unwrap()[i] = Some(r);
            });
        }
    });
    results.into_inner().unwrap().into_iter().map(|r| r.expect("every item ran")).collect()
}

/// The sweep: every speed from 40 to 400 km/h at every spacing from 0.5 to 0.8 m, both wheels
/// and both damping laws. Every run finishes with finite output, the mean force equals P within
/// 0.1 %, every band 50 Hz–5 kHz is present, and a smooth rail under a rigid wheel never loses
/// contact. The tables are built once per (speed, spacing, damping) and shared by the two wheels.
/// 0.5 s of rolling: the mean force is P only on average (over T it differs by M_w Δv/T, a few
/// 1e-4 P at 0.1 s); the loop is cheap next to the kernels.
#[test]
fn every_speed_spacing_wheel_and_damping_law_gives_a_sound_result() {
    let speeds_kmh = [40.0, 80.0, 100.0, 120.0, 140.0, 150.0, 160.0, 200.0, 250.0, 300.0, 320.0, 350.0, 400.0];
    let spacings = [0.5, 0.6, 0.65, 0.7, 0.8];
    let mut cases = Vec::new();
    for damping in [DampingModel::Hysteretic, DampingModel::Viscous] {
        for &l in &spacings {
            cases.push((damping, l));
        }
    }
    let failures: Vec<String> = parallel(&cases, |&(damping, l)| {
        let mut out = Vec::new();
        // One workspace per track: the kernels are rebuilt for each speed, ESD1 is reused.
        let mut workspace = Workspace::new();
        for &kmh in &speeds_kmh {
            for rigid in [true, false] {
                let mut p = Params::default();
                p.speed_m_s = kmh / 3.6;
                p.support.spacing_m = l;
                p.damping.model = damping;
                p.wheel.rigid = rigid;
                p.simulation.duration_s = 0.5;
                p.simulation.run_in_bays = 20;
                let what = format!("{kmh} km/h, L = {l} m, {damping:?}, rigid wheel {rigid}");
                match simulate(&p, &mut workspace, &mut |_, _| true) {
                    Err(e) => out.push(format!("{what}: {e}")),
                    Ok((r, _)) => {
                        if let Err(e) = check_report(&p, &r) {
                            out.push(format!("{what}: {e}"));
                        }
                        let smooth_loss = r.mechanism(Mechanism::Smooth).contact_loss_fraction.filter(|&x| x > 0.0);
                        if let (true, Some(loss)) = (rigid, smooth_loss) {
                            out.push(format!("{what}: smooth rail loses contact ({loss})"));
                        }
                    }
                }
            }
        }
        out
    })
    .into_iter()
    .flatten()
    .collect();
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n"));
}

/// Random parameter sets over the whole validated space (`rollnoise fuzz --sets N` runs more): no
/// panic, no non-finite number where one is promised, mean force = P, and anything implausible
/// reported as an error, never as a result. Refusals by a cross-field check are allowed but must be
/// a minority (the ranges are meant to be usable together).
#[test]
fn random_parameter_sets_run_or_are_refused_with_a_reason() {
    let seeds: Vec<u64> = (0..200).collect();
    let outcomes = parallel(&seeds, |&s| (s, run_one(&random_params(s, 0.5))));
    let mut counts = [0usize; 4];
    let mut failed = Vec::new();
    for (s, o) in &outcomes {
        match o {
            Outcome::Refused(_) => counts[0] += 1,
            Outcome::Passed { .. } => counts[1] += 1,
            Outcome::Reported(_) => counts[2] += 1,
            Outcome::Failed(m) => {
                counts[3] += 1;
                failed.push(format!("seed {s}: {m}"));
            }
        }
    }
    eprintln!("random sets: {} refused, {} passed, {} reported, {} failed", counts[0], counts[1], counts[2], counts[3]);
    assert!(failed.is_empty(), "{}", failed.join("\n"));
    assert!(counts[1] > seeds.len() / 2, "too few runs: {counts:?}");
}

/// A run after any other run equals a fresh run of the same parameters to the last bit: the caches
/// are keyed by everything they depend on. Pairs of random sets (short runs), each B run once after
/// A with A's caches and once fresh.
#[test]
fn a_run_after_another_equals_a_fresh_run_bit_for_bit() {
    let mut pairs = Vec::new();
    for s in 0..40u64 {
        let a = random_params(1000 + s, 0.02);
        let mut b = random_params(2000 + s, 0.02);
        // Half the pairs share the track, so that the cached tables are candidates for reuse.
        if s % 2 == 0 {
            b.rail = a.rail.clone();
            b.support = a.support.clone();
            b.damping = a.damping.clone();
            b.speed_m_s = a.speed_m_s;
        }
        if a.validate().is_ok() && b.validate().is_ok() {
            pairs.push((a, b));
        }
        if pairs.len() == 6 {
            break;
        }
    }
    // And the case that once failed on the page: 150 km/h after 300 km/h.
    let mut slow = Params::default();
    slow.speed_m_s = 150.0 / 3.6;
    slow.simulation.duration_s = 0.1;
    let mut fast = slow.clone();
    fast.speed_m_s = 300.0 / 3.6;
    pairs.push((fast, slow));
    let bad: Vec<String> = parallel(&pairs, |(a, b)| {
        // The report holds no timings: equal runs serialise to the same bytes.
        let json = |r: Result<_, rollnoise::Error>| {
            r.map(|(r, _)| serde_json::to_string(&r).unwrap()).map_err(|e| e.to_string())
        };
        let mut workspace = Workspace::new();
        let _ = simulate(a, &mut workspace, &mut |_, _| true);
        let after = json(simulate(b, &mut workspace, &mut |_, _| true));
        let fresh = json(simulate(b, &mut Workspace::new(), &mut |_, _| true));
        (after != fresh).then(|| format!("speed {} after {}: results differ", b.speed_m_s, a.speed_m_s))
    })
    .into_iter()
    .flatten()
    .collect();
    assert!(bad.is_empty(), "{bad:?}");
}

/// The elastic wheel at 100 km/h on a grid that once made it blow up (128 steps per bay, 5.9 kHz:
/// modes above the Nyquist frequency) is now refused as too coarse for the bands, and on the automatic
/// grid it gives the same level as the rigid wheel within a few dB, without contact loss.
#[test]
fn elastic_wheel_at_100_kmh_is_sound() {
    let mut p = Params::default();
    p.speed_m_s = 100.0 / 3.6;
    p.simulation.duration_s = 0.3;
    p.simulation.steps_per_bay = Some(128);
    let e = p.validate().unwrap_err().to_string();
    assert!(e.contains("simulation.steps_per_bay") && e.contains("speed_m_s"), "{e}");
    p.simulation.steps_per_bay = None;
    let (elastic, _) = simulate(&p, &mut Workspace::new(), &mut |_, _| true).unwrap();
    p.wheel.rigid = true;
    let (rigid, _) = simulate(&p, &mut Workspace::new(), &mut |_, _| true).unwrap();
    let (e, r) = (elastic.mechanism(Mechanism::Time), rigid.mechanism(Mechanism::Time));
    eprintln!("100 km/h: L_WA elastic {:.1}, rigid {:.1} dB(A)", e.lwa_db.0, r.lwa_db.0);
    assert_eq!(e.contact_loss_fraction, Some(0.0));
    assert!((e.lwa_db.0 - r.lwa_db.0).abs() < 3.0);
    assert!(elastic.max_force_n < 2.0 * p.wheel.preload_n);
}

/// The coupled loop stays stable whatever the time step: on a grid whose Nyquist frequency (2.96 kHz)
/// lies below four of the wheel's modes (3.25–4.7 kHz), built directly (validation refuses such a
/// grid for results), the modes above 0.4 f_s act as static compliance and a smooth-rail run stays
/// bounded. With every mode stepped dynamically the same run gained energy every step.
#[test]
fn coupled_step_is_stable_with_modes_above_the_nyquist_frequency() {
    use rollnoise::grid::SimulationGrid;
    use rollnoise::model::Model;
    use rollnoise::simulation::run;
    use rollnoise::track::moving::{MovingIrfKey, MovingIrfTable};
    let mut p = Params::default();
    p.speed_m_s = 100.0 / 3.6;
    let steps = 128;
    let dt = p.support.spacing_m / (p.speed_m_s * steps as f64);
    let grid = SimulationGrid {
        time_step_s: dt,
        sampling_rate_hz: 1.0 / dt,
        steps_per_bay: steps,
        irf_positions_per_bay: 32,
        irf_length_s: 0.05,
        irf_lags: (0.05 / dt).ceil() as usize,
        irf_frequency_step_hz: 10.0,
        irf_length_auto: false,
    };
    let table = MovingIrfTable::build(&MovingIrfKey::for_grid(&p, &grid), &mut |_| true).unwrap();
    // The model on this coarse grid (the automatic grid would sample finer).
    let mut model = Model::new(&p).unwrap();
    model.grid = grid;
    let (dynamic, quasi) = model.wheel.split_modes(dt);
    assert!(!quasi.is_empty() && !dynamic.is_empty(), "{} dynamic, {} quasi-static", dynamic.len(), quasi.len());
    let n = 60 * steps;
    let h = run(&model, &table, &vec![0.0; n], 20 * steps, 40 * steps, &mut |_| true).unwrap();
    let (lo, hi) = h.force_n.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &f| (a.min(f), b.max(f)));
    assert!(lo > 0.5 * p.wheel.preload_n && hi < 1.5 * p.wheel.preload_n, "force {lo} … {hi} N");
}

/// What the page shows of a finished run beyond the report, on random parameter sets: the signals to
/// listen to (docs/theory.md §7.7) and the animation's deflection line (§1.12).
///
/// Listening: every run that finishes gives signals, each finite, with the mean square it states
/// (the f32 samples to 1e-5), the frequency-domain signal at the level of the report's bands it plays
/// (a synthesis with the report's PSD on the loop's bins: within 0.5 dB), and the heard difference of
/// the time-domain and frequency-domain signals equal to the report's over the played bands within
/// 1 dB, the page's promise (the time-domain loop is a periodogram of the whole record, the report's
/// spectrum a Welch average of Hann segments; at the default they differ by 0.48 dB). That holds for
/// the page's default record of 1 s (measured: within 0.54 dB over 22 runs with roughness in the played
/// bands); with 0.3 s records the same sets reached 1.21 dB, the two estimators' chance difference on a
/// short record (docs/theory.md §7.7). A run whose roughness does not reach the played bands must give
/// a silent frequency-domain signal together with −∞ dB in its bands.
///
/// Deflection: the lines are finite, 1 under the wheel, and reciprocal, `G₀(ξ+d|ξ) = G₀(ξ|ξ+d)`,
/// i.e. `S(d; ξ) C(ξ) = S(−d; ξ+d) C(ξ+d)` with `C` the point compliance (to 1e-6 of the largest
/// compliance), and within the bound `|S(d; ξ)|² ≤ C(ξ+d)/C(ξ)` that the positive-definite static
/// Green's function gives (Cauchy–Schwarz).
#[test]
fn random_sets_give_signals_to_listen_to_and_a_line_to_animate() {
    use rollnoise::listening;
    use rollnoise::pipeline::simulate_with_history;
    use rollnoise::track::deflection::DeflectionTable;
    let seeds: Vec<u64> = (300..340).collect();
    const DURATION_S: f64 = 1.0;
    let results = parallel(&seeds, |&s| {
        let p = random_params(s, DURATION_S);
        let mut out: Vec<String> = Vec::new();
        if p.validate().is_err() || !rollnoise::cost::estimate_run(&p, rollnoise::cost::Budget::this_platform()).ok {
            return (None, out);
        }
        // The deflection line, on a grid whose offsets land on the positions (Q = points per bay).
        let q_count = 24;
        let d = DeflectionTable::new(&p, q_count, q_count);
        let c = &d.point_compliance_m_per_n;
        let c_max = c.iter().cloned().fold(0.0, f64::max);
        let centre = d.offsets_m.len() / 2;
        for (q, row) in d.shape.iter().enumerate() {
            if row.iter().any(|x| !x.is_finite()) || c[q].partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                out.push(format!("seed {s}: deflection line at ξ_{q} not finite or compliance {} ≤ 0", c[q]));
                continue;
            }
            if row[centre] != 1.0 {
                out.push(format!("seed {s}: S(0; ξ_{q}) = {}", row[centre]));
            }
            for (j, &sj) in row.iter().enumerate() {
                let k = j as i64 - centre as i64; // d = k L / Q
                let q2 = (q as i64 + k).rem_euclid(q_count as i64) as usize;
                let back = d.shape[q2][(centre as i64 - k) as usize];
                let gap = (sj * c[q] - back * c[q2]).abs() / c_max;
                if gap > 1e-6 {
                    out.push(format!("seed {s}: reciprocity off by {gap:.1e} at ξ_{q}, d = {k}L/{q_count}"));
                }
                if sj * sj > c[q2] / c[q] * (1.0 + 1e-6) {
                    out.push(format!("seed {s}: |S|² = {} above C(ξ+d)/C(ξ) = {}", sj * sj, c[q2] / c[q]));
                }
            }
        }
        let mut ws = Workspace::new();
        let Ok((report, _, history)) = simulate_with_history(&p, &mut ws, &mut |_, _| true) else {
            return (None, out);
        };
        let signals = match listening::from_workspace(&p, &ws, &report, &history) {
            Ok(l) => l,
            Err(e) => {
                out.push(format!("seed {s}: no signals: {e}"));
                return (None, out);
            }
        };
        for (m, sig) in signals.signals.iter() {
            let ms = sig.samples_sqrt_w.iter().map(|&x| (x as f64) * (x as f64)).sum::<f64>()
                / sig.samples_sqrt_w.len() as f64;
            if sig.samples_sqrt_w.is_empty() || (ms / sig.mean_square_w - 1.0).abs() > 1e-5 {
                out.push(format!("seed {s}: {}: samples' mean square {ms} against {}", m.key(), sig.mean_square_w));
            }
        }
        let [t, f] = [Mechanism::Time, Mechanism::Freq].map(|m| &signals.signals[m]);
        let freq_gap = f.lw_played_db - f.lw_report_db;
        let heard_gap = (t.lw_played_db - f.lw_played_db) - (t.lw_report_db - f.lw_report_db);
        let silent = [f.lw_played_db, f.lw_report_db].map(|l| l == f64::NEG_INFINITY);
        if silent[0] != silent[1] {
            out.push(format!(
                "seed {s}: the frequency-domain signal plays {} dB, its bands hold {} dB",
                f.lw_played_db, f.lw_report_db
            ));
        }
        if silent[0] {
            // The roughness table does not reach the played bands at this speed: nothing to compare.
            return (None, out);
        }
        if !(freq_gap.abs() < 0.5) {
            out.push(format!("seed {s}: the frequency-domain signal plays {freq_gap:+.2} dB off its bands ({} against {}; time {} against {})", f.lw_played_db, f.lw_report_db, t.lw_played_db, t.lw_report_db));
        }
        if !(heard_gap.abs() < 1.0) {
            out.push(format!("seed {s}: the heard time − freq difference is {heard_gap:+.2} dB off the report's ({} km/h, record {} s)", p.speed_m_s * 3.6, report.recorded_steps as f64 * report.time_step_s));
        }
        (Some((freq_gap, heard_gap)), out)
    });
    let gaps: Vec<(f64, f64)> = results.iter().filter_map(|(g, _)| *g).collect();
    let worst = |f: fn(&(f64, f64)) -> f64| gaps.iter().map(f).map(f64::abs).fold(0.0, f64::max);
    eprintln!(
        "listening on {} random runs: frequency-domain signal within {:.2} dB of its bands, heard difference within {:.2} dB",
        gaps.len(),
        worst(|g| g.0),
        worst(|g| g.1)
    );
    let failures: Vec<&String> = results.iter().flat_map(|(_, o)| o).collect();
    assert!(failures.is_empty(), "{} failures:\n{failures:#?}", failures.len());
    assert!(gaps.len() >= 15, "too few runs to listen to: {}", gaps.len());
}
