//! Real polynomials, highest power first (numpy/scipy convention): products, complex
//! evaluation and roots (companion-matrix eigenvalues).

use crate::linalg::{complex_eigenvalues, DMatrix};
use crate::spectral::Complex;
use crate::{Error, Result};

/// Product of two polynomials (coefficients highest power first).
pub(crate) fn mul(a: &[f64], b: &[f64]) -> Vec<f64> {
    if a.is_empty() || b.is_empty() {
        return Vec::new();
    }
    let mut c = vec![0.0; a.len() + b.len() - 1];
    for (i, ai) in a.iter().enumerate() {
        for (j, bj) in b.iter().enumerate() {
            c[i + j] += ai * bj;
        }
    }
    c
}

/// `p(x)` at complex `x` by Horner's rule.
pub(crate) fn eval(p: &[f64], x: Complex<f64>) -> Complex<f64> {
    p.iter().fold(Complex::new(0.0, 0.0), |acc, c| {
        acc * x + Complex::new(*c, 0.0)
    })
}

/// The roots of `p` (highest power first), as `numpy.roots`: leading zeros are dropped,
/// trailing zeros give roots at 0, the rest are the eigenvalues of the companion matrix of
/// the polynomial in a scaled variable.
///
/// ```text
/// p(x) = c₀xⁿ + c₁xⁿ⁻¹ + … + cₙ,   x = σx′,  σ = |cₙ/c₀|^{1/n}
/// p̃(x′) = x′ⁿ + Σₖ (cₖ/c₀) σ⁻ᵏ x′ⁿ⁻ᵏ,   C = [[−c̃₁ … −c̃ₙ], [I 0]],   roots = σ · eig(C)
/// ```
///
/// The scaling (|c̃ₙ| = 1) matters for continuous-time polynomials, whose coefficients span
/// many decades (a pole at 2·fs and resonances at 100 Hz): nalgebra's Schur iteration does
/// not balance the matrix as LAPACK's `geev` does.
///
/// Returned in no particular order.
///
/// # Errors
/// [`Error::InvalidParameter`] (`p`) for non-finite coefficients or an all-zero polynomial;
/// [`Error::Numerical`] if the eigenvalue iteration fails.
///
/// # Example
/// ```
/// use gearscope::sysid::roots;
/// // x² + 1 = 0 -> ±i
/// let mut r = roots(&[1.0, 0.0, 1.0]).unwrap();
/// r.sort_by(|a, b| a.im.total_cmp(&b.im));
/// assert!((r[0].im + 1.0).abs() < 1e-14 && (r[1].im - 1.0).abs() < 1e-14);
/// ```
pub fn roots(p: &[f64]) -> Result<Vec<Complex<f64>>> {
    if p.iter().any(|c| !c.is_finite()) {
        return Err(Error::invalid(
            "p",
            "polynomial has a non-finite coefficient",
        ));
    }
    let Some(first) = p.iter().position(|c| *c != 0.0) else {
        return Err(Error::invalid("p", "the zero polynomial has no roots"));
    };
    let last = p.iter().rposition(|c| *c != 0.0).unwrap_or(first);
    let core = &p[first..=last];
    let n_zero = p.len() - 1 - last;
    let n = core.len() - 1;
    let mut out = vec![Complex::new(0.0, 0.0); n_zero];
    if n > 0 {
        let sigma = (core[n] / core[0]).abs().powf(1.0 / n as f64);
        let sigma = if sigma.is_finite() && sigma > 0.0 {
            sigma
        } else {
            1.0
        };
        let c = DMatrix::from_fn(n, n, |r, k| {
            if r == 0 {
                -core[k + 1] / core[0] / sigma.powi(k as i32 + 1)
            } else if r == k + 1 {
                1.0
            } else {
                0.0
            }
        });
        out.extend(
            complex_eigenvalues(&c)?
                .into_iter()
                .map(|(re, im)| Complex::new(re * sigma, im * sigma)),
        );
    }
    Ok(out)
}
