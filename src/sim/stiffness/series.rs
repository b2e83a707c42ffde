//! Directly given mesh stiffness: a Fourier series and a rectangular wave.
//!
//! * [`FourierStiffness`]: `k(t) = k0 + Σₙ [aₙ cos(nωt) + bₙ sin(nωt)]`, with the helicopter
//!   main-gearbox sun–planet fit of DIGEST §3 as [`FourierStiffness::helicopter`].
//! * [`RectangularWave`]: single/double-contact square wave set by the contact ratio,
//!   truncated to its first 5 harmonics (DIGEST §4, two-speed low gear).

use crate::{Error, Result};
use std::f64::consts::PI;

/// A mesh stiffness given as a Fourier series in the mesh phase.
///
/// ```text
/// k(φ) = k0 + Σₙ₌₁ᴺ [aₙ cos(2πnφ) + bₙ sin(2πnφ)]       φ in mesh cycles, k in N/m
/// k(t) = k(φ = ω t / 2π)                               ω = fundamental, rad/s
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct FourierStiffness {
    /// Mean k0, N/m.
    pub mean: f64,
    /// Cosine coefficients a₁…a_N, N/m.
    pub cos: Vec<f64>,
    /// Sine coefficients b₁…b_N, N/m.
    pub sin: Vec<f64>,
    /// Fundamental angular frequency ω, rad/s.
    pub omega_rad_s: f64,
}

impl FourierStiffness {
    /// The helicopter sun–planet fit of DIGEST §3 (offset 0.3 mm, tilt 0.3° in the paper):
    ///
    /// ```text
    /// k_SP(t) = 7.0015e8 − 1.28984e8 cos(6156.8t) + 0.09992e8 sin(6156.8t)
    ///         − 0.29243e8 cos(12313.7t) + 1.1331e8 sin(12313.7t)
    ///         − 0.28594e8 cos(18470.5t) + 0.66414e8 sin(18470.5t)
    ///         + 0.24417e8 cos(24627.4t) + 0.13502e8 sin(24627.4t) − 0.07877e8 cos(30784.3t)
    /// ```
    ///
    /// The listed angular frequencies are harmonics of ω = 30784.3/5 = 6156.86 rad/s
    /// (979.9 Hz, the paper's 980.4 Hz mesh frequency to 0.05 %) to within 0.002 %, so the
    /// series is stored as exact harmonics of that ω.
    pub fn helicopter() -> FourierStiffness {
        FourierStiffness {
            mean: 7.0015e8,
            cos: vec![-1.28984e8, -0.29243e8, -0.28594e8, 0.24417e8, -0.07877e8],
            sin: vec![0.09992e8, 1.1331e8, 0.66414e8, 0.13502e8, 0.0],
            omega_rad_s: 30784.3 / 5.0,
        }
    }

    /// Fundamental (mesh) frequency ω/2π, Hz.
    pub fn fundamental_hz(&self) -> f64 {
        self.omega_rad_s / (2.0 * PI)
    }

    /// k at mesh phase `phase` (mesh cycles), N/m.
    pub fn k_at(&self, phase: f64) -> f64 {
        let mut k = self.mean;
        for (n, (a, b)) in self.cos.iter().zip(&self.sin).enumerate() {
            let x = 2.0 * PI * (n + 1) as f64 * phase;
            k += a * x.cos() + b * x.sin();
        }
        k
    }

    /// k at time `t` (s), N/m.
    pub fn k_at_time(&self, t: f64) -> f64 {
        self.k_at(self.omega_rad_s * t / (2.0 * PI))
    }
}

/// Rectangular-wave mesh stiffness from the contact ratio, truncated Fourier series.
///
/// Double contact (k_d) for the first `d = εα − 1` of each mesh cycle, single (k_s) for the
/// rest:
///
/// ```text
/// k(φ) = k_s + (k_d − k_s) [ d + Σₙ₌₁ᴺ 2/(nπ) sin(nπd) cos(2πn(φ − d/2)) ]      N = 5
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RectangularWave {
    /// Single-contact stiffness k_s, N/m.
    pub k_single: f64,
    /// Double-contact stiffness k_d, N/m.
    pub k_double: f64,
    /// Contact ratio εα ∈ [1, 2].
    pub contact_ratio: f64,
    /// Harmonics kept N (5 in DIGEST §4).
    pub harmonics: usize,
}

impl RectangularWave {
    /// The wave with the first 5 harmonics.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if εα ∉ [1, 2] or the stiffnesses are not finite and > 0.
    pub fn new(k_single: f64, k_double: f64, contact_ratio: f64) -> Result<RectangularWave> {
        if !(1.0..=2.0).contains(&contact_ratio) {
            return Err(Error::invalid(
                "contact ratio",
                format!("the rectangular wave needs 1 ≤ εα ≤ 2, got {contact_ratio}"),
            ));
        }
        for (n, v) in [("k_single", k_single), ("k_double", k_double)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::invalid(n, format!("must be > 0 N/m, got {v}")));
            }
        }
        Ok(RectangularWave {
            k_single,
            k_double,
            contact_ratio,
            harmonics: 5,
        })
    }

    /// Mean stiffness `k_s + (k_d − k_s)(εα − 1)`, N/m.
    pub fn mean(&self) -> f64 {
        self.k_single + (self.k_double - self.k_single) * (self.contact_ratio - 1.0)
    }

    /// Truncated-series stiffness at mesh phase `phase` (mesh cycles), N/m.
    pub fn k_at(&self, phase: f64) -> f64 {
        let d = self.contact_ratio - 1.0;
        let mut s = d;
        for n in 1..=self.harmonics {
            let nf = n as f64;
            s += 2.0 / (nf * PI) * (nf * PI * d).sin() * (2.0 * PI * nf * (phase - d / 2.0)).cos();
        }
        self.k_single + (self.k_double - self.k_single) * s
    }

    /// The untruncated square wave at `phase`, N/m.
    pub fn exact_at(&self, phase: f64) -> f64 {
        if phase.rem_euclid(1.0) < self.contact_ratio - 1.0 {
            self.k_double
        } else {
            self.k_single
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn helicopter_mean_and_frequency() {
        let f = FourierStiffness::helicopter();
        // Mean over a cycle is k0; listed ω's are within 0.002 % of n·ω.
        let n = 1000;
        let m: f64 = (0..n).map(|i| f.k_at(i as f64 / n as f64)).sum::<f64>() / n as f64;
        assert!((m - 7.0015e8).abs() < 1.0);
        for (i, w) in [6156.8, 12313.7, 18470.5, 24627.4, 30784.3]
            .iter()
            .enumerate()
        {
            assert!((w / ((i + 1) as f64 * f.omega_rad_s) - 1.0).abs() < 2e-5);
        }
        assert!((f.fundamental_hz() - 979.9).abs() < 0.1);
        assert!(
            (f.k_at_time(0.0)
                - (7.0015e8 - 1.28984e8 - 0.29243e8 - 0.28594e8 + 0.24417e8 - 0.07877e8))
                .abs()
                < 1.0
        );
    }

    #[test]
    fn rectangular_wave_mean_and_shape() {
        let w = RectangularWave::new(6e8, 1e9, 1.6).unwrap();
        let n = 2000;
        let m: f64 = (0..n).map(|i| w.k_at(i as f64 / n as f64)).sum::<f64>() / n as f64;
        assert!((m - w.mean()).abs() < 1e-3 * w.mean());
        assert!((w.mean() - 8.4e8).abs() < 1.0);
        // Middle of the double-contact zone is high, middle of single is low.
        assert!(w.k_at(0.3) > 9e8 && w.k_at(0.8) < 7e8);
        assert_eq!(w.exact_at(0.3), 1e9);
        assert!(RectangularWave::new(6e8, 1e9, 2.5).is_err());
    }
}
