//! Track decay rates: the Floquet decay rate of paper eq. 3 and the EN 15461 estimate from transfer
//! receptances, with the ISO 3095:2013 vertical limits.

use super::Track;
use serde::Serialize;

/// Distances from a mid-span source of the 29-point measurement grid used here for the EN 15461
/// estimate, in sleeper spacings: dense over the first four bays, then widening to 66 bays.
pub const EN15461_GRID_BAYS: [f64; 29] = [
    0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0, 6.0, 7.0, 8.0, 10.0, 12.0, 16.0, 20.0,
    24.0, 30.0, 36.0, 42.0, 48.0, 54.0, 60.0, 66.0,
];

/// ISO 3095:2013 lower limits of the vertical track decay rate (third-octave centre Hz, dB/m).
pub const ISO3095_VERTICAL_LIMIT: [(f64, f64); 14] = [
    (250.0, 2.00),
    (315.0, 2.00),
    (400.0, 6.00),
    (500.0, 6.00),
    (630.0, 6.00),
    (800.0, 2.19),
    (1000.0, 0.80),
    (1250.0, 0.80),
    (1600.0, 0.80),
    (2000.0, 0.80),
    (2500.0, 0.80),
    (3150.0, 0.80),
    (4000.0, 0.80),
    (5000.0, 0.80),
];

/// The EN 15461 estimator: `DR = 10 lg(e) / Σ_n (|A_n|²/|A_0|²) Δx_n` (dB/m) from squared transfer
/// magnitudes `a2[n]` at distances `x[n]` (m, increasing from the source), with `Δx_n` half the
/// distance between the neighbours of point n (half an interval at the ends). For a pure exponential
/// decay `|A|² = e^{−2βx}` sampled finely it returns `20 lg(e) β`.
pub fn en15461_estimate(x: &[f64], a2: &[f64]) -> f64 {
    let n = x.len();
    let mut sum = 0.0;
    for i in 0..n {
        let lo = if i == 0 { x[0] } else { 0.5 * (x[i - 1] + x[i]) };
        let hi = if i + 1 == n { x[n - 1] } else { 0.5 * (x[i] + x[i + 1]) };
        sum += a2[i] / a2[0] * (hi - lo);
    }
    10.0 * std::f64::consts::E.log10() / sum
}

/// Decay rates in third-octave bands.
#[derive(Clone, Debug, Serialize)]
pub struct BandDecay {
    pub band_hz: Vec<f64>,
    /// EN 15461 estimate from computed transfer receptances, mid-span source (dB/m).
    pub decay_rate_en15461_db_per_m: Vec<f64>,
    /// ISO 3095:2013 vertical limit for the band, or NaN where none is set (dB/m).
    pub iso3095_limit_db_per_m: Vec<f64>,
}

impl Track {
    /// EN 15461 decay rate in each third-octave band (centres Hz): band energies of the transfer
    /// receptance from a mid-span source to every grid point, from 8 log-spaced frequencies per band.
    pub fn decay_rate_en15461(&self, band_hz: &[f64]) -> BandDecay {
        let l = self.spacing_m();
        let x0 = 0.5 * l;
        let xs: Vec<f64> = EN15461_GRID_BAYS.iter().map(|d| d * l).collect();
        let max_offset = (EN15461_GRID_BAYS[28] + 1.0) as usize;
        let mut rates = Vec::with_capacity(band_hz.len());
        for &fc in band_hz {
            let mut a2 = vec![0.0; xs.len()];
            let per_band = 8;
            for k in 0..per_band {
                let f = fc * 10f64.powf((k as f64 + 0.5) / per_band as f64 / 10.0 - 0.05);
                // Read up to 67 bays from the load: the remainder from 32 θ samples, not 256.
                let table = self.at(f).floquet_far(max_offset);
                for (a, &d) in a2.iter_mut().zip(&xs) {
                    *a += table.green(x0 + d, x0).norm_sqr();
                }
            }
            rates.push(en15461_estimate(&xs, &a2));
        }
        let limit = band_hz
            .iter()
            .map(|&f| {
                ISO3095_VERTICAL_LIMIT.iter().find(|(b, _)| (b / f - 1.0).abs() < 0.02).map_or(f64::NAN, |(_, v)| *v)
            })
            .collect();
        BandDecay { band_hz: band_hz.to_vec(), decay_rate_en15461_db_per_m: rates, iso3095_limit_db_per_m: limit }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn estimator_recovers_an_exponential_decay() {
        let beta = 0.3; // Np/m
        let x: Vec<f64> = (0..4000).map(|i| i as f64 * 0.01).collect();
        let a2: Vec<f64> = x.iter().map(|x| (-2.0 * beta * x).exp()).collect();
        let want = 20.0 * std::f64::consts::E.log10() * beta;
        let got = en15461_estimate(&x, &a2);
        assert!((got / want - 1.0).abs() < 1e-3, "{got} vs {want}");
    }
}
