//! Road statistics of a quarter car with a general suspension layout, and the best a layout
//! can do: the least RMS body acceleration (Wk-weighted) or tyre load over the values of its
//! elements, each within a factor [`SEARCH`] of its given value, by the constrained search of
//! `[optimize]` ([`crate::numeric::constrained`], in the logarithms of the values) from the
//! box's centre, the centres of its faces and its corners.

use super::QuarterCarRms;
use crate::models::ModelError;
use crate::models::network::ELEMENTS;
use crate::models::quarter_car::{CharacteristicRoots, LayoutCar, LayoutSpectrum};
use crate::numeric::constrained::{self, Settings, Variable};
use crate::numeric::eig::EigenWorkspace;
use crate::numeric::poly::Poly;
use crate::numeric::rational::even_odd_product;
use crate::numeric::state_space::CovarianceWorkspace;
use crate::road::certified::{Poles, Request, RoadWorkspace, Spectrum};
use crate::road::{RoadPoint, RoadSetup, Target};
use nalgebra::Complex;
use std::f64::consts::PI;

/// How far the optimiser may move each element from its given value: a factor 30 either way.
pub const SEARCH: f64 = 30.0;

/// The starts of a layout optimum agree when their values are within this (relative) of the
/// least: the documented accuracy of `best_*`.
pub const AGREE: f64 = 1e-6;

/// Free elements up to which every corner of the box is a start (2^d of them); beyond, the
/// two corners with every element low or every element high.
pub const ALL_CORNERS: usize = 4;

/// The search from each start: COBYLA to a trust radius of 1e-7 of the box with 300
/// evaluations, then from its best design again up to 15 times until a restart converges or
/// no longer improves it (COBYLA's trust region only shrinks, so on the long, flat valleys of
/// the tyre load a restart, which widens it again, goes further than more evaluations).
pub const LAYOUT_SEARCH: Settings = Settings { starts: 0, max_evals: 300, xtol: 1e-7, ctol: 1e-6, restarts: 15 };

/// The least RMS response a layout reaches ([`RoadSetup::layout_optimum`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LayoutOptimum {
    /// The least value found [m/s² or N].
    pub value: f64,
    /// The element values where it is reached, indexed like [`ELEMENTS`] (the main spring
    /// `k` and the elements given as 0 at their given values).
    pub values: [f64; ELEMENTS.len()],
    /// Whether the start that found it converged.
    pub converged: bool,
    /// Whether every start ended within [`AGREE`] of it (otherwise a start ended at
    /// another local optimum, or stalled, and `value` may not be the least in the box).
    pub agree: bool,
    /// Evaluations over all starts.
    pub evaluations: u64,
}

/// The starts in the unit cube of `d` free elements: the centre (the given values), the
/// centre of each face, and the corners (all of them up to [`ALL_CORNERS`] elements).
pub fn box_starts(d: usize) -> Vec<Vec<f64>> {
    let mut out = vec![vec![0.5; d]];
    for i in 0..d {
        for side in [0.0, 1.0] {
            let mut t = vec![0.5; d];
            t[i] = side;
            out.push(t);
        }
    }
    if d <= ALL_CORNERS {
        for bits in 0..1usize << d {
            out.push((0..d).map(|i| if bits >> i & 1 == 1 { 1.0 } else { 0.0 }).collect());
        }
    } else {
        out.push(vec![0.0; d]);
        out.push(vec![1.0; d]);
    }
    out
}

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
        self.layout_car_with_roots(car, roots, road, with_wk, ws)
    }

    /// [`Self::layout_car`] from the car's characteristic roots, already computed.
    pub fn layout_car_with_roots(
        &self,
        car: &LayoutCar,
        roots: CharacteristicRoots,
        road: RoadPoint,
        with_wk: bool,
        ws: &mut RoadWorkspace,
    ) -> Result<QuarterCarRms, ModelError> {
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
    /// factor [`SEARCH`] of its given value (elements given as 0 stay 0): COBYLA from each
    /// of [`box_starts`], each evaluation certified to the study's rtol (an uncertified one
    /// counts as a failed evaluation).
    pub fn layout_optimum(
        &self,
        car: &LayoutCar,
        road: RoadPoint,
        target: Target,
    ) -> Result<LayoutOptimum, ModelError> {
        let free: Vec<usize> = car.network.elements().into_iter().filter(|&e| e != 0 && car.values[e] > 0.0).collect();
        let mut eig = EigenWorkspace::new(4);
        let mut ws = RoadWorkspace::default();
        let wk = target == Target::BodyAccWk;
        let mut rms = |values: &[f64; ELEMENTS.len()]| -> Result<f64, ModelError> {
            let car = LayoutCar { values: *values, ..car.clone() };
            let r = self.layout_car(&car, road, wk, &mut eig, &mut ws)?;
            let certified = !r.infinite() && r.error <= 0.5 * self.rtol();
            Ok(if !certified {
                f64::NAN
            } else if wk {
                r.body_acc_wk
            } else {
                r.tyre_load
            })
        };
        if free.is_empty() {
            let value = rms(&car.values)?;
            if !value.is_finite() {
                return Err(ModelError::Undefined("no certified variance at the given element values"));
            }
            return Ok(LayoutOptimum { value, values: car.values, converged: true, agree: true, evaluations: 1 });
        }
        let vars: Vec<Variable> =
            free.iter().map(|&e| Variable::new(car.values[e] / SEARCH, car.values[e] * SEARCH)).collect();
        let settings = LAYOUT_SEARCH;
        let mut problem = |x: &[f64], _: &mut [f64]| -> f64 {
            let mut values = car.values;
            for (&e, &x) in free.iter().zip(x) {
                values[e] = x;
            }
            rms(&values).unwrap_or(f64::NAN)
        };
        let mut ends = Vec::new();
        let mut evaluations = 0;
        for t in box_starts(free.len()) {
            let x0: Vec<f64> = t.iter().zip(&vars).map(|(&t, v)| v.at(t)).collect();
            let o = constrained::minimize(&mut problem, &vars, 0, &[&x0], &settings);
            evaluations += o.evaluations;
            ends.push(o);
        }
        let best = ends
            .iter()
            .filter(|o| o.feasible && o.value.is_finite())
            .min_by(|a, b| a.value.total_cmp(&b.value))
            .ok_or(ModelError::Undefined("no element values give a certified finite variance"))?;
        let agree = ends.iter().all(|o| o.value.is_finite() && o.value <= best.value + AGREE * best.value.abs());
        let mut values = car.values;
        for (&e, &x) in free.iter().zip(&best.x) {
            values[e] = x;
        }
        Ok(LayoutOptimum { value: best.value, values, converged: best.converged, agree, evaluations })
    }
}
