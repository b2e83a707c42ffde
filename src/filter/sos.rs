//! [`Sos`]: a cascade of second-order sections.

use realfft::num_complex::Complex;
use serde::{Deserialize, Serialize};

use crate::{Error, Result};

/// A digital IIR filter as a cascade of second-order sections (scipy's `sos` array).
///
/// Each section is `[b0, b1, b2, a0, a1, a2]` with `a0 = 1`:
///
/// ```text
/// H(z) = Π_s (b0 + b1 z⁻¹ + b2 z⁻²) / (1 + a1 z⁻¹ + a2 z⁻²)
/// ```
///
/// # Example
/// ```
/// use gearscope::filter::Sos;
/// // A two-sample moving average as one section: H(1) = 1, H(−1) = 0.
/// let s = Sos::new(vec![[0.5, 0.5, 0.0, 1.0, 0.0, 0.0]]).unwrap();
/// assert!((s.frequency_response(0.0, 100.0).norm() - 1.0).abs() < 1e-12);
/// assert!(s.frequency_response(50.0, 100.0).norm() < 1e-12);
/// assert!(Sos::new(vec![[1.0, 0.0, 0.0, 0.0, 0.0, 0.0]]).is_err()); // a0 = 0
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sos {
    sections: Vec<[f64; 6]>,
}

impl Sos {
    /// Validates sections and normalises each so that `a0 = 1`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `sos` for no sections, a non-finite coefficient or
    /// `a0 = 0`.
    pub fn new(mut sections: Vec<[f64; 6]>) -> Result<Sos> {
        if sections.is_empty() {
            return Err(Error::invalid("sos", "needs at least one section"));
        }
        for (i, s) in sections.iter_mut().enumerate() {
            if s.iter().any(|v| !v.is_finite()) {
                return Err(Error::invalid(
                    "sos",
                    format!("section {i} has a non-finite coefficient"),
                ));
            }
            if s[3] == 0.0 {
                return Err(Error::invalid("sos", format!("section {i} has a0 = 0")));
            }
            let a0 = s[3];
            s.iter_mut().for_each(|v| *v /= a0);
        }
        Ok(Sos { sections })
    }

    /// The sections, `[b0, b1, b2, 1, a1, a2]` each.
    pub fn sections(&self) -> &[[f64; 6]] {
        &self.sections
    }

    /// Number of sections.
    pub fn n_sections(&self) -> usize {
        self.sections.len()
    }

    /// The complex frequency response at `f` Hz for sample rate `fs` Hz (scipy `sosfreqz`).
    ///
    /// ```text
    /// H(e^{jω}) = Π_s (b0 + b1 e^{−jω} + b2 e^{−2jω}) / (1 + a1 e^{−jω} + a2 e^{−2jω}),  ω = 2πf/fs
    /// ```
    pub fn frequency_response(&self, f: f64, fs: f64) -> Complex<f64> {
        let w = 2.0 * std::f64::consts::PI * f / fs;
        let z1 = Complex::from_polar(1.0, -w);
        let z2 = z1 * z1;
        self.sections.iter().fold(Complex::new(1.0, 0.0), |acc, s| {
            acc * (s[0] + z1 * s[1] + z2 * s[2]) / (s[3] + z1 * s[4] + z2 * s[5])
        })
    }

    /// The power gain `|H(e^{jω})|²` at `f` Hz for sample rate `fs` Hz: the magnitude
    /// response of zero-phase forward–backward filtering ([`sosfiltfilt`](super::sosfiltfilt))
    /// away from the record's ends.
    ///
    /// Per section, from `|Σ_i b_i e^{−jiω}|² = Σ_i Σ_l b_i b_l cos((i − l)ω)`, with
    /// `c = cos ω`, `cos 2ω = 2c² − 1`, `ω = 2πf/fs`:
    ///
    /// ```text
    /// |B|² = b0² + b1² + b2² + 2(b0 b1 + b1 b2)·c + 2 b0 b2·cos 2ω
    /// |A|² = 1 + a1² + a2² + 2(a1 + a1 a2)·c + 2 a2·cos 2ω
    /// |H|² = Π_s |B_s|² / |A_s|²                                   (dimensionless)
    /// ```
    ///
    /// # Example
    /// ```
    /// use gearscope::filter::{butter, BType};
    /// let sos = butter(4, &[2000.0, 6000.0], BType::Bandpass, 48_000.0).unwrap();
    /// for f in [500.0, 2000.0, 4000.0, 9000.0] {
    ///     let h = sos.frequency_response(f, 48_000.0).norm_sqr();
    ///     assert!((sos.power_gain(f, 48_000.0) - h).abs() < 1e-12);
    /// }
    /// ```
    pub fn power_gain(&self, f: f64, fs: f64) -> f64 {
        PowerGain::new(self).at_cos((2.0 * std::f64::consts::PI * f / fs).cos())
    }
}

/// [`Sos::power_gain`] with the per-section cosine-series coefficients precomputed, as a
/// function of `c = cos ω`.
#[derive(Debug, Clone)]
pub(crate) struct PowerGain {
    /// Per section `[n0, n1, n2, d0, d1, d2]`: `|B|² = n0 + n1 c + n2 cos 2ω`, `|A|²` alike.
    terms: Vec<[f64; 6]>,
}

impl PowerGain {
    pub(crate) fn new(sos: &Sos) -> Self {
        let terms = sos
            .sections()
            .iter()
            .map(|s| {
                let (b0, b1, b2, a1, a2) = (s[0], s[1], s[2], s[4], s[5]);
                [
                    b0 * b0 + b1 * b1 + b2 * b2,
                    2.0 * (b0 * b1 + b1 * b2),
                    2.0 * b0 * b2,
                    1.0 + a1 * a1 + a2 * a2,
                    2.0 * (a1 + a1 * a2),
                    2.0 * a2,
                ]
            })
            .collect();
        PowerGain { terms }
    }

    /// `|H|²` at `cos ω = c`.
    #[inline]
    pub(crate) fn at_cos(&self, c: f64) -> f64 {
        let c2 = 2.0 * c * c - 1.0;
        let (mut num, mut den) = (1.0, 1.0);
        for t in &self.terms {
            num *= t[0] + t[1] * c + t[2] * c2;
            den *= t[3] + t[4] * c + t[5] * c2;
        }
        num / den
    }

    /// Multiplies `out[i]` by `|H|²` at bin `k0 + i` of an `n`-point DFT (`ω = 2π k/n`).
    /// `cos ω` comes from a rotation `e^{jω_k} → e^{jω_k}·e^{j2π/n}`, re-seeded from
    /// `sin_cos` every 256 bins (error ≲ 256 ulp of 1, far below any gain that matters).
    pub(crate) fn apply_on_bins<T>(&self, out: &mut [T], k0: usize, n: usize)
    where
        T: Copy + std::ops::Mul<f64, Output = T>,
    {
        let dw = 2.0 * std::f64::consts::PI / n as f64;
        let (sd, cd) = dw.sin_cos();
        for (b, block) in out.chunks_mut(256).enumerate() {
            let k = (k0 + 256 * b) % n;
            let (mut s, mut c) = (dw * k as f64).sin_cos();
            for v in block.iter_mut() {
                *v = *v * self.at_cos(c);
                (c, s) = (c * cd - s * sd, s * cd + c * sd);
            }
        }
    }
}
