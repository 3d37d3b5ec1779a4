//! The one parameter set of the calculator, SI units throughout.
//!
//! Defaults are Table 1 of Nordborg (2020) and, where the paper is silent, the documented choices of
//! `shared/model.md` §2 (each field's doc says where its default comes from). Parameters are validated
//! once, at the boundary ([`Params::validate`]); everything downstream takes validated parameters.
//!
//! Field names are part of the command-line and JSON contract (`rail.youngs_modulus_pa`, …): add, never
//! rename.

use serde::{Deserialize, Serialize};
use std::fmt;

/// Rail: uniform Euler beam (paper §2.1, Table 1).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RailParams {
    /// Young's modulus E (Pa). Table 1: 2.1e11.
    pub youngs_modulus_pa: f64,
    /// Rail loss factor η_r (–). Table 1: 0.02.
    pub loss_factor: f64,
    /// Bending moment of inertia I (m⁴), already reduced to 62 % of nominal. Table 1: 18.5e-6.
    pub moment_of_inertia_m4: f64,
    /// Mass per unit length m_r (kg/m). Table 1: 60.
    pub mass_per_length_kg_m: f64,
    /// Radiating (foot) width w (m). Table 1: 0.150.
    pub foot_width_m: f64,
}

/// One discrete support: pad – half-sleeper mass – ballast (paper §2.1, Table 1).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SupportParams {
    /// Sleeper spacing L (m). Table 1: 0.6.
    pub spacing_m: f64,
    /// Pad stiffness K_p (N/m). Table 1: 1000 MN/m.
    pub pad_stiffness_n_m: f64,
    /// Pad loss factor η_p (–). Table 1: 0.25.
    pub pad_loss_factor: f64,
    /// Half-sleeper mass M_s (kg). Table 1: 143.
    pub sleeper_mass_kg: f64,
    /// Ballast stiffness under a half sleeper K_b (N/m). Table 1: 100 MN/m.
    pub ballast_stiffness_n_m: f64,
    /// Ballast loss factor η_b (–). Table 1: 1.0.
    pub ballast_loss_factor: f64,
}

/// Wheel (paper §2.2, Table 1).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WheelParams {
    /// Unsprung (rigid) wheel mass M_w (kg). Table 1: 600.
    pub mass_kg: f64,
    /// Static wheel load P (N), includes the wheel's weight. Table 1: 85 kN.
    pub preload_n: f64,
    /// Rolling radius R_w (m). model.md §2: 0.46 (a 920 mm wheel).
    pub radius_m: f64,
    /// Use the rigid mass only (no elastic radial modes): the lumped-mass comparison.
    pub rigid: bool,
}

/// How loss factors enter the frequency-domain stiffnesses (model.md §2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DampingModel {
    /// `K(1 + iη)`: exact in the frequency domain, non-causal in time.
    Hysteretic,
    /// `K(1 + iη f/f_ref)`: a dashpot matched at a reference frequency, exactly causal.
    Viscous,
}

/// Damping law (fixed keys `damping.model`, `damping.*_reference_hz`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DampingParams {
    /// `hysteretic` (default) or `viscous`.
    pub model: DampingModel,
    /// Frequency at which the viscous rail damping equals η_r (Hz). model.md §2: 1000.
    pub rail_reference_hz: f64,
    /// Frequency at which the viscous pad damping equals η_p (Hz). model.md §2: 1000.
    pub pad_reference_hz: f64,
    /// Frequency at which the viscous ballast damping equals η_b (Hz). model.md §2: 100.
    pub ballast_reference_hz: f64,
}

/// Hertzian wheel/rail contact (model.md §2, Johnson's elliptical contact).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ContactParams {
    /// Young's modulus of wheel and rail steel (Pa). model.md §2: 210 GPa.
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio of wheel and rail steel (–). model.md §2: 0.3.
    pub poisson_ratio: f64,
    /// Transverse radius of the rail head (m). model.md §2: 0.30.
    pub rail_head_radius_m: f64,
}

/// Numerical grid of the time-domain simulation (docs/theory.md §6.1). The four grid fields are
/// `null` by default: the grid is then chosen from the physics ([`crate::grid::SimulationGrid`]); a
/// value overrides the automatic choice and is checked against the range it must cover.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimulationParams {
    /// Time steps per sleeper bay; Δt = L / (v · steps). `null`: the smallest multiple of the load
    /// positions that samples at ≥ 3 × the top band's upper edge (≈ 16.9 kHz; [`crate::grid`]).
    pub steps_per_bay: Option<usize>,
    /// Load positions per bay at which the moving IRF is tabulated; the loop interpolates between
    /// them trigonometrically. `null`: 32 (the force harmonics up to f_pp ≈ 8 v/L then agree with a
    /// direct finite-element time integration within 0.05 dB, `tests/simulation_fe.rs`).
    pub irf_positions_per_bay: Option<usize>,
    /// Length of the moving impulse response (s). `null`: 0.05 s, doubled while the built kernel's
    /// tail has not decayed ([`crate::track::moving::MovingIrfTable::tail_fraction`]).
    pub irf_length_s: Option<f64>,
    /// Simulated rolling after the run-in (s); rounded up to whole bays. Default 1.0.
    pub duration_s: f64,
    /// Bays discarded at the start (35 by default; `tests/simulation.rs` shows the result does not
    /// depend on it to 1e-4 P).
    pub run_in_bays: usize,
    /// Welch segment length (samples): 4096 (≈ 4.1 Hz at the automatic sampling rate).
    pub welch_segment: usize,
    /// Frequency step of the inverse transform that builds the IRFs (Hz): its period 1/Δf must be at
    /// least twice the IRF length (≤ 1/(2·irf_length_s)). `null`: exactly 1/(2·irf_length_s).
    pub irf_frequency_step_hz: Option<f64>,
}

/// The complete parameter set.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    pub rail: RailParams,
    pub support: SupportParams,
    pub wheel: WheelParams,
    pub damping: DampingParams,
    pub contact: ContactParams,
    pub simulation: SimulationParams,
    /// Roughness spectrum, contact filter and random seed (model.md §2, §7).
    pub roughness: crate::roughness::RoughnessParams,
    /// Sound radiation: efficiency model, air, train length (model.md §2, §9).
    pub radiation: crate::radiation::RadiationParams,
    /// Train speed v (m/s). Table 1: 300 km/h.
    pub speed_m_s: f64,
}

impl Default for RailParams {
    fn default() -> Self {
        Self {
            youngs_modulus_pa: 2.1e11,
            loss_factor: 0.02,
            moment_of_inertia_m4: 18.5e-6,
            mass_per_length_kg_m: 60.0,
            foot_width_m: 0.150,
        }
    }
}

impl Default for SupportParams {
    fn default() -> Self {
        Self {
            spacing_m: 0.6,
            pad_stiffness_n_m: 1000e6,
            pad_loss_factor: 0.25,
            sleeper_mass_kg: 143.0,
            ballast_stiffness_n_m: 100e6,
            ballast_loss_factor: 1.0,
        }
    }
}

impl Default for WheelParams {
    fn default() -> Self {
        Self { mass_kg: 600.0, preload_n: 85e3, radius_m: 0.46, rigid: false }
    }
}

impl Default for DampingParams {
    fn default() -> Self {
        Self {
            model: DampingModel::Hysteretic,
            rail_reference_hz: 1000.0,
            pad_reference_hz: 1000.0,
            ballast_reference_hz: 100.0,
        }
    }
}

impl Default for ContactParams {
    fn default() -> Self {
        Self { youngs_modulus_pa: 210e9, poisson_ratio: 0.3, rail_head_radius_m: 0.30 }
    }
}

impl Default for SimulationParams {
    fn default() -> Self {
        Self {
            steps_per_bay: None,
            irf_positions_per_bay: None,
            irf_length_s: None,
            irf_frequency_step_hz: None,
            duration_s: 1.0,
            run_in_bays: 35,
            welch_segment: 4096,
        }
    }
}

impl Default for Params {
    fn default() -> Self {
        Self {
            rail: RailParams::default(),
            support: SupportParams::default(),
            wheel: WheelParams::default(),
            damping: DampingParams::default(),
            contact: ContactParams::default(),
            simulation: SimulationParams::default(),
            roughness: crate::roughness::RoughnessParams::default(),
            radiation: crate::radiation::RadiationParams::default(),
            speed_m_s: 300.0 / 3.6,
        }
    }
}

/// A parameter that is out of range, unknown or malformed.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum ParamError {
    /// A value outside its allowed range.
    OutOfRange { field: String, unit: &'static str, allowed: String, value: f64 },
    /// A key that names no parameter.
    UnknownField { field: String },
    /// A value of the wrong kind, or unreadable input.
    Invalid { field: String, message: String },
    /// A value that is valid alone but conflicts with other fields (`others`), explained in `message`.
    Conflict { field: String, others: Vec<String>, message: String },
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParamError::OutOfRange { field, unit, allowed, value } => {
                let unit = if unit.is_empty() { String::new() } else { format!(" {unit}") };
                write!(f, "{field} = {}{unit} is out of range: allowed {allowed}{unit}", sig(*value))
            }
            ParamError::UnknownField { field } => write!(f, "{field}: no such parameter"),
            ParamError::Invalid { field, message } => write!(f, "{field}: {message}"),
            ParamError::Conflict { message, .. } => write!(f, "{message}"),
        }
    }
}

impl std::error::Error for ParamError {}

/// Slowest and fastest train speed accepted (m/s): 10 and 400 km/h.
pub const MIN_SPEED_M_S: f64 = 10.0 / 3.6;
pub const MAX_SPEED_M_S: f64 = 400.0 / 3.6;
/// Largest accepted fraction of the track's critical speed ([`Params::critical_speed_m_s`]).
pub const MAX_CRITICAL_SPEED_FRACTION: f64 = 0.7;

/// A value with 6 significant digits, as a person reads it (no 300-digit expansions).
pub fn sig(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-4..1e6).contains(&a) {
        let digits = (5 - a.log10().floor() as i32).max(0) as usize;
        let t = format!("{v:.digits$}");
        if t.contains('.') { t.trim_end_matches('0').trim_end_matches('.').to_string() } else { t }
    } else {
        let t = format!("{v:.5e}");
        let (m, e) = t.split_once('e').unwrap_or((&t, "0"));
        let m = if m.contains('.') { m.trim_end_matches('0').trim_end_matches('.') } else { m };
        format!("{m}e{e}")
    }
}

/// A range bound as a person writes it: 0, 0.05, 4096, 1e12, 1e-6.
fn bound(v: f64) -> String {
    if v == 0.0 || (1e-3..1e4).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// Check `lo < value ≤ hi` (open lower bound) or `lo ≤ value ≤ hi`, rejecting NaN.
fn check(
    field: &str,
    unit: &'static str,
    value: f64,
    lo: f64,
    lo_open: bool,
    hi: f64,
) -> Result<(), ParamError> {
    let ok = value.is_finite() && (if lo_open { value > lo } else { value >= lo }) && value <= hi;
    if ok {
        Ok(())
    } else {
        let allowed = format!("{}{} … {}", if lo_open { "> " } else { "" }, bound(lo), bound(hi));
        Err(ParamError::OutOfRange { field: field.to_string(), unit, allowed, value })
    }
}

impl Params {
    /// Validate every field against its physical and numerical range.
    ///
    /// # Errors
    /// The first field out of range, named with its dotted key, unit and allowed range.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.validate_fields()?;
        self.validate_cross_fields()?;
        crate::grid::SimulationGrid::for_params(self)?;
        Ok(())
    }

    /// Each field against its own range. The bounds are physical (docs/theory.md §8.1): what rails,
    /// pads, sleepers, ballast, wheels and trains can be, with a margin; a steel rail with E = 1.5 Pa
    /// or a 1e-300 m⁴ section is not a track this model describes.
    fn validate_fields(&self) -> Result<(), ParamError> {
        let r = &self.rail;
        check("rail.youngs_modulus_pa", "Pa", r.youngs_modulus_pa, 5e10, false, 5e11)?;
        check("rail.loss_factor", "", r.loss_factor, 5e-3, false, 0.5)?;
        check("rail.moment_of_inertia_m4", "m^4", r.moment_of_inertia_m4, 1e-6, false, 1e-4)?;
        check("rail.mass_per_length_kg_m", "kg/m", r.mass_per_length_kg_m, 10.0, false, 200.0)?;
        check("rail.foot_width_m", "m", r.foot_width_m, 0.05, false, 0.3)?;
        let s = &self.support;
        check("support.spacing_m", "m", s.spacing_m, 0.3, false, 1.0)?;
        check("support.pad_stiffness_n_m", "N/m", s.pad_stiffness_n_m, 1e7, false, 1e10)?;
        check("support.pad_loss_factor", "", s.pad_loss_factor, 0.05, false, 2.0)?;
        check("support.sleeper_mass_kg", "kg", s.sleeper_mass_kg, 10.0, false, 1000.0)?;
        check("support.ballast_stiffness_n_m", "N/m", s.ballast_stiffness_n_m, 5e6, false, 5e9)?;
        check("support.ballast_loss_factor", "", s.ballast_loss_factor, 0.2, false, 4.0)?;
        let w = &self.wheel;
        check("wheel.mass_kg", "kg", w.mass_kg, 50.0, false, 5000.0)?;
        check("wheel.preload_n", "N", w.preload_n, 1e3, false, 3e5)?;
        check("wheel.radius_m", "m", w.radius_m, 0.2, false, 0.7)?;
        let d = &self.damping;
        check("damping.rail_reference_hz", "Hz", d.rail_reference_hz, 1.0, false, 1e5)?;
        check("damping.pad_reference_hz", "Hz", d.pad_reference_hz, 1.0, false, 1e5)?;
        check("damping.ballast_reference_hz", "Hz", d.ballast_reference_hz, 1.0, false, 1e5)?;
        let c = &self.contact;
        check("contact.youngs_modulus_pa", "Pa", c.youngs_modulus_pa, 5e10, false, 5e11)?;
        check("contact.poisson_ratio", "", c.poisson_ratio, 0.0, false, 0.499)?;
        check("contact.rail_head_radius_m", "m", c.rail_head_radius_m, 0.05, false, 5.0)?;
        let m = &self.simulation;
        if let Some(s) = m.steps_per_bay {
            check("simulation.steps_per_bay", "", s as f64, 8.0, false, 65536.0)?;
        }
        if let Some(q) = m.irf_positions_per_bay {
            check("simulation.irf_positions_per_bay", "", q as f64, 4.0, false, 256.0)?;
        }
        if let Some(t) = m.irf_length_s {
            check("simulation.irf_length_s", "s", t, 0.01, false, 0.5)?;
        }
        if let Some(df) = m.irf_frequency_step_hz {
            check("simulation.irf_frequency_step_hz", "Hz", df, 0.5, false, 50.0)?;
        }
        check("simulation.duration_s", "s", m.duration_s, 0.01, false, 20.0)?;
        check("simulation.run_in_bays", "", m.run_in_bays as f64, 0.0, false, 1000.0)?;
        if !(m.welch_segment.is_power_of_two() && (64..=1 << 20).contains(&m.welch_segment)) {
            return Err(ParamError::Invalid {
                field: "simulation.welch_segment".into(),
                message: format!("must be a power of two from 64 to 1048576 (got {})", m.welch_segment),
            });
        }
        check("speed_m_s", "m/s", self.speed_m_s, MIN_SPEED_M_S, false, MAX_SPEED_M_S)?;
        let a = &self.radiation;
        check("radiation.air_density_kg_m3", "kg/m^3", a.air_density_kg_m3, 0.5, false, 2.0)?;
        check("radiation.sound_speed_m_s", "m/s", a.sound_speed_m_s, 300.0, false, 400.0)?;
        check("radiation.train_length_m", "m", a.train_length_m, 1.0, false, 2000.0)?;
        self.roughness
            .validate()
            .map_err(|e| ParamError::Invalid { field: "roughness".into(), message: e.to_string() })?;
        Ok(())
    }

    /// Checks that involve several fields: the speed against the track's critical speed.
    fn validate_cross_fields(&self) -> Result<(), ParamError> {
        let v_cr = self.critical_speed_m_s();
        if self.speed_m_s > MAX_CRITICAL_SPEED_FRACTION * v_cr {
            return Err(ParamError::Conflict {
                field: "speed_m_s".into(),
                others: vec![
                    "rail.youngs_modulus_pa".into(),
                    "rail.moment_of_inertia_m4".into(),
                    "rail.mass_per_length_kg_m".into(),
                    "support.pad_stiffness_n_m".into(),
                    "support.ballast_stiffness_n_m".into(),
                    "support.spacing_m".into(),
                ],
                message: format!(
                    "speed_m_s = {} m/s is above {} of this track's critical speed {} m/s (from the rail's EI and mass \
                     and the static support stiffness per metre); stiffen the supports or lower the speed",
                    sig(self.speed_m_s),
                    MAX_CRITICAL_SPEED_FRACTION,
                    sig(v_cr)
                ),
            });
        }
        Ok(())
    }

    /// Critical speed of the rail on the equivalent continuous foundation (m/s):
    /// `v_cr = (4 k EI / m_r²)^{1/4}`, `k = K_p K_b/((K_p + K_b) L)` the static support stiffness per
    /// metre (docs/theory.md §8.1).
    pub fn critical_speed_m_s(&self) -> f64 {
        let s = &self.support;
        let k = s.pad_stiffness_n_m * s.ballast_stiffness_n_m / ((s.pad_stiffness_n_m + s.ballast_stiffness_n_m) * s.spacing_m);
        let ei = self.rail.youngs_modulus_pa * self.rail.moment_of_inertia_m4;
        (4.0 * k * ei / self.rail.mass_per_length_kg_m.powi(2)).powf(0.25)
    }

    /// The numerical grid of a validated parameter set ([`crate::grid::SimulationGrid`]).
    ///
    /// # Panics
    /// Never for parameters that passed [`Params::validate`].
    pub fn grid(&self) -> crate::grid::SimulationGrid {
        crate::grid::SimulationGrid::for_params(self).expect("validated parameters have a grid")
    }

    /// Parse parameters from JSON; missing keys take their defaults, unknown keys are errors.
    ///
    /// # Errors
    /// Malformed JSON, unknown keys or wrong types ([`ParamError::Invalid`]); out-of-range values.
    pub fn from_json(text: &str) -> Result<Params, ParamError> {
        let p: Params = serde_json::from_str(text)
            .map_err(|e| ParamError::Invalid { field: "params".into(), message: e.to_string() })?;
        p.validate()?;
        Ok(p)
    }

    /// Apply `dotted.key=value` overrides (values are JSON literals, or bare words as strings) and
    /// validate the result.
    ///
    /// # Errors
    /// An unknown key, a value of the wrong type, or a value out of range.
    pub fn with_overrides(&self, overrides: &[String]) -> Result<Params, ParamError> {
        let mut tree = serde_json::to_value(self).expect("parameters serialise");
        for item in overrides {
            let (key, raw) = item.split_once('=').ok_or_else(|| ParamError::Invalid {
                field: item.clone(),
                message: "expected dotted.key=value".into(),
            })?;
            let key = key.trim();
            let value: serde_json::Value = serde_json::from_str(raw.trim())
                .unwrap_or_else(|_| serde_json::Value::String(raw.trim().to_string()));
            let mut node = &mut tree;
            let parts: Vec<&str> = key.split('.').collect();
            for (i, part) in parts.iter().enumerate() {
                let obj = node
                    .as_object_mut()
                    .ok_or_else(|| ParamError::UnknownField { field: key.to_string() })?;
                let child = obj
                    .get_mut(*part)
                    .ok_or_else(|| ParamError::UnknownField { field: key.to_string() })?;
                if i + 1 == parts.len() {
                    if child.is_object() {
                        return Err(ParamError::Invalid {
                            field: key.to_string(),
                            message: "is a group of parameters, not a value".into(),
                        });
                    }
                    *child = value.clone();
                }
                node = child;
            }
            // Deserialise after every override so that a type error names its key.
            serde_json::from_value::<Params>(tree.clone()).map_err(|e| ParamError::Invalid {
                field: key.to_string(),
                message: e.to_string(),
            })?;
        }
        let p: Params = serde_json::from_value(tree).expect("checked above");
        p.validate()?;
        Ok(p)
    }

    /// Time step Δt (s) of the grid: one bay is a whole number of steps.
    pub fn time_step_s(&self) -> f64 {
        self.grid().time_step_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_table_one() {
        let p = Params::default();
        p.validate().unwrap();
        assert_eq!(p.support.pad_stiffness_n_m, 1e9);
        assert!((p.speed_m_s * 3.6 - 300.0).abs() < 1e-9);
    }

    #[test]
    fn negative_stiffness_names_field_unit_and_range() {
        let e = Params::default()
            .with_overrides(&["support.pad_stiffness_n_m=-1".into()])
            .unwrap_err()
            .to_string();
        assert!(e.contains("support.pad_stiffness_n_m"), "{e}");
        assert!(e.contains("N/m"), "{e}");
        assert!(e.contains("allowed"), "{e}");
    }

    #[test]
    fn nan_zero_speed_unknown_key_and_bad_type_are_errors() {
        let p = Params::default();
        assert!(p.with_overrides(&["speed_m_s=0".into()]).is_err());
        let mut q = p.clone();
        q.rail.loss_factor = f64::NAN;
        assert!(q.validate().unwrap_err().to_string().contains("rail.loss_factor"));
        assert!(matches!(
            p.with_overrides(&["rail.colour=3".into()]),
            Err(ParamError::UnknownField { .. })
        ));
        assert!(p.with_overrides(&["rail.loss_factor=abc".into()]).is_err());
        assert!(p.with_overrides(&["rail=1".into()]).is_err());
        assert!(p.with_overrides(&["damping.model=viscous".into()]).is_ok());
        assert!(p.with_overrides(&["damping.model=elastic".into()]).is_err());
    }

    #[test]
    fn json_roundtrip_and_partial_input() {
        let p = Params::default();
        let text = serde_json::to_string(&p).unwrap();
        assert_eq!(Params::from_json(&text).unwrap(), p);
        let q = Params::from_json(r#"{"support": {"pad_stiffness_n_m": 1e8}}"#).unwrap();
        assert_eq!(q.support.pad_stiffness_n_m, 1e8);
        assert_eq!(q.rail, RailParams::default());
        assert!(Params::from_json(r#"{"nonsense": 1}"#).is_err());
    }

    #[test]
    fn time_step_makes_a_bay_an_integer_number_of_steps() {
        let p = Params::default();
        let dt = p.time_step_s();
        let steps = p.support.spacing_m / (p.speed_m_s * dt);
        assert!((steps - 128.0).abs() < 1e-9);
    }
}
