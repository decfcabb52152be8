//! The half car on a random road: one profile under both axles, the rear seeing it l/u later
//! (h2(t) = h1(t − l/u)), so each response's gain is H = H_1 + H_2 e^{−iΩl/u} and its PSD
//! |H|² S_h. The delay has no finite state space and the responses are not rational, so the
//! certified service integrates them adaptively, its first panels cut around the car's four
//! damped modes (the roots of 10.32 from the 8×8 state space).

use crate::models::TwoAxle;
use crate::models::half_car::{HalfCar, HalfCarFrf};
use crate::models::{ModelError, Solved};
use crate::numeric::eig::EigenWorkspace;
use crate::road::certified::{Poles, Request, RoadWorkspace, Spectrum};
use crate::road::{RoadPoint, RoadSetup};
use nalgebra::Complex;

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
    /// Estimated relative error of the least accurate of them.
    pub error: f64,
}

/// The half car as a [`Spectrum`] of [seat acceleration, the same Wk-weighted, pitch
/// acceleration, tyre load 1 and 2, travel 1 and 2].
struct HalfCarSpectrum {
    frf: HalfCarFrf,
    /// The rear input's delay l/u [s].
    tau: f64,
    poles: [Complex<f64>; 8],
}

impl Spectrum<7> for HalfCarSpectrum {
    fn poles(&self, out: &mut Poles) -> Result<(), ModelError> {
        out.reset(1.0);
        for p in self.poles {
            out.push(p, 0.0);
        }
        Ok(())
    }

    fn rational(&self) -> bool {
        false
    }

    fn velocity_products(&self, _s: Complex<f64>) -> Option<[Complex<f64>; 7]> {
        None
    }

    fn delay(&self) -> f64 {
        self.tau
    }

    fn squared_gains(&self, omega: f64) -> [f64; 7] {
        let h = self.frf.axle_inputs(omega).delayed(self.tau);
        let x2 = omega.powi(4);
        let seat = h.z_seat.norm_sqr() * x2;
        [
            seat,
            seat,
            h.theta.norm_sqr() * x2,
            h.tyre_load[0].norm_sqr(),
            h.tyre_load[1].norm_sqr(),
            h.travel[0].norm_sqr(),
            h.travel[1].norm_sqr(),
        ]
    }
}

impl RoadSetup {
    /// RMS responses of a half car on the road of one point, each certified to the study's
    /// `rtol` by adaptive quadrature around its modes.
    pub fn half_car(
        &self,
        car: &HalfCar,
        road: RoadPoint,
        modes: Solved,
        eig: &mut EigenWorkspace,
        ws: &mut RoadWorkspace,
    ) -> Result<HalfCarRms, ModelError> {
        if modes == Solved::No {
            car.damped_modes(eig)?;
        }
        let mut poles = [Complex::new(0.0, 0.0); 8];
        for (i, p) in poles.iter_mut().enumerate() {
            *p = eig.value(i);
            // an undamped mode (c = 0) sits on the imaginary axis
            if -p.re <= 1e-12 * p.norm() {
                p.re = 0.0;
            }
        }
        let spectrum = HalfCarSpectrum { frf: car.frf(), tau: car.l() / road.u, poles };
        let request = Request { wanted: [true; 7], weighted: [false, true, false, false, false, false, false] };
        let v = self.variances(&spectrum, road, request, ws)?;
        let r = v.rms();
        Ok(HalfCarRms {
            seat_acc: r[0],
            seat_acc_wk: r[1],
            pitch_acc: r[2],
            tyre_load: [r[3], r[4]],
            travel: [r[5], r[6]],
            error: v.rms_error(),
        })
    }
}
