//! Exact full-band variances for white road velocity (w = 2): with ḣ white of one-sided PSD
//! (2πf)² S_h = 4π²Bu, i.e. E[ḣ(t)ḣ(t+τ)] = q δ(τ) with q = 2π²Bu, the stationary covariance
//! P of the model's states solves A P + P Aᵀ + q b bᵀ = 0, and an output c·x has variance
//! c P cᵀ. The ISO 2631-1 weighting is appended to the state as its cascade of second-order
//! sections, which keeps A block lower triangular for [`LyapunovWorkspace`].
//!
//! The quarter car's states are x = (z − y, y − h, ż, ẏ), so that the road displacement never
//! appears and A is stable for any c > 0: ẋ1 = x3 − x4, ẋ2 = x4 − ḣ, and
//! M (z̈, ÿ) = (−F, F − p x2) with F = k x1 + c (x3 − x4) and M of 10.13.

use super::iso2631::SECTIONS;
use crate::models::ModelError;
use crate::models::quarter_car::QuarterCar;
use crate::numeric::lyapunov::LyapunovWorkspace;

/// Largest state a model plus the weighting may have.
pub const MAX_STATES: usize = 16;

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

    /// Appends the ISO 2631-1 Wk cascade driven by the output row `input` (which must not
    /// depend on the input v), and returns the output row of the weighted signal.
    pub fn append_wk(&mut self, input: &[f64; MAX_STATES]) -> [f64; MAX_STATES] {
        let mut signal = *input;
        for sec in SECTIONS {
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

/// Storage for exact variance computations.
#[derive(Clone, Debug)]
pub struct ExactWorkspace {
    lyapunov: LyapunovWorkspace,
    a: Vec<f64>,
    q: Vec<f64>,
}

impl Default for ExactWorkspace {
    fn default() -> Self {
        Self {
            lyapunov: LyapunovWorkspace::new(MAX_STATES, 8),
            a: vec![0.0; MAX_STATES * MAX_STATES],
            q: vec![0.0; MAX_STATES * MAX_STATES],
        }
    }
}

impl ExactWorkspace {
    /// Solves for the covariance of `sys` driven by white noise of intensity `q`; then
    /// [`Self::variance`] reads output variances.
    pub fn solve(&mut self, sys: &StateSpace, q: f64) -> Result<(), ModelError> {
        let n = sys.n;
        for i in 0..n {
            for j in 0..n {
                self.a[i * n + j] = sys.a[i][j];
                self.q[i * n + j] = q * sys.b[i] * sys.b[j];
            }
        }
        self.lyapunov
            .solve(&self.a[..n * n], &self.q[..n * n], &sys.blocks[..sys.nblocks])
            .map_err(|_| ModelError::Undefined("the car is not asymptotically stable: its variance is infinite"))
    }

    /// Variance of the output row `c` (first n entries used).
    pub fn variance(&self, c: &[f64; MAX_STATES], n: usize) -> f64 {
        self.lyapunov.quadratic_form(&c[..n])
    }
}

/// Full-band variances of the quarter car's responses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuarterCarVariances {
    /// Body acceleration [m²/s⁴].
    pub body_acc: f64,
    /// Wk-weighted body acceleration [m²/s⁴] (NaN when not asked for).
    pub body_acc_wk: f64,
    /// Dynamic tyre load [N²].
    pub tyre_load: f64,
    /// Suspension travel [m²].
    pub travel: f64,
}

/// The quarter car's state space with road velocity as input, and its output rows
/// (body acceleration, tyre load, travel).
pub fn quarter_car_system(car: &QuarterCar) -> Result<(StateSpace, [[f64; MAX_STATES]; 3]), ModelError> {
    if car.c == 0.0 || car.stuck() {
        return Err(ModelError::Undefined(
            "an undamped resonance makes the full-band variance infinite (c = 0 or c = inf)",
        ));
    }
    let minv = car.mass_matrix().try_inverse().ok_or(ModelError::Numerical("singular mass matrix"))?;
    let mut sys = StateSpace::new(4);
    let (alpha_z, alpha_y) = (minv[(0, 1)] - minv[(0, 0)], minv[(1, 1)] - minv[(1, 0)]);
    sys.a[0][2] = 1.0;
    sys.a[0][3] = -1.0;
    sys.a[1][3] = 1.0;
    sys.b[1] = -1.0;
    for (row, alpha, minv_p) in [(2, alpha_z, minv[(0, 1)]), (3, alpha_y, minv[(1, 1)])] {
        sys.a[row][0] = alpha * car.k;
        sys.a[row][1] = -minv_p * car.p;
        sys.a[row][2] = alpha * car.c;
        sys.a[row][3] = -alpha * car.c;
    }
    let mut acc = [0.0; MAX_STATES];
    acc[..4].copy_from_slice(&sys.a[2][..4]);
    let mut tyre = [0.0; MAX_STATES];
    tyre[1] = -car.p;
    let mut travel = [0.0; MAX_STATES];
    travel[0] = 1.0;
    Ok((sys, [acc, tyre, travel]))
}

/// Exact full-band variances of the quarter car on a road with w = 2 and roughness `b` at
/// speed `u` (two-sided velocity intensity 2π²Bu). The Wk-weighted variance is computed only
/// when `with_wk`.
pub fn quarter_car_variances(
    car: &QuarterCar,
    b: f64,
    u: f64,
    with_wk: bool,
    ws: &mut ExactWorkspace,
) -> Result<QuarterCarVariances, ModelError> {
    let (mut sys, [acc, tyre, travel]) = quarter_car_system(car)?;
    let wk_row = with_wk.then(|| sys.append_wk(&acc));
    let q = 2.0 * std::f64::consts::PI.powi(2) * b * u;
    ws.solve(&sys, q)?;
    let n = sys.n;
    Ok(QuarterCarVariances {
        body_acc: ws.variance(&acc, n),
        body_acc_wk: wk_row.map_or(f64::NAN, |r| ws.variance(&r, n)),
        tyre_load: ws.variance(&tyre, n),
        travel: ws.variance(&travel, n),
    })
}
