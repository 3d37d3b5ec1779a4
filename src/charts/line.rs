//! A line chart with log or linear x axis, several labelled series and vertical markers: the one
//! chart of the crate. The charts built from reports (`track`, `simulation`, `wheel`) and the charts
//! the page builds from several runs (the Fig. 7 comparison, the sweep, given to wasm as data and
//! read by [`LineChart::from_json`]) are all drawn by [`draw`], on canvas and to SVG alike.

use plotters::coord::combinators::LogCoord;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde::{Deserialize, Deserializer, Serialize};

/// One curve. Points with non-finite y are skipped (gaps).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Series {
    pub name: String,
    pub x: Vec<f64>,
    /// Values at `x`; non-finite ones (NaN, or `null` in JSON) are gaps.
    #[serde(deserialize_with = "gaps_as_nan")]
    pub y: Vec<f64>,
    /// Index into [`PALETTE`].
    pub colour: usize,
    /// Draw faint (e.g. a reference run).
    #[serde(default)]
    pub faint: bool,
    /// Draw dashed (e.g. a model beside the time-domain curve of the same run).
    #[serde(default)]
    pub dash: bool,
    /// Mark every point with a dot (e.g. a sweep, where each point is one run).
    #[serde(default)]
    pub points: bool,
}

impl Series {
    /// The series without its data: name and how it is drawn.
    fn clone_style(&self) -> Series {
        Series { x: vec![], y: vec![], name: self.name.clone(), ..*self }
    }

    /// A solid, full-strength curve of palette colour `colour`.
    pub fn new(name: impl Into<String>, x: Vec<f64>, y: Vec<f64>, colour: usize) -> Series {
        Series { name: name.into(), x, y, colour, ..Series::default() }
    }
}

/// y values from JSON: numbers, and `null` for a gap (as JSON writes NaN), read as [`crate::json::Levels`] are.
fn gaps_as_nan<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
    Ok(crate::json::Levels::deserialize(d)?.0)
}

/// A vertical marker line with a label (e.g. f_pp, v/L).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Marker {
    pub x: f64,
    pub label: String,
}

/// Everything a chart shows.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LineChart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x_log: bool,
    pub series: Vec<Series>,
    #[serde(default)]
    pub markers: Vec<Marker>,
    /// Show at most this many y units below the highest point (e.g. 90 dB), and not the values below
    /// a break of more than a third of it (empty bands, −150 dB of rounding noise), so that they do
    /// not squash the curves; the curves leave through the floor where they fall below the range.
    #[serde(default)]
    pub y_span: Option<f64>,
    /// Where the legend goes.
    #[serde(default)]
    pub legend: Legend,
    /// Device pixels per CSS pixel of the target (a HiDPI canvas: `devicePixelRatio`); text, lines
    /// and margins scale with it so the chart reads the same. 0 means 1.
    #[serde(default)]
    pub pixel_ratio: f64,
    /// The page's text size in CSS pixels (the canvas' computed `font-size`): the chart's text
    /// follows it, so that it grows with the browser's zoom and with the page's projector mode, but
    /// never beyond what the chart's size holds ([`LineChart::font_css_px`]). 0 (the default, and
    /// the SVG of the command line) sizes the text from the chart's size alone.
    #[serde(default)]
    pub text_px: f64,
}

/// The range of [`LineChart::text_px`] (CSS px) other than 0.
pub const TEXT_PX_RANGE: std::ops::RangeInclusive<f64> = 6.0..=48.0;

/// Legend placement (JSON: `"auto"`, `"upper_right"`, …, `"below"`, `"right"`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Legend {
    /// Inside the plot where the box covers no curve, dot or marker label (the corners first, then
    /// along the top and bottom edges, then the sides); where none is clear, outside: below the
    /// x-axis title in as many columns as fit, or right of the plot, whichever shrinks the plot less.
    #[default]
    Auto,
    /// In that corner of the plot, whatever it covers.
    UpperRight,
    LowerRight,
    LowerLeft,
    UpperLeft,
    /// Below the x-axis title, in as many columns as fit (the plot shrunk to make room).
    Below,
    /// Right of the plot, in one column (the plot shrunk to make room).
    Right,
}

/// Colour-blind-safe palette (Okabe–Ito).
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermillion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(230, 159, 0),   // orange
    RGBColor(86, 180, 233),  // sky blue
    RGBColor(0, 0, 0),       // black
    RGBColor(240, 228, 66),  // yellow
];

/// A number without trailing zeros: 100, 2.5, 1e-6 style only for extreme magnitudes.
fn compact(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e6).contains(&a) {
        return format!("{v:.0e}");
    }
    let s = format!("{v:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

fn finite_range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    (lo <= hi).then_some((lo, hi))
}

impl LineChart {
    /// The x and y ranges spanned by all series (y padded by 5 %).
    pub fn ranges(&self) -> Option<((f64, f64), (f64, f64))> {
        let xs = finite_range(self.series.iter().flat_map(|s| {
            s.x.iter().zip(&s.y).filter(|(_, y)| y.is_finite()).map(|(x, _)| *x).filter(|x| !self.x_log || *x > 0.0)
        }))?;
        let (ylo, yhi) = finite_range(self.series.iter().flat_map(|s| s.y.iter().copied()))?;
        let noise = self.noise_level();
        let ylo = self.y_span.map_or(ylo, |span| {
            let above = self.series.iter().flat_map(|s| s.y.iter().copied()).filter(|y| *y >= noise);
            finite_range(above).map_or(ylo, |r| r.0).max(yhi - span)
        });
        let pad = ((yhi - ylo) * 0.05).max(1e-9 * yhi.abs().max(1.0));
        let xs = if xs.1 > xs.0 { xs } else { (xs.0 * 0.9, xs.0 * 1.1 + 1.0) };
        let ys = (ylo - pad, yhi + pad);
        // Values near the limits of f64 (a malformed report) would give infinite spans, which
        // plotters cannot lay out: such a chart has no drawable data.
        let spans_finite = [xs.0, xs.1, ys.0, ys.1, xs.1 - xs.0, ys.1 - ys.0].iter().all(|v| v.is_finite());
        spans_finite.then_some((xs, ys))
    }

    /// With a `y_span`: the level below which values are the rounding noise of empty bands (−150 dB
    /// against curves of 40 … 80 dB), not data: half way across the first break of more than a third
    /// of the span in the sorted values, from the top down. Such values are gaps, and set no range.
    /// −∞ where there is no break (or no `y_span`).
    pub fn noise_level(&self) -> f64 {
        let Some(span) = self.y_span else { return f64::NEG_INFINITY };
        let mut ys: Vec<f64> = self.series.iter().flat_map(|s| s.y.iter().copied()).filter(|y| y.is_finite()).collect();
        ys.sort_by(|a, b| b.total_cmp(a));
        ys.windows(2).find(|w| w[0] - w[1] > span / 3.0).map_or(f64::NEG_INFINITY, |w| 0.5 * (w[0] + w[1]))
    }

    /// A chart given as JSON in this type's serde shape (the page builds its multi-run charts so),
    /// checked: no unknown keys, every series with as many y values as x values, colours that are
    /// [`PALETTE`] indices, a positive `y_span` and a `pixel_ratio` of 0 (meaning 1) or 0.1 … 16.
    /// `null` y values (NaN, as JSON writes it) are gaps.
    ///
    /// # Errors
    /// `"chart: {key}: {what is wrong}"`, naming the key (`chart: series[1].colour: …`).
    pub fn from_json(value: &serde_json::Value) -> Result<LineChart, String> {
        if !value.is_object() {
            // (serde would read an array as the fields in order.)
            let got = match value {
                serde_json::Value::Null => "null",
                serde_json::Value::Bool(_) => "a boolean",
                serde_json::Value::Number(_) => "a number",
                serde_json::Value::String(_) => "a string",
                _ => "an array",
            };
            return Err(format!("chart: expected an object {{title, x_label, y_label, x_log, series, …}}, got {got}"));
        }
        let chart: LineChart = serde_path_to_error::deserialize(value).map_err(|e| {
            let path = e.path().to_string();
            if path.is_empty() || path == "." {
                format!("chart: {}", e.inner())
            } else {
                format!("chart: {path}: {}", e.inner())
            }
        })?;
        let mut problems = Vec::new();
        for (i, s) in chart.series.iter().enumerate() {
            if s.y.len() != s.x.len() {
                problems.push(format!("series[{i}].y has {} values but series[{i}].x has {}", s.y.len(), s.x.len()));
            }
            if s.colour >= PALETTE.len() {
                problems.push(format!(
                    "series[{i}].colour = {} is not a palette index (0 … {})",
                    s.colour,
                    PALETTE.len() - 1
                ));
            }
        }
        if let Some(span) = chart.y_span.filter(|s| *s <= 0.0 || !s.is_finite()) {
            problems.push(format!("y_span = {span} must be above 0 (or null: no limit)"));
        }
        let ratio = chart.pixel_ratio;
        if !(ratio == 0.0 || (0.1..=MAX_PIXEL_RATIO).contains(&ratio)) {
            problems.push(format!("pixel_ratio = {ratio} must be from 0.1 to {MAX_PIXEL_RATIO} (0 or missing: 1)"));
        }
        let text = chart.text_px;
        if !(text == 0.0 || TEXT_PX_RANGE.contains(&text)) {
            let (lo, hi) = (TEXT_PX_RANGE.start(), TEXT_PX_RANGE.end());
            problems.push(format!(
                "text_px = {text} must be from {lo} to {hi} CSS px (0 or missing: from the chart's size)"
            ));
        }
        if problems.is_empty() {
            Ok(chart)
        } else {
            let more = problems.len().saturating_sub(3);
            let mut text = format!("chart: {}", problems[..problems.len().min(3)].join("; "));
            if more > 0 {
                text.push_str(&format!(" (and {more} more)"));
            }
            Err(text)
        }
    }
}

/// The largest `pixel_ratio` a chart given as data may ask for (as `drawChart`'s argument).
pub const MAX_PIXEL_RATIO: f64 = 16.0;

/// Where a drawing put its parts, as `[left, top, right, bottom]` in backend pixels: the plotting
/// area (inside the axes), so that a page can map the cursor back to data, and the legend's box, so
/// that a test can check what it covers.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Drawn {
    pub plot_px: [i32; 4],
    /// None without a legend.
    pub legend_px: Option<[i32; 4]>,
}

/// Draw `chart` onto `area`; returns where the plot and the legend went ([`Drawn`]).
///
/// # Errors
/// Backend errors.
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &LineChart,
) -> Result<Drawn, DrawingAreaErrorKind<DB::ErrorType>> {
    area.fill(&WHITE)?;
    let Some(((x0, x1), (y0, y1))) = chart.ranges() else {
        area.draw(&Text::new("no data", (20, 20), ("sans-serif", 16).into_font()))?;
        return Ok(Drawn::default());
    };
    let (w, h) = area.dim_in_pixel();
    let ratio = chart.ratio();
    let font = (chart.font_css_px(w as f64 / ratio, h as f64 / ratio) * ratio) as u32;
    let margin = (10.0 * ratio) as i32;
    let inner = titled(&area.margin(margin, margin, margin, margin), &chart.title, font + 2)?;
    let look = Look { font, ratio, x_area: font * 3, y_area: font * 5 };
    if chart.x_log {
        let x = |bold, light| Ticked { inner: LogCoord::from((x0..x1).log_scale()), bold, light };
        plot(area, &inner, chart, &look, x, (y0, y1))
    } else {
        let x = |bold, light| Ticked { inner: RangedCoordf64::from(x0..x1), bold, light };
        plot(area, &inner, chart, &look, x, (y0, y1))
    }
}

/// An axis (plotters' linear or log coordinate) with the ticks chosen here: `bold` labelled, `light`
/// as grid lines only.
struct Ticked<R> {
    inner: R,
    bold: Vec<f64>,
    light: Vec<f64>,
}

impl<R: Ranged<ValueType = f64>> Ranged for Ticked<R> {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.light.clone()
        } else {
            self.bold.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.inner.range()
    }

    fn axis_pixel_range(&self, limit: (i32, i32)) -> std::ops::Range<i32> {
        self.inner.axis_pixel_range(limit)
    }
}

/// Draw `title` centred at the top of `area`, in lines that fit its width (0.62 em per character, a
/// generous estimate for a sans-serif: a phone's canvas is narrower than a long title), and return
/// the area below it.
fn titled<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    size: u32,
) -> Result<DrawingArea<DB, Shift>, DrawingAreaErrorKind<DB::ErrorType>> {
    let (w, _) = area.dim_in_pixel();
    let max = ((w as f64 / (0.62 * size as f64)).floor() as usize).max(8);
    let mut lines: Vec<String> = Vec::new();
    for word in title.split_whitespace() {
        match lines.last_mut() {
            Some(line) if line.chars().count() + 1 + word.chars().count() <= max => {
                line.push(' ');
                line.push_str(word);
            }
            _ => lines.push(word.to_string()),
        }
    }
    if lines.is_empty() {
        return Ok(area.clone());
    }
    let pad = (size as i32 / 2).min(5);
    let line_h = (1.2 * size as f64).round() as i32;
    // At most a third of the area's height (at least one line): a tiny canvas keeps room for the
    // plot, and a title taller than its area would leave a negative height below it.
    let (_, h) = area.dim_in_pixel();
    let fit = (((h as i32 / 3 - 2 * pad) / line_h.max(1)).max(1)) as usize;
    if lines.len() > fit {
        lines.truncate(fit);
        if let Some(last) = lines.last_mut() {
            last.push('…');
        }
    }
    let style = ("sans-serif", size).into_font().color(&BLACK).pos(Pos::new(HPos::Center, VPos::Top));
    for (i, line) in lines.iter().enumerate() {
        area.draw(&Text::new(line.clone(), (w as i32 / 2, pad + i as i32 * line_h), style.clone()))?;
    }
    Ok(area.split_vertically((2 * pad + lines.len() as i32 * line_h).min(h as i32)).1)
}

impl LineChart {
    /// The text size (CSS px) on a chart of `width` × `height` CSS px. With the page's
    /// [`LineChart::text_px`]: that size, but at most a 28th of the width and a 16th of the height
    /// (never below 11 px for either), so that the tick labels and the y-axis title fit. Without it:
    /// a 50th of the width or a 24th of the height, 11 … 20 px. Text, then, scales with the chart
    /// and stays readable.
    pub fn font_css_px(&self, width: f64, height: f64) -> f64 {
        if self.text_px > 0.0 {
            self.text_px.min((width / 28.0).max(11.0)).min((height / 16.0).max(11.0))
        } else {
            (width / 50.0).min(height / 24.0).clamp(11.0, 20.0)
        }
    }

    /// Device pixels per CSS pixel, as drawn (0 means 1; kept to 0.5 … 4).
    pub fn ratio(&self) -> f64 {
        if self.pixel_ratio > 0.0 {
            self.pixel_ratio.clamp(0.5, 4.0)
        } else {
            1.0
        }
    }
}

/// Sizes shared by the parts of a chart, in device pixels.
struct Look {
    font: u32,
    ratio: f64,
    /// Height of the x-axis tick labels and title, width of the y-axis ones.
    x_area: u32,
    y_area: u32,
}

/// A box `[left, top, right, bottom]` in backend pixels.
type PxBox = [f64; 4];

/// Whether the segment p–q passes through the inside of box `b` (Liang–Barsky clipping).
fn segment_crosses(b: &PxBox, p: (f64, f64), q: (f64, f64)) -> bool {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (den, num) in [(-dx, p.0 - b[0]), (dx, b[2] - p.0), (-dy, p.1 - b[1]), (dy, b[3] - p.1)] {
        if den == 0.0 {
            if num < 0.0 {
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
    t0 <= t1
}

fn boxes_overlap(a: &PxBox, b: &PxBox) -> bool {
    a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
}

/// What a legend inside the plot must not cover: the curves as drawn (polylines in pixels), the dots
/// and the marker labels.
#[derive(Default)]
struct Obstacles {
    lines: Vec<Vec<(f64, f64)>>,
    dots: Vec<(f64, f64)>,
    dot_radius: f64,
    labels: Vec<PxBox>,
}

impl Obstacles {
    fn clear(&self, b: &PxBox) -> bool {
        let r = self.dot_radius;
        self.lines.iter().all(|l| !l.iter().any(|&(x, y)| x >= b[0] && x <= b[2] && y >= b[1] && y <= b[3]))
            && self.lines.iter().all(|l| !l.windows(2).any(|w| segment_crosses(b, w[0], w[1])))
            && self.dots.iter().all(|&(x, y)| !boxes_overlap(b, &[x - r, y - r, x + r, y + r]))
            && self.labels.iter().all(|l| !boxes_overlap(b, l))
    }
}

/// The runs of a series as drawn: a point with a non-finite value or one below `noise` (an empty
/// band's rounding noise, [`LineChart::noise_level`]) ends a run (a gap); where the curve falls below
/// `floor` (the bottom of the y range: a level more than `y_span` below the top) it leaves the plot
/// through the floor and comes back through it, instead of running along it. On a log x axis (`log`)
/// the crossing is interpolated in log x, as drawn.
fn runs(s: &Series, floor: f64, log: bool, noise: f64) -> Vec<Vec<(f64, f64)>> {
    let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    let mut prev: Option<(f64, f64)> = None;
    let end = |runs: &mut Vec<Vec<(f64, f64)>>| {
        if !runs.last().unwrap().is_empty() {
            runs.push(Vec::new());
        }
    };
    for (&x, &y) in s.x.iter().zip(&s.y) {
        if !(y.is_finite() && x.is_finite()) || (log && x <= 0.0) || y < noise {
            end(&mut runs);
            prev = None;
            continue;
        }
        if let Some((px, py)) = prev.filter(|&(_, py)| (py < floor) != (y < floor)) {
            let t = (floor - py) / (y - py);
            let xc = if log { (px.ln() + t * (x.ln() - px.ln())).exp() } else { px + t * (x - px) };
            runs.last_mut().unwrap().push((xc, floor));
        }
        if y >= floor {
            runs.last_mut().unwrap().push((x, y));
        } else {
            end(&mut runs);
        }
        prev = Some((x, y));
    }
    runs.retain(|r| !r.is_empty());
    runs
}

/// The points of a series that get a dot: finite, on the axis, not below the floor nor noise.
fn dot_points(s: &Series, floor: f64, log: bool, noise: f64) -> impl Iterator<Item = (f64, f64)> + '_ {
    s.x.iter()
        .zip(&s.y)
        .map(|(&x, &y)| (x, y))
        .filter(move |&(x, y)| x.is_finite() && y.is_finite() && y >= floor.max(noise) && (!log || x > 0.0))
}

/// The markers inside the x range `(xa, xb)` in order, each with its label's top-left corner in pixels
/// and the box the label takes, or `None` where the label would overlap the previous one. `to_px` maps
/// data to backend pixels; `y_top` is the top of the y range, where the labels hang.
fn marker_plan<'m>(
    chart: &'m LineChart,
    (xa, xb): (f64, f64),
    y_top: f64,
    font: u32,
    to_px: &dyn Fn(f64, f64) -> (i32, i32),
) -> Vec<(&'m Marker, Option<PxBox>)> {
    // Markers outside the x axis (v/L below the lowest band, a wheel mode above the top) would be
    // drawn over the axis labels: they are left out.
    let mut markers: Vec<&Marker> = chart.markers.iter().filter(|m| m.x >= xa && m.x <= xb).collect();
    markers.sort_by(|a, b| a.x.total_cmp(&b.x));
    let size = font.saturating_sub(2) as f64;
    let mut label_end: Option<i32> = None;
    markers
        .into_iter()
        .map(|m| {
            // Skip a label that would overlap the previous one (text width estimated at 0.55 em per
            // character).
            let (px, py) = to_px(m.x, y_top);
            if label_end.is_some_and(|end| px < end) {
                return (m, None);
            }
            let chars = m.label.chars().count() as f64;
            label_end = Some(px + (chars * 0.55 * font as f64) as i32 + font as i32 / 2);
            // The box, wide enough for any sans-serif (0.62 em per character).
            (m, Some([px as f64, py as f64, px as f64 + 0.62 * size * chars, py as f64 + size]))
        })
        .collect()
}

/// The legend's entries and their sizes, in device pixels.
struct LegendBox {
    /// What each entry shows: name and line style (no data).
    entries: Vec<Series>,
    font: u32,
    pad: i32,
    row: i32,
    swatch: i32,
    gap: i32,
    /// Width of one entry (swatch, gap and the longest name).
    entry: i32,
    col_gap: i32,
}

/// The legend entry standing for the faint dashed curves of an earlier run named "… (`label`)"
/// ([`crate::charts::with_reference`]): "previous run (dashed)", "baseline (dashed)".
pub fn reference_entry(label: &str) -> String {
    if label == crate::charts::DEFAULT_REFERENCE_LABEL {
        format!("{label} run (dashed)")
    } else {
        format!("{label} (dashed)")
    }
}

/// The label of a reference curve: `X` of a faint series named "BASE (X)" where BASE is a shown
/// curve of the chart in the same colour (the run's own curve that it repeats), else `None`.
pub fn reference_label<'a>(s: &'a Series, shown: &[&Series]) -> Option<&'a str> {
    if !s.faint {
        return None;
    }
    let (base, rest) = s.name.rsplit_once(" (")?;
    let label = rest.strip_suffix(')')?;
    shown.iter().any(|o| !o.faint && o.name == base && o.colour == s.colour).then_some(label)
}

std::thread_local! {
    /// Text widths the backend measured, by text and font size (px). On the page a text is measured
    /// by a canvas made for it each time (plotters' web font code), about 0.5 ms, and a chart's
    /// legend names come back run after run.
    static MEASURED: std::cell::RefCell<std::collections::HashMap<(String, u32), i32>> = Default::default();
}

/// The backend's width of `text` in `style` (of `font` px), 0 if it cannot tell; measured once per
/// text and size (the font family is always sans-serif).
fn measured_width<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, text: &str, style: &TextStyle, font: u32) -> i32 {
    let key = (text.to_string(), font);
    if let Some(w) = MEASURED.with(|m| m.borrow().get(&key).copied()) {
        return w;
    }
    let w = area.estimate_text_size(text, style).map_or(0, |(w, _)| w as i32);
    MEASURED.with(|m| {
        let mut m = m.borrow_mut();
        if m.len() >= 1024 {
            m.clear(); // a bound on memory, far above the names of the page's charts
        }
        m.insert(key, w);
    });
    w
}

impl LegendBox {
    /// The entries of `chart`: every named series with something to draw, except that the faint
    /// curves of an earlier run (named "… (label)" after a curve of the chart in the same colour,
    /// as [`crate::charts::with_reference`] names them) share one entry, [`reference_entry`].
    fn new<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, chart: &LineChart, look: &Look) -> Self {
        let (floor, noise) = (f64::NEG_INFINITY, chart.noise_level());
        let shown: Vec<&Series> = chart
            .series
            .iter()
            .filter(|s| !s.name.is_empty())
            .filter(|s| !runs(s, floor, chart.x_log, noise).is_empty())
            .collect();
        let mut entries: Vec<Series> = Vec::new();
        let mut references: Vec<String> = Vec::new();
        for s in &shown {
            match reference_label(s, &shown) {
                Some(label) if !references.iter().any(|r| r == label) => references.push(label.to_string()),
                Some(_) => {}
                None => entries.push(s.clone_style()),
            }
        }
        for label in references {
            entries.push(Series {
                name: reference_entry(&label),
                colour: 6,
                faint: true,
                dash: true,
                ..Series::default()
            });
        }
        let font = look.font;
        let style: TextStyle = ("sans-serif", font).into();
        // The backend's estimate (a canvas measures the text; SVG guesses) or 0.55 em per character,
        // whichever is wider: SVG is read with fonts the chart does not know.
        let text_w = entries
            .iter()
            .map(|s| {
                let est = measured_width(area, &s.name, &style, font);
                est.max((0.55 * font as f64 * s.name.chars().count() as f64).ceil() as i32)
            })
            .max()
            .unwrap_or(0);
        let f = font as f64;
        let (dash, gap) = dashes(font);
        let swatch = ((20.0 * look.ratio).round() as i32).max(2 * (dash + gap) as i32);
        let gap = (0.5 * f).round() as i32;
        LegendBox {
            entries,
            font,
            pad: (0.5 * f).round() as i32,
            row: (1.35 * f).round() as i32,
            swatch,
            gap,
            entry: swatch + gap + text_w,
            col_gap: f as i32,
        }
    }

    /// Width and height of the box with `cols` columns.
    fn size(&self, cols: usize) -> (i32, i32) {
        let cols = cols.clamp(1, self.entries.len().max(1));
        let rows = self.entries.len().div_ceil(cols) as i32;
        (2 * self.pad + cols as i32 * self.entry + (cols as i32 - 1) * self.col_gap, 2 * self.pad + rows * self.row)
    }

    /// The most columns (up to one per entry) whose box fits `width`, at least one; rows balanced.
    fn columns_for(&self, width: i32) -> usize {
        let n = self.entries.len().max(1);
        let fit = ((width - 2 * self.pad + self.col_gap) / (self.entry + self.col_gap)).max(1) as usize;
        let rows = n.div_ceil(fit.min(n));
        n.div_ceil(rows)
    }

    /// Draw the box with its top-left corner at `(left, top)` (pixels relative to `area`), `cols`
    /// columns, on a background that lets the grid show through faintly.
    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        (left, top): (i32, i32),
        cols: usize,
        ratio: f64,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let (w, h) = self.size(cols);
        let cols = cols.clamp(1, self.entries.len().max(1));
        area.draw(&Rectangle::new([(left, top), (left + w, top + h)], WHITE.mix(0.7).filled()))?;
        area.draw(&Rectangle::new([(left, top), (left + w, top + h)], RGBColor(180, 180, 180).stroke_width(1)))?;
        let (dash, gap) = dashes(self.font);
        let dot = dot_radius(self.font);
        let text = ("sans-serif", self.font).into_font().color(&BLACK).pos(Pos::new(HPos::Left, VPos::Center));
        for (i, s) in self.entries.iter().enumerate() {
            let (col, row) = ((i % cols) as i32, (i / cols) as i32);
            let x = left + self.pad + col * (self.entry + self.col_gap);
            let y = top + self.pad + row * self.row + self.row / 2;
            let style = series_style(s, ratio);
            let line = vec![(x, y), (x + self.swatch, y)];
            if s.dash {
                area.draw(&DashedPathElement::new(line, dash, gap, style))?;
            } else {
                area.draw(&PathElement::new(line, style))?;
            }
            if s.points {
                area.draw(&Circle::new((x + self.swatch / 2, y), dot, style.filled()))?;
            }
            area.draw(&Text::new(s.name.clone(), (x + self.swatch + self.gap, y), text.clone()))?;
        }
        Ok(())
    }
}

/// Dash and gap lengths: they scale with the text (device pixels).
fn dashes(font: u32) -> (u32, u32) {
    (((font as f64) * 0.5).round().max(1.0) as u32, ((font as f64) * 0.3).round().max(1.0) as u32)
}

fn dot_radius(font: u32) -> u32 {
    ((font as f64) / 4.0).round().max(2.0) as u32
}

fn series_style(s: &Series, ratio: f64) -> ShapeStyle {
    let base = PALETTE[s.colour % PALETTE.len()];
    // A faint dashed curve (an earlier run) keeps more of its colour and the full width, so that it
    // still shows on a projector; a faint solid one is pale and thin.
    let (alpha, width) = match (s.faint, s.dash) {
        (true, true) => (0.6, 2.0),
        (true, false) => (0.35, 1.0),
        (false, _) => (1.0, 2.0),
    };
    base.mix(alpha).stroke_width((width * ratio).round() as u32)
}

/// Where the legend went.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Placed {
    /// Inside the plot, top-left corner in backend pixels.
    Inside(i32, i32),
    /// Below the x-axis title, this many columns.
    Below(usize),
    Right,
    None,
}

/// The inside position of an explicit corner, or for [`Legend::Auto`] the first of the corners, then
/// of the places along the top and bottom edges and then the sides, whose box (a little larger)
/// covers no obstacle; `None` if none is clear.
fn inside_place(
    legend: Legend,
    plot: PxBox,
    (w, h): (i32, i32),
    font: u32,
    obstacles: &Obstacles,
) -> Option<(i32, i32)> {
    let inset = (0.4 * font as f64).round();
    let (w, h) = (w as f64, h as f64);
    let (l, t, r, b) = (plot[0] + inset, plot[1] + inset, plot[2] - inset - w, plot[3] - inset - h);
    let corner = |x: f64, y: f64| Some((x.round() as i32, y.round() as i32));
    match legend {
        Legend::UpperRight => return corner(r, t),
        Legend::UpperLeft => return corner(l, t),
        Legend::LowerRight => return corner(r, b),
        Legend::LowerLeft => return corner(l, b),
        Legend::Auto => {}
        Legend::Below | Legend::Right => return None,
    }
    if r < l || b < t {
        return None;
    }
    let mut places = vec![(r, t), (l, t), (r, b), (l, b)];
    let step = (font as f64).max(4.0);
    let along = |from: f64, to: f64| {
        let n = ((to - from) / step).floor().max(0.0) as usize;
        (0..=n).map(move |i| from + (to - from) * i as f64 / n.max(1) as f64)
    };
    for y in [t, b] {
        places.extend(along(l, r).map(|x| (x, y)));
    }
    for x in [r, l] {
        places.extend(along(t, b).map(|y| (x, y)));
    }
    let clearance = (0.25 * font as f64).max(2.0);
    places
        .into_iter()
        .find(|&(x, y)| obstacles.clear(&[x - clearance, y - clearance, x + w + clearance, y + h + clearance]))
        .and_then(|(x, y)| corner(x, y))
}

/// Tick values 1, 2 and 5 times a power of ten (or only 1, or every value 1 … 9 times one) from `lo` to
/// `hi`, the densest set whose labels (`label`) do not collide at `width` pixels for a log axis; and
/// the grid lines between them. The 1 … 9 set only where 1-2-5 gives fewer than three labels.
fn log_ticks(lo: f64, hi: f64, width: f64, font: u32, label: &dyn Fn(f64) -> String) -> (Vec<f64>, Vec<f64>) {
    let in_range = |v: &f64| *v >= lo * (1.0 - 1e-9) && *v <= hi * (1.0 + 1e-9);
    let decades = (lo.log10().floor() as i32 - 1)..=(hi.log10().ceil() as i32);
    let set = |mantissas: &[f64]| -> Vec<f64> {
        decades.clone().flat_map(|e| mantissas.iter().map(move |m| m * 10f64.powi(e))).filter(in_range).collect()
    };
    let px = |v: f64| width * (v / lo).ln() / (hi / lo).ln();
    let label_w = |v: f64| 0.6 * font as f64 * label(v).chars().count() as f64;
    let fits = |t: &[f64]| {
        t.windows(2).all(|p| px(p[1]) - px(p[0]) >= (label_w(p[0]) + label_w(p[1])) / 2.0 + 0.5 * font as f64)
    };
    let all = set(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
    let one_two_five = set(&[1.0, 2.0, 5.0]);
    let bold = if one_two_five.len() < 3 && fits(&all) {
        all.clone()
    } else if fits(&one_two_five) {
        one_two_five
    } else {
        let decades = set(&[1.0]);
        let mut every = 1;
        while every < decades.len() && !fits(&decades.iter().copied().step_by(every).collect::<Vec<_>>()) {
            every += 1;
        }
        decades.into_iter().step_by(every).collect()
    };
    (bold, all)
}

/// Ticks of a linear axis from `lo` to `hi`: a 1-2-5 step giving at most `max` labels, the ticks its
/// multiples (a tick within 1e-9 of the span of 0 is 0), and the grid lines between them; the step too.
fn linear_ticks(lo: f64, hi: f64, max: usize) -> (Vec<f64>, Vec<f64>, f64) {
    // No axis needs more than 100 labels; a larger count can only come from a degenerate area, and
    // would make ~10⁸ grid lines.
    let max = max.clamp(1, 100);
    let span = hi - lo;
    if span.is_nan() || span <= 0.0 || !span.is_finite() {
        return (vec![lo], vec![], 1.0);
    }
    let raw = span / max.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * mag).find(|s| *s >= raw * (1.0 - 1e-9)).unwrap_or(10.0 * mag);
    let multiples = |step: f64| {
        let (a, b) = ((lo / step - 1e-9).ceil() as i64, (hi / step + 1e-9).floor() as i64);
        (a..=b)
            .map(move |k| k as f64 * step)
            .map(move |v| if v.abs() < 1e-9 * span { 0.0 } else { v })
            .collect::<Vec<_>>()
    };
    let sub = if (step / mag - 2.0).abs() < 1e-9 { 4.0 } else { 5.0 };
    (multiples(step), multiples(step / sub), step)
}

/// A tick label of a linear axis with step `step`: as many decimals as the step needs, 0 as "0".
fn linear_label(v: f64, step: f64) -> String {
    let v = if v.abs() < 1e-9 * step { 0.0 } else { v };
    if v == 0.0 {
        // (and never "-0")
        return format!("{:.*}", linear_decimals(step), 0.0);
    }
    if v.abs() >= 1e6 || step < 1e-4 {
        return compact(v);
    }
    format!("{v:.*}", linear_decimals(step))
}

/// The decimals a 1-2-5 step needs (0.2: 1, 0.05: 2, 10: 0).
fn linear_decimals(step: f64) -> usize {
    if step < 1e-4 {
        0
    } else {
        (-step.log10() - 1e-9).ceil().max(0.0) as usize
    }
}

/// A tick label of a log axis: k for thousands (1k, 2k, 5k).
fn log_label(x: f64) -> String {
    if (1000.0..1e6).contains(&x) {
        format!("{}k", compact(x / 1000.0))
    } else {
        compact(x)
    }
}

fn plot<DB, X, F>(
    root: &DrawingArea<DB, Shift>,
    inner: &DrawingArea<DB, Shift>,
    chart: &LineChart,
    look: &Look,
    x_spec: F,
    (y0, y1): (f64, f64),
) -> Result<Drawn, DrawingAreaErrorKind<DB::ErrorType>>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    F: Fn(Vec<f64>, Vec<f64>) -> Ticked<X>,
{
    let font = look.font;
    let y_spec = |bold: Vec<f64>, light: Vec<f64>| Ticked { inner: RangedCoordf64::from(y0..y1), bold, light };
    let build = |on: &DrawingArea<DB, Shift>, xb: Vec<f64>, xl: Vec<f64>, yb: Vec<f64>, yl: Vec<f64>| {
        ChartBuilder::on(on)
            .x_label_area_size(look.x_area)
            .y_label_area_size(look.y_area)
            .build_cartesian_2d(x_spec(xb, xl), y_spec(yb, yl))
    };
    let legend = LegendBox::new(root, chart, look);
    let size1 = legend.size(1);
    // Where the legend goes: first try inside, on the plot of the whole area.
    let mut placed = Placed::None;
    if !legend.entries.is_empty() {
        let trial = build(inner, vec![], vec![], vec![], vec![])?;
        let plot = pixel_box(trial.plotting_area()).map(f64::from);
        let to_px = |x: f64, y: f64| trial.backend_coord(&(x, y));
        let (xa, xb) = (trial.x_range().start, trial.x_range().end);
        let mut obstacles = Obstacles { dot_radius: dot_radius(font) as f64, ..Obstacles::default() };
        let noise = chart.noise_level();
        let px = |(x, y): (f64, f64)| {
            let (x, y) = to_px(x, y);
            (x as f64, y as f64)
        };
        for s in &chart.series {
            for run in runs(s, y0, chart.x_log, noise) {
                obstacles.lines.push(run.into_iter().map(px).collect());
            }
            if s.points {
                obstacles.dots.extend(dot_points(s, y0, chart.x_log, noise).map(px));
            }
        }
        obstacles.labels = marker_plan(chart, (xa, xb), y1, font, &to_px).into_iter().filter_map(|(_, b)| b).collect();
        if let Some((x, y)) = inside_place(chart.legend, plot, size1, font, &obstacles) {
            placed = Placed::Inside(x, y);
        } else {
            // Outside: below the x-axis title in as many columns as fit, or right of the plot in one,
            // whichever takes the smaller part of the plot's height or width.
            let (iw, ih) = inner.dim_in_pixel();
            let (iw, ih) = (iw as i32, ih as i32);
            let cols = legend.columns_for(iw);
            let below = legend.size(cols).1 + legend.pad;
            let right = size1.0 + font as i32;
            let plot_h = ih - look.x_area as i32;
            let plot_w = iw - look.y_area as i32;
            let below_cost = below as f64 / plot_h as f64;
            let right_cost = if size1.1 <= ih { right as f64 / plot_w as f64 } else { f64::INFINITY };
            let min_plot = 3 * font as i32;
            placed = match chart.legend {
                Legend::Right if plot_w - right >= min_plot => Placed::Right,
                Legend::Below if plot_h - below >= min_plot => Placed::Below(cols),
                Legend::Auto if right_cost < below_cost && plot_w - right >= min_plot => Placed::Right,
                Legend::Auto if plot_h - below >= min_plot => Placed::Below(cols),
                _ => inside_place(Legend::UpperRight, plot, size1, font, &obstacles)
                    .map_or(Placed::None, |(x, y)| Placed::Inside(x, y)),
            };
        }
    }
    // The area of the axes and plot, less the legend's outside.
    let (iw, ih) = inner.dim_in_pixel();
    let area = match placed {
        Placed::Below(cols) => inner.split_vertically(ih as i32 - legend.size(cols).1 - legend.pad).0,
        Placed::Right => inner.split_horizontally(iw as i32 - size1.0 - font as i32).0,
        _ => inner.clone(),
    };
    let (aw, ah) = area.dim_in_pixel();
    let (plot_w, plot_h) = ((aw as f64 - look.y_area as f64).max(1.0), (ah as f64 - look.x_area as f64).max(1.0));
    let log = chart.x_log;
    let (x0, x1) = {
        let r = x_spec(vec![], vec![]).range();
        (r.start, r.end)
    };
    let (xb, xl, x_step) = if log {
        let (b, l) = log_ticks(x0, x1, plot_w, font, &log_label);
        (b, l, 0.0)
    } else {
        let widest = [x0, x1].iter().map(|v| compact(*v).chars().count()).max().unwrap_or(1) as f64;
        linear_ticks(x0, x1, (plot_w / (0.6 * font as f64 * widest + 2.0 * font as f64)).floor().max(2.0) as usize)
    };
    let (yb, yl, y_step) = linear_ticks(y0, y1, (plot_h / (2.5 * font as f64)).floor().max(2.0) as usize);
    let mut ctx = build(&area, xb, xl, yb, yl)?;
    body(&mut ctx, chart, look, (y0, y1), x_step, y_step)?;
    let base = root.get_base_pixel();
    let plot = pixel_box(ctx.plotting_area());
    let rel = |(x, y): (i32, i32)| (x - base.0, y - base.1);
    let (at, cols) = match placed {
        Placed::Inside(x, y) => (Some((x, y)), 1),
        Placed::Below(cols) => {
            // Under the plot, centred on it where the box fits, else from the area's left edge.
            let (w, _) = legend.size(cols);
            let (ax, ay) = area.get_base_pixel();
            let left = ((plot[0] + plot[2]) / 2 - w / 2).min(ax + iw as i32 - w).max(ax);
            (Some((left, ay + ah as i32 + legend.pad)), cols)
        }
        Placed::Right => (Some((plot[2] + font as i32, plot[1])), 1),
        Placed::None => (None, 1),
    };
    let legend_px = match at {
        Some((x, y)) => {
            legend.draw(root, rel((x, y)), cols, look.ratio)?;
            let (w, h) = legend.size(cols);
            Some([x, y, x + w, y + h])
        }
        None => None,
    };
    Ok(Drawn { plot_px: plot, legend_px })
}

fn pixel_box<DB: DrawingBackend, C: plotters::coord::CoordTranslate>(a: &DrawingArea<DB, C>) -> [i32; 4] {
    let (x, y) = a.get_pixel_range();
    [x.start, y.start, x.end, y.end]
}

/// The font size and text of the y-axis title, which plotters centres on the plot's height
/// `plot_y` (pixels from the canvas' top): at `font` if it fits between the canvas' top and the
/// x-axis title `x_area` below the plot (0.62 em a character, generously), else smaller, down to
/// 0.7 of `font`, and then cut with "…" (a short plot under a legend placed below it).
fn y_title_fit(title: &str, font: u32, plot_y: (i32, i32), x_area: i32) -> (u32, String) {
    let mid = 0.5 * f64::from(plot_y.0 + plot_y.1);
    let room = 2.0 * mid.min(f64::from(plot_y.1 + x_area) - mid) - 4.0;
    let chars = title.chars().count().max(1) as f64;
    let wanted = room / (0.62 * chars);
    let smallest = (0.7 * f64::from(font)).ceil();
    if wanted >= f64::from(font) {
        return (font, title.to_string());
    }
    if wanted >= smallest {
        return (wanted.floor() as u32, title.to_string());
    }
    let keep = ((room / (0.62 * smallest)).floor() as usize).saturating_sub(1).max(1);
    (smallest as u32, format!("{}…", title.chars().take(keep).collect::<String>().trim_end()))
}

fn body<'a, DB: DrawingBackend + 'a, X, Y>(
    ctx: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    chart: &LineChart,
    look: &Look,
    (y0, y1): (f64, f64),
    x_step: f64,
    y_step: f64,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    X: Ranged<ValueType = f64> + plotters::coord::ranged1d::ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + plotters::coord::ranged1d::ValueFormatter<f64>,
{
    let (font, ratio) = (look.font, look.ratio);
    let log = chart.x_log;
    let x_fmt = move |x: &f64| if log { log_label(*x) } else { linear_label(*x, x_step) };
    let y_fmt = move |y: &f64| linear_label(*y, y_step);
    let (desc_font, y_desc) = {
        let (_, ys) = ctx.plotting_area().get_pixel_range();
        y_title_fit(&chart.y_label, font, (ys.start, ys.end), look.x_area as i32)
    };
    ctx.configure_mesh()
        .x_desc(chart.x_label.as_str())
        .y_desc(y_desc.as_str())
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .label_style(("sans-serif", font))
        .axis_desc_style(("sans-serif", desc_font))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    let (xa, xb) = (ctx.x_range().start, ctx.x_range().end);
    let plan = {
        let to_px = |x: f64, y: f64| ctx.backend_coord(&(x, y));
        marker_plan(chart, (xa, xb), y1, font, &to_px).into_iter().map(|(m, b)| (m, b.is_some())).collect::<Vec<_>>()
    };
    for (m, labelled) in plan {
        let style = RGBColor(120, 120, 120).stroke_width(1);
        ctx.draw_series(std::iter::once(PathElement::new(vec![(m.x, y0), (m.x, y1)], style)))?;
        if labelled {
            ctx.draw_series(std::iter::once(Text::new(
                m.label.clone(),
                (m.x, y1),
                ("sans-serif", font.saturating_sub(2)).into_font().color(&RGBColor(90, 90, 90)),
            )))?;
        }
    }
    let (dash, gap) = dashes(font);
    let dot = dot_radius(font);
    let noise = chart.noise_level();
    for s in &chart.series {
        let style = series_style(s, ratio);
        for run in runs(s, y0, log, noise) {
            if s.dash {
                ctx.draw_series(DashedLineSeries::new(run.iter().copied(), dash, gap, style))?;
            } else {
                ctx.draw_series(LineSeries::new(run.iter().copied(), style))?;
            }
        }
        if s.points {
            ctx.draw_series(dot_points(s, y0, log, noise).map(|p| Circle::new(p, dot, style.filled())))?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The y-axis title keeps its size where it fits, shrinks to 0.7 of it, then is cut with "…";
    /// whatever it returns fits the room (0.62 em a character).
    #[test]
    fn y_title_fits_the_height_it_has() {
        let title = "Sound power level, 1/3 octave (dB re 1 pW)"; // 42 characters
        assert_eq!(y_title_fit(title, 15, (20, 420), 45), (15, title.to_string()));
        let (f, t) = y_title_fit(title, 15, (20, 300), 45);
        assert!((11..15).contains(&f) && t == title, "{f} {t}");
        let (f, t) = y_title_fit(title, 15, (20, 120), 45);
        assert_eq!(f, 11);
        assert!(t.ends_with('…') && t.chars().count() < title.chars().count(), "{t}");
        for (top, bottom) in [(20, 420), (20, 260), (20, 120), (5, 30)] {
            let (f, t) = y_title_fit(title, 15, (top, bottom), 45);
            let mid = 0.5 * f64::from(top + bottom);
            let half = 0.5 * 0.62 * f64::from(f) * t.chars().count() as f64;
            assert!(mid - half >= 0.0 || t.chars().count() <= 2, "{top}..{bottom}: {f} px {t}");
        }
    }
    use serde_json::json;

    /// A chart as the page builds one (www/fig7.js, www/sweep.js): gaps as null, dashes, dots.
    fn page_chart() -> serde_json::Value {
        json!({
            "title": "Contact force",
            "x_label": "Frequency (Hz)",
            "y_label": "Force level (dB re 1 N)",
            "x_log": true,
            "y_span": 90,
            "legend": "lower_left",
            "series": [
                {"name": "time domain", "x": [50, 63, 80, 100], "y": [60, null, 62, 61], "colour": 1},
                {"name": "frequency domain", "x": [50, 63, 80, 100], "y": [55, 56, 57, 58], "colour": 1, "dash": true},
            ],
            "markers": [{"x": 46.3, "label": "v/L 46 Hz"}, {"x": 70, "label": "inside"}],
        })
    }

    fn svg(chart: &LineChart) -> String {
        crate::charts::to_svg(chart, 640, 400).unwrap()
    }

    fn count(svg: &str, what: &str) -> usize {
        svg.matches(what).count()
    }

    #[test]
    fn a_chart_from_json_reads_gaps_dashes_and_dots() {
        let c = LineChart::from_json(&page_chart()).unwrap();
        assert!(c.series[0].y[1].is_nan(), "null is a gap");
        assert_eq!((c.series[0].dash, c.series[1].dash, c.series[1].points), (false, true, false));
        assert_eq!((c.legend, c.y_span, c.pixel_ratio), (Legend::LowerLeft, Some(90.0), 0.0));
        // The same chart with the dashed series solid: same data, one polyline per solid run.
        let mut solid = c.clone();
        solid.series[1].dash = false;
        let (dashed, plain) = (svg(&c), svg(&solid));
        assert!(
            count(&dashed, "<polyline") >= count(&plain, "<polyline") + 10,
            "dashes are drawn as many short strokes: {} against {}",
            count(&dashed, "<polyline"),
            count(&plain, "<polyline")
        );
    }

    #[test]
    fn dots_mark_every_finite_point_and_the_legend() {
        let mut c = LineChart::from_json(&page_chart()).unwrap();
        assert_eq!(count(&svg(&c), "<circle"), 0);
        c.series[0].points = true;
        let with_dots = svg(&c);
        // Three finite points (one is a gap) and one in the legend, in the series' vermillion.
        assert_eq!(count(&with_dots, "<circle"), 4, "{with_dots}");
        assert_eq!(count(&with_dots, "fill=\"#D55E00\""), 4);
        c.series[1].points = true;
        assert_eq!(count(&svg(&c), "<circle"), 9, "dashed and dotted");
    }

    #[test]
    fn markers_outside_the_x_axis_are_left_out() {
        let c = LineChart::from_json(&page_chart()).unwrap();
        let s = svg(&c);
        assert_eq!(count(&s, ">inside<") + count(&s, ">\ninside"), 1, "the marker at 70 Hz is drawn");
        assert!(!s.contains("v/L 46 Hz"), "the marker at 46 Hz lies left of the 50 Hz axis");
    }

    #[test]
    fn a_chart_from_json_is_refused_naming_the_key() {
        let refused = |edit: &dyn Fn(&mut serde_json::Value), want: &str| {
            let mut v = page_chart();
            edit(&mut v);
            let e = LineChart::from_json(&v).unwrap_err();
            assert!(e.starts_with(want), "{want}: {e}");
        };
        refused(&|v| v["series"][1]["colour"] = json!(8), "chart: series[1].colour = 8 is not a palette index (0 … 7)");
        refused(&|v| v["series"][1]["colour"] = json!(-1), "chart: series[1].colour: invalid value: integer `-1`");
        refused(&|v| v["series"][0]["y"] = json!([1, 2]), "chart: series[0].y has 2 values but series[0].x has 4");
        refused(&|v| v["series"][0]["x"][2] = json!(null), "chart: series[0].x[2]: invalid type: null");
        refused(
            &|v| v["series"][0]["dashed"] = json!(true),
            "chart: series[0].dashed: unknown field `dashed`, expected one of",
        );
        refused(&|v| v["series"][0]["points"] = json!("yes"), "chart: series[0].points: invalid type: string");
        refused(&|v| v["markers"][0]["x"] = json!("46"), "chart: markers[0].x: invalid type: string");
        refused(&|v| v["legend"] = json!("middle"), "chart: legend: unknown variant `middle`");
        refused(&|v| v["y_span"] = json!(0), "chart: y_span = 0 must be above 0");
        refused(&|v| v["pixel_ratio"] = json!(100), "chart: pixel_ratio = 100 must be from 0.1 to 16");
        refused(&|v| v["pixel_ratio"] = json!(-1), "chart: pixel_ratio = -1 must be from 0.1 to 16");
        refused(
            &|v| *v = json!([1, 2]),
            "chart: expected an object {title, x_label, y_label, x_log, series, …}, got an array",
        );
        refused(&|v| v.as_object_mut().unwrap().remove("series").map(|_| ()).unwrap(), "chart: missing field `series`");
        // Several problems: the first three, and how many more.
        refused(
            &|v| {
                for i in 0..2 {
                    v["series"][i]["colour"] = json!(9);
                    v["series"][i]["y"] = json!([]);
                }
            },
            "chart: series[0].y has 0 values but series[0].x has 4; series[0].colour = 9 is not a palette index \
             (0 … 7); series[1].y has 0 values but series[1].x has 4 (and 1 more)",
        );
        let mut ok = page_chart();
        ok["pixel_ratio"] = json!(2);
        assert_eq!(LineChart::from_json(&ok).unwrap().pixel_ratio, 2.0);
    }

    /// The chart drawn to SVG at `w` × `h`, with the plotting area `draw` returns and the legend's box.
    fn drawn(chart: &LineChart, w: u32, h: u32) -> (String, [i32; 4], Option<[i32; 4]>) {
        let mut out = String::new();
        let plot = {
            let root = SVGBackend::with_string(&mut out, (w, h)).into_drawing_area();
            let plot = draw(&root, chart).unwrap();
            root.present().unwrap();
            plot
        };
        // The legend's border: a `<rect … stroke="#B4B4B4"/>`.
        let legend = out.split("<rect").skip(1).find(|r| r.contains("stroke=\"#B4B4B4\"")).map(|r| {
            let n = |k: &str| -> i32 {
                let a = r.find(&format!(" {k}=\"")).unwrap() + k.len() + 3;
                r[a..a + r[a..].find('"').unwrap()].parse().unwrap()
            };
            [n("x"), n("y"), n("x") + n("width"), n("y") + n("height")]
        });
        // The box `draw` reports is the one it drew.
        assert_eq!(plot.legend_px, legend, "the reported legend box");
        (out, plot.plot_px, legend)
    }

    /// Two curves along the bottom of a log axis 20 … 5000 Hz, with a marker.
    fn low_curves(n: usize) -> LineChart {
        let x: Vec<f64> = (0..=40).map(|i| 20.0 * 250f64.powf(i as f64 / 40.0)).collect();
        LineChart {
            title: "t".into(),
            x_label: "Frequency (Hz)".into(),
            y_label: "Level (dB)".into(),
            x_log: true,
            series: (0..n)
                .map(|k| Series::new(format!("curve {k}"), x.clone(), x.iter().map(|_| k as f64).collect(), k % 8))
                .collect(),
            markers: vec![Marker { x: 1000.0, label: "f_pp 1000 Hz".into() }],
            ..LineChart::default()
        }
    }

    #[test]
    fn an_automatic_legend_goes_where_it_covers_nothing() {
        // Curves low in the plot, a peak at 5 kHz: the upper right is taken, the upper left is free.
        let mut c = low_curves(2);
        c.series[0].y[40] = 100.0;
        c.series[0].y[39] = 100.0;
        c.y_span = None;
        assert_eq!(c.legend, Legend::Auto, "the default");
        let (_, plot, legend) = drawn(&c, 640, 400);
        let b = legend.expect("a legend");
        assert!(b[0] >= plot[0] && b[2] <= (plot[0] + plot[2]) / 2, "in the left half of the plot: {b:?} in {plot:?}");
        assert!(b[1] >= plot[1] && b[3] <= (plot[1] + plot[3]) / 2, "in the upper half: {b:?} in {plot:?}");
        // Given explicitly, the lower left is kept, though it covers the curves.
        c.legend = Legend::LowerLeft;
        let (_, plot, legend) = drawn(&c, 640, 400);
        let b = legend.unwrap();
        assert!(b[0] >= plot[0] && b[2] <= plot[2] && b[3] <= plot[3] && b[3] > (plot[1] + plot[3]) / 2, "{b:?}");
    }

    #[test]
    fn a_legend_with_no_room_inside_goes_below_or_right_and_the_plot_shrinks() {
        // A zigzag over the whole plot leaves no room inside.
        let x: Vec<f64> = (0..200).map(|i| i as f64).collect();
        let zigzag: Vec<f64> = x.iter().map(|i| if (*i as i64) % 2 == 0 { 0.0 } else { 1.0 }).collect();
        let mut c = LineChart {
            title: "t".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            series: vec![Series::new("zigzag", x.clone(), zigzag, 0), Series::new("flat", x, vec![0.5; 200], 1)],
            ..LineChart::default()
        };
        let none = |c: &LineChart| {
            let mut c = c.clone();
            c.series.iter_mut().for_each(|s| s.name.clear());
            let (_, plot, legend) = drawn(&c, 640, 400);
            assert!(legend.is_none(), "no names, no legend");
            plot
        };
        let full = none(&c);
        for (place, w, h) in [(Legend::Auto, 640, 400), (Legend::Below, 640, 400), (Legend::Right, 640, 400)] {
            c.legend = place;
            let (_, plot, legend) = drawn(&c, w, h);
            let b = legend.unwrap();
            let outside = b[1] >= plot[3] || b[0] >= plot[2];
            assert!(outside, "{place:?}: the legend {b:?} outside the plot {plot:?}");
            assert!(b[2] <= w as i32 && b[3] <= h as i32, "{place:?}: on the canvas: {b:?}");
            match place {
                Legend::Below => {
                    assert!(b[1] >= plot[3] + 20 && plot[3] < full[3] && plot[2] == full[2], "{b:?} {plot:?}")
                }
                Legend::Right => assert!(b[0] > plot[2] && plot[2] < full[2] && plot[3] == full[3], "{b:?} {plot:?}"),
                _ => assert!(plot[3] < full[3] || plot[2] < full[2]),
            }
        }
        // On a wide, low canvas the legend goes right, on a narrow, high one below.
        c.legend = Legend::Auto;
        let (_, plot, b) = drawn(&c, 900, 300);
        assert!(b.unwrap()[0] > plot[2], "wide: right of the plot");
        let (_, plot, b) = drawn(&c, 360, 500);
        assert!(b.unwrap()[1] > plot[3], "narrow: below the plot");
    }

    #[test]
    fn legend_places_read_from_json() {
        for (text, want) in [
            ("auto", Legend::Auto),
            ("upper_right", Legend::UpperRight),
            ("lower_left", Legend::LowerLeft),
            ("below", Legend::Below),
            ("right", Legend::Right),
        ] {
            let mut v = page_chart();
            v["legend"] = json!(text);
            assert_eq!(LineChart::from_json(&v).unwrap().legend, want);
        }
        let mut v = page_chart();
        v.as_object_mut().unwrap().remove("legend");
        assert_eq!(LineChart::from_json(&v).unwrap().legend, Legend::Auto, "automatic unless given");
    }

    #[test]
    fn a_log_axis_20_to_5000_hz_is_labelled_1_2_5() {
        let labels = |lo: f64, hi: f64, width: f64| -> Vec<String> {
            log_ticks(lo, hi, width, 11, &log_label).0.into_iter().map(log_label).collect()
        };
        let want = ["20", "50", "100", "200", "500", "1k", "2k", "5k"];
        // At a phone's plot width (about 280 px at 11 px text) and a projector's.
        assert_eq!(labels(20.0, 5000.0, 280.0), want);
        assert_eq!(labels(20.0, 5000.0, 800.0), want);
        assert_eq!(labels(25.0, 5000.0, 800.0)[0], "50", "no tick outside the axis");
        // Too narrow for 1-2-5: the decades only; a span under a decade: every 1 … 9.
        assert_eq!(labels(20.0, 5000.0, 80.0), ["100", "1k"]);
        assert!(labels(1.0, 1e6, 60.0).len() <= 4, "{:?}", labels(1.0, 1e6, 60.0));
        assert_eq!(labels(50.0, 100.0, 400.0), ["50", "60", "70", "80", "90", "100"]);
        // The grid lines: every 1 … 9 times a power of ten.
        let (_, light) = log_ticks(20.0, 5000.0, 800.0, 11, &log_label);
        assert_eq!((light.len(), light[0], light[light.len() - 1]), (22, 20.0, 5000.0));
    }

    #[test]
    fn linear_ticks_are_round_and_zero_is_zero() {
        let labelled = |lo: f64, hi: f64, max: usize| -> Vec<String> {
            let (bold, _, step) = linear_ticks(lo, hi, max);
            bold.iter().map(|v| linear_label(*v, step)).collect()
        };
        assert_eq!(labelled(-0.3, 0.7, 6), ["-0.2", "0.0", "0.2", "0.4", "0.6"]);
        assert_eq!(labelled(-110.0, -20.0, 5), ["-100", "-80", "-60", "-40", "-20"]);
        assert_eq!(labelled(0.0, 50.0, 6), ["0", "10", "20", "30", "40", "50"]);
        // Spans where k·step misses 0 by rounding (0.1 + 0.2 − 0.3 = 5.6e-17): no "-2e-16".
        for (lo, hi) in [(-0.3, 0.3), (-0.7, 0.1), (-1e-3, 2e-3), (-3.3, 6.9), (-7e-6, 1e-6), (-0.15, 0.45)] {
            for max in 2..12 {
                let (bold, _, step) = linear_ticks(lo, hi, max);
                for v in &bold {
                    let l = linear_label(*v, step);
                    assert!(!l.contains("e-1") && !l.contains("e-2"), "{lo} … {hi}, {max} ticks: {l} ({v})");
                }
                assert!(bold.len() <= max + 1 && !bold.is_empty(), "{lo} … {hi}: {bold:?}");
            }
        }
    }

    #[test]
    fn levels_below_the_range_leave_through_the_floor_and_noise_sets_no_range() {
        // Bands of 40 … 80 dB with two empty ones (rounding noise at −150 dB) and one gap.
        let x: Vec<f64> = (0..12).map(|i| 25.0 * 2f64.powf(i as f64 / 3.0)).collect();
        let mut y: Vec<f64> = (0..12).map(|i| 40.0 + 40.0 * (i as f64 / 11.0)).collect();
        y[3] = -150.0;
        y[4] = -150.0;
        y[8] = f64::NAN;
        let mut c = LineChart {
            title: "t".into(),
            x_label: "Frequency (Hz)".into(),
            y_label: "Level (dB)".into(),
            x_log: true,
            series: vec![Series::new("bands", x.clone(), y.clone(), 0)],
            y_span: Some(90.0),
            ..LineChart::default()
        };
        let (_, (y0, y1)) = c.ranges().unwrap();
        assert!(y0 > 35.0 && y0 < 40.0 && y1 > 80.0 && y1 < 85.0, "the range is that of the data: {y0} … {y1}");
        // The empty bands and the gap are gaps: three runs.
        let noise = c.noise_level();
        assert_eq!(noise, -55.0, "half way between 40 dB and the noise");
        let r = runs(&c.series[0], y0, true, noise);
        assert_eq!(r.iter().map(Vec::len).collect::<Vec<_>>(), [3, 3, 3], "{r:?}");
        assert_eq!((r[0][2], r[1][0]), ((x[2], y[2]), (x[5], y[5])));
        // Real levels more than y_span below the top: the range is y_span, the curve leaves the plot.
        c.series[0].y = (0..12).map(|i| 80.0 - 10.0 * i as f64).collect();
        let (_, (y0, _)) = c.ranges().unwrap();
        assert!((y0 - (80.0 - 90.0 - 4.5)).abs() < 1e-9, "{y0}");
        assert_eq!(c.noise_level(), f64::NEG_INFINITY, "no noise");
        let r = runs(&c.series[0], y0, true, f64::NEG_INFINITY);
        assert_eq!(r.iter().map(Vec::len).collect::<Vec<_>>(), [11]);
        // It ends on the floor, between the last level above it (−10 dB) and the first below.
        let (xe, ye) = r[0][10];
        assert!(ye == y0 && xe > x[9] && xe < x[10], "{:?}", r[0][10]);
        // Drawn: no polyline of the series runs along the bottom of the plot.
        let (svg, plot, _) = drawn(&c, 640, 400);
        for line in svg.split("<polyline").filter(|l| l.contains("stroke=\"#0072B2\"")) {
            let pts = line.split("points=\"").nth(1).unwrap().split('"').next().unwrap();
            let ys: Vec<i32> = pts.split_whitespace().map(|p| p.split(',').nth(1).unwrap().parse().unwrap()).collect();
            assert!(ys.windows(2).all(|w| w[0] < plot[3] - 1 || w[1] < plot[3] - 1), "along the floor: {pts}");
        }
    }
}
