//! The quarter car on a random road: its responses to road velocity are rational,
//! H = B(s)/A(s) with A = det(s²M + sC + K) (10.32) and, writing k_b(s) = k + cs + bs²,
//! B = p s k_b(s) (body acceleration), p s (a₄s² + a₃s + kM) (tyre load, M = m_s + m_n) and
//! −p m_s s (travel); so for w = 2 every variance is exact (the closed form I₄ or the
//! Lyapunov equation over the full band, partial fractions over a band). The poles are the
//! roots of A from the fast quartic solver, with faer's eigenvalues of the state space where
//! the solver's bound is not good enough.

use super::exact::quarter_car_variances_lyapunov;
use super::kernel;
use crate::models::ModelError;
use crate::models::quarter_car::{QuarterCar, characteristic_polynomial};
use crate::numeric::minimize::minimize_log_scan;
use crate::numeric::rational::I4;
use crate::numeric::roots;
use crate::numeric::state_space::CovarianceWorkspace;
use crate::road::certified::{GridWeights, Poles, Request, RoadWorkspace, Spectrum};
use crate::road::quadrature::FrequencyGrid;
use crate::road::{RoadPoint, RoadSetup, Target};
use nalgebra::Complex;

type C = Complex<f64>;

/// Bound on the roots' relative error below which the quartic solver's roots are used.
const ROOTS_GOOD: f64 = 1e-10;

/// RMS values of the quarter car's responses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuarterCarRms {
    /// Body acceleration [m/s²].
    pub body_acc: f64,
    /// Wk-weighted body acceleration [m/s²] (NaN when not asked for).
    pub body_acc_wk: f64,
    /// Dynamic tyre load \[N\].
    pub tyre_load: f64,
    /// Suspension travel \[m\].
    pub travel: f64,
    /// Estimated relative error of the least accurate of them (+∞ ones aside).
    pub error: f64,
}

impl QuarterCarRms {
    /// Whether a response is infinite (an undamped resonance in the band).
    pub fn infinite(&self) -> bool {
        [self.body_acc, self.body_acc_wk, self.tyre_load, self.travel].contains(&f64::INFINITY)
    }
}

/// The quarter car as a [`Spectrum`] of [body acceleration, the same Wk-weighted, tyre load,
/// travel].
struct QuarterCarSpectrum<'a> {
    car: &'a QuarterCar,
    a: [f64; 5],
}

impl Spectrum<4> for QuarterCarSpectrum<'_> {
    fn poles(&self, out: &mut Poles) -> Result<(), ModelError> {
        let car = self.car;
        if car.stuck() {
            // one mass on the tyre (10.41): ±iω_c
            out.reset(1.0);
            let wc = car.stuck_omega();
            out.push(C::new(0.0, wc), 0.0);
            out.push(C::new(0.0, -wc), 0.0);
            return Ok(());
        }
        if car.c == 0.0 {
            out.reset(1.0);
            for w in car.undamped_omegas() {
                out.push(C::new(0.0, w), 0.0);
                out.push(C::new(0.0, -w), 0.0);
            }
            return Ok(());
        }
        out.reset(self.a[4]);
        match roots::quartic(self.a).filter(|r| r.worst() <= ROOTS_GOOD) {
            Some(r) => {
                for (p, acc) in r.roots.iter().zip(r.accuracy) {
                    out.push(*p, acc.max(4.0 * f64::EPSILON));
                }
            }
            None => self.eigen_poles(out)?,
        }
        Ok(())
    }

    fn rational(&self) -> bool {
        self.car.c > 0.0 && !self.car.stuck()
    }

    fn velocity_products(&self, s: C) -> Option<[C; 4]> {
        if !self.rational() {
            return None;
        }
        // N = E(x) + s O(x), x = s²: body acceleration p s (k + cs + bs²) has E = pc x and
        // O = p(k + b x), tyre load p s (a₄s² + a₃s + kM) has E = p a₃ x and O = p(kM + a₄x),
        // travel −p m_s s has E = 0 and O = −p m_s; N(s)N(−s) = E² − x O²
        let car = self.car;
        let (p, x) = (car.p, s * s);
        let product = |e: C, o: C| e * e - x * o * o;
        let acc = product(x * (p * car.c), (x * car.b + car.k) * p);
        let tyre = product(x * (p * self.a[3]), (x * self.a[4] + car.k * car.total_mass()) * p);
        let travel = -x * (p * car.m_s).powi(2);
        Some([acc, acc, tyre, travel])
    }

    fn squared_gains(&self, omega: f64) -> [f64; 4] {
        let car = self.car;
        if self.rational() {
            let g = car.squared_gains(omega * omega);
            return [g.body_acc, g.body_acc, g.tyre_load, g.travel];
        }
        let g = car.gains(omega);
        let acc = g.body_acc.norm_sqr();
        [acc, acc, (g.tyre_load * car.p).norm_sqr(), g.travel.norm_sqr()]
    }

    fn full_band_exact(&self, wanted: [bool; 4], ws: &mut CovarianceWorkspace) -> Option<([f64; 4], [f64; 4])> {
        if !self.rational() {
            return None;
        }
        // per unit B u: the two-sided velocity intensity q = 2π²
        let q = 2.0 * std::f64::consts::PI.powi(2);
        let (car, a) = (self.car, self.a);
        let p = car.p;
        let i4 = I4::new(a)?;
        let acc = i4.of([0.0, p * car.k, p * car.c, p * car.b]);
        let tyre = i4.of([0.0, p * car.k * car.total_mass(), p * a[3], p * a[4]]);
        let travel = i4.of([0.0, -p * car.m_s, 0.0, 0.0]);
        let mut value = [q * acc.0, f64::NAN, q * tyre.0, q * travel.0];
        let mut error = [acc.1, f64::INFINITY, tyre.1, travel.1];
        if wanted[1] {
            // the Lyapunov solve's accuracy falls with the lightest damping of the car
            let roots = roots::quartic(a)?;
            let zeta = roots.roots.iter().map(|p| -p.re / p.norm()).fold(1.0, f64::min);
            if let Ok(v) = quarter_car_variances_lyapunov(car, 1.0, 1.0, true, ws) {
                value[1] = v.body_acc_wk;
                error[1] = 64.0 * 12.0 * f64::EPSILON / zeta.max(f64::MIN_POSITIVE);
            }
        }
        Some((value, error))
    }

    fn grid_sums(&self, grid: &FrequencyGrid, w: &GridWeights, weighted: [bool; 4]) -> Option<([f64; 4], [f64; 4])> {
        if !self.rational() || grid.full {
            return None;
        }
        let car = self.car;
        let with_wk = weighted[1];
        let fine = kernel::sums(car, &grid.x, &w.kernel, &grid.wk2, with_wk);
        let coarse = kernel::sums(car, &grid.x_coarse, &w.kernel_coarse, &grid.wk2_coarse, with_wk);
        let p2 = car.p * car.p;
        let m2 = car.m_s * car.m_s;
        let scale = |s: kernel::Sums| [s.body_acc * p2, s.body_acc_wk * p2, s.tyre_load * p2, s.travel * p2 * m2];
        Some((scale(fine), scale(coarse)))
    }
}

impl QuarterCarSpectrum<'_> {
    /// The poles from faer's eigenvalues of the 4×4 state space, with their bounds.
    fn eigen_poles(&self, out: &mut Poles) -> Result<(), ModelError> {
        let car = self.car;
        let minv = car.mass_matrix().try_inverse().ok_or(ModelError::Numerical("singular mass matrix"))?;
        let (mk, mc) = (minv * car.stiffness_matrix(), minv * car.damping_matrix());
        let mut ws = QuarterCar::eigen_workspace();
        ws.set_state_space(|i, j| mk[(i, j)], |i, j| mc[(i, j)]);
        ws.solve().map_err(|_| ModelError::Numerical("eigensolver did not converge"))?;
        for i in 0..4 {
            let p = ws.value(i);
            out.push(p, roots::bound(&self.a, p).max(4.0 * f64::EPSILON));
        }
        Ok(())
    }
}

impl RoadSetup {
    /// RMS responses of a quarter car on the road of one point, each certified to the
    /// study's `rtol` (see [`crate::road::certified`]).
    pub fn quarter_car(
        &self,
        car: &QuarterCar,
        road: RoadPoint,
        with_wk: bool,
        ws: &mut RoadWorkspace,
    ) -> Result<QuarterCarRms, ModelError> {
        let spectrum = QuarterCarSpectrum { car, a: characteristic_polynomial(car) };
        let request = Request { wanted: [true, with_wk, true, true], weighted: [false, true, false, false] };
        let v = self.variances(&spectrum, road, request, ws)?;
        let [body_acc, body_acc_wk, tyre_load, travel] = v.rms();
        Ok(QuarterCarRms { body_acc, body_acc_wk, tyre_load, travel, error: v.rms_error() })
    }

    /// The damping that minimises an RMS response of the car on this road (bounded 1-D
    /// minimisation over [c_opt/50, 50 c_opt] in ln c) [N s/m].
    pub fn quarter_car_optimal_damper(
        &self,
        car: &QuarterCar,
        road: RoadPoint,
        target: Target,
        ws: &mut RoadWorkspace,
    ) -> Result<crate::numeric::minimize::Minimum, ModelError> {
        let c_opt = car.c_opt();
        let with_wk = target == Target::BodyAccWk;
        let mut failure = None;
        let best = minimize_log_scan(
            |c| match self.quarter_car(&car.with_c(c), road, with_wk, ws) {
                Ok(r) => match target {
                    Target::BodyAcc => r.body_acc,
                    Target::BodyAccWk => r.body_acc_wk,
                    Target::TyreLoad => r.tyre_load,
                },
                Err(e) => {
                    failure = Some(e);
                    f64::INFINITY
                }
            },
            c_opt / 50.0,
            c_opt * 50.0,
            33,
            1e-9,
        );
        match failure {
            Some(e) => Err(e),
            None => Ok(best),
        }
    }
}
