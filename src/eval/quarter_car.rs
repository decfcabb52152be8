//! The quarter car as a [`PointModel`]: only the groups of outputs a study asks for are
//! computed (undamped frequencies, c_opt and the exact tangent, damped modes, peaks, road
//! statistics, optimal dampers).

use super::{FrfGrid, FrfRows, MAX_OUTPUTS, PointModel, Status};
use crate::models::ModelError;
use crate::models::network::{DEFAULT_LAYOUT, ELEMENTS, Network};
use crate::models::quarter_car::{LayoutCar, PeakWorkspace, QuarterCar, Response};
use crate::numeric::eig::{DampedMode, EigenWorkspace};
use crate::params::{self, Values};
use crate::road::iso2631::comfort_label;
use crate::road::{QuarterCarRms, RoadPoint, RoadSetup, RoadWorkspace, Target};
use crate::schema::ModelKind;
use crate::study::Study;
use std::borrow::Cow;
use std::f64::consts::TAU;

// Inputs: the positions defined with their resolution in `params::quarter_car`.
use crate::params::quarter_car::{B, C, K, K_S, LAYOUT, M_N, M_S, P, ROAD_B, ROAD_W, U};

// Outputs, as in `schema` (checked by a test).
const F_U1: usize = 0;
const C_OPT: usize = 5;
const C_TANGENT: usize = 6;
const ZETA_1: usize = 7;
const PEAK_BODY_ACC: usize = 15;
const RMS_BODY_ACC: usize = 19;
const RMS_BODY_ACC_WK: usize = 20;
const COMFORT: usize = 24;
const C_ROAD_HOLDING: usize = 25;
const C_MIN_RMS_BODY_ACC: usize = 27;
const C_MIN_RMS_TYRE_LOAD: usize = 29;
const BEST_RMS_BODY_ACC_WK: usize = 30;
const BEST_RMS_TYRE_LOAD: usize = 31;
const RMS_ERROR: usize = 32;

/// Standard gravity for the dynamic load coefficient [m/s²] (conventions).
pub const G: f64 = 9.81;

/// The quarter car of one study.
pub struct QuarterCarPoints {
    want: u64,
    road: Option<RoadSetup>,
    peak_band: (f64, f64),
    frf: Option<FrfGrid>,
    /// The study's layouts, parsed; empty for the chapter's `k | c | b`.
    networks: Vec<Network>,
    /// `k | c | b`, for the optimisers of the plain car.
    default_network: Network,
}

/// Per-thread storage.
pub struct Workspace {
    eig: EigenWorkspace,
    peaks: PeakWorkspace,
    road: RoadWorkspace,
}

impl QuarterCarPoints {
    /// The adapter for a quarter-car study.
    pub fn new(study: &Study) -> Self {
        let want = study.output.columns.iter().fold(0u64, |m, &c| m | 1 << c);
        let road = study.road.as_ref().map(|r| RoadSetup::new(r, &w_values(study, ROAD_W)));
        let frf = study.output.frf.map(|(lo, hi, n)| FrfGrid::new(lo, hi, n));
        let networks = study.layouts.iter().map(|l| Network::parse(l).expect("validated layout")).collect();
        let default_network = Network::parse(DEFAULT_LAYOUT).expect("the default layout parses");
        Self { want, road, peak_band: study.output.peak_band, frf, networks, default_network }
    }

    /// The network of a resolved point, unless it is the chapter's `k | c | b`.
    fn general_network(&self, v: &Values) -> Option<&Network> {
        let i = v[LAYOUT];
        (!i.is_nan()).then(|| &self.networks[i as usize]).filter(|n| !n.is_default())
    }

    /// The element values of a resolved point, indexed like [`ELEMENTS`].
    fn element_values(v: &Values) -> [f64; ELEMENTS.len()] {
        let mut e = [v[K], v[C], v[B], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        e[3..].copy_from_slice(&v[K_S..K_S + 6]);
        e
    }

    fn wants(&self, lo: usize, hi: usize) -> bool {
        (lo..=hi).any(|c| self.want & (1 << c) != 0)
    }
}

/// Every value w takes in a study (2 where an ISO class or the default sets it).
pub(super) fn w_values(study: &Study, w_index: usize) -> Vec<f64> {
    match study.inputs[w_index] {
        Some(crate::study::Source::Fixed(w)) => vec![w],
        Some(crate::study::Source::Axis(a)) => {
            let axis = &study.axes[a].values;
            (0..axis.len()).map(|i| axis.value(i)).collect()
        }
        None => vec![2.0],
    }
}

/// Builds the car of a resolved point.
pub(super) fn car(v: &Values) -> Result<QuarterCar, ModelError> {
    QuarterCar::new(v[M_S], v[M_N], v[K], v[C], v[B], v[P])
}

/// Checks the car of a resolved point, with its layout when it has one.
pub(super) fn check(study: &Study, v: &Values) -> Result<(), ModelError> {
    let i = v[LAYOUT];
    match (!i.is_nan()).then(|| Network::parse(study.layouts[i as usize])) {
        Some(Ok(net)) if !net.is_default() => {
            LayoutCar::new(v[M_S], v[M_N], v[P], &net, QuarterCarPoints::element_values(v)).map(|_| ())
        }
        _ => car(v).map(|_| ()),
    }
}

fn note(status: &mut Status, result: Result<(), ModelError>) {
    if let (Ok(()), Err(e)) = (&*status, result) {
        *status = Err(Cow::Owned(e.status()));
    }
}

impl PointModel for QuarterCarPoints {
    type Workspace = Workspace;

    fn workspace(&self) -> Workspace {
        let (lo, hi) = self.peak_band;
        Workspace {
            eig: QuarterCar::eigen_workspace(),
            peaks: PeakWorkspace::new(lo, hi, 241),
            road: RoadWorkspace::default(),
        }
    }

    fn evaluate(&self, v: &mut Values, ws: &mut Workspace, out: &mut [f64; MAX_OUTPUTS]) -> Status {
        params::resolve(ModelKind::QuarterCar, v).map_err(|e| Cow::Owned(e.status))?;
        if let Some(net) = self.general_network(v) {
            return self.evaluate_layout(net, v, ws, out);
        }
        let car = car(v).map_err(|e| Cow::Owned(e.status()))?;
        let mut status = Ok(());
        if self.wants(F_U1, F_U1 + 4) {
            let [w1, w2] = car.undamped_omegas();
            let [a1, a2] = car.undamped_omegas_approx();
            out[F_U1..F_U1 + 5].copy_from_slice(&[w1 / TAU, w2 / TAU, a1 / TAU, a2 / TAU, car.stuck_omega() / TAU]);
        }
        out[C_OPT] = car.c_opt();
        if self.wants(C_TANGENT, C_TANGENT) {
            note(&mut status, car.c_tangent().map(|c| out[C_TANGENT] = c));
        }
        if self.wants(ZETA_1, ZETA_1 + 7) {
            note(&mut status, self.modes(&car, ws, out));
        }
        if self.wants(PEAK_BODY_ACC, PEAK_BODY_ACC + 3) {
            let acc = car.peak(Response::BodyAcc, &mut ws.peaks);
            let tyre = car.peak(Response::TyreLoad, &mut ws.peaks);
            out[PEAK_BODY_ACC..PEAK_BODY_ACC + 4].copy_from_slice(&[acc.value, acc.f, tyre.value, tyre.f]);
        }
        if self.wants(C_ROAD_HOLDING, C_ROAD_HOLDING + 1) {
            let (c, peak) = car.c_road_holding(&mut ws.peaks);
            out[C_ROAD_HOLDING] = c;
            out[C_ROAD_HOLDING + 1] = peak.value;
        }
        if let Some(road) = &self.road {
            let point = RoadPoint { b: v[ROAD_B], w: v[ROAD_W], u: v[U] };
            if self.wants(RMS_BODY_ACC, COMFORT) || self.wants(RMS_ERROR, RMS_ERROR) {
                match self.rms(road, &car, point, ws, out) {
                    Ok(r) => super::note_accuracy(&mut status, r.error, r.infinite(), road.rtol()),
                    Err(e) => note(&mut status, Err(e)),
                }
            }
            if self.wants(C_MIN_RMS_BODY_ACC, C_MIN_RMS_TYRE_LOAD) {
                note(&mut status, self.optimal_dampers(road, &car, point, ws, out));
            }
            if self.wants(BEST_RMS_BODY_ACC_WK, BEST_RMS_TYRE_LOAD) {
                let values = Self::element_values(v);
                let layout = LayoutCar { m_s: car.m_s, m_n: car.m_n, p: car.p, network: &self.default_network, values };
                note(&mut status, self.best(road, &layout, point, out));
            }
        }
        status
    }

    fn frf(&self, point: u64, v: &Values, _ws: &mut Workspace, rows: &mut FrfRows) {
        let Some(grid) = &self.frf else { return };
        let gains: Box<dyn Fn(f64) -> crate::models::quarter_car::Gains + '_> = match self.general_network(v) {
            Some(net) => match LayoutCar::new(v[M_S], v[M_N], v[P], net, Self::element_values(v)) {
                Ok(car) => Box::new(move |omega| car.gains(omega)),
                Err(_) => return,
            },
            None => match car(v) {
                Ok(car) => Box::new(move |omega| car.gains(omega)),
                Err(_) => return,
            },
        };
        for &f in &grid.f {
            let g = gains(TAU * f);
            rows.points.push(point);
            rows.f.push(f);
            for (pair, gain) in rows.columns.chunks_exact_mut(2).zip([g.body_acc, g.tyre_load, g.travel, g.z, g.y]) {
                pair[0].push(gain.norm());
                pair[1].push(gain.arg());
            }
        }
    }
}

impl QuarterCarPoints {
    /// A point with a general layout: the outputs that exist for any network.
    fn evaluate_layout(&self, net: &Network, v: &Values, ws: &mut Workspace, out: &mut [f64; MAX_OUTPUTS]) -> Status {
        let car =
            LayoutCar::new(v[M_S], v[M_N], v[P], net, Self::element_values(v)).map_err(|e| Cow::Owned(e.status()))?;
        let mut status = Ok(());
        out[C_OPT] = crate::models::quarter_car::c_opt(v[M_S], v[K], v[P]);
        if self.wants(ZETA_1, ZETA_1 + 7) {
            note(&mut status, self.layout_modes(&car, ws, out));
        }
        if self.wants(PEAK_BODY_ACC, PEAK_BODY_ACC + 3) {
            match car.characteristic_roots(&mut ws.eig) {
                Ok(roots) => {
                    let acc = car.peak(Response::BodyAcc, &roots, &mut ws.peaks);
                    let tyre = car.peak(Response::TyreLoad, &roots, &mut ws.peaks);
                    out[PEAK_BODY_ACC..PEAK_BODY_ACC + 4].copy_from_slice(&[acc.value, acc.f, tyre.value, tyre.f]);
                }
                Err(e) => note(&mut status, Err(e)),
            }
        }
        if let Some(road) = &self.road {
            let point = RoadPoint { b: v[ROAD_B], w: v[ROAD_W], u: v[U] };
            if self.wants(RMS_BODY_ACC, COMFORT) || self.wants(RMS_ERROR, RMS_ERROR) {
                let with_wk = self.wants(RMS_BODY_ACC_WK, RMS_BODY_ACC_WK) || self.wants(COMFORT, COMFORT);
                match road.layout_car(&car, point, with_wk, &mut ws.eig, &mut ws.road) {
                    Ok(r) => {
                        self.write_rms(&r, car.m_s + car.m_n, with_wk, out);
                        super::note_accuracy(&mut status, r.error, r.infinite(), road.rtol());
                    }
                    Err(e) => note(&mut status, Err(e)),
                }
            }
            if self.wants(BEST_RMS_BODY_ACC_WK, BEST_RMS_TYRE_LOAD) {
                note(&mut status, self.best(road, &car, point, out));
            }
        }
        status
    }

    fn layout_modes(
        &self,
        car: &LayoutCar,
        ws: &mut Workspace,
        out: &mut [f64; MAX_OUTPUTS],
    ) -> Result<(), ModelError> {
        let mut modes =
            [DampedMode { mu: nalgebra::Complex::new(0.0, 0.0), omega: 0.0, zeta: 0.0, omega_d: 0.0, index: 0 }; 12];
        let n = car.damped_modes(&mut ws.eig, &mut modes)?;
        if n < 2 {
            return Err(ModelError::Numerical("fewer than two modes"));
        }
        let [m1, m2] = [modes[0], modes[1]];
        let (s1, s2) = (car.shape(m1.mu), 1.0 / car.shape(m2.mu));
        out[ZETA_1..ZETA_1 + 8].copy_from_slice(&[m1.zeta, m2.zeta, m1.omega, m2.omega, m1.f_d(), m2.f_d(), s1, s2]);
        Ok(())
    }

    fn best(
        &self,
        road: &RoadSetup,
        car: &LayoutCar,
        point: RoadPoint,
        out: &mut [f64; MAX_OUTPUTS],
    ) -> Result<(), ModelError> {
        for (slot, target) in [(BEST_RMS_BODY_ACC_WK, Target::BodyAccWk), (BEST_RMS_TYRE_LOAD, Target::TyreLoad)] {
            if self.wants(slot, slot) {
                out[slot] = road.layout_optimum(car, point, target)?;
            }
        }
        Ok(())
    }

    fn modes(&self, car: &QuarterCar, ws: &mut Workspace, out: &mut [f64; MAX_OUTPUTS]) -> Result<(), ModelError> {
        let m = car.damped_modes(&mut ws.eig)?;
        let [m1, m2] = m.modes;
        out[ZETA_1..ZETA_1 + 8].copy_from_slice(&[
            m1.zeta,
            m2.zeta,
            m1.omega,
            m2.omega,
            m1.f_d(),
            m2.f_d(),
            m.shape_1,
            m.shape_2,
        ]);
        Ok(())
    }

    fn rms(
        &self,
        road: &RoadSetup,
        car: &QuarterCar,
        point: RoadPoint,
        ws: &mut Workspace,
        out: &mut [f64; MAX_OUTPUTS],
    ) -> Result<QuarterCarRms, ModelError> {
        let with_wk = self.wants(RMS_BODY_ACC_WK, RMS_BODY_ACC_WK) || self.wants(COMFORT, COMFORT);
        let r = road.quarter_car(car, point, with_wk, &mut ws.road)?;
        self.write_rms(&r, car.total_mass(), with_wk, out);
        Ok(r)
    }

    /// The RMS columns, the dynamic load coefficient, the comfort label and the error.
    fn write_rms(&self, r: &QuarterCarRms, total_mass: f64, with_wk: bool, out: &mut [f64; MAX_OUTPUTS]) {
        let dlc = r.tyre_load / (total_mass * G);
        out[RMS_BODY_ACC..COMFORT].copy_from_slice(&[r.body_acc, r.body_acc_wk, r.tyre_load, r.travel, dlc]);
        if with_wk {
            out[COMFORT] = comfort_label(r.body_acc_wk) as f64;
        }
        out[RMS_ERROR] = r.error;
    }

    fn optimal_dampers(
        &self,
        road: &RoadSetup,
        car: &QuarterCar,
        point: RoadPoint,
        ws: &mut Workspace,
        out: &mut [f64; MAX_OUTPUTS],
    ) -> Result<(), ModelError> {
        for (slot, target) in [
            (C_MIN_RMS_BODY_ACC, Target::BodyAcc),
            (C_MIN_RMS_BODY_ACC + 1, Target::BodyAccWk),
            (C_MIN_RMS_TYRE_LOAD, Target::TyreLoad),
        ] {
            if self.wants(slot, slot) {
                out[slot] = road.quarter_car_optimal_damper(car, point, target, &mut ws.road)?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn output_indices_match_schema() {
        let m = ModelKind::QuarterCar;
        for (i, name) in [
            (F_U1, "f_u1"),
            (C_OPT, "c_opt"),
            (C_TANGENT, "c_tangent"),
            (ZETA_1, "zeta_1"),
            (ZETA_1 + 7, "shape_2"),
            (PEAK_BODY_ACC, "peak_body_acc"),
            (PEAK_BODY_ACC + 3, "f_peak_tyre_load"),
            (RMS_BODY_ACC, "rms_body_acc"),
            (RMS_BODY_ACC_WK, "rms_body_acc_wk"),
            (COMFORT - 1, "dlc"),
            (COMFORT, "comfort"),
            (C_ROAD_HOLDING, "c_road_holding"),
            (C_MIN_RMS_BODY_ACC, "c_min_rms_body_acc"),
            (C_MIN_RMS_TYRE_LOAD, "c_min_rms_tyre_load"),
            (BEST_RMS_BODY_ACC_WK, "best_rms_body_acc_wk"),
            (BEST_RMS_TYRE_LOAD, "best_rms_tyre_load"),
            (RMS_ERROR, "rms_error"),
        ] {
            assert_eq!(m.outputs()[i].name, name);
        }
    }
}
