//! The half car as a [`crate::models::PointModel`] ([`Adapter`]): damped modes, and on a road the RMS responses with the
//! wheelbase delay and the frequency-response rows.

use super::spec::{In, Out, ROAD};

use crate::models::TwoAxle;
use crate::models::Values;
use crate::models::adapter::{Adapter, Car, Setup, damped_modes};
use crate::models::half_car::{Axle, HalfCar};
use crate::models::{G, ModelConfig, ModelError, ModelSpec, note_accuracy};
use crate::numeric::eig::EigenWorkspace;
use crate::road::RoadWorkspace;
use crate::road::iso2631::comfort_label;
use crate::table::{Outputs, Status};
use nalgebra::Complex;
use std::borrow::Cow;

/// The damped frequencies and damping ratios of the four modes.
const F_D: [Out; 4] = [Out::f_d1, Out::f_d2, Out::f_d3, Out::f_d4];
const ZETA: [Out; 4] = [Out::zeta_1, Out::zeta_2, Out::zeta_3, Out::zeta_4];
/// The road statistics, written together.
const RMS: [Out; 9] = [
    Out::rms_seat_acc,
    Out::rms_seat_acc_wk,
    Out::rms_pitch_acc,
    Out::rms_tyre_load_1,
    Out::rms_tyre_load_2,
    Out::rms_travel_1,
    Out::rms_travel_2,
    Out::dlc_1,
    Out::dlc_2,
];

/// The half car of one study: the adapter's skeleton ([`Adapter`]) over [`Half`].
pub type HalfCarPoints = Adapter<Half>;

/// What the half car's adapter does of its own.
pub struct Half;

/// Builds the car of a resolved point.
pub(super) fn car(v: &Values) -> Result<HalfCar, ModelError> {
    let front = Axle { m_n: v[In::m_n1], k: v[In::k1], c: v[In::c1], b: v[In::b1], p: v[In::p1] };
    let rear = Axle { m_n: v[In::m_n2], k: v[In::k2], c: v[In::c2], b: v[In::b2], p: v[In::p2] };
    HalfCar::new(v[In::m_s], v[In::J_y], v[In::a1], v[In::a2], front, rear, v[In::x_seat])
}

/// Per-thread storage.
pub struct Workspace {
    eig: EigenWorkspace,
    road: RoadWorkspace,
}

impl Car for Half {
    const SPEC: &'static ModelSpec = &super::SPEC;
    type Built<'a> = HalfCar;
    type Workspace = Workspace;
    /// Seat and pitch accelerations, tyre loads and travels (front, rear).
    type Gains = [Complex<f64>; 6];

    fn new(_config: &ModelConfig) -> Self {
        Half
    }

    fn build(&self, v: &Values) -> Result<HalfCar, ModelError> {
        car(v)
    }

    fn workspace(&self) -> Workspace {
        Workspace { eig: HalfCar::eigen_workspace(), road: RoadWorkspace::default() }
    }

    fn outputs(&self, setup: &Setup, car: &HalfCar, v: &Values, ws: &mut Workspace, out: &mut Outputs) -> Status {
        let mut status: Status = Ok(());
        let solved = damped_modes(setup.want, [&F_D, &ZETA], || car.damped_modes(&mut ws.eig), out, &mut status);
        if let Some(road) = &setup.road
            && (setup.want.any(&RMS) || setup.want.any(&[Out::comfort, Out::rms_error]))
        {
            match road.half_car(car, ROAD.point(v), solved, &mut ws.eig, &mut ws.road) {
                Ok(r) => {
                    let l = car.l();
                    let static_load = [(car.m_s * car.a2 / l + car.m_n1) * G, (car.m_s * car.a1 / l + car.m_n2) * G];
                    let values = [
                        r.seat_acc,
                        r.seat_acc_wk,
                        r.pitch_acc,
                        r.tyre_load[0],
                        r.tyre_load[1],
                        r.travel[0],
                        r.travel[1],
                        r.tyre_load[0] / static_load[0],
                        r.tyre_load[1] / static_load[1],
                    ];
                    for (slot, value) in RMS.into_iter().zip(values) {
                        out[slot] = value;
                    }
                    out[Out::comfort] = comfort_label(r.seat_acc_wk) as f64;
                    out[Out::rms_error] = r.error;
                    let infinite = [r.seat_acc, r.pitch_acc, r.tyre_load[0], r.tyre_load[1]].contains(&f64::INFINITY)
                        || [r.seat_acc_wk, r.travel[0], r.travel[1]].contains(&f64::INFINITY);
                    note_accuracy(&mut status, r.error, infinite, road.rtol());
                }
                Err(e) if status.is_ok() => status = Err(Cow::Owned(e.status())),
                Err(_) => {}
            }
        }
        status
    }

    fn response<'a>(&'a self, car: &'a Self::Built<'_>, v: &Values) -> impl Fn(f64) -> Self::Gains + 'a {
        let (frf, u) = (car.frf(), v[In::u]);
        move |omega| {
            let h = frf.road(omega, u);
            let x = omega * omega;
            [-h.z_seat * x, -h.theta * x, h.tyre_load[0], h.tyre_load[1], h.travel[0], h.travel[1]]
        }
    }
}
