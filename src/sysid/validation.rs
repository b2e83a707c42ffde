//! Model validation: fit % (NRMSE), residual auto- and cross-correlation with confidence
//! bounds and whiteness / independence tests, simulation versus one-step prediction.
//!
//! Reference: L. Ljung, *System Identification*, 2nd ed., §16.6 (residual analysis); MATLAB
//! `compare` (fit %) and `resid` (99 % bounds); G. M. Ljung & G. E. P. Box, Biometrika 65
//! (1978) 297–303 (the portmanteau statistic).

use super::arx::ArxModel;
use crate::linalg::{solve_spd, DMatrix};
use crate::{Error, Result};
use serde::Serialize;
use statrs::distribution::{ChiSquared, ContinuousCDF};

/// Normal quantile of the two-sided 99 % bound.
pub const Z99: f64 = 2.58;

/// Fit in percent, MATLAB `compare` convention (normalised root-mean-square error).
///
/// ```text
/// fit = 100 (1 − ‖y − ŷ‖₂ / ‖y − mean(y)‖₂)      (100 = perfect, 0 = as good as the mean, may be < 0)
/// ```
///
/// # Errors
/// [`Error::LengthMismatch`] if the lengths differ; [`Error::TooShort`] for fewer than 2
/// samples; [`Error::InvalidParameter`] (`y`) if y is constant.
///
/// # Example
/// ```
/// use gearscope::sysid::fit_percent;
/// let y = [1.0, 2.0, 3.0, 4.0];
/// assert_eq!(fit_percent(&y, &y).unwrap(), 100.0);
/// assert!((fit_percent(&y, &[2.5; 4]).unwrap()).abs() < 1e-12);
/// ```
pub fn fit_percent(y: &[f64], yhat: &[f64]) -> Result<f64> {
    if y.len() != yhat.len() {
        return Err(Error::LengthMismatch {
            what: "fit %: prediction versus measured output".into(),
            expected: y.len(),
            got: yhat.len(),
        });
    }
    if y.len() < 2 {
        return Err(Error::TooShort {
            analysis: "fit %".into(),
            needed: 2,
            got: y.len(),
        });
    }
    let m = y.iter().sum::<f64>() / y.len() as f64;
    let den: f64 = y.iter().map(|v| (v - m).powi(2)).sum::<f64>().sqrt();
    if den == 0.0 {
        return Err(Error::invalid("y", "is constant: fit % is undefined"));
    }
    let num: f64 = y
        .iter()
        .zip(yhat)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        .sqrt();
    Ok(100.0 * (1.0 - num / den))
}

/// A normalised correlation function with its confidence bound and a χ² test.
#[derive(Debug, Clone, Serialize)]
pub struct Correlation {
    /// Lags, samples.
    pub lags: Vec<isize>,
    /// Normalised correlation at each lag (1 at lag 0 for an autocorrelation).
    pub values: Vec<f64>,
    /// 99 % confidence bound ±2.58/√N for each lag under the null hypothesis.
    pub bound: f64,
    /// Test statistic (χ²-distributed under the null hypothesis).
    pub statistic: f64,
    /// Degrees of freedom of the test.
    pub dof: usize,
    /// P-value: probability of a statistic at least this large under the null hypothesis.
    pub p_value: f64,
    /// Number of samples N.
    pub n: usize,
}

impl Correlation {
    /// Number of lags outside the bound (an autocorrelation's lag 0, which is 1, excluded).
    pub fn n_outside(&self) -> usize {
        let auto = self.lags.first() == Some(&0);
        self.lags
            .iter()
            .zip(&self.values)
            .filter(|(l, v)| !(auto && **l == 0) && v.abs() > self.bound)
            .count()
    }
}

/// c(k) = (1/N) Σ_{t} a(t) b(t − k), for k ≥ 0 or < 0 (no mean removal).
fn cross_cov(a: &[f64], b: &[f64], k: isize) -> f64 {
    let n = a.len();
    let s: f64 = if k >= 0 {
        let k = k as usize;
        a[k..].iter().zip(&b[..n - k]).map(|(x, y)| x * y).sum()
    } else {
        let k = (-k) as usize;
        a[..n - k].iter().zip(&b[k..]).map(|(x, y)| x * y).sum()
    };
    s / n as f64
}

fn chi2_sf(x: f64, dof: usize) -> Result<f64> {
    let d =
        ChiSquared::new(dof as f64).map_err(|e| Error::Internal(format!("chi-squared: {e}")))?;
    Ok(d.sf(x.max(0.0)))
}

fn check_lags(n: usize, max_lag: usize) -> Result<()> {
    if max_lag == 0 {
        return Err(Error::invalid("max_lag", "must be ≥ 1"));
    }
    if n < 2 * max_lag + 2 {
        return Err(Error::TooShort {
            analysis: format!("residual correlation up to lag {max_lag}"),
            needed: 2 * max_lag + 2,
            got: n,
        });
    }
    Ok(())
}

/// Residual autocorrelation at lags 0 … M and the Ljung–Box whiteness test.
///
/// ```text
/// r(k) = c(k)/c(0),   c(k) = (1/N) Σₜ e(t) e(t−k)
/// Q = N (N + 2) Σ_{k=1}^{M} r(k)² / (N − k)  ~  χ²(M)  if e is white
/// bound = 2.58/√N  (99 %, per lag)
/// ```
///
/// # Errors
/// [`Error::InvalidParameter`] (`max_lag`) for M = 0, (`residuals`) for all-zero residuals;
/// [`Error::TooShort`] if N < 2M + 2; [`Error::NonFinite`].
///
/// # Example
/// ```
/// use gearscope::sysid::residual_autocorrelation;
/// use gearscope::random::Rng;
/// let mut rng = Rng::new(5);
/// let e: Vec<f64> = (0..4000).map(|_| rng.normal()).collect();
/// let r = residual_autocorrelation(&e, 20).unwrap();
/// assert_eq!(r.values[0], 1.0);
/// assert!(r.p_value > 0.001); // white noise passes
/// ```
pub fn residual_autocorrelation(e: &[f64], max_lag: usize) -> Result<Correlation> {
    crate::signal::check_finite("residuals", e)?;
    check_lags(e.len(), max_lag)?;
    let n = e.len();
    let c0 = cross_cov(e, e, 0);
    if c0 == 0.0 {
        return Err(Error::invalid("residuals", "are identically zero"));
    }
    let values: Vec<f64> = (0..=max_lag as isize)
        .map(|k| cross_cov(e, e, k) / c0)
        .collect();
    let nf = n as f64;
    let q = nf
        * (nf + 2.0)
        * (1..=max_lag)
            .map(|k| values[k].powi(2) / (nf - k as f64))
            .sum::<f64>();
    Ok(Correlation {
        lags: (0..=max_lag as isize).collect(),
        values,
        bound: Z99 / nf.sqrt(),
        statistic: q,
        dof: max_lag,
        p_value: chi2_sf(q, max_lag)?,
        n,
    })
}

/// Residual–input cross-correlation at lags −M … M and the independence test.
///
/// ```text
/// r(τ) = c_eu(τ)/√(c_ee(0) c_uu(0)),   c_eu(τ) = (1/N) Σₜ e(t) u(t−τ)
/// ζ = N rᵀ R_u⁻¹ r  ~  χ²(2M + 1)   if e is white and independent of u
/// R_u = [ρ_u(i − j)]  (Toeplitz, normalised input autocorrelation)
/// bound = 2.58/√N  (99 %, per lag; exact for white e whatever the colour of u)
/// ```
///
/// Using R_u makes the test valid for coloured inputs (Ljung §16.6: √N r is asymptotically
/// N(0, R_u) under the null hypothesis).
///
/// # Errors
/// As [`residual_autocorrelation`]; [`Error::LengthMismatch`] if the lengths differ;
/// [`Error::InvalidParameter`] (`input`) for an identically zero input; [`Error::Numerical`]
/// if R_u is singular (e.g. a pure sine input with M large).
///
/// # Example
/// ```
/// use gearscope::sysid::residual_cross_correlation;
/// use gearscope::random::Rng;
/// let mut rng = Rng::new(6);
/// let e: Vec<f64> = (0..4000).map(|_| rng.normal()).collect();
/// let u: Vec<f64> = (0..4000).map(|_| rng.normal()).collect();
/// let r = residual_cross_correlation(&e, &u, 10).unwrap();
/// assert_eq!(r.lags.len(), 21);
/// assert!(r.p_value > 0.001);
/// ```
pub fn residual_cross_correlation(e: &[f64], u: &[f64], max_lag: usize) -> Result<Correlation> {
    crate::signal::check_finite("residuals", e)?;
    crate::signal::check_finite("input", u)?;
    if e.len() != u.len() {
        return Err(Error::LengthMismatch {
            what: "residual cross-correlation: input versus residuals".into(),
            expected: e.len(),
            got: u.len(),
        });
    }
    check_lags(e.len(), max_lag)?;
    let n = e.len();
    let (cee, cuu) = (cross_cov(e, e, 0), cross_cov(u, u, 0));
    if cee == 0.0 {
        return Err(Error::invalid("residuals", "are identically zero"));
    }
    if cuu == 0.0 {
        return Err(Error::invalid("input", "is identically zero"));
    }
    let m = max_lag as isize;
    let lags: Vec<isize> = (-m..=m).collect();
    let s = (cee * cuu).sqrt();
    let values: Vec<f64> = lags.iter().map(|&k| cross_cov(e, u, k) / s).collect();
    let l = lags.len();
    let rho: Vec<f64> = (0..l).map(|k| cross_cov(u, u, k as isize) / cuu).collect();
    let ru = DMatrix::from_fn(l, l, |i, j| rho[i.abs_diff(j)]);
    let x = solve_spd(&ru, &values).map_err(|_| Error::Numerical {
        what: "residual independence test".into(),
        reason: format!(
            "the input autocorrelation matrix over {l} lags is singular (input too narrow-band; use fewer lags)"
        ),
    })?;
    let zeta = n as f64 * values.iter().zip(&x).map(|(a, b)| a * b).sum::<f64>();
    Ok(Correlation {
        lags,
        values,
        bound: Z99 / (n as f64).sqrt(),
        statistic: zeta,
        dof: l,
        p_value: chi2_sf(zeta, l)?,
        n,
    })
}

/// Validation of an [`ArxModel`] on a data set (usually data not used for the fit).
#[derive(Debug, Clone, Serialize)]
pub struct ValidationReport {
    /// Fit % of the one-step-ahead prediction.
    pub fit_prediction: f64,
    /// Fit % of the simulation (free run from zero initial conditions).
    pub fit_simulation: f64,
    /// Samples compared (the first `params.start()` are skipped), at the model rate.
    pub n_samples: usize,
    /// Residual (one-step prediction error) autocorrelation and whiteness test.
    pub autocorrelation: Correlation,
    /// Residual–input cross-correlation and independence test, per input.
    pub cross_correlation: Vec<Correlation>,
}

/// Validates `model` on `inputs`/`output` (raw data; the model's preprocessing is applied):
/// fit % of the one-step prediction and of the simulation, residual autocorrelation (whiteness)
/// and residual–input cross-correlation (independence) up to lag `max_lag`.
///
/// ```text
/// ε(t) = y(t) − ŷ(t|t−1),   t = t₀ … N−1   (t₀ = params.start(): the regressor is complete)
/// ```
///
/// # Errors
/// As [`ArxModel::predict`], [`fit_percent`], [`residual_autocorrelation`] and
/// [`residual_cross_correlation`].
///
/// # Example
/// ```
/// use gearscope::sysid::{fit, validate, ArxParams};
/// use gearscope::random::Rng;
/// let mut rng = Rng::new(9);
/// let u: Vec<f64> = (0..3000).map(|_| rng.normal()).collect();
/// let mut y = vec![0.0; 3000];
/// for t in 1..3000 { y[t] = 0.7 * y[t - 1] + u[t - 1] + 0.1 * rng.normal(); }
/// let m = fit(&ArxParams::new(1, vec![1], vec![1]), &[&u[..2000]], &y[..2000]).unwrap();
/// let v = validate(&m, &[&u[2000..]], &y[2000..], 20).unwrap();
/// assert!(v.fit_prediction > 90.0 && v.autocorrelation.p_value > 0.001);
/// ```
pub fn validate(
    model: &ArxModel,
    inputs: &[&[f64]],
    output: &[f64],
    max_lag: usize,
) -> Result<ValidationReport> {
    let sig = super::arx::prepare(&model.params, inputs, Some(output))?;
    let t0 = model.params.start();
    let len = sig[0].len();
    if len < t0 + 2 * max_lag + 2 {
        return Err(Error::TooShort {
            analysis: format!("ARX validation up to lag {max_lag}"),
            needed: t0 + 2 * max_lag + 2,
            got: len,
        });
    }
    let yp = model.predict_prepared(&sig);
    let ys = model.simulate_prepared(&sig[1..]);
    let y = &sig[0][t0..];
    let e: Vec<f64> = y.iter().zip(&yp[t0..]).map(|(a, b)| a - b).collect();
    let cross = sig[1..]
        .iter()
        .zip(&model.params.nb)
        .filter(|(_, nb)| **nb > 0)
        .map(|(u, _)| residual_cross_correlation(&e, &u[t0..], max_lag))
        .collect::<Result<Vec<_>>>()?;
    Ok(ValidationReport {
        fit_prediction: fit_percent(y, &yp[t0..])?,
        fit_simulation: fit_percent(y, &ys[t0..])?,
        n_samples: y.len(),
        autocorrelation: residual_autocorrelation(&e, max_lag)?,
        cross_correlation: cross,
    })
}
