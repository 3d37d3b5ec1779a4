//! Contact filters: the CNOSSOS-EU A3 table and the analytic filter of the Hertz patch (docs/theory.md §5.4).

use super::*;

/// CNOSSOS-EU A3 contact filter for a 920 mm wheel (dB), bands n = −3 (2000 mm) … 31 (0.8 mm), rows
/// for wheel loads 25, 50 and 100 kN.
///
/// Source: Commission Directive (EU) 2015/996, Annex II, Appendix G, contact-filter table (A_3,i),
/// **as replaced by Commission Delegated Directive (EU) 2021/1226** (Annex point (20)(b), which reads
/// "wheel load" where 2015/996 read "axle load", re-ordered the columns and changed the values, and
/// numbers the table G-2 in the consolidated text 02002L0049). The numbers were transcribed from two
/// independent public machine-readable copies that agree digit for digit: Université Gustave Eiffel,
/// NoiseModelling, `noisemodelling-emission/src/main/resources/org/noise_planet/noisemodelling/
/// emission/railway/RailwayCnossosEU_2020.json` (`Vehicle.ContactFilter` entries "Wheel load 25kN /
/// 50kN / 100kN wheel diameter 920mm", wavelengths 2000 → 0.8 mm), and the CNOSSOS-EU railway
/// emission module of jmrplens/phonometry (`_TABLE_G2`, keyed by (wheel load kN, diameter mm)). The
/// original 2015/996 values (before the 2021 replacement) were not available and are not used.
pub const CNOSSOS_A3_920MM_DB: [(f64, [f64; 35]); 3] = [
    (
        25e3,
        [
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, //
            -0.1, -0.3, -0.5, -1.1, -1.8, -3.3, -5.3, -7.9, -12.8, -16.8, -17.7, -18.2, -20.5, -22.0, -22.8, -24.2,
            -24.5, -25.0, -27.4, -28.2, -29.0,
        ],
    ),
    (
        50e3,
        [
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, //
            -0.1, -0.1, -0.3, -0.6, -1.1, -1.3, -3.5, -5.3, -8.0, -12.0, -16.8, -17.7, -18.0, -21.5, -21.8, -22.8,
            -24.0, -24.5, -25.0, -27.3, -28.1, -28.9, -29.7,
        ],
    ),
    (
        100e3,
        [
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, //
            -0.1, -0.2, -0.3, -0.6, -1.0, -1.8, -3.2, -5.4, -8.7, -12.2, -16.7, -17.7, -17.8, -20.7, -22.1, -22.8,
            -24.0, -24.5, -24.7, -27.0, -27.8, -28.6, -29.4, -30.2,
        ],
    ),
];

/// CNOSSOS-EU A3 contact filter (dB, ≤ 0) of a 920 mm wheel at wheel load `wheel_load_n` (N) in band n:
/// linear interpolation in load, in dB, between the tabulated 25, 50 and 100 kN rows (docs/theory.md §0.3:
/// the 50 and 100 kN rows for the default 85 kN, `A = A50 + (A100 − A50)(P − 50 kN)/50 kN`), held
/// constant below 25 kN and above 100 kN (no extrapolation). `None` outside n = −3 … 31.
pub fn cnossos_contact_filter_db(wheel_load_n: f64, band_index: i32) -> Option<f64> {
    if !(FIRST_BAND..=LAST_BAND).contains(&band_index) {
        return None;
    }
    let i = (band_index - FIRST_BAND) as usize;
    let rows = &CNOSSOS_A3_920MM_DB;
    let p = wheel_load_n.clamp(rows[0].0, rows[rows.len() - 1].0);
    for w in rows.windows(2) {
        let ((p0, r0), (p1, r1)) = (&w[0], &w[1]);
        if p <= *p1 {
            let t = (p - p0) / (p1 - p0);
            return Some(r0[i] + t * (r1[i] - r0[i]));
        }
    }
    Some(rows[rows.len() - 1].1[i])
}

/// The analytic contact-filter amplitude `3 j1(x)/x = 3(sin x − x cos x)/x³` (–), `x = ka`; 1 at
/// x = 0 (power series `1 − x²/10 + x⁴/280 − x⁶/15120 + x⁸/1330560` for |x| < 0.3).
pub fn analytic_contact_filter_amplitude(x: f64) -> f64 {
    if x.abs() < 0.3 {
        let x2 = x * x;
        1.0 - x2 / 10.0 + x2 * x2 / 280.0 - x2 * x2 * x2 / 15120.0 + x2 * x2 * x2 * x2 / 1_330_560.0
    } else {
        3.0 * (x.sin() - x * x.cos()) / (x * x * x)
    }
}

/// Which contact filter, as a parameter (docs/theory.md §0.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ContactFilterKind {
    /// No filter (0 dB).
    None,
    /// CNOSSOS-EU A3, 920 mm wheel, interpolated in load (default).
    Cnossos,
    /// `|3 j1(ka)/(ka)|²` with the Hertz half-length a along the rail at the preload.
    Analytic,
}

/// A contact filter ready to apply.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ContactFilter {
    /// 0 dB.
    None,
    /// CNOSSOS-EU A3 of a 920 mm wheel at this wheel load (N); constant within each band.
    Cnossos { wheel_load_n: f64 },
    /// Analytic averaging over the Hertz half-length a (m) along the rail.
    Analytic { half_length_m: f64 },
}

impl ContactFilter {
    /// The filter of a kind at wheel load `wheel_load_n` (N) with contact half-length along the rail
    /// `half_length_m` (m, used by `Analytic` only; [`crate::contact::HertzContact::ellipse`] at the
    /// preload).
    pub fn from_kind(kind: ContactFilterKind, wheel_load_n: f64, half_length_m: f64) -> Self {
        match kind {
            ContactFilterKind::None => ContactFilter::None,
            ContactFilterKind::Cnossos => ContactFilter::Cnossos { wheel_load_n },
            ContactFilterKind::Analytic => ContactFilter::Analytic { half_length_m },
        }
    }

    /// Power gain (–) at wavenumber κ (cycles/m) inside band n: 1; `10^(A_n/10)`; `|H(2πκa)|²`.
    pub(super) fn gain_in_band(&self, band_index: i32, kappa: f64) -> f64 {
        match *self {
            ContactFilter::None => 1.0,
            ContactFilter::Cnossos { wheel_load_n } => {
                10f64.powf(cnossos_contact_filter_db(wheel_load_n, band_index).unwrap_or(0.0) / 10.0)
            }
            ContactFilter::Analytic { half_length_m } => {
                let h = analytic_contact_filter_amplitude(2.0 * PI * kappa * half_length_m);
                h * h
            }
        }
    }

    /// Power gain at wavenumber κ (cycles/m) (–); outside bands −3 … 31 the CNOSSOS filter is 1.
    pub fn power_gain(&self, kappa: f64) -> f64 {
        let n = (10.0 * kappa.log10()).round() as i32;
        self.gain_in_band(n, kappa)
    }

    /// Amplitude (–) at wavenumber κ (cycles/m), the factor a measured profile's spectrum is
    /// multiplied by (docs/theory.md §5.9); its square is [`ContactFilter::power_gain`]: 1;
    /// `10^(A_n/20)` in band n (1 outside bands −3 … 31); `H(2πκa) = 3 j1(x)/x`, signed, the
    /// transform of the averaging over the contact length.
    pub fn amplitude(&self, kappa: f64) -> f64 {
        match *self {
            ContactFilter::None => 1.0,
            ContactFilter::Cnossos { wheel_load_n } => {
                let n = (10.0 * kappa.log10()).round() as i32;
                10f64.powf(cnossos_contact_filter_db(wheel_load_n, n).unwrap_or(0.0) / 20.0)
            }
            ContactFilter::Analytic { half_length_m } => {
                analytic_contact_filter_amplitude(2.0 * PI * kappa * half_length_m)
            }
        }
    }

    /// The gain in band n if it is constant over the band (no filter, CNOSSOS), else `None`; then
    /// [`Self::gain_integral`] over `[lo, hi]` within the band is this times `hi − lo`.
    pub(super) fn band_gain(&self, band_index: i32) -> Option<f64> {
        match *self {
            ContactFilter::None | ContactFilter::Cnossos { .. } => Some(self.gain_in_band(band_index, 0.0)),
            ContactFilter::Analytic { .. } => None,
        }
    }

    /// `∫_{lo}^{hi} gain dκ` within band n (cycles/m): exact for the band-constant filters, composite
    /// 8-point Gauss–Legendre with `Δ(ka) ≤ 0.5` per panel for the analytic one (relative error
    /// < 1e-12).
    pub(super) fn gain_integral(&self, band_index: i32, lo: f64, hi: f64) -> f64 {
        match *self {
            ContactFilter::None | ContactFilter::Cnossos { .. } => self.gain_in_band(band_index, lo) * (hi - lo),
            ContactFilter::Analytic { half_length_m } => {
                let span = 2.0 * PI * (hi - lo) * half_length_m;
                let panels = ((span / 0.5).ceil() as usize).max(1);
                let h = (hi - lo) / panels as f64;
                (0..panels)
                    .map(|p| {
                        crate::numerics::integrate_gauss_legendre_8(
                            |k| self.gain_in_band(band_index, k),
                            lo + p as f64 * h,
                            lo + (p + 1) as f64 * h,
                        )
                    })
                    .sum()
            }
        }
    }

    /// Band value in dB (≤ 0): for the analytic filter the band mean of `|H|²` over the band's
    /// wavenumber width (which is what the band level of a filtered, evenly spread band sees).
    pub fn band_attenuation_db(&self, band_index: i32) -> f64 {
        let b = wavenumber_band(band_index);
        10.0 * (self.gain_integral(band_index, b.lower, b.upper) / (b.upper - b.lower)).log10()
    }
}
