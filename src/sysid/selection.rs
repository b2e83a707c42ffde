//! Order selection over a grid of (na, nb, nk) by AIC, BIC, FPE and validation-data fit.
//!
//! With V = SSE/N the loss on N common equations and d = na + Σnb parameters (L. Ljung,
//! *System Identification*, 2nd ed., §16.4; H. Akaike 1969/1974; G. Schwarz 1978):
//!
//! ```text
//! AIC = N ln V + 2d
//! BIC = N ln V + d ln N        (consistent: picks the true order with probability → 1)
//! FPE = V (1 + d/N)/(1 − d/N)
//! ```
//!
//! Every model of the grid is fitted on the same equations t = t₀ … N−1, t₀ the largest
//! `start()` of the grid, so the losses are comparable. AIC and FPE are asymptotically
//! equivalent and overfit with a positive probability; use BIC to recover a true order.

use super::arx::{fit_prepared, prepare, ArxModel, ArxParams};
use super::validation::fit_percent;
use crate::spectral::Detrend;
use crate::{Error, Result};
use serde::Serialize;

/// The grid: every combination of `na`, `nb`, `nk` (the same nb and nk for every input).
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct SelectionGrid {
    /// Candidate na values.
    pub na: Vec<usize>,
    /// Candidate nb values (applied to every input).
    pub nb: Vec<usize>,
    /// Candidate nk values (applied to every input).
    pub nk: Vec<usize>,
    /// Trend removed before fitting.
    pub detrend: Detrend,
    /// Decimation factor applied before fitting.
    pub decimation: usize,
}

impl SelectionGrid {
    /// Ranges `na_lo..=na_hi` etc., no preprocessing.
    pub fn ranges(
        na: std::ops::RangeInclusive<usize>,
        nb: std::ops::RangeInclusive<usize>,
        nk: std::ops::RangeInclusive<usize>,
    ) -> Self {
        SelectionGrid {
            na: na.collect(),
            nb: nb.collect(),
            nk: nk.collect(),
            detrend: Detrend::None,
            decimation: 1,
        }
    }
}

/// The criterion to pick a model by.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Criterion {
    /// Akaike's information criterion (minimum).
    Aic,
    /// Bayesian (Schwarz) information criterion (minimum).
    Bic,
    /// Akaike's final prediction error (minimum).
    Fpe,
    /// Simulation fit % on validation data (maximum).
    ValidationFit,
}

/// One model of the grid.
#[derive(Debug, Clone, Serialize)]
pub struct SelectionRow {
    /// Order of A.
    pub na: usize,
    /// Number of B coefficients per input.
    pub nb: usize,
    /// Delay per input, samples.
    pub nk: usize,
    /// d = na + Σ nb.
    pub n_params: usize,
    /// V = SSE/N on the common equations.
    pub loss: f64,
    /// N ln V + 2d.
    pub aic: f64,
    /// N ln V + d ln N.
    pub bic: f64,
    /// V (1 + d/N)/(1 − d/N).
    pub fpe: f64,
    /// Simulation fit % on the validation data, when given.
    pub validation_fit: Option<f64>,
}

/// The selection table and the best row by each criterion.
#[derive(Debug, Clone, Serialize)]
pub struct SelectionTable {
    /// One row per grid point that could be fitted, in grid order (na, then nb, then nk).
    pub rows: Vec<SelectionRow>,
    /// Common number of equations N.
    pub n_samples: usize,
}

impl SelectionTable {
    /// The best row by `criterion` (`None` for `ValidationFit` without validation data).
    pub fn best(&self, criterion: Criterion) -> Option<&SelectionRow> {
        let key = |r: &SelectionRow| -> Option<f64> {
            match criterion {
                Criterion::Aic => Some(r.aic),
                Criterion::Bic => Some(r.bic),
                Criterion::Fpe => Some(r.fpe),
                Criterion::ValidationFit => r.validation_fit.map(|f| -f),
            }
        };
        self.rows
            .iter()
            .filter_map(|r| key(r).filter(|k| k.is_finite()).map(|k| (k, r)))
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, r)| r)
    }
}

/// Fits every model of `grid` and tabulates AIC, BIC, FPE (see the module docs) and, when
/// `validation = Some((inputs, output))`, the simulation fit % on the validation data.
///
/// # Errors
/// [`Error::InvalidParameter`] (`grid`) for an empty grid or one where no model has
/// parameters; the errors of [`super::fit`] for the data (wrong lengths, non-finite samples,
/// too short for the largest model).
///
/// # Example
/// ```
/// use gearscope::sysid::{select_order, Criterion, SelectionGrid};
/// use gearscope::random::Rng;
/// let mut rng = Rng::new(11);
/// let u: Vec<f64> = (0..3000).map(|_| rng.normal()).collect();
/// let mut y = vec![0.0; 3000];
/// for t in 2..3000 { y[t] = 1.2 * y[t - 1] - 0.5 * y[t - 2] + u[t - 1] + 0.2 * rng.normal(); }
/// let table = select_order(&SelectionGrid::ranges(1..=4, 1..=3, 0..=2), &[&u], &y, None).unwrap();
/// let best = table.best(Criterion::Bic).unwrap();
/// assert_eq!((best.na, best.nb, best.nk), (2, 1, 1));
/// ```
pub fn select_order(
    grid: &SelectionGrid,
    inputs: &[&[f64]],
    output: &[f64],
    validation: Option<(&[&[f64]], &[f64])>,
) -> Result<SelectionTable> {
    let m = inputs.len();
    let mut cands = Vec::new();
    for &na in &grid.na {
        for &nb in &grid.nb {
            for &nk in &grid.nk {
                let p = ArxParams {
                    detrend: grid.detrend,
                    decimation: grid.decimation,
                    ..ArxParams::uniform(na, nb, nk, m)
                };
                if p.n_params() > 0 {
                    p.validate(Some(m))?;
                    cands.push(p);
                }
            }
        }
    }
    if cands.is_empty() {
        return Err(Error::invalid(
            "grid",
            "no model with at least one parameter (need na ≥ 1 or nb ≥ 1, and at least one input for nb)",
        ));
    }
    let t_min = cands.iter().map(|p| p.start()).max().unwrap_or(0);
    let sig = prepare(&cands[0], inputs, Some(output))?;
    let refs: Vec<&[f64]> = sig.iter().map(|v| v.as_slice()).collect();
    let val = match validation {
        Some((vu, vy)) => Some(prepare(&cands[0], vu, Some(vy))?),
        None => None,
    };
    let mut rows = Vec::with_capacity(cands.len());
    let mut n_common = 0;
    for p in &cands {
        let model: ArxModel = fit_prepared(p, &refs, t_min)?;
        let n = model.n_samples as f64;
        n_common = model.n_samples;
        let d = p.n_params() as f64;
        let lnv = model.loss.ln();
        let validation_fit = match &val {
            Some(v) => {
                let ys = model.simulate_prepared(&v[1..]);
                let t0 = p.start().min(ys.len());
                Some(fit_percent(&v[0][t0..], &ys[t0..])?)
            }
            None => None,
        };
        rows.push(SelectionRow {
            na: p.na,
            nb: p.nb.first().copied().unwrap_or(0),
            nk: p.nk.first().copied().unwrap_or(0),
            n_params: p.n_params(),
            loss: model.loss,
            aic: n * lnv + 2.0 * d,
            bic: n * lnv + d * n.ln(),
            fpe: model.loss * (1.0 + d / n) / (1.0 - d / n),
            validation_fit,
        });
    }
    Ok(SelectionTable {
        rows,
        n_samples: n_common,
    })
}
