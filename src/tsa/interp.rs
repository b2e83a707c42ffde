//! Interpolating cubic B-spline on uniformly spaced samples (internal).
//!
//! Why a B-spline and not Keys' cubic convolution: the interpolating cubic spline has a much
//! flatter pass band (its frequency response is 1 − O(f⁴), Keys' is 1 − O(f²)·…, Unser 1999
//! Fig. 5), which matters when a time-synchronous average is built from samples taken between
//! the input samples. Cost: one O(n) recursive prefilter, then 4 taps per evaluation.
//!
//! Reference: M. Unser, "Splines: a perfect fit for signal and image processing", IEEE Signal
//! Processing Magazine 16(6):22–38, 1999; the prefilter as in P. Thévenaz, T. Blu, M. Unser,
//! "Interpolation revisited", IEEE TMI 19(7), 2000 (mirror boundary, z = √3 − 2). Same result
//! as `scipy.ndimage.map_coordinates(x, …, order=3, mode='mirror')`.

/// Cubic B-spline coefficients of a sequence, mirror-symmetric boundary (x[−k] = x[k],
/// x[n−1+k] = x[n−1−k]).
#[derive(Debug, Clone)]
pub(crate) struct CubicSpline {
    c: Vec<f64>,
}

const POLE: f64 = -0.267_949_192_431_122_7; // √3 − 2

impl CubicSpline {
    /// Prefilters `x` (needs `x.len() ≥ 2`; callers check).
    pub(crate) fn new(x: &[f64]) -> Self {
        let n = x.len();
        debug_assert!(n >= 2);
        let z = POLE;
        let lambda = (1.0 - z) * (1.0 - 1.0 / z); // = 6
        let mut c: Vec<f64> = x.iter().map(|v| v * lambda).collect();
        // Causal initial value for the mirror extension (period 2n − 2).
        let horizon = 40usize; // |z|^40 ≈ 1e-23
        if n > horizon {
            let mut zk = 1.0;
            let mut sum = 0.0;
            for v in c.iter().take(horizon) {
                sum += zk * v;
                zk *= z;
            }
            c[0] = sum;
        } else {
            let zn = z.powi(n as i32 - 1);
            let iz = 1.0 / z;
            let mut z2n = zn * zn * iz;
            let mut sum = c[0] + zn * c[n - 1];
            let mut zk = z;
            for v in c.iter().take(n - 1).skip(1) {
                sum += (zk + z2n) * v;
                zk *= z;
                z2n *= iz;
            }
            c[0] = sum / (1.0 - zn * zn);
        }
        for k in 1..n {
            c[k] += z * c[k - 1];
        }
        c[n - 1] = (z / (z * z - 1.0)) * (c[n - 1] + z * c[n - 2]);
        for k in (0..n - 1).rev() {
            c[k] = z * (c[k + 1] - c[k]);
        }
        CubicSpline { c }
    }

    /// The spline at fractional sample position `p` (clamped to `[0, n − 1]`).
    #[inline]
    pub(crate) fn eval(&self, p: f64) -> f64 {
        let n = self.c.len();
        let last = (n - 1) as f64;
        let p = p.clamp(0.0, last);
        let i = (p.floor() as usize).min(n - 2);
        let t = p - i as f64;
        let t2 = t * t;
        let t3 = t2 * t;
        let w0 = (1.0 - t) * (1.0 - t) * (1.0 - t) / 6.0;
        let w1 = (4.0 - 6.0 * t2 + 3.0 * t3) / 6.0;
        let w2 = (1.0 + 3.0 * t + 3.0 * t2 - 3.0 * t3) / 6.0;
        let w3 = t3 / 6.0;
        if i >= 1 && i + 2 < n {
            let c = &self.c[i - 1..i + 3];
            w0 * c[0] + w1 * c[1] + w2 * c[2] + w3 * c[3]
        } else {
            let at = |k: isize| -> f64 {
                let m = (n - 1) as isize;
                let mut k = k;
                if k < 0 {
                    k = -k;
                }
                if k > m {
                    k = 2 * m - k;
                }
                self.c[k.clamp(0, m) as usize]
            };
            let i = i as isize;
            w0 * at(i - 1) + w1 * at(i) + w2 * at(i + 1) + w3 * at(i + 2)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_the_samples() {
        for n in [2usize, 3, 5, 17, 41, 300] {
            let x: Vec<f64> = (0..n).map(|i| ((i * 7919 % 13) as f64).sin()).collect();
            let s = CubicSpline::new(&x);
            for (i, v) in x.iter().enumerate() {
                assert!((s.eval(i as f64) - v).abs() < 1e-12, "n={n} i={i}");
            }
        }
    }

    #[test]
    fn reproduces_a_cubic_away_from_the_ends() {
        // Cubic B-spline interpolation reproduces polynomials of degree ≤ 3 exactly; the mirror
        // boundary perturbs them by O(|z|^d) at distance d from an end (|z|^40 ≈ 1e-23).
        let f = |t: f64| 0.3 - 1.2 * t + 0.05 * t * t - 0.001 * t * t * t;
        let x: Vec<f64> = (0..200).map(|i| f(i as f64)).collect();
        let s = CubicSpline::new(&x);
        for k in 0..500 {
            let p = 60.0 + k as f64 * 0.161;
            assert!((s.eval(p) - f(p)).abs() < 1e-9 * f(p).abs().max(1.0), "{p}");
        }
    }

    #[test]
    fn band_limited_sine_error_is_small() {
        // A sine at 0.1 cycles/sample: the cubic spline error is ≈ (πf)⁴/… < 1e-3.
        let f = 0.1;
        let x: Vec<f64> = (0..400)
            .map(|i| (2.0 * std::f64::consts::PI * f * i as f64).sin())
            .collect();
        let s = CubicSpline::new(&x);
        let mut worst: f64 = 0.0;
        for k in 0..1000 {
            let p = 50.0 + k as f64 * 0.2999;
            worst = worst.max((s.eval(p) - (2.0 * std::f64::consts::PI * f * p).sin()).abs());
        }
        assert!(worst < 1e-3, "{worst}");
        assert!(worst > 1e-8); // it is an interpolator, not an oracle copy
    }
}
