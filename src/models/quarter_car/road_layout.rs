//! Road statistics of a quarter car with a general suspension layout, and the best a layout
//! can do: the least RMS body acceleration (Wk-weighted) or tyre load over the values of its
//! elements, by a bounded Nelder–Mead minimisation (argmin) in the logarithms of the values.

use super::QuarterCarRms;
use crate::models::ModelError;
use crate::models::network::ELEMENTS;
use crate::models::quarter_car::{CharacteristicRoots, LayoutCar, LayoutSpectrum};
use crate::numeric::eig::EigenWorkspace;
use crate::numeric::poly::Poly;
use crate::numeric::rational::even_odd_product;
use crate::numeric::state_space::CovarianceWorkspace;
use crate::road::certified::{Poles, Request, RoadWorkspace, Spectrum};
use crate::road::{RoadPoint, RoadSetup, Target};
use argmin::core::{CostFunction, Error as ArgminError, Executor};
use argmin::solver::neldermead::NelderMead;
use nalgebra::Complex;
use std::cell::RefCell;
use std::f64::consts::PI;

/// How far the optimiser may move each element from its given value: a factor 30 either way.
const SEARCH: f64 = 3.401_197_381_662_155; // ln 30

/// A layout car as a [`Spectrum`] of [body acceleration, the same Wk-weighted, tyre load,
/// travel]: rational, with the poles of its realisation.
struct LayoutCarSpectrum<'a> {
    car: &'a LayoutCar<'a>,
    roots: CharacteristicRoots,
    /// Numerators of the responses to road velocity (body acceleration, tyre load, travel),
    /// split into their even and odd parts N(s) = E(s²) + s O(s²).
    numerators: [(Poly, Poly); 3],
    squared: LayoutSpectrum,
}

impl Spectrum<4> for LayoutCarSpectrum<'_> {
    fn poles(&self, out: &mut Poles) -> Result<(), ModelError> {
        out.reset(self.roots.lead);
        for k in 0..self.roots.n {
            out.push(self.roots.roots[k], self.roots.accuracy[k]);
        }
        Ok(())
    }

    fn rational(&self) -> bool {
        true
    }

    fn velocity_products(&self, s: Complex<f64>) -> Option<[Complex<f64>; 4]> {
        let x = s * s;
        let [acc, tyre, travel] = self.numerators.each_ref().map(|(e, o)| even_odd_product(e.coeffs(), o.coeffs(), x));
        Some([acc, acc, tyre, travel])
    }

    fn squared_gains(&self, omega: f64) -> [f64; 4] {
        let [acc, tyre, travel] = self.squared.squared_gains(omega);
        [acc, acc, tyre, travel]
    }

    fn full_band_exact(&self, wanted: [bool; 4], ws: &mut CovarianceWorkspace) -> Option<([f64; 4], [f64; 4])> {
        // per unit B u: the two-sided velocity intensity q = 2π²
        let v = self.car.variances(2.0 * PI * PI, wanted[1], ws).ok()?;
        let roots = &self.roots.roots[..self.roots.n];
        let zeta = roots.iter().map(|p| -p.re / p.norm()).fold(1.0, f64::min);
        let rel = 64.0 * (self.roots.n + 8) as f64 * f64::EPSILON / zeta.max(f64::MIN_POSITIVE);
        Some(([v.body_acc, v.body_acc_wk, v.tyre_load, v.travel], [rel; 4]))
    }
}

/// The even and odd parts of a polynomial in s, each as a polynomial in x = s²:
/// a(s) = E(s²) + s O(s²).
fn even_odd(a: &Poly) -> (Poly, Poly) {
    let c = a.coeffs();
    let part = |first: usize| {
        let mut out = [0.0; crate::numeric::poly::POLY_CAP / 2 + 1];
        let mut len = 0;
        for (k, v) in c.iter().skip(first).step_by(2).enumerate() {
            out[k] = *v;
            len = k + 1;
        }
        Poly::new(&out[..len.max(1)])
    };
    (part(0), part(1))
}

impl RoadSetup {
    /// RMS responses of a car with a layout, each certified to the study's `rtol`: exact
    /// for w = 2 (partial fractions of its rational responses over a band, the Lyapunov
    /// equation of its realisation over the full band), adaptive quadrature otherwise.
    pub fn layout_car(
        &self,
        car: &LayoutCar,
        road: RoadPoint,
        with_wk: bool,
        eig: &mut EigenWorkspace,
        ws: &mut RoadWorkspace,
    ) -> Result<QuarterCarRms, ModelError> {
        let roots = car.characteristic_roots(eig)?;
        let (_, numerators) = car.polynomials();
        let numerators = numerators.each_ref().map(even_odd);
        let spectrum = LayoutCarSpectrum { car, roots, numerators, squared: car.spectrum() };
        let request = Request { wanted: [true, with_wk, true, true], weighted: [false, true, false, false] };
        let v = self.variances(&spectrum, road, request, ws)?;
        let [body_acc, body_acc_wk, tyre_load, travel] = v.rms();
        Ok(QuarterCarRms { body_acc, body_acc_wk, tyre_load, travel, error: v.rms_error() })
    }

    /// The least RMS response (`Target::BodyAccWk` or `Target::TyreLoad`) a layout reaches
    /// by changing the values of its elements other than the main spring k, each within a
    /// factor 30 of its given value (elements given as 0 stay 0).
    pub fn layout_optimum(&self, car: &LayoutCar, road: RoadPoint, target: Target) -> Result<f64, ModelError> {
        let free: Vec<usize> = car.network.elements().into_iter().filter(|&e| e != 0 && car.values[e] > 0.0).collect();
        let problem = Optimum {
            setup: self,
            car,
            road,
            target,
            free: &free,
            eig: RefCell::new(EigenWorkspace::new(4)),
            ws: RefCell::new(RoadWorkspace::default()),
        };
        if free.is_empty() {
            return problem.rms(&car.values);
        }
        let start = vec![0.0; free.len()];
        let mut simplex = vec![start.clone()];
        for i in 0..free.len() {
            let mut v = start.clone();
            v[i] = 0.7;
            simplex.push(v);
        }
        let solver =
            NelderMead::new(simplex).with_sd_tolerance(1e-7).map_err(|_| ModelError::Numerical("optimiser setup"))?;
        let result = Executor::new(problem, solver)
            .configure(|s| s.max_iters(120 * free.len() as u64))
            .run()
            .map_err(|_| ModelError::Numerical("optimiser failed"))?;
        let best = result.state().get_best_cost();
        if best.is_finite() { Ok(best) } else { Err(ModelError::Undefined("no element values give a finite variance")) }
    }
}

/// The objective of [`RoadSetup::layout_optimum`].
struct Optimum<'a> {
    setup: &'a RoadSetup,
    car: &'a LayoutCar<'a>,
    road: RoadPoint,
    target: Target,
    free: &'a [usize],
    eig: RefCell<EigenWorkspace>,
    ws: RefCell<RoadWorkspace>,
}

impl Optimum<'_> {
    fn rms(&self, values: &[f64; ELEMENTS.len()]) -> Result<f64, ModelError> {
        let car = LayoutCar { values: *values, ..self.car.clone() };
        let wk = self.target == Target::BodyAccWk;
        let r = self.setup.layout_car(&car, self.road, wk, &mut self.eig.borrow_mut(), &mut self.ws.borrow_mut())?;
        Ok(if wk { r.body_acc_wk } else { r.tyre_load })
    }
}

impl CostFunction for Optimum<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, t: &Vec<f64>) -> Result<f64, ArgminError> {
        let mut values = self.car.values;
        let mut excess = 0.0;
        for (&e, &ti) in self.free.iter().zip(t) {
            let clamped = ti.clamp(-SEARCH, SEARCH);
            excess += (ti - clamped).powi(2);
            values[e] = self.car.values[e] * clamped.exp();
        }
        let rms = self.rms(&values).unwrap_or(f64::INFINITY);
        // outside the box: the value at the nearest point of the box, made worse
        Ok(rms * (1.0 + excess))
    }
}
