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
        self.append_wk_scaled(input, 1.0)
    }

    /// [`Self::append_wk`] for a system written in the scaled time τ = ω₀t (s = ω₀σ): each
    /// section (b2 s² + b1 s + b0)/(s² + a1 s + a0) becomes, in σ,
    /// (b2 σ² + (b1/ω₀) σ + b0/ω₀²)/(σ² + (a1/ω₀) σ + a0/ω₀²).
    pub fn append_wk_scaled(&mut self, input: &[f64; MAX_STATES], w0: f64) -> [f64; MAX_STATES] {
        let mut signal = *input;
        for raw in SECTIONS {
            let sec = super::iso2631::Section {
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

/// The integral I₄ = (1/2π) ∫ |B(iω)/A(iω)|² dω over the whole real line, for
/// B(s) = b3 s³ + b2 s² + b1 s + b0 and a stable A(s) = a4 s⁴ + … + a0 (coefficients
/// ascending): the n = 4 entry of the table of James, Nichols and Phillips (1947), *Theory
/// of Servomechanisms*, also in Newton, Gould and Kaiser (1957). `None` when A is not stable.
pub fn i4(b: [f64; 4], a: [f64; 5]) -> Option<f64> {
    let [b0, b1, b2, b3] = b;
    let [a0, a1, a2, a3, a4] = a;
    let hurwitz = a1 * a2 * a3 - a0 * a3 * a3 - a1 * a1 * a4;
    if !(a0 > 0.0 && a1 > 0.0 && a3 > 0.0 && a4 > 0.0 && hurwitz > 0.0) {
        return None;
    }
    let num = b3 * b3 * (a0 * a1 * a2 - a0 * a0 * a3)
        + (b2 * b2 - 2.0 * b1 * b3) * a0 * a1 * a4
        + (b1 * b1 - 2.0 * b0 * b2) * a0 * a3 * a4
        + b0 * b0 * (a2 * a3 * a4 - a1 * a4 * a4);
    Some(num / (2.0 * a0 * a4 * hurwitz))
}

/// [`i4`] prepared for one denominator A and several numerators, each result with an
/// estimate of its relative error: the rounding of the Hurwitz determinant and of the
/// numerator, 8ε times the ratio of the sum of their terms' moduli to their modulus (their
/// cancellation), plus the rounding of the quotient.
#[derive(Clone, Copy, Debug)]
pub struct I4 {
    a: [f64; 5],
    /// 2 a₀ a₄ H, H the Hurwitz determinant a₁a₂a₃ − a₀a₃² − a₁²a₄.
    denominator: f64,
    /// Cancellation ratio of H.
    kappa_h: f64,
    /// a₀a₁a₂ − a₀²a₃, a₀a₁a₄, a₀a₃a₄, a₂a₃a₄ − a₁a₄² and the moduli of their terms.
    m: [f64; 4],
    m_abs: [f64; 4],
}

impl I4 {
    /// The denominator A (ascending coefficients); `None` when it is not stable.
    pub fn new(a: [f64; 5]) -> Option<Self> {
        let [a0, a1, a2, a3, a4] = a;
        let h_terms = [a1 * a2 * a3, a0 * a3 * a3, a1 * a1 * a4];
        let hurwitz = h_terms[0] - h_terms[1] - h_terms[2];
        if !(a0 > 0.0 && a1 > 0.0 && a3 > 0.0 && a4 > 0.0 && hurwitz > 0.0) {
            return None;
        }
        let kappa_h = (h_terms[0] + h_terms[1] + h_terms[2]) / hurwitz;
        let (p, q) = (a0 * a1 * a2, a0 * a0 * a3);
        let (r, t) = (a2 * a3 * a4, a1 * a4 * a4);
        let m = [p - q, a0 * a1 * a4, a0 * a3 * a4, r - t];
        let m_abs = [p + q, m[1], m[2], r + t];
        Some(Self { a, denominator: 2.0 * a0 * a4 * hurwitz, kappa_h, m, m_abs })
    }

    /// I₄ of the numerator B (ascending coefficients) and its estimated relative error.
    pub fn of(&self, b: [f64; 4]) -> (f64, f64) {
        debug_assert!(self.a[4] > 0.0);
        let [b0, b1, b2, b3] = b;
        let c = [b3 * b3, b2 * b2 - 2.0 * b1 * b3, b1 * b1 - 2.0 * b0 * b2, b0 * b0];
        let c_abs = [b3 * b3, b2 * b2 + 2.0 * (b1 * b3).abs(), b1 * b1 + 2.0 * (b0 * b2).abs(), b0 * b0];
        let num = c[0] * self.m[0] + c[1] * self.m[1] + c[2] * self.m[2] + c[3] * self.m[3];
        let size: f64 = (0..4).map(|k| c_abs[k] * self.m_abs[k]).sum();
        let rel = 8.0 * f64::EPSILON * (self.kappa_h + size / num.abs() + 2.0);
        (num / self.denominator, if rel.is_finite() { rel } else { f64::INFINITY })
    }
}

/// The full-band variances of body acceleration, tyre load and travel in closed form: with
/// road velocity v as input, each response is B(s)/A(s) with A = det(s²M + sC + K) (10.32)
/// and, writing k_b(s) = k + cs + bs², B = p s k_b(s) (body acceleration),
/// B = p s (a4 s² + a3 s + kM) (tyre load, since A − p(m_s s² + k_b) = s²(a4 s² + a3 s + kM))
/// and B = −p m_s s (travel), so σ² = q I₄(B, A). Exact, and a few dozen flops: the Lyapunov
/// solve is its cross-check (and is still needed for the Wk weighting).
pub fn quarter_car_variances_closed(car: &QuarterCar, road_b: f64, u: f64) -> Result<[f64; 3], ModelError> {
    if car.c == 0.0 || car.stuck() {
        return Err(ModelError::Undefined(
            "an undamped resonance makes the full-band variance infinite (c = 0 or c = inf)",
        ));
    }
    let a = crate::models::quarter_car::characteristic_polynomial(car);
    let q = 2.0 * std::f64::consts::PI.powi(2) * road_b * u;
    let p = car.p;
    let unstable = || ModelError::Undefined("the car is not asymptotically stable: its variance is infinite");
    let acc = i4([0.0, p * car.k, p * car.c, p * car.b], a).ok_or_else(unstable)?;
    let tyre = i4([0.0, p * car.k * car.total_mass(), p * a[3], p * a[4]], a).ok_or_else(unstable)?;
    let travel = i4([0.0, -p * car.m_s, 0.0, 0.0], a).ok_or_else(unstable)?;
    Ok([q * acc, q * tyre, q * travel])
}

/// Exact full-band variances of the quarter car on a road with w = 2 and roughness `b` at
/// speed `u` (two-sided velocity intensity 2π²Bu). Without the Wk weighting the closed form
/// [`quarter_car_variances_closed`] is used; with it, the Lyapunov equation of the car and
/// the weighting's cascade.
pub fn quarter_car_variances(
    car: &QuarterCar,
    b: f64,
    u: f64,
    with_wk: bool,
    ws: &mut ExactWorkspace,
) -> Result<QuarterCarVariances, ModelError> {
    if !with_wk {
        let [body_acc, tyre_load, travel] = quarter_car_variances_closed(car, b, u)?;
        return Ok(QuarterCarVariances { body_acc, body_acc_wk: f64::NAN, tyre_load, travel });
    }
    quarter_car_variances_lyapunov(car, b, u, with_wk, ws)
}

/// [`quarter_car_variances`] by the Lyapunov equation alone (the reference path).
pub fn quarter_car_variances_lyapunov(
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

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    /// I₄ of a known case: 1/((s + 1)⁴) has (1/2π)∫ 1/(1 + ω²)⁴ dω = 5/32.
    #[test]
    fn i4_of_a_quadruple_pole() {
        assert_relative_eq!(
            i4([1.0, 0.0, 0.0, 0.0], [1.0, 4.0, 6.0, 4.0, 1.0]).unwrap(),
            5.0 / 32.0,
            max_relative = 1e-14
        );
        assert!(i4([1.0, 0.0, 0.0, 0.0], [1.0, -4.0, 6.0, 4.0, 1.0]).is_none());
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 64, rng_seed: proptest::test_runner::RngSeed::Fixed(12), ..ProptestConfig::default() })]

        /// Closed form (I₄) against the Lyapunov equation, with and without inerter.
        #[test]
        fn closed_form_equals_lyapunov(m_s in 300.0..2500.0f64, r in 0.03..0.3f64, k in 1e4..2e6f64, c in 0.2..4.0f64, b in 0.0..300.0f64, pk in 1.0..12.0f64) {
            let car = QuarterCar::new(m_s, r * m_s, k, 1.0, b, pk * k).unwrap();
            let car = car.with_c(c * car.c_opt());
            let closed = quarter_car_variances_closed(&car, 1e-6, 20.0).unwrap();
            let lyap = quarter_car_variances_lyapunov(&car, 1e-6, 20.0, false, &mut ExactWorkspace::default()).unwrap();
            for (a, b) in closed.iter().zip([lyap.body_acc, lyap.tyre_load, lyap.travel]) {
                prop_assert!((a / b - 1.0).abs() < 1e-9, "{a} vs {b}");
            }
        }
    }
}
