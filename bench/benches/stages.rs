//! Criterion benchmarks of the expensive stages of a run, on the default parameters (Table 1,
//! TSI + 3 dB, seed 1, 1 s after run-in): `cargo bench -p rollnoise-bench`.
//!
//! Every stage takes from tens of milliseconds to about a second, so each is sampled flat (the same
//! number of iterations in each of 10 samples) over about 6 s; for a stage slower than 0.6 s
//! criterion stretches that to 10 iterations and prints a warning saying so. The suite runs in
//! about a minute on 2 cores. `cargo bench -p rollnoise-bench -- NAME` runs one bench.

use criterion::{criterion_group, criterion_main, Criterion, SamplingMode};
use rollnoise::model::Model;
use rollnoise::pipeline::simulate;
use rollnoise::track::energy::Esd1Table;
use rollnoise::track::moving::{MovingIrfKey, MovingIrfTable};
use rollnoise::track::Track;
use rollnoise::workspace::{Workspace, ESD1_MAX_FREQUENCY_HZ};
use rollnoise::Params;
use std::hint::black_box;
use std::time::Duration;

fn stages(c: &mut Criterion) {
    let p = Params::default();
    let mut g = c.benchmark_group("stages");
    g.sampling_mode(SamplingMode::Flat);

    // The moving rail kernel of the default grid (the largest part of the track tables).
    let key = MovingIrfKey::for_params(&p);
    g.bench_function("moving_irf_table", |b| {
        b.iter(|| MovingIrfTable::build(black_box(&key), &mut |_| true).expect("moving IRF table"))
    });

    // One rough-rail run of the time-stepping loop (run-in and record) on a prebuilt kernel.
    let table = MovingIrfTable::build(&key, &mut |_| true).expect("moving IRF table");
    let model = Model::new(&p).expect("default parameters build a model");
    let (run_in, recorded) = model.step_counts();
    let rough = model.roughness_profile(run_in + recorded).expect("roughness profile");
    g.bench_function("time_stepping", |b| {
        b.iter(|| {
            rollnoise::simulation::run(&model, &table, black_box(&rough), run_in, recorded, &mut |_| true)
                .expect("time stepping")
        })
    });

    // The bay-averaged ESD1 table of the track up to 6 kHz.
    let track = Track::new(&p);
    g.bench_function("esd1_table", |b| b.iter(|| Esd1Table::build(black_box(&track), ESD1_MAX_FREQUENCY_HZ)));

    // A whole run on an empty workspace: both kernel tables, ESD1, roughness, two loops, spectra.
    g.bench_function("simulate_cold", |b| {
        b.iter(|| simulate(black_box(&p), &mut Workspace::new(), &mut |_, _| true).expect("simulate"))
    });

    // The what-if that reuses the track tables: the roughness offset changed (TSI + 3 dB → −10 dB,
    // as `rollnoise bench` does) on a workspace warmed by one run of the defaults.
    let mut workspace = Workspace::new();
    simulate(&p, &mut workspace, &mut |_, _| true).expect("warm-up simulate");
    let warm = workspace.builds();
    let mut q = p.clone();
    q.roughness.offset_db -= 13.0;
    g.bench_function("simulate_roughness_only", |b| {
        b.iter(|| simulate(black_box(&q), &mut workspace, &mut |_, _| true).expect("simulate"))
    });
    assert_eq!(workspace.builds(), warm, "a roughness-only change rebuilt a track table");

    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(6))
        .without_plots();
    targets = stages
}
criterion_main!(benches);
