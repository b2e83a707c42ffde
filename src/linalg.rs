//! Small dense linear-algebra layer.
//!
//! A thin wrapper over [nalgebra](https://nalgebra.org) so that the backend can be swapped
//! (e.g. for faer, see `../shared/reference/crates.md`) without touching the simulator. The
//! rest of the crate uses only the functions here and the re-exported [`DMatrix`] /
//! [`DVector`] types.
//!
//! | function | problem |
//! |---|---|
//! | [`generalized_symmetric_eigen`] | K x = λ M x, K symmetric, M SPD |
//! | [`complex_eigenvalues`] | eigenvalues of a general real matrix |
//! | [`lstsq`] | min ‖A x − b‖₂ (normal equations, QR fallback) |
//! | [`solve_normal_equations`] | (AᵀA) x = Aᵀb from a given Gram matrix, with a conditioning check |
//! | [`lstsq_qr`] | min ‖A x − b‖₂ by Householder QR |
//! | [`solve_spd`] | A x = b, A symmetric positive definite (Cholesky) |
//! | [`solve_complex`] | A x = b, A complex square (LU with partial pivoting) |
//!
//! Least squares goes through the normal equations by default: for tall problems (200 000 ×
//! 80) `&at * &a` runs nalgebra's gemm and is ≈ 9× faster than its Householder QR
//! (`../shared/reference/crates.md`). The normal equations square the condition number, so
//! the Gram matrix is first equilibrated (unit diagonal), factored by Cholesky, and rejected
//! when the reciprocal condition estimate from the Cholesky diagonal,
//! `(min Lᵢᵢ / max Lᵢᵢ)²`, is below [`NORMAL_EQUATIONS_RCOND`]; [`lstsq`] then falls back to QR.

use crate::{Error, Result};

pub use nalgebra::{Complex, DMatrix, DVector};

/// Smallest reciprocal condition estimate of the equilibrated Gram matrix AᵀA accepted by
/// [`solve_normal_equations`] (≈ cond(A) ≤ 10⁵, so ≈ 6 significant digits survive in the
/// worst case; typically far more).
pub const NORMAL_EQUATIONS_RCOND: f64 = 1e-10;

/// Relative asymmetry (max |Aᵢⱼ − Aⱼᵢ| / max |Aᵢⱼ|) above which a matrix is not accepted as
/// symmetric.
const SYMMETRY_RTOL: f64 = 1e-10;

fn check_square_symmetric(a: &DMatrix<f64>, name: &str) -> Result<()> {
    if !a.is_square() {
        return Err(Error::invalid(
            name,
            format!("must be square, is {}x{}", a.nrows(), a.ncols()),
        ));
    }
    if let Some(v) = a.iter().find(|v| !v.is_finite()) {
        return Err(Error::invalid(
            name,
            format!("has a non-finite entry ({v})"),
        ));
    }
    let scale = a.amax();
    let asym = (a - a.transpose()).amax();
    if asym > SYMMETRY_RTOL * scale {
        return Err(Error::invalid(
            name,
            format!("must be symmetric (max |A - A^T| = {asym:e}, max |A| = {scale:e})"),
        ));
    }
    Ok(())
}

/// Solves the generalized symmetric-definite eigenproblem K x = λ M x.
///
/// Cholesky reduction (Golub & Van Loan, *Matrix Computations*, §8.7):
///
/// ```text
/// M = L Lᵀ                      (Cholesky; fails unless M is symmetric positive definite)
/// A = L⁻¹ K L⁻ᵀ = Q Λ Qᵀ       (standard symmetric eigenproblem)
/// X = L⁻ᵀ Q                     so that  K X = M X Λ  and  Xᵀ M X = I
/// ```
///
/// Returns the eigenvalues λ in ascending order and the matching M-normalised eigenvectors as
/// the columns of a matrix. For a structural model (K in N/m, M in kg) λ = ω² in (rad/s)².
///
/// # Errors
/// * [`Error::InvalidParameter`] (`k` or `m`) if a matrix is not square, not finite, not
///   symmetric, or the sizes differ;
/// * [`Error::Numerical`] if M is not positive definite (Cholesky fails).
///
/// # Example
/// ```
/// use gearscope::linalg::{generalized_symmetric_eigen, DMatrix};
/// // 2-DOF chain: K = [[2, -1], [-1, 1]], M = I  ->  λ = (3 ∓ √5)/2
/// let k = DMatrix::from_row_slice(2, 2, &[2.0, -1.0, -1.0, 1.0]);
/// let m = DMatrix::identity(2, 2);
/// let (lam, _x) = generalized_symmetric_eigen(&k, &m).unwrap();
/// assert!((lam[0] - (3.0 - 5f64.sqrt()) / 2.0).abs() < 1e-12);
/// assert!((lam[1] - (3.0 + 5f64.sqrt()) / 2.0).abs() < 1e-12);
/// ```
pub fn generalized_symmetric_eigen(
    k: &DMatrix<f64>,
    m: &DMatrix<f64>,
) -> Result<(Vec<f64>, DMatrix<f64>)> {
    check_square_symmetric(k, "k")?;
    check_square_symmetric(m, "m")?;
    if k.shape() != m.shape() {
        return Err(Error::invalid(
            "m",
            format!(
                "size {}x{} differs from k's {}x{}",
                m.nrows(),
                m.ncols(),
                k.nrows(),
                k.ncols()
            ),
        ));
    }
    let n = k.nrows();
    let chol = m.clone().cholesky().ok_or_else(|| Error::Numerical {
        what: "generalized symmetric eigenproblem".into(),
        reason: "the mass matrix is not symmetric positive definite (Cholesky failed)".into(),
    })?;
    let l = chol.l();
    let not_solvable = || Error::Numerical {
        what: "generalized symmetric eigenproblem".into(),
        reason: "triangular solve with the Cholesky factor failed".into(),
    };
    // L⁻¹K, then A = L⁻¹ (L⁻¹K)ᵀ = L⁻¹ K L⁻ᵀ (K symmetric).
    let lk = l.solve_lower_triangular(k).ok_or_else(not_solvable)?;
    let mut a = l
        .solve_lower_triangular(&lk.transpose())
        .ok_or_else(not_solvable)?;
    a = (&a + a.transpose()) * 0.5;
    let eig = a.symmetric_eigen();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let lambda: Vec<f64> = order.iter().map(|&i| eig.eigenvalues[i]).collect();
    let q = DMatrix::from_fn(n, n, |r, c| eig.eigenvectors[(r, order[c])]);
    let x = l
        .transpose()
        .solve_upper_triangular(&q)
        .ok_or_else(not_solvable)?;
    Ok((lambda, x))
}

/// Eigenvalues of a general real square matrix (complex, unordered), via the real Schur form.
///
/// # Errors
/// [`Error::InvalidParameter`] (`a`) if `a` is not square or not finite; [`Error::Numerical`]
/// if the Schur iteration does not converge.
pub fn complex_eigenvalues(a: &DMatrix<f64>) -> Result<Vec<(f64, f64)>> {
    if !a.is_square() {
        return Err(Error::invalid(
            "a",
            format!("must be square, is {}x{}", a.nrows(), a.ncols()),
        ));
    }
    if let Some(v) = a.iter().find(|v| !v.is_finite()) {
        return Err(Error::invalid("a", format!("has a non-finite entry ({v})")));
    }
    let schur =
        nalgebra::linalg::Schur::try_new(a.clone(), f64::EPSILON, 10_000).ok_or_else(|| {
            Error::Numerical {
                what: "real Schur decomposition".into(),
                reason: "did not converge in 10000 iterations".into(),
            }
        })?;
    Ok(schur
        .complex_eigenvalues()
        .iter()
        .map(|z| (z.re, z.im))
        .collect())
}

/// How a least-squares problem was solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LstsqMethod {
    /// Cholesky factorisation of the equilibrated normal equations.
    NormalEquations,
    /// Householder QR of A.
    Qr,
}

/// Solution of a full-rank linear least-squares problem min ‖A x − b‖₂.
#[derive(Debug, Clone)]
pub struct Lstsq {
    /// The minimiser x (length = number of columns of A).
    pub x: Vec<f64>,
    /// (AᵀA)⁻¹: times σ² it is the covariance of x under white noise of variance σ².
    pub inverse_gram: DMatrix<f64>,
    /// Which method produced the solution.
    pub method: LstsqMethod,
    /// Reciprocal condition estimate of the column-equilibrated AᵀA:
    /// `(min dᵢ / max dᵢ)²` with dᵢ the Cholesky diagonal (normal equations) or |Rᵢᵢ| (QR).
    pub rcond: f64,
}

/// Solves the normal equations G x = c (G = AᵀA, c = Aᵀb) when they are well conditioned.
///
/// ```text
/// D = diag(√Gᵢᵢ),  Ĝ = D⁻¹ G D⁻¹ = L Lᵀ          (equilibrate, Cholesky)
/// rcond = (min Lᵢᵢ / max Lᵢᵢ)²                    (≥ 1/cond(Ĝ) up to a modest factor)
/// x = D⁻¹ Ĝ⁻¹ D⁻¹ c,   (AᵀA)⁻¹ = D⁻¹ Ĝ⁻¹ D⁻¹
/// ```
///
/// Returns `Ok(None)` when the Cholesky factorisation fails, a diagonal entry of G is not
/// positive, or `rcond <` [`NORMAL_EQUATIONS_RCOND`]: the caller should then solve the
/// problem by QR ([`lstsq_qr`]) from A itself.
///
/// # Errors
/// [`Error::InvalidParameter`] (`gram` / `rhs`) if G is not square or not finite, or `rhs`
/// does not match its size.
///
/// # Example
/// ```
/// use gearscope::linalg::{solve_normal_equations, DMatrix};
/// // A = [[1,0],[0,2],[1,1]], b = [1,2,3]: AᵀA = [[2,1],[1,5]], Aᵀb = [4,7] -> x = [13/9, 10/9]
/// let g = DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 1.0, 5.0]);
/// let s = solve_normal_equations(&g, &[4.0, 7.0]).unwrap().unwrap();
/// assert!((s.x[0] - 13.0 / 9.0).abs() < 1e-14 && (s.x[1] - 10.0 / 9.0).abs() < 1e-14);
/// ```
pub fn solve_normal_equations(gram: &DMatrix<f64>, rhs: &[f64]) -> Result<Option<Lstsq>> {
    check_square_symmetric(gram, "gram")?;
    let p = gram.nrows();
    if rhs.len() != p {
        return Err(Error::invalid(
            "rhs",
            format!("length {} differs from the Gram matrix size {p}", rhs.len()),
        ));
    }
    if let Some(v) = rhs.iter().find(|v| !v.is_finite()) {
        return Err(Error::invalid(
            "rhs",
            format!("has a non-finite entry ({v})"),
        ));
    }
    if p == 0 {
        return Ok(Some(Lstsq {
            x: Vec::new(),
            inverse_gram: DMatrix::zeros(0, 0),
            method: LstsqMethod::NormalEquations,
            rcond: 1.0,
        }));
    }
    let d: Vec<f64> = (0..p).map(|i| gram[(i, i)].sqrt()).collect();
    if d.iter().any(|v| !(*v > 0.0 && v.is_finite())) {
        return Ok(None);
    }
    let g = DMatrix::from_fn(p, p, |r, c| gram[(r, c)] / (d[r] * d[c]));
    let Some(chol) = g.cholesky() else {
        return Ok(None);
    };
    let l = chol.l_dirty();
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for i in 0..p {
        lo = lo.min(l[(i, i)]);
        hi = hi.max(l[(i, i)]);
    }
    let rcond = (lo / hi).powi(2);
    if rcond.is_nan() || rcond < NORMAL_EQUATIONS_RCOND {
        return Ok(None);
    }
    let ginv = chol.inverse();
    let cs = DVector::from_iterator(p, rhs.iter().zip(&d).map(|(c, di)| c / di));
    let xs = &ginv * cs;
    let x: Vec<f64> = xs.iter().zip(&d).map(|(v, di)| v / di).collect();
    let inverse_gram = DMatrix::from_fn(p, p, |r, c| ginv[(r, c)] / (d[r] * d[c]));
    Ok(Some(Lstsq {
        x,
        inverse_gram,
        method: LstsqMethod::NormalEquations,
        rcond,
    }))
}

fn check_lstsq_input(a: &DMatrix<f64>, b: &[f64]) -> Result<()> {
    if b.len() != a.nrows() {
        return Err(Error::invalid(
            "b",
            format!(
                "length {} differs from the {} rows of a",
                b.len(),
                a.nrows()
            ),
        ));
    }
    if a.nrows() < a.ncols() {
        return Err(Error::invalid(
            "a",
            format!(
                "least squares needs at least as many rows as columns, is {}x{}",
                a.nrows(),
                a.ncols()
            ),
        ));
    }
    if let Some(v) = a.iter().find(|v| !v.is_finite()) {
        return Err(Error::invalid("a", format!("has a non-finite entry ({v})")));
    }
    if let Some(v) = b.iter().find(|v| !v.is_finite()) {
        return Err(Error::invalid("b", format!("has a non-finite entry ({v})")));
    }
    Ok(())
}

/// Full-rank linear least squares min ‖A x − b‖₂: normal equations (gemm + equilibrated
/// Cholesky, see [`solve_normal_equations`]) with a Householder-QR fallback ([`lstsq_qr`])
/// when the Gram matrix is ill conditioned.
///
/// ```text
/// x = argmin ‖A x − b‖₂ = (AᵀA)⁻¹ Aᵀ b
/// ```
///
/// # Errors
/// [`Error::InvalidParameter`] (`a` / `b`) for non-finite entries, mismatched sizes or fewer
/// rows than columns; [`Error::Numerical`] if A is rank deficient (QR fallback fails too).
///
/// # Example
/// ```
/// use gearscope::linalg::{lstsq, DMatrix};
/// // Fit y = 1 + 2t exactly.
/// let t = [0.0, 1.0, 2.0, 3.0];
/// let a = DMatrix::from_fn(4, 2, |r, c| if c == 0 { 1.0 } else { t[r] });
/// let b: Vec<f64> = t.iter().map(|t| 1.0 + 2.0 * t).collect();
/// let s = lstsq(&a, &b).unwrap();
/// assert!((s.x[0] - 1.0).abs() < 1e-12 && (s.x[1] - 2.0).abs() < 1e-12);
/// ```
pub fn lstsq(a: &DMatrix<f64>, b: &[f64]) -> Result<Lstsq> {
    check_lstsq_input(a, b)?;
    let at = a.transpose();
    let gram = &at * a; // gemm path (tr_mul is ~10× slower)
    let gram = (&gram + gram.transpose()) * 0.5;
    let atb = &at * DVector::from_column_slice(b);
    match solve_normal_equations(&gram, atb.as_slice())? {
        Some(s) => Ok(s),
        None => lstsq_qr(a, b),
    }
}

/// Full-rank linear least squares by Householder QR: A = Q R, R x = (Qᵀ b)[..p].
///
/// ```text
/// x = R⁻¹ (Qᵀ b)₁..ₚ,   (AᵀA)⁻¹ = R⁻¹ R⁻ᵀ
/// ```
///
/// Backward stable (error ∝ cond(A), not cond(A)²), ≈ 9× slower than the normal equations
/// for tall A.
///
/// # Errors
/// As [`lstsq`]; [`Error::Numerical`] if `min |Rᵢᵢ| ≤ 1e-13 · max |Rᵢᵢ|` after column
/// equilibration (numerically rank deficient).
///
/// # Example
/// ```
/// use gearscope::linalg::{lstsq_qr, DMatrix};
/// let a = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 2.0, 1.0, 1.0]);
/// let s = lstsq_qr(&a, &[1.0, 2.0, 3.0]).unwrap();
/// assert!((s.x[0] - 13.0 / 9.0).abs() < 1e-14 && (s.x[1] - 10.0 / 9.0).abs() < 1e-14);
/// ```
pub fn lstsq_qr(a: &DMatrix<f64>, b: &[f64]) -> Result<Lstsq> {
    check_lstsq_input(a, b)?;
    let p = a.ncols();
    let d: Vec<f64> = (0..p).map(|c| a.column(c).norm()).collect();
    let rank_deficient = || Error::Numerical {
        what: "least squares (QR)".into(),
        reason: "the regressor matrix is rank deficient (a column is zero or a linear \
                 combination of others)"
            .into(),
    };
    if d.contains(&0.0) {
        return Err(rank_deficient());
    }
    let mut scaled = a.clone();
    for (c, dc) in d.iter().enumerate() {
        scaled.column_mut(c).unscale_mut(*dc);
    }
    let qr = scaled.qr();
    let mut qtb = DVector::from_column_slice(b);
    qr.q_tr_mul(&mut qtb);
    let r = qr.r();
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for i in 0..p {
        lo = lo.min(r[(i, i)].abs());
        hi = hi.max(r[(i, i)].abs());
    }
    if p > 0 && (lo.is_nan() || lo <= 1e-13 * hi) {
        return Err(rank_deficient());
    }
    let rhs = qtb.rows(0, p).into_owned();
    let xs = r.solve_upper_triangular(&rhs).ok_or_else(rank_deficient)?;
    let rinv = r
        .solve_upper_triangular(&DMatrix::identity(p, p))
        .ok_or_else(rank_deficient)?;
    let ginv = &rinv * rinv.transpose();
    Ok(Lstsq {
        x: xs.iter().zip(&d).map(|(v, dc)| v / dc).collect(),
        inverse_gram: DMatrix::from_fn(p, p, |r, c| ginv[(r, c)] / (d[r] * d[c])),
        method: LstsqMethod::Qr,
        rcond: if p == 0 { 1.0 } else { (lo / hi).powi(2) },
    })
}

/// Solves A x = b for symmetric positive-definite A by Cholesky.
///
/// # Errors
/// [`Error::InvalidParameter`] (`a` / `b`) for a non-square, non-symmetric or non-finite A or
/// a mismatched b; [`Error::Numerical`] if A is not positive definite.
///
/// # Example
/// ```
/// use gearscope::linalg::{solve_spd, DMatrix};
/// let a = DMatrix::from_row_slice(2, 2, &[4.0, 2.0, 2.0, 3.0]);
/// let x = solve_spd(&a, &[2.0, 1.0]).unwrap();
/// assert!((x[0] - 0.5).abs() < 1e-15 && x[1].abs() < 1e-15);
/// ```
pub fn solve_spd(a: &DMatrix<f64>, b: &[f64]) -> Result<Vec<f64>> {
    check_square_symmetric(a, "a")?;
    if b.len() != a.nrows() {
        return Err(Error::invalid(
            "b",
            format!(
                "length {} differs from the size {} of a",
                b.len(),
                a.nrows()
            ),
        ));
    }
    let chol = a.clone().cholesky().ok_or_else(|| Error::Numerical {
        what: "Cholesky solve".into(),
        reason: "the matrix is not symmetric positive definite".into(),
    })?;
    Ok(chol
        .solve(&DVector::from_column_slice(b))
        .as_slice()
        .to_vec())
}

/// Solves the complex square system A x = b (LU with partial pivoting). `a` is row-major,
/// n × n with n = `b.len()`.
///
/// # Errors
/// [`Error::InvalidParameter`] (`a`) if `a.len() != n²` or an entry is not finite;
/// [`Error::Numerical`] if A is singular.
///
/// # Example
/// ```
/// use gearscope::linalg::{solve_complex, Complex};
/// let i = Complex::new(0.0, 1.0);
/// let a = [Complex::new(2.0, 0.0), i, -i, Complex::new(2.0, 0.0)];
/// let x = solve_complex(&a, &[Complex::new(3.0, 0.0), Complex::new(0.0, 0.0)]).unwrap();
/// // 2x₀ + i x₁ = 3, −i x₀ + 2x₁ = 0 -> x₀ = 2, x₁ = i
/// assert!((x[0] - Complex::new(2.0, 0.0)).norm() < 1e-14 && (x[1] - i).norm() < 1e-14);
/// ```
pub fn solve_complex(a: &[Complex<f64>], b: &[Complex<f64>]) -> Result<Vec<Complex<f64>>> {
    let n = b.len();
    if a.len() != n * n {
        return Err(Error::invalid(
            "a",
            format!("has {} entries, expected {n}² = {}", a.len(), n * n),
        ));
    }
    if a.iter()
        .chain(b)
        .any(|z| !(z.re.is_finite() && z.im.is_finite()))
    {
        return Err(Error::invalid("a", "has a non-finite entry"));
    }
    let m = DMatrix::from_row_slice(n, n, a);
    m.lu()
        .solve(&DVector::from_column_slice(b))
        .map(|x| x.as_slice().to_vec())
        .ok_or_else(|| Error::Numerical {
            what: "complex linear solve".into(),
            reason: "the matrix is singular".into(),
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn naive_lstsq_2col(a: &DMatrix<f64>, b: &[f64]) -> [f64; 2] {
        // Cramer's rule on the 2x2 normal equations, summed naively.
        let (mut s00, mut s01, mut s11, mut c0, mut c1) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for r in 0..a.nrows() {
            s00 += a[(r, 0)] * a[(r, 0)];
            s01 += a[(r, 0)] * a[(r, 1)];
            s11 += a[(r, 1)] * a[(r, 1)];
            c0 += a[(r, 0)] * b[r];
            c1 += a[(r, 1)] * b[r];
        }
        let det = s00 * s11 - s01 * s01;
        [(s11 * c0 - s01 * c1) / det, (s00 * c1 - s01 * c0) / det]
    }

    #[test]
    fn lstsq_matches_cramer_and_qr_and_falls_back_when_ill_conditioned() {
        let a = DMatrix::from_fn(50, 2, |r, c| {
            ((r * 7 + c * 13) % 11) as f64 - 4.0 + c as f64
        });
        let b: Vec<f64> = (0..50).map(|r| ((r * r) % 9) as f64).collect();
        let want = naive_lstsq_2col(&a, &b);
        let ne = lstsq(&a, &b).unwrap();
        let qr = lstsq_qr(&a, &b).unwrap();
        assert_eq!(ne.method, LstsqMethod::NormalEquations);
        #[allow(clippy::needless_range_loop)]
        for k in 0..2 {
            assert!((ne.x[k] - want[k]).abs() < 1e-12 * want[k].abs().max(1.0));
            assert!((qr.x[k] - want[k]).abs() < 1e-12 * want[k].abs().max(1.0));
        }
        assert!((&ne.inverse_gram - &qr.inverse_gram).amax() < 1e-12);
        // Nearly collinear columns: cond(A) ≈ 1e7, so rcond(AᵀA) ≈ 1e-14 -> QR.
        let t: Vec<f64> = (0..40).map(|r| r as f64 / 40.0).collect();
        let a2 = DMatrix::from_fn(40, 2, |r, c| {
            if c == 0 {
                t[r]
            } else {
                t[r] + 1e-7 * (r % 3) as f64
            }
        });
        let x_true = [1.5, -0.5];
        let b2: Vec<f64> = (0..40)
            .map(|r| x_true[0] * a2[(r, 0)] + x_true[1] * a2[(r, 1)])
            .collect();
        let s = lstsq(&a2, &b2).unwrap();
        assert_eq!(s.method, LstsqMethod::Qr);
        assert!((s.x[0] - 1.5).abs() < 1e-6 && (s.x[1] + 0.5).abs() < 1e-6);
        // Exactly rank deficient: an error, not a panic.
        let a3 = DMatrix::from_fn(10, 2, |r, _| r as f64);
        assert!(matches!(
            lstsq(&a3, &[1.0; 10]),
            Err(Error::Numerical { .. })
        ));
        assert!(lstsq(&a3, &[1.0; 9]).is_err());
    }

    #[test]
    fn eigenvectors_are_m_normalised_and_solve_the_problem() {
        let k = DMatrix::from_row_slice(3, 3, &[4.0, -2.0, 0.0, -2.0, 5.0, -3.0, 0.0, -3.0, 3.0]);
        let m = DMatrix::from_row_slice(3, 3, &[2.0, 0.5, 0.0, 0.5, 1.0, 0.0, 0.0, 0.0, 3.0]);
        let (lam, x) = generalized_symmetric_eigen(&k, &m).unwrap();
        assert!(lam.windows(2).all(|w| w[0] <= w[1]));
        let xtmx = x.transpose() * &m * &x;
        assert!((xtmx - DMatrix::identity(3, 3)).amax() < 1e-12);
        let res = &k * &x - &m * &x * DMatrix::from_diagonal(&DVector::from_vec(lam));
        assert!(res.amax() < 1e-10);
    }

    #[test]
    fn non_spd_mass_is_an_error_not_a_panic() {
        let k = DMatrix::identity(2, 2);
        let m = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
        let e = generalized_symmetric_eigen(&k, &m).unwrap_err();
        assert!(matches!(e, Error::Numerical { .. }), "{e}");
        let asym = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 0.0, 1.0]);
        assert!(generalized_symmetric_eigen(&asym, &k).is_err());
        assert!(generalized_symmetric_eigen(&k, &DMatrix::identity(3, 3)).is_err());
    }

    #[test]
    fn complex_eigenvalues_of_a_rotation_generator() {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, -2.0, 2.0, 0.0]);
        let mut ev = complex_eigenvalues(&a).unwrap();
        ev.sort_by(|p, q| p.1.total_cmp(&q.1));
        assert!((ev[0].1 + 2.0).abs() < 1e-12 && (ev[1].1 - 2.0).abs() < 1e-12);
        assert!(ev.iter().all(|z| z.0.abs() < 1e-12));
    }
}
