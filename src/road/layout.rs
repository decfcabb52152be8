//! Road statistics of a quarter car with a general suspension layout, and the best a layout
//! can do: the least RMS body acceleration (Wk-weighted) or tyre load over the values of its
//! elements, by a bounded Nelder–Mead minimisation (argmin) in the logarithms of the values.

use super::{QuarterCarRms, RoadPoint, RoadSetup, Target};
use crate::models::ModelError;
use crate::models::network::ELEMENTS;
use crate::models::quarter_car::LayoutCar;
use crate::numeric::eig::{DampedMode, EigenWorkspace};
use crate::road::exact::ExactWorkspace;
use argmin::core::{CostFunction, Error as ArgminError, Executor};
use argmin::solver::neldermead::NelderMead;
use nalgebra::Complex;
use std::cell::RefCell;
use std::f64::consts::PI;

/// How far the optimiser may move each element from its given value: a factor 30 either way.
const SEARCH: f64 = 3.401_197_381_662_155; // ln 30

impl RoadSetup {
    /// RMS responses of a car with a layout: exact (Lyapunov on the layout's realisation)
    /// where the road allows it, quadrature of its gains otherwise.
    pub fn layout_car(
        &self,
        car: &LayoutCar,
        road: RoadPoint,
        with_wk: bool,
        eig: &mut EigenWorkspace,
        ws: &mut ExactWorkspace,
    ) -> Result<QuarterCarRms, ModelError> {
        if self.method() == crate::study::Method::Exact && !self.exact_applies(road.w) {
            return Err(ModelError::Undefined("the exact path needs w = 2 over the full band"));
        }
        let mut modes = [placeholder(); 12];
        let n = car.damped_modes(eig, &mut modes)?;
        if modes[..n].iter().any(|m| m.zeta.is_nan() || m.zeta <= 1e-9) {
            return Err(ModelError::Undefined("the layout leaves a mode undamped: the variance is infinite"));
        }
        let [acc, wk, tyre, travel] = if self.exact_applies(road.w) {
            let v = car.variances(2.0 * PI * PI * road.b * road.u, with_wk, ws)?;
            [v.body_acc, v.body_acc_wk, v.tyre_load, v.travel]
        } else {
            let spectrum = car.spectrum();
            self.sampled_variances(|omega| spectrum.squared_gains(omega), road, with_wk)?
        };
        Ok(QuarterCarRms {
            body_acc: acc.sqrt(),
            body_acc_wk: wk.sqrt(),
            tyre_load: tyre.sqrt(),
            travel: travel.sqrt(),
        })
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
            ws: RefCell::new(ExactWorkspace::default()),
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

fn placeholder() -> DampedMode {
    DampedMode { mu: Complex::new(0.0, 0.0), omega: 0.0, zeta: 0.0, omega_d: 0.0, index: 0 }
}

/// The objective of [`RoadSetup::layout_optimum`].
struct Optimum<'a> {
    setup: &'a RoadSetup,
    car: &'a LayoutCar<'a>,
    road: RoadPoint,
    target: Target,
    free: &'a [usize],
    eig: RefCell<EigenWorkspace>,
    ws: RefCell<ExactWorkspace>,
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
