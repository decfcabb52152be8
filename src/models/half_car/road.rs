//! The half car on a random road: one profile under both axles, the rear seeing it l/u later
//! (h2(t) = h1(t − l/u)), so each response's gain is H = H_1 + H_2 e^{−iΩl/u} and its PSD
//! |H|² S_h. The delay has no finite state space and the responses are not rational, so the
//! certified service integrates them adaptively, its first panels cut around the car's four
//! damped modes (the roots of 10.32 from the 8×8 state space). The gains at its nodes come
//! from the modes' partial fractions (`modal.rs`), prepared once from the same decomposition,
//! or from the direct solve where those cannot be trusted to a tenth of `rtol`
//! ([`MODAL_TOLERANCE`]).

use crate::models::TwoAxle;
use crate::models::half_car::{HalfCar, HalfCarFrf, PER_INPUT};
use crate::models::{ModelError, Solved};
use crate::numeric::eig::EigenWorkspace;
use crate::numeric::modal::ModalSum;
use crate::road::certified::{Poles, Request, RoadWorkspace, Spectrum};
use crate::road::{RoadPoint, RoadSetup};
use nalgebra::Complex;

/// How closely, relative to `rtol`, the modal sum must match the direct solve to be used.
/// Its deviation δ is added to the error estimates (2δ of each variance, at most a fifth of
/// `rtol`).
pub(crate) const MODAL_TOLERANCE: f64 = 0.1;

/// RMS values of the half car's responses.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HalfCarRms {
    /// Vertical acceleration at the seat [m/s²].
    pub seat_acc: f64,
    /// Wk-weighted seat acceleration [m/s²].
    pub seat_acc_wk: f64,
    /// Pitch acceleration [rad/s²].
    pub pitch_acc: f64,
    /// Dynamic tyre load, front and rear \[N\].
    pub tyre_load: [f64; 2],
    /// Suspension travel, front and rear \[m\].
    pub travel: [f64; 2],
    /// Estimated relative error of the least accurate of them.
    pub error: f64,
}

/// The half car as a [`Spectrum`] of [seat acceleration, the same Wk-weighted, pitch
/// acceleration, tyre load 1 and 2, travel 1 and 2].
struct HalfCarSpectrum {
    frf: HalfCarFrf,
    /// The rear input's delay l/u \[s\].
    tau: f64,
    poles: [Complex<f64>; 8],
    /// The gains as a sum over the modes, where it agrees with the direct solve.
    modal: Option<ModalSum<{ 2 * PER_INPUT }>>,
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
        let g = match &self.modal {
            Some(sum) => sum.eval(omega),
            None => self.frf.plane_gains(omega),
        };
        // H_1 + H_2 e^{−iΩτ} per output: seat, pitch, tyre loads, travels
        let shift = Complex::from_polar(1.0, -omega * self.tau);
        let h: [f64; PER_INPUT] = std::array::from_fn(|o| (g[o] + g[PER_INPUT + o] * shift).norm_sqr());
        let x2 = omega.powi(4);
        [h[0] * x2, h[0] * x2, h[1] * x2, h[2], h[3], h[4], h[5]]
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
        self.half_car_with(car, road, modes, eig, ws, true)
    }

    /// [`Self::half_car`], with the modal sum allowed (`modal`) or the direct solve at every
    /// node (the reference of the tests).
    pub(super) fn half_car_with(
        &self,
        car: &HalfCar,
        road: RoadPoint,
        modes: Solved,
        eig: &mut EigenWorkspace,
        ws: &mut RoadWorkspace,
        modal: bool,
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
        let frf = car.frf();
        let modal = if modal { frf.modal(eig, MODAL_TOLERANCE * self.rtol()) } else { None };
        let deviation = modal.map_or(0.0, |(_, d)| d);
        let spectrum = HalfCarSpectrum { frf, tau: car.l() / road.u, poles, modal: modal.map(|(sum, _)| sum) };
        let request = Request { wanted: [true; 7], weighted: [false, true, false, false, false, false, false] };
        let mut v = self.variances(&spectrum, road, request, ws)?;
        // |H|² off by at most 2δ relative where the gains are off by δ (none on the direct
        // solve, whose infinite variances keep their errors)
        if deviation > 0.0 {
            for (e, value) in v.error.iter_mut().zip(v.value) {
                *e += 2.0 * deviation * value.abs();
            }
        }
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
