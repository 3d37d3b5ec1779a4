//! A line chart with log or linear x axis, several labelled series and vertical markers: the one
//! chart of the crate. The charts built from reports (`track`, `simulation`, `wheel`) and the charts
//! the page builds from several runs (the Fig. 7 comparison, the sweep, given to wasm as data and
//! read by [`LineChart::from_json`]) are all drawn by [`draw`], on canvas and to SVG alike.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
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
    /// Show at most this many y units below the highest point (e.g. 80 dB), so that empty bands
    /// (−150 dB of rounding noise) do not squash the curves; lower points are drawn at the floor.
    #[serde(default)]
    pub y_span: Option<f64>,
    /// Where the legend goes.
    #[serde(default)]
    pub legend: Legend,
    /// Device pixels per CSS pixel of the target (a HiDPI canvas: `devicePixelRatio`); text, lines
    /// and margins scale with it so the chart reads the same. 0 means 1.
    #[serde(default)]
    pub pixel_ratio: f64,
}

/// Legend placement.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Legend {
    #[default]
    UpperRight,
    LowerRight,
    LowerLeft,
    UpperLeft,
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

/// Tick labels: on a log axis only at 1, 2 and 5 times a power of ten (others stay as unlabelled
/// grid lines), with k for thousands.
fn tick_label(x: f64, log: bool) -> String {
    if log {
        let m = x / 10f64.powf(x.log10().floor());
        if ![1.0, 2.0, 5.0].iter().any(|k| (m - k).abs() < 0.02) {
            return String::new();
        }
        if x >= 1000.0 {
            return format!("{}k", compact(x / 1000.0));
        }
    }
    compact(x)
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
        let ylo = self.y_span.map_or(ylo, |span| ylo.max(yhi - span));
        let pad = ((yhi - ylo) * 0.05).max(1e-9 * yhi.abs().max(1.0));
        let xs = if xs.1 > xs.0 { xs } else { (xs.0 * 0.9, xs.0 * 1.1 + 1.0) };
        let ys = (ylo - pad, yhi + pad);
        // Values near the limits of f64 (a malformed report) would give infinite spans, which
        // plotters cannot lay out: such a chart has no drawable data.
        let spans_finite = [xs.0, xs.1, ys.0, ys.1, xs.1 - xs.0, ys.1 - ys.0].iter().all(|v| v.is_finite());
        spans_finite.then_some((xs, ys))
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

/// Draw `chart` onto `area`; returns the plotting area (inside the axes) as `[left, top, right,
/// bottom]` in backend pixels, so that a page can map the cursor back to data.
///
/// # Errors
/// Backend errors.
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &LineChart,
) -> Result<[i32; 4], DrawingAreaErrorKind<DB::ErrorType>> {
    area.fill(&WHITE)?;
    let Some(((x0, x1), (y0, y1))) = chart.ranges() else {
        area.draw(&Text::new("no data", (20, 20), ("sans-serif", 16).into_font()))?;
        return Ok([0, 0, 0, 0]);
    };
    let (w, h) = area.dim_in_pixel();
    let ratio = if chart.pixel_ratio > 0.0 { chart.pixel_ratio.clamp(0.5, 4.0) } else { 1.0 };
    // Text scales with the chart (in CSS pixels) but stays readable, and the y-axis title fits the
    // height; then everything is scaled to device pixels.
    let font = ((w as f64 / ratio / 50.0).min(h as f64 / ratio / 24.0).clamp(11.0, 20.0) * ratio) as u32;
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(&chart.title, ("sans-serif", font + 2))
        .margin((10.0 * ratio) as u32)
        .x_label_area_size(font * 3)
        .y_label_area_size(font * 5);
    if chart.x_log {
        let mut ctx = builder.build_cartesian_2d((x0..x1).log_scale(), y0..y1)?;
        body(&mut ctx, chart, font, y0, y1)?;
        Ok(pixel_box(ctx.plotting_area()))
    } else {
        let mut ctx = builder.build_cartesian_2d(x0..x1, y0..y1)?;
        body(&mut ctx, chart, font, y0, y1)?;
        Ok(pixel_box(ctx.plotting_area()))
    }
}

fn pixel_box<DB: DrawingBackend, C: plotters::coord::CoordTranslate>(a: &DrawingArea<DB, C>) -> [i32; 4] {
    let (x, y) = a.get_pixel_range();
    [x.start, y.start, x.end, y.end]
}

fn body<'a, DB: DrawingBackend + 'a, X>(
    ctx: &mut ChartContext<'a, DB, Cartesian2d<X, plotters::coord::types::RangedCoordf64>>,
    chart: &LineChart,
    font: u32,
    y0: f64,
    y1: f64,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    X: Ranged<ValueType = f64> + plotters::coord::ranged1d::ValueFormatter<f64>,
{
    let log = chart.x_log;
    let ratio = if chart.pixel_ratio > 0.0 { chart.pixel_ratio.clamp(0.5, 4.0) } else { 1.0 };
    let x_fmt = move |x: &f64| tick_label(*x, log);
    let y_fmt = |y: &f64| compact(*y);
    ctx.configure_mesh()
        .x_desc(chart.x_label.as_str())
        .y_desc(chart.y_label.as_str())
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .label_style(("sans-serif", font))
        .axis_desc_style(("sans-serif", font))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    let mut label_end: Option<i32> = None;
    // Markers outside the x axis (v/L below the lowest band, a wheel mode above the top) would be
    // drawn over the axis labels: they are left out.
    let (xa, xb) = (ctx.x_range().start, ctx.x_range().end);
    let mut markers: Vec<&Marker> = chart.markers.iter().filter(|m| m.x >= xa && m.x <= xb).collect();
    markers.sort_by(|a, b| a.x.total_cmp(&b.x));
    for m in markers {
        let style = RGBColor(120, 120, 120).stroke_width(1);
        ctx.draw_series(std::iter::once(PathElement::new(vec![(m.x, y0), (m.x, y1)], style)))?;
        // Skip a label that would overlap the previous one (text width estimated at 0.55 em per
        // character).
        let px = ctx.backend_coord(&(m.x, y1)).0;
        let crowded = label_end.is_some_and(|end| px < end);
        if !crowded {
            label_end = Some(px + (m.label.chars().count() as f64 * 0.55 * font as f64) as i32 + font as i32 / 2);
            ctx.draw_series(std::iter::once(Text::new(
                m.label.clone(),
                (m.x, y1),
                ("sans-serif", font.saturating_sub(2)).into_font().color(&RGBColor(90, 90, 90)),
            )))?;
        }
    }
    let floor = y0;
    // Dashes and gaps scale with the text (device pixels); so do the dots and the legend's swatch,
    // which is long enough to show two dashes.
    let (dash, gap) = (((font as f64) * 0.5).round().max(1.0) as u32, ((font as f64) * 0.3).round().max(1.0) as u32);
    let dot = ((font as f64) / 4.0).round().max(2.0) as u32;
    let swatch = ((20.0 * ratio).round() as i32).max(2 * (dash + gap) as i32);
    for s in &chart.series {
        let base = PALETTE[s.colour % PALETTE.len()];
        let colour = if s.faint { base.mix(0.35) } else { base.mix(1.0) };
        let style = colour.stroke_width(((if s.faint { 1.0 } else { 2.0 }) * ratio).round() as u32);
        // Split at non-finite points so gaps stay gaps.
        let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for (&x, &y) in s.x.iter().zip(&s.y) {
            if y.is_finite() && x.is_finite() {
                runs.last_mut().unwrap().push((x, y.max(floor)));
            } else if !runs.last().unwrap().is_empty() {
                runs.push(Vec::new());
            }
        }
        let mut first = true;
        for run in runs.into_iter().filter(|r| !r.is_empty()) {
            let a = if s.dash {
                ctx.draw_series(DashedLineSeries::new(run.iter().copied(), dash, gap, style))?
            } else {
                ctx.draw_series(LineSeries::new(run.iter().copied(), style))?
            };
            if first {
                let a = a.label(s.name.clone());
                // The swatch, in coordinates relative to the legend entry's left end.
                let line = move || vec![(0, 0), (swatch, 0)];
                let dot_at = move || Circle::new((swatch / 2, 0), dot, style.filled());
                match (s.dash, s.points) {
                    (false, false) => a.legend(move |c| EmptyElement::at(c) + PathElement::new(line(), style)),
                    (true, false) => {
                        a.legend(move |c| EmptyElement::at(c) + DashedPathElement::new(line(), dash, gap, style))
                    }
                    (false, true) => {
                        a.legend(move |c| EmptyElement::at(c) + PathElement::new(line(), style) + dot_at())
                    }
                    (true, true) => a.legend(move |c| {
                        EmptyElement::at(c) + DashedPathElement::new(line(), dash, gap, style) + dot_at()
                    }),
                };
                first = false;
            }
            if s.points {
                ctx.draw_series(run.iter().map(|&p| Circle::new(p, dot, style.filled())))?;
            }
        }
    }
    ctx.configure_series_labels()
        .background_style(WHITE.mix(0.7))
        .border_style(RGBColor(180, 180, 180))
        .label_font(("sans-serif", font))
        .margin((10.0 * ratio).round() as u32)
        .legend_area_size(swatch as u32 + (10.0 * ratio).round() as u32)
        .position(match chart.legend {
            Legend::UpperRight => SeriesLabelPosition::UpperRight,
            Legend::LowerRight => SeriesLabelPosition::LowerRight,
            Legend::LowerLeft => SeriesLabelPosition::LowerLeft,
            Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
        })
        .draw()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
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
}
