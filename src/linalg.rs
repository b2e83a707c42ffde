//! Small dense linear-algebra layer.
//!
//! A thin wrapper over [nalgebra](https://nalgebra.org) so that the backend can be swapped
//! (e.g. for faer, see `../shared/reference/crates.md`) without touching the simulator. The
//! rest of the crate uses only the functions here and the re-exported [`DMatrix`] /
//! [`DVector`] types.

use crate::{Error, Result};

pub use nalgebra::{DMatrix, DVector};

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

#[cfg(test)]
mod tests {
    use super::*;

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
