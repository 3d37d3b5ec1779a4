//! The wasm32 boundary: a thin layer over the core. No physics here.
//!
//! JS-facing names are camelCase. Parameters cross as plain JS objects (serde-wasm-bindgen); bulk
//! results as `Float64Array`s inside plain objects; errors as JS `Error`s carrying the core's message.

use crate::charts::{line, receptance, simulation as sim_charts, track as track_charts};
use crate::pipeline::{simulate, Esd1Table};
use crate::track::report::{track_report, TrackTables};
use std::cell::RefCell;
use crate::params::Params;
use crate::track::{log_grid, ReceptanceSlice, Track};
use plotters::prelude::*;
use plotters_canvas::CanvasBackend;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
}

fn to_js<T: serde::Serialize>(value: &T) -> Result<JsValue, JsError> {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| JsError::new(&e.to_string()))
}

fn params_from_js(params: JsValue) -> Result<Params, JsError> {
    // Through JSON text, so that unknown keys are rejected exactly as on the command line
    // (serde-wasm-bindgen would ignore them). Positions in that text mean nothing to the page's user.
    let text = js_sys::JSON::stringify(&params)
        .map_err(|_| JsError::new("params: not serialisable"))?
        .as_string()
        .unwrap_or_default();
    Params::from_json(&text).map_err(|e| JsError::new(&e.without_position().to_string()))
}

/// The default parameters (Table 1) as a plain object.
#[wasm_bindgen]
pub fn defaults() -> Result<JsValue, JsError> {
    to_js(&Params::default())
}

/// Validate a parameter object; throws an Error naming the field, unit and allowed range.
#[wasm_bindgen]
pub fn validate(params: JsValue) -> Result<(), JsError> {
    params_from_js(params).map(|_| ())
}

/// Point receptance slice `{frequency_hz, receptance_midspan_m_per_n, receptance_sleeper_m_per_n}`
/// (magnitudes, m/N) on `points` log-spaced frequencies from `fmin_hz` to `fmax_hz`, plus
/// `pinned_pinned_estimate_hz`.
#[wasm_bindgen(js_name = trackReceptance)]
pub fn track_receptance(params: JsValue, fmin_hz: f64, fmax_hz: f64, points: usize) -> Result<JsValue, JsError> {
    let p = params_from_js(params)?;
    if !(fmin_hz > 0.0 && fmax_hz > fmin_hz && (2..=100_000).contains(&points)) {
        return Err(JsError::new("frequency grid: need 0 < fmin_hz < fmax_hz and 2 ≤ points ≤ 100000"));
    }
    let track = Track::new(&p);
    let slice = track.receptance_slice(&log_grid(fmin_hz, fmax_hz, points));
    #[derive(serde::Serialize)]
    struct Out<'a> {
        #[serde(flatten)]
        slice: &'a ReceptanceSlice,
        pinned_pinned_estimate_hz: f64,
    }
    to_js(&Out { slice: &slice, pinned_pinned_estimate_hz: track.pinned_pinned_estimate_hz() })
}

/// Draw the receptance chart of a `trackReceptance` result onto a canvas (main thread only).
#[wasm_bindgen(js_name = drawReceptance)]
pub fn draw_receptance(canvas: HtmlCanvasElement, data: JsValue) -> Result<(), JsError> {
    let slice: ReceptanceSlice = serde_wasm_bindgen::from_value(data).map_err(|e| JsError::new(&e.to_string()))?;
    draw_chart(canvas, &receptance::chart(&slice, None)).map(|_| ())
}

/// Draw onto a canvas; returns the plotting area `[left, top, right, bottom]` in canvas pixels.
fn draw_chart(canvas: HtmlCanvasElement, chart: &line::LineChart) -> Result<[i32; 4], JsError> {
    let backend = CanvasBackend::with_canvas_object(canvas).ok_or_else(|| JsError::new("no 2d canvas context"))?;
    let root = backend.into_drawing_area();
    let area = line::draw(&root, chart).map_err(|e| JsError::new(&e.to_string()))?;
    root.present().map_err(|e| JsError::new(&e.to_string()))?;
    Ok(area)
}

thread_local! {
    /// The rail kernels of the last run in this wasm instance (one per Worker): a run that changes
    /// only roughness or wheel parameters reuses them.
    static TABLES: RefCell<TrackTables> = RefCell::new(TrackTables::default());
    static ESD1: RefCell<Option<Esd1Table>> = const { RefCell::new(None) };
}

fn progress_fn(callback: &js_sys::Function) -> impl FnMut(&str, f64) -> bool + '_ {
    move |stage: &str, fraction: f64| {
        let _ = callback.call2(&JsValue::NULL, &JsValue::from_str(stage), &JsValue::from_f64(fraction));
        true
    }
}

/// The full track report (see `track::report::TrackReport`) on a log grid; `progress(stage,
/// fraction)` is called as the work goes on. Reuses the cached rail kernels when they match.
#[wasm_bindgen(js_name = trackReport)]
pub fn track_report_js(
    params: JsValue,
    fmin_hz: f64,
    fmax_hz: f64,
    points: usize,
    progress: js_sys::Function,
) -> Result<JsValue, JsError> {
    let p = params_from_js(params)?;
    if !(fmin_hz > 0.0 && fmax_hz > fmin_hz && (2..=100_000).contains(&points)) {
        return Err(JsError::new("frequency grid: need 0 < fmin_hz < fmax_hz and 2 ≤ points ≤ 100000"));
    }
    let grid = log_grid(fmin_hz, fmax_hz, points);
    let report = TABLES
        .with(|t| track_report(&p, &grid, &mut t.borrow_mut(), &mut progress_fn(&progress)))
        .map_err(|e| JsError::new(&e.to_string()))?;
    to_js(&report)
}

/// Run the rolling simulation (see `simulation::SimulationReport`); `progress(stage, fraction)`.
#[wasm_bindgen(js_name = simulate)]
pub fn simulate_js(params: JsValue, progress: js_sys::Function) -> Result<JsValue, JsError> {
    let p = params_from_js(params)?;
    let report = TABLES
        .with(|t| ESD1.with(|e| simulate(&p, &mut t.borrow_mut(), &mut e.borrow_mut(), &mut progress_fn(&progress))))
        .map_err(|e| JsError::new(&e.to_string()))?;
    to_js(&report)
}

/// The wheel curves (stationary and rotating receptance, impulse responses) of a parameter set.
#[wasm_bindgen(js_name = wheelReport)]
pub fn wheel_report_js(params: JsValue) -> Result<JsValue, JsError> {
    let p = params_from_js(params)?;
    to_js(&crate::charts::wheel::wheel_report(&p))
}

/// Names of the charts of a kind (`track`, `simulation`, `wheel`), in page order.
#[wasm_bindgen(js_name = chartNames)]
pub fn chart_names(kind: &str) -> Result<Vec<String>, JsError> {
    let names: &[&str] = match kind {
        "track" => &track_charts::TRACK_CHARTS,
        "simulation" => &sim_charts::SIMULATION_CHARTS,
        "wheel" => &crate::charts::wheel::WHEEL_CHARTS,
        _ => return Err(JsError::new(&format!("no chart kind {kind}"))),
    };
    Ok(names.iter().map(|s| s.to_string()).collect())
}

fn chart_of(kind: &str, name: &str, report: &JsValue) -> Result<(line::LineChart, &'static str), JsError> {
    let v: serde_json::Value = serde_wasm_bindgen::from_value(report.clone()).map_err(|e| JsError::new(&e.to_string()))?;
    crate::charts::chart_from_json(kind, name, &v).map_err(|e| JsError::new(&e))
}

/// Where a drawn chart's data lie on the canvas, for hover read-outs: the plotting area in canvas
/// pixels and the axis ranges (x in data units; `x_log` for a log axis).
#[derive(serde::Serialize)]
struct ChartInfo {
    caption: String,
    plot_px: [i32; 4],
    x_range: [f64; 2],
    y_range: [f64; 2],
    x_log: bool,
    x_label: String,
    y_label: String,
}

/// Draw chart `name` of a report of `kind` onto `canvas`; with `reference` (an earlier report of the
/// same kind, or null) its curves are added faintly; `pixel_ratio` (devicePixelRatio, default 1)
/// scales text and lines for HiDPI canvases. Returns `{caption, plot_px, x_range, y_range,
/// x_log, x_label, y_label}`.
#[wasm_bindgen(js_name = drawChart)]
pub fn draw_chart_js(
    canvas: HtmlCanvasElement,
    kind: &str,
    name: &str,
    report: JsValue,
    reference: JsValue,
    pixel_ratio: Option<f64>,
) -> Result<JsValue, JsError> {
    let (mut chart, caption) = chart_of(kind, name, &report)?;
    chart.pixel_ratio = pixel_ratio.unwrap_or(1.0);
    if !reference.is_null() && !reference.is_undefined() {
        let (r, _) = chart_of(kind, name, &reference)?;
        chart = crate::charts::with_reference(chart, r);
    }
    let plot_px = draw_chart(canvas, &chart)?;
    let ((x0, x1), (y0, y1)) = chart.ranges().unwrap_or(((1.0, 10.0), (0.0, 1.0)));
    to_js(&ChartInfo {
        caption: caption.to_string(),
        plot_px,
        x_range: [x0, x1],
        y_range: [y0, y1],
        x_log: chart.x_log,
        x_label: chart.x_label.clone(),
        y_label: chart.y_label.clone(),
    })
}

/// The data of chart `name` of a report of `kind` as CSV (long form: series, x, y).
#[wasm_bindgen(js_name = chartCsv)]
pub fn chart_csv(kind: &str, name: &str, report: JsValue) -> Result<String, JsError> {
    Ok(crate::charts::to_csv(&chart_of(kind, name, &report)?.0))
}

/// The values of a sweep `key=lo:hi:n[:log]`: `{key, values, log}`.
#[wasm_bindgen(js_name = sweepRange)]
pub fn sweep_range(spec: &str, log: bool) -> Result<JsValue, JsError> {
    to_js(&crate::sweep::parse_range(spec, log).map_err(|e| JsError::new(&e))?)
}




