//! Checks of the causal moving-IRF kernel (track::moving) against the exact stationary Green's
//! function, its own convergence, and the paper's speed-split pinned–pinned peak.

// Native only: for wasm32 (`wasm-pack test`, scripts/test-wasm.sh) this file compiles to nothing;
// the browser tests are tests/wasm.rs.
#![cfg(not(target_arch = "wasm32"))]

use rollnoise::params::{DampingModel, Params};
use rollnoise::track::moving::{MovingIrfKey, MovingIrfTable};
use rollnoise::track::Track;

fn db(x: f64) -> f64 {
    20.0 * x.log10()
}

fn build(key: &MovingIrfKey) -> MovingIrfTable {
    MovingIrfTable::build(key, &mut |_| true).unwrap()
}

fn freqs() -> Vec<f64> {
    rollnoise::track::log_grid(30.0, 5000.0, 60)
}

/// With v → 0 and the exactly causal viscous law, the kernel's hold-corrected receptance must equal
/// the exact stationary G(ξ|ξ) of the Floquet solution. Tolerance: 0.1 dB to 3 kHz (the remaining
/// difference is aliasing from above 1/Δt = 17.8 kHz, which grows towards Nyquist: 0.5 dB to 5 kHz).
#[test]
fn stationary_limit_of_moving_kernel_matches_exact_receptance() {
    let mut p = Params::default();
    p.damping.model = DampingModel::Viscous;
    let mut key = MovingIrfKey::for_params(&p);
    key.speed_m_s = 0.0;
    let table = build(&key);
    assert!(
        table.noncausal_energy_fraction < 1e-4,
        "viscous kernel must be causal: {}",
        table.noncausal_energy_fraction
    );
    let track = Track::new(&p);
    let l = p.support.spacing_m;
    for q in [0, key.positions_per_bay / 4, key.positions_per_bay / 2] {
        let x = q as f64 * l / key.positions_per_bay as f64;
        for f in freqs() {
            let exact = track.at(f).floquet(0).green(x, x).norm();
            let got = table.receptance(q, f).norm();
            let tol = if f <= 3000.0 { 0.1 } else { 0.5 };
            assert!(
                (db(got) - db(exact)).abs() < tol,
                "q={q} f={f:.0}: kernel {:.3} dB, exact {:.3} dB",
                db(got),
                db(exact)
            );
        }
    }
}

/// The moving kernel tends to the stationary one as v → 0. At lower speed the bay takes more steps
/// (Δt kept at the default 56 µs), and the largest difference from the stationary causal kernel
/// (30 Hz – 5 kHz, force at mid-span) must shrink with v and be below 1 dB at 10 km/h, the slowest
/// speed accepted (the remaining split of the pinned–pinned peak is ±v/(2L) = ±2.3 Hz).
#[test]
fn moving_kernel_tends_to_stationary_as_speed_vanishes() {
    let mut worst = Vec::new();
    for (speed, steps) in [(150.0 / 3.6, 256), (40.0 / 3.6, 960), (10.0 / 3.6, 3840)] {
        let mut p = Params::default();
        p.damping.model = DampingModel::Viscous;
        p.speed_m_s = speed;
        p.simulation.steps_per_bay = Some(steps);
        p.validate().unwrap();
        let key = MovingIrfKey::for_params(&p);
        let mut still = key.clone();
        still.speed_m_s = 0.0;
        let (a, b) = (build(&key), build(&still));
        let q = key.positions_per_bay / 2;
        let w = freqs()
            .into_iter()
            .map(|f| (db(a.receptance(q, f).norm()) - db(b.receptance(q, f).norm())).abs())
            .fold(0.0, f64::max);
        worst.push(w);
    }
    assert!(worst[0] > worst[1] && worst[1] > worst[2], "differences do not shrink with speed: {worst:?}");
    assert!(worst[2] < 1.0, "{worst:?}");
}

/// Doubling the IRF length (0.05 → 0.1 s) and halving the frequency step of the inverse transform
/// (10 → 5 Hz) change the moving receptance by less than 0.05 dB (100 Hz – 5 kHz): the defaults are
/// converged.
#[test]
fn irf_length_and_frequency_step_are_converged() {
    let p = Params::default();
    let base = build(&MovingIrfKey::for_params(&p));
    let mut long = MovingIrfKey::for_params(&p);
    long.lags *= 2;
    long.frequency_step_hz *= 0.5;
    let long = build(&long);
    let mut fine = MovingIrfKey::for_params(&p);
    fine.frequency_step_hz *= 0.5;
    let fine = build(&fine);
    let mid = p.grid().irf_positions_per_bay / 2;
    for f in rollnoise::track::log_grid(100.0, 5000.0, 40) {
        for q in [0, mid] {
            let b = db(base.receptance(q, f).norm());
            let s = db(long.receptance(q, f).norm());
            let g = db(fine.receptance(q, f).norm());
            assert!((b - s).abs() < 0.05, "length: f={f:.0} q={q}: {b:.3} vs {s:.3}");
            assert!((b - g).abs() < 0.05, "df: f={f:.0} q={q}: {b:.3} vs {g:.3}");
        }
    }
}

/// Paper Fig. 4 / docs/theory.md §2: the forward speed splits the pinned–pinned peak. For a force applied
/// at mid-span the moving receptance has maxima near f_pp ± v/(2L) (the pinned–pinned mode seen from
/// a point crossing a bay in L/v), and at f_pp itself lies well below the stationary peak.
#[test]
fn forward_speed_splits_the_pinned_pinned_peak() {
    let p = Params::default();
    let track = Track::new(&p);
    let table = build(&MovingIrfKey::for_params(&p));
    let fpp = track.locate_pinned_pinned_hz();
    let half_split = p.speed_m_s / (2.0 * p.support.spacing_m);
    let q = p.grid().irf_positions_per_bay / 2;
    let peak_in = |lo: f64, hi: f64| {
        let grid = rollnoise::track::log_grid(lo, hi, 200);
        let (i, _) =
            grid.iter().map(|&f| table.receptance(q, f).norm()).enumerate().max_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
        grid[i]
    };
    let lower = peak_in(fpp - 2.0 * half_split, fpp - 0.3 * half_split);
    let upper = peak_in(fpp + 0.3 * half_split, fpp + 2.0 * half_split);
    assert!((lower - (fpp - half_split)).abs() < 0.4 * half_split, "lower peak {lower:.0} Hz, f_pp {fpp:.0}");
    assert!((upper - (fpp + half_split)).abs() < 0.4 * half_split, "upper peak {upper:.0} Hz, f_pp {fpp:.0}");
    let l = p.support.spacing_m;
    let stationary = track.at(fpp).floquet(0).green(l / 2.0, l / 2.0).norm();
    assert!(db(stationary) - db(table.receptance(q, fpp).norm()) > 5.0);
}

/// docs/theory.md §0.3: the hysteretic law's IRF puts about 3 % of its energy at τ < 0 for Table 1.
#[test]
fn hysteretic_kernel_reports_its_noncausal_energy() {
    let table = build(&MovingIrfKey::for_params(&Params::default()));
    let e = table.noncausal_energy_fraction;
    assert!((0.01..0.06).contains(&e), "non-causal energy fraction {e}");
}

/// The key of `p`'s moving kernel shortened to 8 positions and 0.02 s, for quick tests.
fn short_key(p: &Params) -> MovingIrfKey {
    let mut key = MovingIrfKey::for_params(p);
    key.positions_per_bay = 8;
    key.lags = (0.02 / key.time_step_s) as usize;
    key
}

/// The tables are split over threads by blocks of frequencies (moving kernel) and by frequency (stationary
/// kernel, ESD1), and put together in a fixed order (src/parallel.rs): one thread and three threads
/// give bit-identical tables, and a stationary kernel that takes the moving kernel's lag-0 tail equals
/// one that computes its own. A shortened grid (8 positions, 0.02 s) keeps the test quick.
#[test]
fn tables_are_bit_identical_for_any_number_of_threads_and_with_a_shared_tail() {
    use rollnoise::parallel::with_threads;
    let p = Params::default();
    let key = short_key(&p);
    let one = with_threads(1, || build(&key));
    let three = with_threads(3, || build(&key));
    assert_eq!(one.weights, three.weights);
    assert_eq!(one.noncausal_energy_fraction, three.noncausal_energy_fraction);
    assert_eq!(one.lag0_tail, three.lag0_tail);
    let mut skey = key.clone();
    skey.speed_m_s = 0.0;
    let own = with_threads(1, || build(&skey));
    let shared =
        with_threads(3, || MovingIrfTable::build_reusing_tail(&skey, Some(&one.lag0_tail), &mut |_| true).unwrap());
    assert!(one.lag0_tail.fits(&skey));
    assert_eq!(own.weights, shared.weights);
    assert_eq!(own.noncausal_energy_fraction, shared.noncausal_energy_fraction);
    // A tail of another time step is not taken.
    let mut finer = skey.clone();
    finer.time_step_s /= 2.0;
    finer.steps_per_bay *= 2;
    assert!(!one.lag0_tail.fits(&finer));
    let track = Track::new(&p);
    let esd1 = |n| with_threads(n, || rollnoise::track::energy::Esd1Table::build(&track, 2000.0));
    assert_eq!(esd1(1), esd1(3));
}

/// The stationary kernel on the moving kernel's own grid takes the point receptances that the
/// moving kernel's build found at its load positions (the same Floquet tables at Δn = 0, the same
/// sums: docs/theory.md §2.10): it is the stationary kernel built alone, bit for bit, on one
/// thread and on three, and from a moving kernel put together from parts. On another time step
/// (oversampled), or at another speed's grid, there is nothing to take and it builds its own.
#[test]
fn the_stationary_kernel_beside_the_moving_one_is_the_one_built_alone() {
    use rollnoise::parallel::with_threads;
    use rollnoise::track::moving::{KernelPart, KernelUnits};
    for pads in [1e9, 1e8] {
        let mut p = Params::default();
        p.support.pad_stiffness_n_m = pads;
        let key = short_key(&p);
        let moving = build(&key);
        let mut skey = key.clone();
        skey.speed_m_s = 0.0;
        assert!(moving.point_receptances_for(&skey).is_some_and(|r| r.iter().all(Option::is_some)));
        let alone = build(&skey);
        for threads in [1, 3] {
            let beside = with_threads(threads, || {
                MovingIrfTable::build_stationary_beside(&skey, &moving, &mut |_| true).unwrap()
            });
            assert_eq!(beside.weights, alone.weights, "pads {pads}, {threads} threads");
            assert_eq!(beside.noncausal_energy_fraction, alone.noncausal_energy_fraction);
            assert_eq!(beside.max_floquet_samples, alone.max_floquet_samples);
        }
        let n = KernelUnits::of(&key).count();
        let parts = [0..3, 3..n].map(|r| {
            KernelPart::from_flat(&MovingIrfTable::build_part(&key, r, &mut |_| true).unwrap().to_flat()).unwrap()
        });
        let assembled = MovingIrfTable::from_parts(&key, parts.to_vec()).unwrap();
        let beside = MovingIrfTable::build_stationary_beside(&skey, &assembled, &mut |_| true).unwrap();
        assert_eq!(beside.weights, alone.weights, "pads {pads}, from parts");
        let mut finer = skey.clone();
        finer.time_step_s /= 2.0;
        finer.steps_per_bay *= 2;
        assert!(moving.point_receptances_for(&finer).is_none(), "another time step");
        let beside = MovingIrfTable::build_stationary_beside(&finer, &moving, &mut |_| true).unwrap();
        assert_eq!(beside.weights, build(&finer).weights);
        assert!(alone.point_receptances_for(&skey).is_none(), "a stationary table keeps none");
    }
}

/// The page builds the moving kernel in parts on several Workers: parts of any split of its units
/// of work (frequency blocks, then blocks of the lag-0 tail), each through its flat
/// (Float64Array) form, put together in any order, give the table `build` gives, bit for bit; a
/// Workspace that is offered it uses it (and runs to the same report as one that built its own);
/// parts that do not cover the units once are refused.
#[test]
fn a_kernel_built_in_parts_is_the_kernel_built_whole() {
    use rollnoise::track::moving::{KernelPart, KernelUnits};
    let p = Params::default();
    let key = short_key(&p);
    let whole = build(&key);
    let units = KernelUnits::of(&key);
    let n = units.count();
    assert_eq!((units.moving.len(), units.tail.len()), (12, 4), "a small table: 12 frequency blocks");
    let b = units.moving.len();
    for cuts in [vec![0, n], vec![0, 3, n], vec![0, 1, b - 1, b + 1, n], vec![0, b, n]] {
        let mut parts: Vec<KernelPart> = cuts
            .windows(2)
            .map(|c| {
                let part = MovingIrfTable::build_part(&key, c[0]..c[1], &mut |_| true).unwrap();
                KernelPart::from_flat(&part.to_flat()).unwrap()
            })
            .collect();
        parts.reverse();
        let assembled = MovingIrfTable::from_parts(&key, parts).unwrap();
        assert_eq!(assembled.weights, whole.weights, "cuts {cuts:?}");
        assert_eq!(assembled.lag0_tail, whole.lag0_tail, "cuts {cuts:?}");
        assert_eq!(assembled.noncausal_energy_fraction, whole.noncausal_energy_fraction);
        assert_eq!(assembled.max_floquet_samples, whole.max_floquet_samples);
    }
    // One unit a call, as the page's Workers build their shares: in order (each call carries on
    // from the phases where the one before ended), backwards (each starts the recurrences anew),
    // and in order with another key's part in between (whose phases must not be taken).
    let mut other_key = key.clone();
    other_key.lags += 2;
    for order in ["up", "down", "up, another key between"] {
        let mut list: Vec<usize> = (0..n).collect();
        if order == "down" {
            list.reverse();
        }
        let parts: Vec<KernelPart> = list
            .iter()
            .map(|&u| {
                if order.contains("another") && u == 5 {
                    MovingIrfTable::build_part(&other_key, 5..6, &mut |_| true).unwrap();
                }
                MovingIrfTable::build_part(&key, u..u + 1, &mut |_| true).unwrap()
            })
            .collect();
        let assembled = MovingIrfTable::from_parts(&key, parts).unwrap();
        assert_eq!(assembled.weights, whole.weights, "one unit a call, {order}");
        assert_eq!(assembled.lag0_tail, whole.lag0_tail, "one unit a call, {order}");
    }
    let half = MovingIrfTable::build_part(&key, 0..n / 2, &mut |_| true).unwrap();
    assert!(MovingIrfTable::from_parts(&key, vec![half.clone()]).is_err(), "half the units");
    assert!(MovingIrfTable::from_parts(&key, vec![half.clone(), half.clone()]).is_err(), "twice the same half");
    assert!(KernelPart::from_flat(&half.to_flat()[1..]).is_err(), "a truncated part");
    assert!(MovingIrfTable::build_part(&key, n / 2..n + 1, &mut |_| true).is_err(), "beyond the units");
    // A part of another key's size does not fit.
    let mut other = key.clone();
    other.lags += 1;
    let rest = MovingIrfTable::build_part(&other, n / 2..n, &mut |_| true).unwrap();
    assert!(MovingIrfTable::from_parts(&key, vec![half.clone(), rest]).is_err(), "a part with other lags");
    // The lag-0 tail computed on its own is the one the parts put together.
    assert_eq!(rollnoise::track::moving::Lag0Tail::for_key(&key), whole.lag0_tail);

    // The workspace takes an offered table of the key it needs, and the run is the same.
    use rollnoise::workspace::Workspace;
    let mut q = Params::default();
    q.simulation.duration_s = 0.1;
    // On the moving kernel's own grid the stationary kernel takes its point receptances: nothing to
    // build in parts. With 96 steps a bay (Δt = 75 µs) it is oversampled twice, and built in parts.
    let mut same_grid = Workspace::new();
    let needed = same_grid.moving_key_to_build(&q).unwrap();
    same_grid.offer_moving_table(build(&needed));
    assert_eq!(same_grid.stationary_key_to_build(&q), None, "on the moving kernel's grid");
    q.simulation.steps_per_bay = Some(96);
    let mut own = Workspace::new();
    let (want, _) = rollnoise::pipeline::simulate(&q, &mut own, &mut |_, _| true).unwrap();
    let mut offered = Workspace::new();
    let needed = offered.moving_key_to_build(&q).expect("an empty workspace needs a kernel");
    let units = KernelUnits::of(&needed).count();
    let parts =
        [0..5, 5..units].into_iter().map(|r| MovingIrfTable::build_part(&needed, r, &mut |_| true).unwrap()).collect();
    let table = MovingIrfTable::from_parts(&needed, parts).unwrap();
    offered.offer_moving_table(table.clone());
    let (got, _) = rollnoise::pipeline::simulate(&q, &mut offered, &mut |_, _| true).unwrap();
    assert_eq!(serde_json::to_string(&got).unwrap(), serde_json::to_string(&want).unwrap());
    assert_eq!(offered.moving_key_to_build(&q), None, "cached after the run");
    // A run above the cost budget gets no key: it is refused before any part is built.
    let mut costly = q.clone();
    costly.simulation.irf_length_s = Some(0.5);
    costly.simulation.irf_frequency_step_hz = Some(0.5);
    assert!(!rollnoise::cost::estimate_run(&costly, rollnoise::cost::Budget::this_platform()).ok);
    assert_eq!(Workspace::new().moving_key_to_build(&costly), None);
    // It is the offered table that the run uses: a doctored one changes the result.
    let mut doctored = table;
    doctored.weights.iter_mut().flatten().for_each(|w| *w *= 1.01);
    let mut other = Workspace::new();
    other.offer_moving_table(doctored);
    let (changed, _) = rollnoise::pipeline::simulate(&q, &mut other, &mut |_, _| true).unwrap();
    use rollnoise::mechanism::Mechanism;
    assert_ne!(changed.mechanisms[Mechanism::Time].lwa_db.0, want.mechanisms[Mechanism::Time].lwa_db.0);
}

/// The page builds the stationary kernel in parts too, split over its frequencies: parts of any
/// split, each through its flat form, put together in any order, give the table `build` gives, bit
/// for bit (with the moving kernel's lag-0 tail or its own); a Workspace offered both kernels asks
/// for the stationary one's key only once the moving one is there, uses it, and runs to the same
/// report as one that built its own; parts that do not cover the frequencies once are refused.
#[test]
fn a_stationary_kernel_built_in_parts_is_the_kernel_built_whole() {
    use rollnoise::track::moving::StationaryPart;
    use rollnoise::workspace::Workspace;
    let p = Params::default();
    let mut key = short_key(&p);
    key.speed_m_s = 0.0;
    let n = key.transform_points();
    let whole = build(&key);
    for cuts in [vec![0, n], vec![0, 1, n], vec![0, 100, n / 2, n]] {
        let mut parts: Vec<StationaryPart> = cuts
            .windows(2)
            .map(|c| {
                let part = MovingIrfTable::build_stationary_part(&key, c[0]..c[1], &mut |_| true).unwrap();
                StationaryPart::from_flat(&part.to_flat()).unwrap()
            })
            .collect();
        parts.reverse();
        let assembled = MovingIrfTable::from_stationary_parts(&key, parts, None).unwrap();
        assert_eq!(assembled.weights, whole.weights, "cuts {cuts:?}");
        assert_eq!(assembled.noncausal_energy_fraction, whole.noncausal_energy_fraction);
        assert_eq!(assembled.max_floquet_samples, whole.max_floquet_samples);
    }
    let half = MovingIrfTable::build_stationary_part(&key, 0..n / 2, &mut |_| true).unwrap();
    assert!(MovingIrfTable::from_stationary_parts(&key, vec![half.clone()], None).is_err(), "half the frequencies");
    assert!(
        MovingIrfTable::from_stationary_parts(&key, vec![half.clone(), half.clone()], None).is_err(),
        "twice the same half"
    );
    assert!(StationaryPart::from_flat(&half.to_flat()[1..]).is_err(), "a truncated part");
    assert!(MovingIrfTable::build_stationary_part(&key, n / 2..n + 1, &mut |_| true).is_err(), "beyond the grid");
    let moving = short_key(&p);
    assert!(MovingIrfTable::build_stationary_part(&moving, 0..10, &mut |_| true).is_err(), "a moving key");

    // The workspace: no stationary key before the moving kernel is offered; then the key of the
    // table its run builds, and the run with both kernels offered is the run of an empty workspace.
    let mut q = Params::default();
    q.simulation.duration_s = 0.1;
    // On the moving kernel's own grid the stationary kernel takes its point receptances: nothing to
    // build in parts. With 96 steps a bay (Δt = 75 µs) it is oversampled twice, and built in parts.
    let mut same_grid = Workspace::new();
    let needed = same_grid.moving_key_to_build(&q).unwrap();
    same_grid.offer_moving_table(build(&needed));
    assert_eq!(same_grid.stationary_key_to_build(&q), None, "on the moving kernel's grid");
    q.simulation.steps_per_bay = Some(96);
    let mut own = Workspace::new();
    let (want, _) = rollnoise::pipeline::simulate(&q, &mut own, &mut |_, _| true).unwrap();
    let mut offered = Workspace::new();
    assert_eq!(offered.stationary_key_to_build(&q), None, "no moving kernel offered yet");
    let needed = offered.moving_key_to_build(&q).unwrap();
    offered.offer_moving_table(build(&needed));
    let skey = offered.stationary_key_to_build(&q).expect("the moving kernel is offered");
    let sn = skey.transform_points();
    let parts =
        [0..7, 7..sn].into_iter().map(|r| MovingIrfTable::build_stationary_part(&skey, r, &mut |_| true).unwrap());
    offered.offer_stationary_table(&skey, parts.collect()).unwrap();
    let (got, _) = rollnoise::pipeline::simulate(&q, &mut offered, &mut |_, _| true).unwrap();
    assert_eq!(serde_json::to_string(&got).unwrap(), serde_json::to_string(&want).unwrap());
    let (own_moving, own_stationary) = own.kernel_tables(&q, &mut |_, _| true).unwrap();
    let (got_moving, got_stationary) = offered.kernel_tables(&q, &mut |_, _| true).unwrap();
    assert_eq!(got_stationary.key, skey, "the offered key is the one a run builds");
    assert_eq!(got_stationary.weights, own_stationary.weights);
    assert_eq!(got_moving.weights, own_moving.weights);

    // It is the offered stationary table that the run uses: greens of another track (softer pads)
    // offered under this key change the frequency-domain result; the time domain stays.
    let mut soft = q.clone();
    soft.support.pad_stiffness_n_m /= 4.0;
    let mut soft_key = skey.clone();
    soft_key.track = rollnoise::track::Track::new(&soft);
    let foreign = MovingIrfTable::build_stationary_part(&soft_key, 0..sn, &mut |_| true).unwrap();
    let mut other = Workspace::new();
    other.offer_moving_table(build(&needed));
    other.offer_stationary_table(&skey, vec![foreign]).unwrap();
    let (changed, _) = rollnoise::pipeline::simulate(&q, &mut other, &mut |_, _| true).unwrap();
    use rollnoise::mechanism::Mechanism;
    assert_ne!(changed.mechanisms[Mechanism::Freq].lwa_db.0, want.mechanisms[Mechanism::Freq].lwa_db.0);
    assert_eq!(changed.mechanisms[Mechanism::Time].lwa_db.0, want.mechanisms[Mechanism::Time].lwa_db.0);
}

/// The lag loop's AVX version (chosen at run time on x86-64 processors that have it) and its
/// portable version give the same kernel to the bit: the whole `simulate` output, off the default
/// (soft pads on 0.65 m bays at 100 km/h, where the receiver bays' segments have other lengths), is
/// the same but for its timings with `ROLLNOISE_LAG_LOOP=portable`. On a processor without AVX both
/// runs take the portable loop and the check says nothing; the test says so.
#[test]
fn the_lag_loops_avx_and_portable_versions_give_the_same_bits() {
    let run = |portable: bool| {
        let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_rollnoise"));
        cmd.args([
            "simulate",
            "--set",
            "support.pad_stiffness_n_m=1.2e8",
            "--set",
            "support.spacing_m=0.65",
            "--set",
            "speed_m_s=27.8",
            "--duration-s",
            "0.2",
        ]);
        if portable {
            cmd.env("ROLLNOISE_LAG_LOOP", "portable");
        }
        let out = cmd.output().expect("runs rollnoise");
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let mut v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
        v.as_object_mut().expect("an object").retain(|k, _| !k.contains("timing"));
        v.to_string() // every number printed to its last bit (serde_json's `float_roundtrip`)
    };
    #[cfg(target_arch = "x86_64")]
    if !std::arch::is_x86_feature_detected!("avx") {
        eprintln!("no AVX on this processor: both runs take the portable lag loop");
    }
    let (avx, portable) = (run(false), run(true));
    assert!(avx.len() > 100_000, "a whole report: {} bytes", avx.len());
    assert!(avx == portable, "the AVX and the portable lag loop differ");
}

/// `receptance_on_fft_grid` keeps its first grid: asked again for it, the same values (a rerun that
/// keeps the track), asked for another n, that grid's own values, and the kept one stays right; an
/// FFT grid frequency's value is the discrete receptance there.
#[test]
fn the_receptance_on_an_fft_grid_is_kept_for_its_grid_only() {
    let key = short_key(&Params::default());
    let table = build(&key);
    let fresh = || build(&key);
    let first = table.receptance_on_fft_grid(512);
    assert_eq!(first, fresh().receptance_on_fft_grid(512), "the first grid");
    assert_eq!(table.receptance_on_fft_grid(512), first, "asked again");
    let other = table.receptance_on_fft_grid(256);
    assert_eq!(other, fresh().receptance_on_fft_grid(256), "another grid is computed, not the kept one");
    assert_eq!(other[0].len(), 129);
    assert_eq!(table.receptance_on_fft_grid(512), first, "the kept grid after another");
    // Bin k of the 512-point grid is f = k/(512 Δt): the discrete receptance there, over sinc².
    let dt = key.time_step_s;
    let k = 37;
    let f = k as f64 / (512.0 * dt);
    let sinc = |x: f64| (std::f64::consts::PI * x).sin() / (std::f64::consts::PI * x);
    let want = table.discrete_receptance(3, f) / sinc(k as f64 / 512.0).powi(2);
    let got = first[3][k];
    assert!((got - want).norm() <= 1e-9 * want.norm(), "bin {k}: {got} against {want}");
}

/// The tail fraction (docs/theory.md §8.3) is, to the bit, the sum written out: for each band's 8
/// frequencies and each tabulated position, the weights times the phases `e^{−i2πf mΔt}` (by the
/// same recurrence), split at 3M/4, for Table 1 and soft pads and two contact compliances.
#[test]
fn the_tail_fraction_is_the_sum_written_out() {
    use num_complex::Complex64 as C;
    let brute = |t: &MovingIrfTable, c_h: f64| -> f64 {
        let dt = t.key.time_step_s;
        let mut worst = 0.0f64;
        for band in -17..=7 {
            let centre = 1000.0 * 10f64.powf(band as f64 / 10.0);
            for w in &t.weights {
                let start = 3 * w.len() / 4;
                let (mut num, mut den) = (0.0, 0.0);
                for i in 0..8 {
                    let f = centre * 10f64.powf((i as f64 + 0.5) / 80.0 - 0.05);
                    let step = C::from_polar(1.0, -2.0 * std::f64::consts::PI * f * dt);
                    let (mut head, mut tail, mut ph) = (C::new(0.0, 0.0), C::new(0.0, 0.0), C::new(1.0, 0.0));
                    for (m, &x) in w.iter().enumerate() {
                        if m < start {
                            head += x * ph;
                        } else {
                            tail += x * ph;
                        }
                        ph *= step;
                    }
                    num += tail.norm_sqr();
                    den += (head + tail + c_h).norm_sqr();
                }
                worst = worst.max((num / den.max(1e-300)).sqrt());
            }
        }
        worst
    };
    for pad in [1e9, 1e8] {
        let mut p = Params::default();
        p.support.pad_stiffness_n_m = pad;
        let t = build(&short_key(&p));
        for c_h in [0.0, 1e-9] {
            let (got, want) = (t.tail_fraction(c_h), brute(&t, c_h));
            assert!(want > 0.0 && got.to_bits() == want.to_bits(), "pads {pad}, c_H {c_h}: {got} against {want}");
        }
    }
}
