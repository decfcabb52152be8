//! The continuous Lyapunov equation A P + P Aᵀ + Q = 0 for a stable A that is block lower
//! triangular, as a model with a cascade of filters appended is (the car's states first,
//! then each second-order section of the ISO 2631-1 weighting, each driven only by what
//! comes before it). The blocks are solved in order, each a small Sylvester equation
//!
//! ```text
//! A_ii P_ij + P_ij A_jjᵀ = −(Q_ij + Σ_{k<i} A_ik P_kj + Σ_{k<j} P_ik A_jkᵀ)
//! ```
//!
//! by Gaussian elimination on its Kronecker form (the symmetric half only on the diagonal).
//! This is Bartels–Stewart with the triangular structure supplied by construction instead of
//! a Schur decomposition, and it needs no transfer-function expansion, which is badly
//! conditioned for the weighting filters. All storage is allocated once per workspace.
//!
//! The stationary covariance of ẋ = A x + B v, with v white of intensity W
//! (E[v(t)v(t+τ)] = W δ(τ)), is the solution with Q = B W Bᵀ.

/// The Lyapunov equation has no (unique) solution: A is not asymptotically stable, or the
/// pivot vanished because λ_i + λ_j ≈ 0 for some pair of eigenvalues.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("the Lyapunov equation is singular: the system is not asymptotically stable")]
pub struct Singular;

/// Reusable storage for Lyapunov solves of systems of up to `max_n` states.
#[derive(Clone, Debug)]
pub struct LyapunovWorkspace {
    max_n: usize,
    /// The solution P (row-major, n×n), valid after [`Self::solve`].
    p: Vec<f64>,
    lhs: Vec<f64>,
    rhs: Vec<f64>,
    idx: Vec<usize>,
}

impl LyapunovWorkspace {
    /// A workspace for systems with at most `max_n` states whose diagonal blocks have at
    /// most `max_block` states.
    pub fn new(max_n: usize, max_block: usize) -> Self {
        let k = (max_block * max_block).max(1);
        Self { max_n, p: vec![0.0; max_n * max_n], lhs: vec![0.0; k * k], rhs: vec![0.0; k], idx: vec![0; max_n + 1] }
    }

    /// Solves A P + P Aᵀ + Q = 0 for an n×n row-major A, block lower triangular with the
    /// diagonal block sizes `blocks` (summing to n), and a symmetric row-major Q. The
    /// solution is then read with [`Self::p`].
    ///
    /// # Panics
    /// If the sizes do not match the workspace.
    pub fn solve(&mut self, a: &[f64], q: &[f64], blocks: &[usize]) -> Result<(), Singular> {
        let n: usize = blocks.iter().sum();
        assert!(n <= self.max_n && a.len() >= n * n && q.len() >= n * n, "Lyapunov sizes");
        self.idx[0] = 0;
        for (b, &size) in blocks.iter().enumerate() {
            self.idx[b + 1] = self.idx[b] + size;
        }
        let nb = blocks.len();
        for bi in 0..nb {
            for bj in 0..=bi {
                self.solve_block(a, q, n, bi, bj)?;
            }
        }
        Ok(())
    }

    /// Entry (i, j) of the last solution.
    pub fn p(&self, i: usize, j: usize, n: usize) -> f64 {
        self.p[i * n + j]
    }

    /// The quadratic form c P cᵀ of the last solution: the variance of the output c·x.
    pub fn quadratic_form(&self, c: &[f64]) -> f64 {
        let n = c.len();
        let mut total = 0.0;
        for i in 0..n {
            if c[i] == 0.0 {
                continue;
            }
            let row = &self.p[i * n..i * n + n];
            let dot: f64 = row.iter().zip(c).map(|(p, c)| p * c).sum();
            total += c[i] * dot;
        }
        total
    }

    fn solve_block(&mut self, a: &[f64], q: &[f64], n: usize, bi: usize, bj: usize) -> Result<(), Singular> {
        let (i0, i1) = (self.idx[bi], self.idx[bi + 1]);
        let (j0, j1) = (self.idx[bj], self.idx[bj + 1]);
        let (ni, nj) = (i1 - i0, j1 - j0);
        // Right-hand side R_ij = Q_ij + Σ_{k<i0} A_ik P_kj + Σ_{k<j0} P_ik A_jkᵀ (element-wise).
        let r = |s: &Self, r: usize, c: usize| -> f64 {
            let mut v = q[r * n + c];
            for k in 0..i0 {
                v += a[r * n + k] * s.p[k * n + c];
            }
            for k in 0..j0 {
                v += s.p[r * n + k] * a[c * n + k];
            }
            v
        };
        if bi == bj {
            // Symmetric unknowns X_rs, r ≤ s, numbered row by row.
            let m = ni;
            let k = m * (m + 1) / 2;
            let sym = |r: usize, s: usize| -> usize {
                let (r, s) = if r <= s { (r, s) } else { (s, r) };
                r * m - r * (r + 1) / 2 + s
            };
            self.lhs[..k * k].fill(0.0);
            for rr in 0..m {
                for ss in rr..m {
                    let eq = sym(rr, ss);
                    for t in 0..m {
                        // (A X)_rs = Σ_t A_rt X_ts and (X Aᵀ)_rs = Σ_t X_rt A_st
                        self.lhs[eq * k + sym(t, ss)] += a[(i0 + rr) * n + i0 + t];
                        self.lhs[eq * k + sym(rr, t)] += a[(i0 + ss) * n + i0 + t];
                    }
                    self.rhs[eq] = -r(self, i0 + rr, i0 + ss);
                }
            }
            gauss_solve(&mut self.lhs[..k * k], &mut self.rhs[..k], k)?;
            for rr in 0..m {
                for ss in 0..m {
                    self.p[(i0 + rr) * n + i0 + ss] = self.rhs[sym(rr, ss)];
                }
            }
        } else {
            // Full unknowns X_rs, numbered r·nj + s; A_ii X + X A_jjᵀ = −R.
            let k = ni * nj;
            self.lhs[..k * k].fill(0.0);
            for rr in 0..ni {
                for ss in 0..nj {
                    let eq = rr * nj + ss;
                    for t in 0..ni {
                        self.lhs[eq * k + t * nj + ss] += a[(i0 + rr) * n + i0 + t];
                    }
                    for t in 0..nj {
                        self.lhs[eq * k + rr * nj + t] += a[(j0 + ss) * n + j0 + t];
                    }
                    self.rhs[eq] = -r(self, i0 + rr, j0 + ss);
                }
            }
            gauss_solve(&mut self.lhs[..k * k], &mut self.rhs[..k], k)?;
            for rr in 0..ni {
                for ss in 0..nj {
                    let v = self.rhs[rr * nj + ss];
                    self.p[(i0 + rr) * n + j0 + ss] = v;
                    self.p[(j0 + ss) * n + i0 + rr] = v;
                }
            }
        }
        Ok(())
    }
}

/// Solves the dense k×k system `m x = b` in place (x overwrites b) by Gaussian elimination
/// with partial pivoting.
pub fn gauss_solve(m: &mut [f64], b: &mut [f64], k: usize) -> Result<(), Singular> {
    let scale = m.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    if !(scale.is_finite() && scale > 0.0) {
        return Err(Singular);
    }
    for col in 0..k {
        let (mut piv, mut best) = (col, m[col * k + col].abs());
        for row in col + 1..k {
            let v = m[row * k + col].abs();
            if v > best {
                (piv, best) = (row, v);
            }
        }
        if best <= scale * 1e-300_f64.max(f64::EPSILON * 1e-4) {
            return Err(Singular);
        }
        if piv != col {
            for j in 0..k {
                m.swap(col * k + j, piv * k + j);
            }
            b.swap(col, piv);
        }
        let d = m[col * k + col];
        for row in col + 1..k {
            let f = m[row * k + col] / d;
            if f == 0.0 {
                continue;
            }
            for j in col..k {
                m[row * k + j] -= f * m[col * k + j];
            }
            b[row] -= f * b[col];
        }
    }
    for col in (0..k).rev() {
        let mut v = b[col];
        for j in col + 1..k {
            v -= m[col * k + j] * b[j];
        }
        b[col] = v / m[col * k + col];
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn residual(a: &[f64], q: &[f64], ws: &LyapunovWorkspace, n: usize) -> f64 {
        let mut worst = 0.0f64;
        for i in 0..n {
            for j in 0..n {
                let mut v = q[i * n + j];
                for k in 0..n {
                    v += a[i * n + k] * ws.p(k, j, n) + ws.p(i, k, n) * a[j * n + k];
                }
                worst = worst.max(v.abs());
            }
        }
        worst
    }

    /// ẋ = −a x + v with E[v v] = W δ has variance W / (2a).
    #[test]
    fn scalar() {
        let mut ws = LyapunovWorkspace::new(1, 1);
        ws.solve(&[-3.0], &[2.0], &[1]).unwrap();
        assert_relative_eq!(ws.p(0, 0, 1), 2.0 / 6.0, max_relative = 1e-15);
    }

    /// A dense 3×3 block and a block-triangular cascade both satisfy the equation.
    #[test]
    fn residual_vanishes_for_cascades() {
        let a = [
            -1.0, 2.0, 0.0, 0.0, 0.0, //
            -3.0, -0.5, 0.0, 0.0, 0.0, //
            0.7, 0.1, -2.0, 1.0, 0.0, //
            0.0, 0.3, -4.0, -1.5, 0.0, //
            0.2, 0.0, 0.0, 0.5, -0.8,
        ];
        let b = [0.0, 1.0, 0.0, 0.0, 0.0];
        let mut q = [0.0; 25];
        for i in 0..5 {
            for j in 0..5 {
                q[i * 5 + j] = b[i] * b[j] * 0.37;
            }
        }
        let mut ws = LyapunovWorkspace::new(5, 2);
        ws.solve(&a, &q, &[2, 2, 1]).unwrap();
        assert!(residual(&a, &q, &ws, 5) < 1e-14);
        let mut dense = LyapunovWorkspace::new(5, 5);
        dense.solve(&a, &q, &[5]).unwrap();
        for i in 0..5 {
            for j in 0..5 {
                assert_relative_eq!(ws.p(i, j, 5), dense.p(i, j, 5), epsilon = 1e-14, max_relative = 1e-11);
            }
        }
    }

    #[test]
    fn unstable_is_singular() {
        let mut ws = LyapunovWorkspace::new(2, 2);
        // undamped oscillator: eigenvalues ±i, λ_i + λ_j = 0
        assert_eq!(ws.solve(&[0.0, 1.0, -1.0, 0.0], &[0.0, 0.0, 0.0, 1.0], &[2]), Err(Singular));
    }
}
