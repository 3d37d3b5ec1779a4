//! Sound radiated by the rail's vertical vibration (paper eqs. 8–9; docs/theory.md §7).
//!
//! Per wheel, `W(f) = ρ0 c0 σ(f) w ω² S_FF(f) ESD1(f)` (W/Hz): the contact-force PSD `S_FF` (N²/Hz)
//! times the rail's vibration energy per unit force integrated along the rail, `ESD1` (m³/N²,
//! eq. 2), turned into radiated power through the foot width w (m) and the radiation efficiency σ.
//! The paper's eq. 9 divides by `v·T_p`, with `T_p = train_length/v` the pass-by time: the power per
//! metre of track averaged over a pass-by, `W/train_length` (W/(Hz·m)).

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Radiation-efficiency model (docs/theory.md §0.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Efficiency {
    /// Equivalent oscillating cylinder of radius w/2 (2-D dipole): `σ = 2/(π ka |H1⁽¹⁾'(ka)|²)`.
    Cylinder,
    /// σ = 1.
    Unity,
}

/// Air and radiation parameters (docs/theory.md §0.3 defaults).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RadiationParams {
    /// `cylinder` (default) or `unity`.
    pub efficiency: Efficiency,
    /// Air density ρ0 (kg/m³). docs/theory.md §0.3: 1.21.
    pub air_density_kg_m3: f64,
    /// Speed of sound c0 (m/s). docs/theory.md §0.3: 343.
    pub sound_speed_m_s: f64,
    /// Train length for the pass-by average of eq. 9 (m). Not in the paper: 200 m (an 8-car
    /// high-speed train) is the default.
    pub train_length_m: f64,
}

impl Default for RadiationParams {
    fn default() -> Self {
        Self {
            efficiency: Efficiency::Cylinder,
            air_density_kg_m3: 1.21,
            sound_speed_m_s: 343.0,
            train_length_m: 200.0,
        }
    }
}

/// Radiation efficiency σ (–) at `frequency_hz` of a rail of radiating width `width_m`, with sound
/// speed `c0` (m/s). For the cylinder, `σ → 1` for ka ≫ 1 and `σ ≈ π(ka)³/2` for ka ≪ 1.
pub fn radiation_efficiency(kind: Efficiency, frequency_hz: f64, width_m: f64, c0: f64) -> f64 {
    match kind {
        Efficiency::Unity => 1.0,
        Efficiency::Cylinder => {
            let x = 2.0 * PI * frequency_hz / c0 * 0.5 * width_m;
            if x <= 0.0 {
                return 0.0;
            }
            // H1'(x) = H0(x) − H1(x)/x with H_n = J_n + i Y_n.
            let re = libm::j0(x) - libm::j1(x) / x;
            let im = libm::y0(x) - libm::y1(x) / x;
            2.0 / (PI * x * (re * re + im * im))
        }
    }
}

/// Sound power spectral density per wheel (W/Hz) at `frequency_hz` from the force PSD (N²/Hz) and
/// `ESD1` (m³/N²) (paper eq. 9 without the pass-by average).
pub fn sound_power_density(p: &RadiationParams, width_m: f64, frequency_hz: f64, force_psd: f64, esd1: f64) -> f64 {
    let omega = 2.0 * PI * frequency_hz;
    let sigma = radiation_efficiency(p.efficiency, frequency_hz, width_m, p.sound_speed_m_s);
    p.air_density_kg_m3 * p.sound_speed_m_s * sigma * width_m * omega * omega * force_psd * esd1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cylinder_efficiency_has_the_dipole_limits() {
        let (w, c0) = (0.15, 343.0);
        // ka = 0.01: σ ≈ π(ka)³/2 within 1 %.
        let f = 0.01 * c0 / (PI * w);
        let s = radiation_efficiency(Efficiency::Cylinder, f, w, c0);
        let want = PI * 0.01f64.powi(3) / 2.0;
        assert!((s / want - 1.0).abs() < 0.01, "{s} vs {want}");
        // ka = 50: σ within 2 % of 1.
        let f = 50.0 * c0 / (PI * w);
        let s = radiation_efficiency(Efficiency::Cylinder, f, w, c0);
        assert!((s - 1.0).abs() < 0.02, "{s}");
    }
}
