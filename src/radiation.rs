//! Sound radiated by the rail's vertical vibration (paper eqs. 8–9; docs/theory.md §7).
//!
//! Per wheel, `W(f) = ρ0 c0 σ(f) w ω² S_FF(f) ESD1(f)` (W/Hz): the contact-force PSD `S_FF` (N²/Hz)
//! times the rail's vibration energy per unit force integrated along the rail, `ESD1` (m³/N²,
//! eq. 2), turned into radiated power through the foot width w (m) and the radiation efficiency σ.
//! The paper's eq. 9 divides by `v·T_p`, with `T_p = train_length/v` the pass-by time: the power per
//! metre of track averaged over a pass-by, `W/train_length` (W/(Hz·m)).
//!
//! The sleepers radiate beside the rail (docs/theory.md §7.4): per wheel,
//! `W_s(f) = ρ0 c0 σ_s(f) A_s ω² S_FF(f) |T_s|² Σ_n |G(nL|x0)|²` (W/Hz), the half-sleeper's top face
//! `A_s = ℓ_s b_s` moving as a rigid piston in the ballast's plane with the sleeper displacement
//! `T_s G(nL|x0)` per unit force, and `σ_s` the radiation efficiency of a rigid rectangular piston in
//! an infinite baffle ([`baffled_rectangle_efficiency`]).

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
    /// Radiating length of a half sleeper, along the sleeper (m). docs/theory.md §0.3: 1.3 (half of
    /// a 2.6 m monoblock concrete sleeper).
    pub sleeper_length_m: f64,
    /// Radiating width of a sleeper, along the rail (m). docs/theory.md §0.3: 0.25.
    pub sleeper_width_m: f64,
}

impl Default for RadiationParams {
    fn default() -> Self {
        Self {
            efficiency: Efficiency::Cylinder,
            air_density_kg_m3: 1.21,
            sound_speed_m_s: 343.0,
            train_length_m: 200.0,
            sleeper_length_m: 1.3,
            sleeper_width_m: 0.25,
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
    let sigma = radiation_efficiency(p.efficiency, frequency_hz, width_m, p.sound_speed_m_s);
    sound_power_density_with(p, width_m, frequency_hz, sigma, force_psd, esd1)
}

/// [`sound_power_density`] with the rail's radiation efficiency `sigma` (–) given, for a run that
/// evaluates several force spectra on one frequency grid (its σ computed once per frequency).
pub fn sound_power_density_with(
    p: &RadiationParams,
    width_m: f64,
    frequency_hz: f64,
    sigma: f64,
    force_psd: f64,
    esd1: f64,
) -> f64 {
    let omega = 2.0 * PI * frequency_hz;
    p.air_density_kg_m3 * p.sound_speed_m_s * sigma * width_m * omega * omega * force_psd * esd1
}

/// Radiation efficiency (–) of a rigid rectangular piston `length_m × width_m` in an infinite rigid
/// baffle at `frequency_hz`, sound speed `c0` (m/s) (docs/theory.md §7.4):
/// `σ = (2k²/(π a b)) ∫_0^a ∫_0^b (a − u)(b − v) sin(kr)/(kr) du dv`, `r = √(u² + v²)`, from the
/// Rayleigh integral's real part `(k²/(2πS)) ∫_S ∫_S sin(kR)/(kR) dS dS'`. In polar coordinates the
/// radial integral is closed: `σ = (2k/(π a b)) ∫_0^{π/2} [ab I₀ − (a sin θ + b cos θ) I₁ + sin θ cos θ I₂] dθ`
/// with `I_n = ∫_0^{R(θ)} rⁿ sin(kr) dr`, `R = a/cos θ` below `θ_c = atan(b/a)` and `b/sin θ` above;
/// the θ integral by a composite 8-point Gauss–Legendre rule with panels over which kR changes by at
/// most π/2. `σ ≈ k²ab/(2π)` for `k√(ab) ≪ 1` and `σ → 1` for `ka, kb ≫ 1`.
pub fn baffled_rectangle_efficiency(frequency_hz: f64, length_m: f64, width_m: f64, c0: f64) -> f64 {
    let k = 2.0 * PI * frequency_hz / c0;
    let (a, b) = (length_m, width_m);
    if !(k > 0.0 && a > 0.0 && b > 0.0) {
        return 0.0;
    }
    // I_n(R) k^{n+1}, from x = kR; by their series where the closed forms cancel.
    let moments = |x: f64| -> [f64; 3] {
        if x < 1e-2 {
            let x2 = x * x;
            [x2 / 2.0 * (1.0 - x2 / 12.0), x2 * x / 3.0 * (1.0 - x2 / 10.0), x2 * x2 / 4.0 * (1.0 - x2 / 18.0)]
        } else {
            let (sn, cs) = x.sin_cos();
            [1.0 - cs, sn - x * cs, 2.0 * x * sn - (x * x - 2.0) * cs - 2.0]
        }
    };
    let integrand = |theta: f64| -> f64 {
        let (sn, cs) = theta.sin_cos();
        let r = if theta < (b / a).atan() { a / cs } else { b / sn };
        let m = moments(k * r);
        a * b * m[0] / k - (a * sn + b * cs) * m[1] / (k * k) + sn * cs * m[2] / (k * k * k)
    };
    let theta_c = (b / a).atan();
    let diagonal = (a * a + b * b).sqrt();
    // kR runs from ka to k·diagonal on [0, θ_c] and from k·diagonal down to kb on [θ_c, π/2].
    let panels = |span: f64| ((k * span / (0.5 * PI)).ceil() as usize).max(2);
    let mut sum = 0.0;
    for (lo, hi, n) in [(0.0, theta_c, panels(diagonal - a)), (theta_c, 0.5 * PI, panels(diagonal - b))] {
        let h = (hi - lo) / n as f64;
        for p in 0..n {
            let x0 = lo + p as f64 * h;
            sum += crate::numerics::integrate_gauss_legendre_8(integrand, x0, x0 + h);
        }
    }
    2.0 * k / (PI * a * b) * sum
}

/// [`baffled_rectangle_efficiency`] at each of `frequencies_hz`, interpolated linearly in ln f
/// between 64 log-spaced points per octave spanning them (the exact value at the points; between
/// them within 1e-3 of σ, `tests`), since the exact value costs ~k·diagonal evaluations a frequency.
pub fn baffled_rectangle_efficiencies(frequencies_hz: &[f64], length_m: f64, width_m: f64, c0: f64) -> Vec<f64> {
    let positive = frequencies_hz.iter().copied().filter(|f| *f > 0.0);
    let (lo, hi) = positive.fold((f64::INFINITY, 0.0f64), |(lo, hi), f| (lo.min(f), hi.max(f)));
    if hi <= 0.0 {
        return vec![0.0; frequencies_hz.len()];
    }
    let points = ((hi / lo).log2() * 64.0).ceil() as usize + 2;
    let grid = crate::track::log_grid(lo, hi.max(lo * 1.0001), points);
    let sigma: Vec<f64> = grid.iter().map(|&f| baffled_rectangle_efficiency(f, length_m, width_m, c0)).collect();
    frequencies_hz
        .iter()
        .map(|&f| {
            if f <= 0.0 {
                return 0.0;
            }
            let i = grid.partition_point(|&g| g <= f).clamp(1, grid.len() - 1);
            let t = ((f / grid[i - 1]).ln() / (grid[i] / grid[i - 1]).ln()).clamp(0.0, 1.0);
            sigma[i - 1] * (1.0 - t) + sigma[i] * t
        })
        .collect()
}

/// Sleeper sound power spectral density per wheel (W/Hz) at `frequency_hz` from the force PSD
/// (N²/Hz) and the sleepers' squared displacement summed over the supports per unit force squared
/// (m²/N², [`crate::track::energy::Esd1Table::sleeper_displacement_at`]), with the efficiency `sigma`
/// of [`baffled_rectangle_efficiency`] (docs/theory.md §7.4).
pub fn sleeper_sound_power_density(
    p: &RadiationParams,
    frequency_hz: f64,
    sigma: f64,
    force_psd: f64,
    sleeper_displacement: f64,
) -> f64 {
    let omega = 2.0 * PI * frequency_hz;
    let area = p.sleeper_length_m * p.sleeper_width_m;
    p.air_density_kg_m3 * p.sound_speed_m_s * sigma * area * omega * omega * force_psd * sleeper_displacement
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

    /// The baffled rectangle against its two limits and against a brute-force double sum over
    /// surface elements of the Rayleigh integral's real part, `(k²/(2πS)) ΣΣ sinc(kR) ΔS ΔS'`.
    #[test]
    fn baffled_rectangle_efficiency_has_its_limits_and_matches_a_double_sum() {
        let (a, b, c0): (f64, f64, f64) = (1.3, 0.25, 343.0);
        // k√(ab) = 0.01: σ = k²ab/(2π) within 1e-4.
        let k = 0.01 / (a * b).sqrt();
        let f = k * c0 / (2.0 * PI);
        let want = k * k * a * b / (2.0 * PI);
        let got = baffled_rectangle_efficiency(f, a, b, c0);
        assert!((got / want - 1.0).abs() < 1e-4, "{got} vs {want}");
        // kb = 200: within 1 % of 1.
        let f = 200.0 / b * c0 / (2.0 * PI);
        let got = baffled_rectangle_efficiency(f, a, b, c0);
        assert!((got - 1.0).abs() < 0.01, "{got}");
        // Double sum of element midpoints, 130 × 25 elements of 1 cm (≤ λ/13 at 2 kHz).
        let (na, nb) = (130usize, 25usize);
        let (da, db) = (a / na as f64, b / nb as f64);
        let pts: Vec<(f64, f64)> =
            (0..na).flat_map(|i| (0..nb).map(move |j| ((i as f64 + 0.5) * da, (j as f64 + 0.5) * db))).collect();
        for f in [100.0, 400.0, 2000.0] {
            let k = 2.0 * PI * f / c0;
            let mut sum = 0.0;
            for &(x, y) in &pts {
                for &(x2, y2) in &pts {
                    let kr = k * ((x - x2).powi(2) + (y - y2).powi(2)).sqrt();
                    sum += if kr == 0.0 { 1.0 } else { kr.sin() / kr };
                }
            }
            let area = a * b;
            let brute = k * k / (2.0 * PI * area) * sum * (da * db).powi(2);
            let got = baffled_rectangle_efficiency(f, a, b, c0);
            assert!((got / brute - 1.0).abs() < 2e-3, "{f} Hz: {got} vs double sum {brute}");
        }
        // The interpolated values between the table's points, against the exact ones.
        let f: Vec<f64> = (1..=2000).map(|i| i as f64 * 4.1).collect();
        let interpolated = baffled_rectangle_efficiencies(&f, a, b, c0);
        for (f, s) in f.iter().zip(interpolated) {
            let exact = baffled_rectangle_efficiency(*f, a, b, c0);
            assert!((s - exact).abs() < 1e-3 * exact.max(1e-3), "{f} Hz: {s} vs {exact}");
        }
    }
}
