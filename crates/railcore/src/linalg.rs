//! Small dense linear algebra on row-major slices for the dense path of the wind synthesis,
//! which reaches faer only through this file. faer is also called directly by the two
//! eigensolvers, [`crate::solver::eigen`] and
//! [`crate::solver::quadratic_eigen`](mod@crate::solver::quadratic_eigen); a faer bump edits
//! these three files.
//!
//! Owns the factorization of real symmetric (coherence) matrices `C ≈ L Lᵀ` with a
//! documented fallback ([`factor_symmetric`]) and a dense product ([`matmul`]). Relies on
//! faer 0.24 and on [`crate::error`]. All calls run sequentially (`Par::Seq`): callers
//! parallelise over independent matrices, which keeps results independent of thread count.

use crate::error::{Error, Result, all_finite};
use faer::linalg::matmul::matmul as faer_matmul;
use faer::{Accum, Mat, MatMut, MatRef, Par, Side};

/// How a symmetric matrix was factored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FactorMethod {
    /// Plain Cholesky: the matrix was numerically positive definite.
    Cholesky,
    /// Symmetric eigendecomposition with the negative eigenvalues set to zero.
    Eigen,
}

/// What happened while factoring one matrix.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FactorReport {
    pub method: FactorMethod,
    /// `Σ |λ_i| over λ_i < 0` divided by `Σ |λ_i|`: the share of the spectrum that was
    /// clipped (0 for Cholesky).
    pub clipped: f64,
}

/// A factor `L` (row-major `n × n`, lower triangular) with `L Lᵀ = C` (Cholesky) or
/// `L Lᵀ = Q Λ₊ Qᵀ` (eigen fallback, `Λ₊ = max(Λ, 0)`).
#[derive(Debug, Clone, PartialEq)]
pub struct Factor {
    pub n: usize,
    pub l: Vec<f64>,
    pub report: FactorReport,
}

/// Factors the real symmetric `n × n` matrix `c` (row-major; only its lower triangle is
/// read) as `C ≈ L Lᵀ`.
///
/// Tries Cholesky first. If the matrix is not numerically positive definite, falls back
/// to `C = Q Λ Qᵀ`, clips `Λ` at zero and returns the lower-triangular `L` of a QR
/// factorization of `(Q Λ₊^{1/2})ᵀ` (with a non-negative diagonal). That `L` equals the
/// Cholesky factor whenever the latter exists, so factors of both kinds can be
/// interpolated against each other across a frequency grid.
///
/// Errors: `ShapeMismatch` for `c.len() != n²`, `NonFinite` for NaN/∞ entries, and
/// `Factorization` (frequency NaN; the caller knows the frequency) if the
/// eigendecomposition does not converge.
pub fn factor_symmetric(c: &[f64], n: usize) -> Result<Factor> {
    check_square("c", c, n)?;
    all_finite("c", c)?;
    let a = MatRef::from_row_major_slice(c, n, n);
    if let Ok(llt) = a.llt(Side::Lower) {
        return Ok(Factor {
            n,
            l: to_row_major(llt.L()),
            report: FactorReport {
                method: FactorMethod::Cholesky,
                clipped: 0.0,
            },
        });
    }
    eigen_factor(a)
}

/// The clipped-eigenvalue fallback of [`factor_symmetric`].
fn eigen_factor(a: MatRef<'_, f64>) -> Result<Factor> {
    let n = a.nrows();
    let evd = a
        .self_adjoint_eigen(Side::Lower)
        .map_err(|_| Error::Factorization {
            what: "symmetric matrix (eigendecomposition)",
            frequency: f64::NAN,
        })?;
    let (u, s) = (evd.U(), evd.S().column_vector());
    let lambda: Vec<f64> = (0..n).map(|i| s[i]).collect();
    let total: f64 = lambda.iter().map(|x| x.abs()).sum();
    let negative: f64 = lambda.iter().filter(|&&x| x < 0.0).map(|x| -x).sum();
    let clipped = if total > 0.0 { negative / total } else { 0.0 };
    // Bᵀ with B = Q Λ₊^{1/2}: row i of Bᵀ is sqrt(λ_i) times eigenvector i.
    let bt = Mat::from_fn(n, n, |i, j| lambda[i].max(0.0).sqrt() * u[(j, i)]);
    // Bᵀ = Q₂ R  ⇒  B Bᵀ = Rᵀ R, and L = Rᵀ is lower triangular.
    let qr = bt.qr();
    let r = qr.R();
    let mut l = vec![0.0; n * n];
    for i in 0..n {
        // Flipping the sign of row i of R keeps Rᵀ R; choose a non-negative diagonal.
        let sign = if r[(i, i)] < 0.0 { -1.0 } else { 1.0 };
        for j in i..n {
            l[j * n + i] = sign * r[(i, j)];
        }
    }
    Ok(Factor {
        n,
        l,
        report: FactorReport {
            method: FactorMethod::Eigen,
            clipped,
        },
    })
}

/// `out = a · b` with `a` (`m × k`), `b` (`k × n`) and `out` (`m × n`), all row-major.
///
/// Errors: `ShapeMismatch` if a slice length does not fit its dimensions.
pub fn matmul(
    a: &[f64],
    b: &[f64],
    out: &mut [f64],
    (m, k, n): (usize, usize, usize),
) -> Result<()> {
    check_len("a", a, m * k)?;
    check_len("b", b, k * n)?;
    check_len("out", out, m * n)?;
    let lhs = MatRef::from_row_major_slice(a, m, k);
    let rhs = MatRef::from_row_major_slice(b, k, n);
    let dst = MatMut::from_row_major_slice_mut(out, m, n);
    faer_matmul(dst, Accum::Replace, lhs, rhs, 1.0, Par::Seq);
    Ok(())
}

fn check_square(name: &'static str, c: &[f64], n: usize) -> Result<()> {
    check_len(name, c, n.saturating_mul(n))
}

fn check_len(name: &'static str, v: &[f64], expected: usize) -> Result<()> {
    if v.len() == expected {
        Ok(())
    } else {
        Err(Error::ShapeMismatch {
            name,
            found: v.len(),
            expected,
        })
    }
}

fn to_row_major(m: MatRef<'_, f64>) -> Vec<f64> {
    let (rows, cols) = (m.nrows(), m.ncols());
    let mut out = Vec::with_capacity(rows * cols);
    for i in 0..rows {
        out.extend((0..cols).map(|j| m[(i, j)]));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn product_llt(l: &[f64], n: usize) -> Vec<f64> {
        let mut c = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                c[i * n + j] = (0..n).map(|k| l[i * n + k] * l[j * n + k]).sum();
            }
        }
        c
    }

    fn max_diff(a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    }

    fn markov(n: usize, rho: f64) -> Vec<f64> {
        let mut c = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                c[i * n + j] = rho.powi((i as i32 - j as i32).abs());
            }
        }
        c
    }

    #[test]
    fn positive_definite_uses_cholesky() {
        let c = markov(6, 0.7);
        let f = factor_symmetric(&c, 6).unwrap();
        assert_eq!(f.report.method, FactorMethod::Cholesky);
        assert!(max_diff(&product_llt(&f.l, 6), &c) < 1e-14);
        assert!((0..6).all(|i| ((i + 1)..6).all(|j| f.l[i * 6 + j] == 0.0)));
    }

    #[test]
    fn singular_matrix_falls_back_and_matches_cholesky_shape() {
        // All ones: rank one, Cholesky fails at the second pivot.
        let c = vec![1.0; 16];
        let f = factor_symmetric(&c, 4).unwrap();
        assert_eq!(f.report.method, FactorMethod::Eigen);
        assert!(max_diff(&product_llt(&f.l, 4), &c) < 1e-12);
        assert!(f.report.clipped < 1e-12);
        // Lower triangular with non-negative diagonal.
        assert!((0..4).all(|i| f.l[i * 4 + i] >= 0.0));
        assert!((0..4).all(|i| ((i + 1)..4).all(|j| f.l[i * 4 + j] == 0.0)));
    }

    #[test]
    fn indefinite_matrix_reports_clipped_share() {
        // Eigenvalues 1 + 0.9·2 ... : [[1, .9, -.9], [.9, 1, .9], [-.9, .9, 1]] is indefinite.
        let c = vec![1.0, 0.9, -0.9, 0.9, 1.0, 0.9, -0.9, 0.9, 1.0];
        let f = factor_symmetric(&c, 3).unwrap();
        assert_eq!(f.report.method, FactorMethod::Eigen);
        assert!(f.report.clipped > 0.05 && f.report.clipped < 0.5);
    }

    #[test]
    fn eigen_factor_equals_cholesky_when_both_exist() {
        let c = markov(5, 0.5);
        let chol = factor_symmetric(&c, 5).unwrap();
        let eig = eigen_factor(MatRef::from_row_major_slice(&c, 5, 5)).unwrap();
        assert!(max_diff(&chol.l, &eig.l) < 1e-12);
    }

    #[test]
    fn bad_shapes_and_values_are_errors() {
        assert!(matches!(
            factor_symmetric(&[1.0; 3], 2),
            Err(Error::ShapeMismatch { .. })
        ));
        assert!(matches!(
            factor_symmetric(&[1.0, f64::NAN, f64::NAN, 1.0], 2),
            Err(Error::NonFinite { .. })
        ));
    }

    #[test]
    fn matmul_matches_loops() {
        let a = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let b = [1.0, 0.5, -1.0, 2.0, 0.0, 1.0];
        let mut out = [0.0; 4];
        matmul(&a, &b, &mut out, (2, 3, 2)).unwrap();
        assert_eq!(out, [-1.0, 7.5, -1.0, 18.0]);
    }
}
