//! Checks of a report read back from JSON (an imported run file, a report object handed to the wasm
//! boundary) before it is drawn: the keys are there with the right types, every curve has as many
//! values as its axis, axes are finite and increasing, and numbers that must be finite are.
//!
//! The chart builders rely on these checks only for sensible pictures, never for memory safety:
//! they index nothing unchecked, so an unchecked report draws wrongly at worst.

use crate::json::Levels;
use crate::mechanism::Mechanism;
use crate::pipeline::{FieldValue, MechanismField, SimulationReport};
use crate::track::report::TrackReport;
use serde::de::DeserializeOwned;

use crate::wheel::WheelReport;

/// Read a report of `kind` from JSON, naming the key of a missing or mistyped value.
///
/// # Errors
/// `"{kind} report: {key}: {what is wrong}"`.
pub fn parse<T: DeserializeOwned>(kind: &str, value: &serde_json::Value) -> Result<T, String> {
    if !value.is_object() {
        return Err(format!("{kind} report: expected an object of results, got {}", json_type(value)));
    }
    serde_path_to_error::deserialize(value).map_err(|e| {
        let path = e.path().to_string();
        if path.is_empty() || path == "." {
            format!("{kind} report: {}", e.inner())
        } else {
            format!("{kind} report: {path}: {}", e.inner())
        }
    })
}

fn json_type(v: &serde_json::Value) -> &'static str {
    match v {
        serde_json::Value::Null => "null",
        serde_json::Value::Bool(_) => "a boolean",
        serde_json::Value::Number(_) => "a number",
        serde_json::Value::String(_) => "a string",
        serde_json::Value::Array(_) => "an array",
        serde_json::Value::Object(_) => "an object",
    }
}

/// Collects what is wrong with a report; [`Checker::finish`] reports the first few.
pub struct Checker {
    kind: String,
    problems: Vec<String>,
}

impl Checker {
    pub fn new(kind: &str) -> Checker {
        Checker { kind: kind.to_string(), problems: Vec::new() }
    }

    fn push(&mut self, problem: String) {
        self.problems.push(problem);
    }

    /// An axis: `min_len` or more values, all finite, strictly increasing, and ≥ `lower` if given.
    pub fn axis(&mut self, name: &str, v: &[f64], min_len: usize, lower: Option<f64>) {
        if v.len() < min_len {
            let need =
                if min_len == 1 { "at least one value".to_string() } else { format!("at least {min_len} values") };
            self.push(if v.is_empty() {
                format!("{name} is empty (an axis needs {need})")
            } else {
                format!("{name} has {} values (an axis needs {need})", v.len())
            });
            return;
        }
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            self.push(format!("{name}[{i}] is not a finite number"));
        } else if let Some(i) = v.windows(2).position(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
        {
            self.push(format!("{name} is not increasing ({name}[{}] = {} after {})", i + 1, v[i + 1], v[i]));
        } else if let (Some(lo), Some(&first)) = (lower, v.first()) {
            if first < lo {
                self.push(format!("{name}[0] = {first} is below {lo}"));
            }
        }
    }

    /// A curve on `axis`: as many values, all finite.
    pub fn along(&mut self, axis_name: &str, axis: &[f64], name: &str, v: &[f64]) {
        if self.same_length(axis_name, axis, name, v) {
            self.finite_all(name, v);
        }
    }

    /// Levels on `axis`: as many values, which may be gaps (`null` read as NaN, [`Levels`]).
    pub fn along_levels(&mut self, axis_name: &str, axis: &[f64], name: &str, v: &Levels) {
        self.same_length(axis_name, axis, name, &v.0);
    }

    fn same_length(&mut self, axis_name: &str, axis: &[f64], name: &str, v: &[f64]) -> bool {
        let same = v.len() == axis.len();
        if !same {
            self.push(format!("{name} has {} values but its axis {axis_name} has {}", v.len(), axis.len()));
        }
        same
    }

    pub fn finite_all(&mut self, name: &str, v: &[f64]) {
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            self.push(format!("{name}[{i}] is not a finite number"));
        }
    }

    pub fn finite(&mut self, name: &str, x: f64) {
        if !x.is_finite() {
            self.push(format!("{name} is not a finite number"));
        }
    }

    /// Ok, or the first three problems (and how many more there are).
    ///
    /// # Errors
    /// `"{kind} report: {problem}; {problem}; …"`.
    pub fn finish(self) -> Result<(), String> {
        if self.problems.is_empty() {
            return Ok(());
        }
        let n = self.problems.len();
        let mut text = self.problems.into_iter().take(3).collect::<Vec<_>>().join("; ");
        if n > 3 {
            text.push_str(&format!("; and {} more", n - 3));
        }
        Err(format!("{} report: {text}", self.kind))
    }
}

/// A track report fit to draw.
///
/// # Errors
/// What is wrong, naming the key.
pub fn track(r: &TrackReport) -> Result<(), String> {
    let mut c = Checker::new("track");
    let f = &r.frequency_hz;
    c.axis("frequency_hz", f, 2, Some(0.0));
    for (name, v) in [
        ("receptance_midspan_m_per_n", &r.receptance_midspan_m_per_n),
        ("receptance_sleeper_m_per_n", &r.receptance_sleeper_m_per_n),
        ("moving_receptance_midspan_m_per_n", &r.moving_receptance_midspan_m_per_n),
        ("moving_receptance_sleeper_m_per_n", &r.moving_receptance_sleeper_m_per_n),
        ("moving_receptance_mean_m_per_n", &r.moving_receptance_mean_m_per_n),
        ("causal_receptance_mean_m_per_n", &r.causal_receptance_mean_m_per_n),
        ("esd1_mean_m3_per_n2", &r.esd1_mean_m3_per_n2),
        ("esd1_midspan_m3_per_n2", &r.esd1_midspan_m3_per_n2),
        ("esd1_sleeper_m3_per_n2", &r.esd1_sleeper_m3_per_n2),
        ("decay_rate_db_per_m", &r.decay_rate_db_per_m),
        ("gamma1_re", &r.gamma1_re),
        ("gamma1_im", &r.gamma1_im),
        ("gamma2_re", &r.gamma2_re),
        ("gamma2_im", &r.gamma2_im),
    ] {
        c.along("frequency_hz", f, name, v);
    }
    // Third-octave bands inside the grid: none for a narrow grid.
    let b = &r.decay_band_hz;
    c.axis("decay_band_hz", b, 0, Some(0.0));
    c.along_levels("decay_band_hz", b, "decay_rate_en15461_db_per_m", &r.decay_rate_en15461_db_per_m);
    c.along_levels("decay_band_hz", b, "iso3095_limit_db_per_m", &r.iso3095_limit_db_per_m);
    let t = &r.moving_irf.time_s;
    c.axis("moving_irf.time_s", t, 2, None);
    c.along("moving_irf.time_s", t, "moving_irf.midspan_m_per_n_s", &r.moving_irf.midspan_m_per_n_s);
    c.along("moving_irf.time_s", t, "moving_irf.sleeper_m_per_n_s", &r.moving_irf.sleeper_m_per_n_s);
    c.finite("pinned_pinned_hz", r.pinned_pinned_hz);
    c.finite("pinned_pinned_estimate_hz", r.pinned_pinned_estimate_hz);
    c.finite("sleeper_passing_hz", r.sleeper_passing_hz);
    c.finish()
}

/// A simulation report fit to draw.
///
/// # Errors
/// What is wrong, naming the key.
pub fn simulation(r: &SimulationReport) -> Result<(), String> {
    let mut c = Checker::new("simulation");
    let f = &r.frequency_hz;
    c.axis("frequency_hz", f, 2, Some(0.0));
    for (name, v) in
        [("roughness_psd_m2_per_hz", &r.roughness_psd_m2_per_hz), ("esd1_mean_m3_per_n2", &r.esd1_mean_m3_per_n2)]
    {
        c.along("frequency_hz", f, name, v);
    }
    let t = &r.third_octave_hz;
    c.axis("third_octave_hz", t, 1, Some(0.0));
    c.along("third_octave_hz", t, "third_octave_nominal_hz", &r.third_octave_nominal_hz);
    for m in Mechanism::ALL {
        for field in MechanismField::ALL {
            match r.mechanism(m).get(field) {
                Some(FieldValue::Spectrum(v)) => c.along("frequency_hz", f, &field.key(m), v),
                Some(FieldValue::Bands(v)) => c.along_levels("third_octave_hz", t, &field.key(m), v),
                Some(FieldValue::Level(_) | FieldValue::Fraction(_)) | None => {}
            }
        }
    }
    let e = &r.excerpt;
    c.axis("excerpt.time_s", &e.time_s, 0, None);
    c.along("excerpt.time_s", &e.time_s, "excerpt.force_n", &e.force_n);
    c.along("excerpt.time_s", &e.time_s, "excerpt.rail_displacement_m", &e.rail_displacement_m);
    c.along("excerpt.time_s", &e.time_s, "excerpt.wheel_displacement_m", &e.wheel_displacement_m);
    // Added later: empty in a run saved before them.
    for (name, v) in [
        ("excerpt.smooth_force_n", &e.smooth_force_n),
        ("excerpt.smooth_rail_displacement_m", &e.smooth_rail_displacement_m),
        ("excerpt.roughness_m", &e.roughness_m),
    ] {
        if !v.is_empty() {
            c.along("excerpt.time_s", &e.time_s, name, v);
        }
    }
    c.finite("sleeper_passing_hz", r.sleeper_passing_hz);
    c.finite("mean_force_n", r.mean_force_n);
    c.finish()
}

/// A wheel report fit to draw.
///
/// # Errors
/// What is wrong, naming the key.
pub fn wheel(r: &WheelReport) -> Result<(), String> {
    let mut c = Checker::new("wheel");
    let f = &r.frequency_hz;
    c.axis("frequency_hz", f, 2, Some(0.0));
    c.along("frequency_hz", f, "receptance_stationary_m_per_n", &r.receptance_stationary_m_per_n);
    c.along("frequency_hz", f, "receptance_rotating_m_per_n", &r.receptance_rotating_m_per_n);
    c.along("frequency_hz", f, "receptance_rigid_m_per_n", &r.receptance_rigid_m_per_n);
    let t = &r.irf_time_s;
    c.axis("irf_time_s", t, 2, None);
    c.along("irf_time_s", t, "irf_stationary_m_per_n_s", &r.irf_stationary_m_per_n_s);
    c.along("irf_time_s", t, "irf_rotating_m_per_n_s", &r.irf_rotating_m_per_n_s);
    c.finite_all("mode_hz", &r.mode_hz);
    c.finite("rotation_hz", r.rotation_hz);
    c.finish()
}
