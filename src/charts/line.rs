//! A line chart with log or linear x axis, several labelled series and vertical markers.

use plotters::coord::Shift;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

/// One curve. Points with non-finite y are skipped (gaps).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Series {
    pub name: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// Index into [`PALETTE`].
    pub colour: usize,
    /// Draw faint (e.g. a reference run).
    #[serde(default)]
    pub faint: bool,
}

/// A vertical marker line with a label (e.g. f_pp, v/L).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Marker {
    pub x: f64,
    pub label: String,
}

/// Everything a chart shows.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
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
}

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
    let mut markers: Vec<&Marker> = chart.markers.iter().collect();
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
            let a = ctx.draw_series(LineSeries::new(run, style))?;
            if first {
                a.label(s.name.clone()).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
                first = false;
            }
        }
    }
    ctx.configure_series_labels()
        .background_style(WHITE.mix(0.7))
        .border_style(RGBColor(180, 180, 180))
        .label_font(("sans-serif", font))
        .position(match chart.legend {
            Legend::UpperRight => SeriesLabelPosition::UpperRight,
            Legend::LowerRight => SeriesLabelPosition::LowerRight,
            Legend::LowerLeft => SeriesLabelPosition::LowerLeft,
            Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
        })
        .draw()?;
    Ok(())
}
