//! The nonlinear static solver: `K q = f(t0, q, 0)` (the preload/equilibrium step before a
//! run, physics §12 "nominal forces").
//!
//! Owns [`static_equilibrium`], [`StaticOptions`] and [`StaticSolution`]. Relies on
//! [`super::model`] and [`super::factor`]. The Jacobian `K + Bᵀ K_t B` is assembled densely
//! and factored at each Newton iteration: the linear `K` alone may be singular (a car body
//! held only by its contact springs), so the Woodbury form of the time integrator does not
//! apply, and this solve runs once per simulation. A backtracking line search on `‖R‖`
//! keeps Newton from overshooting on stiff contact laws.

use super::factor::Lu;
use super::generalized_alpha::solver_error;
use super::model::{Matrix, Model, Tangent};
use crate::error::{Error, Result, all_finite, positive};

/// Settings of [`static_equilibrium`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticOptions {
    /// Relative tolerance on `‖R‖` against `‖K q‖ + ‖f‖`.
    pub rel_tol: f64,
    /// Absolute tolerance on `‖R‖` (model units, N for SI models).
    pub abs_tol: f64,
    /// Newton iterations allowed.
    pub max_iterations: usize,
}

impl Default for StaticOptions {
    /// `rel_tol = 1e-10`, `abs_tol = 1e-9`, 50 iterations [default, assumed].
    fn default() -> Self {
        Self {
            rel_tol: 1e-10,
            abs_tol: 1e-9,
            max_iterations: 50,
        }
    }
}

/// A converged equilibrium.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticSolution {
    pub q: Vec<f64>,
    pub iterations: usize,
    /// Final `‖K q − f‖`.
    pub residual: f64,
}

/// Solves `K q = f(t0, q, 0)` by Newton from `q0`, with the Jacobian `K + Bᵀ K_t B` from
/// the force's tangent.
///
/// Errors: `InvalidArgument`, `ShapeMismatch`/`NonFinite` for bad inputs; `Solver` (with
/// `t0`, the iterations and the residual) if the Jacobian is singular or Newton does not
/// converge; any error of `model.force`.
pub fn static_equilibrium<M: Model>(
    model: &mut M,
    q0: &[f64],
    t0: f64,
    options: &StaticOptions,
) -> Result<StaticSolution> {
    positive("rel_tol", options.rel_tol)?;
    positive("abs_tol", options.abs_tol)?;
    let n = model.n_dof();
    if q0.len() != n {
        return Err(Error::ShapeMismatch {
            name: "q0",
            found: q0.len(),
            expected: n,
        });
    }
    all_finite("q0", q0)?;
    let k_lin = model.linear().to_dense(Matrix::Stiffness);
    let zero = vec![0.0; n];
    let mut q = q0.to_vec();
    let mut tangent = Tangent::new();
    let mut r = vec![0.0; n];
    let mut residual = eval(model, t0, &q, &zero, &mut r, Some(&mut tangent))?;
    for iteration in 0..=options.max_iterations {
        if !residual.0.is_finite() {
            return Err(solver_error(
                "static: non-finite residual",
                t0,
                iteration,
                residual.0,
            ));
        }
        if residual.0 <= options.abs_tol + options.rel_tol * residual.1 {
            return Ok(StaticSolution {
                q,
                iterations: iteration,
                residual: residual.0,
            });
        }
        if iteration == options.max_iterations {
            break;
        }
        let mut dq = newton_step(&k_lin, &tangent, &r, n)
            .map_err(|_| solver_error("static: singular Jacobian", t0, iteration, residual.0))?;
        // Backtracking: halve the step until the residual decreases (at most 10 times).
        let mut trial = vec![0.0; n];
        let mut r_trial = vec![0.0; n];
        for _ in 0..10 {
            for i in 0..n {
                trial[i] = q[i] + dq[i];
            }
            let res = eval(model, t0, &trial, &zero, &mut r_trial, None)?;
            if res.0 < residual.0 {
                break;
            }
            dq.iter_mut().for_each(|d| *d *= 0.5);
        }
        // Take the (last) trial point even if it did not decrease: the iteration limit then
        // reports the failure with its residual.
        q.copy_from_slice(&trial);
        tangent.clear();
        residual = eval(model, t0, &q, &zero, &mut r, Some(&mut tangent))?;
    }
    Err(solver_error(
        "static: Newton iterations exhausted",
        t0,
        options.max_iterations,
        residual.0,
    ))
}

/// `R = K q − f(t0, q, v)` into `r`; returns `(‖R‖, ‖K q‖ + ‖f‖)`.
fn eval<M: Model>(
    model: &mut M,
    t0: f64,
    q: &[f64],
    v: &[f64],
    r: &mut [f64],
    tangent: Option<&mut Tangent>,
) -> Result<(f64, f64)> {
    let n = q.len();
    let mut f = vec![0.0; n];
    model.force(t0, q, v, &mut f, tangent)?;
    model.linear().apply(Matrix::Stiffness, q, r);
    let kq = norm(r);
    r.iter_mut().zip(&f).for_each(|(ri, fi)| *ri -= fi);
    Ok((norm(r), kq + norm(&f)))
}

/// Solves `(K + Bᵀ K_t B) Δq = −R` densely.
fn newton_step(k_lin: &[f64], tangent: &Tangent, r: &[f64], n: usize) -> Result<Vec<f64>> {
    let mut j = k_lin.to_vec();
    let rank = tangent.rank();
    let mut w = Vec::new();
    tangent.combined(1.0, 0.0, &mut w);
    for (a, ra) in tangent.rows.iter().enumerate() {
        for (b, rb) in tangent.rows.iter().enumerate() {
            let wab = w[a * rank + b];
            if wab == 0.0 {
                continue;
            }
            for (&i, &vi) in ra.index.iter().zip(&ra.value) {
                for (&jj, &vj) in rb.index.iter().zip(&rb.value) {
                    j[i * n + jj] += vi * wab * vj;
                }
            }
        }
    }
    let lu = Lu::new(n, j, "static Jacobian")?;
    let mut dq: Vec<f64> = r.iter().map(|x| -x).collect();
    lu.solve_in_place(&mut dq, &mut vec![0.0; n]);
    Ok(dq)
}

fn norm(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}
