//! JSON helpers: decibel values that may be undefined, and a report with its timings beside it.
//!
//! A level of a spectrum with no energy is −∞ dB (docs/theory.md §0.4), and an estimate that cannot be
//! made is NaN. serde_json writes both as `null`, and serde refuses `null` for an `f64`; [`Level`] and
//! [`Levels`] read `null` back as NaN, so a saved run loads again.
//!
//! ```
//! use rollnoise::json::{Level, Levels};
//!
//! let l = Levels(vec![80.0, f64::NEG_INFINITY]);
//! assert_eq!(serde_json::to_string(&l).unwrap(), "[80.0,null]");
//! let back: Levels = serde_json::from_str("[80.0,null]").unwrap();
//! assert!(back.0[1].is_nan());
//! let x: Level = serde_json::from_str("null").unwrap();
//! assert!(x.0.is_nan());
//! ```

use serde::{Deserialize, Deserializer, Serialize};

/// A value in decibels that may be −∞ or NaN (a level, a decay rate in dB/m). Serialised as a plain
/// number, so the serialiser decides how to write a non-finite one (serde_json: `null`; the page's
/// serde-wasm-bindgen: `-Infinity`, `NaN`); `null` reads back as NaN.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd, Serialize)]
#[serde(transparent)]
pub struct Level(pub f64);

/// Values in decibels that may be −∞ or NaN, e.g. third-octave levels: a JSON array of numbers in
/// which `null` reads back as NaN (see [`Level`]).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
#[serde(transparent)]
pub struct Levels(pub Vec<f64>);

impl<'de> Deserialize<'de> for Level {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Level, D::Error> {
        Ok(Level(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN)))
    }
}

impl<'de> Deserialize<'de> for Levels {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Levels, D::Error> {
        let v: Vec<Option<f64>> = Vec::deserialize(d)?;
        Ok(Levels(v.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect()))
    }
}

/// A report with the stage timings of the computation beside it, serialised as the report's own keys
/// plus `timings_s` (the form the CLI prints and the page receives). The report itself holds no
/// timings, so two equal runs give byte-identical reports.
#[derive(Debug, serde::Serialize)]
pub struct WithTimings<'a, R: serde::Serialize, T: serde::Serialize> {
    #[serde(flatten)]
    pub report: &'a R,
    pub timings_s: &'a T,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nulls_read_as_nan_and_numbers_as_themselves() {
        let v: Levels = serde_json::from_str("[1.0, null]").unwrap();
        assert_eq!(v.0[0], 1.0);
        assert!(v.0[1].is_nan());
        let x: Level = serde_json::from_str("null").unwrap();
        assert!(x.0.is_nan());
        assert_eq!(serde_json::from_str::<Level>("-3.5").unwrap(), Level(-3.5));
        let e = serde_json::from_str::<Levels>("[1.0, \"a\"]").unwrap_err().to_string();
        assert!(e.starts_with("invalid type: string \"a\", expected f64"), "{e}");
    }

    #[test]
    fn non_finite_values_are_written_as_serde_json_writes_an_f64() {
        let l = Levels(vec![f64::NEG_INFINITY, f64::NAN, 1.5]);
        assert_eq!(serde_json::to_string(&l).unwrap(), serde_json::to_string(&l.0).unwrap());
        assert_eq!(serde_json::to_string(&Level(f64::NEG_INFINITY)).unwrap(), "null");
    }
}
