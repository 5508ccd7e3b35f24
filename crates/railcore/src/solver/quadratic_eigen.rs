//! The damped, non-symmetric quadratic eigenproblem `(M s² + C s + K) x = 0` of a linearized
//! mechanical system, solved in first-order (state-space) form with faer's general
//! eigen-decomposition.
//!
//! Owns [`quadratic_eigen`] and [`Eigenpair`]. Relies on faer 0.24 (partial-pivoting LU for
//! `M⁻¹`, the real non-symmetric EVD) and [`crate::error`]; it knows nothing of vehicles.
//! Creep forces make `C` and `K` non-symmetric, so the symmetric solver of
//! [`crate::solver::eigen`] does not apply. DOFs on which no stiffness acts (a wheelset's
//! spin angle: no force depends on it) are left out of the displacement half of the state,
//! so their exact zero eigenvalues never appear as round-off noise near the imaginary axis.

use crate::error::{Error, Result, all_finite};
use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef};

/// One eigenvalue `s` (rad/s) with its velocity shape `ẋ = s x` over the `n` DOFs.
#[derive(Debug, Clone, PartialEq)]
pub struct Eigenpair {
    /// Real part of `s`, 1/s (negative: decaying).
    pub re: f64,
    /// Imaginary part of `s`, rad/s (≥ 0 for the one kept of each conjugate pair).
    pub im: f64,
    /// Real and imaginary parts of the velocity shape, length `n` each.
    pub shape_re: Vec<f64>,
    pub shape_im: Vec<f64>,
}

impl Eigenpair {
    /// `|s|`, rad/s: the undamped natural circular frequency of an oscillatory pair.
    pub fn modulus(&self) -> f64 {
        self.re.hypot(self.im)
    }

    /// Damping ratio `ζ = −Re s / |s|` (±1 for a real eigenvalue; negative: growing).
    pub fn damping_ratio(&self) -> f64 {
        let m = self.modulus();
        if m > 0.0 { -self.re / m } else { 0.0 }
    }
}

/// The eigenvalues of `(M s² + C s + K) x = 0` (row-major `n × n`, `M` invertible), one of
/// each complex-conjugate pair (`Im s ≥ 0`) and every real one, with their velocity shapes.
///
/// Errors: `ShapeMismatch`, `NonFinite`, `Singular` (M not invertible), `Factorization`
/// (the eigen-decomposition failed).
pub fn quadratic_eigen(n: usize, m: &[f64], c: &[f64], k: &[f64]) -> Result<Vec<Eigenpair>> {
    for (name, a) in [("m", m), ("c", c), ("k", k)] {
        if a.len() != n * n {
            return Err(Error::ShapeMismatch {
                name,
                found: a.len(),
                expected: n * n,
            });
        }
        all_finite(name, a)?;
    }
    let stiff = stiff_dofs(n, k);
    let a = state_matrix(n, m, c, k, &stiff)?;
    let evd = a.eigen().map_err(|_| Error::Factorization {
        what: "state-space eigenproblem",
        frequency: f64::NAN,
    })?;
    let (u, s) = (evd.U(), evd.S().column_vector());
    let ns = stiff.len();
    let mut out = Vec::new();
    for j in 0..ns + n {
        let (re, mut im) = (s[j].re, s[j].im);
        if !re.is_finite() || !im.is_finite() {
            continue;
        }
        // A real root may come out with a round-off imaginary part of either sign (a
        // double root splits so): keep it as real; of a true pair keep the upper root.
        if im.abs() <= 1e-9 * re.hypot(im) {
            im = 0.0;
        } else if im < 0.0 {
            continue;
        }
        // The velocity half of the state vector is the shape ẋ over all DOFs.
        let shape_re = (0..n).map(|i| u[(ns + i, j)].re).collect();
        let shape_im = (0..n).map(|i| u[(ns + i, j)].im).collect();
        out.push(Eigenpair {
            re,
            im,
            shape_re,
            shape_im,
        });
    }
    Ok(out)
}

/// DOFs with a nonzero stiffness column: those whose displacement some force depends on.
fn stiff_dofs(n: usize, k: &[f64]) -> Vec<usize> {
    let largest = k.iter().fold(0.0f64, |a, &b| a.max(b.abs()));
    (0..n)
        .filter(|&j| (0..n).any(|i| k[i * n + j].abs() > 1e-14 * largest))
        .collect()
}

/// `A` of `ż = A z` with `z = [x_stiff ; ẋ]`:
/// `[[0, P], [−M⁻¹ K[:, stiff], −M⁻¹ C]]`, `P` selecting the stiff DOFs' velocities.
fn state_matrix(n: usize, m: &[f64], c: &[f64], k: &[f64], stiff: &[usize]) -> Result<Mat<f64>> {
    let ns = stiff.len();
    let lu = MatRef::from_row_major_slice(m, n, n).partial_piv_lu();
    let rhs = Mat::from_fn(n, ns + n, |i, j| {
        if j < ns {
            -k[i * n + stiff[j]]
        } else {
            -c[i * n + (j - ns)]
        }
    });
    let lower = lu.solve(rhs.as_ref());
    if lower
        .col_iter()
        .flat_map(|col| col.iter())
        .any(|x| !x.is_finite())
    {
        return Err(Error::Singular {
            what: "mass matrix (state-space form)",
        });
    }
    Ok(Mat::from_fn(ns + n, ns + n, |i, j| {
        if i < ns {
            if j == ns + stiff[i] { 1.0 } else { 0.0 }
        } else {
            lower[(i - ns, j)]
        }
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One damped oscillator: s = −ζω ± iω√(1−ζ²).
    #[test]
    fn single_oscillator_matches_the_closed_form() {
        let (mass, omega, zeta) = (2.0, 7.0, 0.05);
        let (c, k) = (2.0 * zeta * omega * mass, omega * omega * mass);
        let e = quadratic_eigen(1, &[mass], &[c], &[k]).unwrap();
        assert_eq!(e.len(), 1);
        assert!((e[0].re + zeta * omega).abs() < 1e-12);
        assert!((e[0].im - omega * (1.0 - zeta * zeta).sqrt()).abs() < 1e-12);
        assert!((e[0].damping_ratio() - zeta).abs() < 1e-12);
    }

    /// A DOF without stiffness (a free spin with viscous damping) gives one real
    /// eigenvalue −c/m and no spurious zero.
    #[test]
    fn a_dof_without_stiffness_gives_only_its_decay() {
        let m = [1.0, 0.0, 0.0, 4.0];
        let c = [0.0, 0.0, 0.0, 8.0];
        let k = [9.0, 0.0, 0.0, 0.0];
        let e = quadratic_eigen(2, &m, &c, &k).unwrap();
        assert_eq!(e.len(), 2);
        let real: Vec<_> = e.iter().filter(|p| p.im == 0.0).collect();
        assert_eq!(real.len(), 1);
        assert!((real[0].re + 2.0).abs() < 1e-12);
        let osc: Vec<_> = e.iter().filter(|p| p.im > 0.0).collect();
        assert!((osc[0].im - 3.0).abs() < 1e-12);
    }

    /// A follower-force (circulatory, non-symmetric) pair can flutter: K = [[1, a], [−a, 1]]
    /// has s² = −1 ± i a, so one root has Re s > 0 for any a ≠ 0.
    #[test]
    fn circulatory_stiffness_gives_a_growing_root() {
        let a = 0.2;
        let k = [1.0, a, -a, 1.0];
        let e = quadratic_eigen(2, &[1.0, 0.0, 0.0, 1.0], &[0.0; 4], &k).unwrap();
        let largest = e.iter().map(|p| p.re).fold(f64::MIN, f64::max);
        // s = sqrt(−1 + i a): Re s = sqrt((|z| − 1)/2) with |z| = sqrt(1 + a²).
        let expected = (((1.0 + a * a).sqrt() - 1.0) / 2.0).sqrt();
        assert!(
            (largest - expected).abs() < 1e-10,
            "{largest} vs {expected}"
        );
    }
}
