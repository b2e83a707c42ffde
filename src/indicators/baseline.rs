//! NA4 and NB4: kurtosis normalised by the run-ensemble (or healthy-baseline) variance.

use serde::{Deserialize, Serialize};

use crate::signal::check_finite;
use crate::{Error, Result};

/// The variances of a series of records (residual signals for NA4, envelopes for NB4), whose
/// mean normalises NA4 / NB4.
///
/// Two uses:
/// * **Run ensemble** (Zakrajsek 1993, NA4): add every record of the run as it arrives and
///   compute NA4 of the current record against the records so far, current included.
/// * **Healthy baseline** (Decker, Handschuh & Zakrajsek 1994, NA4*): add the records of a
///   known-healthy run, then stop adding and compute NA4 of later records against it.
///
/// ```text
/// variance of record j   v_j = (1/N_j) Σ_i (r_ij − r̄_j)²
/// mean_variance          v̄ = (1/M) Σ_{j=1}^{M} v_j
/// ```
///
/// ```
/// use gearscope::indicators::Na4Baseline;
/// let mut b = Na4Baseline::new();
/// b.add(&[1.0, -1.0]).unwrap();          // variance 1
/// b.add(&[3.0, -3.0, 3.0, -3.0]).unwrap(); // variance 9
/// assert_eq!(b.records(), 2);
/// assert!((b.mean_variance().unwrap() - 5.0).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Na4Baseline {
    sum_variance: f64,
    records: usize,
}

fn variance(x: &[f64]) -> Result<f64> {
    if x.is_empty() {
        return Err(Error::TooShort {
            analysis: "NA4 record".into(),
            needed: 1,
            got: 0,
        });
    }
    check_finite("record", x)?;
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    Ok(x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n)
}

impl Na4Baseline {
    /// An empty baseline.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds one record's variance.
    ///
    /// # Errors
    /// [`Error::TooShort`] for an empty record; [`Error::NonFinite`] for a NaN/Inf value.
    pub fn add(&mut self, record: &[f64]) -> Result<()> {
        self.sum_variance += variance(record)?;
        self.records += 1;
        Ok(())
    }

    /// Number of records added, M.
    pub fn records(&self) -> usize {
        self.records
    }

    /// Mean variance v̄ of the records added (`None` before the first).
    pub fn mean_variance(&self) -> Option<f64> {
        (self.records > 0).then(|| self.sum_variance / self.records as f64)
    }
}

/// NA4: fourth moment of the residual signal over the squared mean variance of the baseline.
///
/// ```text
/// NA4 = [ (1/N) Σ_i (r_i − r̄)⁴ ] / v̄²
///     = N Σ_i (r_i − r̄)⁴ / { (1/M) Σ_{j=1}^{M} [ Σ_i (r_ij − r̄_j)² ] }²   (equal record lengths N)
/// ```
///
/// `r` = residual signal of the current record
/// ([`GearSignals::residual`](crate::tsa::GearSignals)), v̄ = [`Na4Baseline::mean_variance`].
/// With the current record as the only record, NA4 is the kurtosis of `r` (3 for Gaussian
/// noise). As damage progresses the current fourth moment grows while the run-ensemble variance
/// lags behind, so NA4 keeps rising where FM4 falls back to 3.
///
/// Reference: J. J. Zakrajsek, D. P. Townsend, H. J. Decker, NASA TM-105950 (1993);
/// H. J. Decker, R. F. Handschuh, J. J. Zakrajsek, NASA TM-106511 (1994) for NA4*.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `baseline` when it holds no record or has zero variance;
/// [`Error::TooShort`] / [`Error::NonFinite`] for a bad `residual`.
///
/// ```
/// use gearscope::indicators::{na4, Na4Baseline};
/// let r = [0.0, 0.0, 0.0, 4.0];                 // m4 = 84/4 = 21
/// let mut b = Na4Baseline::new();
/// b.add(&[1.0, -1.0]).unwrap();                // v̄ = 1
/// assert!((na4(&r, &b).unwrap() - 21.0).abs() < 1e-12);
/// b.add(&r).unwrap();                          // v̄ = (1 + 3)/2 = 2
/// assert!((na4(&r, &b).unwrap() - 21.0 / 4.0).abs() < 1e-12);
/// ```
pub fn na4(residual: &[f64], baseline: &Na4Baseline) -> Result<f64> {
    normalised_fourth(residual, baseline, "NA4")
}

/// NB4: fourth moment of the mesh-band envelope over the squared mean envelope variance of the
/// baseline — NA4's formula applied to [`nb4_envelope`](super::nb4_envelope).
///
/// ```text
/// NB4 = [ (1/N) Σ_i (s_i − s̄)⁴ ] / v̄_s²        s = envelope of the band-passed TSA
/// ```
///
/// Reference: Zakrajsek, Townsend & Decker (1993), NASA TM-105950.
///
/// # Errors
/// As [`na4`].
///
/// ```
/// use gearscope::indicators::{nb4, Na4Baseline};
/// let s = [1.0, 1.0, 1.0, 5.0];
/// let mut b = Na4Baseline::new();
/// b.add(&s).unwrap();                          // M = 1: NB4 = kurtosis of s
/// assert!((nb4(&s, &b).unwrap() - 4.0 * 84.0 / 144.0).abs() < 1e-12);
/// ```
pub fn nb4(envelope: &[f64], baseline: &Na4Baseline) -> Result<f64> {
    normalised_fourth(envelope, baseline, "NB4")
}

fn normalised_fourth(x: &[f64], baseline: &Na4Baseline, what: &str) -> Result<f64> {
    let v = baseline
        .mean_variance()
        .ok_or_else(|| Error::invalid("baseline", format!("{what} baseline holds no record")))?;
    if v <= 0.0 {
        return Err(Error::invalid(
            "baseline",
            format!("{what} baseline has zero variance"),
        ));
    }
    if x.is_empty() {
        return Err(Error::TooShort {
            analysis: what.into(),
            needed: 1,
            got: 0,
        });
    }
    check_finite("x", x)?;
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let m4 = x.iter().map(|v| (v - mean).powi(4)).sum::<f64>() / n;
    Ok(m4 / (v * v))
}
