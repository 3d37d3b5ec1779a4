//! The model of one run: the physical components built once from validated [`Params`] — the track,
//! the wheel, the Hertz contact, the filtered roughness spectrum and the time grid — which the
//! time-domain loop ([`crate::simulation`]) and the frequency-domain model
//! ([`crate::frequency_domain`]) both consume, as siblings, with one error type ([`Error`]).
//!
//! Building a [`Model`] is cheap (no kernel, no table): the expensive rail kernels are cached per
//! track and grid by [`crate::workspace::Workspace`].

use crate::contact::HertzContact;
use crate::error::Error;
use crate::grid::SimulationGrid;
use crate::params::Params;
use crate::roughness::{RoughnessPsd, RoughnessSpectrumKind};
use crate::track::Track;
use crate::wheel::Wheel;

/// The roughness PSD of `roughness` after its contact filter at wheel load `preload_n` (N), with the
/// contact's half-length along the rail at that load (docs/theory.md §5.4).
fn filtered_psd(
    roughness: &crate::roughness::RoughnessParams,
    contact: &HertzContact,
    preload_n: f64,
) -> Result<RoughnessPsd, Error> {
    let half_length = contact.ellipse(preload_n).half_length_along_rail_m;
    roughness.psd(preload_n, half_length).map_err(|e| Error::Setup(e.to_string()))
}

/// The validated components of one parameter set.
#[derive(Clone, Debug)]
pub struct Model {
    /// The parameters the components were built from (for the settings that are not components:
    /// radiation, record length, Welch segment, and for messages).
    pub params: Params,
    /// Rail on periodic supports (docs/theory.md §1).
    pub track: Track,
    /// Rigid mass, preload and elastic modes at the rolling speed (docs/theory.md §3).
    pub wheel: Wheel,
    /// Hertz contact of the wheel and rail-head radii (docs/theory.md §4).
    pub contact: HertzContact,
    /// Roughness wavenumber PSD after the contact filter at the preload (docs/theory.md §5); `None`
    /// for a smooth rail.
    pub roughness: Option<RoughnessPsd>,
    /// The time grid: Δt, steps per bay, kernel positions and length (docs/theory.md §8).
    pub grid: SimulationGrid,
}

impl Model {
    /// Validate `params` and build the components.
    ///
    /// # Errors
    /// [`Error::Params`] for an invalid parameter (the message names the field, unit and range);
    /// [`Error::Setup`] for a contact geometry or roughness spectrum that cannot be built.
    pub fn new(params: &Params) -> Result<Model, Error> {
        params.validate()?;
        let c = &params.contact;
        let contact =
            HertzContact::new(c.youngs_modulus_pa, c.poisson_ratio, params.wheel.radius_m, c.rail_head_radius_m)
                .map_err(|e| Error::Setup(e.to_string()))?;
        let roughness = if params.roughness.spectrum == RoughnessSpectrumKind::Smooth {
            None
        } else {
            Some(filtered_psd(&params.roughness, &contact, params.wheel.preload_n)?)
        };
        Ok(Model {
            track: Track::new(params),
            wheel: Wheel::new(params),
            contact,
            roughness,
            grid: params.grid(),
            params: params.clone(),
        })
    }

    /// Rolling speed v (m/s).
    pub fn speed_m_s(&self) -> f64 {
        self.params.speed_m_s
    }

    /// Steps of run-in and of the recorded part (whole bays of the grid's steps per bay,
    /// [`Params::run_bays`]): the record covers at least `simulation.duration_s`, and at least one bay.
    pub fn step_counts(&self) -> (usize, usize) {
        let s = self.grid.steps_per_bay;
        let (run_in, recorded) = self.params.run_bays();
        (run_in * s, recorded * s)
    }

    /// The roughness under the wheel at each of `steps` steps of the grid's Δt (m), at `x_k = k·vΔt`:
    /// the measured profile `roughness.profile` if there is one, detrended, contact-filtered and
    /// resampled onto `vΔt` (docs/theory.md §5.9, [`crate::roughness::MeasuredProfile::resample`]);
    /// else synthesised from the filtered spectrum with the seed (docs/theory.md §5.6); zero for a
    /// smooth rail. It is [`Self::roughness_profile_at_0_db`] times [`Self::roughness_gain`].
    ///
    /// # Errors
    /// [`Error::Setup`] if the spectrum cannot be synthesised on this grid, or if `steps` reach beyond
    /// the measured profile (never wrapped around; [`Params::validate`] refuses such a run first).
    pub fn roughness_profile(&self, steps: usize) -> Result<Vec<f64>, Error> {
        Ok(self.scale_roughness_profile(&self.roughness_profile_at_0_db(steps)?))
    }

    /// The ISO 3095 spectrum's offset as a gain on the synthesised profile, `10^(offset/20)`
    /// (docs/theory.md §5.6): the offset scales every band's mean square by `10^(offset/10)`, so every
    /// bin's amplitude `√(2E_m)` by its square root, and the phases do not depend on the spectrum.
    /// 1 for the other spectra and a measured profile, which the offset does not enter.
    pub fn roughness_gain(&self) -> f64 {
        let r = &self.params.roughness;
        if r.spectrum == RoughnessSpectrumKind::Iso3095 && r.profile.is_none() {
            10f64.powf(r.offset_db / 20.0)
        } else {
            1.0
        }
    }

    /// [`Self::roughness_profile`] before its gain: for the ISO 3095 spectrum the profile of its
    /// 0 dB offset, otherwise the profile itself. It depends on the parameters other than
    /// `roughness.offset_db` only, so that a change of the offset alone rescales a kept one
    /// ([`crate::workspace::Workspace::roughness_profile`]).
    ///
    /// # Errors
    /// As [`Self::roughness_profile`].
    pub fn roughness_profile_at_0_db(&self, steps: usize) -> Result<Vec<f64>, Error> {
        let Some(psd) = &self.roughness else {
            return Ok(vec![0.0; steps]);
        };
        let dx = self.speed_m_s() * self.grid.time_step_s;
        let r = &self.params.roughness;
        if let Some(measured) = &r.profile {
            // The contact filter of the synthesised path, applied to the measured profile's spectrum.
            return measured.resample(psd.filter(), dx, steps).map_err(|e| Error::Setup(e.to_string()));
        }
        let at_0_db = if r.spectrum == RoughnessSpectrumKind::Iso3095 {
            let unit = crate::roughness::RoughnessParams { offset_db: 0.0, ..r.clone() };
            Some(filtered_psd(&unit, &self.contact, self.wheel.preload_n)?)
        } else {
            None
        };
        let profile =
            at_0_db.as_ref().unwrap_or(psd).synthesize(dx, steps, r.seed).map_err(|e| Error::Setup(e.to_string()))?;
        Ok((0..steps).map(|j| profile.at(j)).collect())
    }

    /// `profile` (of [`Self::roughness_profile_at_0_db`]) times [`Self::roughness_gain`] (m).
    pub fn scale_roughness_profile(&self, profile: &[f64]) -> Vec<f64> {
        let gain = self.roughness_gain();
        profile.iter().map(|r| gain * r).collect()
    }

    /// The same model with a rigid wheel: the elastic modes removed, the mass kept.
    pub fn with_rigid_wheel(mut self) -> Model {
        self.wheel.modes.clear();
        self.wheel.provenance = "rigid wheel: mass only".into();
        self
    }

    /// Linearised contact stiffness at the preload, `k_H = 1.5 C_H^{2/3} P^{1/3}` (N/m).
    pub fn contact_stiffness_n_per_m(&self) -> f64 {
        self.contact.linear_stiffness(self.wheel.preload_n)
    }
}
