//! The cost model (src/cost.rs) at the edges of what it guards: every grid setting at the end of its
//! own range, alone and together, is either within the budget or refused before any work; the
//! estimate grows with each setting as the algorithm's cost does; and it covers the memory the
//! tables really hold. No wall-clock assertion: speed belongs to `rollnoise bench`.
#![cfg(not(target_arch = "wasm32"))]

use rollnoise::cost::{estimate_run, estimate_track, Budget, MAX_TRACK_POINTS};
use rollnoise::params::Params;
use rollnoise::pipeline::simulate;
use rollnoise::track::moving::{MovingIrfKey, MovingIrfTable};
use rollnoise::workspace::Workspace;
use rollnoise::Error;

fn with(set: &[&str]) -> Params {
    let owned: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    Params::default().with_overrides(&owned).unwrap()
}

#[test]
fn the_default_run_fits_both_budgets_with_room() {
    let p = Params::default();
    for b in [Budget::NATIVE, Budget::BROWSER] {
        let e = estimate_run(&p, b);
        assert!(e.ok, "{}", e.message);
        assert!(e.seconds_estimate < 0.2 * b.max_seconds && e.memory_bytes < 0.2 * b.max_memory_bytes, "{e:?}");
    }
}

#[test]
fn each_setting_at_the_end_of_its_range_is_within_budget_or_refused_before_work() {
    let corners: [&[&str]; 9] = [
        &["simulation.steps_per_bay=65536"],
        &["simulation.irf_positions_per_bay=256", "simulation.steps_per_bay=256"],
        &["simulation.irf_length_s=0.5"],
        &["simulation.irf_frequency_step_hz=0.5"],
        &["simulation.duration_s=20", "speed_m_s=111.1"],
        &["simulation.run_in_bays=1000", "speed_m_s=2.7778"],
        &["simulation.welch_segment=1048576"],
        &["speed_m_s=2.7778", "support.spacing_m=1.0"],
        &[
            "simulation.irf_length_s=0.5",
            "simulation.irf_frequency_step_hz=0.5",
            "simulation.steps_per_bay=65536",
            "simulation.irf_positions_per_bay=256",
            "simulation.duration_s=20",
        ],
    ];
    let mut refused = 0;
    for set in corners {
        let Ok(p) = Params::default().with_overrides(&set.iter().map(|s| s.to_string()).collect::<Vec<_>>()) else {
            refused += 1; // a grid conflict, refused by validation with both fields named
            continue;
        };
        let e = estimate_run(&p, Budget::NATIVE);
        if !e.ok {
            refused += 1;
            assert!(e.message.contains("lower simulation."), "{set:?}: {}", e.message);
            // The run itself refuses at once, with the same message (no work done).
            let t = std::time::Instant::now();
            match simulate(&p, &mut Workspace::new(), &mut |_, _| true) {
                Err(Error::TooExpensive(m)) => assert_eq!(m, e.message),
                other => panic!(
                    "{set:?}: {:?}",
                    other.map(|(r, _)| r.mechanism(rollnoise::mechanism::Mechanism::Time).lwa_db)
                ),
            }
            assert!(t.elapsed().as_secs_f64() < 1.0, "refusal took {:?}", t.elapsed());
        }
    }
    assert!(refused >= 3, "the corners should include refusals ({refused})");
}

#[test]
fn the_estimate_grows_with_each_cost_driver() {
    let base = estimate_run(&Params::default(), Budget::NATIVE);
    let longer = estimate_run(&with(&["simulation.irf_length_s=0.1"]), Budget::NATIVE);
    // Twice the lags and twice the transform frequencies: about four times the kernel's work.
    assert!(longer.operations > 3.0 * base.operations, "{} vs {}", longer.operations, base.operations);
    let finer = estimate_run(&with(&["simulation.steps_per_bay=256"]), Budget::NATIVE);
    assert!(finer.operations > 3.0 * base.operations && finer.memory_bytes > 1.5 * base.memory_bytes);
    let slow = estimate_run(&with(&["speed_m_s=2.7778"]), Budget::NATIVE);
    // At 10 km/h the bay has 28 times the steps: the loop's kernel rows (8 S M bytes, 26 MB) then
    // dominate the memory (6.8 MB at the default, 46 MB here).
    assert!(slow.memory_bytes > 5.0 * base.memory_bytes, "{} vs {}", slow.memory_bytes, base.memory_bytes);
    let track = estimate_track(&Params::default(), MAX_TRACK_POINTS + 1, Budget::NATIVE);
    assert!(!track.ok && track.message.contains("frequency points"));
}

#[test]
fn the_memory_estimate_covers_the_tables_the_run_holds() {
    for set in [&[][..], &["speed_m_s=11.11"][..], &["simulation.irf_length_s=0.1"][..]] {
        let p = with(set);
        let g = p.grid();
        let table = MovingIrfTable::build(&MovingIrfKey::for_params(&p), &mut |_| true).unwrap();
        // The loop lays the kernel out at every step position: S × M weights.
        let held = table.memory_bytes() + 8 * g.steps_per_bay * g.irf_lags;
        let e = estimate_run(&p, Budget::NATIVE);
        assert!(e.memory_bytes >= held as f64, "{set:?}: estimate {} < held {held}", e.memory_bytes);
    }
}
