//! Linear systems ẋ = A x + b v with a scalar white-noise input, in fixed storage, and their
//! stationary covariance: P solves A P + P Aᵀ + q b bᵀ = 0 for an input of intensity q
//! (E[v(t)v(t+τ)] = q δ(τ)), and an output c·x has variance c P cᵀ. A cascade of
//! second-order filter sections can be appended to an output, which keeps A block lower
//! triangular for [`LyapunovWorkspace`]; a weighting filter such as ISO 2631-1's is given
//! as its sections, never as an expanded transfer function (badly conditioned).

use super::lyapunov::{LyapunovWorkspace, Singular};
use nalgebra::Complex;

/// Largest state a model plus a weighting may have.
pub const MAX_STATES: usize = 16;

/// A second-order section (b2 s² + b1 s + b0)/(s² + a1 s + a0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Section {
    /// Numerator coefficients b0, b1, b2.
    pub b: [f64; 3],
    /// Denominator coefficients a0, a1 (monic).
    pub a: [f64; 2],
}

impl Section {
    /// Value at s.
    pub fn eval(&self, s: Complex<f64>) -> Complex<f64> {
        (s * s * self.b[2] + s * self.b[1] + self.b[0]) / (s * s + s * self.a[1] + self.a[0])
    }
}

/// A linear system ẋ = A x + b v with a scalar input, built in fixed storage.
#[derive(Clone, Debug)]
pub struct StateSpace {
    /// Number of states.
    pub n: usize,
    /// A, row-major with stride [`MAX_STATES`].
    pub a: [[f64; MAX_STATES]; MAX_STATES],
    /// Input vector.
    pub b: [f64; MAX_STATES],
    /// Sizes of the diagonal blocks (A is block lower triangular).
    pub blocks: [usize; 8],
    /// Number of blocks.
    pub nblocks: usize,
}

impl StateSpace {
    /// An empty system with one diagonal block of `n` states.
    pub fn new(n: usize) -> Self {
        let mut blocks = [0; 8];
        blocks[0] = n;
        Self { n, a: [[0.0; MAX_STATES]; MAX_STATES], b: [0.0; MAX_STATES], blocks, nblocks: 1 }
    }

    /// Appends the cascade of `sections` driven by the output row `input` (which must not
    /// depend on the input v), for a system written in the scaled time τ = ω₀t (s = ω₀σ;
    /// ω₀ = 1 for none): each section (b2 s² + b1 s + b0)/(s² + a1 s + a0) becomes, in σ,
    /// (b2 σ² + (b1/ω₀) σ + b0/ω₀²)/(σ² + (a1/ω₀) σ + a0/ω₀²). Returns the output row of the
    /// filtered signal.
    pub fn append_sections(&mut self, sections: &[Section], input: &[f64; MAX_STATES], w0: f64) -> [f64; MAX_STATES] {
        let mut signal = *input;
        for raw in sections {
            let sec = Section {
                b: [raw.b[0] / (w0 * w0), raw.b[1] / w0, raw.b[2]],
                a: [raw.a[0] / (w0 * w0), raw.a[1] / w0],
            };
            let (i1, i2) = (self.n, self.n + 1);
            // controllable canonical form: q̇1 = q2, q̇2 = −a0 q1 − a1 q2 + u
            self.a[i1][i2] = 1.0;
            self.a[i2][i1] = -sec.a[0];
            self.a[i2][i2] = -sec.a[1];
            for (j, s) in signal.iter().enumerate().take(self.n) {
                self.a[i2][j] += s;
            }
            let [b0, b1, b2] = sec.b;
            let mut out = [0.0; MAX_STATES];
            for (o, s) in out.iter_mut().zip(&signal) {
                *o = b2 * s;
            }
            out[i1] += b0 - b2 * sec.a[0];
            out[i2] += b1 - b2 * sec.a[1];
            signal = out;
            self.n += 2;
            self.blocks[self.nblocks] = 2;
            self.nblocks += 1;
        }
        signal
    }
}

/// Storage for the covariance of a [`StateSpace`], allocated once.
#[derive(Clone, Debug)]
pub struct CovarianceWorkspace {
    lyapunov: LyapunovWorkspace,
    a: Vec<f64>,
    q: Vec<f64>,
}

impl Default for CovarianceWorkspace {
    fn default() -> Self {
        Self {
            lyapunov: LyapunovWorkspace::new(MAX_STATES, 8),
            a: vec![0.0; MAX_STATES * MAX_STATES],
            q: vec![0.0; MAX_STATES * MAX_STATES],
        }
    }
}

impl CovarianceWorkspace {
    /// Solves for the covariance of `sys` driven by white noise of intensity `q`; then
    /// [`Self::variance`] reads output variances. `Singular` when the system is not
    /// asymptotically stable (its variance is infinite).
    pub fn solve(&mut self, sys: &StateSpace, q: f64) -> Result<(), Singular> {
        let n = sys.n;
        for i in 0..n {
            for j in 0..n {
                self.a[i * n + j] = sys.a[i][j];
                self.q[i * n + j] = q * sys.b[i] * sys.b[j];
            }
        }
        self.lyapunov.solve(&self.a[..n * n], &self.q[..n * n], &sys.blocks[..sys.nblocks])
    }

    /// Variance of the output row `c` (first n entries used).
    pub fn variance(&self, c: &[f64; MAX_STATES], n: usize) -> f64 {
        self.lyapunov.quadratic_form(&c[..n])
    }
}
