//! The wheel: rigid unsprung mass plus radial modes at the contact point (docs/theory.md §3; paper §2.2).
//!
//! Sign conventions (docs/theory.md §0.1, §4): the rigid-mass displacement `y_m` is positive **downward**
//! (toward the rail); the elastic radial deflection `u_w` at the contact is positive **toward the
//! wheel centre** (upward), i.e. in the direction in which the contact force `f ≥ 0` pushes the
//! wheel, so the elastic receptance is a direct point receptance `u_w = α_w f`. Harmonic time
//! dependence `e^{iωt}`: a receptance is the Fourier transform `H(ω) = ∫ h(τ) e^{−iωτ} dτ` of an
//! impulse response h. All frequencies here are angular (rad/s) unless a name ends in `_hz`.
//!
//! - Stationary receptance at the contact: `α_w(ω) = −1/(M_w ω²) + Σ_r H_r(ω)`,
//!   `H_r(ω) = 1/(m_r(ω_r² − ω² + 2iζ_r ω_r ω))` (rigid mass + elastic modes; the elastic part alone is
//!   [`elastic_receptance`]).
//! - Rotation `Ω = v/R_w`: a mode with n nodal diameters is seen by the contact point as
//!   `½[H_r(ω − nΩ) + H_r(ω + nΩ)]`; its impulse response is the stationary modal one,
//!   `h_r(τ) = e^{−ζ_r ω_r τ} sin(ω_d τ)/(m_r ω_d)`, `ω_d = ω_r√(1 − ζ_r²)`, times `cos(nΩτ)`.
//! - Time stepping: [`ElasticWheelStepper`] is an exact modal recursion for a force that is
//!   piecewise linear in time (first-order hold), [`RigidWheelStepper`] the exact double integration
//!   of `M_w ÿ_m = P − f` under the same hold (docs/theory.md §3, §4).
//!
//! The default mode table (`data/wheel_modes.json`, embedded with `include_str!` so the wasm build
//! has it) is indicative, not measured: see its `provenance` field and `data/wheel_modes.md`.

use num_complex::Complex64;
use serde::{Deserialize, Serialize};
use std::fmt;

/// The embedded default mode table (indicative; see `data/wheel_modes.md`).
pub const DEFAULT_WHEEL_MODES_JSON: &str = include_str!("../data/wheel_modes.json");

/// An invalid mode table or argument.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum WheelError {
    /// A mode field out of range: `modes[index].field`.
    InvalidMode { index: usize, field: &'static str, value: f64, allowed: &'static str },
    /// A scalar argument out of range.
    InvalidArgument { name: &'static str, unit: &'static str, value: f64, allowed: &'static str },
    /// Unreadable JSON.
    Json(String),
}

impl fmt::Display for WheelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WheelError::InvalidMode { index, field, value, allowed } => {
                write!(
                    f,
                    "wheel modes[{index}].{field} = {} is out of range: allowed {allowed}",
                    crate::input::display_number(*value)
                )
            }
            WheelError::InvalidArgument { name, unit, value, allowed } => {
                write!(f, "{name} = {} {unit} is out of range: allowed {allowed}", crate::input::display_number(*value))
            }
            WheelError::Json(m) => write!(f, "wheel mode table: {m}"),
        }
    }
}

impl std::error::Error for WheelError {}

/// One radial mode of the wheel as seen at the contact point.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelMode {
    /// Number of nodal diameters n (–): sets the rotational splitting ±nΩ.
    pub nodal_diameters: u32,
    /// Natural frequency f_r = ω_r/2π (Hz).
    pub frequency_hz: f64,
    /// Modal mass at the contact point, radial direction, m_r (kg): `H_r(0) = 1/(m_r ω_r²)`.
    pub modal_mass_kg: f64,
    /// Viscous damping ratio ζ_r (–), 0 < ζ < 1.
    pub damping_ratio: f64,
}

impl WheelMode {
    /// Natural angular frequency ω_r (rad/s).
    pub fn omega(&self) -> f64 {
        2.0 * std::f64::consts::PI * self.frequency_hz
    }

    /// Damped angular frequency ω_d = ω_r √(1 − ζ²) (rad/s).
    pub fn omega_damped(&self) -> f64 {
        self.omega() * (1.0 - self.damping_ratio * self.damping_ratio).sqrt()
    }
}

/// A table of radial wheel modes with a statement of where it comes from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelModeTable {
    /// Where the values come from (shown on the page with the results).
    pub provenance: String,
    /// The modes; any order.
    pub modes: Vec<WheelMode>,
}

impl WheelModeTable {
    /// The embedded indicative table for a ~920 mm wheel (`data/wheel_modes.json`).
    pub fn indicative() -> Self {
        Self::from_json(DEFAULT_WHEEL_MODES_JSON).expect("the embedded wheel mode table is valid")
    }

    /// Parse and validate a table from JSON (`{"provenance": "...", "modes": [...]}`).
    ///
    /// # Errors
    /// [`WheelError::Json`] for malformed JSON or unknown keys; [`WheelError::InvalidMode`] as
    /// [`WheelModeTable::validate`].
    pub fn from_json(text: &str) -> Result<Self, WheelError> {
        let t: WheelModeTable = serde_json::from_str(text).map_err(|e| WheelError::Json(e.to_string()))?;
        t.validate()?;
        Ok(t)
    }

    /// Check every mode: `0 < f_r ≤ 1e6 Hz`, `0 < m_r ≤ 1e9 kg`, `0 < ζ < 1`, all finite.
    ///
    /// # Errors
    /// The first field out of range, with its mode index.
    pub fn validate(&self) -> Result<(), WheelError> {
        validate_modes(&self.modes)
    }
}

impl Default for WheelModeTable {
    fn default() -> Self {
        Self::indicative()
    }
}

/// Validate modes as [`WheelModeTable::validate`].
///
/// # Errors
/// The first field out of range, with its mode index.
pub fn validate_modes(modes: &[WheelMode]) -> Result<(), WheelError> {
    for (index, m) in modes.iter().enumerate() {
        let bad = |field, value, allowed| Err(WheelError::InvalidMode { index, field, value, allowed });
        if !(m.frequency_hz.is_finite() && m.frequency_hz > 0.0 && m.frequency_hz <= 1e6) {
            return bad("frequency_hz", m.frequency_hz, "0 < f ≤ 1e6 Hz");
        }
        if !(m.modal_mass_kg.is_finite() && m.modal_mass_kg > 0.0 && m.modal_mass_kg <= 1e9) {
            return bad("modal_mass_kg", m.modal_mass_kg, "0 < m ≤ 1e9 kg");
        }
        if !(m.damping_ratio.is_finite() && m.damping_ratio > 0.0 && m.damping_ratio < 1.0) {
            return bad("damping_ratio", m.damping_ratio, "0 < ζ < 1");
        }
    }
    Ok(())
}

/// Wheel rotation speed `Ω = v/R_w` (rad/s) for train speed v (m/s) and rolling radius R_w (m).
pub fn rotation_rad_s(speed_m_s: f64, wheel_radius_m: f64) -> f64 {
    speed_m_s / wheel_radius_m
}

/// Receptance of one mode, `H_r(ω) = 1/(m_r(ω_r² − ω² + 2iζ_r ω_r ω))` (m/N), ω in rad/s (any sign;
/// `H_r(−ω) = conj H_r(ω)`).
pub fn modal_receptance(mode: &WheelMode, omega: f64) -> Complex64 {
    let wr = mode.omega();
    let den = Complex64::new(wr * wr - omega * omega, 2.0 * mode.damping_ratio * wr * omega);
    1.0 / (mode.modal_mass_kg * den)
}

/// Rigid-mass receptance `−1/(M_w ω²)` (m/N), ω in rad/s; −∞ at ω = 0.
pub fn rigid_receptance(mass_kg: f64, omega: f64) -> Complex64 {
    Complex64::new(-1.0 / (mass_kg * omega * omega), 0.0)
}

/// Stationary elastic receptance at the contact `Σ_r H_r(ω)` (m/N), without the rigid mode.
pub fn elastic_receptance(modes: &[WheelMode], omega: f64) -> Complex64 {
    modes.iter().map(|m| modal_receptance(m, omega)).sum()
}

/// Stationary point receptance `α_w(ω) = −1/(M_w ω²) + Σ_r H_r(ω)` (m/N) (docs/theory.md §6).
pub fn point_receptance(mass_kg: f64, modes: &[WheelMode], omega: f64) -> Complex64 {
    rigid_receptance(mass_kg, omega) + elastic_receptance(modes, omega)
}

/// Rotating elastic receptance seen by the contact point,
/// `Σ_r ½[H_r(ω − n_r Ω) + H_r(ω + n_r Ω)]` (m/N), with Ω = v/R_w (rad/s) (docs/theory.md §3; paper
/// Fig. 6). Each peak of a mode with n ≥ 1 splits into two at `ω_r ± nΩ`.
pub fn rotating_elastic_receptance(modes: &[WheelMode], omega: f64, rotation_rad_s: f64) -> Complex64 {
    modes
        .iter()
        .map(|m| {
            let s = m.nodal_diameters as f64 * rotation_rad_s;
            0.5 * (modal_receptance(m, omega - s) + modal_receptance(m, omega + s))
        })
        .sum()
}

/// Rotating point receptance: the rigid mass (unaffected by rotation) plus
/// [`rotating_elastic_receptance`] (m/N).
pub fn rotating_point_receptance(mass_kg: f64, modes: &[WheelMode], omega: f64, rotation_rad_s: f64) -> Complex64 {
    rigid_receptance(mass_kg, omega) + rotating_elastic_receptance(modes, omega, rotation_rad_s)
}

/// Stationary modal impulse response `h_r(τ) = e^{−ζω_rτ} sin(ω_d τ)/(m_r ω_d)` (m/(N·s)), 0 for τ < 0.
pub fn modal_irf(mode: &WheelMode, tau_s: f64) -> f64 {
    if tau_s < 0.0 {
        return 0.0;
    }
    let wd = mode.omega_damped();
    (-mode.damping_ratio * mode.omega() * tau_s).exp() * (wd * tau_s).sin() / (mode.modal_mass_kg * wd)
}

/// Stationary elastic impulse response `Σ_r h_r(τ)` (m/(N·s)).
pub fn elastic_irf(modes: &[WheelMode], tau_s: f64) -> f64 {
    modes.iter().map(|m| modal_irf(m, tau_s)).sum()
}

/// Rotating elastic impulse response `Σ_r h_r(τ) cos(n_r Ω τ)` (m/(N·s)) (docs/theory.md §3; paper
/// Fig. 5): its Fourier transform is [`rotating_elastic_receptance`].
pub fn rotating_elastic_irf(modes: &[WheelMode], tau_s: f64, rotation_rad_s: f64) -> f64 {
    modes.iter().map(|m| modal_irf(m, tau_s) * (m.nodal_diameters as f64 * rotation_rad_s * tau_s).cos()).sum()
}

/// One complex first-order component `y' = μ y + c f` of the rotating elastic wheel; the
/// deflection is `Σ 2 Re y` over all components.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModalComponent {
    /// Pole μ (1/s).
    pub pole: Complex64,
    /// Input gain c (m/(N·s)).
    pub gain: Complex64,
}

/// Split the rotating elastic impulse response into complex exponentials:
/// `h_r(τ) cos(nΩτ) = Σ 2 Re[c e^{μτ}]`.
///
/// With `λ = −ζω_r + iω_d`, `h_r(τ) = Im(e^{λτ})/(m_r ω_d) = 2 Re[e^{λτ}/(2i m_r ω_d)]`; the factor
/// `cos(nΩτ) = ½(e^{inΩτ} + e^{−inΩτ})` turns it into two components of half weight at
/// `μ = λ ± inΩ` with `c = 1/(4i m_r ω_d)` (one component with `c = 1/(2i m_r ω_d)` when nΩ = 0).
pub fn modal_components(modes: &[WheelMode], rotation_rad_s: f64) -> Vec<ModalComponent> {
    let mut out = Vec::with_capacity(2 * modes.len());
    for m in modes {
        let wd = m.omega_damped();
        let lambda = Complex64::new(-m.damping_ratio * m.omega(), wd);
        let s = m.nodal_diameters as f64 * rotation_rad_s;
        let i = Complex64::new(0.0, 1.0);
        if s == 0.0 {
            out.push(ModalComponent { pole: lambda, gain: 1.0 / (2.0 * i * m.modal_mass_kg * wd) });
        } else {
            let gain = 1.0 / (4.0 * i * m.modal_mass_kg * wd);
            out.push(ModalComponent { pole: lambda + i * s, gain });
            out.push(ModalComponent { pole: lambda - i * s, gain });
        }
    }
    out
}

/// First-order-hold weights of `y' = μy + cf` over one step: with `z = μΔt`,
/// `β0 = Δt (e^z − 1 − z)/z²` (weight of the current force) and `β1 = Δt (e^z(z − 1) + 1)/z²` (weight
/// of the previous one), from `∫_0^Δt e^{μs} f(t_k − s) ds` with `f` linear between `f_{k−1}` and
/// `f_k`. Power series `Σ z^j/(j+2)!` and `Σ (j+1) z^j/(j+2)!` for |z| < 0.5 avoid cancellation.
pub fn foh_weights(pole: Complex64, dt_s: f64) -> (Complex64, Complex64) {
    let z = pole * dt_s;
    if z.norm() < 0.5 {
        let mut term = Complex64::new(0.5, 0.0); // z^j/(j+2)!, j = 0
        let mut a = Complex64::new(0.0, 0.0);
        let mut b = Complex64::new(0.0, 0.0);
        for j in 0..30 {
            a += term;
            b += term * (j as f64 + 1.0);
            term = term * z / (j as f64 + 3.0);
        }
        (a * dt_s, b * dt_s)
    } else {
        let e = z.exp();
        let z2 = z * z;
        ((e - 1.0 - z) / z2 * dt_s, (e * (z - 1.0) + 1.0) / z2 * dt_s)
    }
}

#[derive(Clone, Copy, Debug)]
struct StepComponent {
    decay: Complex64,
    w_now: Complex64,
    w_prev: Complex64,
    state: Complex64,
}

/// Exact recursive update of the rotating elastic wheel under a first-order-hold force.
///
/// Each component of [`modal_components`] obeys `y' = μy + cf`; with f linear over a step,
///
/// `y_k = e^{μΔt} y_{k−1} + c β1 f_{k−1} + c β0 f_k` ([`foh_weights`]), `u_w,k = Σ 2 Re y_k`,
///
/// exact for any Δt, and identical to the convolution of the force samples with the first-order-hold
/// weights `∫ h(mΔt − s) Λ(s/Δt) ds` of docs/theory.md §4. So `u_w,k = history + α_w0 f_k` with
/// [`ElasticWheelStepper::history`] and [`ElasticWheelStepper::instantaneous_compliance`].
/// Deflection in m, positive toward the wheel centre; force in N.
#[derive(Clone, Debug)]
pub struct ElasticWheelStepper {
    comps: Vec<StepComponent>,
    dt: f64,
    force_prev: f64,
    instantaneous: f64,
    displacement: f64,
}

impl ElasticWheelStepper {
    /// A stepper with time step `dt_s` (s) and rotation `rotation_rad_s` (rad/s, 0 for a stationary
    /// wheel), started in the steady state under the constant force `initial_force_n` (N) applied
    /// forever (docs/theory.md §4: the static load P that has always been rolling): each component at
    /// `y = −c f/μ`, which the recursion keeps exactly while f stays constant.
    ///
    /// # Errors
    /// Invalid modes (as [`validate_modes`]); a non-positive time step; non-finite rotation or force.
    pub fn new(modes: &[WheelMode], rotation_rad_s: f64, dt_s: f64, initial_force_n: f64) -> Result<Self, WheelError> {
        validate_modes(modes)?;
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(WheelError::InvalidArgument { name: "dt", unit: "s", value: dt_s, allowed: "> 0" });
        }
        if !rotation_rad_s.is_finite() {
            return Err(WheelError::InvalidArgument {
                name: "rotation",
                unit: "rad/s",
                value: rotation_rad_s,
                allowed: "finite",
            });
        }
        if !initial_force_n.is_finite() {
            return Err(WheelError::InvalidArgument {
                name: "initial_force",
                unit: "N",
                value: initial_force_n,
                allowed: "finite",
            });
        }
        let mut comps = Vec::new();
        let mut instantaneous = 0.0;
        let mut displacement = 0.0;
        for c in modal_components(modes, rotation_rad_s) {
            let (b0, b1) = foh_weights(c.pole, dt_s);
            let state = -c.gain * initial_force_n / c.pole;
            instantaneous += 2.0 * (c.gain * b0).re;
            displacement += 2.0 * state.re;
            comps.push(StepComponent { decay: (c.pole * dt_s).exp(), w_now: c.gain * b0, w_prev: c.gain * b1, state });
        }
        Ok(Self { comps, dt: dt_s, force_prev: initial_force_n, instantaneous, displacement })
    }

    /// Time step Δt (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Instantaneous (lag-0) compliance `α_w0 = Σ 2 Re(c β0)` (m/N): the deflection caused by the
    /// current force sample within the current step.
    pub fn instantaneous_compliance(&self) -> f64 {
        self.instantaneous
    }

    /// History part of the next step's deflection (m): `u_w` at the next step if its force were 0.
    pub fn history(&self) -> f64 {
        self.comps.iter().map(|c| 2.0 * (c.decay * c.state + c.w_prev * self.force_prev).re).sum()
    }

    /// Advance one step with the (converged) current force `force_n` (N); returns the deflection
    /// `u_w,k = history + α_w0 f_k` (m).
    pub fn advance(&mut self, force_n: f64) -> f64 {
        let mut u = 0.0;
        for c in &mut self.comps {
            c.state = c.decay * c.state + c.w_prev * self.force_prev + c.w_now * force_n;
            u += 2.0 * c.state.re;
        }
        self.force_prev = force_n;
        self.displacement = u;
        u
    }

    /// The deflection after the last [`ElasticWheelStepper::advance`] (or the initial steady one), m.
    pub fn displacement(&self) -> f64 {
        self.displacement
    }
}

/// Exact integration of the rigid wheel mass `M_w ÿ_m = P − f` (docs/theory.md §3) under a first-order-hold
/// force, y_m positive downward (m), P and f in N:
///
/// `v_k = v_{k−1} + (Δt/M)[P − (f_{k−1} + f_k)/2]`,
/// `y_k = y_{k−1} + v_{k−1}Δt + (Δt²/M)[P/2 − f_{k−1}/3 − f_k/6]`,
///
/// exact when f is linear over the step. So `y_m,k = history − (Δt²/(6M)) f_k`: the rigid mass adds
/// `Δt²/(6M)` to the instantaneous compliance of the contact (`δ` contains `+y_m`).
#[derive(Clone, Debug)]
pub struct RigidWheelStepper {
    mass: f64,
    preload: f64,
    dt: f64,
    y: f64,
    v: f64,
    force_prev: f64,
}

impl RigidWheelStepper {
    /// A wheel mass `mass_kg` (kg) under preload `preload_n` (N) with step `dt_s` (s), at rest at
    /// `initial_displacement_m` (m, positive downward) with the static contact force `f = P` in the
    /// previous step (docs/theory.md §4: static load that has always been rolling).
    ///
    /// # Errors
    /// Non-positive mass or time step; non-finite preload or displacement.
    pub fn new(mass_kg: f64, preload_n: f64, dt_s: f64, initial_displacement_m: f64) -> Result<Self, WheelError> {
        if !(mass_kg.is_finite() && mass_kg > 0.0) {
            return Err(WheelError::InvalidArgument { name: "mass", unit: "kg", value: mass_kg, allowed: "> 0" });
        }
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(WheelError::InvalidArgument { name: "dt", unit: "s", value: dt_s, allowed: "> 0" });
        }
        if !(preload_n.is_finite() && initial_displacement_m.is_finite()) {
            return Err(WheelError::InvalidArgument {
                name: "preload/initial_displacement",
                unit: "N/m",
                value: if preload_n.is_finite() { initial_displacement_m } else { preload_n },
                allowed: "finite",
            });
        }
        Ok(Self {
            mass: mass_kg,
            preload: preload_n,
            dt: dt_s,
            y: initial_displacement_m,
            v: 0.0,
            force_prev: preload_n,
        })
    }

    /// The coefficient of the current force in `y_m,k`: `−Δt²/(6M)` (m/N).
    pub fn instantaneous_coefficient(&self) -> f64 {
        -self.dt * self.dt / (6.0 * self.mass)
    }

    /// `y_m` at the next step if its force were 0 (m).
    pub fn history(&self) -> f64 {
        let dt = self.dt;
        self.y + self.v * dt + dt * dt / self.mass * (0.5 * self.preload - self.force_prev / 3.0)
    }

    /// Advance one step with the current force `force_n` (N); returns `y_m,k` (m).
    pub fn advance(&mut self, force_n: f64) -> f64 {
        let dt = self.dt;
        let y = self.history() - dt * dt / (6.0 * self.mass) * force_n;
        self.v += dt / self.mass * (self.preload - 0.5 * (self.force_prev + force_n));
        self.y = y;
        self.force_prev = force_n;
        y
    }

    /// Current displacement y_m (m, positive downward).
    pub fn displacement(&self) -> f64 {
        self.y
    }

    /// Current velocity (m/s, positive downward).
    pub fn velocity(&self) -> f64 {
        self.v
    }
}

/// The wheel of a parameter set as the model uses it: rigid unsprung mass, static preload, rolling
/// radius, the elastic radial modes (none for `wheel.rigid`, else the indicative table) and the
/// rotation `Ω = v/R_w` at the rolling speed (docs/theory.md §3).
#[derive(Clone, Debug, PartialEq)]
pub struct Wheel {
    pub mass_kg: f64,
    pub preload_n: f64,
    pub radius_m: f64,
    /// Elastic radial modes at the contact (empty for a rigid wheel).
    pub modes: Vec<WheelMode>,
    /// `Ω = v/R_w` (rad/s).
    pub rotation_rad_s: f64,
    /// Provenance of the mode table ("rigid wheel: mass only" for a rigid wheel).
    pub provenance: String,
}

impl Wheel {
    /// The wheel of `params` (valid parameters).
    pub fn new(params: &crate::params::Params) -> Wheel {
        let w = &params.wheel;
        let (modes, provenance) = if w.rigid {
            (Vec::new(), "rigid wheel: mass only".to_string())
        } else {
            let t = WheelModeTable::indicative();
            (t.modes, t.provenance)
        };
        Wheel {
            mass_kg: w.mass_kg,
            preload_n: w.preload_n,
            radius_m: w.radius_m,
            modes,
            rotation_rad_s: rotation_rad_s(params.speed_m_s, w.radius_m),
            provenance,
        }
    }

    /// Stationary point receptance at the contact, [`point_receptance`] (m/N), ω in rad/s.
    pub fn point_receptance(&self, omega: f64) -> Complex64 {
        point_receptance(self.mass_kg, &self.modes, omega)
    }

    /// The modes that a loop of time step `dt_s` steps dynamically, and those it represents by their
    /// static compliance ([`MAX_DYNAMIC_MODE_FRACTION_OF_FS`]).
    pub fn split_modes(&self, dt_s: f64) -> (Vec<WheelMode>, Vec<WheelMode>) {
        split_wheel_modes(&self.modes, self.rotation_rad_s, dt_s)
    }

    /// The wheel's curves (paper Figs. 5–6) on 600 log-spaced frequencies from 100 Hz to 6 kHz and
    /// 20 ms of impulse response at 5 µs steps.
    pub fn report(&self) -> WheelReport {
        let modes = &self.modes;
        let omega_rot = self.rotation_rad_s;
        let f = crate::track::log_grid(100.0, 6000.0, 600);
        let w = |f: f64| 2.0 * std::f64::consts::PI * f;
        let m = self.mass_kg;
        let t: Vec<f64> = (0..4000).map(|i| i as f64 * 5e-6).collect();
        WheelReport {
            receptance_stationary_m_per_n: f.iter().map(|&f| point_receptance(m, modes, w(f)).norm()).collect(),
            receptance_rotating_m_per_n: f
                .iter()
                .map(|&f| rotating_point_receptance(m, modes, w(f), omega_rot).norm())
                .collect(),
            receptance_rigid_m_per_n: f.iter().map(|&f| 1.0 / (m * w(f) * w(f))).collect(),
            irf_stationary_m_per_n_s: t.iter().map(|&t| elastic_irf(modes, t)).collect(),
            irf_rotating_m_per_n_s: t.iter().map(|&t| rotating_elastic_irf(modes, t, omega_rot)).collect(),
            irf_time_s: t,
            frequency_hz: f,
            mode_hz: modes.iter().map(|m| m.frequency_hz).collect(),
            rotation_hz: omega_rot / (2.0 * std::f64::consts::PI),
            provenance: self.provenance.clone(),
        }
    }
}

/// The wheel's curves for one parameter set (what the page's wheel charts draw).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct WheelReport {
    pub frequency_hz: Vec<f64>,
    /// |α_w| of the stationary wheel, rigid mass plus elastic modes (m/N).
    pub receptance_stationary_m_per_n: Vec<f64>,
    /// |α_w| seen by the rotating contact point (m/N).
    pub receptance_rotating_m_per_n: Vec<f64>,
    /// |1/(M_w ω²)|: the rigid mass alone (m/N).
    pub receptance_rigid_m_per_n: Vec<f64>,
    pub irf_time_s: Vec<f64>,
    /// Elastic impulse response, stationary and rotating (m/(N·s)).
    pub irf_stationary_m_per_n_s: Vec<f64>,
    pub irf_rotating_m_per_n_s: Vec<f64>,
    /// Natural frequencies of the modes (Hz) and the rotation Ω/2π (Hz).
    pub mode_hz: Vec<f64>,
    pub rotation_hz: f64,
    /// Provenance of the modal table.
    pub provenance: String,
}

/// Highest modal frequency, as a fraction of the sampling rate, that the loop steps dynamically.
///
/// The modal recursion is exact for a force that is linear over each step, but a lightly damped mode
/// above the Nyquist frequency aliases to a negative frequency, where the sampled receptance has the
/// wrong sign of dissipation: coupled through the stiff contact spring, the loop then gains energy
/// every step (the 100 km/h blow-up of an elastic wheel on a coarse grid). Modes whose frequency seen
/// by the contact, `f_r + nΩ/2π`, lies above `0.4 f_s` (well inside the Nyquist limit) are therefore
/// represented by their static compliance `1/(m_r ω_r²)` (docs/theory.md §3.1). The automatic grid
/// samples at ≥ 16.9 kHz, so every mode of the default table (≤ 4.7 kHz) is stepped dynamically.
pub const MAX_DYNAMIC_MODE_FRACTION_OF_FS: f64 = 0.4;

/// The modes the loop steps dynamically and those it treats as static compliance (see
/// [`MAX_DYNAMIC_MODE_FRACTION_OF_FS`]), for rotation `rotation_rad_s` and time step `dt_s`.
pub fn split_wheel_modes(modes: &[WheelMode], rotation_rad_s: f64, dt_s: f64) -> (Vec<WheelMode>, Vec<WheelMode>) {
    let limit = MAX_DYNAMIC_MODE_FRACTION_OF_FS / dt_s;
    modes.iter().cloned().partition(|m| {
        m.frequency_hz + m.nodal_diameters as f64 * rotation_rad_s / (2.0 * std::f64::consts::PI) <= limit
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_table_parses_and_says_it_is_indicative() {
        let t = WheelModeTable::indicative();
        assert_eq!(t.modes.len(), 7);
        assert!(t.provenance.contains("INDICATIVE"));
        assert!(t.modes.iter().all(|m| m.frequency_hz > 1800.0));
    }

    #[test]
    fn bad_mode_names_its_index_and_field() {
        let text = r#"{"provenance": "x", "modes": [{"nodal_diameters": 2, "frequency_hz": 2000,
            "modal_mass_kg": 300, "damping_ratio": 1.5}]}"#;
        let e = WheelModeTable::from_json(text).unwrap_err().to_string();
        assert!(e.contains("modes[0].damping_ratio"), "{e}");
    }

    #[test]
    fn foh_series_and_closed_form_agree_at_the_switch() {
        let p = Complex64::new(-30.0, 9000.0);
        let dt = 0.5 / p.norm();
        let (a0, a1) = foh_weights(p, dt * 0.999_999);
        let (b0, b1) = foh_weights(p, dt * 1.000_001);
        assert!((a0 - b0).norm() < 1e-5 * b0.norm() && (a1 - b1).norm() < 1e-5 * b1.norm());
    }

    #[test]
    fn rigid_mass_stays_at_rest_under_the_static_load() {
        let mut w = RigidWheelStepper::new(600.0, 85e3, 1e-4, 0.0).unwrap();
        for _ in 0..1000 {
            w.advance(85e3);
        }
        assert!(w.displacement().abs() < 1e-18 && w.velocity().abs() < 1e-15);
    }
}
