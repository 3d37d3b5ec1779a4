//! Independent check of the time-stepping loop (`rollnoise::simulation::run`) against a direct time
//! integration of a finite-element track with a moving rigid-mass wheel on a nonlinear Hertz spring,
//! smooth rail, `viscous` damping on both sides (the same causal system; docs/theory.md §0.3, §1, §3, §4).
//!
//! # Reference model (written out here, from first principles)
//! - Rail: Euler–Bernoulli beam, Hermite cubic elements (`EI`, `m_r`, consistent mass), `ne` elements
//!   per bay. The viscous rail law `EI(1 + iη_r f/f_ref)` is stiffness-proportional damping
//!   `C_rail = η_r/(2π f_ref,rail) K_rail`.
//! - A support at every node `x = nL`: pad spring `K_p` with dashpot `c_p = η_p K_p/(2π f_ref,pad)`
//!   between the rail node and a sleeper mass `M_s` (own DOF), ballast spring `K_b` with dashpot
//!   `c_b = η_b K_b/(2π f_ref,ballast)` from the sleeper to ground. Free rail ends, far away.
//! - Wheel: rigid mass `M_w`, preload P downward (displacements positive down), contact force
//!   `f = C_H δ^{3/2}` (δ > 0, else 0), `δ = y_w − y_r(x_w(t))`, `x_w = x_0 + v t`; `y_r` interpolated
//!   with the Hermite shape functions `N(x_w)` and the force applied as the consistent nodal loads
//!   `N(x_w)ᵀ f`. `C_H` is taken from `rollnoise::contact::HertzContact` (the definition of the contact
//!   law, shared on purpose).
//! - Integrator: Newmark average acceleration (γ = ½, β = ¼) with constant Δt = L/(v·S_fe), one
//!   constant effective matrix `K + 2C/Δt + 4M/Δt²` factorised once by a banded LDLᵀ (below). Per step:
//!   one solve for the force-free predictor `u*` and one for the response `g = K_eff⁻¹ N(x_w)ᵀ` to a
//!   unit contact load, so that `y_r = N·u* + f N·g`; the wheel's Newmark update is explicit in f, and
//!   the scalar Hertz equation is solved by Newton in δ (monotone convergence from δ = δ_free).
//! - Start: static equilibrium with the wheel at rest above a sleeper (K u = N ᵀP), run-in 35 bays,
//!   then 20 bays recorded. The response is then exactly bay-periodic, so the DFT bins at multiples of
//!   the bay count are the sleeper-passing harmonics n·v/L.
//!
//! Reference: 150 bays, 16 elements per bay, 512 steps per bay (Δt ≈ 14 µs), wheel starting above
//! sleeper 45. Harmonic levels are amplitudes (peak, `2|X_n|/N`) in dB re 1 N.
//!
//! # Tests
//! - The FE point receptance against the exact periodic receptance
//!   `Track::at(f).floquet(0).green(x, x)` (verified elsewhere), so that a disagreement in the time
//!   domain can be attributed: ≤ 0.001 dB at n·v/L, n = 1 … 8.
//! - The FE reference converged in Δt, mesh and track length (≤ 0.034 dB, 0.0002 dB, 0.0001 dB).
//! - The loop, with rollnoise's kernel at every step position and the exact lag-0 weight: ≤ 0.034 dB
//!   at all eight harmonics (asserted 0.1 dB, 1°).
//! - The kernel exactly as built (128 positions): ≤ 0.034 dB (asserted 0.1 dB, 1°).
//! - rollnoise's defaults (32 load positions per bay, trigonometric interpolation): ≤ 0.05 dB at all
//!   eight harmonics (asserted 0.2 dB).
//! - Other operating points, rollnoise's automatic grid as the pipeline builds it
//!   (`Workspace::kernel_tables`) against the FE at a fixed 512 steps per bay, 0.25 s of run-in, 10
//!   recorded bays: 80, 140 and 350 km/h on 0.6 m, and 300 km/h on 0.65 and 0.8 m sleeper spacing.
//!   Harmonics 1–3 asserted within 0.1 dB and 1° (measured ≤ 0.02 dB and ≤ 0.12° except 0.8 m:
//!   0.05 dB, 0.51°, from the 0.1 s IRF the decay check chose there; 0.2 s gives ≤ 0.005 dB);
//!   harmonics 4–8 printed (measured ≤ 0.09 dB; at 140 km/h the residual at n = 6 … 8 is the 32
//!   load positions' and at n = 4 the time step's, by rollnoise runs with 96 positions and 576
//!   steps per bay). The FE's Δt, mesh and length convergence at these points is its own test.
//!
//! This check found two errors that are now fixed: the causal lag-0 weight stopped its integral at
//! 1/Δt (2.2–2.45 % low: −0.21 dB at n = 5), and 16 load positions with linear interpolation
//! attenuated harmonic n by ≈ sinc²(n/16) (−1.8 dB at n = 4). See each test's docs.

// Native only: for wasm32 (`wasm-pack test`, scripts/test-wasm.sh) this file compiles to nothing;
// the browser tests are tests/wasm.rs.
#![cfg(not(target_arch = "wasm32"))]
// Index loops over banded storage read better than iterator chains here.
#![allow(clippy::needless_range_loop)]

use num_complex::Complex64;
use rollnoise::contact::HertzContact;
use rollnoise::model::Model;
use rollnoise::params::{DampingModel, Params};
use rollnoise::simulation::run;
use rollnoise::track::moving::{MovingIrfKey, MovingIrfTable};
use rollnoise::track::Track;
use std::f64::consts::PI;
use std::ops::{Add, AddAssign, Div, Mul, Sub, SubAssign};
use std::sync::OnceLock;
use std::time::Instant;

type C = Complex64;

// ---------------------------------------------------------------------------------------------------
// Symmetric banded matrix with an in-place LDLᵀ factorisation (no pivoting: the matrices here are
// symmetric positive definite, or complex symmetric and strongly diagonal — the receptance check).
// ---------------------------------------------------------------------------------------------------

trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + AddAssign
    + SubAssign
    + From<f64>
{
}
impl Scalar for f64 {}
impl Scalar for C {}

/// Upper band of a symmetric n×n matrix with half-bandwidth b: entry (i, j), i ≤ j ≤ i+b, at
/// `a[i(b+1) + j − i]`. After [`SymBand::factor`] the diagonal holds D and the off-diagonals Lᵀ.
#[derive(Clone)]
struct SymBand<T> {
    n: usize,
    b: usize,
    a: Vec<T>,
    factored: bool,
}

impl<T: Scalar> SymBand<T> {
    fn new(n: usize, b: usize) -> Self {
        SymBand { n, b, a: vec![T::from(0.0); n * (b + 1)], factored: false }
    }

    /// Add `v` to entries (r, c) and (c, r).
    fn add(&mut self, r: usize, c: usize, v: T) {
        let (i, j) = if r <= c { (r, c) } else { (c, r) };
        assert!(j - i <= self.b, "entry ({r}, {c}) outside the band {}", self.b);
        self.a[i * (self.b + 1) + j - i] += v;
    }

    /// `y += s · self · x` (self not factored).
    fn mul_add(&self, s: f64, x: &[T], y: &mut [T]) {
        assert!(!self.factored);
        let (n, b) = (self.n, self.b);
        let s = T::from(s);
        for i in 0..n {
            let row = &self.a[i * (b + 1)..(i + 1) * (b + 1)];
            let mut acc = row[0] * x[i];
            for d in 1..=b.min(n - 1 - i) {
                acc += row[d] * x[i + d];
                y[i + d] += s * row[d] * x[i];
            }
            y[i] += s * acc;
        }
    }

    /// `self ← self + s·other` (same shape).
    fn add_scaled(&mut self, s: f64, other: &SymBand<T>) {
        assert!(self.n == other.n && self.b == other.b);
        let s = T::from(s);
        for (a, o) in self.a.iter_mut().zip(&other.a) {
            *a += s * *o;
        }
    }

    /// In-place LDLᵀ.
    fn factor(&mut self) {
        let (n, b) = (self.n, self.b);
        let w = b + 1;
        for k in 0..n {
            let piv = self.a[k * w];
            let last = (k + b).min(n - 1);
            for i in k + 1..=last {
                let l = self.a[k * w + i - k] / piv;
                for j in i..=last {
                    let ukj = self.a[k * w + j - k];
                    self.a[i * w + j - i] -= l * ukj;
                }
            }
            for i in k + 1..=last {
                let v = self.a[k * w + i - k] / piv;
                self.a[k * w + i - k] = v;
            }
        }
        self.factored = true;
    }

    /// Solve `A x = rhs` in place (after [`SymBand::factor`]).
    fn solve(&self, x: &mut [T]) {
        assert!(self.factored);
        let (n, b) = (self.n, self.b);
        let w = b + 1;
        for k in 0..n {
            let xk = x[k];
            let last = (k + b).min(n - 1);
            for i in k + 1..=last {
                x[i] -= self.a[k * w + i - k] * xk;
            }
        }
        for k in 0..n {
            x[k] = x[k] / self.a[k * w];
        }
        for k in (0..n).rev() {
            let last = (k + b).min(n - 1);
            let mut s = x[k];
            for i in k + 1..=last {
                s -= self.a[k * w + i - k] * x[i];
            }
            x[k] = s;
        }
    }
}

// ---------------------------------------------------------------------------------------------------
// Finite-element track
// ---------------------------------------------------------------------------------------------------

/// Mesh and system matrices of the finite track. Rail nodes i = 0 … bays·ne at x = i·L/ne; a support
/// (sleeper DOF placed just before the node's w, θ) at every node with i % ne == 0.
struct FeTrack {
    le: f64,
    spacing: f64,
    /// DOF of (w, θ) of rail node i.
    dof_w: Vec<usize>,
    dof_t: Vec<usize>,
    n: usize,
    mass: SymBand<f64>,
    /// Bending stiffness of the rail only (the part that carries the rail damping).
    k_rail: SymBand<f64>,
    /// Pad and ballast springs.
    k_sup: SymBand<f64>,
    /// Pad and ballast dashpots.
    c_sup: SymBand<f64>,
    /// Stiffness-proportional rail damping coefficient (s).
    beta_rail: f64,
}

const HALF_BANDWIDTH: usize = 4;

impl FeTrack {
    fn new(p: &Params, bays: usize, ne: usize) -> FeTrack {
        assert!(p.damping.model == DampingModel::Viscous);
        let l = p.support.spacing_m;
        let le = l / ne as f64;
        let nodes = bays * ne + 1;
        let (mut dof_w, mut dof_t, mut dof_s) = (vec![0; nodes], vec![0; nodes], vec![usize::MAX; nodes]);
        let mut n = 0;
        for i in 0..nodes {
            if i % ne == 0 {
                dof_s[i] = n;
                n += 1;
            }
            dof_w[i] = n;
            dof_t[i] = n + 1;
            n += 2;
        }
        let b = HALF_BANDWIDTH;
        let (mut mass, mut k_rail, mut k_sup, mut c_sup) =
            (SymBand::new(n, b), SymBand::new(n, b), SymBand::new(n, b), SymBand::new(n, b));
        let ei = p.rail.youngs_modulus_pa * p.rail.moment_of_inertia_m4;
        let m = p.rail.mass_per_length_kg_m;
        let ke = {
            let c = ei / le.powi(3);
            let l1 = le;
            let l2 = le * le;
            [
                [12.0 * c, 6.0 * l1 * c, -12.0 * c, 6.0 * l1 * c],
                [6.0 * l1 * c, 4.0 * l2 * c, -6.0 * l1 * c, 2.0 * l2 * c],
                [-12.0 * c, -6.0 * l1 * c, 12.0 * c, -6.0 * l1 * c],
                [6.0 * l1 * c, 2.0 * l2 * c, -6.0 * l1 * c, 4.0 * l2 * c],
            ]
        };
        let me = {
            let c = m * le / 420.0;
            let l1 = le;
            let l2 = le * le;
            [
                [156.0 * c, 22.0 * l1 * c, 54.0 * c, -13.0 * l1 * c],
                [22.0 * l1 * c, 4.0 * l2 * c, 13.0 * l1 * c, -3.0 * l2 * c],
                [54.0 * c, 13.0 * l1 * c, 156.0 * c, -22.0 * l1 * c],
                [-13.0 * l1 * c, -3.0 * l2 * c, -22.0 * l1 * c, 4.0 * l2 * c],
            ]
        };
        for e in 0..nodes - 1 {
            let d = [dof_w[e], dof_t[e], dof_w[e + 1], dof_t[e + 1]];
            for r in 0..4 {
                for c in r..4 {
                    // One stored entry per symmetric pair: add each (r ≤ c) once.
                    k_rail.add(d[r], d[c], ke[r][c]);
                    mass.add(d[r], d[c], me[r][c]);
                }
            }
        }
        let s = &p.support;
        let dmp = &p.damping;
        let cp = s.pad_loss_factor * s.pad_stiffness_n_m / (2.0 * PI * dmp.pad_reference_hz);
        let cb = s.ballast_loss_factor * s.ballast_stiffness_n_m / (2.0 * PI * dmp.ballast_reference_hz);
        for i in (0..nodes).step_by(ne) {
            let (w, sl) = (dof_w[i], dof_s[i]);
            for (mat, v) in [(&mut k_sup, s.pad_stiffness_n_m), (&mut c_sup, cp)] {
                mat.add(w, w, v);
                mat.add(sl, sl, v);
                mat.add(w, sl, -v);
            }
            k_sup.add(sl, sl, s.ballast_stiffness_n_m);
            c_sup.add(sl, sl, cb);
            mass.add(sl, sl, s.sleeper_mass_kg);
        }
        let beta_rail = p.rail.loss_factor / (2.0 * PI * dmp.rail_reference_hz);
        FeTrack { le, spacing: l, dof_w, dof_t, n, mass, k_rail, k_sup, c_sup, beta_rail }
    }

    /// Element index and the four (DOF, shape-function value) pairs at position `x` (m).
    fn shape(&self, x: f64) -> [(usize, f64); 4] {
        let mut e = (x / self.le).floor() as usize;
        if e >= self.dof_w.len() - 1 {
            e = self.dof_w.len() - 2;
        }
        let xi = x / self.le - e as f64;
        let l = self.le;
        let (x2, x3) = (xi * xi, xi * xi * xi);
        [
            (self.dof_w[e], 1.0 - 3.0 * x2 + 2.0 * x3),
            (self.dof_t[e], l * (xi - 2.0 * x2 + x3)),
            (self.dof_w[e + 1], 3.0 * x2 - 2.0 * x3),
            (self.dof_t[e + 1], l * (x3 - x2)),
        ]
    }

    fn total_stiffness(&self) -> SymBand<f64> {
        let mut k = self.k_rail.clone();
        k.add_scaled(1.0, &self.k_sup);
        k
    }

    fn total_damping(&self) -> SymBand<f64> {
        let mut c = self.c_sup.clone();
        c.add_scaled(self.beta_rail, &self.k_rail);
        c
    }

    /// Point receptance `N(x) D(ω)⁻¹ N(x)ᵀ` (m/N) at `x` (m), `D = K + iωC − ω²M` (the viscous
    /// laws exactly).
    fn point_receptance(&self, frequency_hz: f64, x: f64) -> C {
        let w = 2.0 * PI * frequency_hz;
        let mut d: SymBand<C> = SymBand::new(self.n, HALF_BANDWIDTH);
        let k = self.total_stiffness();
        let c = self.total_damping();
        for idx in 0..d.a.len() {
            d.a[idx] = C::new(k.a[idx] - w * w * self.mass.a[idx], w * c.a[idx]);
        }
        d.factor();
        let sh = self.shape(x);
        let mut rhs = vec![C::new(0.0, 0.0); self.n];
        for &(i, v) in &sh {
            rhs[i] += C::from(v);
        }
        d.solve(&mut rhs);
        sh.iter().map(|&(i, v)| rhs[i] * v).sum()
    }
}

// ---------------------------------------------------------------------------------------------------
// Direct time integration
// ---------------------------------------------------------------------------------------------------

#[derive(Clone, Copy, Debug)]
struct FeRun {
    bays: usize,
    elements_per_bay: usize,
    steps_per_bay: usize,
    /// Sleeper index of the wheel's starting position.
    start_bay: usize,
    run_in_bays: usize,
    recorded_bays: usize,
}

struct FeHistory {
    force_n: Vec<f64>,
    rail_displacement_m: Vec<f64>,
    static_rail_deflection_m: f64,
    max_newton_iterations: usize,
}

fn hertz(p: &Params) -> HertzContact {
    HertzContact::new(
        p.contact.youngs_modulus_pa,
        p.contact.poisson_ratio,
        p.wheel.radius_m,
        p.contact.rail_head_radius_m,
    )
    .unwrap()
}

fn fe_run(p: &Params, cfg: &FeRun) -> FeHistory {
    let tr = FeTrack::new(p, cfg.bays, cfg.elements_per_bay);
    let l = tr.spacing;
    let v = p.speed_m_s;
    let s = cfg.steps_per_bay;
    assert!(s.is_multiple_of(cfg.elements_per_bay));
    let dt = l / (v * s as f64);
    let total = (cfg.run_in_bays + cfg.recorded_bays) * s;
    assert!((cfg.start_bay + cfg.run_in_bays + cfg.recorded_bays) < cfg.bays);
    let x0 = cfg.start_bay as f64 * l;
    // Position from integer step counts (no drift): the wheel is over a node exactly when it should be.
    let x_at = |k: usize| x0 + (k as f64) * l / s as f64;
    let ch = hertz(p).constant();
    let pl = p.wheel.preload_n;
    let mw = p.wheel.mass_kg;

    let k = tr.total_stiffness();
    let c = tr.total_damping();
    let n = tr.n;

    // Static equilibrium, wheel at rest above the sleeper at x0.
    let mut ks = k.clone();
    ks.factor();
    let mut u = vec![0.0; n];
    let sh0 = tr.shape(x0);
    for &(i, s_) in &sh0 {
        u[i] += s_ * pl;
    }
    ks.solve(&mut u);
    let static_rail: f64 = sh0.iter().map(|&(i, s_)| s_ * u[i]).sum();
    let mut vel = vec![0.0; n];
    let mut acc = vec![0.0; n];
    let mut yw = static_rail + (pl / ch).powf(2.0 / 3.0);
    let (mut vw, mut aw) = (0.0, 0.0);

    // Effective matrix.
    let mut keff = k.clone();
    keff.add_scaled(2.0 / dt, &c);
    keff.add_scaled(4.0 / (dt * dt), &tr.mass);
    keff.factor();

    let (mut tm, mut tc) = (vec![0.0; n], vec![0.0; n]);
    let mut ustar = vec![0.0; n];
    let mut g = vec![0.0; n];
    let mut out = FeHistory {
        force_n: Vec::new(),
        rail_displacement_m: Vec::new(),
        static_rail_deflection_m: static_rail,
        max_newton_iterations: 0,
    };
    let record_from = cfg.run_in_bays * s;
    for step in 1..=total {
        let sh = tr.shape(x_at(step));
        for i in 0..n {
            tm[i] = 4.0 / (dt * dt) * u[i] + 4.0 / dt * vel[i] + acc[i];
            tc[i] = 2.0 / dt * u[i] + vel[i];
            ustar[i] = 0.0;
            g[i] = 0.0;
        }
        tr.mass.mul_add(1.0, &tm, &mut ustar);
        c.mul_add(1.0, &tc, &mut ustar);
        keff.solve(&mut ustar);
        for &(i, s_) in &sh {
            g[i] += s_;
        }
        keff.solve(&mut g);
        let yr_free: f64 = sh.iter().map(|&(i, s_)| s_ * ustar[i]).sum();
        let alpha_r: f64 = sh.iter().map(|&(i, s_)| s_ * g[i]).sum();
        // Wheel: y_w' = yw + dt vw + dt²/4 (aw + (P − f)/M_w).
        let yw_free = yw + dt * vw + dt * dt / 4.0 * (aw + pl / mw);
        let b = dt * dt / (4.0 * mw) + alpha_r;
        let a = yw_free - yr_free;
        // δ = a − b C_H δ^{3/2}: Newton in δ from δ = a (φ convex increasing: monotone from above).
        let (f, iters) = if a <= 0.0 {
            (0.0, 0)
        } else {
            let mut d = a;
            let mut it = 0;
            loop {
                it += 1;
                let phi = d - a + b * ch * d.powf(1.5);
                let dphi = 1.0 + 1.5 * b * ch * d.sqrt();
                let nd = d - phi / dphi;
                let done = (nd - d).abs() <= 1e-14 * d;
                d = nd;
                if done || it >= 50 {
                    assert!(it < 50, "Newton did not converge at step {step}");
                    break;
                }
            }
            (ch * d.max(0.0).powf(1.5), it)
        };
        out.max_newton_iterations = out.max_newton_iterations.max(iters);
        for i in 0..n {
            let un = ustar[i] + f * g[i];
            let an = 4.0 / (dt * dt) * (un - u[i]) - 4.0 / dt * vel[i] - acc[i];
            vel[i] += dt / 2.0 * (acc[i] + an);
            acc[i] = an;
            u[i] = un;
        }
        let awn = (pl - f) / mw;
        yw += dt * vw + dt * dt / 4.0 * (aw + awn);
        vw += dt / 2.0 * (aw + awn);
        aw = awn;
        if step >= record_from && step < total {
            // Record t_k for k = run_in … run_in + recorded − 1 (same instants as rollnoise's loop).
            out.force_n.push(f);
            out.rail_displacement_m.push(sh.iter().map(|&(i, s_)| s_ * u[i]).sum());
        }
    }
    assert_eq!(out.force_n.len(), cfg.recorded_bays * s);
    out
}

/// Complex amplitudes `2 X_n / N` of harmonics n = 1 … n_max of a signal covering whole bays
/// (`steps_per_bay` samples each): DFT bins at multiples of the bay count.
fn harmonics(x: &[f64], steps_per_bay: usize, n_max: usize) -> Vec<C> {
    let len = x.len();
    assert!(len.is_multiple_of(steps_per_bay));
    (1..=n_max)
        .map(|h| {
            let mut z = C::new(0.0, 0.0);
            for (k, &v) in x.iter().enumerate() {
                // bin = h · bays: phase 2π h k / steps_per_bay.
                let ph = -2.0 * PI * (h * (k % steps_per_bay)) as f64 / steps_per_bay as f64;
                z += v * C::from_polar(1.0, ph);
            }
            z * (2.0 / len as f64)
        })
        .collect()
}

fn db(z: C) -> f64 {
    20.0 * z.norm().log10()
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

fn viscous_params() -> Params {
    let mut p = Params::default();
    p.damping.model = DampingModel::Viscous;
    p.wheel.rigid = true;
    p.validate().unwrap();
    p
}

/// [`viscous_params`] at `speed_kmh` and sleeper spacing `spacing_m`.
fn case_params(speed_kmh: f64, spacing_m: f64) -> Params {
    let mut p = Params::default();
    p.damping.model = DampingModel::Viscous;
    p.speed_m_s = speed_kmh / 3.6;
    p.support.spacing_m = spacing_m;
    p.wheel.rigid = true;
    p.validate().unwrap();
    p
}

const N_HARM: usize = 8;
const RUN_IN_BAYS: usize = 35;
const RECORDED_BAYS: usize = 20;

/// FE configuration with `steps_per_bay` time steps per bay: 150 bays, 16 elements per bay (l_e =
/// 37.5 mm; the element-passing frequency v/l_e is then harmonic 16, outside the compared range), the
/// wheel starting above sleeper 45 and rolling 55 bays (both rail ends ≥ 45 bays = 27 m away).
fn cfg(steps_per_bay: usize) -> FeRun {
    FeRun {
        bays: 150,
        elements_per_bay: 16,
        steps_per_bay,
        start_bay: 45,
        run_in_bays: RUN_IN_BAYS,
        recorded_bays: RECORDED_BAYS,
    }
}

/// The two reference FE runs, shared between tests (computed once).
fn fe_reference(steps_per_bay: usize) -> &'static FeHistory {
    static FE_256: OnceLock<FeHistory> = OnceLock::new();
    static FE_512: OnceLock<FeHistory> = OnceLock::new();
    let cell = match steps_per_bay {
        256 => &FE_256,
        512 => &FE_512,
        _ => unreachable!(),
    };
    cell.get_or_init(|| {
        let t = Instant::now();
        let h = fe_run(&viscous_params(), &cfg(steps_per_bay));
        eprintln!("FE run, {steps_per_bay} steps/bay: {:.1} s", t.elapsed().as_secs_f64());
        h
    })
}

fn fe_harmonics(steps_per_bay: usize) -> Vec<C> {
    harmonics(&fe_reference(steps_per_bay).force_n, steps_per_bay, N_HARM)
}

/// Lag-0 weight (instantaneous compliance) of the causal FOH kernel from the FE track:
/// `w(0; ξ) = ∫_0^{Δt} h(τ; ξ)(1 − τ/Δt) dτ` is the displacement at the load point at the end of a
/// force ramp 0 → 1 N over one step Δt from rest (docs/theory.md §4), here with `nsub` Newmark sub-steps on
/// a short track (`bays`, `ne` elements per bay; the point in the middle bay). The load's advance
/// within the step (vΔt = L/128) is neglected, as the table does.
fn fe_lag0(p: &Params, dt: f64, local_x: &[f64], bays: usize, ne: usize, nsub: usize) -> Vec<f64> {
    let tr = FeTrack::new(p, bays, ne);
    let n = tr.n;
    let h = dt / nsub as f64;
    let c = tr.total_damping();
    let mut keff = tr.total_stiffness();
    keff.add_scaled(2.0 / h, &c);
    keff.add_scaled(4.0 / (h * h), &tr.mass);
    keff.factor();
    let (mut tm, mut tc, mut rhs) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    local_x
        .iter()
        .map(|&xl| {
            let sh = tr.shape((bays / 2) as f64 * tr.spacing + xl);
            let (mut u, mut v, mut a) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            for step in 1..=nsub {
                for i in 0..n {
                    tm[i] = 4.0 / (h * h) * u[i] + 4.0 / h * v[i] + a[i];
                    tc[i] = 2.0 / h * u[i] + v[i];
                    rhs[i] = 0.0;
                }
                tr.mass.mul_add(1.0, &tm, &mut rhs);
                c.mul_add(1.0, &tc, &mut rhs);
                for &(i, sv) in &sh {
                    rhs[i] += sv * step as f64 / nsub as f64;
                }
                keff.solve(&mut rhs);
                for i in 0..n {
                    let an = 4.0 / (h * h) * (rhs[i] - u[i]) - 4.0 / h * v[i] - a[i];
                    v[i] += h / 2.0 * (a[i] + an);
                    a[i] = an;
                    u[i] = rhs[i];
                }
            }
            sh.iter().map(|&(i, sv)| sv * u[i]).sum()
        })
        .collect()
}

/// The kernel table at 128 load positions per bay (= steps per bay: no interpolation between
/// positions), built once.
fn table_at_every_step() -> &'static MovingIrfTable {
    static T: OnceLock<MovingIrfTable> = OnceLock::new();
    T.get_or_init(|| {
        let mut p = viscous_params();
        p.simulation.irf_positions_per_bay = Some(p.grid().steps_per_bay);
        let t = Instant::now();
        let table = MovingIrfTable::build(&MovingIrfKey::for_params(&p), &mut |_| true).unwrap();
        eprintln!("rollnoise table, {} positions/bay: {:.1} s", p.grid().steps_per_bay, t.elapsed().as_secs_f64());
        table
    })
}

/// The exact lag-0 weight at the 128 step positions of a bay, from the FE ramp response (8 bays,
/// 32 elements per bay, 500 sub-steps; converged to 2e-6, see
/// [`loop_with_exact_lag0_weight_matches_fe_time_integration`]).
fn exact_lag0(p: &Params) -> Vec<f64> {
    let s = p.grid().steps_per_bay;
    let l = p.support.spacing_m;
    let xs: Vec<f64> = (0..s).map(|q| q as f64 * l / s as f64).collect();
    fe_lag0(p, p.time_step_s(), &xs, 8, 32, 500)
}

/// rollnoise's loop on a smooth rail (rigid wheel, viscous damping), as in the module docs.
fn rollnoise_run(p: &Params, table: &MovingIrfTable) -> rollnoise::simulation::History {
    rollnoise_run_bays(p, table, RUN_IN_BAYS, RECORDED_BAYS)
}

/// rollnoise's loop on a smooth rail with `run_in_bays` discarded and `recorded_bays` recorded.
fn rollnoise_run_bays(
    p: &Params,
    table: &MovingIrfTable,
    run_in_bays: usize,
    recorded_bays: usize,
) -> rollnoise::simulation::History {
    let s = table.key.steps_per_bay;
    assert_eq!(p.grid().steps_per_bay, s);
    assert!((table.key.time_step_s / (p.support.spacing_m / (p.speed_m_s * s as f64)) - 1.0).abs() < 1e-12);
    let rough = vec![0.0; (run_in_bays + recorded_bays) * s];
    run(&Model::new(p).unwrap().with_rigid_wheel(), table, &rough, run_in_bays * s, recorded_bays * s, &mut |_| true)
        .unwrap()
}

/// Print the per-harmonic table; return (harmonic, level difference dB, phase difference °).
fn compare_table(label: &str, rn: &[C], fe: &[C]) -> Vec<(usize, f64, f64)> {
    let p = viscous_params();
    compare_table_at(label, p.speed_m_s / p.support.spacing_m, rn, fe)
}

/// [`compare_table`] with the sleeper-passing frequency `f1` (Hz) given.
fn compare_table_at(label: &str, f1: f64, rn: &[C], fe: &[C]) -> Vec<(usize, f64, f64)> {
    eprintln!("{label}");
    eprintln!("  n   f (Hz)  rollnoise (dB re 1 N)  FE (dB re 1 N)  diff (dB)  phase diff (°)");
    (0..rn.len())
        .map(|i| {
            let d = db(rn[i]) - db(fe[i]);
            let ph = (rn[i] / fe[i]).arg().to_degrees();
            eprintln!(
                "  {:1} {:8.1} {:16.3} {:17.3} {:+12.3} {:+12.2}",
                i + 1,
                (i + 1) as f64 * f1,
                db(rn[i]),
                db(fe[i]),
                d,
                ph
            );
            (i + 1, d, ph)
        })
        .collect()
}

/// Mean rail deflection under the wheel, rollnoise vs FE (512 steps/bay); returns the relative
/// difference.
fn compare_mean_deflection(h: &rollnoise::simulation::History) -> f64 {
    compare_mean_deflection_with(h, fe_reference(512))
}

/// [`compare_mean_deflection`] against a given FE history.
fn compare_mean_deflection_with(h: &rollnoise::simulation::History, fe: &FeHistory) -> f64 {
    let (mr, mf) = (mean(&h.rail_displacement_m), mean(&fe.rail_displacement_m));
    eprintln!(
        "mean rail deflection under the wheel: rollnoise {:.5} mm, FE {:.5} mm ({:+.4} %); mean force {:.3} / {:.3} N",
        mr * 1e3,
        mf * 1e3,
        100.0 * (mr / mf - 1.0),
        mean(&h.force_n),
        mean(&fe.force_n)
    );
    eprintln!(
        "static deflection (rollnoise: rolling static load; FE: wheel at rest above a sleeper): {:.5} / {:.5} mm",
        h.static_rail_deflection_m * 1e3,
        fe.static_rail_deflection_m * 1e3
    );
    mr / mf - 1.0
}

/// FE point receptance against the exact periodic receptance at the harmonic frequencies n·v/L,
/// n = 1 … 8, above a sleeper, at mid-span and at two points inside elements: within 0.01 dB and
/// 0.05° (observed ≤ 0.001 dB: Hermite elements converge as (k l_e)⁴, and 150 bays with the point in
/// the middle are effectively infinite at these decay rates).
#[test]
fn fe_point_receptance_matches_exact_periodic_track() {
    let p = viscous_params();
    let track = Track::new(&p);
    let c = cfg(256);
    let fe = FeTrack::new(&p, c.bays, c.elements_per_bay);
    let l = p.support.spacing_m;
    let f1 = p.speed_m_s / l;
    let mut worst: f64 = 0.0;
    eprintln!("point receptance, FE ({} el/bay, {} bays) vs exact periodic track", c.elements_per_bay, c.bays);
    for h in 1..=N_HARM {
        let f = h as f64 * f1;
        let floq = track.at(f).floquet(0);
        for frac in [0.0, 3.0 / 32.0, 0.3, 0.5] {
            let xl = frac * l;
            let exact = floq.green(xl, xl);
            let got = fe.point_receptance(f, (c.bays / 2) as f64 * l + xl);
            let d = db(got) - db(exact);
            let dphi = (got / exact).arg().to_degrees();
            eprintln!(
                "  {f:7.1} Hz  x/L = {frac:.4}: exact {:8.3} dB, FE {:8.3} dB, diff {d:+.4} dB, {dphi:+.3}°",
                db(exact),
                db(got)
            );
            assert!(d.abs() < 0.01 && dphi.abs() < 0.05, "{f} Hz, x/L = {frac}: {d} dB, {dphi}°");
            worst = worst.max(d.abs());
        }
    }
    eprintln!("  worst |diff| {worst:.4} dB");
}

/// The FE reference is converged:
/// - Δt: halving from 256 to 512 steps per bay (Δt ≈ 28 → 14 µs, i.e. T/32 → T/64 at 8·v/L ≈
///   1.1 kHz) changes every harmonic n = 1 … 8 by < 0.05 dB (observed ≤ 0.034 dB at n = 8, ≤ 0.01 dB
///   for n ≤ 7; second order, so the 512 result is within ~0.01 dB of the limit);
/// - mesh: 32 instead of 16 elements per bay, < 0.02 dB (observed ≤ 0.0002 dB);
/// - length and end reflections: 250 instead of 150 bays with the wheel 95 instead of 45 bays from the
///   near end, < 0.02 dB (observed ≤ 0.0001 dB).
///
/// 8 elements per bay would not do: its element-passing frequency v/l_e is harmonic 8 itself
/// (printed for the record: harmonics 6, 7, 8 off by −0.5, +3.7, +18.5 dB).
#[test]
fn fe_reference_is_converged_in_time_step_mesh_and_length() {
    let p = viscous_params();
    let (fe256, fe512) = (fe_harmonics(256), fe_harmonics(512));
    eprintln!(
        "FE Δt halving, 256 → 512 steps/bay (max Newton iterations per step {}):",
        fe_reference(512).max_newton_iterations
    );
    for n in 0..N_HARM {
        let d = db(fe512[n]) - db(fe256[n]);
        eprintln!("  n = {}: {:.3} → {:.3} dB ({d:+.4} dB)", n + 1, db(fe256[n]), db(fe512[n]));
        assert!(d.abs() < 0.05, "FE not converged in Δt at harmonic {}: {d} dB", n + 1);
    }
    let variants = [
        ("32 elements/bay", FeRun { elements_per_bay: 32, ..cfg(256) }, true),
        ("250 bays, start at bay 95", FeRun { bays: 250, start_bay: 95, ..cfg(256) }, true),
        ("8 elements/bay (not used)", FeRun { elements_per_bay: 8, ..cfg(256) }, false),
    ];
    for (label, c, check) in variants {
        let t = Instant::now();
        let h = fe_run(&p, &c);
        let a = harmonics(&h.force_n, c.steps_per_bay, N_HARM);
        eprintln!("FE {label} ({:.1} s) vs 16 elements/bay, 150 bays (256 steps/bay):", t.elapsed().as_secs_f64());
        for n in 0..N_HARM {
            let d = db(a[n]) - db(fe256[n]);
            eprintln!("  n = {}: {:.3} vs {:.3} dB ({d:+.4} dB)", n + 1, db(a[n]), db(fe256[n]));
            if check {
                assert!(d.abs() < 0.02, "{label}: harmonic {}: {d} dB", n + 1);
            }
        }
    }
}

/// The loop itself (history convolution, first-order hold, Newton on the Hertz law, rigid-wheel
/// stepper), isolated from the construction of the kernel: rollnoise's kernel at every step position
/// (128 per bay, no interpolation) with its lag-0 weight replaced by the exact causal one from the FE
/// ramp response ([`fe_lag0`]), against the FE time integration (512 steps/bay): the contact-force
/// harmonics n·v/L, n = 1 … 8 — all of them, down to 60 dB below the fundamental — within 0.1 dB
/// and 1°, and the mean rail deflection under the wheel within 0.1 %. Observed: ≤ 0.034 dB,
/// ≤ 0.5°, 0.001 %. Both sides' discretisation errors are ≲ 0.03 dB (rollnoise at 128 steps/bay,
/// docs/theory.md §4; the FE's Δt halving above), so 0.1 dB is a real test.
///
/// Also checks the FE ramp response itself: 8 → 16 bays, 32 → 64 elements per bay and 500 → 2000
/// sub-steps change it by < 1e-5 (observed 1.4e-6).
#[test]
fn loop_with_exact_lag0_weight_matches_fe_time_integration() {
    let mut p = viscous_params();
    p.simulation.irf_positions_per_bay = Some(p.grid().steps_per_bay);
    let s = p.grid().steps_per_bay;
    let l = p.support.spacing_m;
    let w0 = exact_lag0(&p);
    let finer = fe_lag0(&p, p.time_step_s(), &[0.0, 0.5 * l], 16, 64, 2000);
    for (a, b) in [(w0[0], finer[0]), (w0[s / 2], finer[1])] {
        assert!((a / b - 1.0).abs() < 1e-5, "FE ramp response not converged: {a:e} vs {b:e}");
    }
    let mut table = table_at_every_step().clone();
    for (w, e) in table.weights.iter_mut().zip(&w0) {
        w[0] = *e;
    }
    let h = rollnoise_run(&p, &table);
    let rn = harmonics(&h.force_n, s, N_HARM);
    let rows = compare_table(
        "rollnoise (128 positions/bay, exact lag-0 weight) vs FE (512 steps/bay)",
        &rn,
        &fe_harmonics(512),
    );
    let dm = compare_mean_deflection(&h);
    assert!(dm.abs() < 1e-3, "mean rail deflection differs by {dm}");
    for (n, d, ph) in rows {
        assert!(d.abs() < 0.1 && ph.abs() < 1.0, "harmonic {n}: {d:+.3} dB, {ph:+.2}°");
    }
}

/// As [`loop_with_exact_lag0_weight_matches_fe_time_integration`] with the kernel exactly as
/// `MovingIrfTable::build` makes it (128 positions per bay): the same 0.1 dB and 1°.
///
/// History: with the lag-0 weight `2 Re ∫_0^{1/Δt} G(f) K₊(f) df` (integral stopped at 1/Δt) this
/// failed by up to −0.21 dB at n = 5: the weight was 2.20–2.45 % below the exact causal value
/// `∫_0^{Δt} h(τ)(1 − τ/Δt) dτ` (FE ramp response), by more above a sleeper than at mid-span. The
/// one-sided hold kernel decays only like 1/f, so `G K₊ ~ f^{−5/2}`; the table now integrates to
/// 8/Δt and adds the free-beam asymptote beyond (`lag0_tail` in src/track/moving.rs).
#[test]
fn loop_with_kernel_as_built_matches_fe_time_integration() {
    let mut p = viscous_params();
    p.simulation.irf_positions_per_bay = Some(p.grid().steps_per_bay);
    let table = table_at_every_step();
    let w0 = exact_lag0(&p);
    let dev: Vec<f64> = table.weights.iter().zip(&w0).map(|(w, e)| 100.0 * (w[0] / e - 1.0)).collect();
    eprintln!(
        "lag-0 weight, table vs FE ramp response: {:+.3} % above a sleeper, {:+.3} % at mid-span",
        dev[0],
        dev[dev.len() / 2]
    );
    let h = rollnoise_run(&p, table);
    let rn = harmonics(&h.force_n, p.grid().steps_per_bay, N_HARM);
    let rows =
        compare_table("rollnoise (128 positions/bay, kernel as built) vs FE (512 steps/bay)", &rn, &fe_harmonics(512));
    let dm = compare_mean_deflection(&h);
    assert!(dm.abs() < 1e-3, "mean rail deflection differs by {dm}");
    let failures: Vec<String> = rows
        .iter()
        .filter(|(_, d, ph)| d.abs() > 0.1 || ph.abs() > 1.0)
        .map(|(n, d, ph)| format!("harmonic {n}: {d:+.3} dB, {ph:+.2}°"))
        .collect();
    assert!(failures.is_empty(), "harmonics disagree: {failures:?}");
}

/// rollnoise exactly as in the module docs (default kernel grid: 32 load positions per bay,
/// trigonometric interpolation between them) against the FE reference: all eight harmonics (up to
/// f_pp ≈ 8 v/L, where the paper's broadband parametric excitation lies) within 0.2 dB, and the mean
/// deflection within 1 %. Measured ≤ 0.05 dB.
///
/// History: with 16 positions and linear interpolation rollnoise was low by 0.11, 0.46, 1.05,
/// 1.79 dB at n = 1 … 4: linear interpolation of a position dependence at harmonic n sampled at Q
/// points per bay keeps ≈ sinc²(n/Q) of it. docs/theory.md §2's "16 positions reproduce 128 within 1e-4 of
/// the IRF maximum" is true but is not the measure that matters: the parametric excitation is the
/// small position-dependent part. Trigonometric interpolation from 16 positions fixed n ≤ 4
/// (≤ 0.05 dB) but not n = 5 … 8 (+0.3 … +2.3 dB, content above Q/2 aliased); 32 positions fix all.
#[test]
fn default_loop_matches_fe_time_integration() {
    let p = viscous_params();
    let t = Instant::now();
    let table = MovingIrfTable::build(&MovingIrfKey::for_params(&p), &mut |_| true).unwrap();
    let h = rollnoise_run(&p, &table);
    eprintln!(
        "rollnoise, default {} positions/bay: table + loop {:.1} s",
        p.grid().irf_positions_per_bay,
        t.elapsed().as_secs_f64()
    );
    let rn = harmonics(&h.force_n, p.grid().steps_per_bay, N_HARM);
    let fe = fe_harmonics(512);
    let rows = compare_table("rollnoise (default grid) vs FE (512 steps/bay)", &rn, &fe);
    let top = fe.iter().map(|z| db(*z)).fold(f64::NEG_INFINITY, f64::max);
    let dm = compare_mean_deflection(&h);
    assert!(dm.abs() < 1e-2, "mean rail deflection differs by {dm}");
    assert!(top.is_finite());
    let failures: Vec<String> =
        rows.iter().filter(|(_, d, _)| d.abs() > 0.2).map(|(n, d, _)| format!("harmonic {n}: {d:+.3} dB")).collect();
    assert!(failures.is_empty(), "harmonics disagree: {failures:?}");
}

// ---------------------------------------------------------------------------------------------------
// Other speeds and sleeper spacings
// ---------------------------------------------------------------------------------------------------

/// The operating points beyond Table 1's 300 km/h / 0.6 m: (speed km/h, sleeper spacing m).
const CASES: [(f64, f64); 5] = [(80.0, 0.6), (140.0, 0.6), (350.0, 0.6), (300.0, 0.65), (300.0, 0.8)];

/// FE time steps per bay at every speed. What the FE must resolve is the periodic steady state,
/// whose force lines are the harmonics n·v/L, and the moving load's passage over the elements
/// (element-passing harmonic 16): both scale with v/L, so the Newmark period error at harmonic n,
/// ≈ (2πn/S)²/12, is the same at every speed for a fixed S. 512 (≥ 64 steps per period of n = 8):
/// halving to 256 changes harmonics 1–3 by ≤ 0.006 dB in every case
/// ([`fe_reference_is_converged_at_other_speeds_and_spacings`]); 1024 changed them by ≤ 0.002 dB
/// (checked once, 80 km/h … 0.8 m).
const CASE_FE_STEPS_PER_BAY: usize = 512;
/// Run-in time (s), as whole bays: what has to decay is the start-up transient (the wheel starts
/// at rest in the static deflection), a matter of time, not of bays; 0.25 s is the 35 bays of the
/// 300 km/h reference. Doubling it (or, at 80 km/h, halving it) changed no harmonic (< 0.001 dB).
const CASE_RUN_IN_S: f64 = 0.25;
/// Recorded bays after the run-in: the response is bay-periodic, so a few whole bays suffice.
const CASE_RECORDED_BAYS: usize = 10;
/// Rail beyond the wheel's path at each end (bays): 45 bays ≥ 27 m; 90 changes nothing (< 0.001 dB,
/// checked at 80 km/h, where the wheel stays longest in the mesh, and at 0.8 m).
const CASE_MARGIN_BAYS: usize = 45;

/// Viscous, rigid-wheel parameters of `CASES[i]`.
fn case_params_of(i: usize) -> Params {
    let (kmh, l) = CASES[i];
    case_params(kmh, l)
}

/// FE configuration of a case with `steps_per_bay` (see the constants above).
fn case_cfg(p: &Params, steps_per_bay: usize) -> FeRun {
    let run_in_bays = (CASE_RUN_IN_S * p.speed_m_s / p.support.spacing_m).ceil() as usize;
    FeRun {
        bays: 2 * CASE_MARGIN_BAYS + run_in_bays + CASE_RECORDED_BAYS + 1,
        elements_per_bay: 16,
        steps_per_bay,
        start_bay: CASE_MARGIN_BAYS,
        run_in_bays,
        recorded_bays: CASE_RECORDED_BAYS,
    }
}

fn case_label(i: usize) -> String {
    let (kmh, l) = CASES[i];
    format!("{kmh} km/h, L = {l} m")
}

/// The FE reference of `CASES[i]` at [`CASE_FE_STEPS_PER_BAY`], computed once (shared by the
/// comparison and the convergence test).
fn case_fe_reference(i: usize) -> &'static FeHistory {
    static CELLS: [OnceLock<FeHistory>; CASES.len()] = [const { OnceLock::new() }; CASES.len()];
    CELLS[i].get_or_init(|| {
        let p = case_params_of(i);
        let t = Instant::now();
        let h = fe_run(&p, &case_cfg(&p, CASE_FE_STEPS_PER_BAY));
        eprintln!("{}: FE run, {CASE_FE_STEPS_PER_BAY} steps/bay: {:.1} s", case_label(i), t.elapsed().as_secs_f64());
        h
    })
}

/// rollnoise with its automatic grid, exactly as the pipeline builds it (`Workspace::kernel_tables`:
/// Δt from the band range, 32 load positions, IRF length from the kernel's decay), on a smooth rail,
/// against the FE reference of `CASES[i]`: harmonics n·v/L, n = 1 … 8 printed; n = 1 … 3 asserted
/// within 0.1 dB and 1°, and the mean rail deflection under the wheel within 1 %.
fn check_default_grid_case(i: usize) {
    let p = case_params_of(i);
    let c = case_cfg(&p, CASE_FE_STEPS_PER_BAY);
    let t = Instant::now();
    let mut workspace = rollnoise::workspace::Workspace::new();
    let (table, _) = workspace.kernel_tables(&p, &mut |_, _| true).unwrap();
    let h = rollnoise_run_bays(&p, table, c.run_in_bays, c.recorded_bays);
    let k = &table.key;
    eprintln!(
        "{}: rollnoise automatic grid: {} steps/bay (fs = {:.0} Hz), {} positions/bay, IRF {:.3} s (tail fraction {:.2} %); \
         tables + loop {:.1} s; run-in {} bays, {} recorded",
        case_label(i),
        k.steps_per_bay,
        1.0 / k.time_step_s,
        k.positions_per_bay,
        k.lags as f64 * k.time_step_s,
        100.0 * table.tail_fraction(rollnoise::workspace::DECAY_CHECK_CONTACT_COMPLIANCE_M_PER_N),
        t.elapsed().as_secs_f64(),
        c.run_in_bays,
        c.recorded_bays
    );
    let rn = harmonics(&h.force_n, k.steps_per_bay, N_HARM);
    let fe_h = case_fe_reference(i);
    let fe = harmonics(&fe_h.force_n, CASE_FE_STEPS_PER_BAY, N_HARM);
    let f1 = p.speed_m_s / p.support.spacing_m;
    let rows = compare_table_at(
        &format!("{}: rollnoise (automatic grid) vs FE ({CASE_FE_STEPS_PER_BAY} steps/bay)", case_label(i)),
        f1,
        &rn,
        &fe,
    );
    let dm = compare_mean_deflection_with(&h, fe_h);
    assert!(dm.abs() < 1e-2, "{}: mean rail deflection differs by {dm}", case_label(i));
    let failures: Vec<String> = rows
        .iter()
        .filter(|&&(n, d, ph)| n <= 3 && !(d.abs() < 0.1 && ph.abs() < 1.0))
        .map(|(n, d, ph)| format!("harmonic {n}: {d:+.3} dB, {ph:+.2}°"))
        .collect();
    assert!(failures.is_empty(), "{}: harmonics disagree: {failures:?}", case_label(i));
}

/// 80 km/h (v/L = 37 Hz; rollnoise 480 steps/bay). Measured: n = 1 … 3 within 0.02 dB, 0.05°.
#[test]
fn default_grid_matches_fe_time_integration_at_80_kmh() {
    check_default_grid_case(0);
}

/// 140 km/h (v/L = 65 Hz; 288 steps/bay). Measured: n = 1 … 3 within 0.02 dB, 0.12°.
#[test]
fn default_grid_matches_fe_time_integration_at_140_kmh() {
    check_default_grid_case(1);
}

/// 350 km/h (v/L = 162 Hz; 128 steps/bay, fs = 20.7 kHz). Measured: n = 1 … 3 within 0.02 dB, 0.1°.
#[test]
fn default_grid_matches_fe_time_integration_at_350_kmh() {
    check_default_grid_case(2);
}

/// 300 km/h on 0.65 m sleeper spacing (v/L = 128 Hz; 160 steps/bay). Measured: n = 1 … 3 within
/// 0.01 dB, 0.03°.
#[test]
fn default_grid_matches_fe_time_integration_at_0_65_m_spacing() {
    check_default_grid_case(3);
}

/// 300 km/h on 0.8 m sleeper spacing (v/L = 104 Hz; 192 steps/bay; the decay check doubles the IRF
/// to 0.1 s). Measured: n = 1 … 3 within 0.05 dB, 0.51° — the largest of the cases, and the IRF
/// length's: with `irf_length_s` = 0.2 s they fall to ≤ 0.005 dB, 0.02°.
#[test]
fn default_grid_matches_fe_time_integration_at_0_8_m_spacing() {
    check_default_grid_case(4);
}

/// The FE references of [`CASES`] are converged: halving Δt (512 → 256 steps per bay) changes
/// harmonics n = 1 … 3 by < 0.02 dB in every case (measured ≤ 0.006 dB; second order, so 512 is
/// within ~0.002 dB of the limit, as a 1024-step run confirmed); 32 instead of 16 elements per bay
/// (at 256 steps/bay) at 350 km/h (harmonics up to 1.3 kHz) and at 0.8 m (the longest elements,
/// 50 mm) changes them by < 0.01 dB (measured ≤ 0.0002 dB); 90 instead of 45 bays of rail beyond the
/// wheel's path at 80 km/h (the longest stay in the mesh) by < 0.01 dB (measured < 0.001 dB). All
/// eight harmonics are printed.
#[test]
fn fe_reference_is_converged_at_other_speeds_and_spacings() {
    let mut failures = Vec::new();
    let mut check = |label: String, a: &[C], b: &[C], tol: f64| {
        eprintln!("{label}:");
        for n in 0..N_HARM {
            let d = db(a[n]) - db(b[n]);
            eprintln!("  n = {}: {:.3} vs {:.3} dB ({d:+.4} dB)", n + 1, db(a[n]), db(b[n]));
            if n < 3 && (d.is_nan() || d.abs() >= tol) {
                failures.push(format!("{label}: harmonic {}: {d:+.4} dB", n + 1));
            }
        }
    };
    for i in 0..CASES.len() {
        let p = case_params_of(i);
        let t = Instant::now();
        let coarse = harmonics(&fe_run(&p, &case_cfg(&p, 256)).force_n, 256, N_HARM);
        let el = t.elapsed().as_secs_f64();
        let fine = harmonics(&case_fe_reference(i).force_n, CASE_FE_STEPS_PER_BAY, N_HARM);
        check(
            format!("{}: FE 256 vs {CASE_FE_STEPS_PER_BAY} steps/bay ({el:.1} s)", case_label(i)),
            &coarse,
            &fine,
            0.02,
        );
        let mut variants = Vec::new();
        if CASES[i].0 > 300.0 || CASES[i].1 > 0.7 {
            variants.push(("32 elements/bay", FeRun { elements_per_bay: 32, ..case_cfg(&p, 256) }));
        }
        if CASES[i].0 < 100.0 {
            let c = case_cfg(&p, 256);
            variants.push((
                "90 bays of margin",
                FeRun { bays: c.bays + 2 * CASE_MARGIN_BAYS, start_bay: 2 * CASE_MARGIN_BAYS, ..c },
            ));
        }
        for (what, c) in variants {
            let t = Instant::now();
            let a = harmonics(&fe_run(&p, &c).force_n, 256, N_HARM);
            let el = t.elapsed().as_secs_f64();
            check(
                format!("{}: FE {what} vs 16 elements/bay, 45 bays (256 steps/bay; {el:.1} s)", case_label(i)),
                &a,
                &coarse,
                0.01,
            );
        }
    }
    assert!(failures.is_empty(), "FE reference not converged: {failures:?}");
}
