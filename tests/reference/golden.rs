//! Stored outputs: the speed work on the kernel tables, ESD1 and the rolling loop (docs/theory.md
//! §2.10) must leave every result within 1e-6 dB of what the code gave before it.
//! `tests/data/golden/*.json` hold the outputs of `rollnoise simulate` and `rollnoise track` at four
//! operating points (Table 1; 100 km/h on 0.65 m; soft pads at 200 km/h with viscous damping; stiff
//! pads at 40 km/h on 0.8 m with the rigid wheel), written by `tests/data/golden/make.py` with the
//! code of commit af17260, before that work began, except ESD1 (`esd1_*`) and the sound power
//! (`lw*`), which are those of ESD1 in closed form (docs/theory.md §1.10). That change was a
//! correction, not a speed-up, made twice over: af17260's 16-point rule per bay ran across the free
//! beam's kink at the load (up to 6e-5 off: 2.7e-4 dB of ESD1 at mid-span, 2.2e-5 dB of a band's
//! sound power, 3.4e-6 dB of L_WA), and its sum stopped at the bays holding all but 1e-7 of the
//! energy (2.6e-7 short in a stop band, where only 4 bays were summed). The closed form sums all
//! bays and agrees with a split quadrature over the bays holding all but 1e-14 to 1e-10
//! (`tests/fast/pipeline.rs`). Every other stored output is af17260's.
//!
//! Tolerances: 1e-6 dB on every level (`*_db`); the equivalent relative 2.3e-7 (10 log10(1 + 2.3e-7)
//! = 1e-6 dB) on every other positive quantity (forces, ESD1, receptance magnitudes); on the moving
//! IRF, whose values change sign, 2.3e-7 of its largest magnitude. In a band spectrum, a band's power
//! may also differ by 1e-9 of the spectrum's strongest band (90 dB below it): the smooth rail's bands
//! without a force harmonic sit at −180 … −215 dB re 1 N, round-off of a 99 dB (re 1 N) preload, and
//! change by dB when a sum is reordered; and its bands above 2 kHz come from a position dependence of
//! the kernel that is ~1e-5 of its mean, so that rounding of the kernel at 1e-14 moves them by ~1e-6
//! dB (measured when the lag loop was reordered: 1.4e-6 dB at 1.25 kHz, 75 dB below the strongest
//! band). The smooth rail's levels (`*smooth*`) take that allowance relative to the rough rail's
//! counterpart (`lw_third_octave_time_db` for `lw_third_octave_smooth_db`, `lwa_time_db` for
//! `lwa_smooth_db`, …): its response is a small perturbation of the static deflection, so its
//! round-off scales with the track's response, not with its own level (stiff pads at 40 km/h: L_WA
//! −2 dB(A), 94 dB below the rough rail's, moved by 1.8e-6 dB). Rounding differences of a changed
//! summation order are ~1e-13 relative, so these bounds leave room only for rounding, not for a
//! changed result. They are not loose: a change of the Floquet tables' rounding (tried: the
//! reciprocals `1/(z − z_p)` shared by the 16 pairs instead of a division per pair) moved the smooth
//! rail's bands above 1.5 kHz by up to 3e-3 dB and its L_WA by 8e-4 dB, and failed here (the
//! pole-subtracted integrand cancels to ~1e-8 near the unit circle). To regenerate after a
//! deliberate change of results, run `make.py` and say why in the commit.

use serde_json::Value;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_rollnoise");
const DB_TOLERANCE: f64 = 1e-6;
const RELATIVE_TOLERANCE: f64 = 2.3e-7;

fn run(args: &[Value]) -> Value {
    let args: Vec<&str> = args.iter().map(|a| a.as_str().expect("string argument")).collect();
    let out = Command::new(BIN).args(&args).output().expect("run rollnoise");
    assert!(out.status.success(), "rollnoise {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("JSON output")
}

/// The numbers of a value, `None` for a `null` (a band without a level).
fn numbers(v: &Value) -> Vec<Option<f64>> {
    match v {
        Value::Array(a) => a.iter().flat_map(numbers).collect(),
        Value::Number(n) => vec![n.as_f64()],
        Value::Null => vec![None],
        other => panic!("not a number or list of numbers: {other}"),
    }
}

/// Compare every stored key; returns the failures as text.
fn compare(section: &str, stored: &serde_json::Map<String, Value>, now: &Value) -> Vec<String> {
    let mut failures = Vec::new();
    for (key, want) in stored {
        let got_value = match key.as_str() {
            "moving_irf_midspan_m_per_n_s" => &now["moving_irf"]["midspan_m_per_n_s"],
            _ => &now[key],
        };
        let (want, got) = (numbers(want), numbers(got_value));
        if want.len() != got.len() {
            failures.push(format!("{section}.{key}: {} values stored, {} now", want.len(), got.len()));
            continue;
        }
        let scale = want.iter().flatten().fold(0.0f64, |m, w| m.max(w.abs()));
        // The strongest level of this quantity, or of the rough rail's counterpart of a smooth-rail one.
        let counterpart = [key.replace("_smooth", "_time"), key.replace("_smooth", "")]
            .into_iter()
            .find(|k| k != key && stored.contains_key(k));
        let strongest = want
            .iter()
            .chain(counterpart.map_or(vec![], |k| numbers(&stored[&k])).iter())
            .flatten()
            .fold(f64::NEG_INFINITY, |m, w| m.max(*w));
        for (i, (w, g)) in want.iter().zip(&got).enumerate() {
            let (w, g) = match (w, g) {
                (Some(w), Some(g)) => (w, g),
                (None, None) => continue,
                _ => {
                    failures.push(format!("{section}.{key}[{i}]: stored {w:?}, now {g:?}"));
                    continue;
                }
            };
            let power = |db: f64| 10f64.powf(db / 10.0);
            let (err, limit) = if key.ends_with("_db") && (want.len() > 1 || key.contains("smooth")) {
                ((power(*g) - power(*w)).abs(), RELATIVE_TOLERANCE * power(*w) + 1e-9 * power(strongest))
            } else if key.ends_with("_db") {
                ((g - w).abs(), DB_TOLERANCE)
            } else if key.starts_with("moving_irf") {
                ((g - w).abs(), RELATIVE_TOLERANCE * scale)
            } else {
                ((g - w).abs(), RELATIVE_TOLERANCE * w.abs())
            };
            if !(err <= limit) {
                failures.push(format!("{section}.{key}[{i}]: stored {w}, now {g} (difference {err:e} > {limit:e})"));
            }
        }
    }
    failures
}

#[test]
fn every_result_is_within_1e_6_db_of_the_stored_outputs() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/golden");
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    assert_eq!(files.len(), 4, "four operating points stored in {dir}");
    let mut failures = Vec::new();
    for path in files {
        let stored: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let name = path.file_stem().unwrap().to_string_lossy().to_string();
        let mut simulate_args = vec![Value::from("simulate")];
        simulate_args.extend(stored["simulate_args"].as_array().unwrap().iter().cloned());
        let mut track_args = vec![Value::from("track")];
        track_args.extend(stored["track_args"].as_array().unwrap().iter().cloned());
        for f in compare(&format!("{name} simulate"), stored["simulate"].as_object().unwrap(), &run(&simulate_args)) {
            failures.push(f);
        }
        for f in compare(&format!("{name} track"), stored["track"].as_object().unwrap(), &run(&track_args)) {
            failures.push(f);
        }
    }
    assert!(failures.is_empty(), "{} differences:\n{}", failures.len(), failures[..failures.len().min(40)].join("\n"));
}
