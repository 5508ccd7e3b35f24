//! The symmetric generalized eigenproblem `K φ = ω² M φ` of an FE model (modal reduction).
//!
//! Owns [`symmetric_modes`] and [`Modes`]. Relies on faer 0.24 (Cholesky and the symmetric
//! eigen-decomposition, sequential) and [`crate::error`]. Method: `M = L Lᵀ`, the standard
//! problem `(L⁻¹ K L⁻ᵀ) y = ω² y`, `φ = L⁻ᵀ y`; so the shapes come out `M`-orthonormal
//! (`Φᵀ M Φ = I`, `Φᵀ K Φ = diag ω²`) and ascending in `ω²`.

use crate::error::{Error, Result, all_finite};
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{Mat, MatRef, Par, Side};

/// Eigenpairs of `K φ = ω² M φ`, ascending, `M`-normalized.
#[derive(Debug, Clone, PartialEq)]
pub struct Modes {
    /// Number of DOFs `n`.
    pub n: usize,
    /// `ω²` (rad²/s²) of each mode, ascending; length `p`.
    pub omega2: Vec<f64>,
    /// Shapes, row-major `n × p`: `shapes[i*p + j]` is DOF `i` of mode `j`.
    pub shapes: Vec<f64>,
}

impl Modes {
    /// Number of modes `p`.
    pub fn count(&self) -> usize {
        self.omega2.len()
    }

    /// Natural frequencies in Hz, `√max(ω², 0) / 2π`.
    pub fn freqs_hz(&self) -> Vec<f64> {
        self.omega2
            .iter()
            .map(|w2| w2.max(0.0).sqrt() / std::f64::consts::TAU)
            .collect()
    }

    /// Entry `(dof, mode)` of the shapes.
    pub fn shape(&self, dof: usize, mode: usize) -> f64 {
        self.shapes[dof * self.count() + mode]
    }

    /// The first `p` modes only.
    pub fn truncated(&self, p: usize) -> Modes {
        let p = p.min(self.count());
        let old = self.count();
        let shapes = (0..self.n)
            .flat_map(|i| (0..p).map(move |j| (i, j)))
            .map(|(i, j)| self.shapes[i * old + j])
            .collect();
        Modes {
            n: self.n,
            omega2: self.omega2[..p].to_vec(),
            shapes,
        }
    }
}

/// All eigenpairs of `K φ = ω² M φ` for symmetric `n × n` row-major `m` (positive definite)
/// and `k` (symmetric; only the lower triangles are read).
///
/// Errors: `ShapeMismatch` for wrong lengths, `NonFinite` for NaN/∞ entries, `Singular`
/// if `M` is not positive definite, `Factorization` if the eigen-decomposition fails.
pub fn symmetric_modes(n: usize, m: &[f64], k: &[f64]) -> Result<Modes> {
    for (name, a) in [("m", m), ("k", k)] {
        if a.len() != n * n {
            return Err(Error::ShapeMismatch {
                name,
                found: a.len(),
                expected: n * n,
            });
        }
        all_finite(name, a)?;
    }
    let mm = MatRef::from_row_major_slice(m, n, n);
    let llt = mm.llt(Side::Lower).map_err(|_| Error::Singular {
        what: "mass matrix (Cholesky)",
    })?;
    let l = llt.L();
    // A = L⁻¹ K L⁻ᵀ: solve L X = K, then L Aᵀ = Xᵀ (A is symmetric).
    let mut x = symmetrized(k, n);
    solve_lower_triangular_in_place(l, x.as_mut(), Par::Seq);
    let mut a = x.transpose().to_owned();
    solve_lower_triangular_in_place(l, a.as_mut(), Par::Seq);
    let a = Mat::from_fn(n, n, |i, j| 0.5 * (a[(i, j)] + a[(j, i)]));
    let evd = a
        .self_adjoint_eigen(Side::Lower)
        .map_err(|_| Error::Factorization {
            what: "generalized eigenproblem",
            frequency: f64::NAN,
        })?;
    let s = evd.S().column_vector();
    let omega2: Vec<f64> = (0..n).map(|i| s[i]).collect();
    // φ = L⁻ᵀ y.
    let mut phi = evd.U().to_owned();
    solve_upper_triangular_in_place(l.transpose(), phi.as_mut(), Par::Seq);
    let mut shapes = Vec::with_capacity(n * n);
    for i in 0..n {
        shapes.extend((0..n).map(|j| phi[(i, j)]));
    }
    Ok(Modes { n, omega2, shapes })
}

/// The symmetric matrix whose lower triangle is that of `k`.
fn symmetrized(k: &[f64], n: usize) -> Mat<f64> {
    Mat::from_fn(
        n,
        n,
        |i, j| {
            if i >= j { k[i * n + j] } else { k[j * n + i] }
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Spring–mass chain fixed at both ends: ω_j² = (k/m)·4 sin²(jπ / 2(n+1)).
    #[test]
    fn chain_frequencies_match_the_closed_form_and_shapes_are_m_orthonormal() {
        let (n, kk, mass) = (6, 3.0, 2.0);
        let mut k = vec![0.0; n * n];
        let mut m = vec![0.0; n * n];
        for i in 0..n {
            k[i * n + i] = 2.0 * kk;
            m[i * n + i] = mass;
            if i + 1 < n {
                k[i * n + i + 1] = -kk;
                k[(i + 1) * n + i] = -kk;
            }
        }
        let modes = symmetric_modes(n, &m, &k).unwrap();
        for j in 0..n {
            let s = ((j + 1) as f64 * std::f64::consts::PI / (2.0 * (n as f64 + 1.0))).sin();
            let exact = kk / mass * 4.0 * s * s;
            assert!((modes.omega2[j] - exact).abs() < 1e-12 * exact.max(1.0));
        }
        for a in 0..n {
            for b in 0..n {
                let mab: f64 = (0..n)
                    .map(|i| modes.shape(i, a) * mass * modes.shape(i, b))
                    .sum();
                let expected = if a == b { 1.0 } else { 0.0 };
                assert!((mab - expected).abs() < 1e-12);
            }
        }
        assert_eq!(modes.truncated(2).count(), 2);
        assert_eq!(modes.truncated(2).shape(3, 1), modes.shape(3, 1));
    }

    #[test]
    fn indefinite_mass_is_an_error() {
        let m = [1.0, 0.0, 0.0, -1.0];
        let k = [1.0, 0.0, 0.0, 1.0];
        assert!(matches!(
            symmetric_modes(2, &m, &k),
            Err(Error::Singular { .. })
        ));
    }
}
