//! Charts, generic over plotters' `DrawingBackend`: the page draws them to canvas, the command line to
//! SVG, from the same code.
//!
//! Every chart is a [`line::LineChart`] (axes, labelled series, vertical markers) built from the
//! physics output by one function per chart (`receptance::chart`, …).

pub mod check;
pub mod line;
pub mod receptance;
pub mod simulation;
pub mod track;
pub mod wheel;

use crate::pipeline::SimulationReport;
use crate::track::report::TrackReport;
use crate::wheel::WheelReport;
use plotters::prelude::*;

/// Render a chart to an SVG string of `width` × `height` pixels.
///
/// # Errors
/// A message if plotters fails to draw (e.g. an empty data range).
pub fn to_svg(chart: &line::LineChart, width: u32, height: u32) -> Result<String, String> {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (width, height)).into_drawing_area();
        line::draw(&root, chart).map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(out)
}

/// The data of a chart as CSV in long form: `series,<x label>,<y label>` then one row per point
/// (non-finite values written empty).
pub fn to_csv(chart: &line::LineChart) -> String {
    let q = |t: &str| format!("\"{}\"", t.replace('"', "\"\""));
    let mut out = format!("series,{},{}\n", q(&chart.x_label), q(&chart.y_label));
    for s in &chart.series {
        for (x, y) in s.x.iter().zip(&s.y) {
            let y = if y.is_finite() { format!("{y}") } else { String::new() };
            out.push_str(&format!("{},{x},{y}\n", q(&s.name)));
        }
    }
    out
}

/// A report of one kind (`track`, `simulation`, `wheel`), read from JSON and checked
/// ([`check_report`]) once, from which each of its charts is built ([`Report::chart`]). The page
/// keeps one per report, so that drawing a tab of charts reads the report once, not once per chart.
pub enum Report {
    Track(Box<TrackReport>),
    Simulation(Box<SimulationReport>),
    Wheel(Box<WheelReport>),
}

impl Report {
    /// Read and check a report of `kind`.
    ///
    /// # Errors
    /// An unknown kind, or a report that does not parse or does not pass the checks.
    pub fn from_json(kind: &str, report: &serde_json::Value) -> Result<Report, String> {
        match kind {
            "track" => {
                let r = check::parse(kind, report)?;
                check::track(&r)?;
                Ok(Report::Track(Box::new(r)))
            }
            "simulation" => {
                let r = check::parse(kind, report)?;
                check::simulation(&r)?;
                Ok(Report::Simulation(Box::new(r)))
            }
            "wheel" => {
                let r = check::parse(kind, report)?;
                check::wheel(&r)?;
                Ok(Report::Wheel(Box::new(r)))
            }
            _ => Err(unknown_kind(kind)),
        }
    }

    /// The kind this report is of.
    pub fn kind(&self) -> &'static str {
        match self {
            Report::Track(_) => "track",
            Report::Simulation(_) => "simulation",
            Report::Wheel(_) => "wheel",
        }
    }

    /// Chart `name` of this report and its caption.
    ///
    /// # Errors
    /// A chart name this kind does not have.
    pub fn chart(&self, name: &str) -> Result<(line::LineChart, String), String> {
        match self {
            Report::Track(r) => track::chart(name, r),
            Report::Simulation(r) => simulation::chart(name, r),
            Report::Wheel(r) => wheel::chart(name, r),
        }
    }
}

/// Every chart of a kind (`track`, `simulation`, `wheel`) by name, from a report given as JSON. The
/// report is checked first ([`check_report`]), so a malformed one (an imported file, a report object
/// from the page) is refused with a message instead of being drawn.
///
/// # Errors
/// An unknown kind or chart name, or a report that does not parse or does not pass the checks.
pub fn chart_from_json(
    kind: &str,
    name: &str,
    report: &serde_json::Value,
) -> Result<(line::LineChart, String), String> {
    Report::from_json(kind, report)?.chart(name)
}

fn unknown_kind(kind: &str) -> String {
    format!("no chart kind \"{kind}\" (expected \"track\", \"simulation\" or \"wheel\")")
}

/// Check a report of `kind` (`track`, `simulation`, `wheel`) given as JSON: required keys present
/// with the right types, every curve as long as its axis, axes finite and increasing.
///
/// # Errors
/// The first problems found, naming the keys (`"simulation report: frequency_hz is empty …"`).
pub fn check_report(kind: &str, report: &serde_json::Value) -> Result<(), String> {
    Report::from_json(kind, report).map(drop)
}

/// What an overlaid reference run is, in its curves' legend names: "… (previous)" by default.
pub const DEFAULT_REFERENCE_LABEL: &str = "previous";

/// `chart` with the series of `reference` (an earlier run's same chart: the previous run, or a
/// baseline the user pinned) added faint and dashed, so that they stay apart from this run's curves
/// on a projector too, and named "… (`label`)", for what-if comparisons.
pub fn with_reference(mut chart: line::LineChart, reference: line::LineChart, label: &str) -> line::LineChart {
    for mut s in reference.series {
        s.faint = true;
        s.dash = true;
        s.name = format!("{} ({label})", s.name);
        chart.series.push(s);
    }
    chart
}
