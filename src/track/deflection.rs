//! The rail's deflection line around the wheel, for the page's rolling animation (docs/theory.md §1.12).
//!
//! The simulation gives the rail displacement only under the wheel, `u_r(t)`. Around it the page
//! draws the **quasi-static deflection line** of the elastic track under a point load at the wheel's
//! position `x_w`,
//!
//! `w(x_w + d, t) = u_r(t) · S(d; ξ)`,  `S(d; ξ) = G₀(x_w + d | x_w) / G₀(x_w | x_w)`,  `ξ = x_w mod L`,
//!
//! where `G₀` is the periodic track's Green's function (module [`super`], paper eq. 1) at
//! [`QUASI_STATIC_FREQUENCY_HZ`] with every loss factor set to zero. So the line passes exactly through
//! the computed displacement under the wheel and has, away from it, the shape a static load makes on
//! these supports. That shape is right while the wheel is slow compared with the track's slowest
//! bending wave, `v ≪ c_min = (4 s EI / m²)^{1/4}` (s = static support stiffness per metre, m = rail
//! plus sleeper mass per metre); [`DeflectionTable::critical_speed_m_s`] is that speed, which the page
//! shows beside the animation.
//!
//! The static stiffness the wheel sees, `k(ξ) = 1/G₀(ξ|ξ)`, is stiffest above a sleeper and softest at
//! mid-span; its variation along the bay is the parametric excitation (docs/theory.md §2.1).

use super::Track;
use crate::params::{DampingModel, Params};

/// Frequency (Hz) at which the Green's function stands for the static one: support inertia there is
/// `M_s ω²/K_b ≈ 6·10⁻⁵` of the ballast stiffness for Table 1, and the free-beam closed forms still
/// cancel only to ~10⁻¹² (they cancel badly at f → 0).
pub const QUASI_STATIC_FREQUENCY_HZ: f64 = 1.0;
/// Bays either side of the wheel that the line covers; the static line has decayed to
/// `e^{−β·3L}` ≈ 4 % of its peak there for Table 1 (β ≈ 1.8 /m).
pub const HALF_SPAN_BAYS: usize = 3;

/// The normalised deflection lines `S(d; ξ_q)` at `positions_per_bay` wheel positions
/// `ξ_q = qL/Q` in the bay and offsets `d_j` over ± [`HALF_SPAN_BAYS`] bays, and the static point
/// compliance `G₀(ξ_q|ξ_q)` (m/N).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DeflectionTable {
    /// Sleeper spacing L (m).
    pub spacing_m: f64,
    /// Offsets d from the wheel (m), increasing, symmetric, with d = 0 among them.
    pub offsets_m: Vec<f64>,
    /// Wheel positions ξ_q in the bay (m), `qL/Q`; ξ = 0 is above a sleeper.
    pub positions_m: Vec<f64>,
    /// `shape[q][j] = S(d_j; ξ_q)` (–): 1 at d = 0.
    pub shape: Vec<Vec<f64>>,
    /// Static point compliance under the wheel `G₀(ξ_q|ξ_q)` (m/N).
    pub point_compliance_m_per_n: Vec<f64>,
    /// `c_min` (m/s) of the module docs.
    pub critical_speed_m_s: f64,
}

impl DeflectionTable {
    /// The table of `params`' track with `positions_per_bay` wheel positions and `points_per_bay`
    /// offsets per bay (both ≥ 1; the page uses 32 and 24).
    pub fn new(params: &Params, positions_per_bay: usize, points_per_bay: usize) -> DeflectionTable {
        let q_count = positions_per_bay.max(1);
        let per_bay = points_per_bay.max(1);
        let track = elastic(&Track::new(params));
        let l = track.spacing_m();
        let table = track.at(QUASI_STATIC_FREQUENCY_HZ).floquet(HALF_SPAN_BAYS + 1);
        let half = (HALF_SPAN_BAYS * per_bay) as i64;
        let offsets_m: Vec<f64> = (-half..=half).map(|j| j as f64 * l / per_bay as f64).collect();
        let positions_m: Vec<f64> = (0..q_count).map(|q| q as f64 * l / q_count as f64).collect();
        let mut shape = Vec::with_capacity(q_count);
        let mut point = Vec::with_capacity(q_count);
        for &xi in &positions_m {
            let g0 = table.green(xi, xi).re;
            shape.push(offsets_m.iter().map(|&d| table.green(xi + d, xi).re / g0).collect());
            point.push(g0);
        }
        DeflectionTable {
            spacing_m: l,
            offsets_m,
            positions_m,
            shape,
            point_compliance_m_per_n: point,
            critical_speed_m_s: critical_speed_m_s(params),
        }
    }
}

/// Loss factor (–) that stands for zero: the lattice sums of §1.4 need the free beam's propagating
/// wave to decay, and `Re 1/(1 + iη) = 1 − O(η²)` leaves 10⁻⁶ of the elastic line.
pub const ELASTIC_LOSS_FACTOR: f64 = 1e-3;

/// The track with its loss factors set to [`ELASTIC_LOSS_FACTOR`] (the static limit of either damping
/// law; the hysteretic law has none of its own).
fn elastic(track: &Track) -> Track {
    let mut t = track.clone();
    t.rail.loss_factor = ELASTIC_LOSS_FACTOR;
    t.support.pad_loss_factor = ELASTIC_LOSS_FACTOR;
    t.support.ballast_loss_factor = ELASTIC_LOSS_FACTOR;
    t.damping.model = DampingModel::Hysteretic;
    t
}

/// `c_min = (4 s EI / m²)^{1/4}` (m/s): the minimum phase speed of bending waves on a beam on an
/// elastic foundation of stiffness `s = (K_p K_b/(K_p + K_b))/L` per metre and mass `m = m_r + M_s/L`
/// per metre: the critical speed of a beam on an elastic foundation (docs/theory.md §1.12). The mass includes the sleepers, which lowers `c_min`:
/// the estimate errs on the side of warning.
pub fn critical_speed_m_s(params: &Params) -> f64 {
    let s = &params.support;
    let support = s.pad_stiffness_n_m * s.ballast_stiffness_n_m / (s.pad_stiffness_n_m + s.ballast_stiffness_n_m);
    let foundation = support / s.spacing_m;
    let ei = params.rail.youngs_modulus_pa * params.rail.moment_of_inertia_m4;
    let m = params.rail.mass_per_length_kg_m + s.sleeper_mass_kg / s.spacing_m;
    (4.0 * foundation * ei / (m * m)).powf(0.25)
}
