//! The quarter car's part of its [`crate::models::PointModel`] ([`Adapter`]): only the groups
//! of outputs a study asks for are computed (undamped frequencies, c_opt and the exact tangent, damped modes, peaks, road
//! statistics, optimal dampers).

use super::spec::{In, Out, ROAD};

use crate::models::Values;
use crate::models::adapter::{Adapter, Car, Setup};
use crate::models::network::{DEFAULT_LAYOUT, ELEMENTS, Network};
use crate::models::quarter_car::{LayoutCar, PeakWorkspace, QuarterCar, QuarterCarRms, Response};
use crate::models::{G, ModelConfig, ModelError, ModelSpec, note, note_accuracy};
use crate::numeric::eig::{DampedMode, EigenWorkspace};
use crate::road::iso2631::comfort_label;
use crate::road::{RoadPoint, RoadSetup, RoadWorkspace, Target};
use crate::table::{Outputs, Status};
use nalgebra::Complex;
use std::f64::consts::TAU;

/// The undamped frequencies of 10.37, 10.39 and 10.41.
const UNDAMPED: [Out; 5] = [Out::f_u1, Out::f_u2, Out::f_u1_approx, Out::f_u2_approx, Out::f_c];
/// The damped modes.
const MODES: [Out; 8] =
    [Out::zeta_1, Out::zeta_2, Out::omega_1, Out::omega_2, Out::f_d1, Out::f_d2, Out::shape_1, Out::shape_2];
/// The peaks of the frequency responses.
const PEAKS: [Out; 4] = [Out::peak_body_acc, Out::f_peak_body_acc, Out::peak_tyre_load, Out::f_peak_tyre_load];
/// The RMS columns and the dynamic load coefficient.
const RMS: [Out; 5] = [Out::rms_body_acc, Out::rms_body_acc_wk, Out::rms_tyre_load, Out::rms_travel, Out::dlc];

/// `best_rms_body_acc_wk` and where it is reached, indexed like [`ELEMENTS`] (the main
/// spring `k`, fixed, has no column: its slot holds the value's).
const BEST_WK: [Out; 9] = [
    Out::best_rms_body_acc_wk,
    Out::best_rms_body_acc_wk_at_c,
    Out::best_rms_body_acc_wk_at_b,
    Out::best_rms_body_acc_wk_at_k_s,
    Out::best_rms_body_acc_wk_at_c_s,
    Out::best_rms_body_acc_wk_at_b_s,
    Out::best_rms_body_acc_wk_at_k_n,
    Out::best_rms_body_acc_wk_at_c_n,
    Out::best_rms_body_acc_wk_at_b_n,
];
/// `best_rms_tyre_load` and where it is reached, as [`BEST_WK`].
const BEST_TYRE: [Out; 9] = [
    Out::best_rms_tyre_load,
    Out::best_rms_tyre_load_at_c,
    Out::best_rms_tyre_load_at_b,
    Out::best_rms_tyre_load_at_k_s,
    Out::best_rms_tyre_load_at_c_s,
    Out::best_rms_tyre_load_at_b_s,
    Out::best_rms_tyre_load_at_k_n,
    Out::best_rms_tyre_load_at_c_n,
    Out::best_rms_tyre_load_at_b_n,
];
/// The statuses of a layout optimum whose starts disagree by more than
/// [`super::AGREE`] (it may not be the least in the box).
pub const LOCAL_WK: &str = "local optimum: the starts of best_rms_body_acc_wk disagree";
/// See [`LOCAL_WK`].
pub const LOCAL_TYRE: &str = "local optimum: the starts of best_rms_tyre_load disagree";
/// The statuses of a layout optimum whose best start ran out of evaluations.
pub const UNCONVERGED_WK: &str = "not converged: best_rms_body_acc_wk";
/// See [`UNCONVERGED_WK`].
pub const UNCONVERGED_TYRE: &str = "not converged: best_rms_tyre_load";

/// Writes `values` into the output slots `slots`.
fn put<const K: usize>(out: &mut Outputs, slots: [Out; K], values: [f64; K]) {
    for (s, v) in slots.into_iter().zip(values) {
        out[s] = v;
    }
}

/// The quarter car of one study: the adapter's skeleton ([`Adapter`]) over [`Quarter`].
pub type QuarterCarPoints = Adapter<Quarter>;

/// What the quarter car's adapter does of its own: its layouts.
pub struct Quarter {
    peak_band: (f64, f64),
    /// The study's layouts, parsed; empty for the chapter's `k | c | b`.
    networks: Vec<Network>,
    /// `k | c | b`, for the optimisers of the plain car.
    default_network: Network,
}

/// The car of a resolved point: the chapter's, or a realisation of a general layout.
pub enum Built<'a> {
    /// `k | c | b`.
    Plain(QuarterCar),
    /// Any other layout.
    Layout(LayoutCar<'a>),
}

/// Per-thread storage.
pub struct Workspace {
    eig: EigenWorkspace,
    peaks: PeakWorkspace,
    road: RoadWorkspace,
}

impl Quarter {
    /// The network of a resolved point, unless it is the chapter's `k | c | b`.
    fn general_network(&self, v: &Values) -> Option<&Network> {
        let i = v[In::layout];
        (!i.is_nan()).then(|| &self.networks[i as usize]).filter(|n| !n.is_default())
    }

    /// The element values of a resolved point, indexed like [`ELEMENTS`].
    fn element_values(v: &Values) -> [f64; ELEMENTS.len()] {
        [In::k, In::c, In::b, In::k_s, In::c_s, In::b_s, In::k_n, In::c_n, In::b_n].map(|slot| v[slot])
    }
}

/// Builds the car of a resolved point.
pub(super) fn car(v: &Values) -> Result<QuarterCar, ModelError> {
    QuarterCar::new(v[In::m_s], v[In::m_n], v[In::k], v[In::c], v[In::b], v[In::p])
}

/// Checks the car of a resolved point, with its layout when it has one.
pub(super) fn check(v: &Values, layouts: &[String]) -> Result<(), ModelError> {
    let i = v[In::layout];
    match (!i.is_nan()).then(|| Network::parse(&layouts[i as usize])) {
        Some(Ok(net)) if !net.is_default() => {
            LayoutCar::new(v[In::m_s], v[In::m_n], v[In::p], &net, Quarter::element_values(v)).map(|_| ())
        }
        _ => car(v).map(|_| ()),
    }
}

impl Car for Quarter {
    const SPEC: &'static ModelSpec = &super::SPEC;
    type Built<'a> = Built<'a>;
    type Workspace = Workspace;
    /// Body acceleration, tyre load, travel, body and wheel displacement.
    type Gains = [Complex<f64>; 5];

    fn new(config: &ModelConfig) -> Self {
        let networks = config.labels.iter().map(|l| Network::parse(l).expect("validated layout")).collect();
        let default_network = Network::parse(DEFAULT_LAYOUT).expect("the default layout parses");
        Self { peak_band: config.peak_band, networks, default_network }
    }

    fn build(&self, v: &Values) -> Result<Built<'_>, ModelError> {
        match self.general_network(v) {
            Some(net) => {
                LayoutCar::new(v[In::m_s], v[In::m_n], v[In::p], net, Self::element_values(v)).map(Built::Layout)
            }
            None => car(v).map(Built::Plain),
        }
    }

    fn workspace(&self) -> Workspace {
        let (lo, hi) = self.peak_band;
        Workspace {
            eig: QuarterCar::eigen_workspace(),
            peaks: PeakWorkspace::new(lo, hi, 241),
            road: RoadWorkspace::default(),
        }
    }

    fn outputs(&self, setup: &Setup, car: &Built<'_>, v: &Values, ws: &mut Workspace, out: &mut Outputs) -> Status {
        match car {
            Built::Plain(car) => self.evaluate_plain(setup, car, v, ws, out),
            Built::Layout(car) => self.evaluate_layout(setup, car, v, ws, out),
        }
    }

    fn response<'a>(&'a self, car: &'a Self::Built<'_>, _v: &Values) -> impl Fn(f64) -> Self::Gains + 'a {
        move |omega| {
            let g = match car {
                Built::Plain(car) => car.gains(omega),
                Built::Layout(car) => car.gains(omega),
            };
            [g.body_acc, g.tyre_load, g.travel, g.z, g.y]
        }
    }
}

impl Quarter {
    /// A point of the chapter's `k | c | b`: every output.
    fn evaluate_plain(
        &self,
        setup: &Setup,
        car: &QuarterCar,
        v: &Values,
        ws: &mut Workspace,
        out: &mut Outputs,
    ) -> Status {
        let mut status = Ok(());
        if setup.want.any(&UNDAMPED) {
            let [w1, w2] = car.undamped_omegas();
            let [a1, a2] = car.undamped_omegas_approx();
            put(out, UNDAMPED, [w1 / TAU, w2 / TAU, a1 / TAU, a2 / TAU, car.stuck_omega() / TAU]);
        }
        out[Out::c_opt] = car.c_opt();
        if setup.want.any(&[Out::c_tangent]) {
            note(&mut status, car.c_tangent().map(|c| out[Out::c_tangent] = c));
        }
        if setup.want.any(&MODES) {
            note(&mut status, self.modes(car, ws, out));
        }
        if setup.want.any(&PEAKS) {
            let acc = car.peak(Response::BodyAcc, &mut ws.peaks);
            let tyre = car.peak(Response::TyreLoad, &mut ws.peaks);
            put(out, PEAKS, [acc.value, acc.f, tyre.value, tyre.f]);
        }
        if setup.want.any(&[Out::c_road_holding, Out::peak_tyre_load_min]) {
            let (c, peak) = car.c_road_holding(&mut ws.peaks);
            out[Out::c_road_holding] = c;
            out[Out::peak_tyre_load_min] = peak.value;
        }
        if let Some(road) = &setup.road {
            let point = ROAD.point(v);
            if setup.want.any(&RMS) || setup.want.any(&[Out::comfort, Out::rms_error]) {
                match self.rms(setup, road, car, point, ws, out) {
                    Ok(r) => note_accuracy(&mut status, r.error, r.infinite(), road.rtol()),
                    Err(e) => note(&mut status, Err(e)),
                }
            }
            if setup.want.any(&[
                Out::c_min_rms_body_acc,
                Out::c_min_rms_body_acc_wk,
                Out::c_min_rms_tyre_load,
                Out::rms_body_acc_min,
                Out::rms_body_acc_wk_min,
                Out::rms_tyre_load_min,
            ]) {
                note(&mut status, self.optimal_dampers(setup, road, car, point, ws, out));
            }
            if setup.want.any(&BEST_WK) || setup.want.any(&BEST_TYRE) {
                let values = Self::element_values(v);
                let layout = LayoutCar { m_s: car.m_s, m_n: car.m_n, p: car.p, network: &self.default_network, values };
                note(&mut status, self.best(setup, road, &layout, point, out));
            }
        }
        status
    }

    /// A point with a general layout: the outputs that exist for any network.
    fn evaluate_layout(
        &self,
        setup: &Setup,
        car: &LayoutCar,
        v: &Values,
        ws: &mut Workspace,
        out: &mut Outputs,
    ) -> Status {
        let mut status = Ok(());
        out[Out::c_opt] = crate::models::quarter_car::c_opt(v[In::m_s], v[In::k], v[In::p]);
        let rms = setup.road.is_some() && (setup.want.any(&RMS) || setup.want.any(&[Out::comfort, Out::rms_error]));
        // one eigen-decomposition of the realisation serves the modes, the peaks and the RMS
        let roots =
            (setup.want.any(&MODES) || setup.want.any(&PEAKS) || rms).then(|| car.characteristic_roots(&mut ws.eig));
        match roots {
            Some(Ok(ref roots)) => {
                if setup.want.any(&MODES) {
                    note(&mut status, Self::layout_modes(car, ws, out));
                }
                if setup.want.any(&PEAKS) {
                    let acc = car.peak(Response::BodyAcc, roots, &mut ws.peaks);
                    let tyre = car.peak(Response::TyreLoad, roots, &mut ws.peaks);
                    put(out, PEAKS, [acc.value, acc.f, tyre.value, tyre.f]);
                }
            }
            Some(Err(ref e)) => note(&mut status, Err(e.clone())),
            None => {}
        }
        if let Some(road) = &setup.road {
            let point = ROAD.point(v);
            if let Some(Ok(roots)) = roots
                && rms
            {
                let with_wk = setup.want.any(&[Out::rms_body_acc_wk, Out::comfort]);
                match road.layout_car_with_roots(car, roots, point, with_wk, &mut ws.road) {
                    Ok(r) => {
                        self.write_rms(&r, car.m_s + car.m_n, with_wk, out);
                        note_accuracy(&mut status, r.error, r.infinite(), road.rtol());
                    }
                    Err(e) => note(&mut status, Err(e)),
                }
            }
            if setup.want.any(&BEST_WK) || setup.want.any(&BEST_TYRE) {
                note(&mut status, self.best(setup, road, car, point, out));
            }
        }
        status
    }

    /// The car's two modes from the eigen-decomposition `ws.eig` holds (solved by
    /// [`LayoutCar::characteristic_roots`]).
    fn layout_modes(car: &LayoutCar, ws: &Workspace, out: &mut Outputs) -> Result<(), ModelError> {
        let mut modes =
            [DampedMode { mu: nalgebra::Complex::new(0.0, 0.0), omega: 0.0, zeta: 0.0, omega_d: 0.0, index: 0 }; 12];
        let n = crate::numeric::eig::damped_modes(&ws.eig, &mut modes);
        if n < 2 {
            return Err(ModelError::Numerical("fewer than two modes"));
        }
        let [m1, m2] = [modes[0], modes[1]];
        let (s1, s2) = (car.shape(m1.mu), 1.0 / car.shape(m2.mu));
        put(out, MODES, [m1.zeta, m2.zeta, m1.omega, m2.omega, m1.f_d(), m2.f_d(), s1, s2]);
        Ok(())
    }

    /// `best_rms_body_acc_wk`, `best_rms_tyre_load` and where they are reached, when asked
    /// for; the row's status says when a search did not converge or its starts disagree (the
    /// values are written all the same).
    fn best(
        &self,
        setup: &Setup,
        road: &RoadSetup,
        car: &LayoutCar,
        point: RoadPoint,
        out: &mut Outputs,
    ) -> Result<(), ModelError> {
        let mut verdict = Ok(());
        for (slots, target, local, unconverged) in [
            (BEST_WK, Target::BodyAccWk, LOCAL_WK, UNCONVERGED_WK),
            (BEST_TYRE, Target::TyreLoad, LOCAL_TYRE, UNCONVERGED_TYRE),
        ] {
            if !setup.want.any(&slots) {
                continue;
            }
            let best = road.layout_optimum(car, point, target)?;
            out[slots[0]] = best.value;
            let used = car.network.elements();
            for (e, &slot) in slots.iter().enumerate().skip(1) {
                out[slot] = if used.contains(&e) { best.values[e] } else { 0.0 };
            }
            if verdict.is_ok() && !best.converged {
                verdict = Err(ModelError::Undefined(unconverged));
            } else if verdict.is_ok() && !best.agree {
                verdict = Err(ModelError::Undefined(local));
            }
        }
        verdict
    }

    fn modes(&self, car: &QuarterCar, ws: &mut Workspace, out: &mut Outputs) -> Result<(), ModelError> {
        let m = car.damped_modes(&mut ws.eig)?;
        let [m1, m2] = m.modes;
        put(out, MODES, [m1.zeta, m2.zeta, m1.omega, m2.omega, m1.f_d(), m2.f_d(), m.shape_1, m.shape_2]);
        Ok(())
    }

    fn rms(
        &self,
        setup: &Setup,
        road: &RoadSetup,
        car: &QuarterCar,
        point: RoadPoint,
        ws: &mut Workspace,
        out: &mut Outputs,
    ) -> Result<QuarterCarRms, ModelError> {
        let with_wk = setup.want.any(&[Out::rms_body_acc_wk, Out::comfort]);
        let r = road.quarter_car(car, point, with_wk, &mut ws.road)?;
        self.write_rms(&r, car.total_mass(), with_wk, out);
        Ok(r)
    }

    /// The RMS columns, the dynamic load coefficient, the comfort label and the error.
    fn write_rms(&self, r: &QuarterCarRms, total_mass: f64, with_wk: bool, out: &mut Outputs) {
        let dlc = r.tyre_load / (total_mass * G);
        put(out, RMS, [r.body_acc, r.body_acc_wk, r.tyre_load, r.travel, dlc]);
        if with_wk {
            out[Out::comfort] = comfort_label(r.body_acc_wk) as f64;
        }
        out[Out::rms_error] = r.error;
    }

    fn optimal_dampers(
        &self,
        setup: &Setup,
        road: &RoadSetup,
        car: &QuarterCar,
        point: RoadPoint,
        ws: &mut Workspace,
        out: &mut Outputs,
    ) -> Result<(), ModelError> {
        for (slot, value, target) in [
            (Out::c_min_rms_body_acc, Out::rms_body_acc_min, Target::BodyAcc),
            (Out::c_min_rms_body_acc_wk, Out::rms_body_acc_wk_min, Target::BodyAccWk),
            (Out::c_min_rms_tyre_load, Out::rms_tyre_load_min, Target::TyreLoad),
        ] {
            if setup.want.any(&[slot, value]) {
                let best = road.quarter_car_optimal_damper(car, point, target, &mut ws.road)?;
                (out[slot], out[value]) = (best.x, best.value);
            }
        }
        Ok(())
    }
}
