//! JSON helpers: levels of a spectrum with no energy are −∞ dB, which JSON writes as `null`; these
//! read `null` back as NaN (serde's default refuses it), so a saved run loads again.

use serde::{Deserialize, Deserializer};

/// Deserialize a `Vec<f64>` whose entries may be `null` (read as NaN).
pub fn nullable_vec<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
    let v: Vec<Option<f64>> = Vec::deserialize(d)?;
    Ok(v.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect())
}

/// Deserialize an `f64` that may be `null` (read as NaN).
pub fn nullable<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

#[cfg(test)]
mod tests {
    #[derive(serde::Deserialize)]
    struct T {
        #[serde(deserialize_with = "super::nullable_vec")]
        v: Vec<f64>,
        #[serde(deserialize_with = "super::nullable")]
        x: f64,
    }

    #[test]
    fn nulls_read_as_nan() {
        let t: T = serde_json::from_str(r#"{"v": [1.0, null], "x": null}"#).unwrap();
        assert_eq!(t.v[0], 1.0);
        assert!(t.v[1].is_nan() && t.x.is_nan());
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
