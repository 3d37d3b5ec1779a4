//! The wasm32 boundary: a thin layer over the core. No physics here.
//!
//! JS-facing names are camelCase. Parameters cross as plain JS objects (serde-wasm-bindgen); bulk
//! results as `Float64Array`s inside plain objects; errors as JS `Error`s carrying the core's message.
//!
//! Every export takes its arguments as `JsValue`s and checks them itself (type, finite, whole number,
//! range), so that a wrong call from JS is an `Error` naming the function and the argument
//! ("trackReport: points must be a whole number from 2 to 20000, got 4294967346") and never a trap,
//! a silent truncation or an out-of-bounds memory access. The cached tables of the instance are
//! borrowed with `try_borrow_mut`: a call made while another computation runs in the same instance
//! (from a progress callback) is refused with "busy: …" instead of panicking.

use crate::charts::{line, simulation as sim_charts, track as track_charts};
use crate::json::WithTimings;
use crate::listening::{self, ListeningSignals};
use crate::params::Params;
use crate::pipeline::simulate_with_history;
use crate::roughness::{ImportOptions, LengthUnit};
use crate::track::energy::{Esd1Part, Esd1Table};
use crate::track::log_grid;
use crate::track::moving::{KernelPart, KernelUnits, MovingIrfKey, MovingIrfTable, StationaryPart};
use crate::track::report::track_report;
use crate::workspace::ESD1_MAX_FREQUENCY_HZ;
use plotters::prelude::*;
use plotters_canvas::CanvasBackend;
use std::cell::RefCell;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::HtmlCanvasElement;

#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
}

/// The message of a call made while another computation holds this instance's caches.
pub const BUSY: &str = "busy: another computation is running in this instance";

fn to_js<T: serde::Serialize>(value: &T) -> Result<JsValue, JsError> {
    value.serialize(&serde_wasm_bindgen::Serializer::json_compatible()).map_err(|e| JsError::new(&e.to_string()))
}

/// A simulation report's spectra as Float64Arrays (`SpectrumForm`): the page's reports. A spectrum
/// of 2049 numbers then crosses into JS in one copy, not as 2049 values set one by one, and goes to
/// the page (structured clone) as one block; everything else is as in the JSON form. (About 3 ms
/// of a rerun in wasm, and as much again for the clone, both ways.)
struct TypedArrays;

impl crate::pipeline::SpectrumForm for TypedArrays {
    fn entry<M: serde::ser::SerializeMap>(map: &mut M, key: &str, spectrum: &[f64]) -> Result<(), M::Error> {
        /// A JS value that serde-wasm-bindgen's serializer passes through as it is.
        struct Preserved(JsValue);
        impl serde::Serialize for Preserved {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                serde_wasm_bindgen::preserve::serialize(&self.0, s)
            }
        }
        map.serialize_entry(key, &Preserved(js_sys::Float64Array::from(spectrum).into()))
    }
}

/// `report` for the page: the JSON form, its spectra as Float64Arrays ([`TypedArrays`]).
fn report_for_js<'a>(report: &'a crate::pipeline::SimulationReport) -> crate::pipeline::WithSpectra<'a, TypedArrays> {
    crate::pipeline::WithSpectra(report, std::marker::PhantomData)
}

/// `target[key] = value` on a JS object.
fn set(target: &JsValue, key: &str, value: &JsValue) -> Result<(), JsError> {
    js_sys::Reflect::set(target, &JsValue::from_str(key), value)
        .map(|_| ())
        .map_err(|_| JsError::new(&format!("could not set {key}")))
}

/// The listening signals (docs/theory.md §7.7) as `{sample_rate_hz, duration_s, band_lo_hz,
/// band_hi_hz, played_nominal_hz, calibration_level_db, calibration_rms, signals: {time, freq,
/// local, smooth}}`, each signal `{samples (Float32Array, √W), mean_square_w, lw_played_db,
/// lw_report_db}`; or `{error}` saying why there are none.
fn listening_to_js(signals: &Result<ListeningSignals, crate::Error>) -> Result<JsValue, JsError> {
    let out: JsValue = js_sys::Object::new().into();
    let l = match signals {
        Ok(l) => l,
        Err(e) => {
            set(&out, "error", &JsValue::from_str(&e.to_string()))?;
            return Ok(out);
        }
    };
    let num = |k: &str, v: f64| set(&out, k, &JsValue::from_f64(v));
    num("sample_rate_hz", l.sample_rate_hz)?;
    num("duration_s", l.duration_s)?;
    num("band_lo_hz", l.band_lo_hz)?;
    num("band_hi_hz", l.band_hi_hz)?;
    num("calibration_level_db", listening::CALIBRATION_LEVEL_DB)?;
    num("calibration_rms", listening::CALIBRATION_RMS)?;
    set(&out, "played_nominal_hz", &to_js(&l.played_nominal_hz)?)?;
    let all: JsValue = js_sys::Object::new().into();
    for (m, s) in l.signals.iter() {
        let one: JsValue = js_sys::Object::new().into();
        set(&one, "samples", &js_sys::Float32Array::from(&s.samples_sqrt_w[..]).into())?;
        set(&one, "mean_square_w", &JsValue::from_f64(s.mean_square_w))?;
        set(&one, "lw_played_db", &JsValue::from_f64(s.lw_played_db))?;
        set(&one, "lw_report_db", &JsValue::from_f64(s.lw_report_db))?;
        set(&all, m.key(), &one)?;
    }
    set(&out, "signals", &all)?;
    Ok(out)
}

// ---- Argument checks ------------------------------------------------------------------------------

/// What a JS value is, for messages: `the string "abc"`, `the number NaN`, `an object`, ….
fn describe(v: &JsValue) -> String {
    if v.is_undefined() {
        "undefined (missing)".into()
    } else if v.is_null() {
        "null".into()
    } else if let Some(x) = v.as_f64() {
        format!("the number {}", js_number(x))
    } else if let Some(s) = v.as_string() {
        let short: String = s.chars().take(40).collect();
        format!("the string {short:?}{}", if s.chars().count() > 40 { "…" } else { "" })
    } else if let Some(b) = v.as_bool() {
        format!("{b}")
    } else if v.is_bigint() {
        "a BigInt".into()
    } else if v.is_symbol() {
        "a Symbol".into()
    } else if v.is_function() {
        "a function".into()
    } else if js_sys::Array::is_array(v) {
        "an array".into()
    } else {
        "an object".into()
    }
}

/// A number as JS writes it (`Infinity`, `NaN`, `4294967346`, `0.5`).
fn js_number(x: f64) -> String {
    if x.is_nan() {
        "NaN".into()
    } else if x.is_infinite() {
        if x > 0.0 {
            "Infinity".into()
        } else {
            "-Infinity".into()
        }
    } else if x == x.trunc() && x.abs() < 1e21 {
        format!("{x:.0}")
    } else {
        format!("{x}")
    }
}

fn arg_error(func: &str, name: &str, want: &str, got: &JsValue) -> JsError {
    JsError::new(&format!("{func}: {name} must be {want}, got {}", describe(got)))
}

fn arg_str(func: &str, name: &str, v: &JsValue, want: &str) -> Result<String, JsError> {
    v.as_string().ok_or_else(|| arg_error(func, name, want, v))
}

/// A finite number in `lo ..= hi` (`want` says so in words).
fn arg_f64(func: &str, name: &str, v: &JsValue, lo: f64, hi: f64, want: &str) -> Result<f64, JsError> {
    match v.as_f64() {
        Some(x) if x.is_finite() && x >= lo && x <= hi => Ok(x),
        _ => Err(arg_error(func, name, want, v)),
    }
}

/// A whole number in `lo ..= hi`.
fn arg_count(func: &str, name: &str, v: &JsValue, lo: usize, hi: usize) -> Result<usize, JsError> {
    match v.as_f64() {
        Some(x) if x.is_finite() && x == x.trunc() && x >= lo as f64 && x <= hi as f64 => Ok(x as usize),
        _ => Err(arg_error(func, name, &format!("a whole number from {lo} to {hi}"), v)),
    }
}

/// true or false; `undefined` is `default`.
fn arg_bool(func: &str, name: &str, v: &JsValue, default: bool) -> Result<bool, JsError> {
    if v.is_undefined() {
        return Ok(default);
    }
    v.as_bool().ok_or_else(|| arg_error(func, name, "true or false", v))
}

/// A progress callback: a function, or null/undefined for none.
fn arg_progress(func: &str, v: &JsValue) -> Result<Option<js_sys::Function>, JsError> {
    if v.is_undefined() || v.is_null() {
        return Ok(None);
    }
    v.clone()
        .dyn_into::<js_sys::Function>()
        .map(Some)
        .map_err(|_| arg_error(func, "progress", "a function (stage, fraction) or null", v))
}

/// A flag that defaults to true: `undefined`, `null`, `true` or `false`.
fn arg_flag(func: &str, name: &str, v: &JsValue) -> Result<bool, JsError> {
    if v.is_undefined() || v.is_null() {
        return Ok(true);
    }
    v.as_bool().ok_or_else(|| arg_error(func, name, "true, false or undefined", v))
}

fn arg_canvas(func: &str, v: &JsValue) -> Result<HtmlCanvasElement, JsError> {
    v.clone().dyn_into::<HtmlCanvasElement>().map_err(|_| arg_error(func, "canvas", "a <canvas> element", v))
}

/// A plain object (not null, not an array, not a function).
fn arg_object(func: &str, name: &str, v: &JsValue, want: &str) -> Result<(), JsError> {
    if v.is_object() && !js_sys::Array::is_array(v) && !v.is_function() {
        Ok(())
    } else {
        Err(arg_error(func, name, want, v))
    }
}

// ---- JS values as JSON ----------------------------------------------------------------------------
// Parameters and reports arrive as JS objects. They are read here, value by value, with a depth
// limit, a check for cycles (an object inside itself) and a limit on the number of values: neither
// JSON.stringify (Chromium writes a cyclic object over and over, seconds and gigabytes, before it
// notices) nor serde-wasm-bindgen (which recurses through a cycle until the wasm stack overflows) is
// given a value they cannot finish. NaN and ±Infinity become null, as JSON.stringify writes them.

/// Deepest nesting read (a report is 3 levels deep).
const MAX_DEPTH: usize = 32;
/// Most values read from one argument (a simulation report has about 10⁵).
const MAX_VALUES: usize = 5_000_000;

/// A JS number as JSON.stringify writes it: whole numbers (below 2⁵³) as integers, NaN and ±Infinity
/// as null.
fn json_number(x: f64) -> serde_json::Value {
    if x == x.trunc() && x.abs() < 9_007_199_254_740_992.0 {
        serde_json::Value::Number((x as i64).into())
    } else {
        serde_json::Number::from_f64(x).map_or(serde_json::Value::Null, serde_json::Value::Number)
    }
}

// An array of numbers (most of a report: its curves) is copied into a Float64Array by JS in one call,
// instead of being read from the wasm one element at a time (two calls across the boundary each):
// a simulation report's 10⁵ numbers took about 6 ms that way in Chromium.
#[wasm_bindgen(inline_js = r#"
export function numbers_of(a) {
    const out = new Float64Array(a.length);
    for (let i = 0; i < a.length; i++) {
        const x = a[i];
        if (typeof x !== "number") return null;
        out[i] = x;
    }
    return out;
}
"#)]
extern "C" {
    /// The elements of `a` as a Float64Array if every one is a number, else null.
    fn numbers_of(a: &js_sys::Array) -> JsValue;
}

fn js_to_json(v: &JsValue, path: &mut Vec<JsValue>, budget: &mut usize) -> Result<serde_json::Value, String> {
    use serde_json::Value;
    if *budget == 0 {
        return Err(format!("it holds more than {MAX_VALUES} values"));
    }
    *budget -= 1;
    if let Some(x) = v.as_f64() {
        return Ok(json_number(x));
    }
    if v.is_null() || v.is_undefined() || v.is_function() || v.is_symbol() {
        return Ok(Value::Null);
    }
    if let Some(b) = v.as_bool() {
        return Ok(Value::Bool(b));
    }
    if let Some(s) = v.as_string() {
        return Ok(Value::String(s));
    }
    if v.is_bigint() {
        return Err("it holds a BigInt".into());
    }
    if path.len() >= MAX_DEPTH {
        return Err(format!("it is nested deeper than {MAX_DEPTH} levels"));
    }
    if path.iter().any(|p| js_sys::Object::is(p, v)) {
        return Err("it contains a cycle (an object inside itself)".into());
    }
    path.push(v.clone());
    let out = (|| {
        if let Some(a) = v.dyn_ref::<js_sys::Array>() {
            let n = a.length() as usize;
            if n > *budget {
                return Err(format!("it holds more than {MAX_VALUES} values"));
            }
            if let Ok(t) = numbers_of(a).dyn_into::<js_sys::Float64Array>() {
                *budget -= n;
                return Ok(Value::Array(t.to_vec().into_iter().map(json_number).collect()));
            }
            let mut items = Vec::with_capacity(n);
            for i in 0..n as u32 {
                items.push(js_to_json(&a.get(i), path, budget)?);
            }
            return Ok(Value::Array(items));
        }
        if let Some(t) = v.dyn_ref::<js_sys::Float64Array>() {
            let n = t.length() as usize;
            if n > *budget {
                return Err(format!("it holds more than {MAX_VALUES} values"));
            }
            *budget -= n;
            return Ok(Value::Array(t.to_vec().into_iter().map(json_number).collect()));
        }
        let obj: &js_sys::Object = v.unchecked_ref();
        let mut map = serde_json::Map::new();
        for key in js_sys::Object::keys(obj).iter() {
            let name = key.as_string().unwrap_or_default();
            let x = js_sys::Reflect::get(obj, &key).map_err(|_| format!("reading its key {name:?} throws"))?;
            // As JSON.stringify: keys holding undefined, a function or a Symbol are left out.
            if x.is_undefined() || x.is_function() || x.is_symbol() {
                continue;
            }
            map.insert(name, js_to_json(&x, path, budget)?);
        }
        Ok(Value::Object(map))
    })();
    path.pop();
    out
}

/// An argument as JSON; an Error naming it if it cannot be read (a cycle, nesting deeper than 32
/// levels, more than 5·10⁶ values, a BigInt, a getter that throws).
fn json_of(func: &str, name: &str, v: &JsValue) -> Result<serde_json::Value, JsError> {
    js_to_json(v, &mut Vec::new(), &mut MAX_VALUES.clone())
        .map_err(|why| JsError::new(&format!("{func}: {name} cannot be read as JSON: {why}")))
}

/// Validated parameters from a JS object. An invalid parameter throws an Error whose `message` is
/// the command line's (dotted key, SI units) and whose `detail` is the structured description
/// `{field, label, unit, allowed, message, si_message}` in the form's units
/// ([`crate::schema::ErrorDetail`]).
fn params_from_js(func: &str, params: &JsValue) -> Result<Params, JsValue> {
    arg_object(func, "params", params, "a parameter object (as returned by defaults())")?;
    // Through JSON text, so that unknown keys are rejected exactly as on the command line
    // (serde-wasm-bindgen would ignore them). Positions in that text mean nothing to the page's user.
    let text = json_of(func, "params", params)?.to_string();
    Params::from_json(&text).map_err(|e| {
        let e = e.without_position();
        let error = js_sys::Error::new(&e.to_string());
        if let Ok(detail) = to_js(&crate::schema::ErrorDetail::of(&e)) {
            let _ = js_sys::Reflect::set(&error, &JsValue::from_str("detail"), &detail);
        }
        error.into()
    })
}

/// A report object as JSON (NaN and ±Infinity become null, as in an exported file).
fn report_from_js(func: &str, name: &str, kind: &str, v: &JsValue) -> Result<serde_json::Value, JsError> {
    arg_object(func, name, v, &format!("a {kind} report object"))?;
    json_of(func, name, v)
}

const KINDS: &str = "\"track\", \"simulation\" or \"wheel\"";

/// Most points of a `trackReport` grid (the cost model's limit): 20000 take
/// ~10 s natively and about twice that in the browser (the page uses 400).
pub const MAX_GRID_POINTS: usize = crate::cost::MAX_TRACK_POINTS;

/// The frequency grid of `trackReport`, as the command line's: 1 Hz ≤ fmin <
/// fmax ≤ 100 kHz, 2 … [`MAX_GRID_POINTS`] points. (Far smaller fmin, e.g. 1e-300 Hz, did not
/// finish in minutes.)
fn grid_from_js(func: &str, fmin_hz: &JsValue, fmax_hz: &JsValue, points: &JsValue) -> Result<Vec<f64>, JsError> {
    let fmin = arg_f64(func, "fmin_hz", fmin_hz, 1.0, 1e5, "a frequency in Hz from 1 to 1e5")?;
    let fmax = arg_f64(func, "fmax_hz", fmax_hz, 1.0, 1e5, "a frequency in Hz from 1 to 1e5")?;
    if fmax <= fmin {
        return Err(JsError::new(&format!(
            "{func}: fmax_hz = {} must be above fmin_hz = {}",
            js_number(fmax),
            js_number(fmin)
        )));
    }
    let points = arg_count(func, "points", points, 2, MAX_GRID_POINTS)?;
    Ok(log_grid(fmin, fmax, points))
}

/// The numbers of a Float64Array argument `name` of `func`; else an error saying it must be `what`.
fn float64s(func: &str, name: &str, v: JsValue, what: &str) -> Result<Vec<f64>, JsError> {
    v.dyn_into::<js_sys::Float64Array>()
        .map(|a| a.to_vec())
        .map_err(|_| JsError::new(&format!("{func}: {name} must be {what}")))
}

/// The `key` argument of `func`, a key that `request` (a `Workspace` method) gave: a `what` key.
fn request_key<T: serde::de::DeserializeOwned>(
    func: &str,
    v: &JsValue,
    what: &str,
    request: &str,
) -> Result<T, JsError> {
    serde_json::from_value(json_of(func, "key", v)?)
        .map_err(|e| JsError::new(&format!("{func}: key is not a {what} key from {request}: {e}")))
}

/// A moving-kernel key (`Workspace.kernelRequest`'s `key`) from JS.
fn key_from_js(func: &str, v: &JsValue) -> Result<MovingIrfKey, JsError> {
    request_key(func, v, "kernel", "kernelRequest")
}

/// A track key (`Workspace.esd1Request`'s `key`) from JS.
fn track_from_js(func: &str, v: &JsValue) -> Result<crate::track::Track, JsError> {
    request_key(func, v, "track", "esd1Request")
}

/// What a request for a table to build in parts answers (`stationaryRequest`, `esd1Request`):
/// `{key, frequencies}` with the table's number of frequencies, or null for none to build.
fn parts_request<K: serde::Serialize>(
    key: Option<K>,
    frequencies: impl FnOnce(&K) -> usize,
) -> Result<JsValue, JsValue> {
    Ok(match key {
        None => JsValue::NULL,
        Some(key) => {
            let frequencies = frequencies(&key);
            to_js(&serde_json::json!({ "key": key, "frequencies": frequencies }))?
        }
    })
}

/// Argument `name` of `func` as a whole number `0 … max`.
fn whole_number(func: &str, name: &str, v: &JsValue, max: usize) -> Result<usize, JsError> {
    v.as_f64()
        .filter(|x| x.fract() == 0.0 && *x >= 0.0 && *x <= max as f64)
        .map(|x| x as usize)
        .ok_or_else(|| JsError::new(&format!("{func}: {name} must be a whole number 0 … {max}")))
}

/// The kernel parts in `func`'s argument `parts`, an array of `expected`, each read by `from_flat`.
fn parts_from_js<T>(
    func: &str,
    parts: &js_sys::Array,
    expected: &str,
    from_flat: fn(&[f64]) -> Result<T, crate::Error>,
) -> Result<Vec<T>, JsError> {
    parts
        .iter()
        .map(|p| {
            let flat = float64s(func, "parts", p, expected)?;
            from_flat(&flat).map_err(|e| JsError::new(&format!("{func}: {e}")))
        })
        .collect()
}

// ---- The exports ---------------------------------------------------------------------------------

/// The functions JS sees (their JS names are camelCase), every argument a `JsValue` checked here.
pub mod js {
    use super::*;

    /// The default parameters (Table 1) as a plain object.
    #[wasm_bindgen]
    pub fn defaults() -> Result<JsValue, JsError> {
        to_js(&Params::default())
    }

    /// Validate a parameter object; throws an Error naming the field, unit and allowed range.
    #[wasm_bindgen]
    pub fn validate(params: JsValue) -> Result<(), JsValue> {
        params_from_js("validate", &params).map(|_| ())
    }

    /// Where a drawn chart's data lie on the canvas, for hover read-outs: the plotting area in canvas
    /// pixels and the axis ranges (x in data units; `x_log` for a log axis).
    #[derive(serde::Serialize)]
    struct Geometry {
        plot_px: [i32; 4],
        /// Where the legend's box went (`[left, top, right, bottom]`, canvas pixels), or null.
        legend_px: Option<[i32; 4]>,
        /// The size of the chart's text in CSS px (`LineChart::font_css_px`).
        font_css_px: f64,
        x_range: [f64; 2],
        y_range: [f64; 2],
        x_log: bool,
        x_label: String,
        y_label: String,
    }

    /// What `drawChart` returns: the caption of the chart and its [`Geometry`].
    #[derive(serde::Serialize)]
    struct ChartInfo {
        caption: String,
        #[serde(flatten)]
        geometry: Geometry,
    }

    /// Draw `chart` onto a canvas (the one [`line::draw`]); returns where its data lie.
    fn draw_chart(func: &str, canvas: HtmlCanvasElement, chart: &line::LineChart) -> Result<Geometry, JsError> {
        // plotters lays out axes in the canvas' pixels; a canvas too small for them has nothing to show.
        if canvas.width() < 16 || canvas.height() < 16 {
            return Err(JsError::new(&format!(
                "{func}: the canvas is {}×{} pixels; at least 16×16 are needed",
                canvas.width(),
                canvas.height()
            )));
        }
        let ratio = chart.ratio();
        let font_css_px = chart.font_css_px(canvas.width() as f64 / ratio, canvas.height() as f64 / ratio);
        let backend = CanvasBackend::with_canvas_object(canvas).ok_or_else(|| JsError::new("no 2d canvas context"))?;
        let root = backend.into_drawing_area();
        let drawn = line::draw(&root, chart).map_err(|e| JsError::new(&e.to_string()))?;
        root.present().map_err(|e| JsError::new(&e.to_string()))?;
        let ((x0, x1), (y0, y1)) = chart.ranges().unwrap_or(((1.0, 10.0), (0.0, 1.0)));
        Ok(Geometry {
            plot_px: drawn.plot_px,
            legend_px: drawn.legend_px,
            font_css_px,
            x_range: [x0, x1],
            y_range: [y0, y1],
            x_log: chart.x_log,
            x_label: chart.x_label.clone(),
            y_label: chart.y_label.clone(),
        })
    }

    fn progress_fn(callback: Option<&js_sys::Function>) -> impl FnMut(&str, f64) -> bool + '_ {
        move |stage: &str, fraction: f64| {
            if let Some(cb) = callback {
                // A callback that throws does not stop the computation.
                let _ = cb.call2(&JsValue::NULL, &JsValue::from_str(stage), &JsValue::from_f64(fraction));
            }
            true
        }
    }

    /// The cache of rail kernels and ESD1 tables that a sequence of runs reuses
    /// ([`crate::workspace::Workspace`]): one per Worker, created with `new Workspace()`. A run that
    /// changes only roughness or wheel parameters finds its tables here.
    #[wasm_bindgen]
    pub struct Workspace {
        inner: RefCell<crate::workspace::Workspace>,
        /// The last run that `simulate` ran without its listening signals: its parameters, report
        /// and time-domain history, for `listening`.
        last_run: RefCell<Option<(Params, crate::pipeline::SimulationReport, crate::simulation::History)>>,
    }

    impl Default for Workspace {
        fn default() -> Self {
            Self::new()
        }
    }

    impl Workspace {
        /// The cache, for a run (runs are sequential: only a cache that a trap left borrowed is busy).
        fn cache(&self) -> Result<std::cell::RefMut<'_, crate::workspace::Workspace>, JsError> {
            self.inner.try_borrow_mut().map_err(|_| JsError::new(BUSY))
        }
    }

    #[wasm_bindgen]
    impl Workspace {
        #[wasm_bindgen(constructor)]
        pub fn new() -> Workspace {
            Workspace { inner: RefCell::new(crate::workspace::Workspace::new()), last_run: RefCell::new(None) }
        }

        /// The full track report (see `track::report::TrackReport`, with `timings_s`) on a log grid;
        /// `progress(stage, fraction)` (a function, or null) is called as the work goes on.
        #[wasm_bindgen(js_name = trackReport)]
        pub fn track_report(
            &self,
            params: JsValue,
            fmin_hz: JsValue,
            fmax_hz: JsValue,
            points: JsValue,
            progress: JsValue,
        ) -> Result<JsValue, JsValue> {
            let f = "trackReport";
            let p = params_from_js(f, &params)?;
            let grid = grid_from_js(f, &fmin_hz, &fmax_hz, &points)?;
            let progress = arg_progress(f, &progress)?;
            let mut ws = self.cache()?;
            let (report, timings) = track_report(&p, &grid, &mut ws, &mut progress_fn(progress.as_ref()))
                .map_err(|e| JsError::new(&e.to_string()))?;
            Ok(to_js(&WithTimings { report: &report, timings_s: &timings })?)
        }

        /// Run the rolling simulation (see `pipeline::SimulationReport`, with `timings_s`; its
        /// spectra, the arrays on `frequency_hz`, as Float64Arrays: `TypedArrays`);
        /// `progress(stage, fraction)` (a function, or null). Beside the report's keys, `listening`:
        /// the run's sound as signals to play (`listening_to_js`; not part of the report, the page
        /// keeps it out of exports), unless `listening` is false (undefined or null: true); then
        /// `listening(params)` gives them afterwards (the page shows the report first), and a
        /// sweep's runs, which only plot levels, never ask.
        pub fn simulate(&self, params: JsValue, progress: JsValue, listening: JsValue) -> Result<JsValue, JsValue> {
            let f = "simulate";
            let p = params_from_js(f, &params)?;
            let progress = arg_progress(f, &progress)?;
            let with_listening = arg_flag(f, "listening", &listening)?;
            let mut ws = self.cache()?;
            let mut last = self.last_run.try_borrow_mut().map_err(|_| JsError::new(BUSY))?;
            *last = None;
            let (report, timings, history) = simulate_with_history(&p, &mut ws, &mut progress_fn(progress.as_ref()))
                .map_err(|e| JsError::new(&e.to_string()))?;
            let out = to_js(&WithTimings { report: &report_for_js(&report), timings_s: &timings })?;
            if with_listening {
                let signals = listening::from_workspace(&p, &ws, &report, &history);
                set(&out, "listening", &listening_to_js(&signals)?)?;
            } else {
                *last = Some((p, report, history));
            }
            Ok(out)
        }

        /// The listening signals (as `simulate` gives them) of the last run that `simulate` ran
        /// without them, if it was of `params` and this workspace still holds its tables.
        pub fn listening(&self, params: JsValue) -> Result<JsValue, JsValue> {
            let f = "listening";
            let p = params_from_js(f, &params)?;
            let ws = self.cache()?;
            let last = self.last_run.try_borrow().map_err(|_| JsError::new(BUSY))?;
            let Some((_, report, history)) = last.as_ref().filter(|(q, _, _)| *q == p) else {
                return Err(
                    JsError::new("listening: no run of these parameters without its signals is held here").into()
                );
            };
            Ok(listening_to_js(&listening::from_workspace(&p, &ws, report, history))?)
        }

        /// What a run of `params` would rebuild here: `{kernel_tables, esd1}` (true/false).
        pub fn stale(&self, params: JsValue) -> Result<JsValue, JsValue> {
            let p = params_from_js("stale", &params)?;
            let ws = self.cache()?;
            Ok(to_js(&ws.stale(&p))?)
        }

        /// The moving kernel a run of `params` would build first here, for building it in parts
        /// on several Workers: `{key, units, positions}` (`key` an opaque object to pass back,
        /// `units` the number of units of work to split, `positions` its load positions), or null
        /// if the kernel tables are cached (or the run is above the browser's cost budget, which
        /// its run then refuses).
        #[wasm_bindgen(js_name = kernelRequest)]
        pub fn kernel_request(&self, params: JsValue) -> Result<JsValue, JsValue> {
            let p = params_from_js("kernelRequest", &params)?;
            let ws = self.cache()?;
            Ok(match ws.moving_key_to_build(&p) {
                None => JsValue::NULL,
                Some(key) => {
                    let units = KernelUnits::of(&key).count();
                    to_js(&serde_json::json!({ "key": key, "units": units, "positions": key.positions_per_bay }))?
                }
            })
        }

        /// Put together the moving kernel of `key` (from `kernelRequest`) from `parts`, an array of
        /// the `movingKernelPart` results that cover its units of work once each, and hold it for
        /// the next run that needs it. The table is bit-identical to one built here whole.
        #[wasm_bindgen(js_name = offerMovingKernel)]
        pub fn offer_moving_kernel(&self, key: JsValue, parts: js_sys::Array) -> Result<(), JsError> {
            let key = key_from_js("offerMovingKernel", &key)?;
            let f = "offerMovingKernel";
            let parts = parts_from_js(f, &parts, "Float64Arrays from movingKernelPart", KernelPart::from_flat)?;
            let table = MovingIrfTable::from_parts(&key, parts)
                .map_err(|e| JsError::new(&format!("offerMovingKernel: {e}")))?;
            self.cache()?.offer_moving_table(table);
            Ok(())
        }

        /// After `offerMovingKernel`: the stationary kernel a run of `params` would build next, as
        /// `{key, frequencies}` (build it in parts over the frequencies `0 … frequencies − 1` with
        /// `stationaryKernelPart` and offer it with `offerStationaryKernel`), or null (none to build
        /// in parts: the run builds it itself).
        #[wasm_bindgen(js_name = stationaryRequest)]
        pub fn stationary_request(&self, params: JsValue) -> Result<JsValue, JsValue> {
            let p = params_from_js("stationaryRequest", &params)?;
            parts_request(self.cache()?.stationary_key_to_build(&p), MovingIrfKey::transform_points)
        }

        /// Put together the stationary kernel of `key` (from `stationaryRequest`) from `parts`, an
        /// array of the `stationaryKernelPart` results that cover its frequencies once each, and hold
        /// it for the next run that needs it. The table is bit-identical to one built here whole.
        #[wasm_bindgen(js_name = offerStationaryKernel)]
        pub fn offer_stationary_kernel(&self, key: JsValue, parts: js_sys::Array) -> Result<(), JsError> {
            let f = "offerStationaryKernel";
            let key = key_from_js(f, &key)?;
            let parts = parts_from_js(f, &parts, "Float64Arrays from stationaryKernelPart", StationaryPart::from_flat)?;
            self.cache()?.offer_stationary_table(&key, parts).map_err(|e| JsError::new(&format!("{f}: {e}")))
        }

        /// The ESD1 table a run of `params` would build here, as `{key, frequencies}` (build it in
        /// parts over the frequencies `0 … frequencies − 1` with `esd1Part` and offer it with
        /// `offerEsd1`), or null if it is cached.
        #[wasm_bindgen(js_name = esd1Request)]
        pub fn esd1_request(&self, params: JsValue) -> Result<JsValue, JsValue> {
            let p = params_from_js("esd1Request", &params)?;
            parts_request(self.cache()?.esd1_track_to_build(&p), |track| {
                Esd1Table::frequencies(track, ESD1_MAX_FREQUENCY_HZ).len()
            })
        }

        /// Put together the ESD1 table of `key` (from `esd1Request`) from `parts`, an array of the
        /// `esd1Part` results that cover its frequencies once each, and hold it for the runs of
        /// that track. The table is the one built here, number for number.
        #[wasm_bindgen(js_name = offerEsd1)]
        pub fn offer_esd1(&self, key: JsValue, parts: js_sys::Array) -> Result<(), JsError> {
            let f = "offerEsd1";
            let track = track_from_js(f, &key)?;
            let parts = parts_from_js(f, &parts, "Float64Arrays from esd1Part", Esd1Part::from_flat)?;
            self.cache()?.offer_esd1(&track, &parts).map_err(|e| JsError::new(&format!("{f}: {e}")))
        }

        /// How many tables this workspace has built: `{kernel_tables, esd1_tables}`.
        pub fn builds(&self) -> Result<JsValue, JsError> {
            let ws = self.cache()?;
            to_js(&ws.builds())
        }
    }

    /// The part of the moving kernel of `key` (from `Workspace.kernelRequest`) made of its units of
    /// work `start … end − 1` (frequency blocks, then blocks of the lag-0 tail), as a Float64Array
    /// for `Workspace.offerMovingKernel` (on another Worker); `progress(stage, fraction)` (a
    /// function, or null).
    #[wasm_bindgen(js_name = movingKernelPart)]
    pub fn moving_kernel_part(
        key: JsValue,
        start: JsValue,
        end: JsValue,
        progress: JsValue,
    ) -> Result<js_sys::Float64Array, JsError> {
        let f = "movingKernelPart";
        let key = key_from_js(f, &key)?;
        let n = KernelUnits::of(&key).count();
        let (start, end) = (whole_number(f, "start", &start, n)?, whole_number(f, "end", &end, n)?);
        let progress = arg_progress(f, &progress)?;
        let mut report = progress_fn(progress.as_ref());
        let part = MovingIrfTable::build_part(&key, start..end, &mut |x| report("moving impulse response (part)", x))
            .map_err(|e| JsError::new(&format!("{f}: {e}")))?;
        Ok(js_sys::Float64Array::from(&part.to_flat()[..]))
    }

    /// The part of the stationary kernel of `key` (from `Workspace.stationaryRequest`) for the
    /// frequencies `start … end − 1` of its grid, as a Float64Array for
    /// `Workspace.offerStationaryKernel` (on another Worker).
    #[wasm_bindgen(js_name = stationaryKernelPart)]
    pub fn stationary_kernel_part(key: JsValue, start: JsValue, end: JsValue) -> Result<js_sys::Float64Array, JsError> {
        let f = "stationaryKernelPart";
        let key = key_from_js(f, &key)?;
        let n = key.transform_points();
        let (start, end) = (whole_number(f, "start", &start, n)?, whole_number(f, "end", &end, n)?);
        let part = MovingIrfTable::build_stationary_part(&key, start..end, &mut |_| true)
            .map_err(|e| JsError::new(&format!("{f}: {e}")))?;
        Ok(js_sys::Float64Array::from(&part.to_flat()[..]))
    }

    /// The part of the ESD1 table of `key` (from `Workspace.esd1Request`) made of its frequencies
    /// `first`, `first + stride`, …, as a Float64Array for `Workspace.offerEsd1` (on another Worker).
    #[wasm_bindgen(js_name = esd1Part)]
    pub fn esd1_part(key: JsValue, first: JsValue, stride: JsValue) -> Result<js_sys::Float64Array, JsError> {
        let f = "esd1Part";
        let track = track_from_js(f, &key)?;
        let n = Esd1Table::frequencies(&track, ESD1_MAX_FREQUENCY_HZ).len();
        let (first, stride) = (whole_number(f, "first", &first, n)?, whole_number(f, "stride", &stride, n)?);
        if stride == 0 {
            return Err(JsError::new(&format!("{f}: stride must be a whole number 1 … {n}")));
        }
        let part = Esd1Table::build_part(&track, ESD1_MAX_FREQUENCY_HZ, first, stride);
        Ok(js_sys::Float64Array::from(&part.to_flat()[..]))
    }

    /// Which reports a change of parameters from `old` to `new` makes stale: `{track, wheel,
    /// simulation}` (true/false), from the keys of the caches themselves
    /// ([`crate::workspace::parts_to_recompute`]).
    #[wasm_bindgen(js_name = partsToRecompute)]
    pub fn parts_to_recompute(old: JsValue, new: JsValue) -> Result<JsValue, JsValue> {
        let f = "partsToRecompute";
        let (a, b) = (params_from_js(f, &old)?, params_from_js(f, &new)?);
        Ok(to_js(&crate::workspace::parts_to_recompute(&a, &b))?)
    }

    /// The estimated cost of a simulation run of `params` against this platform's budget (in the
    /// browser 30 s and 400 MB): `{ok, message, memory_bytes, seconds_estimate, operations,
    /// budget}`. `message` is empty when `ok`, else it says what is over and which settings to
    /// lower; `simulate` refuses such a run with the same message. Throws for invalid parameters.
    #[wasm_bindgen(js_name = costEstimate)]
    pub fn cost_estimate(params: JsValue) -> Result<JsValue, JsValue> {
        let p = params_from_js("costEstimate", &params)?;
        Ok(to_js(&crate::cost::estimate_run(&p, crate::cost::Budget::this_platform()))?)
    }

    /// The wheel curves (stationary and rotating receptance, impulse responses) of a parameter set.
    #[wasm_bindgen(js_name = wheelReport)]
    pub fn wheel_report_js(params: JsValue) -> Result<JsValue, JsValue> {
        let p = params_from_js("wheelReport", &params)?;
        Ok(to_js(&crate::wheel::Wheel::new(&p).report())?)
    }

    /// The rail's deflection lines around the wheel for the rolling animation
    /// (`track::deflection::DeflectionTable`, docs/theory.md §1.12): `positions` wheel positions per bay,
    /// `points` offsets per bay (each 1 … 256).
    #[wasm_bindgen(js_name = deflectionTable)]
    pub fn deflection_table_js(params: JsValue, positions: usize, points: usize) -> Result<JsValue, JsValue> {
        let p = params_from_js("deflectionTable", &params)?;
        if !(1..=256).contains(&positions) || !(1..=256).contains(&points) {
            return Err(JsError::new("deflectionTable: positions and points per bay must be 1 … 256").into());
        }
        Ok(to_js(&crate::track::deflection::DeflectionTable::new(&p, positions, points))?)
    }

    /// Names of the charts of a kind (`track`, `simulation`, `wheel`), in page order.
    #[wasm_bindgen(js_name = chartNames)]
    pub fn chart_names(kind: JsValue) -> Result<Vec<String>, JsError> {
        let f = "chartNames";
        let kind = arg_str(f, "kind", &kind, KINDS)?;
        let names: &[&str] = match kind.as_str() {
            "track" => &track_charts::TRACK_CHARTS,
            "simulation" => &sim_charts::SIMULATION_CHARTS,
            "wheel" => &crate::charts::wheel::WHEEL_CHARTS,
            _ => return Err(arg_error(f, "kind", KINDS, &JsValue::from_str(&kind))),
        };
        Ok(names.iter().map(|s| s.to_string()).collect())
    }

    fn arg_kind(func: &str, kind: &JsValue) -> Result<String, JsError> {
        let k = arg_str(func, "kind", kind, KINDS)?;
        if !["track", "simulation", "wheel"].contains(&k.as_str()) {
            return Err(arg_error(func, "kind", KINDS, kind));
        }
        Ok(k)
    }

    fn arg_chart_name(func: &str, name: &JsValue) -> Result<String, JsError> {
        arg_str(func, "name", name, "a chart name (see chartNames(kind))")
    }

    fn kind_and_name(func: &str, kind: &JsValue, name: &JsValue) -> Result<(String, String), JsError> {
        Ok((arg_kind(func, kind)?, arg_chart_name(func, name)?))
    }

    /// Check a report of `kind` (`track`, `simulation`, `wheel`), e.g. from an imported run file,
    /// before it is kept and drawn: throws an Error naming what is wrong ("simulation report:
    /// frequency_hz is empty …"), or returns undefined.
    #[wasm_bindgen(js_name = checkReport)]
    pub fn check_report(kind: JsValue, report: JsValue) -> Result<(), JsError> {
        let f = "checkReport";
        let k = arg_kind(f, &kind)?;
        read_report(f, "report", &k, &report).map(drop)
    }

    /// How a report's chart is drawn: the device pixel ratio, the page's text size, and the name of
    /// a reference run (checked only when there is one).
    struct DrawOptions {
        ratio: f64,
        text_px: f64,
        reference_label: String,
    }

    fn draw_options(
        f: &str,
        pixel_ratio: &JsValue,
        reference_label: &JsValue,
        text_px: &JsValue,
        with_reference: bool,
    ) -> Result<DrawOptions, JsError> {
        let ratio = if pixel_ratio.is_undefined() || pixel_ratio.is_null() {
            1.0
        } else {
            let max = line::MAX_PIXEL_RATIO;
            arg_f64(
                f,
                "pixel_ratio",
                pixel_ratio,
                0.1,
                max,
                &format!("a device pixel ratio from 0.1 to {max}, or undefined"),
            )?
        };
        let text_px = if text_px.is_undefined() || text_px.is_null() {
            0.0
        } else {
            let (lo, hi) = (*line::TEXT_PX_RANGE.start(), *line::TEXT_PX_RANGE.end());
            let want = format!("the page's text size from {lo} to {hi} CSS px, or undefined");
            arg_f64(f, "text_px", text_px, lo, hi, &want)?
        };
        let reference_label = if !with_reference || reference_label.is_undefined() || reference_label.is_null() {
            crate::charts::DEFAULT_REFERENCE_LABEL.to_string()
        } else {
            let want = "a short name of the reference run (1 to 40 characters), or undefined";
            let l = arg_str(f, "reference_label", reference_label, want)?;
            if l.trim().is_empty() || l.chars().count() > 40 {
                return Err(arg_error(f, "reference_label", want, reference_label));
            }
            l
        };
        Ok(DrawOptions { ratio, text_px, reference_label })
    }

    /// Chart `name` of `report` and its caption.
    fn chart_of(report: &crate::charts::Report, name: &str) -> Result<(line::LineChart, String), JsError> {
        report.chart(name).map_err(|e| JsError::new(&e))
    }

    /// Draw chart `name` of `report` (with `reference`'s curves faint and dashed; a report of the
    /// same kind) onto `canvas`.
    fn draw_report(
        f: &str,
        canvas: HtmlCanvasElement,
        name: &str,
        report: &crate::charts::Report,
        reference: Option<&crate::charts::Report>,
        options: &DrawOptions,
    ) -> Result<JsValue, JsError> {
        let (mut chart, caption) = chart_of(report, name)?;
        chart.pixel_ratio = options.ratio;
        chart.text_px = options.text_px;
        if let Some(reference) = reference {
            if reference.kind() != report.kind() {
                return Err(JsError::new(&format!(
                    "{f}: the reference is a {} report, the report a {} report",
                    reference.kind(),
                    report.kind()
                )));
            }
            let (r, _) = chart_of(reference, name)?;
            chart = crate::charts::with_reference(chart, r, &options.reference_label);
        }
        let geometry = draw_chart(f, canvas, &chart)?;
        to_js(&ChartInfo { caption, geometry })
    }

    /// A report read and checked once (`chartReport(kind, report)`), from which the page draws each
    /// of its charts (`drawReportChart`), takes their series (`reportChartSeries`) and their CSV
    /// (`reportChartCsv`) without reading the report object again for each: a simulation report
    /// holds about 10⁵ numbers, and reading them from JS took most of a chart's drawing time.
    #[wasm_bindgen]
    pub struct ChartReport {
        report: crate::charts::Report,
    }

    #[wasm_bindgen]
    impl ChartReport {
        /// The report's kind: `track`, `simulation` or `wheel`.
        #[wasm_bindgen(getter)]
        pub fn kind(&self) -> String {
            self.report.kind().to_string()
        }
    }

    /// Read and check a report of `kind` (as `checkReport`) once, for drawing its charts.
    #[wasm_bindgen(js_name = chartReport)]
    pub fn chart_report(kind: JsValue, report: JsValue) -> Result<ChartReport, JsError> {
        let f = "chartReport";
        let k = arg_kind(f, &kind)?;
        Ok(ChartReport { report: read_report(f, "report", &k, &report)? })
    }

    fn read_report(f: &str, arg: &str, kind: &str, report: &JsValue) -> Result<crate::charts::Report, JsError> {
        let v = report_from_js(f, arg, kind, report)?;
        crate::charts::Report::from_json(kind, &v).map_err(|e| JsError::new(&e))
    }

    /// `drawChart` of a report read once (`chartReport`) with no reference: draw chart `name` of
    /// `report` onto `canvas`.
    #[wasm_bindgen(js_name = drawReportChart)]
    pub fn draw_report_chart(
        canvas: JsValue,
        name: JsValue,
        report: &ChartReport,
        pixel_ratio: JsValue,
        text_px: JsValue,
    ) -> Result<JsValue, JsError> {
        let f = "drawReportChart";
        let canvas = arg_canvas(f, &canvas)?;
        let name = arg_chart_name(f, &name)?;
        let options = draw_options(f, &pixel_ratio, &JsValue::UNDEFINED, &text_px, false)?;
        draw_report(f, canvas, &name, &report.report, None, &options)
    }

    /// `drawChart` of reports read once (`chartReport`): draw chart `name` of `report` onto
    /// `canvas`, with the curves of `reference` (a report of the same kind) faint and dashed.
    #[wasm_bindgen(js_name = drawReportChartWithReference)]
    pub fn draw_report_chart_with_reference(
        canvas: JsValue,
        name: JsValue,
        report: &ChartReport,
        reference: &ChartReport,
        pixel_ratio: JsValue,
        reference_label: JsValue,
        text_px: JsValue,
    ) -> Result<JsValue, JsError> {
        let f = "drawReportChartWithReference";
        let canvas = arg_canvas(f, &canvas)?;
        let name = arg_chart_name(f, &name)?;
        let options = draw_options(f, &pixel_ratio, &reference_label, &text_px, true)?;
        draw_report(f, canvas, &name, &report.report, Some(&reference.report), &options)
    }

    /// Draw chart `name` of a report of `kind` onto `canvas`; with `reference` (an earlier report of the
    /// same kind, or null) its curves are added faint and dashed, named "… (`reference_label`)"
    /// ("previous" if undefined: e.g. "baseline" for a pinned run); `pixel_ratio` (devicePixelRatio,
    /// default 1) scales text and lines for HiDPI canvases; `text_px` (the canvas' CSS font size,
    /// or undefined) is the size the chart's text follows (`LineChart::text_px`). Returns
    /// `{caption, plot_px, x_range, y_range, x_log, x_label, y_label}`. (`drawReportChart` draws
    /// from a report read once.)
    #[wasm_bindgen(js_name = drawChart)]
    pub fn draw_chart_js(
        canvas: JsValue,
        kind: JsValue,
        name: JsValue,
        report: JsValue,
        reference: JsValue,
        pixel_ratio: JsValue,
        reference_label: JsValue,
        text_px: JsValue,
    ) -> Result<JsValue, JsError> {
        let f = "drawChart";
        let canvas = arg_canvas(f, &canvas)?;
        let (kind, name) = kind_and_name(f, &kind, &name)?;
        let with_reference = !reference.is_null() && !reference.is_undefined();
        let options = draw_options(f, &pixel_ratio, &reference_label, &text_px, with_reference)?;
        let report = read_report(f, "report", &kind, &report)?;
        let reference = if with_reference { Some(read_report(f, "reference", &kind, &reference)?) } else { None };
        draw_report(f, canvas, &name, &report, reference.as_ref(), &options)
    }

    /// The data of chart `name` of a report of `kind` as CSV (long form: series, x, y).
    #[wasm_bindgen(js_name = chartCsv)]
    pub fn chart_csv(kind: JsValue, name: JsValue, report: JsValue) -> Result<String, JsError> {
        let f = "chartCsv";
        let (kind, name) = kind_and_name(f, &kind, &name)?;
        csv_of(&read_report(f, "report", &kind, &report)?, &name)
    }

    /// `chartCsv` of a report read once (`chartReport`).
    #[wasm_bindgen(js_name = reportChartCsv)]
    pub fn report_chart_csv(name: JsValue, report: &ChartReport) -> Result<String, JsError> {
        let name = arg_chart_name("reportChartCsv", &name)?;
        csv_of(&report.report, &name)
    }

    fn csv_of(report: &crate::charts::Report, name: &str) -> Result<String, JsError> {
        Ok(crate::charts::to_csv(&chart_of(report, name)?.0))
    }

    /// The series of chart `name` of a report of `kind`, the data of `chartCsv` as values: `[{name, x,
    /// y}]` with `x` and `y` as `Float64Array`s and gaps (non-finite y) as NaN, for the page's hover
    /// read-out.
    #[wasm_bindgen(js_name = chartSeries)]
    pub fn chart_series(kind: JsValue, name: JsValue, report: JsValue) -> Result<js_sys::Array, JsError> {
        let f = "chartSeries";
        let (kind, name) = kind_and_name(f, &kind, &name)?;
        series_of(f, &read_report(f, "report", &kind, &report)?, &name)
    }

    /// `chartSeries` of a report read once (`chartReport`).
    #[wasm_bindgen(js_name = reportChartSeries)]
    pub fn report_chart_series(name: JsValue, report: &ChartReport) -> Result<js_sys::Array, JsError> {
        let f = "reportChartSeries";
        let name = arg_chart_name(f, &name)?;
        series_of(f, &report.report, &name)
    }

    fn series_of(f: &str, report: &crate::charts::Report, name: &str) -> Result<js_sys::Array, JsError> {
        let (chart, _) = chart_of(report, name)?;
        let out = js_sys::Array::new();
        for s in &chart.series {
            let y: Vec<f64> = s.y.iter().map(|&y| if y.is_finite() { y } else { f64::NAN }).collect();
            let entry = js_sys::Object::new();
            for (key, value) in [
                ("name", JsValue::from_str(&s.name)),
                ("x", js_sys::Float64Array::from(&s.x[..]).into()),
                ("y", js_sys::Float64Array::from(&y[..]).into()),
            ] {
                js_sys::Reflect::set(&entry, &JsValue::from_str(key), &value)
                    .map_err(|_| JsError::new(&format!("{f}: cannot set {key}")))?;
            }
            out.push(&entry);
        }
        Ok(out)
    }

    /// A chart given as data: a plain object in the shape of [`line::LineChart`] (`{title, x_label,
    /// y_label, x_log, series: [{name, x, y, colour, faint?, dash?, points?}], markers?, y_span?,
    /// legend?, pixel_ratio?}`; colours are palette indices, NaN or null y are gaps), checked by
    /// [`line::LineChart::from_json`]. Errors name the function and the key.
    fn line_chart_from_js(func: &str, chart: &JsValue) -> Result<line::LineChart, JsError> {
        arg_object(func, "chart", chart, "a line chart object {title, x_label, y_label, x_log, series, …}")?;
        let v = json_of(func, "chart", chart)?;
        line::LineChart::from_json(&v).map_err(|e| JsError::new(&format!("{func}: {e}")))
    }

    /// Draw a chart given as data (the page's charts of several runs: the Fig. 7 comparison, the
    /// sweep) onto `canvas` by the same code as `drawChart`; `chart.pixel_ratio` (devicePixelRatio)
    /// scales text and lines. Returns `{plot_px, x_range, y_range, x_log, x_label, y_label}`.
    #[wasm_bindgen(js_name = drawLineChart)]
    pub fn draw_line_chart(canvas: JsValue, chart: JsValue) -> Result<JsValue, JsError> {
        let f = "drawLineChart";
        let canvas = arg_canvas(f, &canvas)?;
        let chart = line_chart_from_js(f, &chart)?;
        to_js(&draw_chart(f, canvas, &chart)?)
    }

    /// The data of a chart given as data (as for `drawLineChart`) as CSV, in the long form of
    /// `chartCsv` (series, x, y; gaps empty).
    #[wasm_bindgen(js_name = lineChartCsv)]
    pub fn line_chart_csv(chart: JsValue) -> Result<String, JsError> {
        Ok(crate::charts::to_csv(&line_chart_from_js("lineChartCsv", &chart)?))
    }

    /// The values of a sweep `key=lo:hi:n[:log]`: `{key, values, log}`; `log` (true/false, default
    /// false) forces log steps.
    #[wasm_bindgen(js_name = sweepRange)]
    pub fn sweep_range(spec: JsValue, log: JsValue) -> Result<JsValue, JsError> {
        let f = "sweepRange";
        let spec = arg_str(f, "spec", &spec, "a string key=lo:hi:n or key=lo:hi:n:log")?;
        let log = arg_bool(f, "log", &log, false)?;
        to_js(&crate::sweep::parse_range(&spec, log).map_err(|e| JsError::new(&e))?)
    }

    /// Read a measured roughness file, as `rollnoise simulate --roughness` does (docs/theory.md §5.7):
    /// `text` is the file's text (a third-octave wavelength spectrum or a measured profile),
    /// `file_name` its name (for the report and messages); with `speed_m_s` (m/s, or null/undefined)
    /// the bands that speed needs and the file lacks are filled (§5.8); `wavelength_unit` ("mm", "cm",
    /// or null/undefined) is the unit of a spectrum whose header does not say it. Returns the
    /// command line's `roughness_import`: `{file, format, wavelength_unit, position_unit,
    /// height_unit, unit_source, measured_wavelengths_mm, measured_levels_db, speed_m_s,
    /// extrapolated_wavelengths_mm, extrapolated_levels_db, wavelengths_mm, levels_db, profile}`;
    /// `wavelengths_mm` and `levels_db` are the lists for `roughness.custom_*`. A file that cannot be
    /// read throws an Error whose message is `file_name: line N: what is wrong`, with `line` (the line
    /// number, or undefined for the file as a whole) and `kind` (e.g. "ambiguous_units").
    #[wasm_bindgen(js_name = importRoughness)]
    pub fn import_roughness_js(
        text: JsValue,
        file_name: JsValue,
        speed_m_s: JsValue,
        wavelength_unit: JsValue,
    ) -> Result<JsValue, JsValue> {
        use crate::params::{MAX_SPEED_M_S, MIN_SPEED_M_S};
        let f = "importRoughness";
        let text = arg_str(f, "text", &text, "the file's text (a string)")?;
        let name = arg_str(f, "file_name", &file_name, "the file's name (a string)")?;
        let speed = if speed_m_s.is_undefined() || speed_m_s.is_null() {
            None
        } else {
            let want = "a speed in m/s from 2.78 to 111.1 (10 … 400 km/h), or null";
            Some(arg_f64(f, "speed_m_s", &speed_m_s, MIN_SPEED_M_S, MAX_SPEED_M_S, want)?)
        };
        let unit = if wavelength_unit.is_undefined() || wavelength_unit.is_null() {
            None
        } else {
            let want = "\"mm\", \"cm\" or null";
            let u = arg_str(f, "wavelength_unit", &wavelength_unit, want)?;
            Some(
                LengthUnit::wavelength_unit(&u)
                    .ok_or_else(|| arg_error(f, "wavelength_unit", want, &wavelength_unit))?,
            )
        };
        let options = ImportOptions { wavelength_unit: unit };
        let report = crate::roughness::import_report(&text, &name, &options, speed).map_err(|e| {
            let error = js_sys::Error::new(&format!("{name}: {e}"));
            if let Some(line) = e.line {
                let _ = js_sys::Reflect::set(&error, &JsValue::from_str("line"), &JsValue::from_f64(line as f64));
            }
            let _ = js_sys::Reflect::set(&error, &JsValue::from_str("kind"), &JsValue::from_str(e.kind.code()));
            JsValue::from(error)
        })?;
        Ok(to_js(&report)?)
    }
}

// ---- The same with typed arguments, for Rust callers (tests/wasm.rs) ---------------------------------

/// [`js::chart_names`] with a typed kind.
pub fn chart_names(kind: &str) -> Result<Vec<String>, JsError> {
    js::chart_names(JsValue::from_str(kind))
}

/// [`js::draw_chart_js`] with typed arguments.
pub fn draw_chart_js(
    canvas: HtmlCanvasElement,
    kind: &str,
    name: &str,
    report: JsValue,
    reference: JsValue,
    pixel_ratio: Option<f64>,
) -> Result<JsValue, JsError> {
    js::draw_chart_js(
        canvas.into(),
        kind.into(),
        name.into(),
        report,
        reference,
        pixel_ratio.map_or(JsValue::UNDEFINED, JsValue::from_f64),
        JsValue::UNDEFINED,
        JsValue::UNDEFINED,
    )
}

/// [`js::chart_csv`] with typed arguments.
pub fn chart_csv(kind: &str, name: &str, report: JsValue) -> Result<String, JsError> {
    js::chart_csv(kind.into(), name.into(), report)
}

/// [`js::chart_series`] with typed arguments.
pub fn chart_series(kind: &str, name: &str, report: JsValue) -> Result<js_sys::Array, JsError> {
    js::chart_series(kind.into(), name.into(), report)
}

/// [`js::draw_line_chart`] with a typed canvas.
pub fn draw_line_chart(canvas: HtmlCanvasElement, chart: JsValue) -> Result<JsValue, JsError> {
    js::draw_line_chart(canvas.into(), chart)
}

/// [`js::sweep_range`] with typed arguments.
pub fn sweep_range(spec: &str, log: bool) -> Result<JsValue, JsError> {
    js::sweep_range(spec.into(), log.into())
}

/// [`js::import_roughness_js`] with typed arguments (`None` is null).
pub fn import_roughness(
    text: &str,
    file_name: &str,
    speed_m_s: Option<f64>,
    wavelength_unit: Option<&str>,
) -> Result<JsValue, JsValue> {
    js::import_roughness_js(
        text.into(),
        file_name.into(),
        speed_m_s.map_or(JsValue::NULL, JsValue::from_f64),
        wavelength_unit.map_or(JsValue::NULL, JsValue::from_str),
    )
}

pub use js::{
    check_report, cost_estimate, defaults, deflection_table_js, esd1_part, line_chart_csv, moving_kernel_part,
    parts_to_recompute, stationary_kernel_part, validate, wheel_report_js, Workspace,
};
