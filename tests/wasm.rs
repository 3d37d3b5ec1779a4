//! The wasm boundary (`src/wasm.rs`) in a real browser: headless Chromium through ChromeDriver.
//!
//! Covers the exports the page uses (`defaults`, `validate`, `chartNames`, the `Workspace` object's
//! `trackReport`, `simulate`, `stale`, `builds`, `kernelRequest` and `offerMovingKernel`,
//! `movingKernelPart`, `partsToRecompute`, `wheelReport`, `drawChart`,
//! `chartCsv`, `chartSeries`, `chartReport` with `drawReportChart(WithReference)`, `reportChartCsv` and
//! `reportChartSeries`, `drawLineChart`, `lineChartCsv`, `sweepRange`, `importRoughness`). The checks are on shapes, finiteness, drawing and error messages, not on exact
//! numbers (those are the native tests' job). Simulations are short (`simulation.duration_s` = 0.05).
//!
//! Run: `scripts/test-wasm.sh` (part of `npm test`), or `wasm-pack test --headless --chrome
//! --mode no-install` (see README). Natively this file compiles to nothing.
#![cfg(target_arch = "wasm32")]

use rollnoise::wasm::{
    chart_csv, chart_names, chart_series, defaults, draw_chart_js, draw_line_chart, import_roughness, line_chart_csv,
    parts_to_recompute, sweep_range, validate, wheel_report_js, Workspace,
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
export function pixels(canvas) {
    return new Uint8Array(canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height).data.buffer);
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
    fn pixels(canvas: &web_sys::HtmlCanvasElement) -> Vec<u8>;
    fn recorder() -> js_sys::Function;
    fn recorded_stages(f: &js_sys::Function) -> js_sys::Array;
    fn recorded_fractions(f: &js_sys::Function) -> Vec<f64>;
}

thread_local! {
    /// The workspace these tests share, as the page's Worker keeps one.
    static WORKSPACE: Workspace = Workspace::new();
}

/// `workspace.trackReport(params, fmin_hz, fmax_hz, points, progress)` on the shared workspace.
fn ws_track(
    params: JsValue,
    fmin_hz: JsValue,
    fmax_hz: JsValue,
    points: JsValue,
    progress: JsValue,
) -> Result<JsValue, JsValue> {
    WORKSPACE.with(|w| w.track_report(params, fmin_hz, fmax_hz, points, progress))
}

/// `workspace.simulate(params, progress)` on the shared workspace (with its listening signals).
fn ws_simulate(params: JsValue, progress: JsValue) -> Result<JsValue, JsValue> {
    WORKSPACE.with(|w| w.simulate(params, progress, JsValue::UNDEFINED))
}

/// [`ws_track`] with typed arguments.
fn track_report_js(
    params: JsValue,
    fmin_hz: f64,
    fmax_hz: f64,
    points: usize,
    progress: js_sys::Function,
) -> Result<JsValue, JsValue> {
    ws_track(params, fmin_hz.into(), fmax_hz.into(), (points as f64).into(), progress.into())
}

/// [`ws_simulate`] with a typed callback.
fn simulate_js(params: JsValue, progress: js_sys::Function) -> Result<JsValue, JsValue> {
    ws_simulate(params, progress.into())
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

/// `v` as JSON text the way the page's export writes it (www/io.js exportText): Float64Arrays as
/// arrays of numbers.
fn export_json(v: &JsValue) -> String {
    let plain = js_sys::Function::new_with_args("k, v", "return v instanceof Float64Array ? Array.from(v) : v");
    String::from(js_sys::JSON::stringify_with_replacer(v, &plain).unwrap())
}

fn error_message(e: impl Into<JsValue>) -> String {
    let v: JsValue = e.into();
    js_sys::Error::from(v).message().into()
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
        let xs: Vec<f64> =
            rows.iter().map(|r| r.rsplitn(3, ',').nth(1).and_then(|x| x.parse().ok()).unwrap_or(f64::NAN)).collect();
        assert!(xs.iter().all(|x| x.is_finite()), "{kind}/{name}: csv x not all numbers");

        // chartSeries: the CSV's data as values (the hover read-out), gaps as NaN where the CSV is empty.
        let series = chart_series(kind, name, report.clone()).map_err(error_message).unwrap();
        let mut at = 0;
        for entry in series.iter() {
            let label = get(&entry, "name").as_string().unwrap();
            let (x, y) = (get(&entry, "x"), get(&entry, "y"));
            assert!(x.is_instance_of::<js_sys::Float64Array>() && y.is_instance_of::<js_sys::Float64Array>());
            let (x, y) = (js_sys::Float64Array::from(x).to_vec(), js_sys::Float64Array::from(y).to_vec());
            assert_eq!(x.len(), y.len(), "{kind}/{name}/{label}");
            for (i, (x, y)) in x.iter().zip(&y).enumerate() {
                let row = rows[at + i];
                let quoted = format!("\"{}\",", label.replace('"', "\"\""));
                assert!(row.starts_with(&quoted), "{kind}/{name}: row {row} is not of {label}");
                let (cx, cy) = row[quoted.len()..].split_once(',').unwrap();
                assert_eq!(cx.parse::<f64>().unwrap(), *x, "{kind}/{name}/{label}: x");
                if cy.is_empty() {
                    assert!(y.is_nan(), "{kind}/{name}/{label}: a gap is NaN, got {y}");
                } else {
                    assert_eq!(cy.parse::<f64>().unwrap(), *y, "{kind}/{name}/{label}: y");
                }
            }
            at += x.len();
        }
        assert_eq!(at, rows.len(), "{kind}/{name}: chartSeries has the CSV's points");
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
    let check = |what: &str, e: JsValue| {
        // The structured description beside the message (src/schema.rs ErrorDetail), in the form's units.
        let detail = get(&e, "detail");
        assert_eq!(get(&detail, "field").as_string().as_deref(), Some(field), "{what}");
        assert_eq!(get(&detail, "unit").as_string().as_deref(), Some("MN/m"), "{what}");
        assert_eq!(get(&detail, "allowed").as_string().as_deref(), Some("10 … 10000"), "{what}");
        let shown = get(&detail, "message").as_string().unwrap();
        assert!(
            shown.starts_with("Pad stiffness K_p = ")
                && shown.ends_with(" MN/m is out of range: allowed 10 … 10000 MN/m"),
            "{what}: {shown}"
        );
        let message = error_message(e);
        assert!(message.contains(field), "{what}: {message}");
    };
    check("validate", validate(p.clone()).expect_err("validate"));
    let progress = recorder();
    check("trackReport", track_report_js(p.clone(), 20.0, 5000.0, 32, progress.clone()).expect_err("trackReport"));
    check("simulate", simulate_js(p.clone(), progress.clone()).expect_err("simulate"));
    check("wheelReport", wheel_report_js(p.clone()).expect_err("wheelReport"));
    assert_eq!(recorded_stages(&progress).length(), 0, "progress reported for rejected params");

    // The frequency grid of trackReport is checked too.
    let message =
        error_message(track_report_js(short_params(), 5000.0, 20.0, 32, no_progress()).expect_err("fmin > fmax"));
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
    assert!(
        !bands.is_empty() && bands.iter().all(|b| *b >= 20.0 * 0.99 && *b <= 5000.0 * 1.01),
        "decay bands {bands:?}"
    );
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
    let info = draw_chart_js(canvas.clone(), "simulation", "force_time", r.clone(), earlier.clone(), Some(2.0))
        .map_err(error_message)
        .unwrap();
    assert!(non_white_pixels(&canvas) > 500 && get(&info, "caption").as_string().is_some());
    let wheel = wheel_report_js(short_params()).map_err(error_message).unwrap();
    assert_read_once_draws_the_same("simulation", &r, &earlier, Some(("wheel", &wheel)));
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
    draw_chart_js(both.clone(), "wheel", "wheel_receptance", r.clone(), heavier.clone(), None).unwrap();
    let (a, b) = (non_white_pixels(&alone), non_white_pixels(&both));
    assert!(b > a, "reference drew nothing: {a} → {b} pixels");
    assert_read_once_draws_the_same("wheel", &r, &heavier, None);
}

/// A report read once (`chartReport`, as the page keeps them) draws each chart to the same pixels as
/// `drawChart` reading the report object, alone and with a reference, and gives the same CSV and
/// series; a reference of another kind, a bad report and a bad argument are refused by name.
fn assert_read_once_draws_the_same(
    kind: &str,
    report: &JsValue,
    reference: &JsValue,
    mismatched: Option<(&str, &JsValue)>,
) {
    use rollnoise::wasm::js;
    let s = |x: &str| JsValue::from_str(x);
    let once = js::chart_report(s(kind), report.clone()).map_err(error_message).unwrap();
    let other = js::chart_report(s(kind), reference.clone()).map_err(error_message).unwrap();
    assert_eq!(once.kind(), kind);
    for name in chart_names(kind).map_err(error_message).unwrap() {
        let (a, b) = (make_canvas(480, 300), make_canvas(480, 300));
        let ia = draw_chart_js(a.clone(), kind, &name, report.clone(), JsValue::NULL, Some(1.5)).unwrap();
        let ib = js::draw_report_chart(b.clone().into(), s(&name), &once, JsValue::from_f64(1.5), JsValue::UNDEFINED)
            .unwrap();
        assert!(pixels(&a) == pixels(&b), "{kind}/{name}: read once, other pixels");
        assert_eq!(js_sys::JSON::stringify(&ia).unwrap(), js_sys::JSON::stringify(&ib).unwrap(), "{kind}/{name}");
        let (a, b) = (make_canvas(480, 300), make_canvas(480, 300));
        let label = s("baseline");
        js::draw_chart_js(
            a.clone().into(),
            s(kind),
            s(&name),
            report.clone(),
            reference.clone(),
            JsValue::UNDEFINED,
            label.clone(),
            JsValue::UNDEFINED,
        )
        .unwrap();
        js::draw_report_chart_with_reference(
            b.clone().into(),
            s(&name),
            &once,
            &other,
            JsValue::UNDEFINED,
            label,
            JsValue::UNDEFINED,
        )
        .unwrap();
        assert!(pixels(&a) == pixels(&b), "{kind}/{name}: read once with a reference, other pixels");
        assert_eq!(chart_csv(kind, &name, report.clone()).unwrap(), js::report_chart_csv(s(&name), &once).unwrap());
        let (sa, sb) =
            (chart_series(kind, &name, report.clone()).unwrap(), js::report_chart_series(s(&name), &once).unwrap());
        assert_eq!(sa.length(), sb.length());
        for (x, y) in sa.iter().zip(sb.iter()) {
            for key in ["x", "y"] {
                let (x, y) = (
                    js_sys::Float64Array::from(get(&x, key)).to_vec(),
                    js_sys::Float64Array::from(get(&y, key)).to_vec(),
                );
                assert!(
                    x.len() == y.len() && x.iter().zip(&y).all(|(p, q)| p == q || (p.is_nan() && q.is_nan())),
                    "{kind}/{name}: series {key}"
                );
            }
        }
    }
    let canvas = make_canvas(320, 200);
    let wrong_kind = if kind == "wheel" { "track" } else { "wheel" };
    let m = error_message(js::chart_report(s(wrong_kind), report.clone()).map(|_| ()).unwrap_err());
    let want = error_message(js::check_report(s(wrong_kind), report.clone()).unwrap_err());
    assert_eq!(
        m.replace("chartReport", "checkReport"),
        want,
        "a report of another kind is refused as checkReport refuses it"
    );
    let m = error_message(js::chart_report(s("bogus"), report.clone()).map(|_| ()).unwrap_err());
    assert!(m.contains("chartReport") && m.contains("kind"), "{m}");
    let m = error_message(
        js::draw_report_chart(canvas.clone().into(), s("no_such_chart"), &once, JsValue::UNDEFINED, JsValue::UNDEFINED)
            .unwrap_err(),
    );
    assert!(m.contains("no_such_chart"), "{m}");
    let m = error_message(
        js::draw_report_chart(
            canvas.clone().into(),
            s(&chart_names(kind).unwrap()[0]),
            &once,
            JsValue::from_f64(-1.0),
            JsValue::UNDEFINED,
        )
        .unwrap_err(),
    );
    assert!(m.contains("pixel_ratio"), "{m}");
    if let Some((other_kind, other_report)) = mismatched {
        let mismatched = js::chart_report(s(other_kind), other_report.clone()).unwrap();
        let name = chart_names(kind).unwrap()[0].clone();
        let m = error_message(
            js::draw_report_chart_with_reference(
                canvas.into(),
                s(&name),
                &once,
                &mismatched,
                JsValue::UNDEFINED,
                JsValue::UNDEFINED,
                JsValue::UNDEFINED,
            )
            .unwrap_err(),
        );
        assert!(m.contains("reference is a") && m.contains(kind), "{m}");
    }
}

/// A chart as the page builds one of several runs (www/fig7.js): x as a Float64Array, a NaN gap, a
/// dashed series, a marker left of the axis. `dash` and `points` set the third series' style.
fn page_chart(dash: bool, points: bool) -> JsValue {
    js_sys::Function::new_with_args(
        "dash, points",
        r#"const x = new Float64Array([50, 63, 80, 100, 125, 160, 200, 250, 315, 400, 500, 630, 800, 1000]);
        const y = (shift) => Array.from(x, (f, i) => 60 + shift + 10 * Math.sin(i / 2));
        const gap = y(0);
        gap[3] = NaN;
        return {
            title: "Contact force, 1/3 octaves",
            x_label: "Frequency (Hz)",
            y_label: "Force level (dB re 1 N)",
            x_log: true,
            y_span: 90,
            legend: "lower_left",
            series: [
                {name: "smooth, time domain (c)", x, y: gap, colour: 3},
                {name: "rough, time domain (c)", x, y: y(10), colour: 1},
                {name: "rough, frequency domain (a)", x, y: y(5), colour: 1, dash, points},
            ],
            markers: [{x: 46.3, label: "v/L 46 Hz"}, {x: 400, label: "f 400 Hz"}],
        };"#,
    )
    .call2(&JsValue::NULL, &JsValue::from_bool(dash), &JsValue::from_bool(points))
    .unwrap()
}

/// `drawLineChart` draws a chart given as data by the same code as `drawChart` (dashes and dots
/// included) and returns drawChart's geometry; `lineChartCsv` writes chartCsv's long form.
#[wasm_bindgen_test]
fn line_charts_given_as_data_draw_and_return_geometry() {
    let ink = |dash: bool, points: bool, w: u32, h: u32, ratio: Option<f64>| {
        let canvas = make_canvas(w, h);
        let chart = page_chart(dash, points);
        if let Some(r) = ratio {
            set(&chart, "pixel_ratio", JsValue::from_f64(r));
        }
        let info = draw_line_chart(canvas.clone(), chart).map_err(error_message).unwrap();
        (non_white_pixels(&canvas), info)
    };
    let (solid, info) = ink(false, false, 640, 360, None);
    assert!(solid > 3000, "{solid} pixels");
    let px = floats(&info, "plot_px");
    assert!(px.len() == 4 && px[2] > px[0] && px[3] > px[1] && px[2] <= 640.0 && px[3] <= 360.0, "{px:?}");
    assert_eq!(floats(&info, "x_range"), vec![50.0, 1000.0]);
    let y = floats(&info, "y_range");
    assert!(y[0] < 50.0 && y[1] > 80.0, "{y:?}");
    assert_eq!(get(&info, "x_log"), JsValue::TRUE);
    assert_eq!(get(&info, "x_label").as_string().unwrap(), "Frequency (Hz)");
    assert_eq!(get(&info, "y_label").as_string().unwrap(), "Force level (dB re 1 N)");
    let (dashed, _) = ink(true, false, 640, 360, None);
    let (dotted, _) = ink(true, true, 640, 360, None);
    assert!(dashed < solid && dotted > dashed, "solid {solid}, dashed {dashed}, dashed with dots {dotted} pixels");
    // HiDPI: on the same bitmap, pixel_ratio 2 is half the CSS size: text sized for 640×360 CSS
    // pixels, then doubled (more ink, wider axis label areas).
    let (one, at_one) = ink(true, true, 1280, 720, None);
    let (two, at_two) = ink(true, true, 1280, 720, Some(2.0));
    let (left_one, left_two) = (floats(&at_one, "plot_px")[0], floats(&at_two, "plot_px")[0]);
    assert!(two > one && left_two > left_one, "pixel_ratio 1: {one} pixels, left {left_one}; 2: {two}, {left_two}");

    let csv = line_chart_csv(page_chart(true, false)).map_err(error_message).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], r#"series,"Frequency (Hz)","Force level (dB re 1 N)""#);
    assert_eq!(lines.len(), 1 + 3 * 14);
    assert_eq!(lines[4], r#""smooth, time domain (c)",100,"#, "a NaN is a gap");
    assert!(lines[15].starts_with(r#""rough, time domain (c)",50,70"#), "{}", lines[15]);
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

/// The page's roughness file import: the command line's `roughness_import` object, filled for the
/// speed; a bad file throws an Error naming the file and the line, with `line` and `kind`.
#[wasm_bindgen_test]
fn import_roughness_reads_a_spectrum_and_names_the_bad_line() {
    let text = "wavelength_mm,level_db\n250,9.5\n200,8.2\n";
    let r = import_roughness(text, "rail.csv", Some(300.0 / 3.6), None).map_err(error_message).unwrap();
    assert_eq!(get(&r, "file").as_string().unwrap(), "rail.csv");
    assert_eq!(get(&r, "format").as_string().unwrap(), "spectrum");
    assert_eq!(get(&r, "unit_source").as_string().unwrap(), "header");
    assert_eq!(floats(&r, "measured_wavelengths_mm"), vec![250.0, 200.0]);
    assert_eq!(floats(&r, "extrapolated_wavelengths_mm").first(), Some(&2000.0));
    assert_eq!(floats(&r, "wavelengths_mm").len(), floats(&r, "levels_db").len());
    let e: JsValue = import_roughness("wavelength_mm,level_db\n250,1\n200,x\n", "bad.csv", None, None).unwrap_err();
    assert_eq!(get(&e, "line").as_f64(), Some(3.0));
    assert_eq!(get(&e, "kind").as_string().unwrap(), "number");
    assert_eq!(error_message(e), "bad.csv: line 3: the level `x` is not a number");
    let e: JsValue = import_roughness("100,1\n80,1\n", "amb.csv", None, None).unwrap_err();
    assert_eq!(get(&e, "kind").as_string().unwrap(), "ambiguous_units");
    let r = import_roughness("100,1\n80,1\n", "amb.csv", None, Some("cm")).map_err(error_message).unwrap();
    assert_eq!(floats(&r, "measured_wavelengths_mm"), vec![1000.0, 800.0]);
    let m = error_message(import_roughness("100,1\n", "a.csv", Some(1e3), None).unwrap_err());
    assert!(m.contains("importRoughness: speed_m_s must be"), "{m}");
}

/// A page Worker's workspace: it says beforehand what a run would rebuild, counts its builds, reuses
/// the tables for a roughness change, and `partsToRecompute` names the stale reports from the same keys.
#[wasm_bindgen_test]
fn workspace_reuses_its_tables_and_says_what_is_stale() {
    let ws = Workspace::new();
    let p = short_params();
    let stale = ws.stale(p.clone()).map_err(error_message).unwrap();
    assert_eq!(get(&stale, "kernel_tables"), JsValue::TRUE);
    assert_eq!(get(&stale, "esd1"), JsValue::TRUE);
    ws.simulate(p.clone(), JsValue::NULL, JsValue::UNDEFINED).map_err(error_message).unwrap();
    let builds = ws.builds().unwrap();
    assert_eq!((number(&builds, "kernel_tables"), number(&builds, "esd1_tables")), (2.0, 1.0));

    let q = short_params();
    set(&get(&q, "roughness"), "offset_db", JsValue::from_f64(-7.0));
    let stale = ws.stale(q.clone()).unwrap();
    assert_eq!((get(&stale, "kernel_tables"), get(&stale, "esd1")), (JsValue::FALSE, JsValue::FALSE));
    let parts = parts_to_recompute(p.clone(), q.clone()).map_err(error_message).unwrap();
    assert_eq!(
        (get(&parts, "track"), get(&parts, "wheel"), get(&parts, "simulation")),
        (JsValue::FALSE, JsValue::FALSE, JsValue::TRUE)
    );
    ws.simulate(q, JsValue::NULL, JsValue::UNDEFINED).unwrap();
    assert_eq!(number(&ws.builds().unwrap(), "kernel_tables"), 2.0, "a roughness change rebuilt the kernels");

    let r = short_params();
    set(&get(&r, "support"), "pad_stiffness_n_m", JsValue::from_f64(5e8));
    let parts = parts_to_recompute(p, r.clone()).unwrap();
    assert_eq!((get(&parts, "track"), get(&parts, "wheel")), (JsValue::TRUE, JsValue::FALSE));
    assert_eq!(get(&ws.stale(r).unwrap(), "kernel_tables"), JsValue::TRUE);
}

/// The page's kernel helpers: the moving kernel built in parts (`movingKernelPart` on other Workers,
/// each a range of its units of work, put together by `offerMovingKernel`), then its stationary
/// kernel (`stationaryRequest`, `stationaryKernelPart`, `offerStationaryKernel`) and the track's
/// ESD1 table (`esd1Request`, `esd1Part` of interleaved frequencies, `offerEsd1`) give the
/// simulation a Workspace that built them whole gives, to the last bit; parts that do not cover the
/// units or the frequencies are refused. (On 96 steps a bay, Δt = 75 µs, the stationary kernel is
/// oversampled; on the default grid it takes the moving kernel's point receptances, and
/// `stationaryRequest` has nothing to ask.)
#[wasm_bindgen_test]
fn a_kernel_built_in_parts_gives_the_same_simulation() {
    use rollnoise::wasm::{esd1_part, moving_kernel_part, stationary_kernel_part};
    let same_grid = Workspace::new();
    let d = short_params();
    let request = same_grid.kernel_request(d.clone()).map_err(error_message).unwrap();
    let (key, units) = (get(&request, "key"), number(&request, "units"));
    let all = moving_kernel_part(key.clone(), 0.0.into(), units.into(), JsValue::NULL).map_err(error_message).unwrap();
    same_grid.offer_moving_kernel(key, js_sys::Array::of1(&all)).map_err(error_message).unwrap();
    assert!(same_grid.stationary_request(d).unwrap().is_null(), "on the moving kernel's own grid");

    let p = short_params();
    set(&get(&p, "simulation"), "steps_per_bay", JsValue::from_f64(96.0));
    let without_timings = |report: JsValue| {
        js_sys::Reflect::delete_property(&report.clone().into(), &JsValue::from_str("timings_s")).unwrap();
        String::from(js_sys::JSON::stringify(&report).unwrap())
    };
    let whole = Workspace::new();
    let want =
        without_timings(whole.simulate(p.clone(), JsValue::NULL, JsValue::UNDEFINED).map_err(error_message).unwrap());

    let ws = Workspace::new();
    let request = ws.kernel_request(p.clone()).map_err(error_message).unwrap();
    let (key, units) = (get(&request, "key"), number(&request, "units"));
    assert!(units >= 2.0, "{units} units");
    let cut = (units / 3.0).round();
    let parts = js_sys::Array::new();
    for (a, b) in [(cut, units), (0.0, cut)] {
        let part = moving_kernel_part(key.clone(), a.into(), b.into(), JsValue::NULL).map_err(error_message).unwrap();
        parts.push(&part);
    }
    let half = js_sys::Array::of1(&parts.get(0));
    let refused = ws.offer_moving_kernel(key.clone(), half).map_err(error_message).unwrap_err();
    assert!(refused.contains("units"), "{refused}");
    ws.offer_moving_kernel(key, parts).map_err(error_message).unwrap();
    // Its stationary kernel likewise, in parts over its frequencies.
    let srequest = ws.stationary_request(p.clone()).map_err(error_message).unwrap();
    let (skey, n) = (get(&srequest, "key"), number(&srequest, "frequencies"));
    let half_n = (n / 2.0).floor();
    let sparts = js_sys::Array::new();
    for (a, b) in [(half_n, n), (0.0, half_n)] {
        sparts.push(&stationary_kernel_part(skey.clone(), a.into(), b.into()).map_err(error_message).unwrap());
    }
    let half = js_sys::Array::of1(&sparts.get(0));
    let refused = ws.offer_stationary_kernel(skey.clone(), half).map_err(error_message).unwrap_err();
    assert!(refused.contains("frequencies"), "{refused}");
    ws.offer_stationary_kernel(skey, sparts).map_err(error_message).unwrap();
    // The track's ESD1 table, in three interleaved parts of its frequencies.
    let erequest = ws.esd1_request(p.clone()).map_err(error_message).unwrap();
    let ekey = get(&erequest, "key");
    assert!(number(&erequest, "frequencies") > 400.0, "{:?}", number(&erequest, "frequencies"));
    let eparts = js_sys::Array::new();
    for first in [2.0, 0.0, 1.0] {
        eparts.push(&esd1_part(ekey.clone(), first.into(), 3.0.into()).map_err(error_message).unwrap());
    }
    let two = js_sys::Array::of2(&eparts.get(0), &eparts.get(1));
    let refused = ws.offer_esd1(ekey.clone(), two).map_err(error_message).unwrap_err();
    assert!(refused.contains("miss frequency"), "{refused}");
    let twice = js_sys::Array::of3(&eparts.get(0), &eparts.get(1), &eparts.get(1));
    let refused = ws.offer_esd1(ekey.clone(), twice).map_err(error_message).unwrap_err();
    assert!(refused.contains("twice"), "{refused}");
    ws.offer_esd1(ekey, eparts).map_err(error_message).unwrap();
    assert!(ws.esd1_request(p.clone()).unwrap().is_null(), "the offered ESD1 table is the track's");
    let got =
        without_timings(ws.simulate(p.clone(), JsValue::NULL, JsValue::UNDEFINED).map_err(error_message).unwrap());
    assert_eq!(got, want);
    assert_eq!(number(&ws.builds().unwrap(), "esd1_tables"), 1.0, "the run took the offered ESD1 table");
    assert!(ws.stationary_request(p.clone()).unwrap().is_null(), "nothing offered any more");
    assert!(ws.kernel_request(p).unwrap().is_null(), "the kernel is cached after the run");
}

/// The page's simulation report (`simulate`) is the command line's JSON report, key by key, with
/// its spectra (the arrays on `frequency_hz`) as Float64Arrays of the same numbers; written with
/// the page's export replacer (www/io.js exportText) it is that JSON again.
#[wasm_bindgen_test]
fn the_page_report_is_the_json_report_with_its_spectra_as_float64_arrays() {
    let mut p = rollnoise::params::Params::default();
    p.simulation.duration_s = 0.05;
    p.simulation.run_in_bays = 12;
    let mut native_ws = rollnoise::workspace::Workspace::new();
    let (native, _) = rollnoise::pipeline::simulate(&p, &mut native_ws, &mut |_, _| true).unwrap();
    let want = js_sys::JSON::parse(&serde_json::to_string(&native).unwrap()).unwrap();
    let js_params = js_sys::JSON::parse(&serde_json::to_string(&p).unwrap()).unwrap();
    let page = Workspace::new().simulate(js_params, JsValue::NULL, JsValue::FALSE).map_err(error_message).unwrap();
    let keys = js_sys::Object::keys(want.unchecked_ref::<js_sys::Object>());
    let page_keys = js_sys::Object::keys(page.unchecked_ref::<js_sys::Object>());
    assert_eq!(page_keys.length(), keys.length() + 1, "the report's keys and timings_s");
    let mut typed = Vec::new();
    for k in keys.iter() {
        let k = k.as_string().unwrap();
        let (w, g) = (get(&want, &k), get(&page, &k));
        assert_eq!(export_json(&g), export_json(&w), "{k}");
        if let Some(t) = g.dyn_ref::<js_sys::Float64Array>() {
            assert_eq!(t.length() as usize, native.frequency_hz.len(), "{k}: a typed array that is no spectrum");
            typed.push(k);
        } else {
            let spectrum =
                js_sys::Array::is_array(&w) && js_sys::Array::from(&w).length() as usize == native.frequency_hz.len();
            assert!(!spectrum, "{k}: a spectrum that is not a Float64Array");
        }
    }
    assert!(typed.len() >= 20 && typed.contains(&"frequency_hz".to_string()), "{typed:?}");
}

/// A run without its listening signals (`simulate(params, progress, false)`: the page's, which get
/// them afterwards from `listening(params)`, and a sweep's) gives the same report, without
/// `listening`; `listening(params)` then gives the signals `simulate` would have given, and refuses
/// other parameters.
#[wasm_bindgen_test]
fn a_run_without_listening_gives_the_same_report_and_its_signals_after() {
    let p = short_params();
    let ws = Workspace::new();
    let with = ws.simulate(p.clone(), JsValue::NULL, JsValue::TRUE).map_err(error_message).unwrap();
    let m = ws.listening(p.clone()).map_err(error_message).unwrap_err();
    assert!(m.starts_with("listening: no run of these parameters"), "{m}");
    let without = ws.simulate(p.clone(), JsValue::NULL, JsValue::FALSE).map_err(error_message).unwrap();
    let after = ws.listening(p.clone()).map_err(error_message).unwrap();
    let inline = js_sys::Reflect::get(&with, &JsValue::from_str("listening")).unwrap();
    assert_eq!(
        String::from(js_sys::JSON::stringify(&after).unwrap()),
        String::from(js_sys::JSON::stringify(&inline).unwrap()),
        "the same signals"
    );
    let other = short_params();
    set(&get(&other, "roughness"), "offset_db", JsValue::from_f64(7.0));
    let m = ws.listening(other).map_err(error_message).unwrap_err();
    assert!(m.starts_with("listening: no run of these parameters"), "{m}");
    let listening = JsValue::from_str("listening");
    assert!(js_sys::Reflect::has(&with, &listening).unwrap());
    assert!(!js_sys::Reflect::has(&without, &listening).unwrap());
    let bare = |report: &JsValue| {
        for k in ["listening", "timings_s"] {
            js_sys::Reflect::delete_property(&report.clone().into(), &JsValue::from_str(k)).unwrap();
        }
        String::from(js_sys::JSON::stringify(report).unwrap())
    };
    assert_eq!(bare(&with), bare(&without));
}

// ---- Hostile input: every export refuses garbage arguments with an Error naming them, and then works ----
// (src/wasm.rs `js::*`, the functions as JS sees them: every argument a JsValue.)

mod garbage {
    use super::{make_canvas, non_white_pixels};
    use rollnoise::wasm::js;
    use std::cell::RefCell;
    use std::rc::Rc;
    use wasm_bindgen::prelude::*;
    use wasm_bindgen::JsCast;
    use wasm_bindgen_test::*;

    fn message(e: impl Into<JsValue>) -> String {
        let v: JsValue = e.into();
        js_sys::Error::from(v).message().into()
    }

    fn key(obj: &JsValue, k: &str) -> JsValue {
        js_sys::Reflect::get(obj, &JsValue::from_str(k)).unwrap()
    }

    fn put(obj: &JsValue, k: &str, v: JsValue) {
        js_sys::Reflect::set(obj, &JsValue::from_str(k), &v).unwrap();
    }

    /// A deep copy (through JSON, as a file would be: Float64Arrays as arrays, as the page's export
    /// writes them, www/io.js exportText).
    fn copy(v: &JsValue) -> JsValue {
        js_sys::JSON::parse(&super::export_json(v)).unwrap()
    }

    fn f(x: f64) -> JsValue {
        JsValue::from_f64(x)
    }

    fn s(x: &str) -> JsValue {
        JsValue::from_str(x)
    }

    /// Values that are no valid argument of anything (strings and numbers are added per argument).
    fn junk() -> Vec<JsValue> {
        vec![
            JsValue::UNDEFINED,
            JsValue::NULL,
            JsValue::TRUE,
            js_sys::Object::new().into(),
            js_sys::Array::new().into(),
            js_sys::Function::new_no_args("return 1").into(),
            js_sys::Symbol::for_("x").into(),
            js_sys::BigInt::from(5u32).into(),
        ]
    }

    fn numbers() -> Vec<JsValue> {
        [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -1.0, 0.0, 1.5, 4294967346.0, 1e300].into_iter().map(f).collect()
    }

    /// `call(arg)` fails for every value, with a message that starts with `prefix`.
    fn refuses<E: Into<JsValue>>(
        what: &str,
        prefix: &str,
        values: Vec<JsValue>,
        call: impl Fn(JsValue) -> Result<JsValue, E>,
    ) {
        for v in values {
            // Not `{v:?}` for objects: wasm-bindgen's Debug calls JSON.stringify, which Chromium
            // takes seconds and gigabytes over before it notices a cycle.
            let shown = if js_sys::Array::is_array(&v) {
                "an array".to_string()
            } else if v.is_object() {
                "an object".to_string()
            } else {
                format!("{v:?}")
            };
            match call(v) {
                Ok(out) => panic!("{what}: {shown} was accepted ({out:?})"),
                Err(e) => {
                    let m = message(e);
                    assert!(m.starts_with(prefix), "{what}: {shown}: message {m:?} should start with {prefix:?}");
                }
            }
        }
    }

    fn short_params() -> JsValue {
        let p = js::defaults().unwrap();
        let sim = key(&p, "simulation");
        put(&sim, "duration_s", f(0.1));
        put(&sim, "run_in_bays", f(12.0));
        put(&sim, "welch_segment", f(1024.0));
        p
    }

    fn with(mut base: Vec<JsValue>, more: Vec<JsValue>) -> Vec<JsValue> {
        base.extend(more);
        base
    }

    /// The kernel-part exports refuse what is not a key from kernelRequest, units outside the
    /// key's, and parts that are not theirs.
    #[wasm_bindgen_test]
    fn kernel_parts_are_type_checked() {
        let ws = js::Workspace::new();
        let request = ws.kernel_request(short_params()).map_err(message).unwrap();
        let good = key(&request, "key");
        let keys = with(junk(), vec![s("key"), f(3.0), js_sys::JSON::parse(r#"{"speed_m_s": 1}"#).unwrap()]);
        refuses("movingKernelPart(key)", "movingKernelPart: key", keys, |k| {
            js::moving_kernel_part(k, f(0.0), f(1.0), JsValue::NULL).map(JsValue::from)
        });
        let counts = with(junk(), vec![f(-1.0), f(0.5), f(1e9), f(f64::NAN), s("1")]);
        refuses("movingKernelPart(start)", "movingKernelPart: start", counts.clone(), |v| {
            js::moving_kernel_part(good.clone(), v, f(1.0), JsValue::NULL).map(JsValue::from)
        });
        refuses("movingKernelPart(end)", "movingKernelPart: end", counts, |v| {
            js::moving_kernel_part(good.clone(), f(0.0), v, JsValue::NULL).map(JsValue::from)
        });
        refuses("stationaryKernelPart(key)", "stationaryKernelPart: key", with(junk(), vec![s("key"), f(3.0)]), |k| {
            js::stationary_kernel_part(k, f(0.0), f(1.0)).map(JsValue::from)
        });
        let m = message(js::stationary_kernel_part(good.clone(), f(0.0), f(1.0)).unwrap_err());
        assert!(m.contains("stationary kernel part"), "a moving key: {m}");
        let not_parts = js_sys::Array::of2(&f(1.0), &js_sys::Float64Array::new_with_length(7));
        let m = message(ws.offer_stationary_kernel(good.clone(), not_parts.clone()).unwrap_err());
        assert!(m.starts_with("offerStationaryKernel: "), "{m}");
        let m = message(ws.offer_moving_kernel(good.clone(), not_parts).unwrap_err());
        assert!(m.starts_with("offerMovingKernel: "), "{m}");
        // A part that is not of this key (another length of the kernel) does not fit.
        let other = copy(&good);
        put(&other, "lags", f(key(&good, "lags").as_f64().unwrap() + 1.0));
        let units = key(&request, "units").as_f64().unwrap();
        let mine = js::moving_kernel_part(good.clone(), f(0.0), f(1.0), JsValue::NULL).map_err(message).unwrap();
        let theirs = js::moving_kernel_part(other, f(1.0), f(units), JsValue::NULL).map_err(message).unwrap();
        let m = message(ws.offer_moving_kernel(good, js_sys::Array::of2(&mine, &theirs)).unwrap_err());
        assert!(m.starts_with("offerMovingKernel: kernel parts do not fit"), "{m}");
    }

    #[wasm_bindgen_test]
    fn params_and_grids_are_type_checked() {
        let ok = || js::defaults().unwrap();
        // (A plain object is a parameter set: its missing keys take their defaults.)
        let bad_params: Vec<JsValue> = with(junk(), vec![f(5.0), s("{}")])
            .into_iter()
            .filter(|v| !(v.is_object() && !js_sys::Array::is_array(v) && !v.is_function()))
            .collect();
        // The parameter object: not an object, or an object that is not a parameter set.
        refuses("validate(params)", "validate: params must be a parameter object", bad_params.clone(), |v| {
            js::validate(v).map(|_| JsValue::NULL)
        });
        refuses("wheelReport(params)", "wheelReport: params must be", bad_params.clone(), js::wheel_report_js);
        js::validate(js_sys::Object::new().into()).map_err(message).expect("an empty object is the defaults");
        let m = message(js::validate(js_sys::JSON::parse(r#"{"rail": 5}"#).unwrap()).unwrap_err());
        assert!(m.starts_with("rail: ") && m.contains('5'), "{m}");
        let m = message(
            js::validate(js_sys::JSON::parse(r#"{"simulation": {"steps_per_bay": "many"}}"#).unwrap()).unwrap_err(),
        );
        assert!(m.starts_with("simulation.steps_per_bay: ") && m.contains("many"), "{m}");
        let cyclic = js::defaults().unwrap();
        put(&cyclic, "me", cyclic.clone());
        assert_eq!(
            message(js::validate(cyclic).unwrap_err()),
            "validate: params cannot be read as JSON: it contains a cycle (an object inside itself)"
        );

        // trackReport grids: 1 Hz ≤ fmin < fmax ≤ 1e5 Hz, 2 … 20000 points.
        let grid =
            |fmin: JsValue, fmax: JsValue, points: JsValue| super::ws_track(ok(), fmin, fmax, points, JsValue::NULL);
        refuses("trackReport(params)", "trackReport: params must be", bad_params.clone(), |v| {
            super::ws_track(v, f(20.0), f(5000.0), f(10.0), JsValue::NULL)
        });
        refuses(
            "fmin_hz",
            "trackReport: fmin_hz must be a frequency in Hz from 1 to 1e5",
            with(junk(), vec![f(f64::NAN), f(-1.0), f(0.0), f(1e-300), f(0.5), f(f64::INFINITY), s("20")]),
            |v| grid(v, f(5000.0), f(10.0)),
        );
        refuses(
            "fmax_hz",
            "trackReport: fmax_hz must be a frequency in Hz from 1 to 1e5",
            with(junk(), vec![f(f64::INFINITY), f(f64::NAN), f(1e6), s("5000")]),
            |v| grid(f(20.0), v, f(10.0)),
        );
        refuses("fmax ≤ fmin", "trackReport: fmax_hz = 20 must be above fmin_hz = 20", vec![f(20.0)], |v| {
            grid(f(20.0), v, f(10.0))
        });
        let points = with(
            junk(),
            vec![
                f(4294967346.0),
                f(4294967296.0),
                f(1.5),
                f(-1.0),
                f(1.0),
                f(20001.0),
                f(100000.0),
                f(f64::NAN),
                f(f64::INFINITY),
                s("50"),
            ],
        );
        refuses("points", "trackReport: points must be a whole number from 2 to 20000", points.clone(), |v| {
            grid(f(20.0), f(5000.0), v)
        });
        let m = message(grid(f(20.0), f(5000.0), f(4294967346.0)).unwrap_err());
        assert!(m.ends_with("got the number 4294967346"), "{m}");
        let m = message(super::ws_track(ok(), f(20.0), f(f64::INFINITY), f(50.0), JsValue::NULL).unwrap_err());
        assert_eq!(m, "trackReport: fmax_hz must be a frequency in Hz from 1 to 1e5, got the number Infinity");
        refuses("trackReport(points)", "trackReport: points must be a whole number", points, |v| {
            super::ws_track(ok(), f(20.0), f(5000.0), v, JsValue::NULL)
        });
        let not_functions = vec![f(5.0), s("progress"), js_sys::Object::new().into(), JsValue::TRUE];
        refuses("trackReport(progress)", "trackReport: progress must be a function", not_functions.clone(), |v| {
            super::ws_track(ok(), f(20.0), f(5000.0), f(10.0), v)
        });
        refuses("simulate(progress)", "simulate: progress must be a function", not_functions, |v| {
            super::ws_simulate(short_params(), v)
        });
        refuses("simulate(params)", "simulate: params must be", bad_params, |v| super::ws_simulate(v, JsValue::NULL));
        let not_flags = vec![f(1.0), s("false"), js_sys::Object::new().into()];
        refuses("simulate(listening)", "simulate: listening must be true, false or undefined", not_flags, |v| {
            super::WORKSPACE.with(|w| w.simulate(short_params(), JsValue::NULL, v))
        });

        // costEstimate: the same parameter checks; the defaults fit the browser's budget, a 0.4 s
        // IRF does not (and simulate refuses it with the same message).
        refuses(
            "costEstimate(params)",
            "costEstimate: params must be",
            junk().into_iter().filter(|v| !v.is_object() || js_sys::Array::is_array(v) || v.is_function()).collect(),
            js::cost_estimate,
        );
        let est = js::cost_estimate(ok()).unwrap();
        assert_eq!(key(&est, "ok"), JsValue::TRUE);
        assert!(
            key(&est, "seconds_estimate").as_f64().unwrap() > 0.0 && key(&est, "memory_bytes").as_f64().unwrap() > 0.0
        );
        let big = ok();
        put(&key(&big, "simulation"), "irf_length_s", f(0.4));
        let est = js::cost_estimate(big.clone()).unwrap();
        assert_eq!(key(&est, "ok"), JsValue::FALSE);
        let why = key(&est, "message").as_string().unwrap();
        assert!(why.contains("simulation.irf_length_s"), "{why}");
        assert_eq!(message(super::ws_simulate(big, JsValue::NULL).unwrap_err()), why);

        // And then valid calls work (with and without a progress callback).
        let out = grid(f(20.0), f(5000.0), f(10.0)).unwrap();
        assert_eq!(js_sys::Array::from(&key(&out, "frequency_hz")).length(), 10);
        let w = js::wheel_report_js(ok()).unwrap();
        assert!(key(&w, "frequency_hz").is_object());
        js::validate(ok()).unwrap();
    }

    #[wasm_bindgen_test]
    fn chart_exports_are_type_checked() {
        let wheel = js::wheel_report_js(js::defaults().unwrap()).unwrap();
        // chartNames(5), chartNames({}) used to read memory out of bounds.
        refuses(
            "chartNames(kind)",
            "chartNames: kind must be \"track\", \"simulation\" or \"wheel\"",
            with(with(junk(), numbers()), vec![s("sound"), s("")]),
            |v| js::chart_names(v).map(|n| JsValue::from(n.len())),
        );
        assert_eq!(js::chart_names(s("wheel")).unwrap(), vec!["wheel_receptance", "wheel_irf"]);

        // sweepRange(5, false) likewise.
        refuses("sweepRange(spec)", "sweepRange: spec must be a string", with(junk(), numbers()), |v| {
            js::sweep_range(v, JsValue::FALSE)
        });
        refuses(
            "sweepRange(log)",
            "sweepRange: log must be true or false",
            vec![JsValue::NULL, f(1.0), s("log"), js_sys::Object::new().into()],
            |v| js::sweep_range(s("speed_m_s=10:20:3"), v),
        );
        refuses(
            "sweepRange(malformed)",
            "--set-range",
            vec![s("speed_m_s=1:2:100000"), s("x"), s("x=a:b:c"), s("x=0:1:3:log")],
            |v| js::sweep_range(v, JsValue::FALSE),
        );
        let r = js::sweep_range(s("speed_m_s=10:20:3"), JsValue::UNDEFINED).unwrap();
        assert_eq!(js_sys::Array::from(&key(&r, "values")).length(), 3);

        // checkReport, chartCsv and drawChart: kind, name, report.
        let kinds = with(junk(), vec![f(5.0), s("sound")]);
        refuses("checkReport(kind)", "checkReport: kind must be", kinds.clone(), |v| {
            js::check_report(v, wheel.clone()).map(|_| JsValue::NULL)
        });
        refuses(
            "checkReport(report)",
            "checkReport: report must be a wheel report object",
            with(junk(), vec![f(5.0), s("{}")])
                .into_iter()
                .filter(|v| !v.is_object() || js_sys::Array::is_array(v) || v.is_function())
                .collect(),
            |v| js::check_report(s("wheel"), v).map(|_| JsValue::NULL),
        );
        refuses("checkReport({})", "wheel report: missing field", vec![js_sys::Object::new().into()], |v| {
            js::check_report(s("wheel"), v).map(|_| JsValue::NULL)
        });
        js::check_report(s("wheel"), wheel.clone()).unwrap();
        // A cycle, and nesting deeper than any report: Errors, not a recursion through the wasm stack.
        let cyclic = copy(&wheel);
        put(&cyclic, "self", cyclic.clone());
        let deep = js_sys::Function::new_no_args("let o = {}; for (let i = 0; i < 100000; i++) o = {o}; return o;")
            .call0(&JsValue::NULL)
            .unwrap();
        let t0 = js_sys::Date::now();
        let cycle = "cannot be read as JSON: it contains a cycle (an object inside itself)";
        refuses("checkReport(cyclic)", &format!("checkReport: report {cycle}"), vec![cyclic.clone()], |v| {
            js::check_report(s("wheel"), v).map(|_| JsValue::NULL)
        });
        refuses("drawChart(cyclic)", &format!("drawChart: report {cycle}"), vec![cyclic.clone()], |v| {
            js::draw_chart_js(
                make_canvas(100, 100).into(),
                s("wheel"),
                s("wheel_irf"),
                v,
                JsValue::NULL,
                JsValue::UNDEFINED,
                JsValue::UNDEFINED,
                JsValue::UNDEFINED,
            )
        });
        let params = js::defaults().unwrap();
        put(&key(&params, "rail"), "me", params.clone());
        refuses("validate(cyclic)", &format!("validate: params {cycle}"), vec![params], |v| {
            js::validate(v).map(|_| JsValue::NULL)
        });
        refuses(
            "checkReport(deep)",
            "checkReport: report cannot be read as JSON: it is nested deeper than 32 levels",
            vec![deep],
            |v| js::check_report(s("wheel"), v).map(|_| JsValue::NULL),
        );
        // A shared array referenced twice per level, 28 levels (no cycle, 2²⁸ paths): refused by the
        // limit on values read instead of being expanded (JSON.stringify would take minutes).
        let dag = js_sys::Function::new_no_args(
            "let o = [1, 2, 3]; for (let i = 0; i < 28; i++) o = [o, o]; return {frequency_hz: o};",
        )
        .call0(&JsValue::NULL)
        .unwrap();
        refuses(
            "checkReport(dag)",
            "checkReport: report cannot be read as JSON: it holds more than 5000000 values",
            vec![dag],
            |v| js::check_report(s("wheel"), v).map(|_| JsValue::NULL),
        );
        let ms = js_sys::Date::now() - t0;
        // Expanding the shared tree would take minutes; refusing it takes about a second here (3.3 s
        // on a busy machine once failed a 3 s bound): the bound tells the two apart without timing
        // the machine.
        assert!(ms < 60_000.0, "refusing cycles, deep nesting and a huge shared tree took {ms} ms");
        refuses("chartCsv(kind)", "chartCsv: kind must be", kinds.clone(), |v| {
            js::chart_csv(v, s("wheel_irf"), wheel.clone()).map(JsValue::from)
        });
        refuses("chartCsv(name)", "chartCsv: name must be a chart name", with(junk(), vec![f(5.0)]), |v| {
            js::chart_csv(s("wheel"), v, wheel.clone()).map(JsValue::from)
        });
        refuses("chartCsv(unknown name)", "no wheel chart nope", vec![s("nope")], |v| {
            js::chart_csv(s("wheel"), v, wheel.clone()).map(JsValue::from)
        });
        refuses(
            "chartCsv(report)",
            "chartCsv: report must be a wheel report object",
            vec![JsValue::NULL, JsValue::UNDEFINED, f(5.0), s("x"), js_sys::Array::new().into()],
            |v| js::chart_csv(s("wheel"), s("wheel_irf"), v).map(JsValue::from),
        );
        assert!(js::chart_csv(s("wheel"), s("wheel_irf"), wheel.clone()).unwrap().lines().count() > 100);

        let canvas = make_canvas(480, 300);
        let draw = |c: JsValue, kind: JsValue, name: JsValue, report: JsValue, reference: JsValue, ratio: JsValue| {
            js::draw_chart_js(c, kind, name, report, reference, ratio, JsValue::UNDEFINED, JsValue::UNDEFINED)
        };
        let div: JsValue = web_sys::window().unwrap().document().unwrap().create_element("div").unwrap().into();
        refuses(
            "drawChart(canvas)",
            "drawChart: canvas must be a <canvas> element",
            with(junk(), vec![f(5.0), s("canvas"), div]),
            |v| draw(v, s("wheel"), s("wheel_irf"), wheel.clone(), JsValue::NULL, JsValue::UNDEFINED),
        );
        refuses("drawChart(kind)", "drawChart: kind must be", kinds, |v| {
            draw(canvas.clone().into(), v, s("wheel_irf"), wheel.clone(), JsValue::NULL, JsValue::UNDEFINED)
        });
        refuses("drawChart(name)", "drawChart: name must be", with(junk(), vec![f(1.0)]), |v| {
            draw(canvas.clone().into(), s("wheel"), v, wheel.clone(), JsValue::NULL, JsValue::UNDEFINED)
        });
        refuses(
            "drawChart(report)",
            "drawChart: report must be a wheel report object",
            vec![JsValue::NULL, f(5.0), s("x"), js_sys::Array::new().into()],
            |v| draw(canvas.clone().into(), s("wheel"), s("wheel_irf"), v, JsValue::NULL, JsValue::UNDEFINED),
        );
        refuses(
            "drawChart(reference)",
            "drawChart: reference must be a wheel report object",
            vec![f(5.0), s("x"), JsValue::TRUE],
            |v| draw(canvas.clone().into(), s("wheel"), s("wheel_irf"), wheel.clone(), v, JsValue::UNDEFINED),
        );
        refuses(
            "drawChart(pixel_ratio)",
            "drawChart: pixel_ratio must be a device pixel ratio",
            vec![f(f64::NAN), f(0.0), f(-1.0), f(f64::INFINITY), f(1e9), s("2"), JsValue::TRUE],
            |v| draw(canvas.clone().into(), s("wheel"), s("wheel_irf"), wheel.clone(), JsValue::NULL, v),
        );
        refuses(
            "drawChart(text_px)",
            "drawChart: text_px must be the page's text size from 6 to 48 CSS px",
            vec![f(f64::NAN), f(0.0), f(-1.0), f(5.9), f(48.5), f(f64::INFINITY), s("15"), JsValue::TRUE],
            |v| {
                js::draw_chart_js(
                    canvas.clone().into(),
                    s("wheel"),
                    s("wheel_irf"),
                    wheel.clone(),
                    JsValue::NULL,
                    JsValue::UNDEFINED,
                    JsValue::UNDEFINED,
                    v,
                )
            },
        );
        for (w, h) in [(0, 0), (1, 1), (15, 400)] {
            let tiny = make_canvas(w, h);
            let m = message(
                draw(tiny.into(), s("wheel"), s("wheel_irf"), wheel.clone(), JsValue::NULL, JsValue::UNDEFINED)
                    .unwrap_err(),
            );
            assert!(m.contains("at least 16×16"), "{w}×{h}: {m}");
        }

        // chartSeries: kind, name, report as chartCsv's.
        refuses("chartSeries(kind)", "chartSeries: kind must be", with(junk(), vec![f(5.0), s("sound")]), |v| {
            js::chart_series(v, s("wheel_irf"), wheel.clone()).map(JsValue::from)
        });
        refuses("chartSeries(name)", "chartSeries: name must be a chart name", with(junk(), vec![f(5.0)]), |v| {
            js::chart_series(s("wheel"), v, wheel.clone()).map(JsValue::from)
        });
        refuses("chartSeries(unknown name)", "no wheel chart nope", vec![s("nope")], |v| {
            js::chart_series(s("wheel"), v, wheel.clone()).map(JsValue::from)
        });
        refuses(
            "chartSeries(report)",
            "chartSeries: report must be a wheel report object",
            vec![JsValue::NULL, JsValue::UNDEFINED, f(5.0), s("x"), js_sys::Array::new().into()],
            |v| js::chart_series(s("wheel"), s("wheel_irf"), v).map(JsValue::from),
        );
        refuses("chartSeries({})", "wheel report: missing field", vec![js_sys::Object::new().into()], |v| {
            js::chart_series(s("wheel"), s("wheel_irf"), v).map(JsValue::from)
        });
        assert_eq!(js::chart_series(s("wheel"), s("wheel_irf"), wheel.clone()).unwrap().length(), 2);

        // drawLineChart and lineChartCsv: the canvas, and the chart as data, checked key by key.
        let chart = || super::page_chart(true, true);
        let not_objects: Vec<JsValue> = with(junk(), vec![f(5.0), s("{}")])
            .into_iter()
            .filter(|v| !(v.is_object() && !js_sys::Array::is_array(v) && !v.is_function()))
            .collect();
        let line = |c: JsValue, chart: JsValue| js::draw_line_chart(c, chart);
        let div: JsValue = web_sys::window().unwrap().document().unwrap().create_element("div").unwrap().into();
        refuses(
            "drawLineChart(canvas)",
            "drawLineChart: canvas must be a <canvas> element",
            with(junk(), vec![f(5.0), s("canvas"), div]),
            |v| line(v, chart()),
        );
        refuses(
            "drawLineChart(chart)",
            "drawLineChart: chart must be a line chart object {title, x_label, y_label, x_log, series, …}",
            not_objects.clone(),
            |v| line(make_canvas(100, 100).into(), v),
        );
        refuses("lineChartCsv(chart)", "lineChartCsv: chart must be a line chart object", not_objects, |v| {
            js::line_chart_csv(v).map(JsValue::from)
        });
        // Objects that are not charts: each refusal names the key.
        let edited = |edit: &str| -> JsValue {
            js_sys::Function::new_with_args("c", &format!("{edit}; return c;")).call1(&JsValue::NULL, &chart()).unwrap()
        };
        for (edit, want) in [
            ("c = {}", "chart: missing field `title`"),
            ("c.series[0].colour = 8", "chart: series[0].colour = 8 is not a palette index (0 … 7)"),
            ("c.series[0].colour = 1.5", "chart: series[0].colour: invalid type: floating point `1.5`"),
            ("c.series[1].colour = '1'", "chart: series[1].colour: invalid type: string \"1\""),
            ("c.series[0].x = [1, NaN]", "chart: series[0].x[1]: invalid type: null"),
            ("c.series[2].y = [1, 2]", "chart: series[2].y has 2 values but series[2].x has 14"),
            ("c.series[2].dashed = true", "chart: series[2].dashed: unknown field `dashed`"),
            ("c.series[2].dash = 'yes'", "chart: series[2].dash: invalid type: string"),
            ("c.series = 5", "chart: series: invalid type: integer `5`"),
            ("c.markers[1].x = 'f'", "chart: markers[1].x: invalid type: string"),
            ("c.legend = 'centre'", "chart: legend: unknown variant `centre`"),
            ("c.y_span = -10", "chart: y_span = -10 must be above 0"),
            ("c.pixel_ratio = 1e9", "chart: pixel_ratio = 1000000000 must be from 0.1 to 16"),
            ("c.x_log = 1", "chart: x_log: invalid type: integer `1`, expected a boolean"),
            ("c.self = c", "chart cannot be read as JSON: it contains a cycle"),
        ] {
            refuses(edit, &format!("drawLineChart: {want}"), vec![edited(edit)], |v| {
                line(make_canvas(100, 100).into(), v)
            });
            refuses(edit, &format!("lineChartCsv: {want}"), vec![edited(edit)], |v| {
                js::line_chart_csv(v).map(JsValue::from)
            });
        }
        for (w, h) in [(0, 0), (15, 400)] {
            let m = message(line(make_canvas(w, h).into(), chart()).unwrap_err());
            assert!(m.starts_with("drawLineChart: the canvas is") && m.contains("at least 16×16"), "{w}×{h}: {m}");
        }
        // And then they work.
        let c = make_canvas(320, 200);
        let info = line(c.clone().into(), chart()).unwrap();
        assert!(key(&info, "caption").is_undefined() && key(&info, "plot_px").is_object());
        assert!(non_white_pixels(&c) > 1000);
        assert!(js::line_chart_csv(chart()).unwrap().starts_with("series,"));

        // And then a valid drawing works.
        assert_eq!(non_white_pixels(&canvas), 0);
        let info = draw(canvas.clone().into(), s("wheel"), s("wheel_receptance"), wheel.clone(), wheel.clone(), f(2.0))
            .unwrap();
        assert!(key(&info, "caption").as_string().unwrap().len() > 20);
        assert!(non_white_pixels(&canvas) > 1000);
    }

    /// A progress callback that calls back into the instance gets "busy" (it used to panic on a
    /// RefCell and leave the instance dead); the outer run finishes, and the instance works after.
    #[wasm_bindgen_test]
    fn reentrant_calls_are_refused_busy() {
        let seen: Rc<RefCell<Vec<String>>> = Rc::default();
        let log = seen.clone();
        let inner = Closure::<dyn FnMut(JsValue, JsValue)>::new(move |_stage: JsValue, _fraction: JsValue| {
            let mut log = log.borrow_mut();
            if log.len() >= 6 {
                return;
            }
            let p = js::defaults().unwrap();
            log.push(
                super::ws_simulate(p.clone(), JsValue::NULL)
                    .map(|_| "simulate ran".to_string())
                    .unwrap_or_else(message),
            );
            log.push(
                super::ws_track(p, f(20.0), f(5000.0), f(10.0), JsValue::NULL)
                    .map(|_| "trackReport ran".to_string())
                    .unwrap_or_else(message),
            );
            // Calls that hold no cache are fine meanwhile.
            log.push(js::chart_names(s("track")).map(|n| format!("{} names", n.len())).unwrap_or_else(message));
        });
        let progress: &js_sys::Function = inner.as_ref().unchecked_ref();
        let out = super::ws_track(short_params(), f(20.0), f(5000.0), f(12.0), progress.clone().into())
            .expect("the outer run finishes");
        assert_eq!(js_sys::Array::from(&key(&out, "frequency_hz")).length(), 12);
        let seen = seen.borrow().clone();
        assert_eq!(seen.len(), 6, "{seen:?}");
        for pair in seen.chunks(3) {
            assert_eq!(pair[0], "busy: another computation is running in this instance");
            assert_eq!(pair[1], "busy: another computation is running in this instance");
            assert_eq!(pair[2], "5 names");
        }
        // A callback that throws does not stop the run either.
        let throws = js_sys::Function::new_no_args("throw new Error('progress failed')");
        let r = super::ws_simulate(short_params(), throws.into()).expect("a run with a throwing callback finishes");
        let mean = key(&r, "mean_force_n").as_f64().unwrap();
        assert!((mean / 85e3 - 1.0).abs() < 1e-2, "mean force {mean} ≈ the preload");
    }

    /// The two hostile run files that once panicked in drawing (and more): refused with the key named, by checkReport,
    /// drawChart (as report or as the faint reference) and chartCsv; then the real report draws.
    #[wasm_bindgen_test]
    fn hostile_reports_are_refused_not_drawn() {
        let p = short_params();
        let sim = super::ws_simulate(p.clone(), JsValue::NULL).unwrap();
        let track = super::ws_track(p, f(20.0), f(5000.0), f(40.0), JsValue::NULL).unwrap();
        let empty_axis = copy(&sim);
        put(&empty_axis, "frequency_hz", js_sys::Array::new().into());
        let short_irf = copy(&track);
        put(&key(&short_irf, "moving_irf"), "midspan_m_per_n_s", js_sys::Array::of3(&f(1.0), &f(2.0), &f(3.0)).into());
        let nan_force = copy(&sim);
        put(&nan_force, "mean_force_n", f(f64::NAN));
        let canvas = make_canvas(480, 300);
        for (kind, good, bad, names, want) in [
            (
                "simulation",
                &sim,
                &empty_axis,
                ["force_spectrum", "force_time"],
                "simulation report: frequency_hz is empty",
            ),
            (
                "track",
                &track,
                &short_irf,
                ["moving_irf", "receptance"],
                "track report: moving_irf.midspan_m_per_n_s has 3 values but its axis moving_irf.time_s has",
            ),
            (
                "simulation",
                &sim,
                &nan_force,
                ["sound_power", "vibration"],
                "simulation report: mean_force_n: invalid type: null",
            ),
        ] {
            let m = message(js::check_report(s(kind), bad.clone()).unwrap_err());
            assert!(m.starts_with(want), "{m}");
            for name in names {
                for (report, reference) in [(bad, JsValue::NULL), (good, bad.clone())] {
                    let m = message(
                        js::draw_chart_js(
                            canvas.clone().into(),
                            s(kind),
                            s(name),
                            report.clone(),
                            reference,
                            JsValue::UNDEFINED,
                            JsValue::UNDEFINED,
                            JsValue::UNDEFINED,
                        )
                        .unwrap_err(),
                    );
                    assert!(m.starts_with(want), "{kind} {name}: {m}");
                }
                let m = message(js::chart_csv(s(kind), s(name), bad.clone()).unwrap_err());
                assert!(m.starts_with(want), "{m}");
                js::draw_chart_js(
                    canvas.clone().into(),
                    s(kind),
                    s(name),
                    good.clone(),
                    good.clone(),
                    JsValue::UNDEFINED,
                    JsValue::from_str("baseline"),
                    JsValue::from_f64(15.0),
                )
                .expect("the real report draws");
            }
            js::check_report(s(kind), good.clone()).unwrap();
        }
        assert!(non_white_pixels(&canvas) > 1000);
    }
}
