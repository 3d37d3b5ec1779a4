//! The parameter schema (src/schema.rs) against the parameters it describes: the same keys as the
//! parameters' JSON, ranges that `validate` enforces at both ends, choices that are the serde names,
//! `invalidates` equal to what the caches' own keys make of a change, the page's generated copy
//! (www/schema.js) up to date, and errors described in the form's units.

use rollnoise::params::{ParamError, Params};
use rollnoise::schema::{field, to_js_module, Allowed, ErrorDetail, Kind, FIELDS, GROUPS};
use rollnoise::track::Track;
use rollnoise::workspace::parts_to_recompute;
use serde_json::Value;
use std::collections::BTreeSet;

/// Every leaf of a JSON tree as a dotted key (lists are leaves).
fn leaves(v: &Value, prefix: &str, out: &mut Vec<String>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                leaves(x, &format!("{prefix}{k}."), out);
            }
        }
        _ => out.push(prefix.trim_end_matches('.').to_string()),
    }
}

#[test]
fn the_schema_has_exactly_the_parameters_keys_once_each() {
    let mut keys = Vec::new();
    leaves(&serde_json::to_value(Params::default()).unwrap(), "", &mut keys);
    let schema: Vec<&str> = FIELDS.iter().flat_map(|f| f.leaves()).collect();
    let unique: BTreeSet<&str> = schema.iter().copied().collect();
    assert_eq!(unique.len(), schema.len(), "a key twice in the schema: {schema:?}");
    let want: BTreeSet<&str> = keys.iter().map(String::as_str).collect();
    assert_eq!(unique, want, "schema keys vs the parameters' JSON leaves");
    for f in FIELDS {
        assert!(GROUPS.iter().any(|g| g.id == f.group), "{}: no group {}", f.key, f.group);
        assert_eq!(field(f.key).unwrap().key, f.key);
        assert_eq!(
            f.optional,
            serde_json::to_value(Params::default()).unwrap().pointer(&pointer(f.key)) == Some(&Value::Null),
            "{}: auto ⇔ default null",
            f.key
        );
    }
}

fn pointer(key: &str) -> String {
    format!("/{}", key.replace('.', "/"))
}

/// `--set key=value` on the defaults.
fn set(key: &str, value: impl std::fmt::Display) -> Result<Params, ParamError> {
    Params::default().with_overrides(&[format!("{key}={value}")])
}

#[test]
fn validate_accepts_each_range_at_both_ends_and_refuses_just_outside() {
    for f in FIELDS {
        let Allowed::Range { min, max } = f.allowed else { continue };
        for inside in [min, max] {
            // Some ends conflict with the defaults of other fields (the grid, the critical speed):
            // those are Conflict errors about the cross-field rule, never a range error of this field.
            if let Err(e) = set(f.key, inside) {
                assert!(
                    !matches!(e, ParamError::OutOfRange { .. }) || e.field() != f.key,
                    "{} = {inside} is inside its range but refused: {e}",
                    f.key
                );
            }
        }
        let step = (max - min) * 1e-6;
        let below = if f.kind == Kind::Integer { min - 1.0 } else { min - step.max(min.abs() * 1e-9) };
        let above = if f.kind == Kind::Integer { max + 1.0 } else { max + step };
        for outside in [below, above] {
            if f.kind == Kind::Integer && outside < 0.0 {
                continue; // a negative count is refused by its kind (a whole number ≥ 0)
            }
            let e = set(f.key, outside).expect_err(f.key);
            assert_eq!(e.field(), f.key, "{e}");
            assert!(matches!(e, ParamError::OutOfRange { .. }), "{}: {e}", f.key);
            let text = e.to_string();
            assert!(text.contains(&f.allowed_text().unwrap()) && text.contains(f.unit), "{text}");
        }
    }
    let e = set("simulation.welch_segment", 1000).unwrap_err();
    assert_eq!(e.to_string(), "simulation.welch_segment: must be a power of two from 64 to 1048576 (got 1000)");
    assert!(set("simulation.welch_segment", 1 << 20).is_ok() && set("simulation.welch_segment", 64).is_ok());
    assert!(set("simulation.welch_segment", 32).is_err() && set("simulation.welch_segment", 1 << 21).is_err());
}

#[test]
fn choices_are_the_serde_names_and_all_of_them() {
    for f in FIELDS {
        let Kind::Choice(options) = f.kind else { continue };
        for (value, label) in options {
            assert!(!label.is_empty());
            set(f.key, value).unwrap_or_else(|e| panic!("{} = {value}: {e}", f.key));
        }
        // serde lists every variant when it refuses one: the schema lists the same.
        let e = set(f.key, "\"\u{1}\"").unwrap_err().to_string();
        for (value, _) in options {
            assert!(e.contains(&format!("`{value}`")), "{}: {e}", f.key);
        }
        assert_eq!(e.matches('`').count(), 2 * options.len() + 2, "{}: serde has more variants: {e}", f.key);
    }
}

/// A valid parameter set that differs from `base` in field `f` only.
fn changed(base: &Params, f: &rollnoise::schema::Field) -> Params {
    let mut v = serde_json::to_value(base).unwrap();
    let other =
        |x: f64, min: f64, max: f64| if (x - min).abs() > (max - x).abs() { 0.5 * (x + min) } else { 0.5 * (x + max) };
    let leaf = v.pointer_mut(&pointer(f.leaves().next().unwrap())).unwrap();
    match (f.kind, f.allowed) {
        (Kind::Choice(options), _) => *leaf = Value::from(options.iter().find(|(o, _)| *leaf != *o).unwrap().0),
        (Kind::Flag, _) => *leaf = Value::from(!leaf.as_bool().unwrap()),
        (Kind::Spectrum { .. }, _) => *leaf = serde_json::json!([100.0]),
        (_, Allowed::Range { min, max }) => {
            let x = leaf.as_f64().unwrap_or(min);
            let y = other(x, min, max);
            *leaf = if f.kind == Kind::Integer { Value::from(y.round() as u64) } else { Value::from(y) };
        }
        (_, Allowed::PowerOfTwo { .. }) => *leaf = Value::from(leaf.as_u64().unwrap() * 2),
        (_, Allowed::Any) => *leaf = Value::from(leaf.as_u64().unwrap() + 1),
    }
    if let Kind::Spectrum { levels_key, .. } = f.kind {
        *v.pointer_mut(&pointer(levels_key)).unwrap() = serde_json::json!([1.0]);
    }
    serde_json::from_value(v).unwrap()
}

/// The optional grid fields need values that fit the automatic grid's others.
fn grid_override(key: &str) -> Option<&'static str> {
    Some(match key {
        "simulation.steps_per_bay" => "256",
        "simulation.irf_positions_per_bay" => "16",
        "simulation.irf_length_s" => "0.1",
        "simulation.irf_frequency_step_hz" => "5",
        _ => return None,
    })
}

#[test]
fn invalidates_is_what_the_cache_keys_make_of_a_change() {
    // Base sets where each field matters: the defaults, and a viscous one (the reference
    // frequencies matter only there).
    let viscous = set("damping.model", "viscous").unwrap();
    for f in FIELDS {
        let mut seen = (false, false, false);
        for base in [Params::default(), viscous.clone()] {
            let new = match grid_override(f.key) {
                Some(v) => base.with_overrides(&[format!("{}={v}", f.key)]).unwrap(),
                None => changed(&base, f),
            };
            new.validate().unwrap_or_else(|e| panic!("{}: the changed set is invalid: {e}", f.key));
            let parts = parts_to_recompute(&base, &new);
            let esd1 = Track::new(&base) != Track::new(&new);
            // Sound: a change that makes a cache stale is declared.
            assert!(!parts.track || f.invalidates.kernel_tables, "{} changes the kernel tables", f.key);
            assert!(!esd1 || f.invalidates.esd1, "{} changes ESD1", f.key);
            assert!(!parts.wheel || f.invalidates.wheel, "{} changes the wheel", f.key);
            assert!(parts.simulation);
            seen = (seen.0 | parts.track, seen.1 | esd1, seen.2 | parts.wheel);
        }
        // Tight: what is declared happens for one of the bases.
        let i = f.invalidates;
        assert_eq!(
            seen,
            (i.kernel_tables, i.esd1, i.wheel),
            "{}: (kernel tables, ESD1, wheel) seen vs declared",
            f.key
        );
    }
}

#[test]
fn the_pages_copy_is_generated_from_the_schema() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/www/schema.js");
    let on_disk = std::fs::read_to_string(path).unwrap();
    assert!(
        on_disk == to_js_module(),
        "www/schema.js is not what src/schema.rs generates: run `cargo run -- schema --js > www/schema.js`"
    );
}

#[test]
fn errors_are_described_in_the_forms_units() {
    let e = set("support.pad_stiffness_n_m", -1e6).unwrap_err();
    let d = ErrorDetail::of(&e);
    assert_eq!(d.field, "support.pad_stiffness_n_m");
    assert_eq!(d.label, "Pad stiffness K_p");
    assert_eq!(d.unit, "MN/m");
    assert_eq!(d.allowed.as_deref(), Some("10 … 10000"));
    assert_eq!(d.message, "Pad stiffness K_p = -1 MN/m is out of range: allowed 10 … 10000 MN/m");
    assert_eq!(d.si_message, "support.pad_stiffness_n_m = -1000000 N/m is out of range: allowed 1e7 … 1e10 N/m");
    // km/h by its divisor; a ratio without a unit.
    let d = ErrorDetail::of(&set("speed_m_s", 500.0 / 3.6).unwrap_err());
    assert_eq!(d.message, "Train speed v = 500 km/h is out of range: allowed 10 … 400 km/h");
    let d = ErrorDetail::of(&set("rail.loss_factor", 0.9).unwrap_err());
    assert_eq!(d.message, "Loss factor η_r = 0.9 is out of range: allowed 0.005 … 0.5");
    // The spectrum's lists belong to the spectrum table; errors without a range keep their text.
    let custom = [
        "roughness.spectrum=custom".to_string(),
        "roughness.custom_wavelengths_mm=[7]".into(),
        "roughness.custom_levels_db=[1]".into(),
    ];
    let e = Params::default().with_overrides(&custom).unwrap_err();
    let d = ErrorDetail::of(&e);
    assert_eq!(d.field, "roughness.custom_wavelengths_mm");
    assert_eq!(field(&d.field).unwrap().key, "roughness.custom");
    assert_eq!(d.message, "roughness.custom_wavelengths_mm: 7 mm is not a third-octave wavelength band centre");
    // A position in a file is dropped; the key is kept.
    let e = Params::from_json("{\n\"wheel\": {\"mass_kg\": 1}}").unwrap_err();
    assert!(e.position().is_some());
    assert_eq!(ErrorDetail::of(&e).field, "wheel.mass_kg");
    assert!(!ErrorDetail::of(&e).message.contains("line"));
}
