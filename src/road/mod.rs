//! Random road excitation and the statistics of the ride (section 10.5): the road PSD
//! S_g(s) = B s^−w (10.50) seen at speed u as S_h(f) = B u^(w−1) f^−w (10.47, 10.51), the
//! response PSDs |H(2πf)|² S_h (10.48, 10.49), and their integrals, the variances of body
//! acceleration (plain and ISO 2631-1 Wk-weighted), tyre load and travel.
//!
//! Two methods, cross-checked in the tests: quadrature over a band ([`quadrature`], with
//! everything frequency-dependent computed once per study in [`RoadSetup`]) and, for w = 2
//! over the full band, the exact value of a Lyapunov equation ([`exact`]).

pub mod exact;
mod half_car;
pub mod iso2631;
pub mod kernel;
pub mod layout;
pub mod quadrature;

use crate::models::ModelError;
use crate::models::quarter_car::QuarterCar;
use crate::numeric::minimize::minimize_log_scan;
use crate::study::{Band, Method, Road};
use exact::{ExactWorkspace, quarter_car_variances};
pub use half_car::HalfCarRms;
use quadrature::FrequencyGrid;
use std::f64::consts::TAU;

/// One-sided time-frequency PSD of the road profile at speed u, S_h(f) = B u^(w−1) f^−w
/// (10.51) [m²/Hz].
pub fn road_psd(b: f64, w: f64, u: f64, f: f64) -> f64 {
    RoadPoint { b, w, u }.psd_scale() * f.powf(-w)
}

/// Whether the waviness makes the road velocity white (w = 2), the case with an exact
/// full-band value.
pub fn is_white_velocity(w: f64) -> bool {
    (w - 2.0).abs() < 1e-12
}

/// The road of one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoadPoint {
    /// Roughness B of S_g = B s^−w.
    pub b: f64,
    /// Waviness w.
    pub w: f64,
    /// Speed u [m/s].
    pub u: f64,
}

impl RoadPoint {
    /// B u^(w−1), the factor of the time-frequency PSD S_h(f) = B u^(w−1) f^−w (10.51).
    pub fn psd_scale(&self) -> f64 {
        self.b * self.u.powf(self.w - 1.0)
    }
}

/// RMS values of the quarter car's responses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuarterCarRms {
    /// Body acceleration [m/s²].
    pub body_acc: f64,
    /// Wk-weighted body acceleration [m/s²] (NaN when not asked for).
    pub body_acc_wk: f64,
    /// Dynamic tyre load [N].
    pub tyre_load: f64,
    /// Suspension travel [m].
    pub travel: f64,
}

/// What an optimal damper minimises.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// RMS body acceleration.
    BodyAcc,
    /// Wk-weighted RMS body acceleration.
    BodyAccWk,
    /// RMS tyre load.
    TyreLoad,
}

/// The quadrature weights of one value of w, computed once per study.
#[derive(Clone, Debug)]
struct WeightsOfW {
    w: f64,
    /// q_i f_i^−w Ω_i⁴, for the quarter-car kernel.
    kernel: Vec<f64>,
    /// q_i f_i^−w, for the half car.
    shape: Vec<f64>,
    /// f_i^−w, for the integrands sampled directly (layouts, the stuck damper, full bands).
    f_w: Vec<f64>,
}

/// Everything about the road statistics that one study shares between its points.
#[derive(Clone, Debug)]
pub struct RoadSetup {
    /// Quadrature nodes and weights.
    pub grid: FrequencyGrid,
    /// Weights per distinct w of the study.
    weights: Vec<WeightsOfW>,
    band: Band,
    method: Method,
}

impl RoadSetup {
    /// The setup of a study's `[road]`, for the values `w_values` that w takes in it.
    pub fn new(road: &Road, w_values: &[f64]) -> Self {
        let (lo, hi, full) = match road.band {
            Band::Hz(lo, hi) => (lo, hi, false),
            Band::Full => (0.0, 0.0, true),
        };
        let points = if full { road.points.max(1024) } else { road.points };
        let grid = FrequencyGrid::new(lo, hi, points, full);
        let mut weights: Vec<WeightsOfW> = Vec::new();
        for &w in w_values {
            if !weights.iter().any(|e| e.w.to_bits() == w.to_bits()) {
                let f_w: Vec<f64> = grid.f.iter().map(|f| f.powf(-w)).collect();
                let shape = grid.q.iter().zip(&f_w).map(|(q, f_w)| q * f_w).collect();
                weights.push(WeightsOfW { w, kernel: grid.road_weights(w), shape, f_w });
            }
        }
        Self { grid, weights, band: road.band, method: road.method }
    }

    /// Whether a point with waviness w is evaluated exactly (Lyapunov).
    pub fn exact_applies(&self, w: f64) -> bool {
        self.band == Band::Full && is_white_velocity(w) && self.method != Method::Quadrature
    }

    fn weights(&self, w: f64) -> Result<&[f64], ModelError> {
        self.entry(w).map(|e| e.kernel.as_slice())
    }

    /// q_i f_i^−w: with them σ² = B u^(w−1) Σ shape_i |H_i|² over a band.
    pub(crate) fn shape_weights(&self, w: f64) -> Result<&[f64], ModelError> {
        self.entry(w).map(|e| e.shape.as_slice())
    }

    fn entry(&self, w: f64) -> Result<&WeightsOfW, ModelError> {
        self.weights
            .iter()
            .find(|e| e.w.to_bits() == w.to_bits())
            .ok_or(ModelError::Undefined("internal: no road weights for this w"))
    }

    /// The band, for the paths that need it.
    pub fn band(&self) -> Band {
        self.band
    }

    /// The method, for the paths that need it.
    pub fn method(&self) -> Method {
        self.method
    }

    /// RMS responses of a quarter car on the road of one point.
    pub fn quarter_car(
        &self,
        car: &QuarterCar,
        road: RoadPoint,
        with_wk: bool,
        ws: &mut ExactWorkspace,
    ) -> Result<QuarterCarRms, ModelError> {
        if self.method == Method::Exact && !self.exact_applies(road.w) {
            return Err(ModelError::Undefined("the exact path needs w = 2 over the full band"));
        }
        if self.band == Band::Full && !(road.w > 1.0 && road.w < 5.0) {
            return Err(ModelError::Undefined("the full-band integrals diverge unless 1 < w < 5"));
        }
        let variances = if self.exact_applies(road.w) {
            let v = quarter_car_variances(car, road.b, road.u, with_wk, ws)?;
            [v.body_acc, v.body_acc_wk, v.tyre_load, v.travel]
        } else {
            self.quarter_car_quadrature(car, road, with_wk)?
        };
        let [acc, wk, tyre, travel] = variances.map(f64::sqrt);
        Ok(QuarterCarRms { body_acc: acc, body_acc_wk: wk, tyre_load: tyre, travel })
    }

    fn quarter_car_quadrature(&self, car: &QuarterCar, road: RoadPoint, with_wk: bool) -> Result<[f64; 4], ModelError> {
        self.check_resonances(car)?;
        if car.stuck() || self.grid.full {
            // Rare paths (stuck damper, full band with tails): sample the integrands directly.
            return self.quarter_car_sampled(car, road, with_wk);
        }
        let scale = road.psd_scale();
        let s = kernel::sums(car, &self.grid.x, self.weights(road.w)?, &self.grid.wk2, with_wk);
        let p2 = car.p * car.p * scale;
        Ok([s.body_acc * p2, s.body_acc_wk * p2, s.tyre_load * p2, s.travel * p2 * car.m_s * car.m_s])
    }

    fn quarter_car_sampled(&self, car: &QuarterCar, road: RoadPoint, with_wk: bool) -> Result<[f64; 4], ModelError> {
        let p = car.p;
        self.sampled_variances(
            |omega| {
                let g = car.gains(omega);
                [g.body_acc.norm_sqr(), (g.tyre_load * p).norm_sqr(), g.travel.norm_sqr()]
            },
            road,
            with_wk,
        )
    }

    /// Variances of body acceleration (plain and, when `with_wk`, Wk-weighted), tyre load and
    /// travel by quadrature at the grid's nodes (tails added for a full band) of the squared
    /// gains `[|z̈/h|², |N/h|², |(z − y)/h|²]` at Ω: the general path, for the stuck damper,
    /// full bands and suspension layouts.
    pub(crate) fn sampled_variances(
        &self,
        squared_gains: impl Fn(f64) -> [f64; 3],
        road: RoadPoint,
        with_wk: bool,
    ) -> Result<[f64; 4], ModelError> {
        let g = &self.grid;
        // S_h(f_i) = B u^(w−1) f_i^−w (10.51) from the study's f_i^−w
        let (f_w, scale) = (&self.entry(road.w)?.f_w, road.psd_scale());
        // The gains and the road PSD once per node, for the four integrands together.
        let sums = g.integrate_many(|i| {
            let [acc, tyre, travel] = squared_gains(TAU * g.f[i]);
            let psd = scale * f_w[i];
            [acc * psd, acc * g.wk2[i] * psd, tyre * psd, travel * psd]
        });
        let mut out = [f64::NAN; 4];
        for (r, (slot, sum)) in out.iter_mut().zip(sums).enumerate() {
            if r == 1 && !with_wk {
                continue;
            }
            *slot = sum.ok_or(ModelError::Undefined("the full-band integral diverges for this w"))?;
        }
        Ok(out)
    }

    /// An undamped or stuck car has an infinite variance when a resonance lies in the band.
    fn check_resonances(&self, car: &QuarterCar) -> Result<(), ModelError> {
        let resonances = if car.stuck() {
            [car.stuck_omega(), f64::NAN]
        } else if car.c == 0.0 {
            car.undamped_omegas()
        } else {
            return Ok(());
        };
        let (lo, hi) = match self.band {
            Band::Hz(lo, hi) => (lo, hi),
            Band::Full => (0.0, f64::INFINITY),
        };
        if resonances.iter().any(|w| (lo..=hi).contains(&(w / TAU))) {
            return Err(ModelError::Undefined("an undamped resonance inside the band makes the variance infinite"));
        }
        Ok(())
    }

    /// The damping that minimises an RMS response of the car on this road (bounded 1-D
    /// minimisation over [c_opt/50, 50 c_opt] in ln c) [N s/m].
    pub fn quarter_car_optimal_damper(
        &self,
        car: &QuarterCar,
        road: RoadPoint,
        target: Target,
        ws: &mut ExactWorkspace,
    ) -> Result<f64, ModelError> {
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
            None => Ok(best.x),
        }
    }
}

#[cfg(test)]
mod tests;
