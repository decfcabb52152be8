//! The half car as a [`PointModel`]: damped modes, and on a road the RMS responses with the
//! wheelbase delay and the frequency-response rows.

use super::quarter_car::{G, w_values};
use super::{FrfGrid, FrfRows, MAX_OUTPUTS, PointModel, Status};
use crate::models::ModelError;
use crate::models::TwoAxle;
use crate::models::half_car::{Axle, HalfCar};
use crate::numeric::eig::EigenWorkspace;
use crate::params::{self, Values};
use crate::road::iso2631::comfort_label;
use crate::road::{RoadPoint, RoadSetup, RoadWorkspace};
use crate::schema::ModelKind;
use crate::study::Study;
use std::borrow::Cow;
use std::f64::consts::TAU;

// Inputs: the positions defined with their resolution in `params::half_car`.
use crate::params::half_car::{
    A1, A2, B1, B2, C1, C2, J_Y, K1, K2, M_N1, M_N2, M_S, P1, P2, ROAD_B, ROAD_W, U, X_SEAT,
};

// Outputs, as in `schema` (checked by a test).
const F_D1: usize = 0;
const ZETA_1: usize = 4;
const RMS_SEAT_ACC: usize = 8;
const COMFORT: usize = 17;
const RMS_ERROR: usize = 18;

/// The half car of one study.
pub struct HalfCarPoints {
    want: u64,
    road: Option<RoadSetup>,
    frf: Option<FrfGrid>,
}

/// Builds the car of a resolved point.
pub(super) fn car(v: &Values) -> Result<HalfCar, ModelError> {
    let front = Axle { m_n: v[M_N1], k: v[K1], c: v[C1], b: v[B1], p: v[P1] };
    let rear = Axle { m_n: v[M_N2], k: v[K2], c: v[C2], b: v[B2], p: v[P2] };
    HalfCar::new(v[M_S], v[J_Y], v[A1], v[A2], front, rear, v[X_SEAT])
}

impl HalfCarPoints {
    /// The adapter for a half-car study.
    pub fn new(study: &Study) -> Self {
        let want = study.output.columns.iter().fold(0u64, |m, &c| m | 1 << c);
        let road = study.road.as_ref().map(|r| RoadSetup::new(r, &w_values(study, ROAD_W)));
        let frf = study.output.frf.map(|(lo, hi, n)| FrfGrid::new(lo, hi, n));
        Self { want, road, frf }
    }

    fn wants(&self, lo: usize, hi: usize) -> bool {
        (lo..=hi).any(|c| self.want & (1 << c) != 0)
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
        params::resolve(ModelKind::HalfCar, v).map_err(|e| Cow::Owned(e.status))?;
        let car = car(v).map_err(|e| Cow::Owned(e.status()))?;
        let mut status: Status = Ok(());
        if self.wants(F_D1, ZETA_1 + 3) {
            match car.damped_modes(&mut ws.eig) {
                Ok(modes) => {
                    for (j, m) in modes.iter().enumerate() {
                        out[F_D1 + j] = m.f_d();
                        out[ZETA_1 + j] = m.zeta;
                    }
                }
                Err(e) => status = Err(Cow::Owned(e.status())),
            }
        }
        if let Some(road) = &self.road
            && self.wants(RMS_SEAT_ACC, RMS_ERROR)
        {
            match road.half_car(&car, RoadPoint { b: v[ROAD_B], w: v[ROAD_W], u: v[U] }, &mut ws.eig, &mut ws.road) {
                Ok(r) => {
                    let l = car.l();
                    let static_load = [(car.m_s * car.a2 / l + car.m_n1) * G, (car.m_s * car.a1 / l + car.m_n2) * G];
                    out[RMS_SEAT_ACC..COMFORT].copy_from_slice(&[
                        r.seat_acc,
                        r.seat_acc_wk,
                        r.pitch_acc,
                        r.tyre_load[0],
                        r.tyre_load[1],
                        r.travel[0],
                        r.travel[1],
                        r.tyre_load[0] / static_load[0],
                        r.tyre_load[1] / static_load[1],
                    ]);
                    out[COMFORT] = comfort_label(r.seat_acc_wk) as f64;
                    out[RMS_ERROR] = r.error;
                    let infinite = [r.seat_acc, r.pitch_acc, r.tyre_load[0], r.tyre_load[1]].contains(&f64::INFINITY)
                        || [r.seat_acc_wk, r.travel[0], r.travel[1]].contains(&f64::INFINITY);
                    super::note_accuracy(&mut status, r.error, infinite, road.rtol());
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
            let h = frf.road(omega, v[U]);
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn output_indices_match_schema() {
        let m = ModelKind::HalfCar;
        for (i, name) in [
            (F_D1, "f_d1"),
            (ZETA_1, "zeta_1"),
            (RMS_SEAT_ACC, "rms_seat_acc"),
            (COMFORT - 1, "dlc_2"),
            (COMFORT, "comfort"),
            (RMS_ERROR, "rms_error"),
        ] {
            assert_eq!(m.outputs()[i].name, name);
        }
    }
}
