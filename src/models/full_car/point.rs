//! The full car as a [`PointModel`]: seven damped modes, and on a two-track road the RMS
//! responses and the frequency-response rows.

use super::FullCar;
use super::spec::{In, Out, ROAD};
use crate::models::half_car::Axle;
use crate::models::{FrfGrid, ModelConfig, ModelError, PointModel, Solved, note_accuracy};
use crate::numeric::eig::EigenWorkspace;
use crate::road::coherence::Coherence;
use crate::road::iso2631::comfort_label;
use crate::road::{RoadSetup, RoadWorkspace};
use crate::table::{FrfRows, MAX_OUTPUTS, Mode, Status, Values, Wanted};
use std::borrow::Cow;
use std::f64::consts::TAU;

/// The damped frequencies and damping ratios of the seven modes.
const F_D: [Out; 7] = [Out::f_d1, Out::f_d2, Out::f_d3, Out::f_d4, Out::f_d5, Out::f_d6, Out::f_d7];
const ZETA: [Out; 7] = [Out::zeta_1, Out::zeta_2, Out::zeta_3, Out::zeta_4, Out::zeta_5, Out::zeta_6, Out::zeta_7];
/// Per wheel (fl, fr, rl, rr).
const TYRE: [Out; 4] = [Out::rms_tyre_load_fl, Out::rms_tyre_load_fr, Out::rms_tyre_load_rl, Out::rms_tyre_load_rr];
const TRAVEL: [Out; 4] = [Out::rms_travel_fl, Out::rms_travel_fr, Out::rms_travel_rl, Out::rms_travel_rr];
const DLC: [Out; 4] = [Out::dlc_fl, Out::dlc_fr, Out::dlc_rl, Out::dlc_rr];
/// The road statistics, computed together.
const RMS: [Out; 18] = [
    Out::rms_seat_acc,
    Out::rms_seat_acc_wk,
    Out::rms_pitch_acc,
    Out::rms_roll_acc,
    TYRE[0],
    TYRE[1],
    TYRE[2],
    TYRE[3],
    TRAVEL[0],
    TRAVEL[1],
    TRAVEL[2],
    TRAVEL[3],
    DLC[0],
    DLC[1],
    DLC[2],
    DLC[3],
    Out::comfort,
    Out::rms_error,
];

/// The full car of one study.
pub struct FullCarPoints {
    want: Wanted,
    road: Option<RoadSetup>,
    frf: Option<FrfGrid>,
}

/// Builds the car of a resolved point.
pub(super) fn car(v: &Values) -> Result<FullCar, ModelError> {
    let front = Axle { m_n: v[In::m_n1], k: v[In::k1], c: v[In::c1], b: v[In::b1], p: v[In::p1] };
    let rear = Axle { m_n: v[In::m_n2], k: v[In::k2], c: v[In::c2], b: v[In::b2], p: v[In::p2] };
    FullCar {
        m_s: v[In::m_s],
        j_x: v[In::J_x],
        j_y: v[In::J_y],
        a1: v[In::a1],
        a2: v[In::a2],
        t1: v[In::t1],
        t2: v[In::t2],
        front,
        rear,
        k_arb: [v[In::k_arb1], v[In::k_arb2]],
        x_seat: v[In::x_seat],
        y_seat: v[In::y_seat],
    }
    .validated()
}

impl FullCarPoints {
    /// The adapter for a full-car study.
    pub fn new(config: &ModelConfig) -> Self {
        let road = config.road.map(|r| RoadSetup::new(r, &config.w_values).with_coherence_tables(&config.w_values));
        let frf = config.frf.map(|(lo, hi, n)| FrfGrid::new(lo, hi, n));
        Self { want: Wanted(config.wanted()), road, frf }
    }

    /// The road statistics of a point into `out`.
    fn road_statistics(
        &self,
        road: &RoadSetup,
        car: &FullCar,
        v: &Values,
        solved: Solved,
        ws: &mut Workspace,
        out: &mut [f64; MAX_OUTPUTS],
    ) -> Status {
        let coherence =
            Coherence::from_index(v[In::coherence]).ok_or(Cow::Borrowed("the full car needs [road] coherence"))?;
        let r = road
            .full_car(car, ROAD.point(v), coherence, solved, &mut ws.eig, &mut ws.road)
            .map_err(|e| Cow::Owned(e.status()))?;
        out[Out::rms_seat_acc] = r.seat_acc;
        out[Out::rms_seat_acc_wk] = r.seat_acc_wk;
        out[Out::rms_pitch_acc] = r.pitch_acc;
        out[Out::rms_roll_acc] = r.roll_acc;
        for j in 0..4 {
            out[TYRE[j]] = r.tyre_load[j];
            out[TRAVEL[j]] = r.travel[j];
            out[DLC[j]] = r.tyre_load[j] / car.static_load(j / 2);
        }
        out[Out::comfort] = comfort_label(r.seat_acc_wk) as f64;
        out[Out::rms_error] = r.error;
        let all = [r.seat_acc, r.seat_acc_wk, r.pitch_acc, r.roll_acc].into_iter().chain(r.tyre_load).chain(r.travel);
        let infinite = all.into_iter().any(|x| x == f64::INFINITY);
        let mut status = Ok(());
        note_accuracy(&mut status, r.error, infinite, road.rtol());
        status
    }
}

/// Per-thread storage.
pub struct Workspace {
    eig: EigenWorkspace,
    road: RoadWorkspace,
}

impl PointModel for FullCarPoints {
    type Workspace = Workspace;

    fn workspace(&self) -> Workspace {
        Workspace { eig: FullCar::eigen_workspace(), road: RoadWorkspace::default() }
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
            && self.want.any(&RMS)
        {
            let road_status = self.road_statistics(road, &car, v, solved, ws, out);
            if status.is_ok() {
                status = road_status;
            }
        }
        status
    }

    fn frf(&self, point: u64, v: &Values, _ws: &mut Workspace, rows: &mut FrfRows) {
        let (Some(grid), Ok(car)) = (&self.frf, car(v)) else { return };
        let frf = car.frf();
        let tau = car.l() / v[In::u];
        for &f in &grid.f {
            let omega = TAU * f;
            let g = frf.delayed(omega, tau);
            rows.points.push(point);
            rows.f.push(f);
            let x = -omega * omega;
            let (seat_s, seat_a) = g.seat(car.y_seat);
            let gains = [
                seat_s * x,
                seat_a * x,
                g.s.theta * x,
                g.a.phi * x,
                0.5 * g.s.tyre_load[0],
                g.a.tyre_load[0],
                0.5 * g.s.tyre_load[1],
                g.a.tyre_load[1],
                g.s.travel[0],
                g.a.travel[0],
                g.s.travel[1],
                g.a.travel[1],
            ];
            for (pair, gain) in rows.columns.chunks_exact_mut(2).zip(gains) {
                pair[0].push(gain.norm());
                pair[1].push(gain.arg());
            }
        }
    }
}
