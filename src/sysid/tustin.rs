//! Continuous ↔ discrete transfer functions by the bilinear (Tustin) transform, with optional
//! frequency prewarping: [`c2d`], [`d2c`], [`ContinuousTf`], [`DiscreteTf`].
//!
//! ```text
//! s = c (z − 1)/(z + 1)     ⇔     z = (c + s)/(c − s)
//! c = 2/T                      (plain Tustin)
//! c = ω_p / tan(ω_p T/2)       (prewarped at ω_p = 2π f_p: s = jω_p ↔ z = e^{jω_p T} exactly)
//! ```
//!
//! Substituting into a ratio of degree-n polynomials and multiplying numerator and
//! denominator by (c − s)ⁿ (d2c) or (z + 1)ⁿ (c2d) gives polynomials again:
//!
//! ```text
//! d2c:  Σₖ pₖ zᵏ        →  Σₖ pₖ (c + s)ᵏ (c − s)ⁿ⁻ᵏ
//! c2d:  Σₘ qₘ sᵐ        →  Σₘ qₘ cᵐ (z − 1)ᵐ (z + 1)ⁿ⁻ᵐ
//! ```
//!
//! The expansions run in the scaled variable s′ = s/c (so cᵐ never overflows) and the result
//! is normalised to a monic denominator (s) or a leading denominator coefficient 1 (z), as
//! MATLAB `d2c(…,'tustin')` / `c2d` and `scipy.signal.cont2discrete(…, method='bilinear')`.
//! Each unit of relative degree of H(z) (an input delay z⁻ⁿᵏ) becomes a zero at s = +c
//! (z = ∞), and each pole or zero at z = 0 a pole or zero at s = −c: a pure delay z⁻¹ is the
//! all-pass (c − s)/(c + s). Both sit at |s| = c = 2·fs, far above the band of interest. No Rust crate and neither scipy nor python-control has d2c;
//! scipy has the c2d direction only, which `tests/sysid.rs` checks against.
//!
//! Polynomials are highest power first (scipy `b, a`).

use super::poly::{mul, roots};
use crate::spectral::Complex;
use crate::{Error, Result};
use serde::Serialize;

/// A continuous-time transfer function H(s) = num(s)/den(s), coefficients highest power first.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContinuousTf {
    /// Numerator coefficients (highest power of s first).
    pub num: Vec<f64>,
    /// Denominator coefficients (highest power of s first).
    pub den: Vec<f64>,
}

/// A discrete-time transfer function H(z) = num(z)/den(z), coefficients highest power of z
/// first, with sample interval `dt` (s). With `num` and `den` of equal length the same
/// vectors are the coefficients of ascending powers of z⁻¹ (scipy `dlti`/`freqz` `b, a`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DiscreteTf {
    /// Numerator coefficients (highest power of z first).
    pub num: Vec<f64>,
    /// Denominator coefficients (highest power of z first).
    pub den: Vec<f64>,
    /// Sample interval, s.
    pub dt: f64,
}

fn check_poly(name: &str, p: &[f64]) -> Result<()> {
    if p.is_empty() {
        return Err(Error::invalid(name, "no coefficients"));
    }
    if let Some(v) = p.iter().find(|v| !v.is_finite()) {
        return Err(Error::invalid(name, format!("non-finite coefficient {v}")));
    }
    if p.iter().all(|v| *v == 0.0) {
        return Err(Error::invalid(name, "all coefficients are zero"));
    }
    Ok(())
}

/// Drops leading exact zeros.
fn trim_exact(p: &[f64]) -> &[f64] {
    let i = p.iter().position(|v| *v != 0.0).unwrap_or(p.len());
    &p[i..]
}

/// The bilinear constant c (rad/s): 2/T, or ω_p / tan(ω_p T/2) with prewarping.
///
/// # Errors
/// [`Error::InvalidParameter`] (`dt`, `prewarp`) unless dt > 0 and 0 < f_p < 1/(2 dt).
pub fn bilinear_constant(dt: f64, prewarp_hz: Option<f64>) -> Result<f64> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(Error::invalid(
            "dt",
            format!("must be finite and > 0 s, got {dt}"),
        ));
    }
    match prewarp_hz {
        None => Ok(2.0 / dt),
        Some(f) => {
            let nyq = 0.5 / dt;
            if !(f.is_finite() && f > 0.0 && f < nyq) {
                return Err(Error::invalid(
                    "prewarp",
                    format!("must be in (0, fs/2 = {nyq}) Hz, got {f}"),
                ));
            }
            let w = std::f64::consts::TAU * f;
            Ok(w / (w * dt / 2.0).tan())
        }
    }
}

/// Σₖ pₖ (a₁x + a₀)ᵏ (b₁x + b₀)ⁿ⁻ᵏ for p highest power first (pₖ multiplies the k-th power).
fn substitute(p: &[f64], n: usize, num_lin: [f64; 2], den_lin: [f64; 2]) -> Vec<f64> {
    // p has length ≤ n + 1; pad on the left to n + 1.
    let pad = n + 1 - p.len();
    let mut pows_a = vec![vec![1.0]];
    let mut pows_b = vec![vec![1.0]];
    for _ in 0..n {
        let na = mul(pows_a.last().expect("non-empty"), &num_lin);
        let nb = mul(pows_b.last().expect("non-empty"), &den_lin);
        pows_a.push(na);
        pows_b.push(nb);
    }
    let mut out = vec![0.0; n + 1];
    for (idx, pk) in p.iter().enumerate() {
        let k = n - (idx + pad); // power of the variable that pk multiplies
        if *pk == 0.0 {
            continue;
        }
        let term = mul(&pows_a[k], &pows_b[n - k]);
        for (o, t) in out.iter_mut().zip(&term) {
            *o += pk * t;
        }
    }
    out
}

/// Discrete → continuous by the inverse bilinear (Tustin) transform (MATLAB
/// `d2c(sys, 'tustin')`, with `prewarp_hz` as `d2cOptions('PrewarpFrequency', 2π f_p)`).
///
/// ```text
/// H_c(s) = H_d(z)|_{z = (c + s)/(c − s)},   c = 2/T  or  ω_p / tan(ω_p T/2)
/// ```
///
/// The result has the denominator made monic; numerator coefficients whose magnitude is at
/// round-off level in the scaled variable s/c (≤ 1e-11 × the largest, i.e. zeros of H_d at
/// z = −1, which map to s = ∞) are dropped, so the d2c of a c2d of a strictly proper system
/// is strictly proper again.
///
/// # Errors
/// [`Error::InvalidParameter`] (`num`, `den`, `dt`, `prewarp`) for empty, non-finite or
/// all-zero polynomials, `deg num > deg den`, or a bad `dt` / prewarp;
/// [`Error::Numerical`] if H_d has a pole at z = −1 (it would map to s = ∞).
///
/// # Example
/// ```
/// use gearscope::sysid::{d2c, DiscreteTf};
/// // Tustin of 1/(s + 1) at T = 0.1: (z + 1)/(21 z − 19) -> back to 1/(s + 1).
/// let hd = DiscreteTf { num: vec![1.0, 1.0], den: vec![21.0, -19.0], dt: 0.1 };
/// let hc = d2c(&hd, None).unwrap();
/// assert_eq!(hc.num.len(), 1);
/// assert!((hc.num[0] - 1.0).abs() < 1e-13 && (hc.den[1] - 1.0).abs() < 1e-13);
/// ```
pub fn d2c(tf: &DiscreteTf, prewarp_hz: Option<f64>) -> Result<ContinuousTf> {
    check_poly("num", &tf.num)?;
    check_poly("den", &tf.den)?;
    let c = bilinear_constant(tf.dt, prewarp_hz)?;
    let (num, den) = (trim_exact(&tf.num), trim_exact(&tf.den));
    if num.len() > den.len() {
        return Err(Error::invalid(
            "num",
            format!(
                "degree {} exceeds the denominator's {} (non-causal)",
                num.len() - 1,
                den.len() - 1
            ),
        ));
    }
    let n = den.len() - 1;
    // z = (1 + s')/(1 − s'), s' = s/c: numerator (s' + 1), denominator (−s' + 1).
    let mut ns = substitute(num, n, [1.0, 1.0], [-1.0, 1.0]);
    let mut ds = substitute(den, n, [1.0, 1.0], [-1.0, 1.0]);
    let dmax = ds.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if ds[0].abs() <= 1e-11 * dmax {
        return Err(Error::Numerical {
            what: "d2c (Tustin)".into(),
            reason: "the discrete system has a pole at z = -1, which maps to s = infinity".into(),
        });
    }
    let nmax = ns.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let drop = ns
        .iter()
        .take(ns.len() - 1)
        .take_while(|v| v.abs() <= 1e-11 * nmax)
        .count();
    ns.drain(..drop);
    // Back to s: the coefficient of s'^m is divided by c^m. Highest first: index i has power
    // len − 1 − i. Then make den monic.
    let scale = |p: &mut Vec<f64>| {
        let deg = p.len() - 1;
        for (i, v) in p.iter_mut().enumerate() {
            *v /= c.powi((deg - i) as i32);
        }
    };
    scale(&mut ns);
    scale(&mut ds);
    let lead = ds[0];
    ns.iter_mut().for_each(|v| *v /= lead);
    ds.iter_mut().for_each(|v| *v /= lead);
    Ok(ContinuousTf { num: ns, den: ds })
}

/// Continuous → discrete by the bilinear (Tustin) transform, as
/// `scipy.signal.cont2discrete((num, den), dt, method='bilinear')` (and MATLAB
/// `c2d(sys, T, 'tustin')`, with prewarping as in [`d2c`]).
///
/// ```text
/// H_d(z) = H_c(s)|_{s = c (z − 1)/(z + 1)}
/// ```
///
/// `num` and `den` of the result both have length n + 1 (n = deg den), highest power of z
/// first, normalised so that `den[0] = 1`.
///
/// # Errors
/// [`Error::InvalidParameter`] (`num`, `den`, `dt`, `prewarp`) for empty, non-finite or
/// all-zero polynomials, `deg num > deg den` or a bad `dt` / prewarp; [`Error::Numerical`] if
/// H_c has a pole at s = c (it would map to z = ∞).
///
/// # Example
/// ```
/// use gearscope::sysid::{c2d, ContinuousTf};
/// let hd = c2d(&ContinuousTf { num: vec![1.0], den: vec![1.0, 1.0] }, 0.1, None).unwrap();
/// // (z + 1)/(21 z − 19), normalised: [1/21, 1/21] / [1, −19/21]
/// assert!((hd.num[0] - 1.0 / 21.0).abs() < 1e-15 && (hd.den[1] + 19.0 / 21.0).abs() < 1e-15);
/// ```
pub fn c2d(tf: &ContinuousTf, dt: f64, prewarp_hz: Option<f64>) -> Result<DiscreteTf> {
    check_poly("num", &tf.num)?;
    check_poly("den", &tf.den)?;
    let c = bilinear_constant(dt, prewarp_hz)?;
    let (num, den) = (trim_exact(&tf.num), trim_exact(&tf.den));
    if num.len() > den.len() {
        return Err(Error::invalid(
            "num",
            format!(
                "degree {} exceeds the denominator's {} (improper)",
                num.len() - 1,
                den.len() - 1
            ),
        ));
    }
    let n = den.len() - 1;
    // s = c s', s' = (z − 1)/(z + 1): coefficient of s^m times c^m.
    let to_scaled = |p: &[f64]| -> Vec<f64> {
        let deg = p.len() - 1;
        p.iter()
            .enumerate()
            .map(|(i, v)| v * c.powi((deg - i) as i32))
            .collect()
    };
    let mut nz = substitute(&to_scaled(num), n, [1.0, -1.0], [1.0, 1.0]);
    let mut dz = substitute(&to_scaled(den), n, [1.0, -1.0], [1.0, 1.0]);
    let dmax = dz.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if dz[0].abs() <= 1e-14 * dmax {
        return Err(Error::Numerical {
            what: "c2d (Tustin)".into(),
            reason: format!(
                "the system has a pole at s = c = {c} rad/s, which maps to z = infinity"
            ),
        });
    }
    let lead = dz[0];
    nz.iter_mut().for_each(|v| *v /= lead);
    dz.iter_mut().for_each(|v| *v /= lead);
    Ok(DiscreteTf {
        num: nz,
        den: dz,
        dt,
    })
}

impl ContinuousTf {
    /// Poles (roots of `den`), rad/s.
    ///
    /// # Errors
    /// As [`roots`].
    pub fn poles(&self) -> Result<Vec<Complex<f64>>> {
        roots(&self.den)
    }

    /// Finite zeros (roots of `num`), rad/s.
    ///
    /// # Errors
    /// As [`roots`].
    pub fn zeros(&self) -> Result<Vec<Complex<f64>>> {
        roots(&self.num)
    }

    /// Asymptotically stable: every pole has Re s < 0.
    ///
    /// # Errors
    /// As [`roots`].
    pub fn is_stable(&self) -> Result<bool> {
        Ok(self.poles()?.iter().all(|p| p.re < 0.0))
    }
}

impl DiscreteTf {
    /// Poles (roots of `den` in z).
    ///
    /// # Errors
    /// As [`roots`].
    pub fn poles(&self) -> Result<Vec<Complex<f64>>> {
        roots(&self.den)
    }

    /// Zeros (roots of `num` in z). Leading zero coefficients (pure delays) give no zero.
    ///
    /// # Errors
    /// As [`roots`].
    pub fn zeros(&self) -> Result<Vec<Complex<f64>>> {
        roots(&self.num)
    }

    /// Asymptotically stable: every pole has |z| < 1.
    ///
    /// # Errors
    /// As [`roots`].
    pub fn is_stable(&self) -> Result<bool> {
        Ok(self.poles()?.iter().all(|p| p.norm() < 1.0))
    }
}
