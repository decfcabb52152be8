//! The quarter car's exact full-band variances for white road velocity (w = 2): with ḣ white
//! of one-sided PSD (2πf)² S_h = 4π²Bu, i.e. E[ḣ(t)ḣ(t+τ)] = q δ(τ) with q = 2π²Bu, by the
//! closed form I₄ or by the covariance of the state space (with the ISO 2631-1 weighting's
//! cascade appended for the weighted acceleration).
//!
//! The states are x = (z − y, y − h, ż, ẏ), so that the road displacement never appears and
//! A is stable for any c > 0: ẋ1 = x3 − x4, ẋ2 = x4 − ḣ, and M (z̈, ÿ) = (−F, F − p x2) with
//! F = k x1 + c (x3 − x4) and M of 10.13.

use super::QuarterCar;
use crate::models::ModelError;
use crate::numeric::rational::i4;
use crate::numeric::state_space::{CovarianceWorkspace, MAX_STATES, StateSpace};
use crate::road::iso2631;

/// The covariance solve's failure, as a model error.
pub(crate) fn unstable(_: crate::numeric::lyapunov::Singular) -> ModelError {
    ModelError::Undefined("the car is not asymptotically stable: its variance is infinite")
}

/// Full-band variances of the quarter car's responses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuarterCarVariances {
    /// Body acceleration [m²/s⁴].
    pub body_acc: f64,
    /// Wk-weighted body acceleration [m²/s⁴] (NaN when not asked for).
    pub body_acc_wk: f64,
    /// Dynamic tyre load \[N²\].
    pub tyre_load: f64,
    /// Suspension travel \[m²\].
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
    ws: &mut CovarianceWorkspace,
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
    ws: &mut CovarianceWorkspace,
) -> Result<QuarterCarVariances, ModelError> {
    let (mut sys, [acc, tyre, travel]) = quarter_car_system(car)?;
    let wk_row = with_wk.then(|| iso2631::append_wk(&mut sys, &acc, 1.0));
    let q = 2.0 * std::f64::consts::PI.powi(2) * b * u;
    ws.solve(&sys, q).map_err(unstable)?;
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
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 64, rng_seed: proptest::test_runner::RngSeed::Fixed(12), ..ProptestConfig::default() })]

        /// Closed form (I₄) against the Lyapunov equation, with and without inerter.
        #[test]
        fn closed_form_equals_lyapunov(m_s in 300.0..2500.0f64, r in 0.03..0.3f64, k in 1e4..2e6f64, c in 0.2..4.0f64, b in 0.0..300.0f64, pk in 1.0..12.0f64) {
            let car = QuarterCar::new(m_s, r * m_s, k, 1.0, b, pk * k).unwrap();
            let car = car.with_c(c * car.c_opt());
            let closed = quarter_car_variances_closed(&car, 1e-6, 20.0).unwrap();
            let lyap = quarter_car_variances_lyapunov(&car, 1e-6, 20.0, false, &mut CovarianceWorkspace::default()).unwrap();
            for (a, b) in closed.iter().zip([lyap.body_acc, lyap.tyre_load, lyap.travel]) {
                prop_assert!((a / b - 1.0).abs() < 1e-9, "{a} vs {b}");
            }
        }
    }
}
