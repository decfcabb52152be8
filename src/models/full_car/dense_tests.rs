//! The full car through the engine (its adapter, resolution, the symmetric/antisymmetric
//! split and the certified road statistics) against the dense reference model assembled
//! here independently from the elements, on the literal 4×4 input cross-spectral matrix
//! h S hᴴ: every RMS column, each wheel's dlc and the seven damped modes.

use super::FullCarPoints;
use super::spec::{In, Out};
use crate::models::G;
use crate::models::dense::{self, DenseModel, Input, Output};
use crate::road::coherence::Coherence;
use crate::road::{Band, Method, Road, RoadPoint};
use nalgebra::DVector;
use std::f64::consts::TAU;

/// (m_n, k, c, b, p, k_arb) of each wheel of an axle and its bar.
pub(super) type Axle = (f64, f64, f64, f64, f64, f64);

/// The body: (m_s, J_x, J_y, a1, a2, t1, t2).
pub(super) type Body = (f64, f64, f64, f64, f64, f64, f64);

/// The dense full car: w = (z_s, θ, φ, y_fl, y_fr, y_rl, y_rr), each wheel's travel
/// z_s + xθ + yφ − y_j, its tyre on y_j − h_j, each bar on the difference of its axle's
/// travels; input j on track j % 2 (0 left), the rear delayed by l/u; outputs in the order
/// of the RMS columns.
fn dense_full_car(body: Body, front: Axle, rear: Axle, seat: (f64, f64), u: f64) -> DenseModel {
    let (m_s, j_x, j_y, a1, a2, t1, t2) = body;
    let mut d = DenseModel::new(7);
    d.m[(0, 0)] = m_s;
    d.m[(1, 1)] = j_y;
    d.m[(2, 2)] = j_x;
    let corners = [(a1, t1 / 2.0), (a1, -t1 / 2.0), (-a2, t2 / 2.0), (-a2, -t2 / 2.0)];
    let mut travels = Vec::new();
    for (j, (x, y)) in corners.into_iter().enumerate() {
        let (m_n, k, c, b, p, _) = if j < 2 { front } else { rear };
        let mut t = vec![1.0, x, y, 0.0, 0.0, 0.0, 0.0];
        t[3 + j] = -1.0;
        d.m[(3 + j, 3 + j)] = m_n;
        DenseModel::element(&mut d.k, &t, k);
        DenseModel::element(&mut d.c, &t, c);
        DenseModel::element(&mut d.m, &t, b);
        d.k[(3 + j, 3 + j)] += p;
        let mut f = DVector::zeros(7);
        f[3 + j] = p;
        d.inputs.push(Input { f, g: DVector::zeros(7), delay: if j < 2 { 0.0 } else { (a1 + a2) / u } });
        travels.push(t);
    }
    for (axle, k_arb) in [front.5, rear.5].into_iter().enumerate() {
        let diff: Vec<f64> = (0..7).map(|r| travels[2 * axle][r] - travels[2 * axle + 1][r]).collect();
        DenseModel::element(&mut d.k, &diff, k_arb);
    }
    let mut seat_acc = Output::zero(7, 4);
    seat_acc.acc[0] = 1.0;
    seat_acc.acc[1] = -seat.0;
    seat_acc.acc[2] = seat.1;
    let seat_wk = Output { weighted: true, ..seat_acc.clone() };
    let mut pitch = Output::zero(7, 4);
    pitch.acc[1] = 1.0;
    let mut roll = Output::zero(7, 4);
    roll.acc[2] = 1.0;
    d.outputs = vec![seat_acc, seat_wk, pitch, roll];
    for j in 0..4 {
        let p = if j < 2 { front.4 } else { rear.4 };
        let mut tyre = Output::zero(7, 4);
        tyre.disp[3 + j] = p;
        tyre.road[j] = -p;
        d.outputs.push(tyre);
    }
    for t in travels {
        let mut travel = Output::zero(7, 4);
        travel.disp = DVector::from_vec(t);
        d.outputs.push(travel);
    }
    d
}

/// The engine's outputs of one car: (status, outputs).
pub(super) fn engine(
    body: Body,
    front: Axle,
    rear: Axle,
    seat: (f64, f64),
    road: RoadPoint,
    coherence: Coherence,
) -> (crate::table::Status, crate::table::Outputs) {
    let (m_s, j_x, j_y, a1, a2, t1, t2) = body;
    let columns = dense::default_columns(&super::SPEC);
    let config_road = Road { band: Band::Hz(0.5, 80.0), points: 512, method: Method::Auto, rtol: 1e-8 };
    let config = dense::road_config(&columns, &config_road, road.w);
    let mut v = [f64::NAN; crate::models::MAX_INPUTS];
    let given = [
        (In::m_s, m_s),
        (In::J_x, j_x),
        (In::J_y, j_y),
        (In::a1, a1),
        (In::a2, a2),
        (In::t1, t1),
        (In::t2, t2),
        (In::m_n1, front.0),
        (In::k1, front.1),
        (In::c1, front.2),
        (In::b1, front.3),
        (In::p1, front.4),
        (In::k_arb1, front.5),
        (In::m_n2, rear.0),
        (In::k2, rear.1),
        (In::c2, rear.2),
        (In::b2, rear.3),
        (In::p2, rear.4),
        (In::k_arb2, rear.5),
        (In::x_seat, seat.0),
        (In::y_seat, seat.1),
        (In::u, road.u),
        (In::B, road.b),
        (In::w, road.w),
        (In::coherence, coherence as usize as f64),
    ];
    for (slot, value) in given {
        v[slot] = value;
    }
    dense::evaluate(&FullCarPoints::new(&config), &mut v)
}

/// Every RMS column against the reference on `coherence`, then the modes.
fn check(body: Body, front: Axle, rear: Axle, seat: (f64, f64), road: RoadPoint, coherence: Coherence) {
    let (status, out) = engine(body, front, rear, seat, road, coherence);
    assert!(status.is_ok(), "{status:?}");
    let d = dense_full_car(body, front, rear, seat, road.u);
    let track = body.5;
    let gamma = |f: f64| coherence.gamma(f / road.u, track, road.w);
    let var = d.variances_on_tracks(road, 0.5, 80.0, &[0, 1, 0, 1], &gamma);
    let rms: Vec<f64> = var.iter().map(|x| x.sqrt()).collect();
    let columns = [
        Out::rms_seat_acc,
        Out::rms_seat_acc_wk,
        Out::rms_pitch_acc,
        Out::rms_roll_acc,
        Out::rms_tyre_load_fl,
        Out::rms_tyre_load_fr,
        Out::rms_tyre_load_rl,
        Out::rms_tyre_load_rr,
        Out::rms_travel_fl,
        Out::rms_travel_fr,
        Out::rms_travel_rl,
        Out::rms_travel_rr,
    ];
    let mut pairs: Vec<(&str, f64, f64)> = Vec::new();
    for (r, slot) in columns.into_iter().enumerate() {
        let want = rms[r];
        if slot == Out::rms_roll_acc && coherence == Coherence::Identical {
            // no roll on one profile: exactly zero here, rounding (of either sign) in the
            // reference
            assert!(out[slot].abs() < f64::MIN_POSITIVE, "{}", out[slot]);
            assert!(var[r].abs() < 1e-14 * var[2], "reference roll variance {:e}", var[r]);
            continue;
        }
        pairs.push((slot.name(), out[slot], want));
    }
    let (m_s, _, _, a1, a2, ..) = body;
    let l = a1 + a2;
    let load = [(m_s * a2 / (2.0 * l) + front.0) * G, (m_s * a1 / (2.0 * l) + rear.0) * G];
    for (j, slot) in [Out::dlc_fl, Out::dlc_fr, Out::dlc_rl, Out::dlc_rr].into_iter().enumerate() {
        pairs.push((slot.name(), out[slot], rms[4 + j] / load[j / 2]));
    }
    // certified variances within 1e-8, so RMS within 0.5e-8 (and the reference ~1e-12)
    dense::compare(&pairs, 0.6e-8)
        .unwrap_or_else(|e| panic!("{body:?} {front:?} {rear:?} {road:?} {coherence:?}:\n{e}"));
    let f_d = [Out::f_d1, Out::f_d2, Out::f_d3, Out::f_d4, Out::f_d5, Out::f_d6, Out::f_d7];
    let zeta = [Out::zeta_1, Out::zeta_2, Out::zeta_3, Out::zeta_4, Out::zeta_5, Out::zeta_6, Out::zeta_7];
    let modes = d.modes();
    assert_eq!(modes.len(), 7);
    let mut pairs = Vec::new();
    for (j, mu) in modes.iter().enumerate() {
        pairs.push((f_d[j].name(), out[f_d[j]], mu.im / TAU));
        pairs.push((zeta[j].name(), out[zeta[j]], -mu.re / mu.norm()));
    }
    dense::compare(&pairs, 1e-8).unwrap_or_else(|e| panic!("modes:\n{e}"));
}

/// A mid-size car (1400 kg, tracks 1.55/1.53 m) with bars, an off-centre seat and a front
/// inerter, on each coherence; light damping at low speed; a heavier car on a w = 2.4 road.
#[test]
fn full_car_against_the_dense_reference() {
    let body = (1400.0, 520.0, 2100.0, 1.2, 1.5, 1.55, 1.53);
    let front = (38.0, 24000.0, 1900.0, 6.0, 220e3, 15000.0);
    let rear = (34.0, 21000.0, 1700.0, 0.0, 220e3, 6000.0);
    let seat = (0.1, 0.37);
    let c_road = RoadPoint { b: 2.56e-6, w: 2.0, u: 25.0 };
    for coherence in [Coherence::Isotropic, Coherence::Independent, Coherence::Identical] {
        check(body, front, rear, seat, c_road, coherence);
    }
    let light = |a: Axle| (a.0, a.1, 0.05 * a.2, a.3, a.4, a.5);
    check(body, light(front), light(rear), seat, RoadPoint { u: 8.0, ..c_road }, Coherence::Isotropic);
    let heavy = (2100.0, 900.0, 3800.0, 1.45, 1.55, 1.62, 1.64);
    let front = (55.0, 42000.0, 3600.0, 0.0, 300e3, 0.0);
    let rear = (60.0, 48000.0, 3300.0, 12.0, 320e3, 25000.0);
    check(heavy, front, rear, (-0.6, -0.4), RoadPoint { b: 2.56e-6, w: 2.4, u: 30.0 }, Coherence::Isotropic);
}

/// The frequency-response evaluator (the `_s` and `_a` gains of the table) against the
/// dense model driven by the left track alone (h_l = 1, h_r = 0, so s = a = ½): every
/// output of every wheel, magnitude and phase, which the RMS values (sums of |H_s|² and
/// |H_a|²) cannot see.
#[test]
fn frequency_responses_against_the_dense_reference() {
    use super::FullCar;
    use crate::models::half_car::Axle as Wheel;
    use nalgebra::Complex;
    let body = (1400.0, 520.0, 2100.0, 1.2, 1.5, 1.55, 1.53);
    let front = (38.0, 24000.0, 1900.0, 6.0, 220e3, 15000.0);
    let rear = (34.0, 21000.0, 1700.0, 0.0, 220e3, 6000.0);
    let (seat, u) = ((0.1, 0.37), 20.0);
    let wheel = |a: Axle| Wheel { m_n: a.0, k: a.1, c: a.2, b: a.3, p: a.4 };
    let car = FullCar {
        m_s: body.0,
        j_x: body.1,
        j_y: body.2,
        a1: body.3,
        a2: body.4,
        t1: body.5,
        t2: body.6,
        front: wheel(front),
        rear: wheel(rear),
        k_arb: [front.5, rear.5],
        x_seat: seat.0,
        y_seat: seat.1,
    }
    .validated()
    .unwrap();
    let d = dense_full_car(body, front, rear, seat, u);
    let frf = car.frf();
    for omega in [2.0, 7.5, 9.0, 30.0, 70.0, 400.0] {
        let reference = d.input_gains(omega);
        let g = frf.delayed(omega, car.l() / u);
        let x = Complex::new(-omega * omega, 0.0);
        let (seat_s, seat_a) = g.seat(seat.1);
        // tyre loads: the engine's p(h − y), the reference's p y − p h
        let half = 0.5;
        let engine = [
            (seat_s + seat_a) * x * half,
            (seat_s + seat_a) * x * half,
            g.s.theta * x * half,
            g.a.phi * x * half,
            -(g.s.tyre_load[0] * 0.5 + g.a.tyre_load[0]) * half,
            -(g.s.tyre_load[0] * 0.5 - g.a.tyre_load[0]) * half,
            -(g.s.tyre_load[1] * 0.5 + g.a.tyre_load[1]) * half,
            -(g.s.tyre_load[1] * 0.5 - g.a.tyre_load[1]) * half,
            (g.s.travel[0] + g.a.travel[0]) * half,
            (g.s.travel[0] - g.a.travel[0]) * half,
            (g.s.travel[1] + g.a.travel[1]) * half,
            (g.s.travel[1] - g.a.travel[1]) * half,
        ];
        for (r, got) in engine.iter().enumerate() {
            // the left wheels' inputs, fl and rl
            let want = reference[r][0] + reference[r][2];
            let scale = reference[r].iter().map(|z| z.norm()).fold(0.0, f64::max);
            assert!((got - want).norm() <= 1e-10 * scale, "output {r} at {omega} rad/s: {got} against {want}");
        }
    }
}
