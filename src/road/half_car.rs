//! The half car on a random road: one profile under both axles, the rear seeing it l/u later
//! (h2(t) = h1(t − l/u)), so each response's gain is H = H_1 + H_2 e^{−iΩl/u} and its PSD
//! |H|² S_h. The delay has no finite state space, so the variances are always taken by
//! quadrature over the study's band (or the full band with power-law tails).

use super::{RoadPoint, RoadSetup};
use crate::models::ModelError;
use crate::models::TwoAxle;
use crate::models::half_car::HalfCar;
use crate::study::Method;
use std::f64::consts::TAU;

/// RMS values of the half car's responses.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HalfCarRms {
    /// Vertical acceleration at the seat [m/s²].
    pub seat_acc: f64,
    /// Wk-weighted seat acceleration [m/s²].
    pub seat_acc_wk: f64,
    /// Pitch acceleration [rad/s²].
    pub pitch_acc: f64,
    /// Dynamic tyre load, front and rear [N].
    pub tyre_load: [f64; 2],
    /// Suspension travel, front and rear [m].
    pub travel: [f64; 2],
}

/// Number of responses integrated.
const RESPONSES: usize = 7;

impl RoadSetup {
    /// RMS responses of a half car on the road of one point.
    pub fn half_car(&self, car: &HalfCar, road: RoadPoint) -> Result<HalfCarRms, ModelError> {
        if self.method() == Method::Exact {
            return Err(ModelError::Undefined("the exact path does not apply to the half car's wheelbase delay"));
        }
        if self.grid.full && !(road.w > 1.0 && road.w < 5.0) {
            return Err(ModelError::Undefined("the full-band integrals diverge unless 1 < w < 5"));
        }
        let frf = car.frf();
        let tau = car.l() / road.u;
        let scale = road.psd_scale();
        let g = &self.grid;
        let shape = self.shape_weights(road.w)?;
        let mut sums = [0.0; RESPONSES];
        let mut ends = [[0.0; RESPONSES]; 4];
        let n = g.len();
        for (i, &shape_i) in shape.iter().enumerate().take(n) {
            let omega = TAU * g.f[i];
            let h = frf.axle_inputs(omega).delayed(tau);
            let x2 = omega.powi(4);
            let seat = h.z_seat.norm_sqr() * x2;
            let values = [
                seat,
                seat * g.wk2[i],
                h.theta.norm_sqr() * x2,
                h.tyre_load[0].norm_sqr(),
                h.tyre_load[1].norm_sqr(),
                h.travel[0].norm_sqr(),
                h.travel[1].norm_sqr(),
            ];
            if values.iter().any(|v| !v.is_finite()) {
                return Err(ModelError::Undefined("an undamped resonance inside the band makes the variance infinite"));
            }
            for (s, v) in sums.iter_mut().zip(values) {
                *s += shape_i * v;
            }
            if g.full {
                let slot = match i {
                    0 | 1 => Some(i),
                    _ if i + 2 == n => Some(2),
                    _ if i + 1 == n => Some(3),
                    _ => None,
                };
                if let Some(k) = slot {
                    ends[k] = values.map(|v| v * g.f[i].powf(-road.w));
                }
            }
        }
        let mut variance = sums.map(|s| s * scale);
        if g.full {
            for (r, v) in variance.iter_mut().enumerate() {
                let tails = g
                    .tails([ends[0][r], ends[1][r], ends[2][r], ends[3][r]])
                    .ok_or(ModelError::Undefined("the full-band integral diverges for this w"))?;
                *v += tails * scale;
            }
        }
        let r = variance.map(f64::sqrt);
        Ok(HalfCarRms {
            seat_acc: r[0],
            seat_acc_wk: r[1],
            pitch_acc: r[2],
            tyre_load: [r[3], r[4]],
            travel: [r[5], r[6]],
        })
    }
}
