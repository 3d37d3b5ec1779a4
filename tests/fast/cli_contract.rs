//! The command line's output contract: the JSON keys of `rollnoise simulate` and `rollnoise track`
//! (scripts depend on them: they may grow, never be renamed), units in the values that a key names,
//! and `rollnoise plot` writing SVG charts. Written out here, not derived from the structs, so that a
//! renamed field fails this test.

use serde_json::Value;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_rollnoise");

fn json_of(args: &[&str]) -> Value {
    let out = Command::new(BIN).args(args).output().expect("runs rollnoise");
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

/// Every key of `want` is in `v` (an object); the extra keys are returned.
fn assert_has_keys(what: &str, v: &Value, want: &[&str]) -> Vec<String> {
    let obj = v.as_object().unwrap_or_else(|| panic!("{what} is not an object"));
    let missing: Vec<&&str> = want.iter().filter(|k| !obj.contains_key(**k)).collect();
    assert!(missing.is_empty(), "{what} lacks {missing:?}");
    obj.keys().filter(|k| !want.contains(&k.as_str())).cloned().collect()
}

const SIMULATE_KEYS: [&str; 69] = [
    "contact_loss_fraction",
    "contact_loss_fraction_smooth",
    "esd1_mean_m3_per_n2",
    "excerpt",
    "force_level_third_octave_db",
    "force_level_third_octave_freq_db",
    "force_level_third_octave_local_db",
    "force_level_third_octave_smooth_db",
    "force_psd_freq_n2_per_hz",
    "force_psd_local_n2_per_hz",
    "force_psd_n2_per_hz",
    "force_psd_smooth_n2_per_hz",
    "frequency_hz",
    "grid",
    "lw_third_octave_freq_db",
    "lw_third_octave_local_db",
    "lw_third_octave_smooth_db",
    "lw_third_octave_time_db",
    "lwa_freq_db",
    "lwa_freq_per_metre_db",
    "lwa_local_db",
    "lwa_smooth_db",
    "lwa_time_db",
    "lwa_time_per_metre_db",
    "lwa_sleeper_time_db",
    "lwa_sleeper_freq_db",
    "lwa_total_time_db",
    "lwa_total_freq_db",
    "lw_third_octave_sleeper_time_db",
    "lw_third_octave_sleeper_freq_db",
    "lw_third_octave_total_time_db",
    "pass_by_laeq_db",
    "pass_by_laeq_freq_db",
    "tel_db",
    "tel_freq_db",
    "tsi_limit_80_kmh_db",
    "max_force_n",
    "max_newton_iterations",
    "mean_force_n",
    "min_force_n",
    "noncausal_energy_fraction",
    "params",
    "presets",
    "rail_velocity_level_third_octave_db",
    "rail_velocity_level_third_octave_freq_db",
    "rail_velocity_psd_freq_m2_s2_per_hz",
    "rail_velocity_psd_local_m2_s2_per_hz",
    "rail_velocity_psd_m2_s2_per_hz",
    "recorded_steps",
    "roughness_psd_m2_per_hz",
    "sleeper_passing_hz",
    "sound_power_freq_w_per_hz",
    "sound_power_local_w_per_hz",
    "sound_power_smooth_w_per_hz",
    "sound_power_time_w_per_hz",
    "static_compression_m",
    "static_rail_deflection_m",
    "third_octave_hz",
    "third_octave_nominal_hz",
    "time_step_s",
    "timings_s",
    "warnings",
    "wheel",
    "wheel_momentum_force_n",
    "wheel_velocity_level_third_octave_db",
    "wheel_velocity_level_third_octave_freq_db",
    "wheel_velocity_psd_freq_m2_s2_per_hz",
    "wheel_velocity_psd_local_m2_s2_per_hz",
    "wheel_velocity_psd_m2_s2_per_hz",
];

#[test]
fn simulate_json_keeps_its_keys_and_units() {
    let v = json_of(&["simulate", "--duration-s", "0.1"]);
    assert_has_keys("simulate", &v, &SIMULATE_KEYS);
    assert_has_keys(
        "simulate.grid",
        &v["grid"],
        &[
            "esd1_max_frequency_hz",
            "frequency_domain_time_step_s",
            "irf_frequency_step_hz",
            "irf_lags",
            "irf_length_auto",
            "irf_length_s",
            "irf_positions_per_bay",
            "irf_tail_fraction",
            "irf_transform_step_hz",
            "recorded_steps",
            "run_in_steps",
            "sampling_rate_hz",
            "steps_per_bay",
            "time_step_s",
        ],
    );
    assert_has_keys(
        "simulate.timings_s",
        &v["timings_s"],
        &[
            "esd1",
            "moving_kernel",
            "roughness",
            "spectra",
            "stationary_kernel",
            "time_stepping",
            "total",
            "track_tables",
        ],
    );
    assert_has_keys(
        "simulate.excerpt",
        &v["excerpt"],
        &["force_n", "rail_displacement_m", "time_s", "wheel_displacement_m"],
    );
    assert_has_keys(
        "simulate.wheel",
        &v["wheel"],
        &[
            "frequency_hz",
            "irf_rotating_m_per_n_s",
            "irf_stationary_m_per_n_s",
            "irf_time_s",
            "mode_hz",
            "provenance",
            "receptance_rigid_m_per_n",
            "receptance_rotating_m_per_n",
            "receptance_stationary_m_per_n",
            "rotation_hz",
        ],
    );
    // Units the names promise: N for forces (about the 85 kN preload), dB(A) per wheel, s, Hz.
    let mean = v["mean_force_n"].as_f64().unwrap();
    assert!((mean / 85e3 - 1.0).abs() < 0.05, "mean_force_n = {mean}");
    let lwa = v["lwa_time_db"].as_f64().unwrap();
    assert!((80.0..140.0).contains(&lwa), "lwa_time_db = {lwa}");
    let fs = v["grid"]["sampling_rate_hz"].as_f64().unwrap();
    let dt = v["time_step_s"].as_f64().unwrap();
    assert!((fs * dt - 1.0).abs() < 1e-9, "sampling_rate_hz × time_step_s = {}", fs * dt);
    assert_eq!(v["third_octave_nominal_hz"][0].as_f64(), Some(25.0));
    assert_eq!(v["params"]["speed_m_s"].as_f64(), Some(300.0 / 3.6));
}

#[test]
fn track_json_keeps_its_keys() {
    let v = json_of(&["track", "--points", "20"]);
    assert_has_keys(
        "track",
        &v,
        &[
            "causal_receptance_mean_m_per_n",
            "decay_band_hz",
            "decay_rate_db_per_m",
            "decay_rate_en15461_db_per_m",
            "esd1_mean_m3_per_n2",
            "esd1_midspan_m3_per_n2",
            "esd1_sleeper_m3_per_n2",
            "frequency_hz",
            "gamma1_im",
            "gamma1_re",
            "gamma2_im",
            "gamma2_re",
            "irf_table_bytes",
            "iso3095_limit_db_per_m",
            "moving_irf",
            "moving_receptance_mean_m_per_n",
            "moving_receptance_midspan_m_per_n",
            "moving_receptance_sleeper_m_per_n",
            "noncausal_energy_fraction",
            "pinned_pinned_estimate_hz",
            "pinned_pinned_hz",
            "receptance_midspan_m_per_n",
            "receptance_sleeper_m_per_n",
            "sleeper_passing_hz",
            "timings_s",
            "warnings",
        ],
    );
    assert_has_keys("track.timings_s", &v["timings_s"], &["decay", "esd1", "moving_irf", "stationary", "total"]);
    assert_has_keys("track.moving_irf", &v["moving_irf"], &["midspan_m_per_n_s", "sleeper_m_per_n_s", "time_s"]);
    assert_eq!(v["frequency_hz"].as_array().unwrap().len(), 20);
    let fpp = v["pinned_pinned_hz"].as_f64().unwrap();
    assert!((900.0..1300.0).contains(&fpp), "pinned_pinned_hz = {fpp}");
}

/// `rollnoise plot` writes one SVG per chart: each a complete SVG document with axis text in it.
#[test]
fn plot_writes_svg_charts() {
    let dir = std::env::temp_dir().join(format!("rollnoise-cli-contract-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    for what in ["track", "simulate"] {
        let mut args = vec!["plot", what, "--out", dir.to_str().unwrap()];
        if what == "simulate" {
            args.extend(["--duration-s", "0.1"]);
        }
        let out = Command::new(BIN).args(&args).output().unwrap();
        assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    }
    let svgs: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "svg"))
        .collect();
    assert!(svgs.len() >= 10, "only {} SVG files: {svgs:?}", svgs.len());
    for p in &svgs {
        let body = std::fs::read_to_string(p).unwrap();
        assert!(body.contains("<svg") && body.trim_end().ends_with("</svg>"), "{}: not a complete SVG", p.display());
        assert!(
            body.contains("Hz") || body.contains("ms") || body.contains("(s)"),
            "{}: no axis unit in the chart",
            p.display()
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
