//! Factorizations used inside the solvers: a small dense LU with partial pivoting ([`Lu`])
//! and the block-by-block factorization of `c_m M + c_c C + c_k K` ([`BlockFactor`]), with
//! the Woodbury solve of a low-rank update ([`WoodburyWork`]).
//!
//! Relies on [`super::model`] and [`crate::error`]. The LU is written here (not faer)
//! because the blocks are small and solved thousands of times per second: the solve must be
//! allocation-free and sequential.

use super::model::{Block, LinearSystem, Matrix, SparseRow};
use crate::error::{Error, Result};

/// Dense LU factorization `P A = L U` of a square matrix, row-major, in place.
#[derive(Debug, Clone, PartialEq)]
pub struct Lu {
    n: usize,
    lu: Vec<f64>,
    perm: Vec<usize>,
}

impl Lu {
    /// Factors the `n × n` row-major `a`. Errors with `Singular` if a pivot is zero or not
    /// finite (relative to the largest entry), naming `what`.
    pub fn new(n: usize, mut a: Vec<f64>, what: &'static str) -> Result<Self> {
        let scale = a.iter().fold(0.0f64, |s, x| s.max(x.abs()));
        if !scale.is_finite() || a.len() != n * n {
            return Err(Error::Singular { what });
        }
        let mut perm: Vec<usize> = (0..n).collect();
        for col in 0..n {
            let pivot_row = (col..n)
                .max_by(|&i, &j| a[i * n + col].abs().total_cmp(&a[j * n + col].abs()))
                .unwrap_or(col);
            let pivot = a[pivot_row * n + col];
            // A pivot at round-off level of the largest entry: numerically singular.
            if pivot.abs() <= scale * 1e-14 || !pivot.is_finite() {
                return Err(Error::Singular { what });
            }
            if pivot_row != col {
                for j in 0..n {
                    a.swap(col * n + j, pivot_row * n + j);
                }
                perm.swap(col, pivot_row);
            }
            for i in col + 1..n {
                let l = a[i * n + col] / pivot;
                a[i * n + col] = l;
                if l != 0.0 {
                    for j in col + 1..n {
                        a[i * n + j] -= l * a[col * n + j];
                    }
                }
            }
        }
        Ok(Self { n, lu: a, perm })
    }

    /// Size of the matrix.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Solves `A x = b` in place (`b` of length `n`), using `work` (length `n`).
    pub fn solve_in_place(&self, b: &mut [f64], work: &mut [f64]) {
        let n = self.n;
        for (i, w) in work.iter_mut().enumerate().take(n) {
            *w = b[self.perm[i]];
        }
        for i in 0..n {
            let s: f64 = (0..i).map(|j| self.lu[i * n + j] * work[j]).sum();
            work[i] -= s;
        }
        for i in (0..n).rev() {
            let s: f64 = (i + 1..n).map(|j| self.lu[i * n + j] * work[j]).sum();
            work[i] = (work[i] - s) / self.lu[i * n + i];
        }
        b[..n].copy_from_slice(&work[..n]);
    }
}

/// One factored block of [`BlockFactor`].
#[derive(Debug, Clone, PartialEq)]
enum FactoredBlock {
    /// Reciprocal of the diagonal.
    Diagonal(Vec<f64>),
    Dense(Lu),
}

/// `S = c_m M + c_c C + c_k K` of a [`LinearSystem`], factored block by block.
#[derive(Debug, Clone, PartialEq)]
pub struct BlockFactor {
    n: usize,
    blocks: Vec<(usize, FactoredBlock)>,
    work: Vec<f64>,
}

impl BlockFactor {
    /// Factors `c_m M + c_c C + c_k K`. Errors with `Singular` naming `what`.
    pub fn new(
        sys: &LinearSystem,
        (cm, cc, ck): (f64, f64, f64),
        what: &'static str,
    ) -> Result<Self> {
        let mut blocks = Vec::with_capacity(sys.blocks().len());
        let mut largest = 0;
        for (b, &o) in sys.blocks().iter().zip(sys.offsets()) {
            let combine = |which_m: &[f64], which_c: &[f64], which_k: &[f64]| -> Vec<f64> {
                which_m
                    .iter()
                    .zip(which_c)
                    .zip(which_k)
                    .map(|((m, c), k)| cm * m + cc * c + ck * k)
                    .collect()
            };
            let s = combine(
                b.entries(Matrix::Mass),
                b.entries(Matrix::Damping),
                b.entries(Matrix::Stiffness),
            );
            let fb = match b {
                Block::Diagonal { .. } => {
                    if s.iter().any(|&x| x == 0.0 || !x.is_finite()) {
                        return Err(Error::Singular { what });
                    }
                    FactoredBlock::Diagonal(s.iter().map(|x| 1.0 / x).collect())
                }
                Block::Dense { size, .. } => {
                    largest = largest.max(*size);
                    FactoredBlock::Dense(Lu::new(*size, s, what)?)
                }
            };
            blocks.push((o, fb));
        }
        Ok(Self {
            n: sys.n(),
            blocks,
            work: vec![0.0; largest],
        })
    }

    /// Number of DOFs.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Solves `S x = b` in place (`b` of length `n`).
    pub fn solve_in_place(&mut self, b: &mut [f64]) {
        for (o, fb) in &self.blocks {
            match fb {
                FactoredBlock::Diagonal(inv) => {
                    for (x, d) in b[*o..*o + inv.len()].iter_mut().zip(inv) {
                        *x *= d;
                    }
                }
                FactoredBlock::Dense(lu) => {
                    let s = lu.n();
                    lu.solve_in_place(&mut b[*o..*o + s], &mut self.work[..s]);
                }
            }
        }
    }
}

/// Scratch space for the Woodbury solve `(S + Bᵀ W B) x = b`, kept between Newton
/// iterations so that a step allocates only when the tangent's rank grows.
#[derive(Debug, Clone, Default)]
pub struct WoodburyWork {
    /// `Z = S⁻¹ Bᵀ`, column `j` at `z[j*n..(j+1)*n]`.
    z: Vec<f64>,
    bz: Vec<f64>,
    bx: Vec<f64>,
    g: Vec<f64>,
    y: Vec<f64>,
    work: Vec<f64>,
}

impl WoodburyWork {
    /// Solves `(S + Bᵀ W B) x = b` in place, with `S` factored in `s`, `rows` the rows of
    /// `B` and `w` the dense `r × r` middle matrix, block-diagonal with the block `sizes`
    /// (one block of size `r` if they do not add up to `r`). Uses
    /// `x = S⁻¹b − Z (I + W B Z)⁻¹ W B S⁻¹ b` with `Z = S⁻¹ Bᵀ`, which needs no inverse of
    /// `W` (a contact that opens has `W = 0`); the products with `W` run block by block.
    /// Errors with `Singular` if the `r × r` capacitance matrix is singular.
    pub fn solve(
        &mut self,
        s: &mut BlockFactor,
        rows: &[SparseRow],
        sizes: &[usize],
        w: &[f64],
        b: &mut [f64],
    ) -> Result<()> {
        let (n, r) = (s.n(), rows.len());
        s.solve_in_place(b);
        if r == 0 {
            return Ok(());
        }
        let whole = [r];
        let sizes = if sizes.iter().sum::<usize>() == r {
            sizes
        } else {
            &whole[..]
        };
        self.z.clear();
        self.z.resize(n * r, 0.0);
        for (j, row) in rows.iter().enumerate() {
            let col = &mut self.z[j * n..(j + 1) * n];
            row.add_scaled_to(1.0, col);
            s.solve_in_place(col);
        }
        // B Z (r × r), then G = I + W (B Z), block rows of W only.
        self.bz.clear();
        self.bz.resize(r * r, 0.0);
        for (i, row) in rows.iter().enumerate() {
            for j in 0..r {
                self.bz[i * r + j] = row.dot(&self.z[j * n..(j + 1) * n]);
            }
        }
        self.g.clear();
        self.g.resize(r * r, 0.0);
        self.bx.clear();
        self.bx.extend(rows.iter().map(|row| row.dot(b)));
        self.y.clear();
        self.y.resize(r, 0.0);
        let mut start = 0;
        for &size in sizes {
            let block = start..start + size;
            for i in block.clone() {
                let wi = &w[i * r..(i + 1) * r];
                for j in 0..r {
                    let wbz: f64 = block.clone().map(|k| wi[k] * self.bz[k * r + j]).sum();
                    self.g[i * r + j] = wbz + if i == j { 1.0 } else { 0.0 };
                }
                self.y[i] = block.clone().map(|k| wi[k] * self.bx[k]).sum();
            }
            start += size;
        }
        let lu = Lu::new(
            r,
            std::mem::take(&mut self.g),
            "Woodbury capacitance matrix",
        )?;
        self.work.resize(r, 0.0);
        lu.solve_in_place(&mut self.y, &mut self.work);
        for (j, &yj) in self.y.iter().enumerate() {
            for (bi, zi) in b.iter_mut().zip(&self.z[j * n..(j + 1) * n]) {
                *bi -= yj * zi;
            }
        }
        self.g = lu.lu;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lu_solves_a_permuted_system() {
        let a = vec![0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0];
        let lu = Lu::new(3, a.clone(), "test").unwrap();
        let x = [1.0, -1.0, 2.0];
        let mut b: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|j| a[i * 3 + j] * x[j]).sum())
            .collect();
        lu.solve_in_place(&mut b, &mut [0.0; 3]);
        for i in 0..3 {
            assert!((b[i] - x[i]).abs() < 1e-14);
        }
        assert!(Lu::new(2, vec![1.0, 2.0, 2.0, 4.0], "test").is_err());
    }

    #[test]
    fn woodbury_matches_the_dense_solve() {
        let sys = LinearSystem::from_blocks(vec![
            Block::diagonal(vec![2.0, 3.0], vec![0.0; 2], vec![0.0; 2]).unwrap(),
            Block::dense(2, vec![4.0, 1.0, 1.0, 3.0], vec![0.0; 4], vec![0.0; 4]).unwrap(),
        ])
        .unwrap();
        let mut s = BlockFactor::new(&sys, (1.0, 0.0, 0.0), "test").unwrap();
        let rows = vec![
            SparseRow::new(vec![0, 2], vec![1.0, -1.0]),
            SparseRow::new(vec![1, 3], vec![0.5, 2.0]),
        ];
        // one full 2×2 block, and two 1×1 blocks (the block-by-block products)
        for (w, sizes) in [
            (vec![5.0, 1.0, 0.0, 2.0], &[2][..]),
            (vec![5.0, 0.0, 0.0, 2.0], &[1, 1][..]),
        ] {
            // Dense A = S + Bᵀ W B.
            let mut a = sys.to_dense(Matrix::Mass);
            let dense_b = |r: &SparseRow| {
                let mut v = vec![0.0; 4];
                r.add_scaled_to(1.0, &mut v);
                v
            };
            let bm: Vec<Vec<f64>> = rows.iter().map(dense_b).collect();
            for i in 0..4 {
                for j in 0..4 {
                    for p in 0..2 {
                        for q in 0..2 {
                            a[i * 4 + j] += bm[p][i] * w[p * 2 + q] * bm[q][j];
                        }
                    }
                }
            }
            let rhs = [1.0, 2.0, 3.0, 4.0];
            let mut x = rhs.to_vec();
            WoodburyWork::default()
                .solve(&mut s, &rows, sizes, &w, &mut x)
                .unwrap();
            for i in 0..4 {
                let ax: f64 = (0..4).map(|j| a[i * 4 + j] * x[j]).sum();
                assert!((ax - rhs[i]).abs() < 1e-12, "{ax} vs {}", rhs[i]);
            }
        }
    }
}
