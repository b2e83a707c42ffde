//! Multi-input single-output ARX models: [`ArxParams`] → [`fit`] → [`ArxModel`].
//!
//! ```text
//! A(q) y(t) = Σᵢ Bᵢ(q) uᵢ(t − nkᵢ) + e(t)
//! A(q) = 1 + a₁q⁻¹ + … + a_na q⁻ⁿᵃ,   Bᵢ(q) = bᵢ,₀ + bᵢ,₁q⁻¹ + … + bᵢ,nbᵢ₋₁ q⁻⁽ⁿᵇⁱ⁻¹⁾
//! ```
//!
//! Least squares on the regressor
//! `φ(t) = [−y(t−1) … −y(t−na), u₁(t−nk₁) … u₁(t−nk₁−nb₁+1), …]`, for t = t₀ … N−1 with
//! `t₀ = max(na, maxᵢ(nkᵢ + nbᵢ − 1))` (no assumed initial conditions), as MATLAB `arx`.
//!
//! **Normal equations from lagged products.** Every column of Φ is a delayed copy of one
//! signal, so each entry of ΦᵀΦ is a lagged cross product `Σₜ s₁(t−d₁)s₂(t−d₂)`. Entries
//! along a diagonal (d₁+1, d₂+1) differ only by one sample at each end of the window:
//!
//! ```text
//! S(d₁+1, d₂+1) = S(d₁, d₂) + s₁(t₀−1−d₁)s₂(t₀−1−d₂) − s₁(N−1−d₁)s₂(N−1−d₂)
//! ```
//!
//! so ΦᵀΦ and Φᵀy cost one N-long dot product per diagonal instead of an N × p × p gemm
//! (≈ 500 dot products instead of 200 000 × 85² multiply-adds for 4 inputs and
//! na = nb = 20), and Φ is never formed. The Gram matrix then goes through
//! [`linalg::solve_normal_equations`]; if it is ill conditioned Φ is formed and solved by
//! Householder QR ([`linalg::lstsq_qr`]).

use crate::linalg::{self, DMatrix, LstsqMethod};
use crate::spectral::Detrend;
use crate::{Error, Result};
use serde::Serialize;

use super::preprocess::preprocess;

/// Orders of a MISO ARX model and the preprocessing applied before the fit.
///
/// | Name | Default | Purpose | Range |
/// |---|---|---|---|
/// | `na` | — | number of A coefficients (poles) | ≥ 0 |
/// | `nb[i]` | — | number of B coefficients of input i (`0` drops the input) | ≥ 0 |
/// | `nk[i]` | — | input delay of input i, samples | ≥ 0 |
/// | `detrend` | `None` | trend removed from every signal before the fit | [`Detrend`] |
/// | `decimation` | 1 | integer decimation (anti-alias FIR, [`super::decimate`]) | ≥ 1 |
///
/// `na + Σ nb ≥ 1`, and `nb.len() == nk.len() ==` the number of inputs.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct ArxParams {
    /// Order of A(q).
    pub na: usize,
    /// Number of coefficients of each Bᵢ(q).
    pub nb: Vec<usize>,
    /// Delay of each input, samples.
    pub nk: Vec<usize>,
    /// Trend removed from each input and the output before fitting.
    pub detrend: Detrend,
    /// Integer decimation factor applied (after detrending) before fitting.
    pub decimation: usize,
}

impl ArxParams {
    /// Orders with no preprocessing.
    pub fn new(na: usize, nb: Vec<usize>, nk: Vec<usize>) -> Self {
        ArxParams {
            na,
            nb,
            nk,
            detrend: Detrend::None,
            decimation: 1,
        }
    }

    /// The same `nb` and `nk` for each of `n_inputs` inputs.
    pub fn uniform(na: usize, nb: usize, nk: usize, n_inputs: usize) -> Self {
        Self::new(na, vec![nb; n_inputs], vec![nk; n_inputs])
    }

    /// Number of inputs.
    pub fn n_inputs(&self) -> usize {
        self.nb.len()
    }

    /// Number of estimated parameters `na + Σ nbᵢ`.
    pub fn n_params(&self) -> usize {
        self.na + self.nb.iter().sum::<usize>()
    }

    /// First sample with a complete regressor: `max(na, maxᵢ(nkᵢ + nbᵢ − 1))`.
    pub fn start(&self) -> usize {
        self.nb
            .iter()
            .zip(&self.nk)
            .filter(|(b, _)| **b > 0)
            .map(|(b, k)| k + b - 1)
            .fold(self.na, usize::max)
    }

    /// Checks the orders (and, if given, that there are `n_inputs` inputs).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `nb`, `nk`, `na`, `decimation` or `inputs`.
    pub fn validate(&self, n_inputs: Option<usize>) -> Result<()> {
        if self.nb.len() != self.nk.len() {
            return Err(Error::invalid(
                "nk",
                format!(
                    "has {} entries but nb has {} (one per input)",
                    self.nk.len(),
                    self.nb.len()
                ),
            ));
        }
        if let Some(m) = n_inputs {
            if m != self.nb.len() {
                return Err(Error::invalid(
                    "inputs",
                    format!("{m} inputs given but the orders are for {}", self.nb.len()),
                ));
            }
        }
        if self.n_params() == 0 {
            return Err(Error::invalid(
                "na",
                "the model has no parameters (na = 0 and every nb = 0)",
            ));
        }
        if self.decimation == 0 {
            return Err(Error::invalid("decimation", "factor must be ≥ 1"));
        }
        const MAX_ORDER: usize = 10_000;
        if self.na > MAX_ORDER || self.nb.iter().chain(&self.nk).any(|v| *v > MAX_ORDER) {
            return Err(Error::invalid(
                "na",
                format!("orders and delays must be ≤ {MAX_ORDER}"),
            ));
        }
        Ok(())
    }
}

/// An estimated MISO ARX model (see the module docs for the structure).
#[derive(Debug, Clone, Serialize)]
pub struct ArxModel {
    /// The orders and preprocessing it was fitted with.
    pub params: ArxParams,
    /// θ = [a₁ … a_na, b₁,₀ … b₁,nb₁₋₁, b₂,₀ …].
    pub theta: Vec<f64>,
    /// Parameter covariance σ²(ΦᵀΦ)⁻¹, ordered as `theta`.
    #[serde(skip)]
    pub covariance: DMatrix<f64>,
    /// Noise variance estimate σ² = SSE / (N − p), output unit².
    pub noise_variance: f64,
    /// Loss function V = SSE / N (MATLAB `LossFcn`), output unit².
    pub loss: f64,
    /// Number N of regressor rows (equations) used, at the model rate.
    pub n_samples: usize,
    /// How the least-squares problem was solved.
    pub method: LstsqMethod,
    /// Reciprocal condition estimate of the equilibrated ΦᵀΦ.
    pub rcond: f64,
}

/// One regressor column: a delayed, signed copy of signal `sig` (0 = output, i + 1 = input i).
#[derive(Debug, Clone, Copy)]
struct Column {
    sig: usize,
    delay: usize,
    sign: f64,
}

/// Regressor columns in θ order.
fn columns(p: &ArxParams) -> Vec<Column> {
    let mut c: Vec<Column> = (1..=p.na)
        .map(|d| Column {
            sig: 0,
            delay: d,
            sign: -1.0,
        })
        .collect();
    for (i, (&nb, &nk)) in p.nb.iter().zip(&p.nk).enumerate() {
        c.extend((0..nb).map(|j| Column {
            sig: i + 1,
            delay: nk + j,
            sign: 1.0,
        }));
    }
    c
}

/// Σ a·b with eight independent accumulators (vectorisable).
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0f64; 8];
    let ca = a.chunks_exact(8);
    let cb = b.chunks_exact(8);
    let rest: f64 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    for (x, y) in ca.zip(cb) {
        let x: &[f64; 8] = x.try_into().expect("chunk of 8");
        let y: &[f64; 8] = y.try_into().expect("chunk of 8");
        for k in 0..8 {
            acc[k] += x[k] * y[k];
        }
    }
    acc.iter().sum::<f64>() + rest
}

/// A contiguous run of delays `lo … lo + n − 1` of one signal, with the θ index (and sign) of
/// each delay; `None` index = the augmented output column (output at delay 0).
struct Block {
    sig: usize,
    lo: usize,
    idx: Vec<(usize, f64)>,
}

/// Augmented Gram matrix G = [Φ y]ᵀ[Φ y] ((p+1) × (p+1)) from lagged dot products.
fn lagged_gram(signals: &[&[f64]], p: &ArxParams, t0: usize) -> DMatrix<f64> {
    let np = p.n_params();
    let len = signals[0].len();
    // Output block: delay 0 (the left-hand side, index np) then delays 1 … na.
    let mut blocks = vec![Block {
        sig: 0,
        lo: 0,
        idx: std::iter::once((np, 1.0))
            .chain((0..p.na).map(|k| (k, -1.0)))
            .collect(),
    }];
    let mut off = p.na;
    for (i, (&nb, &nk)) in p.nb.iter().zip(&p.nk).enumerate() {
        if nb > 0 {
            blocks.push(Block {
                sig: i + 1,
                lo: nk,
                idx: (0..nb).map(|j| (off + j, 1.0)).collect(),
            });
        }
        off += nb;
    }
    // Pass 1: the first entry of every diagonal is a full-length lagged dot product; collect
    // them as tasks (signal a, delay da, signal b, delay db).
    struct Diag {
        ia: usize,
        ib: usize,
        i: usize,
        j: usize,
    }
    let mut diags = Vec::new();
    for (ia, a) in blocks.iter().enumerate() {
        for (ib, b) in blocks.iter().enumerate().skip(ia) {
            let (na, nb) = (a.idx.len() as isize, b.idx.len() as isize);
            let k_lo = if ia == ib { 0 } else { -(na - 1) };
            for k in k_lo..nb {
                let i = (-k).max(0) as usize;
                let j = (i as isize + k) as usize;
                diags.push(Diag { ia, ib, i, j });
            }
        }
    }
    // Pass 2: the dot products, blocked over time so that each block of every signal stays
    // in cache while all diagonals use it (one pass over memory instead of one per diagonal).
    let mut sums = vec![0.0; diags.len()];
    const BLOCK: usize = 4096;
    let mut t = t0;
    while t < len {
        let te = (t + BLOCK).min(len);
        for (d, acc) in diags.iter().zip(sums.iter_mut()) {
            let (a, b) = (&blocks[d.ia], &blocks[d.ib]);
            let (da, db) = (a.lo + d.i, b.lo + d.j);
            *acc += dot(
                &signals[a.sig][t - da..te - da],
                &signals[b.sig][t - db..te - db],
            );
        }
        t = te;
    }
    // Pass 3: walk each diagonal with the edge corrections.
    let mut g = DMatrix::zeros(np + 1, np + 1);
    for (d, s0) in diags.iter().zip(&sums) {
        let (a, b) = (&blocks[d.ia], &blocks[d.ib]);
        let (sa, sb) = (signals[a.sig], signals[b.sig]);
        let (mut i, mut j) = (d.i, d.j);
        let (mut da, mut db) = (a.lo + i, b.lo + j);
        let mut s = *s0;
        loop {
            let (ca, sga) = a.idx[i];
            let (cb, sgb) = b.idx[j];
            let v = sga * sgb * s;
            g[(ca, cb)] = v;
            g[(cb, ca)] = v;
            i += 1;
            j += 1;
            if i >= a.idx.len() || j >= b.idx.len() {
                break;
            }
            s += sa[t0 - 1 - da] * sb[t0 - 1 - db] - sa[len - 1 - da] * sb[len - 1 - db];
            da += 1;
            db += 1;
        }
    }
    g
}

/// Checks inputs/output and applies the preprocessing; returns [y, u₁, …] at the model rate.
pub(crate) fn prepare(
    p: &ArxParams,
    inputs: &[&[f64]],
    output: Option<&[f64]>,
) -> Result<Vec<Vec<f64>>> {
    p.validate(Some(inputs.len()))?;
    let n = output.map_or_else(|| inputs.first().map_or(0, |u| u.len()), |y| y.len());
    let mut out = Vec::with_capacity(inputs.len() + 1);
    if let Some(y) = output {
        crate::signal::check_finite("output", y)?;
        out.push(preprocess(y, p.detrend, p.decimation)?);
    } else {
        out.push(Vec::new());
    }
    for (i, u) in inputs.iter().enumerate() {
        if u.len() != n {
            return Err(Error::LengthMismatch {
                what: format!("ARX input {i} versus the output"),
                expected: n,
                got: u.len(),
            });
        }
        crate::signal::check_finite(&format!("input {i}"), u)?;
        out.push(preprocess(u, p.detrend, p.decimation)?);
    }
    Ok(out)
}

/// Fits a MISO ARX model by least squares (see the module docs).
///
/// ```text
/// θ̂ = argmin Σₜ (y(t) − φ(t)ᵀθ)²,   t = t₀ … N−1
/// σ̂² = SSE / (N_eq − p),   cov(θ̂) = σ̂² (ΦᵀΦ)⁻¹,   V = SSE / N_eq
/// ```
///
/// `inputs[i]` and `output` are sampled at a common rate; the model runs at that rate
/// divided by `params.decimation`. Reference: L. Ljung, *System Identification*, 2nd ed.,
/// §4.2 and §7.3 (linear regression); MATLAB `arx`.
///
/// # Errors
/// * [`Error::InvalidParameter`] for bad orders ([`ArxParams::validate`]);
/// * [`Error::LengthMismatch`] if an input's length differs from the output's;
/// * [`Error::NonFinite`] for NaN/∞ samples;
/// * [`Error::TooShort`] if fewer than p + 1 equations remain;
/// * [`Error::Numerical`] if the regressors are linearly dependent (e.g. a constant input).
///
/// # Example
/// ```
/// use gearscope::sysid::{fit, ArxParams};
/// use gearscope::random::Rng;
/// // y(t) = 0.5 y(t−1) + 2 u(t−1): A = 1 − 0.5q⁻¹, B = 2, nk = 1.
/// let mut rng = Rng::new(3);
/// let u: Vec<f64> = (0..500).map(|_| rng.normal()).collect();
/// let mut y = vec![0.0; 500];
/// for t in 1..500 { y[t] = 0.5 * y[t - 1] + 2.0 * u[t - 1]; }
/// let m = fit(&ArxParams::new(1, vec![1], vec![1]), &[&u], &y).unwrap();
/// assert!((m.a()[1] + 0.5).abs() < 1e-12 && (m.b(0)[0] - 2.0).abs() < 1e-12);
/// ```
pub fn fit(params: &ArxParams, inputs: &[&[f64]], output: &[f64]) -> Result<ArxModel> {
    fit_from(params, inputs, output, 0)
}

/// [`fit`] with the first equation at `max(params.start(), t_min)` (order selection compares
/// models on a common set of equations).
pub(crate) fn fit_from(
    params: &ArxParams,
    inputs: &[&[f64]],
    output: &[f64],
    t_min: usize,
) -> Result<ArxModel> {
    let sig = prepare(params, inputs, Some(output))?;
    let refs: Vec<&[f64]> = sig.iter().map(|v| v.as_slice()).collect();
    fit_prepared(params, &refs, t_min)
}

/// Fit on already preprocessed signals `[y, u₁, …]`.
pub(crate) fn fit_prepared(params: &ArxParams, sig: &[&[f64]], t_min: usize) -> Result<ArxModel> {
    let p = params.n_params();
    let len = sig[0].len();
    let t0 = params.start().max(t_min);
    let n_eq = len.saturating_sub(t0);
    if n_eq < p + 1 {
        return Err(Error::TooShort {
            analysis: format!("ARX fit with {p} parameters (first equation at sample {t0})"),
            needed: t0 + p + 1,
            got: len,
        });
    }
    let g = lagged_gram(sig, params, t0);
    let gram = g.view((0, 0), (p, p)).into_owned();
    let rhs: Vec<f64> = (0..p).map(|r| g[(r, p)]).collect();
    let cols = columns(params);
    let sol = match linalg::solve_normal_equations(&gram, &rhs)? {
        Some(s) => s,
        None => {
            let phi = DMatrix::from_fn(n_eq, p, |r, c| {
                let col = cols[c];
                col.sign * sig[col.sig][t0 + r - col.delay]
            });
            linalg::lstsq_qr(&phi, &sig[0][t0..])?
        }
    };
    // Residuals directly (not SSE = yᵀy − θᵀΦᵀy, which cancels catastrophically for a good fit).
    let mut e = sig[0][t0..].to_vec();
    for (col, th) in cols.iter().zip(&sol.x) {
        let s = &sig[col.sig][t0 - col.delay..len - col.delay];
        let f = col.sign * th;
        e.iter_mut().zip(s).for_each(|(ei, si)| *ei -= f * si);
    }
    let sse: f64 = e.iter().map(|v| v * v).sum();
    let noise_variance = sse / (n_eq - p) as f64;
    Ok(ArxModel {
        params: params.clone(),
        theta: sol.x,
        covariance: sol.inverse_gram * noise_variance,
        noise_variance,
        loss: sse / n_eq as f64,
        n_samples: n_eq,
        method: sol.method,
        rcond: sol.rcond,
    })
}

impl ArxModel {
    /// Number of inputs.
    pub fn n_inputs(&self) -> usize {
        self.params.n_inputs()
    }

    /// A(q) coefficients `[1, a₁, …, a_na]` (ascending powers of q⁻¹).
    pub fn a(&self) -> Vec<f64> {
        std::iter::once(1.0)
            .chain(self.theta[..self.params.na].iter().copied())
            .collect()
    }

    fn b_range(&self, i: usize) -> std::ops::Range<usize> {
        let off = self.params.na + self.params.nb[..i].iter().sum::<usize>();
        off..off + self.params.nb[i]
    }

    /// Bᵢ(q) coefficients `[bᵢ,₀, …]`, multiplying `uᵢ(t − nkᵢ − j)`. Panics if `i` is not
    /// an input index (`i < n_inputs()`).
    pub fn b(&self, i: usize) -> &[f64] {
        &self.theta[self.b_range(i)]
    }

    /// Standard errors √diag(cov θ̂), ordered as `theta`.
    pub fn std_errors(&self) -> Vec<f64> {
        (0..self.theta.len())
            .map(|k| self.covariance[(k, k)].max(0.0).sqrt())
            .collect()
    }

    /// Standard errors of `[a₁ …]` (A's leading 1 is exact and omitted).
    pub fn a_std_errors(&self) -> Vec<f64> {
        self.std_errors()[..self.params.na].to_vec()
    }

    /// Standard errors of Bᵢ's coefficients.
    pub fn b_std_errors(&self, i: usize) -> Vec<f64> {
        self.std_errors()[self.b_range(i)].to_vec()
    }

    /// Sample rate of the model for data sampled at `fs` (`fs / decimation`).
    pub fn model_fs(&self, fs: f64) -> f64 {
        fs / self.params.decimation as f64
    }

    /// Applies the model's preprocessing to new data (returns [y, u₁, …]; y empty if absent).
    fn prepare(&self, inputs: &[&[f64]], output: Option<&[f64]>) -> Result<Vec<Vec<f64>>> {
        prepare(&self.params, inputs, output)
    }

    /// One-step-ahead prediction on new data (after the model's detrending/decimation):
    ///
    /// ```text
    /// ŷ(t|t−1) = −Σₖ aₖ y(t−k) + Σᵢ Σⱼ bᵢ,ⱼ uᵢ(t − nkᵢ − j)     (samples before t = 0 are 0)
    /// ```
    ///
    /// Returns the prediction at the model rate, one value per (decimated) output sample.
    ///
    /// # Errors
    /// As [`fit`] (wrong input count, lengths, non-finite samples).
    pub fn predict(&self, inputs: &[&[f64]], output: &[f64]) -> Result<Vec<f64>> {
        let sig = self.prepare(inputs, Some(output))?;
        Ok(self.predict_prepared(&sig))
    }

    pub(crate) fn predict_prepared(&self, sig: &[Vec<f64>]) -> Vec<f64> {
        let len = sig[0].len();
        let mut yh = vec![0.0; len];
        for (col, th) in columns(&self.params).iter().zip(&self.theta) {
            if col.delay >= len {
                continue;
            }
            let f = col.sign * th;
            let s = &sig[col.sig][..len - col.delay];
            yh[col.delay..]
                .iter_mut()
                .zip(s)
                .for_each(|(o, v)| *o += f * v);
        }
        yh
    }

    /// Simulation (free run) driven by the inputs only, zero initial conditions:
    ///
    /// ```text
    /// y_s(t) = −Σₖ aₖ y_s(t−k) + Σᵢ Σⱼ bᵢ,ⱼ uᵢ(t − nkᵢ − j)
    /// ```
    ///
    /// # Errors
    /// As [`fit`] (wrong input count, lengths, non-finite samples).
    pub fn simulate(&self, inputs: &[&[f64]]) -> Result<Vec<f64>> {
        let sig = self.prepare(inputs, None)?;
        Ok(self.simulate_prepared(&sig[1..]))
    }

    pub(crate) fn simulate_prepared(&self, u: &[Vec<f64>]) -> Vec<f64> {
        let len = u.first().map_or(0, |v| v.len());
        let a = &self.theta[..self.params.na];
        // Forced part first (vectorised), then the recursion.
        let mut y = vec![0.0; len];
        for (i, ui) in u.iter().enumerate().take(self.n_inputs()) {
            for (j, bj) in self.b(i).iter().enumerate() {
                let d = self.params.nk[i] + j;
                if d >= len {
                    continue;
                }
                y[d..]
                    .iter_mut()
                    .zip(&ui[..len - d])
                    .for_each(|(o, v)| *o += bj * v);
            }
        }
        for t in 0..len {
            let mut acc = y[t];
            for (k, ak) in a.iter().enumerate() {
                if t > k {
                    acc -= ak * y[t - k - 1];
                }
            }
            y[t] = acc;
        }
        y
    }

    /// The transfer function of path i (input i → output) in z, sample interval
    /// `decimation / fs`:
    ///
    /// ```text
    /// Gᵢ(z) = z^{−nkᵢ} Bᵢ(z⁻¹) / A(z⁻¹) = (Σⱼ bᵢ,ⱼ z^{n−nkᵢ−j}) / (Σₖ aₖ z^{n−k}),
    /// n = max(na, nkᵢ + nbᵢ − 1),  a₀ = 1
    /// ```
    ///
    /// `num` and `den` both have n + 1 coefficients (highest power of z first = ascending
    /// powers of z⁻¹).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] (`input`) if `i ≥ n_inputs()` or input i has nb = 0;
    /// (`fs`) if `fs` is not finite and positive.
    pub fn path(&self, i: usize, fs: f64) -> Result<super::DiscreteTf> {
        crate::signal::check_fs(fs)?;
        if i >= self.n_inputs() || self.params.nb[i] == 0 {
            return Err(Error::invalid(
                "input",
                format!(
                    "path {i} does not exist (model has {} inputs; nb = {:?})",
                    self.n_inputs(),
                    self.params.nb
                ),
            ));
        }
        let (na, nb, nk) = (self.params.na, self.params.nb[i], self.params.nk[i]);
        let n = na.max(nk + nb - 1);
        let mut num = vec![0.0; n + 1];
        num[nk..nk + nb].copy_from_slice(self.b(i));
        let mut den = vec![0.0; n + 1];
        den[..=na].copy_from_slice(&self.a());
        Ok(super::DiscreteTf {
            num,
            den,
            dt: self.params.decimation as f64 / fs,
        })
    }

    /// The output after the model's preprocessing (detrend, decimation), for comparing with
    /// [`predict`](Self::predict) / [`simulate`](Self::simulate).
    ///
    /// # Errors
    /// As [`fit`].
    pub fn preprocessed_output(&self, output: &[f64]) -> Result<Vec<f64>> {
        crate::signal::check_finite("output", output)?;
        preprocess(output, self.params.detrend, self.params.decimation)
    }
}
