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
}
