//! The time-stepping loop: a wheel rolling at speed v over the periodically supported rail
//! (paper §2.3, eqs. 5–7; docs/theory.md §4).
//!
//! # Scheme
//! Time `t_k = kΔt` with `Δt = L/(v·steps_per_bay)`, so that the load position repeats every bay.
//! The contact force is held linear between samples (first-order hold), which makes every part of
//! the system an exact discrete recursion or convolution in which the *current* force acts on the
//! current displacements:
//!
//! - rail under the wheel: `y_r(k) = Σ_{m≥0} w(m; ξ_{k−m}) f_{k−m}`, with the causal FOH kernel of
//!   [`crate::track::moving`] interpolated trigonometrically (it is periodic in ξ) between its
//!   tabulated load positions;
//! - wheel rigid mass `M_w ÿ_m = P − f` integrated exactly for a linear force over the step;
//! - elastic wheel modes by their exact FOH recursion ([`crate::wheel`]).
//!
//! Splitting each into a history part and the lag-0 compliance gives, per step,
//! `δ(f) = δ_free − α_0 f` with `α_0 = w(0; ξ_k) + α_w0 + Δt²/(6M_w)`, and the Hertz law
//! `f = C_H max(δ, 0)^{3/2}` (eq. 7) is solved for f by safeguarded Newton iteration
//! ([`crate::contact::HertzContact::solve_step`]).
//!
//! # Start and run-in
//! Before t = 0 a static load f = P has always been rolling (the convolution history is P), the
//! wheel is at rest at the static compression. The first `run_in_bays` bays are discarded.

use crate::error::Error;
use crate::model::Model;
use crate::track::moving::{MovingIrfKey, MovingIrfTable};
use crate::wheel::{ElasticWheelStepper, RigidWheelStepper};

/// Newton tolerance on the contact force (N): 1e-9 of the preload.
pub const FORCE_TOLERANCE_RELATIVE: f64 = 1e-9;
/// Newton iterations allowed per step before the run is reported as non-convergent.
pub const MAX_NEWTON_ITERATIONS: usize = 60;

/// Time histories of one run, sampled every Δt after the run-in.
#[derive(Clone, Debug)]
pub struct History {
    /// Time step Δt (s).
    pub time_step_s: f64,
    /// Contact force f (N).
    pub force_n: Vec<f64>,
    /// Rail displacement under the wheel (m, down positive).
    pub rail_displacement_m: Vec<f64>,
    /// Wheel displacement at the contact point, rigid motion minus elastic deflection (m, down
    /// positive).
    pub wheel_displacement_m: Vec<f64>,
    /// Roughness under the wheel (m).
    pub roughness_m: Vec<f64>,
    /// Steps with f = 0 (loss of contact), over the recorded steps.
    pub contact_loss_steps: usize,
    /// Largest number of Newton iterations in one step.
    pub max_newton_iterations: usize,
    /// Static rail deflection (m) at the start, under the preload.
    pub static_rail_deflection_m: f64,
    /// Static Hertz compression (m).
    pub static_compression_m: f64,
    /// Change of the wheel mass's velocity over the recorded steps (m/s, downward positive). The
    /// momentum balance `M_w Δv = ∫(P − f) dt` makes the record's mean force `P − M_w Δv/T`: equal to P
    /// only as T grows.
    pub wheel_velocity_change_m_s: f64,
    /// The contact force of the step before the record (N), for the momentum balance's end term.
    pub force_before_record_n: f64,
}

/// The rail kernel expanded to every step position in the bay and laid out for the loop:
/// `rows[c]` holds, for the current position index c, the weights of lags M−1 … 1 in increasing
/// time order of the force they multiply, so that the history is one contiguous dot product.
/// It depends on its table alone: [`crate::workspace::Workspace`] keeps it beside the table.
#[derive(Clone, Debug, PartialEq)]
pub struct RailKernel {
    /// The key of the table it was expanded from.
    key: MovingIrfKey,
    steps: usize,
    lags: usize,
    /// `rows[c][i] = w(M−1−i; ξ_{(c−(M−1−i)) mod S})` for i = 0 … M−2 (lag M−1 first).
    rows: Vec<Vec<f64>>,
    /// Lag-0 weight at each position (m/N).
    lag0: Vec<f64>,
}

impl RailKernel {
    /// The kernel of `table` at every step position (docs/theory.md §2.4: trigonometric
    /// interpolation between the tabulated load positions).
    pub fn new(table: &MovingIrfTable) -> RailKernel {
        let steps = table.key.steps_per_bay;
        let q_count = table.key.positions_per_bay;
        let stride = steps / q_count;
        let lags = table.key.lags;
        // w(m; position p) by trigonometric interpolation between the tabulated load positions: the
        // kernel is periodic in ξ with period L, so the Q samples determine its harmonics up to
        // Q/2 exactly (linear interpolation would attenuate harmonic n by ≈ sinc²(n/Q): −1.8 dB at
        // n = 4 for Q = 16; `tests/reference/simulation_fe.rs`).
        let basis = trigonometric_interpolation(q_count, stride);
        let w = |p: usize, m: usize| -> f64 { basis[p].iter().zip(&table.weights).map(|(b, row)| b * row[m]).sum() };
        let rows = (0..steps)
            .map(|c| {
                (0..lags.saturating_sub(1))
                    .map(|i| {
                        let m = lags - 1 - i;
                        let p = (c as i64 - m as i64).rem_euclid(steps as i64) as usize;
                        w(p, m)
                    })
                    .collect()
            })
            .collect();
        let lag0 = (0..steps).map(|p| w(p, 0)).collect();
        RailKernel { key: table.key.clone(), steps, lags, rows, lag0 }
    }
}

/// Weights `B[p][q]` of the trigonometric interpolant of Q periodic samples (at t = q) evaluated at
/// `t = p/stride`, p = 0 … Q·stride − 1: `x(t) = Σ_q B[p][q] x_q`, the Dirichlet kernel with the
/// Nyquist term taken as a cosine (so real samples give a real interpolant through them).
fn trigonometric_interpolation(q_count: usize, stride: usize) -> Vec<Vec<f64>> {
    let n = q_count as f64;
    (0..q_count * stride)
        .map(|p| {
            let t = p as f64 / stride as f64;
            (0..q_count)
                .map(|q| {
                    let d = 2.0 * std::f64::consts::PI * (t - q as f64) / n;
                    let mut b = 1.0;
                    for k in 1..q_count.div_ceil(2) {
                        b += 2.0 * (k as f64 * d).cos();
                    }
                    if q_count.is_multiple_of(2) && q_count > 1 {
                        b += (0.5 * n * d).cos();
                    }
                    b / n
                })
                .collect()
        })
        .collect()
}

/// Run the rolling simulation of `model` for `recorded_steps` after `run_in_steps`, with roughness
/// `roughness_m[k]` under the wheel at step k (length ≥ run-in + recorded), on the rail kernel
/// `table` of the model's track and grid. `progress(fraction)` may cancel by returning false.
///
/// # Errors
/// [`Error`] for cancellation, non-convergence, non-finite values, loss of contact throughout, or
/// a table of another track or grid ([`Error::Setup`]).
pub fn run(
    model: &Model,
    table: &MovingIrfTable,
    roughness_m: &[f64],
    run_in_steps: usize,
    recorded_steps: usize,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<History, Error> {
    run_with_kernel(model, table, &RailKernel::new(table), roughness_m, run_in_steps, recorded_steps, progress)
}

/// [`run`] with the table's [`RailKernel`] already expanded (the same result to the bit).
///
/// # Errors
/// As [`run`]; [`Error::Setup`] if `kernel` is not of `table`.
// The step number k indexes the roughness and also counts the run-in and the progress.
#[allow(clippy::needless_range_loop)]
pub fn run_with_kernel(
    model: &Model,
    table: &MovingIrfTable,
    kernel: &RailKernel,
    roughness_m: &[f64],
    run_in_steps: usize,
    recorded_steps: usize,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<History, Error> {
    let params = &model.params;
    let grid = &model.grid;
    let key = &table.key;
    if key.track != model.track
        || key.speed_m_s != model.speed_m_s()
        || key.steps_per_bay != grid.steps_per_bay
        || key.positions_per_bay != grid.irf_positions_per_bay
        || key.time_step_s != grid.time_step_s
    {
        return Err(Error::Setup(
            "the rail kernel table was built for another track, speed or time grid than the model's".into(),
        ));
    }
    if kernel.key != *key {
        return Err(Error::Setup("the expanded rail kernel is of another table than the run's".into()));
    }
    let dt = grid.time_step_s;
    let total = run_in_steps + recorded_steps;
    if roughness_m.len() < total {
        return Err(Error::Setup(format!(
            "roughness profile has {} samples, the run needs {total}",
            roughness_m.len()
        )));
    }
    let p_n = model.wheel.preload_n;
    let hertz = &model.contact;
    let lags = kernel.lags;

    // Force history with M−1 samples of the static load before t = 0.
    let mut force = vec![p_n; lags - 1];
    force.reserve(total);
    let history = |force: &[f64], c: usize| -> f64 {
        let n = force.len();
        let row = &kernel.rows[c];
        crate::numerics::dot(row, &force[n - row.len()..])
    };

    // Static equilibrium: rail under the rolling static load, Hertz compression under P, elastic
    // wheel deflected by P, wheel mass at rest where these close the contact.
    let static_rail = history(&force, 0) + kernel.lag0[0] * p_n;
    let delta0 = hertz.compression(p_n);
    let omega = model.wheel.rotation_rad_s;
    let (dynamic, quasi_static) = model.wheel.split_modes(dt);
    // Modes too high for the time step act as their static compliance, instantaneously.
    let residual: f64 = quasi_static.iter().map(|m| 1.0 / (m.modal_mass_kg * m.omega() * m.omega())).sum();
    let mut elastic = if dynamic.is_empty() {
        None
    } else {
        Some(ElasticWheelStepper::new(&dynamic, omega, dt, p_n).map_err(|e| Error::Setup(e.to_string()))?)
    };
    let u_w0 = elastic.as_ref().map_or(0.0, |e| e.displacement()) + residual * p_n;
    let y_m0 = delta0 + u_w0 + static_rail - roughness_m[0];
    let mut mass =
        RigidWheelStepper::new(model.wheel.mass_kg, p_n, dt, y_m0).map_err(|e| Error::Setup(e.to_string()))?;

    let mut out = History {
        time_step_s: dt,
        force_n: Vec::with_capacity(recorded_steps),
        rail_displacement_m: Vec::with_capacity(recorded_steps),
        wheel_displacement_m: Vec::with_capacity(recorded_steps),
        roughness_m: Vec::with_capacity(recorded_steps),
        contact_loss_steps: 0,
        max_newton_iterations: 0,
        static_rail_deflection_m: static_rail,
        static_compression_m: delta0,
        wheel_velocity_change_m_s: 0.0,
        force_before_record_n: p_n,
    };
    let mut v_start = 0.0;
    // The contact equation δ_free − α_0 f = (f/C_H)^{2/3} has one solution for every δ_free only if the
    // instantaneous compliance α_0 is positive. For a causal, passive system it is; the computed rail
    // lag-0 weight can come out negative (docs/theory.md §10.1): the hysteretic law is not causal, and
    // the weight is a small difference of large low-frequency terms when the track's static compliance
    // dwarfs its instantaneous one.
    let alpha_fixed =
        -mass.instantaneous_coefficient() + elastic.as_ref().map_or(0.0, |e| e.instantaneous_compliance()) + residual;
    let worst = kernel.lag0.iter().fold(f64::INFINITY, |a, &w| a.min(w + alpha_fixed));
    if worst.is_nan() || worst <= 0.0 {
        return Err(Error::ModelLimit(format!(
            "the rail kernel's instantaneous compliance at the contact comes out negative ({} m/N), so the contact \
             equation has no unique solution. With the {} damping law, rail.loss_factor = {}, support.pad_loss_factor = \
             {} and support.ballast_loss_factor = {} ({} % of the kernel's energy before the impulse), and a static \
             track compliance {} times the first step's, this track is outside what this implementation's lag-0 weight \
             resolves; stiffer or better-damped supports, or the viscous law, are inside it",
            crate::params::sig(worst),
            match params.damping.model {
                crate::params::DampingModel::Hysteretic => "hysteretic",
                crate::params::DampingModel::Viscous => "viscous",
            },
            crate::params::sig(params.rail.loss_factor),
            crate::params::sig(params.support.pad_loss_factor),
            crate::params::sig(params.support.ballast_loss_factor),
            crate::params::sig(100.0 * table.noncausal_energy_fraction),
            crate::params::sig(table.weights[0].iter().sum::<f64>() / kernel.lag0.iter().fold(0.0f64, |a, w| a.max(w.abs())).max(1e-300))
        )));
    }
    let tolerance = FORCE_TOLERANCE_RELATIVE * p_n;
    let mut f_prev = p_n;
    // The Newton start of each step: the previous step's compression (the static one before t = 0).
    let mut delta_prev = delta0;
    for k in 0..total {
        if k.is_multiple_of(2048) && !progress(k as f64 / total as f64) {
            return Err(Error::Cancelled);
        }
        if k == run_in_steps {
            v_start = mass.velocity();
            out.force_before_record_n = f_prev;
        }
        let pos = k % kernel.steps;
        // Every displacement = free part + compliance × current force (δ = y_m − u_w − y_r + r).
        let y_free = mass.history();
        let (u_free, alpha_w) = elastic.as_ref().map_or((0.0, 0.0), |e| (e.history(), e.instantaneous_compliance()));
        let alpha_w = alpha_w + residual;
        let r_free = history(&force, pos);
        let alpha_r = kernel.lag0[pos];
        let delta_free = y_free - u_free - r_free + roughness_m[k];
        let alpha0 = -mass.instantaneous_coefficient() + alpha_w + alpha_r;
        let sol = hertz
            .solve_step(delta_free, alpha0, Some(delta_prev), tolerance, MAX_NEWTON_ITERATIONS)
            .map_err(|e| Error::NoConvergence { step: k, message: e.to_string() })?;
        let f = sol.force_n;
        let y_m = mass.advance(f);
        let u_w = elastic.as_mut().map_or(0.0, |e| e.advance(f)) + residual * f;
        let y_r = r_free + alpha_r * f;
        if !(f.is_finite() && y_m.is_finite() && y_r.is_finite() && u_w.is_finite()) {
            return Err(Error::NotFinite { step: k });
        }
        force.push(f);
        f_prev = f;
        delta_prev = sol.compression_m;
        if k >= run_in_steps {
            out.force_n.push(f);
            out.rail_displacement_m.push(y_r);
            out.wheel_displacement_m.push(y_m - u_w);
            out.roughness_m.push(roughness_m[k]);
            if f == 0.0 {
                out.contact_loss_steps += 1;
            }
            out.max_newton_iterations = out.max_newton_iterations.max(sol.iterations);
        }
    }
    out.wheel_velocity_change_m_s = mass.velocity() - v_start;
    progress(1.0);
    if recorded_steps > 0 && out.contact_loss_steps == recorded_steps {
        return Err(Error::ContactLostForWholeRun);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::trigonometric_interpolation;

    #[test]
    fn trigonometric_interpolation_reproduces_samples_and_low_harmonics() {
        let (q, stride) = (16, 8);
        let b = trigonometric_interpolation(q, stride);
        let f = |t: f64| {
            1.0 + (2.0 * std::f64::consts::PI * 3.0 * t / q as f64).cos()
                + 0.3 * (2.0 * std::f64::consts::PI * 7.0 * t / q as f64).sin()
        };
        let samples: Vec<f64> = (0..q).map(|i| f(i as f64)).collect();
        for (p, row) in b.iter().enumerate() {
            let t = p as f64 / stride as f64;
            let got: f64 = row.iter().zip(&samples).map(|(w, x)| w * x).sum();
            assert!((got - f(t)).abs() < 1e-12, "t = {t}: {got} vs {}", f(t));
        }
    }
}
