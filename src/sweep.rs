//! Parameter sweeps: `key=lo:hi:n` (linear) or `key=lo:hi:n:log` (log steps) over any numeric
//! parameter, and the per-value summary (A-weighted sound power of each mechanism).

use crate::json::Level;
use crate::mechanism::{Mechanism, PerMechanism};
use crate::pipeline::{MechanismField, SimulationReport};
use serde::{Deserialize, Serialize};

/// A parsed `--set-range`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepRange {
    pub key: String,
    pub values: Vec<f64>,
    pub log: bool,
}

/// One swept value and its results: the A-weighted sound power level per wheel of each mechanism
/// (dB(A) re 1 pW), serialised as `value`, `lwa_{mechanism}_db` (the report's keys,
/// [`MechanismField::key`]) and `seconds`.
#[derive(Clone, Debug)]
pub struct SweepPoint {
    pub value: f64,
    pub lwa_db: PerMechanism<Level>,
    pub seconds: f64,
}

impl SweepPoint {
    /// The point of a run at `value` that took `seconds`.
    pub fn from_report(value: f64, r: &SimulationReport, seconds: f64) -> SweepPoint {
        SweepPoint { value, lwa_db: PerMechanism::from_fn(|m| r.mechanism(m).lwa_db), seconds }
    }
}

impl Serialize for SweepPoint {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = s.serialize_map(Some(2 + Mechanism::ALL.len()))?;
        map.serialize_entry("value", &self.value)?;
        for (m, l) in self.lwa_db.iter() {
            map.serialize_entry(&MechanismField::Lwa.key(m), l)?;
        }
        map.serialize_entry("seconds", &self.seconds)?;
        map.end()
    }
}

/// Parse `key=lo:hi:n[:log|:lin]` (`log_flag` asks for log steps; with `:lin` that is a conflict).
/// lo and hi are numbers written as in JSON (as `--set` values are).
///
/// # Errors
/// A message naming what is malformed: missing parts, non-numbers, n < 2 or > 64, lo ≥ hi, log
/// steps with lo ≤ 0, or `:lin` with `log_flag`.
pub fn parse_range(spec: &str, log_flag: bool) -> Result<SweepRange, String> {
    let shown = crate::input::cut(spec);
    let (key, range) = spec.split_once('=').ok_or_else(|| format!("--set-range {shown}: expected key=lo:hi:n"))?;
    let parts: Vec<&str> = range.split(':').collect();
    if !(3..=4).contains(&parts.len()) || (parts.len() == 4 && parts[3] != "log" && parts[3] != "lin") {
        return Err(format!("--set-range {shown}: expected key=lo:hi:n or key=lo:hi:n:log"));
    }
    let num =
        |s: &str, what: &str| crate::input::parse_number(s).map_err(|e| format!("--set-range {shown}: {what}: {e}"));
    let lo = num(parts[0], "lo")?;
    let hi = num(parts[1], "hi")?;
    let n: usize = parts[2]
        .trim()
        .parse()
        .map_err(|_| format!("--set-range {shown}: n '{}' is not a count", crate::input::cut(parts[2])))?;
    if log_flag && parts.get(3) == Some(&"lin") {
        return Err(format!("--set-range {shown}: ':lin' conflicts with --log; give one of them"));
    }
    let log = log_flag || parts.get(3) == Some(&"log");
    if !(2..=64).contains(&n) {
        return Err(format!("--set-range {shown}: n = {n}, allowed 2 … 64"));
    }
    if lo >= hi {
        return Err(format!("--set-range {shown}: need lo < hi"));
    }
    if log && lo <= 0.0 {
        return Err(format!("--set-range {shown}: log steps need lo > 0"));
    }
    let values = (0..n)
        .map(|i| {
            let t = i as f64 / (n - 1) as f64;
            if log {
                lo * (hi / lo).powf(t)
            } else {
                lo + (hi - lo) * t
            }
        })
        .collect();
    Ok(SweepRange { key: key.trim().to_string(), values, log })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_parse_linear_and_log() {
        let r = parse_range("support.pad_stiffness_n_m=1e8:2e9:8", false).unwrap();
        assert_eq!(r.values.len(), 8);
        assert_eq!(r.values[0], 1e8);
        assert!((r.values[7] - 2e9).abs() < 1.0);
        let g = parse_range("support.pad_stiffness_n_m=1e8:1e9:2:log", false).unwrap();
        assert!(g.log && (g.values[1] - 1e9).abs() < 1e-3);
        assert!(parse_range("x=1:0:3", false).is_err());
        assert!(parse_range("x=0:1:3:log", false).is_err());
        assert!(parse_range("x=a:1:3", false).is_err());
        assert!(parse_range("x=0:1:1", false).is_err());
        assert!(parse_range("x=0x10:1:3", false).is_err());
        assert!(parse_range("x=inf:1:3", false).is_err());
        assert!(parse_range("x=-1:1:3", false).is_ok());
        let e = parse_range("x=1:2:3:lin", true).unwrap_err();
        assert!(e.contains(":lin") && e.contains("--log"), "{e}");
    }
}
