//! The half car through the engine (its adapter, resolution and certified road statistics)
//! against the dense reference model assembled here independently from the elements:
//! every RMS column, the dynamic load coefficients and the four damped modes.

use super::HalfCarPoints;
use super::spec::{In, Out};
use crate::models::G;
use crate::models::dense::{self, DenseModel, Input, Output};
use crate::road::{Band, Method, Road, RoadPoint};
use nalgebra::DVector;
use std::f64::consts::TAU;

/// (m_n, k, c, b, p) of an axle.
pub(super) type Axle = (f64, f64, f64, f64, f64);

/// The dense half car: w = (z_s, θ, y1, y2), the travels t_iᵀw, the tyres on y_i − h_i,
/// the rear wheel path delayed by l/u; outputs in the order of the RMS columns.
pub(super) fn dense_half_car(body: (f64, f64, f64, f64), front: Axle, rear: Axle, x_seat: f64, u: f64) -> DenseModel {
    let (m_s, j_y, a1, a2) = body;
    let mut d = DenseModel::new(4);
    d.m[(0, 0)] = m_s;
    d.m[(1, 1)] = j_y;
    let t = [[1.0, a1, -1.0, 0.0], [1.0, -a2, 0.0, -1.0]];
    for (i, (m_n, k, c, b, p)) in [front, rear].into_iter().enumerate() {
        d.m[(2 + i, 2 + i)] = m_n;
        DenseModel::element(&mut d.k, &t[i], k);
        DenseModel::element(&mut d.c, &t[i], c);
        DenseModel::element(&mut d.m, &t[i], b);
        d.k[(2 + i, 2 + i)] += p;
        let mut f = DVector::zeros(4);
        f[2 + i] = p;
        d.inputs.push(Input { f, g: DVector::zeros(4), delay: if i == 0 { 0.0 } else { (a1 + a2) / u } });
    }
    let mut seat = Output::zero(4, 2);
    seat.acc[0] = 1.0;
    seat.acc[1] = -x_seat;
    let seat_wk = Output { weighted: true, ..seat.clone() };
    let mut pitch = Output::zero(4, 2);
    pitch.acc[1] = 1.0;
    d.outputs = vec![seat, seat_wk, pitch];
    for (i, p) in [front.4, rear.4].into_iter().enumerate() {
        let mut tyre = Output::zero(4, 2);
        tyre.disp[2 + i] = p;
        tyre.road[i] = -p;
        d.outputs.push(tyre);
    }
    for row in t {
        let mut travel = Output::zero(4, 2);
        travel.disp = DVector::from_column_slice(&row);
        d.outputs.push(travel);
    }
    d
}

fn check(body: (f64, f64, f64, f64), front: Axle, rear: Axle, x_seat: f64, road: RoadPoint) {
    let (m_s, j_y, a1, a2) = body;
    let columns = dense::default_columns(&super::SPEC);
    let config_road = Road { band: Band::Hz(0.5, 80.0), points: 512, method: Method::Auto, rtol: 1e-8 };
    let config = dense::road_config(&columns, &config_road, road.w);
    let mut v = [f64::NAN; crate::models::MAX_INPUTS];
    for (slot, value) in [
        (In::m_s, m_s),
        (In::J_y, j_y),
        (In::a1, a1),
        (In::a2, a2),
        (In::m_n1, front.0),
        (In::k1, front.1),
        (In::c1, front.2),
        (In::b1, front.3),
        (In::p1, front.4),
        (In::m_n2, rear.0),
        (In::k2, rear.1),
        (In::c2, rear.2),
        (In::b2, rear.3),
        (In::p2, rear.4),
        (In::x_seat, x_seat),
        (In::u, road.u),
        (In::B, road.b),
        (In::w, road.w),
    ] {
        v[slot] = value;
    }
    let (status, out) = dense::evaluate(&HalfCarPoints::new(&config), &mut v);
    assert!(status.is_ok(), "{status:?}");
    let d = dense_half_car(body, front, rear, x_seat, road.u);
    let var = d.variances(road, 0.5, 80.0);
    let l = a1 + a2;
    let static_load = [(m_s * a2 / l + front.0) * G, (m_s * a1 / l + rear.0) * G];
    let rms: Vec<f64> = var.iter().map(|x| x.sqrt()).collect();
    let mut pairs: Vec<(&str, f64, f64)> = [
        Out::rms_seat_acc,
        Out::rms_seat_acc_wk,
        Out::rms_pitch_acc,
        Out::rms_tyre_load_1,
        Out::rms_tyre_load_2,
        Out::rms_travel_1,
        Out::rms_travel_2,
    ]
    .into_iter()
    .zip(&rms)
    .map(|(slot, &want)| (slot.name(), out[slot], want))
    .collect();
    pairs.push(("dlc_1", out[Out::dlc_1], rms[3] / static_load[0]));
    pairs.push(("dlc_2", out[Out::dlc_2], rms[4] / static_load[1]));
    // certified variances within 1e-8, so RMS within 0.5e-8 (and the reference ~1e-12)
    dense::compare(&pairs, 0.6e-8).unwrap_or_else(|e| panic!("{body:?} {front:?} {rear:?} {road:?}:\n{e}"));
    let modes = d.modes();
    let mut pairs = Vec::new();
    for (j, mu) in modes.iter().enumerate() {
        let f_d = [Out::f_d1, Out::f_d2, Out::f_d3, Out::f_d4][j];
        let zeta = [Out::zeta_1, Out::zeta_2, Out::zeta_3, Out::zeta_4][j];
        pairs.push((f_d.name(), out[f_d], mu.im / TAU));
        pairs.push((zeta.name(), out[zeta], -mu.re / mu.norm()));
    }
    dense::compare(&pairs, 1e-8).unwrap_or_else(|e| panic!("modes:\n{e}"));
}

/// The book's car with two inerters, normal and light damping, high and low speed, and an
/// unequal, heavier car: every RMS column, the dlc and the damped modes.
#[test]
fn half_car_against_the_dense_reference() {
    let body = (1000.0, 1620.0, 1.2, 1.5);
    for (c_scale, u) in [(1.0, 25.0), (0.05, 25.0), (1.0, 3.0), (0.3, 12.0)] {
        let front = (45.0, 31500.0, 2900.0 * c_scale, 0.0, 260e3);
        let rear = (40.0, 28000.0, 2600.0 * c_scale, 8.0, 250e3);
        check(body, front, rear, -0.3, RoadPoint { b: 1e-6, w: 2.0, u });
    }
    let front = (60.0, 52000.0, 4100.0, 15.0, 300e3);
    let rear = (75.0, 61000.0, 3900.0, 0.0, 320e3);
    check((1800.0, 3100.0, 1.4, 1.6), front, rear, 0.4, RoadPoint { b: 2.56e-6, w: 2.4, u: 30.0 });
}
