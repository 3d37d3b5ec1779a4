//! Warnings that travel with a result: a run that finished but whose numbers need a caveat (contact
//! loss, a peak force far above the preload, a grid at its numerical limit). They are part of the
//! report (`warnings: [{code, message}]` in the JSON), shown by the page next to the headline, and
//! never dropped by an export.

use serde::{Deserialize, Serialize};

/// One warning: a stable machine-readable `code` and a sentence for a person.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Warning {
    pub code: String,
    pub message: String,
}

/// A number for a sentence: 3 significant digits (`11.97 %` reads as `12 %`, `3.55354` as `3.55`).
pub fn approx(v: f64) -> String {
    if !v.is_finite() || v == 0.0 {
        return crate::input::display_number(v);
    }
    let r: f64 = format!("{v:.2e}").parse().unwrap_or(v);
    if (1e-3..1e6).contains(&r.abs()) {
        format!("{r}")
    } else {
        format!("{r:e}")
    }
}

impl Warning {
    pub fn new(code: &str, message: impl Into<String>) -> Warning {
        Warning { code: code.to_string(), message: message.into() }
    }
}

/// The wheel left the rail for part of the run.
pub const CONTACT_LOSS: &str = "contact_loss";
/// The contact force peaked far above the preload.
pub const PEAK_FORCE: &str = "peak_force";
/// The automatic IRF length reached its maximum before the kernel's tail decayed.
pub const IRF_NOT_DECAYED: &str = "irf_not_decayed";
/// Wheel modes above the loop's dynamic limit were represented by their static compliance.
pub const WHEEL_MODES_QUASI_STATIC: &str = "wheel_modes_quasi_static";
/// The speed is a large fraction of the track's critical speed.
pub const NEAR_CRITICAL_SPEED: &str = "near_critical_speed";
/// The time-domain force exceeds the frequency-domain model by much more than parametric
/// excitation usually adds.
pub const LARGE_TIME_DOMAIN_EXCESS: &str = "large_time_domain_excess";
/// The roughness spectrum does not reach every analysed band at this speed.
pub const ROUGHNESS_RANGE: &str = "roughness_range";
/// The record is too short for the mean force to settle at the preload.
pub const SHORT_RECORD: &str = "short_record";
/// The hysteretic kernel lost a large share of its energy to the causal truncation.
pub const NONCAUSAL_KERNEL: &str = "noncausal_kernel";
