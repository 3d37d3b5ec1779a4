//! The JSON form of [`SimulationReport`]: one flat object, the shared values under their field names
//! and each mechanism's values under keys built from the field and the mechanism
//! ([`MechanismField::key`]), in the order of [`ORDER`]. The keys and their order are the fixed
//! contract of `rollnoise simulate` and of the page's reports (saved runs keep them).

use super::{FieldValue, GridReport, MechanismField, MechanismResult, SimulationReport, TimeExcerpt};
use crate::json::{Level, Levels};
use crate::mechanism::{Mechanism, PerMechanism};
use serde::de::{self, IgnoredAny, MapAccess, Visitor};
use serde::ser::{self, SerializeMap};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::fmt;

impl MechanismField {
    /// The JSON key of this field of mechanism `m`: `{stem}_{m.key()}{unit}` (`sound_power_freq_w_per_hz`,
    /// `lwa_time_per_metre_db`), except that the keys of the time-domain run (c) that predate the
    /// other mechanisms leave it out (`force_psd_n2_per_hz`, `contact_loss_fraction`).
    pub fn key(self, m: Mechanism) -> String {
        use MechanismField::*;
        let (stem, unit, time_named) = match self {
            ForcePsd => ("force_psd", "_n2_per_hz", false),
            RailVelocityPsd => ("rail_velocity_psd", "_m2_s2_per_hz", false),
            WheelVelocityPsd => ("wheel_velocity_psd", "_m2_s2_per_hz", false),
            SoundPower => ("sound_power", "_w_per_hz", true),
            ForceLevel => ("force_level_third_octave", "_db", false),
            RailVelocityLevel => ("rail_velocity_level_third_octave", "_db", false),
            WheelVelocityLevel => ("wheel_velocity_level_third_octave", "_db", false),
            SoundPowerLevel => ("lw_third_octave", "_db", true),
            Lwa => ("lwa", "_db", true),
            LwaPerMetre => ("lwa", "_per_metre_db", true),
            ContactLossFraction => ("contact_loss_fraction", "", false),
            SleeperSoundPower => ("sound_power_sleeper", "_w_per_hz", true),
            SleeperSoundPowerLevel => ("lw_third_octave_sleeper", "_db", true),
            TotalSoundPowerLevel => ("lw_third_octave_total", "_db", true),
            LwaSleeper => ("lwa_sleeper", "_db", true),
            LwaTotal => ("lwa_total", "_db", true),
            LwaTrainPerMetre => ("lwa_train", "_per_metre_db", true),
            PassByLaeq => ("pass_by_laeq", "_db", false),
            Tel => ("tel", "_db", false),
        };
        if m == Mechanism::Time && !time_named {
            format!("{stem}{unit}")
        } else {
            format!("{stem}_{}{unit}", m.key())
        }
    }
}

/// A run of keys of the JSON form.
enum Slot {
    /// A shared value, under its field name.
    Shared(&'static str),
    /// For each of the mechanisms in turn, each of the fields it reports.
    Each(&'static [MechanismField], &'static [Mechanism]),
}

const RESPONSE: [MechanismField; 3] =
    [MechanismField::ForcePsd, MechanismField::RailVelocityPsd, MechanismField::WheelVelocityPsd];

/// The order of the keys: the time-domain runs' spectra, the frequency-domain model's (after its
/// roughness input), the sound powers, then the band levels and totals field by field, the force
/// statistics, then the sleepers' radiation, the totals and the pass-by levels (added after the
/// rest, so that they follow it), then the run statistics.
const ORDER: [Slot; 40] = {
    use Mechanism::{Freq, Local, Smooth, Time};
    use MechanismField::*;
    use Slot::{Each, Shared};
    const ALL: &[Mechanism] = &Mechanism::ALL;
    [
        Shared("frequency_hz"),
        Each(&RESPONSE, &[Time, Smooth]),
        Shared("roughness_psd_m2_per_hz"),
        Each(&RESPONSE, &[Freq, Local]),
        Shared("esd1_mean_m3_per_n2"),
        Each(&[SoundPower], ALL),
        Shared("third_octave_hz"),
        Shared("third_octave_nominal_hz"),
        Each(&[ForceLevel], ALL),
        Each(&[RailVelocityLevel], ALL),
        Each(&[WheelVelocityLevel], ALL),
        Each(&[SoundPowerLevel], ALL),
        Each(&[Lwa], ALL),
        Each(&[LwaPerMetre], ALL),
        Shared("mean_force_n"),
        Shared("wheel_momentum_force_n"),
        Shared("max_force_n"),
        Shared("min_force_n"),
        Each(&[ContactLossFraction], ALL),
        Shared("sleeper_displacement_mean_m2_per_n2"),
        Shared("sleeper_radiation_efficiency"),
        Each(&[SleeperSoundPower], ALL),
        Each(&[SleeperSoundPowerLevel], ALL),
        Each(&[TotalSoundPowerLevel], ALL),
        Each(&[LwaSleeper], ALL),
        Each(&[LwaTotal], ALL),
        Each(&[LwaTrainPerMetre, PassByLaeq, Tel], ALL),
        Shared("tsi_limit_80_kmh_db"),
        Shared("tsi_limit_250_kmh_db"),
        Shared("static_rail_deflection_m"),
        Shared("static_compression_m"),
        Shared("max_newton_iterations"),
        Shared("noncausal_energy_fraction"),
        Shared("time_step_s"),
        Shared("recorded_steps"),
        Shared("sleeper_passing_hz"),
        Shared("grid"),
        Shared("pinned_pinned_hz"),
        Shared("warnings"),
        Shared("excerpt"),
    ]
};

/// One key of the JSON form.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Entry {
    Shared(&'static str),
    Of(MechanismField, Mechanism),
}

/// Every key in order, with what it holds.
fn entries() -> Vec<(String, Entry)> {
    let mut out = Vec::new();
    for slot in &ORDER {
        match slot {
            Slot::Shared(key) => out.push((key.to_string(), Entry::Shared(key))),
            Slot::Each(fields, mechanisms) => {
                for &m in *mechanisms {
                    for &f in fields.iter().filter(|f| f.reported_by(m)) {
                        out.push((f.key(m), Entry::Of(f, m)));
                    }
                }
            }
        }
    }
    out
}

/// Give `r` the value of `e` that a run saved before `e` was reported has (0, 0, the all-zero grid,
/// no warnings); false if every report has `e`.
fn set_default(r: &mut SimulationReport, e: Entry) -> bool {
    match e {
        Entry::Shared("wheel_momentum_force_n") => r.wheel_momentum_force_n = 0.0,
        Entry::Shared("pinned_pinned_hz") => r.pinned_pinned_hz = 0.0,
        Entry::Shared("grid") => r.grid = GridReport::default(),
        Entry::Shared("warnings") => r.warnings = Vec::new(),
        Entry::Of(MechanismField::ContactLossFraction, m @ Mechanism::Smooth) => {
            r.mechanisms[m].contact_loss_fraction = Some(0.0)
        }
        // A run saved before the sleepers' radiation and the pass-by level were reported: nothing
        // (empty spectra and bands, `null` levels), which the page shows as "not in this run".
        Entry::Shared("sleeper_displacement_mean_m2_per_n2" | "sleeper_radiation_efficiency") => {}
        Entry::Shared("tsi_limit_80_kmh_db" | "tsi_limit_250_kmh_db") => {}
        Entry::Of(
            MechanismField::SleeperSoundPower
            | MechanismField::SleeperSoundPowerLevel
            | MechanismField::TotalSoundPowerLevel
            | MechanismField::LwaSleeper
            | MechanismField::LwaTotal,
            _,
        ) => {}
        Entry::Of(f @ (MechanismField::LwaTrainPerMetre | MechanismField::PassByLaeq | MechanismField::Tel), m) => {
            let nothing = Some(Level(f64::NAN));
            let r = &mut r.mechanisms[m];
            match f {
                MechanismField::LwaTrainPerMetre => r.lwa_train_per_metre_db = nothing,
                MechanismField::PassByLaeq => r.pass_by_laeq_db = nothing,
                _ => r.tel_db = nothing,
            }
        }
        _ => return false,
    }
    true
}

impl Serialize for FieldValue<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            FieldValue::Spectrum(v) => v.serialize(s),
            FieldValue::Bands(v) => v.serialize(s),
            FieldValue::Level(x) => x.serialize(s),
            FieldValue::Fraction(x) => x.serialize(s),
        }
    }
}

/// How the report's spectra are written: its PSDs and the other arrays on `frequency_hz` (the
/// shared `frequency_hz`, `roughness_psd_m2_per_hz`, `esd1_mean_m3_per_n2`,
/// `sleeper_displacement_mean_m2_per_n2`, `sleeper_radiation_efficiency`).
pub trait SpectrumForm {
    /// Write `spectrum` under `key`.
    ///
    /// # Errors
    /// The serializer's.
    fn entry<M: SerializeMap>(map: &mut M, key: &str, spectrum: &[f64]) -> Result<(), M::Error>;
}

/// Spectra as sequences of numbers: the JSON form (`impl Serialize for SimulationReport`).
pub struct Sequences;

impl SpectrumForm for Sequences {
    fn entry<M: SerializeMap>(map: &mut M, key: &str, spectrum: &[f64]) -> Result<(), M::Error> {
        map.serialize_entry(key, spectrum)
    }
}

/// The report in its one key order, its spectra written as `F` says (the page's reports take them
/// as typed arrays, src/wasm.rs), everything else as in the JSON form.
pub struct WithSpectra<'a, F>(pub &'a SimulationReport, pub std::marker::PhantomData<F>);

impl<F: SpectrumForm> Serialize for WithSpectra<'_, F> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let r = self.0;
        let entries = entries();
        let mut map = s.serialize_map(Some(entries.len()))?;
        for (key, entry) in &entries {
            match *entry {
                Entry::Shared(k) => match r.shared_spectrum(k) {
                    Some(v) => F::entry(&mut map, k, v)?,
                    None => r.serialize_shared(k, &mut map)?,
                },
                Entry::Of(f, m) => match r.mechanisms[m].get(f) {
                    Some(FieldValue::Spectrum(v)) => F::entry(&mut map, key, v)?,
                    Some(v) => map.serialize_entry(key, &v)?,
                    None => return Err(ser::Error::custom(format!("{key}: mechanism {} has no value", m.key()))),
                },
            }
        }
        map.end()
    }
}

impl Serialize for SimulationReport {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        WithSpectra::<Sequences>(self, std::marker::PhantomData).serialize(s)
    }
}

impl SimulationReport {
    /// The shared arrays on `frequency_hz`, by key.
    fn shared_spectrum(&self, key: &str) -> Option<&[f64]> {
        Some(match key {
            "frequency_hz" => &self.frequency_hz,
            "roughness_psd_m2_per_hz" => &self.roughness_psd_m2_per_hz,
            "esd1_mean_m3_per_n2" => &self.esd1_mean_m3_per_n2,
            "sleeper_displacement_mean_m2_per_n2" => &self.sleeper_displacement_mean_m2_per_n2,
            "sleeper_radiation_efficiency" => &self.sleeper_radiation_efficiency,
            _ => return None,
        })
    }

    fn serialize_shared<M: SerializeMap>(&self, key: &'static str, map: &mut M) -> Result<(), M::Error> {
        match key {
            "tsi_limit_80_kmh_db" => map.serialize_entry(key, &self.tsi_limit_80_kmh_db),
            "tsi_limit_250_kmh_db" => map.serialize_entry(key, &self.tsi_limit_250_kmh_db),
            "third_octave_hz" => map.serialize_entry(key, &self.third_octave_hz),
            "third_octave_nominal_hz" => map.serialize_entry(key, &self.third_octave_nominal_hz),
            "mean_force_n" => map.serialize_entry(key, &self.mean_force_n),
            "wheel_momentum_force_n" => map.serialize_entry(key, &self.wheel_momentum_force_n),
            "max_force_n" => map.serialize_entry(key, &self.max_force_n),
            "min_force_n" => map.serialize_entry(key, &self.min_force_n),
            "static_rail_deflection_m" => map.serialize_entry(key, &self.static_rail_deflection_m),
            "static_compression_m" => map.serialize_entry(key, &self.static_compression_m),
            "max_newton_iterations" => map.serialize_entry(key, &self.max_newton_iterations),
            "noncausal_energy_fraction" => map.serialize_entry(key, &self.noncausal_energy_fraction),
            "time_step_s" => map.serialize_entry(key, &self.time_step_s),
            "recorded_steps" => map.serialize_entry(key, &self.recorded_steps),
            "sleeper_passing_hz" => map.serialize_entry(key, &self.sleeper_passing_hz),
            "pinned_pinned_hz" => map.serialize_entry(key, &self.pinned_pinned_hz),
            "grid" => map.serialize_entry(key, &self.grid),
            "warnings" => map.serialize_entry(key, &self.warnings),
            "excerpt" => map.serialize_entry(key, &self.excerpt),
            _ => unreachable!("ORDER names a shared key {key} that the report does not have"),
        }
    }

    fn read_shared<'de, A: MapAccess<'de>>(&mut self, key: &'static str, map: &mut A) -> Result<(), A::Error> {
        match key {
            "frequency_hz" => self.frequency_hz = map.next_value()?,
            "roughness_psd_m2_per_hz" => self.roughness_psd_m2_per_hz = map.next_value()?,
            "esd1_mean_m3_per_n2" => self.esd1_mean_m3_per_n2 = map.next_value()?,
            "sleeper_displacement_mean_m2_per_n2" => self.sleeper_displacement_mean_m2_per_n2 = map.next_value()?,
            "sleeper_radiation_efficiency" => self.sleeper_radiation_efficiency = map.next_value()?,
            "tsi_limit_80_kmh_db" => self.tsi_limit_80_kmh_db = map.next_value()?,
            "tsi_limit_250_kmh_db" => self.tsi_limit_250_kmh_db = map.next_value()?,
            "third_octave_hz" => self.third_octave_hz = map.next_value()?,
            "third_octave_nominal_hz" => self.third_octave_nominal_hz = map.next_value()?,
            "mean_force_n" => self.mean_force_n = map.next_value()?,
            "wheel_momentum_force_n" => self.wheel_momentum_force_n = map.next_value()?,
            "max_force_n" => self.max_force_n = map.next_value()?,
            "min_force_n" => self.min_force_n = map.next_value()?,
            "static_rail_deflection_m" => self.static_rail_deflection_m = map.next_value()?,
            "static_compression_m" => self.static_compression_m = map.next_value()?,
            "max_newton_iterations" => self.max_newton_iterations = map.next_value()?,
            "noncausal_energy_fraction" => self.noncausal_energy_fraction = map.next_value()?,
            "time_step_s" => self.time_step_s = map.next_value()?,
            "recorded_steps" => self.recorded_steps = map.next_value()?,
            "sleeper_passing_hz" => self.sleeper_passing_hz = map.next_value()?,
            "pinned_pinned_hz" => self.pinned_pinned_hz = map.next_value()?,
            "grid" => self.grid = map.next_value()?,
            "warnings" => self.warnings = map.next_value()?,
            "excerpt" => self.excerpt = map.next_value()?,
            _ => unreachable!("ORDER names a shared key {key} that the report does not have"),
        }
        Ok(())
    }

    /// The report that the reader fills in: every value is overwritten by its key or by
    /// [`set_default`] (the reader refuses a report that lacks a key without a default).
    fn before_reading() -> SimulationReport {
        SimulationReport {
            frequency_hz: Vec::new(),
            roughness_psd_m2_per_hz: Vec::new(),
            esd1_mean_m3_per_n2: Vec::new(),
            sleeper_displacement_mean_m2_per_n2: Vec::new(),
            sleeper_radiation_efficiency: Vec::new(),
            tsi_limit_80_kmh_db: Level(f64::NAN),
            tsi_limit_250_kmh_db: Level(f64::NAN),
            third_octave_hz: Vec::new(),
            third_octave_nominal_hz: Vec::new(),
            mechanisms: PerMechanism::from_fn(|_| MechanismResult {
                force_psd_n2_per_hz: Vec::new(),
                rail_velocity_psd_m2_s2_per_hz: None,
                wheel_velocity_psd_m2_s2_per_hz: None,
                sound_power_w_per_hz: Vec::new(),
                force_level_third_octave_db: Levels::default(),
                rail_velocity_level_third_octave_db: None,
                wheel_velocity_level_third_octave_db: None,
                lw_third_octave_db: Levels::default(),
                lwa_db: Level(f64::NAN),
                lwa_per_metre_db: None,
                contact_loss_fraction: None,
                sleeper_sound_power_w_per_hz: Vec::new(),
                lw_third_octave_sleeper_db: Levels::default(),
                lw_third_octave_total_db: Levels::default(),
                lwa_sleeper_db: Level(f64::NAN),
                lwa_total_db: Level(f64::NAN),
                lwa_train_per_metre_db: None,
                pass_by_laeq_db: None,
                tel_db: None,
            }),
            mean_force_n: 0.0,
            wheel_momentum_force_n: 0.0,
            max_force_n: 0.0,
            min_force_n: 0.0,
            static_rail_deflection_m: 0.0,
            static_compression_m: 0.0,
            max_newton_iterations: 0,
            noncausal_energy_fraction: 0.0,
            time_step_s: 0.0,
            recorded_steps: 0,
            sleeper_passing_hz: 0.0,
            pinned_pinned_hz: 0.0,
            grid: GridReport::default(),
            warnings: Vec::new(),
            excerpt: TimeExcerpt::default(),
        }
    }
}

impl MechanismResult {
    fn read<'de, A: MapAccess<'de>>(&mut self, field: MechanismField, map: &mut A) -> Result<(), A::Error> {
        use MechanismField::*;
        match field {
            ForcePsd => self.force_psd_n2_per_hz = map.next_value()?,
            RailVelocityPsd => self.rail_velocity_psd_m2_s2_per_hz = Some(map.next_value()?),
            WheelVelocityPsd => self.wheel_velocity_psd_m2_s2_per_hz = Some(map.next_value()?),
            SoundPower => self.sound_power_w_per_hz = map.next_value()?,
            ForceLevel => self.force_level_third_octave_db = map.next_value()?,
            RailVelocityLevel => self.rail_velocity_level_third_octave_db = Some(map.next_value()?),
            WheelVelocityLevel => self.wheel_velocity_level_third_octave_db = Some(map.next_value()?),
            SoundPowerLevel => self.lw_third_octave_db = map.next_value()?,
            Lwa => self.lwa_db = map.next_value()?,
            LwaPerMetre => self.lwa_per_metre_db = Some(map.next_value()?),
            ContactLossFraction => self.contact_loss_fraction = Some(map.next_value()?),
            SleeperSoundPower => self.sleeper_sound_power_w_per_hz = map.next_value()?,
            SleeperSoundPowerLevel => self.lw_third_octave_sleeper_db = map.next_value()?,
            TotalSoundPowerLevel => self.lw_third_octave_total_db = map.next_value()?,
            LwaSleeper => self.lwa_sleeper_db = map.next_value()?,
            LwaTotal => self.lwa_total_db = map.next_value()?,
            LwaTrainPerMetre => self.lwa_train_per_metre_db = Some(map.next_value()?),
            PassByLaeq => self.pass_by_laeq_db = Some(map.next_value()?),
            Tel => self.tel_db = Some(map.next_value()?),
        }
        Ok(())
    }
}

impl<'de> Deserialize<'de> for SimulationReport {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<SimulationReport, D::Error> {
        d.deserialize_map(ReportVisitor)
    }
}

/// Reads the keys of [`entries`] in any order, ignores keys it does not know (`params`, `wheel`,
/// `timings_s` of a saved run), and refuses a duplicate or a missing one as serde's derived readers
/// do (naming the first missing key in [`ORDER`]).
struct ReportVisitor;

impl<'de> Visitor<'de> for ReportVisitor {
    type Value = SimulationReport;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("struct SimulationReport")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<SimulationReport, A::Error> {
        let entries = entries();
        let mut seen = vec![false; entries.len()];
        let mut r = SimulationReport::before_reading();
        while let Some(key) = map.next_key::<String>()? {
            let Some(i) = entries.iter().position(|(k, _)| *k == key) else {
                map.next_value::<IgnoredAny>()?;
                continue;
            };
            if std::mem::replace(&mut seen[i], true) {
                return Err(de::Error::custom(format_args!("duplicate field `{key}`")));
            }
            match entries[i].1 {
                Entry::Shared(k) => r.read_shared(k, &mut map)?,
                Entry::Of(f, m) => r.mechanisms[m].read(f, &mut map)?,
            }
        }
        for ((key, entry), _) in entries.iter().zip(&seen).filter(|(_, seen)| !**seen) {
            if !set_default(&mut r, *entry) {
                return Err(de::Error::custom(format_args!("missing field `{key}`")));
            }
        }
        Ok(r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The keys of today's JSON form, in order, written out (not generated) so that a change to the
    /// generation fails here.
    const KEYS: [&str; 84] = [
        "frequency_hz",
        "force_psd_n2_per_hz",
        "rail_velocity_psd_m2_s2_per_hz",
        "wheel_velocity_psd_m2_s2_per_hz",
        "force_psd_smooth_n2_per_hz",
        "roughness_psd_m2_per_hz",
        "force_psd_freq_n2_per_hz",
        "rail_velocity_psd_freq_m2_s2_per_hz",
        "wheel_velocity_psd_freq_m2_s2_per_hz",
        "force_psd_local_n2_per_hz",
        "rail_velocity_psd_local_m2_s2_per_hz",
        "wheel_velocity_psd_local_m2_s2_per_hz",
        "esd1_mean_m3_per_n2",
        "sound_power_time_w_per_hz",
        "sound_power_freq_w_per_hz",
        "sound_power_local_w_per_hz",
        "sound_power_smooth_w_per_hz",
        "third_octave_hz",
        "third_octave_nominal_hz",
        "force_level_third_octave_db",
        "force_level_third_octave_freq_db",
        "force_level_third_octave_local_db",
        "force_level_third_octave_smooth_db",
        "rail_velocity_level_third_octave_db",
        "rail_velocity_level_third_octave_freq_db",
        "wheel_velocity_level_third_octave_db",
        "wheel_velocity_level_third_octave_freq_db",
        "lw_third_octave_time_db",
        "lw_third_octave_freq_db",
        "lw_third_octave_local_db",
        "lw_third_octave_smooth_db",
        "lwa_time_db",
        "lwa_freq_db",
        "lwa_local_db",
        "lwa_smooth_db",
        "lwa_time_per_metre_db",
        "lwa_freq_per_metre_db",
        "mean_force_n",
        "wheel_momentum_force_n",
        "max_force_n",
        "min_force_n",
        "contact_loss_fraction",
        "contact_loss_fraction_smooth",
        "sleeper_displacement_mean_m2_per_n2",
        "sleeper_radiation_efficiency",
        "sound_power_sleeper_time_w_per_hz",
        "sound_power_sleeper_freq_w_per_hz",
        "sound_power_sleeper_local_w_per_hz",
        "sound_power_sleeper_smooth_w_per_hz",
        "lw_third_octave_sleeper_time_db",
        "lw_third_octave_sleeper_freq_db",
        "lw_third_octave_sleeper_local_db",
        "lw_third_octave_sleeper_smooth_db",
        "lw_third_octave_total_time_db",
        "lw_third_octave_total_freq_db",
        "lw_third_octave_total_local_db",
        "lw_third_octave_total_smooth_db",
        "lwa_sleeper_time_db",
        "lwa_sleeper_freq_db",
        "lwa_sleeper_local_db",
        "lwa_sleeper_smooth_db",
        "lwa_total_time_db",
        "lwa_total_freq_db",
        "lwa_total_local_db",
        "lwa_total_smooth_db",
        "lwa_train_time_per_metre_db",
        "pass_by_laeq_db",
        "tel_db",
        "lwa_train_freq_per_metre_db",
        "pass_by_laeq_freq_db",
        "tel_freq_db",
        "tsi_limit_80_kmh_db",
        "tsi_limit_250_kmh_db",
        "static_rail_deflection_m",
        "static_compression_m",
        "max_newton_iterations",
        "noncausal_energy_fraction",
        "time_step_s",
        "recorded_steps",
        "sleeper_passing_hz",
        "grid",
        "pinned_pinned_hz",
        "warnings",
        "excerpt",
    ];

    #[test]
    fn the_generated_keys_are_todays_in_todays_order() {
        let keys: Vec<String> = entries().into_iter().map(|(k, _)| k).collect();
        assert_eq!(keys, KEYS);
    }

    #[test]
    fn order_holds_each_field_of_each_mechanism_once() {
        let e = entries();
        for f in MechanismField::ALL {
            for m in Mechanism::ALL {
                let n = e.iter().filter(|(_, x)| *x == Entry::Of(f, m)).count();
                assert_eq!(n, usize::from(f.reported_by(m)), "{f:?} of {m:?}");
            }
        }
    }
}
