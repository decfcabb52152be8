//! The half car as a [`PointModel`]: damped modes, and on a road the RMS responses with the
//! wheelbase delay and the frequency-response rows.

use super::spec::{In, Out, ROAD};
use crate::models::TwoAxle;
use crate::models::half_car::{Axle, HalfCar};
use crate::models::{FrfGrid, G, ModelConfig, ModelError, PointModel, Solved, note_accuracy};
use crate::numeric::eig::EigenWorkspace;
use crate::road::iso2631::comfort_label;
use crate::road::{RoadSetup, RoadWorkspace};
use crate::table::{FrfRows, MAX_OUTPUTS, Mode, Status, Values, Wanted};
use std::borrow::Cow;
use std::f64::consts::TAU;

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

/// The half car of one study.
pub struct HalfCarPoints {
    want: Wanted,
    road: Option<RoadSetup>,
    frf: Option<FrfGrid>,
}

/// Builds the car of a resolved point.
pub(super) fn car(v: &Values) -> Result<HalfCar, ModelError> {
    let front = Axle { m_n: v[In::m_n1], k: v[In::k1], c: v[In::c1], b: v[In::b1], p: v[In::p1] };
    let rear = Axle { m_n: v[In::m_n2], k: v[In::k2], c: v[In::c2], b: v[In::b2], p: v[In::p2] };
    HalfCar::new(v[In::m_s], v[In::J_y], v[In::a1], v[In::a2], front, rear, v[In::x_seat])
}

impl HalfCarPoints {
    /// The adapter for a half-car study.
    pub fn new(config: &ModelConfig) -> Self {
        let road = config.road.map(|r| RoadSetup::new(r, &config.w_values));
        let frf = config.frf.map(|(lo, hi, n)| FrfGrid::new(lo, hi, n));
        Self { want: Wanted(config.wanted()), road, frf }
    }
}

/// Per-thread storage.
pub struct Workspace {
    eig: EigenWorkspace,
    road: RoadWorkspace,
}

impl PointModel for HalfCarPoints {
    type Workspace = Workspace;

    fn workspace(&self) -> Workspace {
        Workspace { eig: HalfCar::eigen_workspace(), road: RoadWorkspace::default() }
    }

    fn evaluate(&self, v: &mut Values, ws: &mut Workspace, out: &mut [f64; MAX_OUTPUTS]) -> Status {
        super::resolve::resolve(v, Mode::Point).map_err(|e| Cow::Owned(e.status))?;
        let car = car(v).map_err(|e| Cow::Owned(e.status()))?;
        let mut status: Status = Ok(());
        let mut solved = Solved::No;
        if self.want.any(&F_D) || self.want.any(&ZETA) {
            match car.damped_modes(&mut ws.eig) {
                Ok(modes) => {
                    for (j, m) in modes.iter().enumerate() {
                        out[F_D[j]] = m.f_d();
                        out[ZETA[j]] = m.zeta;
                    }
                    solved = Solved::Yes;
                }
                Err(e) => status = Err(Cow::Owned(e.status())),
            }
        }
        if let Some(road) = &self.road
            && (self.want.any(&RMS) || self.want.any(&[Out::comfort, Out::rms_error]))
        {
            match road.half_car(&car, ROAD.point(v), solved, &mut ws.eig, &mut ws.road) {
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

    fn frf(&self, point: u64, v: &Values, _ws: &mut Workspace, rows: &mut FrfRows) {
        let (Some(grid), Ok(car)) = (&self.frf, car(v)) else { return };
        let frf = car.frf();
        for &f in &grid.f {
            let omega = TAU * f;
            let h = frf.road(omega, v[In::u]);
            rows.points.push(point);
            rows.f.push(f);
            let x = omega * omega;
            let gains = [-h.z_seat * x, -h.theta * x, h.tyre_load[0], h.tyre_load[1], h.travel[0], h.travel[1]];
            for (pair, gain) in rows.columns.chunks_exact_mut(2).zip(gains) {
                pair[0].push(gain.norm());
                pair[1].push(gain.arg());
            }
        }
    }
}
