//! Charts a lecture hall can read: for every chart of real reports (the default run and other
//! operating points, with and without an earlier run drawn faintly beside it), at the canvas sizes
//! the page gives a chart on a 1280×720 projector and on a 390×844 phone, the legend covers no data
//! and no marker label, and no tick label is cut off at the canvas' edge.
//!
//! What is checked is measured in the SVG that is drawn (the `<rect>` of the legend's border, the
//! `<polyline>`s and `<circle>`s of the series, the `<text>` of the marker labels), not taken from
//! the layout code, so that a renderer that places its legend badly fails here whatever it believes.
//!
//! The canvas sizes, from www/style.css (root font 15 px; `.plot canvas` is 100 % of its figure,
//! `height: clamp(300px, 100vh − 23rem, 600px)`, a 1 px border, and www/charts.js sizes the bitmap to
//! the element's client box × devicePixelRatio):
//! - 1280×720: the form column is 23rem = 345 px, `.results` pads 1rem each side and scrolls (a
//!   15 px scroll bar): 1280 − 345 − 30 − 15 = 890 px, one column of charts (two need 2 × 38rem + 1rem);
//!   height 720 − 345 = 375 px; less the border: 888 × 373.
//! - 390×844 (below 900 px the page is one column): 390 − 30 = 360 px wide, 844 − 345 = 499 px
//!   high; less the border: 358 × 497, at devicePixelRatio 1 and 3 (a phone's).
//! - 1280×720 at 150 % browser zoom (853×480 CSS px, still two columns): 853 − 345 − 45 = 463 px
//!   wide, the height's floor of 300 px; less the border: 461 × 298 at devicePixelRatio 1.5.
//! - 1280×720 in projector mode (root font 20 px; the canvas `clamp(300px, 100vh − 12rem, 700px)`
//!   high): the form column is 460 px, 1280 − 460 − 40 − 15 = 765 px wide, 720 − 240 = 480 px high:
//!   763 × 478.
//!
//! The page gives every chart its text size (`text_px`, the canvas' CSS font size: 15 px, 20 in
//! projector mode); the command line's SVG has none (0: from the chart's size alone).

// Native only (the browser's own check of the boxes is the page test's).
#![cfg(not(target_arch = "wasm32"))]

use rollnoise::charts::line::{reference_entry, reference_label, LineChart};
use rollnoise::charts::{chart_from_json, simulation, to_svg, track, wheel, with_reference};
use rollnoise::params::Params;
use rollnoise::pipeline::simulate;
use rollnoise::track::log_grid;
use rollnoise::track::report::track_report;
use rollnoise::workspace::Workspace;
use serde_json::Value;
use std::sync::OnceLock;

/// (CSS width, CSS height, devicePixelRatio, the page's text size in CSS px) of a chart's canvas.
const CANVASES: [(u32, u32, f64, f64); 6] = [
    (888, 373, 1.0, 15.0),
    (358, 497, 1.0, 15.0),
    (358, 497, 3.0, 15.0),
    (461, 298, 1.5, 15.0),
    (763, 478, 1.0, 20.0),
    (888, 373, 1.0, 0.0),
];

/// The operating points: name and the parameter change from Table 1.
fn operating_points() -> Vec<(&'static str, Params)> {
    let mut out = vec![("default", Params::default())];
    out.push(("100 km/h", Params { speed_m_s: 100.0 / 3.6, ..Params::default() }));
    let mut p = Params::default();
    p.support.pad_stiffness_n_m = 200e6;
    out.push(("soft pads 200 MN/m", p));
    let mut p = Params::default();
    p.support.spacing_m = 0.9;
    out.push(("sleeper spacing 0.9 m", p));
    out
}

/// (operating point, track, simulation, wheel) reports as JSON, as the page and the CLI write them.
fn reports() -> &'static Vec<(&'static str, Value, Value, Value)> {
    static R: OnceLock<Vec<(&'static str, Value, Value, Value)>> = OnceLock::new();
    R.get_or_init(|| {
        let mut workspace = Workspace::new();
        operating_points()
            .into_iter()
            .map(|(name, p)| {
                p.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
                let (t, _) = track_report(&p, &log_grid(20.0, 5000.0, 300), &mut workspace, &mut |_, _| true).unwrap();
                let (s, _) = simulate(&p, &mut workspace, &mut |_, _| true).unwrap();
                let w = rollnoise::wheel::Wheel::new(&p).report();
                use serde_json::to_value;
                (name, to_value(t).unwrap(), to_value(s).unwrap(), to_value(w).unwrap())
            })
            .collect()
    })
}

/// Every chart to check: (what, chart), each report's charts alone and the simulation and track
/// charts of the default run with the 100 km/h run as the earlier one (twice the legend entries).
fn charts() -> Vec<(String, LineChart)> {
    let kinds: [(&str, &[&str]); 3] = [
        ("track", &track::TRACK_CHARTS),
        ("simulation", &simulation::SIMULATION_CHARTS),
        ("wheel", &wheel::WHEEL_CHARTS),
    ];
    let r = reports();
    let mut out = Vec::new();
    for (point, t, s, w) in r {
        for (kind, names) in kinds {
            let v = match kind {
                "track" => t,
                "simulation" => s,
                _ => w,
            };
            for name in names {
                let (c, _) = chart_from_json(kind, name, v).unwrap();
                out.push((format!("{kind}/{name} at {point}"), c));
            }
        }
    }
    let (_, t0, s0, _) = &r[0];
    let (_, t1, s1, _) = &r[1];
    for (kind, names, now, before) in
        [("simulation", &simulation::SIMULATION_CHARTS[..], s0, s1), ("track", &track::TRACK_CHARTS[..], t0, t1)]
    {
        for name in names {
            let (c, _) = chart_from_json(kind, name, now).unwrap();
            let (p, _) = chart_from_json(kind, name, before).unwrap();
            // The simulation charts with the previous run, the track charts with a pinned baseline.
            let label = if kind == "simulation" { "previous" } else { "baseline" };
            out.push((format!("{kind}/{name} at default, 100 km/h shown as the {label}"), with_reference(c, p, label)));
        }
    }
    out
}

// ---- reading the SVG ------------------------------------------------------------------------------

/// The value of attribute `name` in the element text `el`.
fn attr<'a>(el: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let start = el.find(&key)? + key.len();
    let len = el[start..].find('"')?;
    Some(&el[start..start + len])
}

fn num(el: &str, name: &str) -> f64 {
    attr(el, name).and_then(|v| v.parse().ok()).unwrap_or_else(|| panic!("no number {name} in {el}"))
}

/// The elements `<tag …>` of `svg`, each with the text up to its closing tag (for `<text>`).
fn elements<'a>(svg: &'a str, tag: &str) -> Vec<(&'a str, &'a str)> {
    let open = format!("<{tag} ");
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(i) = rest.find(&open) {
        rest = &rest[i..];
        let end = rest.find('>').unwrap();
        let el = &rest[..=end];
        let body = if el.ends_with("/>") {
            ""
        } else {
            let close = format!("</{tag}>");
            let stop = rest.find(&close).unwrap_or(end + 1);
            rest[end + 1..stop].trim()
        };
        out.push((el, body));
        rest = &rest[end + 1..];
    }
    out
}

/// A box [left, top, right, bottom] in pixels.
type Box4 = [f64; 4];

fn overlap(a: &Box4, b: &Box4) -> bool {
    a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
}

fn inside(b: &Box4, (x, y): (f64, f64)) -> bool {
    x >= b[0] && x <= b[2] && y >= b[1] && y <= b[3]
}

/// Whether the segment p–q passes through the inside of box `b` (Liang–Barsky).
fn crosses(b: &Box4, p: (f64, f64), q: (f64, f64)) -> bool {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (den, num) in [(-dx, p.0 - b[0]), (dx, b[2] - p.0), (-dy, p.1 - b[1]), (dy, b[3] - p.1)] {
        if den == 0.0 {
            if num <= 0.0 {
                return false;
            }
        } else {
            let t = num / den;
            if den < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    t0 < t1
}

/// The box a `<text>` element takes, its width estimated generously at 0.62 em per character (a
/// sans-serif's digits and lower case are 0.5–0.6 em).
fn text_box(el: &str, text: &str) -> Box4 {
    let (x, y, size) = (num(el, "x"), num(el, "y"), num(el, "font-size"));
    let w = 0.62 * size * text.chars().count() as f64;
    let left = match attr(el, "text-anchor") {
        Some("middle") => x - w / 2.0,
        Some("end") => x - w,
        _ => x,
    };
    // plotters writes text anchored at its top (dy 0.76em), its middle (0.5ex) or its bottom.
    let top = match attr(el, "dy") {
        Some("0.76em") => y,
        Some("0.5ex") => y - 0.5 * size,
        _ => y - size,
    };
    if attr(el, "transform").is_some_and(|t| t.starts_with("rotate(270")) {
        // A y-axis title, turned a quarter left about (x, y): it runs upwards, centred on y.
        return [x - 0.5 * size, y - w / 2.0, x + size, y + w / 2.0];
    }
    [left, top, left + w, top + size]
}

const PALETTE_HEX: [&str; 8] = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#F0E442"];
/// The colour of the marker labels.
const MARKER_TEXT: &str = "#5A5A5A";
/// The colour of the legend's border.
const LEGEND_BORDER: &str = "#B4B4B4";

struct Measured {
    legend: Option<Box4>,
    /// The series' polylines (without the legend's swatches) and dots.
    lines: Vec<Vec<(f64, f64)>>,
    dots: Vec<(f64, f64)>,
    marker_labels: Vec<(String, Box4)>,
    /// Every text with its box (tick labels, titles, legend entries).
    texts: Vec<(String, Box4)>,
    /// The y axis (the longest vertical black line): its top and bottom are the plot's.
    y_axis: Option<Box4>,
}

/// The text of an SVG `<text>` body, its entities undone.
fn unescape(t: &str) -> String {
    t.replace("&lt;", "<").replace("&gt;", ">").replace("&quot;", "\"").replace("&apos;", "'").replace("&amp;", "&")
}

/// Whether the text box `t` (of font size `size`) is a legend entry's text starting right of `x`
/// (within three em) on the row at height `y`, inside the legend box `b`.
fn entry_right_of(b: &Box4, t: &Box4, x: f64, y: f64) -> bool {
    let size = t[3] - t[1];
    let mid = 0.5 * (t[1] + t[3]);
    inside(b, (t[0], mid)) && t[0] >= x - 1.0 && t[0] <= x + 3.0 * size && (mid - y).abs() <= 0.6 * size
}

fn measure(svg: &str) -> Measured {
    let mut marker_labels = Vec::new();
    let mut texts = Vec::new();
    for (el, body) in elements(svg, "text") {
        let body = unescape(body);
        let b = text_box(el, &body);
        if attr(el, "fill") == Some(MARKER_TEXT) {
            marker_labels.push((body.clone(), b));
        }
        texts.push((body, b));
    }
    let legend =
        elements(svg, "rect").into_iter().find(|(el, _)| attr(el, "stroke") == Some(LEGEND_BORDER)).map(|(el, _)| {
            let (x, y) = (num(el, "x"), num(el, "y"));
            [x, y, x + num(el, "width"), y + num(el, "height")]
        });
    // A legend's swatch (or one dash of it) or dot: inside the legend box, with an entry's text
    // just right of it on the same row.
    let in_legend_row = |pts: &[(f64, f64)]| {
        legend.is_some_and(|b| {
            let right = pts.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
            pts.iter().all(|&p| inside(&b, p))
                && pts.iter().all(|p| p.1 == pts[0].1)
                && texts.iter().any(|(_, t)| entry_right_of(&b, t, right, pts[0].1))
        })
    };
    let mut lines = Vec::new();
    let mut y_axis = None;
    for (el, _) in elements(svg, "polyline") {
        let Some(stroke) = attr(el, "stroke") else { continue };
        if !PALETTE_HEX.contains(&stroke) {
            continue;
        }
        let pts: Vec<(f64, f64)> = attr(el, "points")
            .unwrap_or("")
            .split_whitespace()
            .filter_map(|p| p.split_once(','))
            .map(|(x, y)| (x.parse().unwrap(), y.parse().unwrap()))
            .collect();
        // The axes and their ticks (black, 1 px, two points along x or y) are not data.
        let axis_like = pts.len() == 2 && (pts[0].0 == pts[1].0 || pts[0].1 == pts[1].1) && stroke == "#000000";
        if axis_like && pts[0].0 == pts[1].0 && attr(el, "opacity") == Some("1") {
            let (top, bottom) = (pts[0].1.min(pts[1].1), pts[0].1.max(pts[1].1));
            if y_axis.is_none_or(|a: Box4| bottom - top > a[3] - a[1]) {
                y_axis = Some([pts[0].0, top, pts[0].0, bottom]);
            }
        }
        if !axis_like && !pts.is_empty() && !in_legend_row(&pts) {
            lines.push(pts);
        }
    }
    let dots = elements(svg, "circle")
        .into_iter()
        .map(|(el, _)| (num(el, "cx"), num(el, "cy")))
        .filter(|&p| !in_legend_row(&[p]))
        .collect();
    Measured { legend, lines, dots, marker_labels, texts, y_axis }
}

/// What is wrong with the drawn chart: no legend though the chart has named series, a legend that
/// lacks one of `names`, reaches past the canvas, covers data, a marker label or another text (a
/// tick label, an axis title); a text cut off; a tick label in e-notation; an `x_log` axis not
/// labelled 1-2-5; a curve running along the floor.
fn problems(svg: &str, width: f64, height: f64, names: &[String], x_log: bool) -> Vec<String> {
    let m = measure(svg);
    let mut out = Vec::new();
    if m.legend.is_none() && !names.is_empty() {
        out.push(format!("no legend for {names:?}"));
    }
    if let Some(b) = m.legend {
        // The entries: the names, each at the left of a row of the box.
        let is_entry =
            |text: &str, t: &Box4| names.iter().any(|n| n == text) && inside(&b, (t[0], 0.5 * (t[1] + t[3])));
        for n in names {
            if !m.texts.iter().any(|(text, t)| text == n && is_entry(text, t)) {
                out.push(format!("the legend {b:?} lacks \"{n}\""));
            }
        }
        if b[0] < -0.5 || b[1] < -0.5 || b[2] > width + 0.5 || b[3] > height + 0.5 {
            out.push(format!("the legend {b:?} reaches past the {width}×{height} canvas"));
        }
        for (text, t) in &m.texts {
            if !is_entry(text, t) && !m.marker_labels.iter().any(|(l, _)| l == text) && overlap(&b, t) {
                out.push(format!("the legend {b:?} covers the text \"{text}\" {t:?}"));
            }
        }
        let hits = m
            .lines
            .iter()
            .filter(|l| l.windows(2).any(|w| crosses(&b, w[0], w[1])) || l.iter().any(|&p| inside(&b, p)));
        let n = hits.count();
        if n > 0 {
            out.push(format!("the legend {b:?} covers {n} series line(s)"));
        }
        let dots = m.dots.iter().filter(|&&p| inside(&b, p)).count();
        if dots > 0 {
            out.push(format!("the legend covers {dots} data dot(s)"));
        }
        for (label, lb) in &m.marker_labels {
            if overlap(&b, lb) {
                out.push(format!("the legend covers the marker label \"{label}\""));
            }
        }
    }
    for (text, b) in &m.texts {
        // A text past the edge is cut off; the y-axis title, turned, runs along the height.
        let turned = b[3] - b[1] > b[2] - b[0] && text.chars().count() > 3;
        if !turned && (b[0] < -0.5 || b[2] > width + 0.5 || b[1] < -0.5 || b[3] > height + 0.5) {
            out.push(format!("\"{text}\" {b:?} is cut off at the edge of the {width}×{height} canvas"));
        }
        if turned && (b[1] < -0.5 || b[3] > height + 0.5) {
            out.push(format!(
                "the y-axis title \"{text}\" {b:?} runs past the top or bottom of the {width}×{height} canvas"
            ));
        }
        // A tick label in e-notation ("-2e-16" for 0, "1e-9"): not for a lecture hall.
        if text.parse::<f64>().is_ok() && text.contains(['e', 'E']) {
            out.push(format!("the tick label \"{text}\" is in e-notation"));
        }
    }
    // A log axis is labelled at 1, 2 and 5 times powers of ten, at least three of them.
    if x_log {
        let floor = m.y_axis.map_or(f64::INFINITY, |a| a[3]);
        let ticks: Vec<&String> = m
            .texts
            .iter()
            .filter(|(t, b)| b[1] >= floor && t.trim_end_matches('k').parse::<f64>().is_ok())
            .map(|(t, _)| t)
            .collect();
        let one_two_five = |t: &str| {
            let v: f64 = t.trim_end_matches('k').parse().unwrap();
            let m = v / 10f64.powf(v.log10().floor());
            [1.0, 2.0, 5.0].iter().any(|k| (m - k).abs() < 1e-9)
        };
        if ticks.len() < 3 || !ticks.iter().all(|t| one_two_five(t)) {
            out.push(format!("the log axis is labelled {ticks:?}, not at 1-2-5"));
        }
    }
    // A curve drawn along the floor (the bottom of the y axis): levels below the range (empty bands,
    // rounding noise) drawn as if they were the lowest level shown, instead of leaving the plot.
    if let Some(floor) = m.y_axis.map(|a| a[3]) {
        let along =
            m.lines.iter().flat_map(|l| l.windows(2)).filter(|w| w[0].1 >= floor - 0.5 && w[1].1 >= floor - 0.5);
        // Longer than one em of the chart's text: a curve that meets the floor where a level is all
        // but on it is fine, and so is the last dash (half an em) of a dashed curve that reaches the
        // floor at a shallow slope; an empty band drawn along the floor is a band wide (≥ 2 em).
        let em = elements(svg, "text").iter().map(|(el, _)| num(el, "font-size")).fold(2.0, f64::max);
        let n = along.filter(|w| (w[0].0 - w[1].0).abs() > em).count();
        if n > 0 {
            out.push(format!("{n} segment(s) of the curves run along the floor y = {floor}"));
        }
    }
    out
}

/// The names a legend must list: every named series with a value to draw (above the rounding noise
/// of empty bands), but the faint curves of the earlier run, "… (previous)", share one entry.
fn legend_names(chart: &LineChart) -> Vec<String> {
    let noise = chart.noise_level();
    let shown: Vec<_> = chart
        .series
        .iter()
        .filter(|s| {
            !s.name.is_empty()
                && s.x.iter().zip(&s.y).any(|(x, y)| y.is_finite() && *y >= noise && (!chart.x_log || *x > 0.0))
        })
        .collect();
    let mut names: Vec<String> = Vec::new();
    let mut references: Vec<String> = Vec::new();
    for s in &shown {
        match reference_label(s, &shown) {
            Some(label) => {
                let entry = reference_entry(label);
                if !references.contains(&entry) {
                    references.push(entry);
                }
            }
            None => names.push(s.name.clone()),
        }
    }
    names.extend(references);
    names
}

#[test]
fn charts_legends_cover_no_data_and_no_marker_label_at_the_page_sizes() {
    let mut failures = Vec::new();
    let mut checked = 0;
    for (what, chart) in charts() {
        let names = legend_names(&chart);
        for (w, h, ratio, text_px) in CANVASES {
            let mut c = chart.clone();
            c.pixel_ratio = ratio;
            c.text_px = text_px;
            let (pw, ph) = ((w as f64 * ratio).round() as u32, (h as f64 * ratio).round() as u32);
            let svg = to_svg(&c, pw, ph).unwrap();
            checked += 1;
            // To look at them: ROLLNOISE_CHART_DUMP=dir cargo test --test fast charts_layout.
            if let Some(dir) = std::env::var_os("ROLLNOISE_CHART_DUMP") {
                let file: String = what.chars().map(|c| if c.is_ascii_alphanumeric() { c } else { '_' }).collect();
                std::fs::create_dir_all(&dir).unwrap();
                std::fs::write(
                    std::path::Path::new(&dir).join(format!("{file}_{w}x{h}x{ratio}_{text_px}px.svg")),
                    &svg,
                )
                .unwrap();
            }
            for p in problems(&svg, pw as f64, ph as f64, &names, c.x_log) {
                failures.push(format!("{what}, {w}×{h} at ratio {ratio}, text {text_px} px: {p}"));
            }
        }
    }
    assert!(checked >= 4 * 13 * CANVASES.len(), "only {checked} drawings");
    assert!(failures.is_empty(), "{} problems in {checked} drawings:\n{}", failures.len(), failures.join("\n"));
}

/// The measuring itself: a legend drawn over a line is found.
#[test]
fn charts_layout_measurement_finds_a_covered_line() {
    let b = [10.0, 10.0, 50.0, 30.0];
    assert!(crosses(&b, (0.0, 20.0), (60.0, 20.0)));
    assert!(crosses(&b, (0.0, 0.0), (60.0, 40.0)));
    assert!(!crosses(&b, (0.0, 0.0), (60.0, 5.0)));
    assert!(!crosses(&b, (0.0, 31.0), (60.0, 31.0)));
    let svg = r##"<svg><rect x="10" y="10" width="40" height="20" fill="none" stroke="#B4B4B4"/>
        <polyline fill="none" stroke="#0072B2" stroke-width="2" points="0,20 60,20 "/>
        <text x="20" y="12" dy="0.76em" font-size="10" fill="#5A5A5A">fpp</text></svg>"##;
    let p = problems(svg, 100.0, 100.0, &[], false);
    assert_eq!(p.len(), 2, "{p:?}");
    // A legend left out, or lacking an entry, is found; its own swatch, dot and entry text are not
    // data, but a dot elsewhere in its box is, and so is a tick label under it.
    let none = r##"<svg><polyline fill="none" stroke="#0072B2" points="0,20 60,20 "/></svg>"##;
    assert_eq!(problems(none, 100.0, 100.0, &["rail".into()], false), ["no legend for [\"rail\"]"]);
    let legend = r##"<svg><rect x="10" y="10" width="80" height="20" fill="none" stroke="#B4B4B4"/>
        <polyline fill="none" stroke="#0072B2" stroke-width="2" points="15,20 35,20 "/>
        <circle cx="25" cy="20" r="3" fill="#0072B2"/>
        <text x="40" y="20" dy="0.5ex" font-size="10" fill="#000000">rail</text>
        <circle cx="80" cy="14" r="3" fill="#0072B2"/>
        <text x="70" y="28" dy="0.76em" font-size="10" fill="#000000">50</text></svg>"##;
    let p = problems(legend, 100.0, 100.0, &["rail".into(), "wheel".into()], false);
    assert_eq!(p.len(), 3, "{p:?}");
    assert!(
        p[0].contains("lacks \"wheel\"") && p[1].contains("covers the text \"50\"") && p[2].contains("1 data dot"),
        "{p:?}"
    );
    // A curve along the floor (the bottom of the y axis), a tick label in e-notation, a log axis
    // labelled at 30 and 300.
    let floor = r##"<svg><polyline fill="none" opacity="1" stroke="#000000" stroke-width="1" points="10,10 10,90 "/>
        <polyline fill="none" opacity="1" stroke="#0072B2" points="10,50 20,90 40,90 50,40 "/>
        <text x="45" y="50" dy="0.5ex" text-anchor="end" font-size="10" fill="#000000">-2e-16</text>
        <text x="20" y="92" dy="0.76em" text-anchor="middle" font-size="10" fill="#000000">30</text>
        <text x="40" y="92" dy="0.76em" text-anchor="middle" font-size="10" fill="#000000">300</text></svg>"##;
    let p = problems(floor, 200.0, 200.0, &[], true);
    assert_eq!(p.len(), 3, "{p:?}");
    assert!(p[0].contains("e-notation") && p[1].contains("not at 1-2-5") && p[2].contains("1 segment(s)"), "{p:?}");
}

/// The axis captions of every chart name their quantity and give its unit in parentheses, and the
/// unit's reference is written as a unit (dB re 1 nm/s), not in e-notation (dB re 1e-9 m/s).
#[test]
fn charts_axis_captions_give_units_without_e_notation() {
    for (what, chart) in charts() {
        for caption in [&chart.x_label, &chart.y_label] {
            let unit = caption.rsplit_once(" (").map(|(_, u)| u);
            assert!(unit.is_some_and(|u| u.ends_with(')') && u.len() > 1), "{what}: \"{caption}\" has no unit");
            let e_notation = caption.char_indices().any(|(i, c)| {
                c == 'e'
                    && caption[..i].ends_with(|d: char| d.is_ascii_digit())
                    && caption[i + 1..].starts_with(['-', '+'])
            });
            assert!(!e_notation, "{what}: \"{caption}\" writes a reference in e-notation");
        }
    }
}
