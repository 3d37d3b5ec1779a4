//! The wasm boundary (`src/wasm.rs`) in a real browser: headless Chromium through ChromeDriver.
//!
//! Covers the exports the page uses (`defaults`, `validate`, `chartNames`, `trackReport`, `simulate`,
//! `wheelReport`, `drawChart`, `chartCsv`, `sweepRange`) and the first slice's `trackReceptance` /
//! `drawReceptance`. The checks are on shapes, finiteness, drawing and error messages, not on exact
//! numbers (those are the native tests' job). Simulations are short (`simulation.duration_s` = 0.05).
//!
//! Run: `scripts/test-wasm.sh` (part of `npm test`), or `wasm-pack test --headless --chrome
//! --mode no-install` (see README). Natively this file compiles to nothing.
#![cfg(target_arch = "wasm32")]

use rollnoise::wasm::{
    chart_csv, chart_names, defaults, draw_chart_js, draw_receptance, simulate_js, sweep_range, track_receptance,
    track_report_js, validate, wheel_report_js,
};
use wasm_bindgen::prelude::*;
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

// Small DOM and callback helpers in JS, so the tests need no extra web-sys features.
#[wasm_bindgen(inline_js = r#"
export function make_canvas(width, height) {
    const canvas = document.createElement("canvas");
    canvas.width = width;
    canvas.height = height;
    document.body.appendChild(canvas);
    return canvas;
}
export function non_white_pixels(canvas) {
    const { data } = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height);
    let n = 0;
    for (let i = 0; i < data.length; i += 4) {
        if (data[i + 3] !== 0 && (data[i] < 250 || data[i + 1] < 250 || data[i + 2] < 250)) n++;
    }
    return n;
}
export function recorder() {
    const f = (stage, fraction) => { f.calls.push([stage, fraction]); };
    f.calls = [];
    return f;
}
export function recorded_stages(f) {
    return f.calls.map(([stage]) => String(stage));
}
export function recorded_fractions(f) {
    return new Float64Array(f.calls.map(([, fraction]) => fraction));
}
"#)]
extern "C" {
    fn make_canvas(width: u32, height: u32) -> web_sys::HtmlCanvasElement;
    fn non_white_pixels(canvas: &web_sys::HtmlCanvasElement) -> u32;
    fn recorder() -> js_sys::Function;
    fn recorded_stages(f: &js_sys::Function) -> js_sys::Array;
    fn recorded_fractions(f: &js_sys::Function) -> Vec<f64>;
}

fn get(obj: &JsValue, key: &str) -> JsValue {
    let v = js_sys::Reflect::get(obj, &JsValue::from_str(key)).unwrap_or_else(|_| panic!("cannot read {key}"));
    assert!(!v.is_undefined(), "no key {key}");
    v
}

fn set(obj: &JsValue, key: &str, value: JsValue) {
    assert!(js_sys::Reflect::set(obj, &JsValue::from_str(key), &value).unwrap(), "cannot set {key}");
}

fn number(obj: &JsValue, key: &str) -> f64 {
    get(obj, key).as_f64().unwrap_or_else(|| panic!("{key} is not a number"))
}

fn floats(obj: &JsValue, key: &str) -> Vec<f64> {
    serde_wasm_bindgen::from_value(get(obj, key)).unwrap_or_else(|e| panic!("{key}: {e}"))
}

/// Level arrays: empty bands are −∞ dB (`-Infinity`, or `null` in JSON), the others finite.
fn levels(obj: &JsValue, key: &str) -> Vec<f64> {
    let v: Vec<Option<f64>> = serde_wasm_bindgen::from_value(get(obj, key)).unwrap_or_else(|e| panic!("{key}: {e}"));
    let v: Vec<f64> = v.into_iter().map(|x| x.unwrap_or(f64::NEG_INFINITY)).collect();
    assert!(v.iter().all(|x| x.is_finite() || *x == f64::NEG_INFINITY), "{key}: NaN or +∞ in {v:?}");
    v
}

fn error_message(e: JsError) -> String {
    let v: JsValue = e.into();
    js_sys::Error::from(v).message().into()
}

fn db(r: f64) -> f64 {
    20.0 * r.log10()
}

/// Table 1 with a short rolling run (the page's defaults otherwise).
fn short_params() -> JsValue {
    let p = defaults().unwrap();
    set(&get(&p, "simulation"), "duration_s", JsValue::from_f64(0.05));
    set(&get(&p, "simulation"), "run_in_bays", JsValue::from_f64(12.0));
    p
}

fn no_progress() -> js_sys::Function {
    js_sys::Function::new_no_args("")
}

/// `f` recorded at least one `(stage, fraction)` call, every stage named, every fraction in [0, 1].
fn assert_progress_reported(f: &js_sys::Function, what: &str) {
    let stages: Vec<String> = recorded_stages(f).iter().map(|s| s.as_string().unwrap_or_default()).collect();
    let fractions = recorded_fractions(f);
    assert!(!stages.is_empty(), "{what}: progress was never called");
    assert!(stages.iter().all(|s| !s.is_empty()), "{what}: unnamed stage in {stages:?}");
    assert!(fractions.iter().all(|x| (0.0..=1.0).contains(x)), "{what}: fractions {fractions:?}");
}

/// Every array `keys` of `report` has `len` finite entries (positive ones if `positive`).
fn assert_finite_arrays(report: &JsValue, keys: &[&str], len: usize, positive: bool) {
    for key in keys {
        let v = floats(report, key);
        assert_eq!(v.len(), len, "{key} length");
        assert!(v.iter().all(|x| x.is_finite()), "{key}: not finite");
        if positive {
            assert!(v.iter().all(|x| *x > 0.0), "{key}: not positive");
        }
    }
}

/// Draw every chart of `kind` (as the page does, via `chartNames`) from `report` and export its CSV:
/// something is drawn, the returned geometry is sane and the CSV has finite data rows.
fn assert_every_chart_draws(kind: &str, report: &JsValue) {
    let names = chart_names(kind).map_err(error_message).unwrap();
    assert!(!names.is_empty(), "no {kind} charts");
    for name in &names {
        let canvas = make_canvas(640, 360);
        let info = draw_chart_js(canvas.clone(), kind, name, report.clone(), JsValue::NULL, None)
            .map_err(error_message)
            .unwrap_or_else(|m| panic!("{kind}/{name}: {m}"));
        let n = non_white_pixels(&canvas);
        assert!(n > 500, "{kind}/{name}: only {n} non-white pixels");
        let px = floats(&info, "plot_px");
        assert_eq!(px.len(), 4, "{kind}/{name}: plot_px {px:?}");
        assert!(px[2] > px[0] && px[3] > px[1] && px[2] <= 640.0 && px[3] <= 360.0, "{kind}/{name}: plot area {px:?}");
        for key in ["x_range", "y_range"] {
            let r = floats(&info, key);
            assert!(r.len() == 2 && r.iter().all(|x| x.is_finite()) && r[1] > r[0], "{kind}/{name}: {key} {r:?}");
        }
        assert!(get(&info, "x_log").as_bool().is_some(), "{kind}/{name}: x_log");
        for key in ["caption", "x_label", "y_label"] {
            assert!(!get(&info, key).as_string().unwrap_or_default().is_empty(), "{kind}/{name}: empty {key}");
        }

        let csv = chart_csv(kind, name, report.clone()).map_err(error_message).unwrap();
        let mut lines = csv.lines();
        assert!(lines.next().unwrap_or_default().starts_with("series,"), "{kind}/{name}: csv header in {csv}");
        let rows: Vec<&str> = lines.collect();
        assert!(rows.len() > 10, "{kind}/{name}: {} csv rows", rows.len());
        let xs: Vec<f64> = rows.iter().map(|r| r.rsplitn(3, ',').nth(1).and_then(|x| x.parse().ok()).unwrap_or(f64::NAN)).collect();
        assert!(xs.iter().all(|x| x.is_finite()), "{kind}/{name}: csv x not all numbers");
    }
}

#[wasm_bindgen_test]
fn defaults_are_valid_and_every_chart_kind_has_names() {
    let p = defaults().expect("defaults");
    assert!(p.is_object());
    validate(p.clone()).map_err(error_message).expect("defaults validate");
    validate(short_params()).map_err(error_message).expect("short run validates");
    let pad = number(&get(&p, "support"), "pad_stiffness_n_m");
    assert_eq!(pad, 1e9, "Table 1 pad stiffness");
    for kind in ["track", "simulation", "wheel"] {
        let names = chart_names(kind).map_err(error_message).unwrap();
        assert!(!names.is_empty(), "{kind}");
        let mut unique = names.clone();
        unique.sort();
        unique.dedup();
        assert_eq!(unique.len(), names.len(), "{kind}: duplicate chart names {names:?}");
    }
    let message = error_message(chart_names("bogus").expect_err("unknown kind"));
    assert!(message.contains("bogus"), "{message}");
}

/// Unknown keys are rejected through the boundary as on the command line.
#[wasm_bindgen_test]
fn unknown_parameter_keys_are_rejected() {
    let p = defaults().unwrap();
    set(&get(&p, "rail"), "colour", JsValue::from_f64(3.0));
    let msg = error_message(validate(p.clone()).unwrap_err());
    assert!(msg.contains("colour"), "{msg}");
    let msg = error_message(wheel_report_js(p).expect_err("nor compute"));
    assert!(msg.contains("colour"), "{msg}");
}

/// A bad value is refused by every computing export with an Error naming the field, before any work
/// (the progress callback is never called).
#[wasm_bindgen_test]
fn bad_params_are_rejected_by_every_export_with_the_field_name() {
    let p = short_params();
    set(&get(&p, "support"), "pad_stiffness_n_m", JsValue::from_f64(-1.0));
    let field = "support.pad_stiffness_n_m";
    let check = |what: &str, e: JsError| {
        let message = error_message(e);
        assert!(message.contains(field), "{what}: {message}");
    };
    check("validate", validate(p.clone()).expect_err("validate"));
    let progress = recorder();
    check("trackReport", track_report_js(p.clone(), 20.0, 5000.0, 32, progress.clone()).expect_err("trackReport"));
    check("simulate", simulate_js(p.clone(), progress.clone()).expect_err("simulate"));
    check("wheelReport", wheel_report_js(p.clone()).expect_err("wheelReport"));
    check("trackReceptance", track_receptance(p, 20.0, 5000.0, 10).expect_err("trackReceptance"));
    assert_eq!(recorded_stages(&progress).length(), 0, "progress reported for rejected params");

    // The frequency grid of trackReport is checked too.
    let message = error_message(track_report_js(short_params(), 5000.0, 20.0, 32, no_progress()).expect_err("fmin > fmax"));
    assert!(message.contains("fmin_hz"), "{message}");
    let message = error_message(track_report_js(short_params(), 20.0, 5000.0, 1, no_progress()).expect_err("1 point"));
    assert!(message.contains("points"), "{message}");
}

/// The track report the page's Worker computes: every per-frequency curve on the requested grid and
/// finite, the moving IRF curves consistent, progress reported; every track chart draws.
#[wasm_bindgen_test]
fn track_report_is_finite_on_its_grid_and_every_track_chart_draws() {
    let points = 48;
    let progress = recorder();
    let r = track_report_js(short_params(), 20.0, 5000.0, points, progress.clone()).map_err(error_message).unwrap();
    assert_progress_reported(&progress, "trackReport");

    let f = floats(&r, "frequency_hz");
    assert_eq!(f.len(), points);
    assert!((f[0] - 20.0).abs() < 1e-9 && (f[points - 1] - 5000.0).abs() < 1e-6, "grid {} … {}", f[0], f[points - 1]);
    assert!(f.windows(2).all(|w| w[1] > w[0]), "grid not increasing");
    assert_finite_arrays(
        &r,
        &[
            "receptance_midspan_m_per_n",
            "receptance_sleeper_m_per_n",
            "moving_receptance_midspan_m_per_n",
            "moving_receptance_sleeper_m_per_n",
            "moving_receptance_mean_m_per_n",
            "causal_receptance_mean_m_per_n",
            "esd1_mean_m3_per_n2",
            "esd1_midspan_m3_per_n2",
            "esd1_sleeper_m3_per_n2",
            "decay_rate_db_per_m",
        ],
        points,
        true,
    );
    assert_finite_arrays(&r, &["gamma1_re", "gamma1_im", "gamma2_re", "gamma2_im"], points, false);
    let bands = floats(&r, "decay_band_hz");
    assert!(!bands.is_empty() && bands.iter().all(|b| *b >= 20.0 * 0.99 && *b <= 5000.0 * 1.01), "decay bands {bands:?}");
    for key in ["decay_rate_en15461_db_per_m", "iso3095_limit_db_per_m"] {
        let v: Vec<Option<f64>> = serde_wasm_bindgen::from_value(get(&r, key)).unwrap_or_else(|e| panic!("{key}: {e}"));
        assert_eq!(v.len(), bands.len(), "{key} length");
        assert!(v.iter().flatten().any(|x| x.is_finite()), "{key}: no finite value in {v:?}");
    }
    for key in ["pinned_pinned_hz", "pinned_pinned_estimate_hz", "sleeper_passing_hz"] {
        let x = number(&r, key);
        assert!(x.is_finite() && x > 20.0 && x < 5000.0, "{key} = {x}");
    }
    let irf = get(&r, "moving_irf");
    let n = floats(&irf, "time_s").len();
    assert!(n > 10, "{n} IRF samples");
    assert_finite_arrays(&irf, &["time_s", "midspan_m_per_n_s", "sleeper_m_per_n_s"], n, false);

    assert_every_chart_draws("track", &r);
}

/// A short rolling run on the default rough rail, as the page's Worker runs it: finite A-weighted
/// levels of the time- and frequency-domain models, spectra on one grid, progress reported; every
/// simulation chart draws (also with an earlier run as the faint reference) and exports CSV.
#[wasm_bindgen_test]
fn short_rough_simulation_is_finite_and_every_simulation_chart_draws() {
    let progress = recorder();
    let r = simulate_js(short_params(), progress.clone()).map_err(error_message).unwrap();
    assert_progress_reported(&progress, "simulate");
    for key in ["lwa_time_db", "lwa_freq_db", "lwa_local_db", "lwa_smooth_db", "mean_force_n", "max_force_n"] {
        assert!(number(&r, key).is_finite(), "{key} = {}", number(&r, key));
    }
    let preload = number(&get(&short_params(), "wheel"), "preload_n");
    let (mean, max) = (number(&r, "mean_force_n"), number(&r, "max_force_n"));
    assert!(max > mean && mean > 0.5 * preload && mean < 1.5 * preload, "mean {mean} N, max {max} N, P = {preload} N");
    let n = floats(&r, "frequency_hz").len();
    assert!(n > 10, "{n} frequencies");
    assert_finite_arrays(
        &r,
        &["frequency_hz", "force_psd_n2_per_hz", "rail_velocity_psd_m2_s2_per_hz", "wheel_velocity_psd_m2_s2_per_hz"],
        n,
        false,
    );
    assert!(floats(&r, "force_psd_n2_per_hz").iter().all(|x| *x >= 0.0), "negative force PSD");
    let bands = floats(&r, "third_octave_hz").len();
    assert!(bands > 5, "{bands} third-octave bands");
    for key in ["force_level_third_octave_db", "lw_third_octave_time_db", "lw_third_octave_freq_db"] {
        let v = levels(&r, key);
        assert_eq!(v.len(), bands, "{key} length");
        assert!(v.iter().any(|x| x.is_finite()), "{key}: every band empty");
    }

    assert_every_chart_draws("simulation", &r);

    // What-if comparison: the same chart with an earlier (smooth-rail) run drawn faintly.
    let p = short_params();
    set(&get(&p, "roughness"), "spectrum", JsValue::from_str("smooth"));
    let earlier = simulate_js(p, no_progress()).map_err(error_message).unwrap();
    let canvas = make_canvas(640, 360);
    let info = draw_chart_js(canvas.clone(), "simulation", "force_time", r.clone(), earlier, Some(2.0))
        .map_err(error_message)
        .unwrap();
    assert!(non_white_pixels(&canvas) > 500 && get(&info, "caption").as_string().is_some());
}

/// A short smooth-rail run: the mean contact force over whole bays is the preload, the time-domain
/// L_WA is finite (only sleeper-passing lines).
#[wasm_bindgen_test]
fn short_smooth_simulation_carries_the_preload() {
    let p = short_params();
    set(&get(&p, "roughness"), "spectrum", JsValue::from_str("smooth"));
    let r = simulate_js(p, no_progress()).map_err(error_message).unwrap();
    let mean = number(&r, "mean_force_n");
    assert!((mean / 85e3 - 1.0).abs() < 1e-3, "mean force {mean}");
    assert!(number(&r, "lwa_time_db").is_finite());
}

/// The wheel curves the page draws on its wheel tab: on one grid, finite, positive receptances,
/// modes listed; both wheel charts draw, and a reference wheel adds its faint curves.
#[wasm_bindgen_test]
fn wheel_report_is_finite_and_its_charts_draw() {
    let r = wheel_report_js(short_params()).map_err(error_message).unwrap();
    let n = floats(&r, "frequency_hz").len();
    assert!(n > 10, "{n} frequencies");
    assert_finite_arrays(
        &r,
        &["frequency_hz", "receptance_stationary_m_per_n", "receptance_rotating_m_per_n", "receptance_rigid_m_per_n"],
        n,
        true,
    );
    let t = floats(&r, "irf_time_s").len();
    assert!(t > 10, "{t} IRF samples");
    assert_finite_arrays(&r, &["irf_time_s", "irf_stationary_m_per_n_s", "irf_rotating_m_per_n_s"], t, false);
    let modes = floats(&r, "mode_hz");
    assert!(!modes.is_empty() && modes.iter().all(|f| f.is_finite() && *f > 0.0), "modes {modes:?}");
    let rotation = number(&r, "rotation_hz");
    assert!(rotation.is_finite() && rotation > 0.0, "rotation {rotation} Hz");
    assert!(!get(&r, "provenance").as_string().unwrap_or_default().is_empty());

    assert_every_chart_draws("wheel", &r);

    // A heavier wheel as the reference: its rigid-mass curve lies elsewhere, so more is drawn.
    let p = short_params();
    let mass = number(&get(&p, "wheel"), "mass_kg");
    set(&get(&p, "wheel"), "mass_kg", JsValue::from_f64(4.0 * mass));
    let heavier = wheel_report_js(p).map_err(error_message).unwrap();
    let alone = make_canvas(640, 360);
    draw_chart_js(alone.clone(), "wheel", "wheel_receptance", r.clone(), JsValue::NULL, None).unwrap();
    let both = make_canvas(640, 360);
    draw_chart_js(both.clone(), "wheel", "wheel_receptance", r, heavier, None).unwrap();
    let (a, b) = (non_white_pixels(&alone), non_white_pixels(&both));
    assert!(b > a, "reference drew nothing: {a} → {b} pixels");
}

/// Unknown chart kinds and names are errors naming them, for drawChart and chartCsv.
#[wasm_bindgen_test]
fn unknown_charts_are_rejected_by_name() {
    let r = wheel_report_js(defaults().unwrap()).unwrap();
    let canvas = make_canvas(320, 200);
    let m = error_message(draw_chart_js(canvas, "wheel", "no_such_chart", r.clone(), JsValue::NULL, None).unwrap_err());
    assert!(m.contains("no_such_chart"), "{m}");
    let m = error_message(chart_csv("bogus", "wheel_irf", r.clone()).unwrap_err());
    assert!(m.contains("bogus"), "{m}");
    // A report of another kind does not parse as a track report.
    assert!(chart_csv("track", "receptance", r).is_err());
}

/// The sweep tab's ranges: log and linear steps, and errors naming what is wrong.
#[wasm_bindgen_test]
fn sweep_range_parses_log_and_linear_steps_and_rejects_bad_specs() {
    let r = sweep_range("support.pad_stiffness_n_m=1e8:2e9:8", true).map_err(error_message).unwrap();
    assert_eq!(get(&r, "key").as_string().unwrap(), "support.pad_stiffness_n_m");
    assert_eq!(get(&r, "log").as_bool(), Some(true));
    let v = floats(&r, "values");
    assert_eq!(v.len(), 8);
    assert!((v[0] - 1e8).abs() < 1.0 && (v[7] / 2e9 - 1.0).abs() < 1e-12, "{v:?}");
    let ratio = v[1] / v[0];
    assert!(v.windows(2).all(|w| (w[1] / w[0] / ratio - 1.0).abs() < 1e-9), "not log-spaced: {v:?}");

    let r = sweep_range("speed_m_s=20:80:4", false).map_err(error_message).unwrap();
    assert_eq!(get(&r, "log").as_bool(), Some(false));
    assert_eq!(floats(&r, "values"), vec![20.0, 40.0, 60.0, 80.0]);

    for (spec, log, needle) in [
        ("speed_m_s=80:20:4", false, "lo < hi"),
        ("speed_m_s=20:80:1", false, "n = 1"),
        ("speed_m_s=20:x:4", false, "'x'"),
        ("speed_m_s=0:80:4", true, "lo > 0"),
        ("speed_m_s", false, "key=lo:hi:n"),
    ] {
        let m = error_message(sweep_range(spec, log).expect_err(spec));
        assert!(m.contains(needle) && m.contains(spec), "{spec}: {m}");
    }
}

/// The first slice's exports (no longer used by the page): the receptance slice and its chart.
#[wasm_bindgen_test]
fn receptance_is_finite_and_pinned_pinned_peak_shows() {
    let points = 301;
    let out = track_receptance(defaults().unwrap(), 20.0, 5000.0, points).map_err(error_message).unwrap();
    let f = floats(&out, "frequency_hz");
    assert_finite_arrays(&out, &["frequency_hz", "receptance_midspan_m_per_n", "receptance_sleeper_m_per_n"], points, true);
    assert!((f[0] - 20.0).abs() < 1e-9 && (f[points - 1] - 5000.0).abs() < 1e-6);
    let pp = number(&out, "pinned_pinned_estimate_hz");
    assert!(pp > 800.0 && pp < 1500.0, "pinned-pinned estimate {pp} Hz");

    // Near the pinned-pinned frequency the rail between sleepers rings: mid-span is far more
    // receptive than above a sleeper.
    let at = track_receptance(defaults().unwrap(), 1110.0, 1111.0, 2).map_err(error_message).unwrap();
    let (m, s) = (floats(&at, "receptance_midspan_m_per_n")[0], floats(&at, "receptance_sleeper_m_per_n")[0]);
    assert!(db(m) - db(s) > 10.0, "at 1110 Hz mid-span {:.1} dB vs sleeper {:.1} dB", db(m), db(s));

    let canvas = make_canvas(640, 400);
    assert_eq!(non_white_pixels(&canvas), 0, "a new canvas is blank");
    draw_receptance(canvas.clone(), out).map_err(error_message).unwrap();
    let n = non_white_pixels(&canvas);
    assert!(n > 1000, "only {n} non-white pixels after drawing");
}
