//! Road statistics tests. Reference values: `reference/errata.md`, "Random road on that
//! car" (the Fig. 10.7 car at c = c_opt, S_g = B s^−2 with B = 1e-6, u = 20 m/s, one-sided),
//! and its closed forms for white road velocity of two-sided intensity q = 2π²Bu.

use super::*;
use crate::study::{Band, Method, Road};
use approx::assert_relative_eq;
use proptest::prelude::*;
use std::f64::consts::PI;

const ROAD: RoadPoint = RoadPoint { b: 1e-6, w: 2.0, u: 20.0 };

fn fig_10_7() -> QuarterCar {
    let car = QuarterCar::new(1000.0, 100.0, 70e3, 1.0, 0.0, 560e3).unwrap();
    car.with_c(car.c_opt())
}

fn setup(band: Band, points: usize, method: Method) -> RoadSetup {
    RoadSetup::new(&Road { band, points, method }, &[2.0])
}

fn rms(setup: &RoadSetup, car: &QuarterCar) -> QuarterCarRms {
    setup.quarter_car(car, ROAD, true, &mut ExactWorkspace::default()).unwrap()
}

/// The errata's closed forms: σ² of body acceleration, tyre load and travel.
fn closed_forms(car: &QuarterCar, road: RoadPoint) -> [f64; 3] {
    let q = 2.0 * PI * PI * road.b * road.u;
    let (ms, mn, k, c, p) = (car.m_s, car.m_n, car.k, car.c, car.p);
    let m = ms + mn;
    let acc = q * (p * c * c + m * k * k) / (2.0 * c * ms * ms);
    let tyre = q * (m * m * p * c * c + m.powi(3) * k * k - 2.0 * k * p * ms * mn * m + p * p * mn * ms * ms)
        / (2.0 * c * ms * ms);
    let travel = q * m / (2.0 * c);
    [acc, tyre, travel]
}

/// Errata: full band (Lyapunov) 0.944459 m/s², 1325.83 N, 0.0057295 m, Wk 0.796211 m/s².
#[test]
fn full_band_exact_values() {
    let r = rms(&setup(Band::Full, 512, Method::Auto), &fig_10_7());
    assert_relative_eq!(r.body_acc, 0.944459, max_relative = 1e-6);
    assert_relative_eq!(r.tyre_load, 1325.83, max_relative = 4e-6);
    assert_relative_eq!(r.travel, 0.0057295, max_relative = 1e-5);
    assert_relative_eq!(r.body_acc_wk, 0.796211, max_relative = 1e-6);
}

/// Errata: over 0.1–100 Hz, 0.94433 m/s², 1301.73 N, 0.00572931 m (band against band).
#[test]
fn band_values() {
    let r = rms(&setup(Band::Hz(0.1, 100.0), 512, Method::Auto), &fig_10_7());
    assert_relative_eq!(r.body_acc, 0.94433, max_relative = 6e-6);
    assert_relative_eq!(r.tyre_load, 1301.73, max_relative = 4e-6);
    assert_relative_eq!(r.travel, 0.00572931, max_relative = 1e-6);
}

/// Lyapunov against the closed forms, and against full-band quadrature (tails included),
/// to 1e-6 — for the plain and the Wk-weighted acceleration.
fn check_exact_against_quadrature(car: &QuarterCar) {
    let exact = rms(&setup(Band::Full, 512, Method::Auto), car);
    let [acc, tyre, travel] = closed_forms(car, ROAD);
    if car.b == 0.0 {
        assert_relative_eq!(exact.body_acc.powi(2), acc, max_relative = 1e-10);
        assert_relative_eq!(exact.tyre_load.powi(2), tyre, max_relative = 1e-10);
        assert_relative_eq!(exact.travel.powi(2), travel, max_relative = 1e-10);
    }
    let quad = rms(&setup(Band::Full, 4096, Method::Quadrature), car);
    assert_relative_eq!(quad.body_acc, exact.body_acc, max_relative = 1e-6);
    assert_relative_eq!(quad.body_acc_wk, exact.body_acc_wk, max_relative = 1e-6);
    assert_relative_eq!(quad.tyre_load, exact.tyre_load, max_relative = 1e-6);
    assert_relative_eq!(quad.travel, exact.travel, max_relative = 1e-6);
}

#[test]
fn exact_against_quadrature_with_inerter() {
    check_exact_against_quadrature(&fig_10_7());
    let car = QuarterCar::new(1000.0, 100.0, 70e3, 6614.0, 80.0, 560e3).unwrap();
    check_exact_against_quadrature(&car);
}

/// The band integral by an independent, slow rule: 4-point Gauss–Legendre on 20 000 panels
/// uniform in f ([`quadrature::reference_integral`]).
fn band_reference(car: &QuarterCar, lo: f64, hi: f64) -> [f64; 3] {
    let integrand = |pick: fn(&crate::models::quarter_car::SquaredGains) -> f64| {
        move |f: f64| pick(&car.squared_gains((TAU * f).powi(2))) * road_psd(ROAD.b, ROAD.w, ROAD.u, f)
    };
    [
        quadrature::reference_integral(integrand(|g| g.body_acc), lo, hi, 20_000),
        quadrature::reference_integral(integrand(|g| g.tyre_load), lo, hi, 20_000),
        quadrature::reference_integral(integrand(|g| g.travel), lo, hi, 20_000),
    ]
}

/// The default setting (512 points) against the independent band integral: 1e-6 relative.
fn check_default_quadrature_accuracy(car: &QuarterCar) {
    let (lo, hi) = (0.5, 80.0);
    let r = setup(Band::Hz(lo, hi), 512, Method::Auto)
        .quarter_car(car, ROAD, false, &mut ExactWorkspace::default())
        .unwrap();
    let [acc, tyre, travel] = band_reference(car, lo, hi);
    assert_relative_eq!(r.body_acc.powi(2), acc, max_relative = 1e-6);
    assert_relative_eq!(r.tyre_load.powi(2), tyre, max_relative = 1e-6);
    assert_relative_eq!(r.travel.powi(2), travel, max_relative = 1e-6);
}

#[test]
fn default_quadrature_accuracy() {
    check_default_quadrature_accuracy(&fig_10_7());
}

/// Errata: the c minimising RMS body acceleration (full band) is 3102.42 N s/m, equal to
/// k √((m_s + m_n)/p); tyre load 6571.05; Wk-weighted body acceleration 1871.57.
#[test]
fn optimal_dampers() {
    let s = setup(Band::Full, 512, Method::Auto);
    let car = fig_10_7();
    let mut ws = ExactWorkspace::default();
    let c_acc = s.quarter_car_optimal_damper(&car, ROAD, Target::BodyAcc, &mut ws).unwrap();
    assert_relative_eq!(c_acc, 3102.42, max_relative = 2e-6);
    assert_relative_eq!(c_acc, car.k * (car.total_mass() / car.p).sqrt(), max_relative = 1e-7);
    let c_tyre = s.quarter_car_optimal_damper(&car, ROAD, Target::TyreLoad, &mut ws).unwrap();
    assert_relative_eq!(c_tyre, 6571.05, max_relative = 2e-6);
    let c_wk = s.quarter_car_optimal_damper(&car, ROAD, Target::BodyAccWk, &mut ws).unwrap();
    assert_relative_eq!(c_wk, 1871.57, max_relative = 3e-6);
}

/// c = 0 and c = ∞: infinite where a resonance is in the band, a number otherwise.
#[test]
fn undamped_and_stuck() {
    let car = fig_10_7();
    let mut ws = ExactWorkspace::default();
    for band in [Band::Full, Band::Hz(0.5, 80.0)] {
        assert!(setup(band, 512, Method::Auto).quarter_car(&car.with_c(0.0), ROAD, true, &mut ws).is_err());
        assert!(setup(band, 512, Method::Auto).quarter_car(&car.with_c(f64::INFINITY), ROAD, true, &mut ws).is_err());
    }
    // ω_c = 3.59 Hz lies outside 5–80 Hz: a finite stuck-damper value, with zero travel
    let r = setup(Band::Hz(5.0, 80.0), 512, Method::Auto)
        .quarter_car(&car.with_c(f64::INFINITY), ROAD, true, &mut ws)
        .unwrap();
    assert!(r.body_acc.is_finite() && r.body_acc > 0.0);
    assert_relative_eq!(r.travel, 0.0);
}

/// An exact value where it does not apply is an error, not a number.
#[test]
fn exact_where_it_does_not_apply() {
    let mut ws = ExactWorkspace::default();
    let s = RoadSetup::new(&Road { band: Band::Full, points: 512, method: Method::Exact }, &[2.5]);
    assert!(s.quarter_car(&fig_10_7(), RoadPoint { w: 2.5, ..ROAD }, false, &mut ws).is_err());
    let s = RoadSetup::new(&Road { band: Band::Full, points: 512, method: Method::Quadrature }, &[5.5]);
    assert!(s.quarter_car(&fig_10_7(), RoadPoint { w: 5.5, ..ROAD }, false, &mut ws).is_err());
}

fn plausible_car() -> impl Strategy<Value = QuarterCar> {
    (400.0..2500.0f64, 0.05..0.2f64, 2e4..2e5f64, 0.4..3.0f64, 0.0..100.0f64, 3.0..12.0f64).prop_map(
        |(m_s, r, k, c, b, pk)| {
            let car = QuarterCar::new(m_s, r * m_s, k, 1.0, b, pk * k).unwrap();
            car.with_c(c * car.c_opt())
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, rng_seed: proptest::test_runner::RngSeed::Fixed(4), ..ProptestConfig::default() })]

    #[test]
    fn prop_exact_against_quadrature(car in plausible_car()) {
        check_exact_against_quadrature(&car);
    }

    #[test]
    fn prop_default_quadrature_accuracy(car in plausible_car()) {
        check_default_quadrature_accuracy(&car);
    }
}
