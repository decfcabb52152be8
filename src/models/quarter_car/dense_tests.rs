//! The quarter car through the engine (adapter, resolution, certified road statistics)
//! against the dense reference model assembled here from Fig. 10.4's elements: the RMS
//! columns (plain and Wk-weighted), the dlc and the two damped modes.

use super::QuarterCarPoints;
use super::spec::{In, Out};
use crate::models::dense::{self, DenseModel, Input, Output};
use crate::road::{Band, Method, Road, RoadPoint};
use nalgebra::DVector;
use std::f64::consts::TAU;

/// w = (z, y): the suspension (k, c, b) on z − y, the tyre p on y − h.
fn dense_quarter_car(m_s: f64, m_n: f64, k: f64, c: f64, b: f64, p: f64) -> DenseModel {
    let mut d = DenseModel::new(2);
    d.m[(0, 0)] = m_s;
    d.m[(1, 1)] = m_n;
    let t = [1.0, -1.0];
    DenseModel::element(&mut d.k, &t, k);
    DenseModel::element(&mut d.c, &t, c);
    DenseModel::element(&mut d.m, &t, b);
    d.k[(1, 1)] += p;
    d.inputs.push(Input { f: DVector::from_column_slice(&[0.0, p]), g: DVector::zeros(2), delay: 0.0 });
    let mut acc = Output::zero(2, 1);
    acc.acc[0] = 1.0;
    let acc_wk = Output { weighted: true, ..acc.clone() };
    let mut tyre = Output::zero(2, 1);
    tyre.disp[1] = p;
    tyre.road[0] = -p;
    let mut travel = Output::zero(2, 1);
    travel.disp = DVector::from_column_slice(&t);
    d.outputs = vec![acc, acc_wk, tyre, travel];
    d
}

fn check(car: [f64; 6], road: RoadPoint, band: (f64, f64)) {
    let [m_s, m_n, k, c, b, p] = car;
    let columns = dense::default_columns(&super::SPEC);
    let config_road = Road { band: Band::Hz(band.0, band.1), points: 512, method: Method::Auto, rtol: 1e-8 };
    let config = dense::road_config(&columns, &config_road, road.w);
    let mut v = [f64::NAN; crate::models::MAX_INPUTS];
    for (slot, value) in [
        (In::m_s, m_s),
        (In::m_n, m_n),
        (In::k, k),
        (In::c, c),
        (In::b, b),
        (In::p, p),
        (In::u, road.u),
        (In::B, road.b),
        (In::w, road.w),
    ] {
        v[slot] = value;
    }
    let (status, out) = dense::evaluate(&QuarterCarPoints::new(&config), &mut v);
    assert!(status.is_ok(), "{car:?}: {status:?}");
    let d = dense_quarter_car(m_s, m_n, k, c, b, p);
    let rms: Vec<f64> = d.variances(road, band.0, band.1).iter().map(|x| x.sqrt()).collect();
    let mut pairs: Vec<(&str, f64, f64)> =
        [Out::rms_body_acc, Out::rms_body_acc_wk, Out::rms_tyre_load, Out::rms_travel]
            .into_iter()
            .zip(&rms)
            .map(|(slot, &want)| (slot.name(), out[slot], want))
            .collect();
    pairs.push(("dlc", out[Out::dlc], rms[2] / ((m_s + m_n) * crate::models::G)));
    let modes = d.modes();
    for (j, mu) in modes.iter().enumerate() {
        let [f_d, zeta, omega] = [[Out::f_d1, Out::zeta_1, Out::omega_1], [Out::f_d2, Out::zeta_2, Out::omega_2]][j];
        pairs.push((f_d.name(), out[f_d], mu.im / TAU));
        pairs.push((zeta.name(), out[zeta], -mu.re / mu.norm()));
        pairs.push((omega.name(), out[omega], mu.norm()));
    }
    dense::compare(&pairs, 0.6e-8).unwrap_or_else(|e| panic!("{car:?} {road:?} {band:?}:\n{e}"));
}

/// The Fig. 10.7 car at c_opt and at a light damping, with and without inerter, on w = 2
/// (partial fractions) and w ≠ 2 (adaptive quadrature) roads.
#[test]
fn quarter_car_against_the_dense_reference() {
    let c_opt = super::c_opt(1000.0, 70e3, 560e3);
    for (c, b) in [(c_opt, 0.0), (0.02 * c_opt, 0.0), (c_opt, 40.0), (0.1 * c_opt, 90.0)] {
        for road in [RoadPoint { b: 1e-6, w: 2.0, u: 20.0 }, RoadPoint { b: 1e-6, w: 2.5, u: 30.0 }] {
            check([1000.0, 100.0, 70e3, c, b, 560e3], road, (0.5, 80.0));
        }
    }
}
