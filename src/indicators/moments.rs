//! Amplitude statistics: [`rms`], [`peak`], [`crest_factor`], [`kurtosis`] and the normalised
//! moments of the difference signal [`fm4`], [`m6a`], [`m8a`].

use crate::signal::check_finite;
use crate::{Error, Result};

fn non_empty(x: &[f64], what: &str) -> Result<()> {
    if x.is_empty() {
        return Err(Error::TooShort {
            analysis: what.into(),
            needed: 1,
            got: 0,
        });
    }
    check_finite("x", x)
}

/// Root-mean-square value (mean not removed), in the unit of `x`.
///
/// ```text
/// RMS = √( (1/N) Σ x_i² )
/// ```
///
/// # Errors
/// [`Error::TooShort`] for empty `x`; [`Error::NonFinite`] for a NaN/Inf sample.
///
/// ```
/// use gearscope::indicators::rms;
/// assert!((rms(&[3.0, -4.0]).unwrap() - 12.5f64.sqrt()).abs() < 1e-15);
/// ```
pub fn rms(x: &[f64]) -> Result<f64> {
    non_empty(x, "rms")?;
    Ok((x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt())
}

/// Peak value `max |x_i|`, in the unit of `x`.
///
/// # Errors
/// As [`rms`].
///
/// ```
/// use gearscope::indicators::peak;
/// assert_eq!(peak(&[1.0, -2.5, 2.0]).unwrap(), 2.5);
/// ```
pub fn peak(x: &[f64]) -> Result<f64> {
    non_empty(x, "peak")?;
    Ok(x.iter().fold(0.0f64, |m, v| m.max(v.abs())))
}

/// Crest factor `peak / RMS` (dimensionless; √2 for a sine, 1 for a square wave).
///
/// ```text
/// CF = max|x_i| / √( (1/N) Σ x_i² )
/// ```
///
/// # Errors
/// As [`rms`]; [`Error::Numerical`] when `x` is all zeros.
///
/// ```
/// use gearscope::indicators::crest_factor;
/// assert!((crest_factor(&[1.0, -1.0, 1.0, -1.0]).unwrap() - 1.0).abs() < 1e-15);
/// ```
pub fn crest_factor(x: &[f64]) -> Result<f64> {
    let r = rms(x)?;
    if r == 0.0 {
        return Err(Error::Numerical {
            what: "crest factor".into(),
            reason: "RMS is zero".into(),
        });
    }
    Ok(peak(x)? / r)
}

/// Normalised central moment of order p:
/// `N^{p/2−1} Σ(x−x̄)^p / (Σ(x−x̄)²)^{p/2}` = `m_p / m_2^{p/2}` with `m_k = (1/N)Σ(x−x̄)^k`.
pub(crate) fn normalized_moment(x: &[f64], p: i32, what: &str) -> Result<f64> {
    non_empty(x, what)?;
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let (mut s2, mut sp) = (0.0, 0.0);
    for v in x {
        let d = v - mean;
        let d2 = d * d;
        s2 += d2;
        sp += d.powi(p);
    }
    let m2 = s2 / n;
    if m2 <= 0.0 {
        return Err(Error::Numerical {
            what: what.into(),
            reason: "the signal has zero variance".into(),
        });
    }
    Ok((sp / n) / m2.powi(p / 2))
}

/// Kurtosis (non-excess: 3 for a Gaussian, 1.5 for a sine).
///
/// ```text
/// K = N Σ (x_i − x̄)⁴ / [ Σ (x_i − x̄)² ]²
/// ```
///
/// Sampling standard deviation for Gaussian data ≈ √(24/N).
///
/// # Errors
/// As [`rms`]; [`Error::Numerical`] for a constant `x`.
///
/// ```
/// use gearscope::indicators::kurtosis;
/// // x = [1, −1, 1, −1]: every (x − x̄)² = 1, so K = 4·4/4² = 1.
/// assert!((kurtosis(&[1.0, -1.0, 1.0, -1.0]).unwrap() - 1.0).abs() < 1e-15);
/// ```
pub fn kurtosis(x: &[f64]) -> Result<f64> {
    normalized_moment(x, 4, "kurtosis")
}

/// FM4: the kurtosis of the difference signal `d` (Stewart 1977; Zakrajsek et al. 1993).
///
/// ```text
/// FM4 = N Σ (d_i − d̄)⁴ / [ Σ (d_i − d̄)² ]²
/// ```
///
/// ≈ 3 for a healthy gear (Gaussian difference signal); grows when a localised defect (one
/// cracked or pitted tooth) adds a peak. `d` is [`GearSignals::difference`](crate::tsa::GearSignals).
///
/// # Errors
/// As [`kurtosis`].
///
/// ```
/// use gearscope::indicators::fm4;
/// // d = [0, 0, 0, 4]: d̄ = 1, Σ(d−d̄)² = 12, Σ(d−d̄)⁴ = 84, FM4 = 4·84/144.
/// assert!((fm4(&[0.0, 0.0, 0.0, 4.0]).unwrap() - 4.0 * 84.0 / 144.0).abs() < 1e-12);
/// ```
pub fn fm4(difference: &[f64]) -> Result<f64> {
    normalized_moment(difference, 4, "FM4")
}

/// M6A: sixth normalised moment of the difference signal (Martin 1989; Zakrajsek 1993).
///
/// ```text
/// M6A = N² Σ (d_i − d̄)⁶ / [ Σ (d_i − d̄)² ]³          (15 for a Gaussian)
/// ```
///
/// # Errors
/// As [`kurtosis`].
///
/// ```
/// use gearscope::indicators::m6a;
/// // d = [0, 0, 0, 4]: Σ(d−d̄)⁶ = 3·1 + 729 = 732, M6A = 16·732/1728.
/// assert!((m6a(&[0.0, 0.0, 0.0, 4.0]).unwrap() - 16.0 * 732.0 / 1728.0).abs() < 1e-12);
/// ```
pub fn m6a(difference: &[f64]) -> Result<f64> {
    normalized_moment(difference, 6, "M6A")
}

/// M8A: eighth normalised moment of the difference signal (Martin 1989; Zakrajsek 1993).
///
/// ```text
/// M8A = N³ Σ (d_i − d̄)⁸ / [ Σ (d_i − d̄)² ]⁴          (105 for a Gaussian)
/// ```
///
/// # Errors
/// As [`kurtosis`].
///
/// ```
/// use gearscope::indicators::m8a;
/// // d = [0, 0, 0, 4]: Σ(d−d̄)⁸ = 3 + 6561 = 6564, M8A = 64·6564/20736.
/// assert!((m8a(&[0.0, 0.0, 0.0, 4.0]).unwrap() - 64.0 * 6564.0 / 20736.0).abs() < 1e-12);
/// ```
pub fn m8a(difference: &[f64]) -> Result<f64> {
    normalized_moment(difference, 8, "M8A")
}
