//! The quadratic eigenvalue problem det(μ²M + μC + K) = 0 (eq. 10.32) solved through the
//! first-order state-space matrix
//!
//! ```text
//! A = [  0        I     ]     ẋ = A x,  x = (w, ẇ)
//!     [ −M⁻¹K   −M⁻¹C   ]
//! ```
//!
//! with faer's real non-symmetric eigensolver, in a workspace that is allocated once and
//! reused for every grid point. [`damped_modes`] turns the 2n eigenvalues into n modes
//! ordered by natural frequency, following the conventions: μ with Im μ > 0, ω = |μ|,
//! ζ = −Re μ/|μ|, ω_d = Im μ; a pair of real roots is one overdamped mode with ζ ≥ 1.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{ComputeEigenvectors, EvdParams, evd_real, evd_scratch};
use faer::{Mat, Par, Spec};
use nalgebra::Complex;

/// The eigensolver did not converge (faer's QR iteration reached its iteration limit).
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("the state-space eigenproblem did not converge")]
pub struct NoConvergence;

/// Reusable storage for the eigendecomposition of an n×n real matrix.
pub struct EigenWorkspace {
    a: Mat<f64>,
    vectors: Mat<f64>,
    re: faer::diag::Diag<f64>,
    im: faer::diag::Diag<f64>,
    mem: MemBuffer,
    params: Spec<EvdParams, f64>,
}

impl std::fmt::Debug for EigenWorkspace {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("EigenWorkspace").field("dim", &self.dim()).finish()
    }
}

impl EigenWorkspace {
    /// A workspace for n×n matrices.
    pub fn new(n: usize) -> Self {
        let params = Spec::<EvdParams, f64>::default();
        let scratch = evd_scratch::<f64>(n, ComputeEigenvectors::No, ComputeEigenvectors::Yes, Par::Seq, params);
        Self {
            a: Mat::zeros(n, n),
            vectors: Mat::zeros(n, n),
            re: faer::diag::Diag::zeros(n),
            im: faer::diag::Diag::zeros(n),
            mem: MemBuffer::new(scratch),
            params,
        }
    }

    /// Dimension n.
    pub fn dim(&self) -> usize {
        self.a.nrows()
    }

    /// Sets entry (i, j) of the matrix to decompose.
    pub fn set(&mut self, i: usize, j: usize, value: f64) {
        self.a[(i, j)] = value;
    }

    /// Fills the matrix with the state-space form of M ẅ + C ẇ + K w = 0, given
    /// `minv_k = M⁻¹K` and `minv_c = M⁻¹C` (n/2 × n/2, row-major closures).
    pub fn set_state_space(&mut self, minv_k: impl Fn(usize, usize) -> f64, minv_c: impl Fn(usize, usize) -> f64) {
        let n = self.dim() / 2;
        for i in 0..n {
            for j in 0..n {
                self.a[(i, j)] = 0.0;
                self.a[(i, n + j)] = if i == j { 1.0 } else { 0.0 };
                self.a[(n + i, j)] = -minv_k(i, j);
                self.a[(n + i, n + j)] = -minv_c(i, j);
            }
        }
    }

    /// Decomposes the matrix set before; eigenvalues and right eigenvectors are then read with
    /// [`Self::value`] and [`Self::vector`].
    pub fn solve(&mut self) -> Result<(), NoConvergence> {
        evd_real(
            self.a.as_ref(),
            self.re.as_mut(),
            self.im.as_mut(),
            None,
            Some(self.vectors.as_mut()),
            Par::Seq,
            MemStack::new(&mut self.mem),
            self.params,
        )
        .map_err(|_| NoConvergence)
    }

    /// Eigenvalue i.
    pub fn value(&self, i: usize) -> Complex<f64> {
        Complex::new(self.re[i], self.im[i])
    }

    /// Component `row` of the right eigenvector of eigenvalue i (complex pairs are stored
    /// as real and imaginary parts in consecutive columns, as LAPACK does: the first column
    /// of a pair is the real part of the first eigenvalue's eigenvector, the second its
    /// imaginary part; the second eigenvalue's eigenvector is the conjugate).
    pub fn vector(&self, i: usize, row: usize) -> Complex<f64> {
        if self.im[i] == 0.0 {
            return Complex::new(self.vectors[(row, i)], 0.0);
        }
        // Walk the packed layout from the left: a real value takes one column, a pair two.
        let mut start = 0;
        loop {
            let step = if self.im[start] == 0.0 { 1 } else { 2 };
            if start + step > i {
                break;
            }
            start += step;
        }
        if start == i {
            Complex::new(self.vectors[(row, i)], self.vectors[(row, i + 1)])
        } else {
            Complex::new(self.vectors[(row, i - 1)], -self.vectors[(row, i)])
        }
    }
}

/// One damped mode of an n-degree-of-freedom system.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DampedMode {
    /// Root μ of eq. 10.32: the one with Im μ > 0, or for an overdamped mode the slower of
    /// its two real roots [1/s].
    pub mu: Complex<f64>,
    /// Natural angular frequency ω = |μ| (for an overdamped mode √(μ_a μ_b)) [rad/s].
    pub omega: f64,
    /// Damping ratio ζ = −Re μ/|μ| (≥ 1 for an overdamped mode) [-].
    pub zeta: f64,
    /// Damped angular frequency ω_d = Im μ (0 when overdamped) [rad/s].
    pub omega_d: f64,
    /// Index of the eigenvalue in the workspace whose eigenvector describes the mode.
    pub index: usize,
}

impl DampedMode {
    /// Whether the mode is overdamped (two real roots).
    pub fn overdamped(&self) -> bool {
        self.omega_d == 0.0
    }

    /// Damped frequency f_d = ω_d/2π \[Hz\].
    pub fn f_d(&self) -> f64 {
        self.omega_d / std::f64::consts::TAU
    }
}

/// The modes of the decomposed state-space matrix, ordered by increasing ω, written into
/// `out` (length n/2). Returns the number of modes found (n/2 unless the spectrum has an
/// odd number of real roots, which no physical model here produces).
pub fn damped_modes(ws: &EigenWorkspace, out: &mut [DampedMode]) -> usize {
    let n = ws.dim();
    let mut count = 0;
    // Real roots are collected and paired by magnitude; at most n of them.
    let mut reals = [(0.0f64, 0usize); 32];
    let mut nreal = 0;
    for i in 0..n {
        let mu = ws.value(i);
        if mu.im > 0.0 {
            if count < out.len() {
                let omega = mu.norm();
                out[count] = DampedMode { mu, omega, zeta: -mu.re / omega, omega_d: mu.im, index: i };
                count += 1;
            }
        } else if mu.im == 0.0 && nreal < reals.len() {
            reals[nreal] = (mu.re, i);
            nreal += 1;
        }
    }
    let reals = &mut reals[..nreal];
    reals.sort_by(|a, b| a.0.abs().total_cmp(&b.0.abs()));
    for pair in reals.chunks_exact(2) {
        if count >= out.len() {
            break;
        }
        let (slow, fast) = (pair[0], pair[1]);
        let omega = (slow.0 * fast.0).abs().sqrt();
        let zeta = if omega > 0.0 { -(slow.0 + fast.0) / (2.0 * omega) } else { f64::INFINITY };
        out[count] = DampedMode { mu: Complex::new(slow.0, 0.0), omega, zeta, omega_d: 0.0, index: slow.1 };
        count += 1;
    }
    out[..count].sort_by(|a, b| a.omega.total_cmp(&b.omega));
    count
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// A single-DOF oscillator m ẍ + c ẋ + k x = 0 has μ = −ζω ± iω√(1−ζ²).
    #[test]
    fn one_dof_oscillator() {
        let (m, c, k) = (2.0, 0.8, 50.0);
        let mut ws = EigenWorkspace::new(2);
        ws.set_state_space(|_, _| k / m, |_, _| c / m);
        ws.solve().unwrap();
        let mut modes = [DampedMode { mu: Complex::new(0.0, 0.0), omega: 0.0, zeta: 0.0, omega_d: 0.0, index: 0 }];
        assert_eq!(damped_modes(&ws, &mut modes), 1);
        let omega = (k / m).sqrt();
        let zeta = c / (2.0 * (k * m).sqrt());
        assert_relative_eq!(modes[0].omega, omega, max_relative = 1e-13);
        assert_relative_eq!(modes[0].zeta, zeta, max_relative = 1e-13);
        assert_relative_eq!(modes[0].omega_d, omega * (1.0 - zeta * zeta).sqrt(), max_relative = 1e-13);
    }

    /// Overdamped: two real roots become one mode with ζ ≥ 1 and ω² = μ_a μ_b.
    #[test]
    fn overdamped_oscillator() {
        let (m, c, k) = (1.0, 10.0, 4.0);
        let mut ws = EigenWorkspace::new(2);
        ws.set_state_space(|_, _| k / m, |_, _| c / m);
        ws.solve().unwrap();
        let mut modes = [DampedMode { mu: Complex::new(0.0, 0.0), omega: 0.0, zeta: 0.0, omega_d: 0.0, index: 0 }];
        assert_eq!(damped_modes(&ws, &mut modes), 1);
        assert_relative_eq!(modes[0].omega, 2.0, max_relative = 1e-12);
        assert_relative_eq!(modes[0].zeta, 2.5, max_relative = 1e-12);
        assert!(modes[0].overdamped());
        // slower root of μ² + 10μ + 4 = 0
        assert_relative_eq!(modes[0].mu.re, -5.0 + 21f64.sqrt(), max_relative = 1e-12);
    }

    /// Eigenvectors satisfy A v = μ v, including for complex pairs.
    #[test]
    fn eigenvectors_satisfy_definition() {
        let mut ws = EigenWorkspace::new(4);
        let a = [[0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0], [-70.0, 70.0, -6.6, 6.6], [700.0, -6300.0, 66.0, -66.0]];
        for (i, row) in a.iter().enumerate() {
            for (j, &v) in row.iter().enumerate() {
                ws.set(i, j, v);
            }
        }
        ws.solve().unwrap();
        for e in 0..4 {
            let mu = ws.value(e);
            for (i, row) in a.iter().enumerate() {
                let av: Complex<f64> = row.iter().enumerate().map(|(j, &aij)| ws.vector(e, j) * aij).sum();
                let lhs = mu * ws.vector(e, i);
                assert!((av - lhs).norm() < 1e-9 * (1.0 + lhs.norm()), "eigenpair {e} row {i}");
            }
        }
    }
}
