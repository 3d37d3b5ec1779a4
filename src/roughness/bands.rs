//! Third-octave wavenumber bands and the standard roughness spectra (docs/theory.md §5.1–§5.2).

use super::*;

/// Wavenumber band number n: centre `κ_c = 10^(n/10)` cycles/m, edges `κ_c·10^(±1/20)`
/// ([`ThirdOctaveBand`], the crate's one band type).
pub fn wavenumber_band(index: i32) -> ThirdOctaveBand {
    ThirdOctaveBand::new(index, 1.0)
}

/// The band number of a (nominal or exact) wavelength in mm: `round(10 lg(1000/λ_mm))`.
///
/// # Errors
/// A wavelength that is not finite and positive, or more than 0.1 band (≈ 2.3 %) from a band centre.
pub fn wavenumber_band_index(wavelength_mm: f64) -> Result<i32, RoughnessError> {
    if !(wavelength_mm.is_finite() && wavelength_mm > 0.0) {
        return Err(RoughnessError::InvalidSpectrum {
            field: WAVELENGTHS_KEY,
            message: format!("{} mm is not a positive wavelength", crate::input::display_number(wavelength_mm)),
        });
    }
    let x = 10.0 * (1000.0 / wavelength_mm).log10();
    let n = x.round();
    if (x - n).abs() > 0.1 {
        return Err(RoughnessError::InvalidSpectrum {
            field: WAVELENGTHS_KEY,
            message: format!(
                "{} mm is not a third-octave wavelength band centre",
                crate::input::display_number(wavelength_mm)
            ),
        });
    }
    Ok(n as i32)
}

/// ISO 3095:2013 / TSI limit, dB re 1 µm, bands n = −3 (2000 mm) … 31 (0.8 mm), docs/theory.md §0.3:
/// 17.1 dB flat 2000 … 400 mm, the ISO 3095 table 315 … 3.15 mm, the CNOSSOS-EU class E
/// extension 2.5 … 0.8 mm. (The same numbers are CNOSSOS-EU Table G-1b column "E" as replaced by
/// Delegated Directive (EU) 2021/1226.)
pub const ISO3095_LIMIT_DB: [f64; 35] = [
    17.1, 17.1, 17.1, 17.1, 17.1, 17.1, 17.1, 17.1, // 2000, 1600, 1250, 1000, 800, 630, 500, 400
    15.0, 13.0, 11.0, 9.0, 7.0, 4.9, 2.9, 0.9, // 315, 250, 200, 160, 125, 100, 80, 63
    -1.1, -3.2, -5.0, -5.6, -6.2, -6.8, -7.4, -8.0, // 50, 40, 31.5, 25, 20, 16, 12.5, 10
    -8.6, -9.2, -9.8, -10.4, -11.0, // 8, 6.3, 5, 4, 3.15
    -11.6, -12.2, -12.8, -13.4, -14.0, -14.0, // 2.5, 2, 1.6, 1.25, 1, 0.8 (CNOSSOS-EU class E)
];

/// A roughness spectrum in third-octave wavenumber bands, levels in dB re 1 µm (docs/theory.md §0.3).
#[derive(Clone, Debug, PartialEq)]
pub struct RoughnessBands {
    /// (band number n, level dB re 1 µm), n ascending (wavelength descending), unique.
    bands: Vec<(i32, f64)>,
}

impl RoughnessBands {
    /// The ISO 3095:2013 / TSI limit plus `offset_db` in every band ([`ISO3095_LIMIT_DB`]); the
    /// paper uses +3 dB (default) and −10 dB.
    pub fn iso3095(offset_db: f64) -> Self {
        Self {
            bands: ISO3095_LIMIT_DB.iter().enumerate().map(|(i, l)| (FIRST_BAND + i as i32, l + offset_db)).collect(),
        }
    }

    /// A perfectly smooth rail: no bands, zero PSD.
    pub fn smooth() -> Self {
        Self { bands: Vec::new() }
    }

    /// A user spectrum: wavelength band centres (mm, nominal or exact) and levels (dB re 1 µm).
    /// Bands may come in any order and need not be contiguous; missing bands carry nothing.
    ///
    /// # Errors
    /// Different lengths; a non-finite level; a wavelength that is not a band centre; a band
    /// outside 2000 mm … 0.8 mm (docs/theory.md §5: nothing beyond the 2000 mm band); a repeated band.
    pub fn from_wavelengths_mm(wavelengths_mm: &[f64], levels_db: &[f64]) -> Result<Self, RoughnessError> {
        if wavelengths_mm.len() != levels_db.len() {
            return Err(RoughnessError::InvalidSpectrum {
                field: LEVELS_KEY,
                message: format!("{} wavelengths but {} levels", wavelengths_mm.len(), levels_db.len()),
            });
        }
        let mut bands = Vec::with_capacity(levels_db.len());
        for (&w, &l) in wavelengths_mm.iter().zip(levels_db) {
            let n = wavenumber_band_index(w)?;
            if !(FIRST_BAND..=LAST_BAND).contains(&n) {
                return Err(RoughnessError::InvalidSpectrum {
                    field: WAVELENGTHS_KEY,
                    message: format!("band {} mm is outside 2000 mm … 0.8 mm", crate::input::display_number(w)),
                });
            }
            if !l.is_finite() {
                return Err(RoughnessError::InvalidSpectrum {
                    field: LEVELS_KEY,
                    message: format!("level at {w} mm is not finite"),
                });
            }
            bands.push((n, l));
        }
        bands.sort_by_key(|b| b.0);
        if let Some(w) = bands.windows(2).find(|w| w[0].0 == w[1].0) {
            return Err(RoughnessError::InvalidSpectrum {
                field: WAVELENGTHS_KEY,
                message: format!("band {} mm given twice", wavenumber_band(w[0].0).nominal_wavelength_mm()),
            });
        }
        Ok(Self { bands })
    }

    /// (band number, level dB re 1 µm) pairs, wavelength descending.
    pub fn bands(&self) -> &[(i32, f64)] {
        &self.bands
    }

    /// Nominal wavelengths (mm) of the bands, descending.
    pub fn wavelengths_mm(&self) -> Vec<f64> {
        self.bands.iter().map(|b| wavenumber_band(b.0).nominal_wavelength_mm()).collect()
    }

    /// Levels (dB re 1 µm), in the order of [`RoughnessBands::wavelengths_mm`].
    pub fn levels_db(&self) -> Vec<f64> {
        self.bands.iter().map(|b| b.1).collect()
    }
}
