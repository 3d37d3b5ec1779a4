//! Hertzian wheel/rail contact (docs/theory.md §0.3, §4; paper §2.3).
//!
//! The wheel (rolling radius `R_w` in the rolling plane, flat across) meets a rail head that is
//! straight along the rail and has transverse radius `R_r`. Their principal planes coincide, so the
//! relative curvatures are (Johnson, *Contact Mechanics*, 1985, §4.2)
//!
//! `A = 1/(2R_w)` (along the rail), `B = 1/(2R_r)` (across the rail).
//!
//! The contact is an ellipse with semi-axes `a ≥ b` and eccentricity `e² = 1 − b²/a²`; with
//! `A' ≤ B'` the smaller and larger of A, B, the major axis lies along the direction of `A'` and
//! (Johnson eqs. 4.36–4.39)
//!
//! - `B'/A' = [(a/b)² E(e) − K(e)] / [K(e) − E(e)]`, which fixes e;
//! - `A' = p0 b [K(e) − E(e)] / (E* e² a²)`, `P = (2/3)π a b p0`, so `a³ = 3P [K − E]/(2π E* e² A')`;
//! - approach `δ = p0 b K(e)/E* = 3 P K(e) / (2π a E*)`.
//!
//! `E* = E / (2(1 − ν²))` for two bodies of the same steel. Since `a ∝ P^{1/3}`, `δ ∝ P^{2/3}`:
//! `f = C_H δ^{3/2}` with `C_H` independent of the load. K and E are the complete elliptic integrals
//! of the first and second kind of modulus e, computed by the arithmetic–geometric mean
//! ([`complete_elliptic_integrals`]).
//!
//! Sign convention (docs/theory.md §4): the compression δ is positive when wheel and rail overlap, and
//! the contact force f ≥ 0 presses them together; δ ≤ 0 is loss of contact, f = 0.

use std::f64::consts::PI;
use std::fmt;

/// An input the contact functions cannot use, or a solve that did not converge.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum ContactError {
    /// A scalar outside its allowed range (named, with unit).
    InvalidArgument { name: &'static str, unit: &'static str, value: f64, allowed: &'static str },
    /// The contact ellipse is more elongated than the eccentricity solver covers (B'/A' beyond ~1e6).
    TooElongated { curvature_ratio: f64 },
    /// The Newton solve of one time step did not reach the tolerance.
    NotConverged { iterations: usize, last_change_n: f64, tolerance_n: f64 },
}

impl fmt::Display for ContactError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ContactError::InvalidArgument { name, unit, value, allowed } => {
                write!(f, "{name} = {} {unit} is out of range: allowed {allowed}", crate::input::display_number(*value))
            }
            ContactError::TooElongated { curvature_ratio } => write!(
                f,
                "curvature ratio B/A = {} is beyond the eccentricity solver's range (≤ 1e6)",
                crate::input::display_number(*curvature_ratio)
            ),
            ContactError::NotConverged { iterations, last_change_n, tolerance_n } => write!(
                f,
                "contact force did not converge in {iterations} iterations \
                 (last change {last_change_n:e} N, tolerance {tolerance_n:e} N)"
            ),
        }
    }
}

impl std::error::Error for ContactError {}

fn positive(name: &'static str, unit: &'static str, value: f64) -> Result<f64, ContactError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ContactError::InvalidArgument { name, unit, value, allowed: "finite and > 0" })
    }
}

/// Complete elliptic integrals of parameter `m = e²` (modulus e).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EllipticIntegrals {
    /// `K(e) = ∫_0^{π/2} dθ / √(1 − e² sin²θ)`.
    pub k: f64,
    /// `E(e) = ∫_0^{π/2} √(1 − e² sin²θ) dθ`.
    pub e: f64,
    /// `K − E`, computed without cancellation (it is O(e²) for small e).
    pub k_minus_e: f64,
    /// `(K − E)/e²`, finite at e = 0 (= π/4).
    pub k_minus_e_over_m: f64,
}

/// Complete elliptic integrals K, E of parameter `m = e²`, `0 ≤ m < 1`, by the arithmetic–geometric
/// mean (Abramowitz & Stegun 17.6): `a₀ = 1, b₀ = √(1−m), c₀² = m`, `a_{n+1} = (a_n+b_n)/2`,
/// `b_{n+1} = √(a_n b_n)`, `c_{n+1} = c_n²/(4a_{n+1})`; `K = π/(2a_N)`,
/// `K − E = K Σ_{n≥0} 2^{n−1} c_n²`. The recurrence for `c_n` avoids the cancellation of
/// `(a_n − b_n)/2`, so `K − E` and `(K − E)/m` keep full relative precision as m → 0. Accuracy: a
/// few ulps (≤ 1e-15 relative) for `m ≤ 1 − 1e-12`.
///
/// # Errors
/// `m` outside `[0, 1)` or not finite.
pub fn complete_elliptic_integrals(m: f64) -> Result<EllipticIntegrals, ContactError> {
    if !(m.is_finite() && (0.0..1.0).contains(&m)) {
        return Err(ContactError::InvalidArgument {
            name: "m (eccentricity squared)",
            unit: "",
            value: m,
            allowed: "0 ≤ m < 1",
        });
    }
    let mut a = 1.0f64;
    let mut b = (1.0 - m).sqrt();
    // c_1 = (a0 − b0)/2 = m / (2(1 + b0)); track s_n = c_n²/m to get (K − E)/m at m = 0 too.
    let mut c = m / (2.0 * (1.0 + b));
    let mut s_over_m = m / (4.0 * (1.0 + b) * (1.0 + b)); // c_1² / m
    let mut sum_over_m = 0.5; // 2^{-1} c_0²/m
    let mut pow2 = 1.0; // 2^{n-1} for n = 1
    for _ in 0..64 {
        let a_next = 0.5 * (a + b);
        let b_next = (a * b).sqrt();
        sum_over_m += pow2 * s_over_m;
        a = a_next;
        b = b_next;
        if c <= 1e-17 * a {
            break;
        }
        // c_{n+1} = c_n² / (4 a_{n+1}); s_{n+1} = c_{n+1}²/m = s_n c_n² / (16 a_{n+1}²)
        let a_next2 = 0.5 * (a + b);
        let c_next = c * c / (4.0 * a_next2);
        s_over_m = s_over_m * c * c / (16.0 * a_next2 * a_next2);
        c = c_next;
        pow2 *= 2.0;
    }
    let k = PI / (2.0 * a);
    let k_minus_e_over_m = k * sum_over_m;
    let k_minus_e = k_minus_e_over_m * m;
    Ok(EllipticIntegrals { k, e: k - k_minus_e, k_minus_e, k_minus_e_over_m })
}

/// The ratio `B'/A' = (m K − (K − E)) / ((1 − m)(K − E))` of Johnson eq. 4.39 as a function of
/// `m = e²`, written with `(K − E)/m` so that it is exact (= 1) at m = 0.
fn curvature_ratio(m: f64) -> f64 {
    let el = complete_elliptic_integrals(m).expect("0 ≤ m < 1");
    (el.k - el.k_minus_e_over_m) / ((1.0 - m) * el.k_minus_e_over_m)
}

/// The contact ellipse at one load (Johnson §4.2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactEllipse {
    /// Semi-axis along the rail, the rolling direction (m). This is the Hertz half-length `a` of the
    /// analytic contact filter (`roughness`).
    pub half_length_along_rail_m: f64,
    /// Semi-axis across the rail (m).
    pub half_width_across_rail_m: f64,
    /// Maximum contact pressure `p0 = 3P/(2π a b)` (Pa).
    pub max_pressure_pa: f64,
    /// Compression (approach) δ (m).
    pub compression_m: f64,
}

/// Hertz contact of a wheel on a rail head, `f = C_H δ^{3/2}` (docs/theory.md §0.3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HertzContact {
    c_h: f64,
    /// Effective modulus E* (Pa).
    e_star: f64,
    /// Eccentricity squared m = e² = 1 − b²/a².
    m: f64,
    /// Semi-axes at unit load (m/N^{1/3}), along and across the rail.
    along_unit: f64,
    across_unit: f64,
}

impl HertzContact {
    /// The Hertz constant of a wheel of rolling radius `wheel_radius_m` (flat transverse profile) on a
    /// rail head of transverse radius `rail_head_radius_m`, both of steel with Young's modulus
    /// `youngs_modulus_pa` (Pa) and Poisson's ratio `poisson_ratio` (–), by Johnson's elliptic
    /// solution (module docs). Defaults of docs/theory.md §0.3 (210 GPa, 0.3, 0.46 m, 0.30 m) give
    /// `C_H ≈ 9.44e10 N/m^1.5`.
    ///
    /// # Errors
    /// A non-positive or non-finite modulus or radius; ν outside [0, 0.5); a ratio of curvatures
    /// beyond 1e6 ([`ContactError::TooElongated`]).
    pub fn new(
        youngs_modulus_pa: f64,
        poisson_ratio: f64,
        wheel_radius_m: f64,
        rail_head_radius_m: f64,
    ) -> Result<Self, ContactError> {
        positive("youngs_modulus", "Pa", youngs_modulus_pa)?;
        positive("wheel_radius", "m", wheel_radius_m)?;
        positive("rail_head_radius", "m", rail_head_radius_m)?;
        if !(poisson_ratio.is_finite() && (0.0..0.5).contains(&poisson_ratio)) {
            return Err(ContactError::InvalidArgument {
                name: "poisson_ratio",
                unit: "",
                value: poisson_ratio,
                allowed: "0 ≤ ν < 0.5",
            });
        }
        let e_star = youngs_modulus_pa / (2.0 * (1.0 - poisson_ratio * poisson_ratio));
        Self::from_curvatures(e_star, 0.5 / wheel_radius_m, 0.5 / rail_head_radius_m)
    }

    /// As [`HertzContact::new`] from the effective modulus `E*` (Pa) and the relative curvatures
    /// along (`a_along_rail`, 1/m) and across (`b_across_rail`, 1/m) the rail.
    ///
    /// # Errors
    /// Non-positive inputs; a curvature ratio beyond 1e6.
    pub fn from_curvatures(e_star: f64, a_along_rail: f64, b_across_rail: f64) -> Result<Self, ContactError> {
        positive("effective_modulus", "Pa", e_star)?;
        positive("curvature_along_rail", "1/m", a_along_rail)?;
        positive("curvature_across_rail", "1/m", b_across_rail)?;
        let (a_small, b_large) =
            if a_along_rail <= b_across_rail { (a_along_rail, b_across_rail) } else { (b_across_rail, a_along_rail) };
        let target = b_large / a_small;
        // Bisection on m in [0, m_hi]: the ratio increases monotonically from 1 at m = 0.
        let m_hi = 1.0 - 1e-13;
        if target > curvature_ratio(m_hi) || target > 1e6 {
            return Err(ContactError::TooElongated { curvature_ratio: target });
        }
        let (mut lo, mut hi) = (0.0f64, m_hi);
        if target - 1.0 <= 4.0 * f64::EPSILON {
            hi = 0.0;
        }
        while hi - lo > 1e-17 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if curvature_ratio(mid) < target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let m = 0.5 * (lo + hi);
        let el = complete_elliptic_integrals(m)?;
        // Unit load P = 1 N: a³ = 3 (K − E)/m / (2π E* A'), δ = 3K/(2π a E*).
        let major = (3.0 * el.k_minus_e_over_m / (2.0 * PI * e_star * a_small)).cbrt();
        let minor = major * (1.0 - m).sqrt();
        let delta1 = 3.0 * el.k / (2.0 * PI * major * e_star);
        let c_h = delta1.powf(-1.5);
        let (along_unit, across_unit) = if a_along_rail <= b_across_rail { (major, minor) } else { (minor, major) };
        Ok(HertzContact { c_h, e_star, m, along_unit, across_unit })
    }

    /// The Hertz constant `C_H` (N/m^1.5).
    pub fn constant(&self) -> f64 {
        self.c_h
    }

    /// Effective modulus `E* = E/(2(1 − ν²))` (Pa).
    pub fn effective_modulus(&self) -> f64 {
        self.e_star
    }

    /// Eccentricity squared `e² = 1 − b²/a²` of the contact ellipse (–), independent of the load.
    pub fn eccentricity_squared(&self) -> f64 {
        self.m
    }

    /// Hertz law `f = C_H max(δ, 0)^{3/2}` (N) for a compression δ (m); 0 for δ ≤ 0 (loss of contact).
    pub fn force(&self, compression_m: f64) -> f64 {
        if compression_m > 0.0 {
            self.c_h * compression_m * compression_m.sqrt()
        } else {
            0.0
        }
    }

    /// Inverse Hertz law `δ = (f/C_H)^{2/3}` (m) for a force f ≥ 0 (N); 0 for f ≤ 0.
    pub fn compression(&self, force_n: f64) -> f64 {
        if force_n > 0.0 {
            (force_n / self.c_h).powf(2.0 / 3.0)
        } else {
            0.0
        }
    }

    /// Linearised contact stiffness at load P: `k_H = df/dδ = 1.5 C_H^{2/3} P^{1/3}` (N/m)
    /// (docs/theory.md §0.3; ≈ 1.37 GN/m at 85 kN for the defaults). 0 for P ≤ 0.
    pub fn linear_stiffness(&self, load_n: f64) -> f64 {
        if load_n > 0.0 {
            1.5 * self.c_h.powf(2.0 / 3.0) * load_n.cbrt()
        } else {
            0.0
        }
    }

    /// The contact ellipse at load P (N): semi-axes `∝ P^{1/3}`, `p0 = 3P/(2πab)`, δ.
    /// A load P ≤ 0 gives a zero ellipse.
    pub fn ellipse(&self, load_n: f64) -> ContactEllipse {
        if load_n <= 0.0 {
            return ContactEllipse {
                half_length_along_rail_m: 0.0,
                half_width_across_rail_m: 0.0,
                max_pressure_pa: 0.0,
                compression_m: 0.0,
            };
        }
        let s = load_n.cbrt();
        let a = self.along_unit * s;
        let b = self.across_unit * s;
        ContactEllipse {
            half_length_along_rail_m: a,
            half_width_across_rail_m: b,
            max_pressure_pa: 3.0 * load_n / (2.0 * PI * a * b),
            compression_m: self.compression(load_n),
        }
    }

    /// Solve the contact force of one time step (docs/theory.md §4).
    ///
    /// The compression depends on the unknown current force through the instantaneous compliances
    /// of rail and wheel: `δ = δ_free − α0 f`, where `δ_free` (m) is the compression if the current
    /// force were zero (history parts of all convolutions, the rigid-mass motion and the roughness)
    /// and `α0 ≥ 0` (m/N) the sum of the lag-0 compliances. The step solves
    ///
    /// `f = C_H max(δ_free − α0 f, 0)^{3/2}`.
    ///
    /// For `δ_free ≤ 0` the answer is `f = 0` (loss of contact, zero iterations). Otherwise the
    /// unknown is δ: `h(δ) = δ + α0 C_H δ^{3/2} − δ_free = 0` is increasing and convex on `δ ≥ 0`,
    /// with `h(0) < 0 ≤ h(δ_free)`, so Newton's method started anywhere in `(0, δ_free]` stays in that
    /// interval and converges monotonically after at most one step (global convergence for every
    /// `α0 ≥ 0`); a bisection fallback guards against a non-finite step. The start is the guessed
    /// compression `guess_compression_m` clipped to `(0, δ_free]` (the previous step's compression is
    /// a good guess, and carrying it spares the power `(f/C_H)^{2/3}`, a library call in wasm, at every
    /// step), else `δ_free`. Iteration stops when, between iterates, the force changes by at most
    /// `max(tolerance_n, 4ε f)` (N; the ε floor keeps a tolerance below round-off from failing) and
    /// the compression by at most `1e-12 δ_free` (so that a force far below `tolerance_n`, as in
    /// near-loss of contact, is still solved, not just bounded); docs/theory.md suggests
    /// `tolerance_n = 1e-9 · P`.
    ///
    /// # Errors
    /// A non-finite `δ_free`, a negative or non-finite `α0`, a non-positive tolerance or zero
    /// `max_iterations` ([`ContactError::InvalidArgument`]); [`ContactError::NotConverged`] if the
    /// tolerance is not reached within `max_iterations` Newton steps.
    pub fn solve_step(
        &self,
        free_compression_m: f64,
        compliance_m_per_n: f64,
        guess_compression_m: Option<f64>,
        tolerance_n: f64,
        max_iterations: usize,
    ) -> Result<StepSolution, ContactError> {
        if !free_compression_m.is_finite() {
            return Err(ContactError::InvalidArgument {
                name: "free_compression",
                unit: "m",
                value: free_compression_m,
                allowed: "finite",
            });
        }
        if !(compliance_m_per_n.is_finite() && compliance_m_per_n >= 0.0) {
            return Err(ContactError::InvalidArgument {
                name: "compliance",
                unit: "m/N",
                value: compliance_m_per_n,
                allowed: "finite and ≥ 0",
            });
        }
        positive("tolerance", "N", tolerance_n)?;
        if max_iterations == 0 {
            return Err(ContactError::InvalidArgument {
                name: "max_iterations", unit: "", value: 0.0, allowed: "≥ 1"
            });
        }
        let d_free = free_compression_m;
        if d_free <= 0.0 {
            return Ok(StepSolution { force_n: 0.0, compression_m: d_free, iterations: 0, in_contact: false });
        }
        let alpha = compliance_m_per_n;
        if alpha == 0.0 {
            return Ok(StepSolution {
                force_n: self.force(d_free),
                compression_m: d_free,
                iterations: 0,
                in_contact: true,
            });
        }
        let g = alpha * self.c_h;
        let h = |d: f64| d + g * d * d.sqrt() - d_free;
        let mut delta = match guess_compression_m {
            Some(d) if d.is_finite() && d > 0.0 => d.min(d_free),
            _ => d_free,
        };
        let (mut lo, mut hi) = (0.0f64, d_free);
        let mut force = self.force(delta);
        let mut last_change = f64::INFINITY;
        for it in 1..=max_iterations {
            let r = h(delta);
            if r > 0.0 {
                hi = hi.min(delta);
            } else {
                lo = lo.max(delta);
            }
            let slope = 1.0 + 1.5 * g * delta.sqrt();
            let mut next = delta - r / slope;
            if !(next.is_finite() && next > lo && next <= hi) {
                next = 0.5 * (lo + hi);
            }
            let next_force = self.force(next);
            last_change = (next_force - force).abs();
            let delta_change = (next - delta).abs();
            delta = next;
            force = next_force;
            if last_change <= tolerance_n.max(4.0 * f64::EPSILON * force) && delta_change <= 1e-12 * d_free {
                return Ok(StepSolution { force_n: force, compression_m: delta, iterations: it, in_contact: true });
            }
        }
        Err(ContactError::NotConverged { iterations: max_iterations, last_change_n: last_change, tolerance_n })
    }
}

/// The result of [`HertzContact::solve_step`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepSolution {
    /// Contact force f ≥ 0 (N).
    pub force_n: f64,
    /// Compression δ (m); `δ_free` itself (≤ 0) when contact is lost.
    pub compression_m: f64,
    /// Newton iterations used (0 for loss of contact or α0 = 0).
    pub iterations: usize,
    /// False when `δ_free ≤ 0` (f = 0).
    pub in_contact: bool,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elliptic_integrals_at_zero_are_quarter_pi() {
        let el = complete_elliptic_integrals(0.0).unwrap();
        assert!((el.k - PI / 2.0).abs() < 1e-15);
        assert!((el.e - PI / 2.0).abs() < 1e-15);
        assert!((el.k_minus_e_over_m - PI / 4.0).abs() < 1e-15);
        assert!(complete_elliptic_integrals(1.0).is_err());
    }
}
