//! Numerical building blocks shared by the physics modules: the one Gauss–Legendre quadrature and
//! the one FFT planner (plans are made once per size and thread, as RustFFT's planner intends).

use rollnoise_fft::Fft;
use std::sync::Arc;

/// Nodes and weights of the n-point Gauss–Legendre rule on [−1, 1] (Newton iteration on P_n).
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n.div_ceil(2) {
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 0 {
                1.0
            } else if n == 1 {
                z
            } else {
                p1
            };
            let pm = if n == 1 { 1.0 } else { p0 };
            dp = n as f64 * (z * pn - pm) / (z * z - 1.0);
            let dz = pn / dp;
            z -= dz;
            if dz.abs() < 1e-15 {
                break;
            }
        }
        x[i] = -z;
        x[n - 1 - i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
        w[n - 1 - i] = w[i];
    }
    (x, w)
}

/// `∫_a^b f` by the 8-point Gauss–Legendre rule (exact for polynomials of degree ≤ 15), with the
/// nodes and weights of [`gauss_legendre`]`(8)` to the last digit.
pub fn integrate_gauss_legendre_8(f: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    const X: [f64; 4] =
        [0.183_434_642_495_649_8, 0.525_532_409_916_329, 0.796_666_477_413_626_7, 0.960_289_856_497_536_3];
    const W: [f64; 4] =
        [0.362_683_783_378_362, 0.313_706_645_877_887_3, 0.222_381_034_453_374_5, 0.101_228_536_290_376_3];
    let (c, h) = (0.5 * (a + b), 0.5 * (b - a));
    h * X.iter().zip(&W).map(|(x, w)| w * (f(c - h * x) + f(c + h * x))).sum::<f64>()
}

/// `Σ a_i b_i` over the common length, in eight interleaved partial sums (so that the compiler keeps
/// them in vector registers: one sequential sum waits a floating-point add latency per term), added
/// pairwise at the end. Differs from the sequential sum by rounding only.
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0f64; 8];
    let (ca, cb) = (a.chunks_exact(8), b.chunks_exact(8));
    let tail: f64 = ca.remainder().iter().zip(cb.remainder()).map(|(x, y)| x * y).sum();
    for (x, y) in ca.zip(cb) {
        for i in 0..8 {
            acc[i] += x[i] * y[i];
        }
    }
    ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7])) + tail
}

/// `e^z − 1` without the cancellation of `exp(z) − 1` for small |z|:
/// `expm1(x) cos y − 2 sin²(y/2) + i eˣ sin y` for `z = x + iy`.
pub fn expm1(z: num_complex::Complex64) -> num_complex::Complex64 {
    let (x, y) = (z.re, z.im);
    let half = (0.5 * y).sin();
    num_complex::Complex64::new(x.exp_m1() * y.cos() - 2.0 * half * half, x.exp() * y.sin())
}

/// The forward FFT of size n (`X_k = Σ x_j e^{−2πijk/n}`, unnormalised), from the one planner per
/// thread (`rollnoise_fft`), so that the plan for each size is made once.
pub fn fft_forward(n: usize) -> Arc<dyn Fft<f64>> {
    rollnoise_fft::forward(n)
}

/// The inverse FFT of size n (`x_j = Σ X_k e^{+2πijk/n}`, unnormalised).
pub fn fft_inverse(n: usize) -> Arc<dyn Fft<f64>> {
    rollnoise_fft::inverse(n)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tabulated 8-point rule is the computed one (to 2 ulp), so the two are one rule.
    #[test]
    fn tabulated_8_point_rule_is_the_computed_one() {
        let (x, w) = gauss_legendre(8);
        let tab_x = [0.183_434_642_495_649_8, 0.525_532_409_916_329, 0.796_666_477_413_626_7, 0.960_289_856_497_536_3];
        let tab_w = [0.362_683_783_378_362, 0.313_706_645_877_887_3, 0.222_381_034_453_374_5, 0.101_228_536_290_376_3];
        for i in 0..4 {
            assert!((x[4 + i] - tab_x[i]).abs() <= 4.0 * f64::EPSILON, "node {i}: {} vs {}", x[4 + i], tab_x[i]);
            assert!((w[4 + i] - tab_w[i]).abs() <= 4.0 * f64::EPSILON, "weight {i}: {} vs {}", w[4 + i], tab_w[i]);
        }
        // Exact for x^14 on [0, 1]: 1/15.
        assert!((integrate_gauss_legendre_8(|t| t.powi(14), 0.0, 1.0) - 1.0 / 15.0).abs() < 1e-15);
    }

    #[test]
    fn gauss_legendre_integrates_polynomials_exactly() {
        let (x, w) = gauss_legendre(16);
        for p in 0..32 {
            let got: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(p)).sum();
            let want = if p % 2 == 1 { 0.0 } else { 2.0 / (p as f64 + 1.0) };
            assert!((got - want).abs() < 1e-13, "x^{p}: {got} vs {want}");
        }
    }

    #[test]
    fn dot_equals_the_sequential_sum_to_rounding() {
        for n in [0usize, 1, 7, 8, 9, 889, 1000] {
            let a: Vec<f64> = (0..n).map(|i| ((i * 7919) % 101) as f64 / 50.0 - 1.0).collect();
            let b: Vec<f64> = (0..n).map(|i| ((i * 104_729) % 97) as f64 / 40.0 - 1.2).collect();
            let want: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
            let scale: f64 = a.iter().zip(&b).map(|(x, y)| (x * y).abs()).sum::<f64>().max(1.0);
            assert!((dot(&a, &b) - want).abs() <= 1e-14 * scale, "n = {n}");
        }
        assert_eq!(dot(&[1.0, 2.0, 3.0], &[4.0, 5.0]), 14.0, "the common length");
    }

    #[test]
    fn complex_expm1_is_accurate_for_small_and_large_arguments() {
        use num_complex::Complex64 as C;
        for z in [C::new(1e-12, 0.0), C::new(-3e-9, 2e-9), C::new(0.3, -1.2), C::new(-5.0, 40.0)] {
            // Series to the fourth power for the small ones, exp − 1 for the large.
            let want = if z.norm() < 1e-6 { z + z * z / 2.0 + z * z * z / 6.0 } else { z.exp() - 1.0 };
            assert!((expm1(z) - want).norm() <= 1e-15 * want.norm(), "{z}: {} vs {want}", expm1(z));
        }
    }

    /// The transforms are the unnormalised DFT pair of the doc comments: against a brute-force DFT
    /// of a size with prime factors 3 and 7 (not only the radix-2 path), to 1e-12 of the sum of the
    /// input's magnitudes; a wrong sign convention or a normalisation breaks it by O(1).
    #[test]
    fn fft_is_the_unnormalised_dft_pair() {
        use num_complex::Complex64;
        let n = 3 * 7 * 8;
        let x: Vec<Complex64> = (0..n).map(|j| Complex64::new((j as f64 * 0.37).sin(), (j * j % 11) as f64)).collect();
        let scale: f64 = x.iter().map(|v| v.norm()).sum();
        let mut y = x.clone();
        fft_forward(n).process(&mut y);
        for (k, yk) in y.iter().enumerate() {
            let dft: Complex64 = x
                .iter()
                .enumerate()
                .map(|(j, xj)| {
                    xj * Complex64::from_polar(1.0, -2.0 * std::f64::consts::PI * (j * k % n) as f64 / n as f64)
                })
                .sum();
            assert!((yk - dft).norm() < 1e-12 * scale, "bin {k}: {yk} against {dft}");
        }
        fft_inverse(n).process(&mut y);
        for (a, b) in x.iter().zip(&y) {
            assert!((a * n as f64 - b).norm() < 1e-12 * scale, "{a} × n against {b}");
        }
    }
}
