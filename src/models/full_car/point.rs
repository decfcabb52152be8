//! The full car as a [`crate::models::PointModel`] ([`Adapter`]): seven damped modes, and on a two-track road the RMS
//! responses and the frequency-response rows.

use super::FullCar;

use super::spec::{In, Out, ROAD};
use crate::models::Values;
use crate::models::adapter::{Adapter, Car, Setup, damped_modes};
use crate::models::half_car::Axle;
use crate::models::{ModelConfig, ModelError, ModelSpec, Solved, note_accuracy};
use crate::numeric::eig::EigenWorkspace;
use crate::road::coherence::Coherence;
use crate::road::iso2631::comfort_label;
use crate::road::{RoadSetup, RoadWorkspace};
use crate::table::{Outputs, Status};
use nalgebra::Complex;
use std::borrow::Cow;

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

/// The full car of one study: the adapter's skeleton ([`Adapter`]) over [`Full`].
pub type FullCarPoints = Adapter<Full>;

/// What the full car's adapter does of its own.
pub struct Full;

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

impl Full {
    /// The road statistics of a point into `out`.
    fn road_statistics(
        road: &RoadSetup,
        car: &FullCar,
        v: &Values,
        solved: Solved,
        ws: &mut Workspace,
        out: &mut Outputs,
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

impl Car for Full {
    const SPEC: &'static ModelSpec = &super::SPEC;
    type Built<'a> = FullCar;
    type Workspace = Workspace;
    /// Seat (symmetric, antisymmetric), pitch, roll, then per axle the tyre loads and the
    /// travels (symmetric, antisymmetric).
    type Gains = [Complex<f64>; 12];

    fn new(_config: &ModelConfig) -> Self {
        Full
    }

    fn road(road: RoadSetup, config: &ModelConfig) -> RoadSetup {
        road.with_coherence_tables(&config.w_values)
    }

    fn build(&self, v: &Values) -> Result<FullCar, ModelError> {
        car(v)
    }

    fn workspace(&self) -> Workspace {
        Workspace { eig: FullCar::eigen_workspace(), road: RoadWorkspace::default() }
    }

    fn outputs(&self, setup: &Setup, car: &FullCar, v: &Values, ws: &mut Workspace, out: &mut Outputs) -> Status {
        let mut status: Status = Ok(());
        let solved = damped_modes(setup.want, [&F_D, &ZETA], || car.damped_modes(&mut ws.eig), out, &mut status);
        if let Some(road) = &setup.road
            && setup.want.any(&RMS)
        {
            let road_status = Self::road_statistics(road, car, v, solved, ws, out);
            if status.is_ok() {
                status = road_status;
            }
        }
        status
    }

    fn response<'a>(&'a self, car: &'a Self::Built<'_>, v: &Values) -> impl Fn(f64) -> Self::Gains + 'a {
        let (frf, tau) = (car.frf(), car.l() / v[In::u]);
        move |omega| {
            let g = frf.delayed(omega, tau);
            let x = -omega * omega;
            let (seat_s, seat_a) = g.seat(car.y_seat);
            [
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
            ]
        }
    }
}
