//! Road statistics tests. Reference values: `reference/errata.md`, "Random road on that
//! car" (the Fig. 10.7 car at c = c_opt, S_g = B s^−2 with B = 1e-6, u = 20 m/s, one-sided),
//! and its closed forms for white road velocity of two-sided intensity q = 2π²Bu; and, for
//! the certified accuracy, an independent band integral (8-point Gauss–Legendre on panels
//! of a quarter of the lightest damping ratio in ln f, [`quadrature::reference_log`]).

use super::*;
use crate::models::ModelError;
use crate::models::network::{ELEMENTS, Network};
use crate::models::quarter_car::{LayoutCar, QuarterCar};
use crate::numeric::EigenWorkspace;
use crate::road::certified::*;
use crate::road::*;
use approx::assert_relative_eq;
use proptest::prelude::*;
use std::f64::consts::{PI, TAU};

const ROAD: RoadPoint = RoadPoint { b: 1e-6, w: 2.0, u: 20.0 };
const RTOL: f64 = 1e-8;

fn fig_10_7() -> QuarterCar {
    let car = QuarterCar::new(1000.0, 100.0, 70e3, 1.0, 0.0, 560e3).unwrap();
    car.with_c(car.c_opt())
}

fn setup(band: Band, points: usize, method: Method) -> RoadSetup {
    setup_w(band, points, method, 2.0)
}

fn setup_w(band: Band, points: usize, method: Method, w: f64) -> RoadSetup {
    RoadSetup::new(&Road { band, points, method, rtol: RTOL }, &[w])
}

fn rms(setup: &RoadSetup, car: &QuarterCar) -> QuarterCarRms {
    setup.quarter_car(car, ROAD, true, &mut RoadWorkspace::default()).unwrap()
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
    assert!(r.error < 1e-12, "{}", r.error);
    let [acc, tyre, travel] = closed_forms(&fig_10_7(), ROAD);
    assert_relative_eq!(r.body_acc.powi(2), acc, max_relative = 1e-12);
    assert_relative_eq!(r.tyre_load.powi(2), tyre, max_relative = 1e-12);
    assert_relative_eq!(r.travel.powi(2), travel, max_relative = 1e-12);
}

/// Errata: over 0.1–100 Hz, 0.94433 m/s², 1301.73 N, 0.00572931 m (band against band).
#[test]
fn band_values() {
    let r = rms(&setup(Band::Hz(0.1, 100.0), 512, Method::Auto), &fig_10_7());
    assert_relative_eq!(r.body_acc, 0.94433, max_relative = 6e-6);
    assert_relative_eq!(r.tyre_load, 1301.73, max_relative = 4e-6);
    assert_relative_eq!(r.travel, 0.00572931, max_relative = 1e-6);
}

/// The partial fractions over a band tend to the Lyapunov full band as the band widens,
/// Wk-weighted acceleration included.
#[test]
fn band_closed_form_tends_to_the_full_band() {
    for car in [fig_10_7(), QuarterCar::new(1000.0, 100.0, 70e3, 300.0, 80.0, 560e3).unwrap()] {
        let full = rms(&setup(Band::Full, 512, Method::Auto), &car);
        let mut last = f64::INFINITY;
        for k in [1, 2, 3, 5, 8, 12] {
            let r = rms(&setup(Band::Hz(10f64.powi(-k), 10f64.powi(k)), 512, Method::Exact), &car);
            let gap = [
                (r.body_acc, full.body_acc),
                (r.body_acc_wk, full.body_acc_wk),
                (r.tyre_load, full.tyre_load),
                (r.travel, full.travel),
            ]
            .iter()
            .map(|(a, b)| (1.0 - a / b).abs())
            .fold(0.0, f64::max);
            assert!(gap < last || gap < 1e-12, "10^±{k}: {gap} after {last}");
            last = gap;
        }
        assert!(last < 1e-9, "the widest band is within 1e-9 of the full band: {last}");
    }
}

/// Lightly damped outside the band: the full band with the fixed grid and tails agrees.
#[test]
fn exact_against_full_band_quadrature_with_inerter() {
    for car in [fig_10_7(), QuarterCar::new(1000.0, 100.0, 70e3, 6614.0, 80.0, 560e3).unwrap()] {
        let exact = rms(&setup(Band::Full, 512, Method::Auto), &car);
        let quad = rms(&setup(Band::Full, 4096, Method::Quadrature), &car);
        assert_relative_eq!(quad.body_acc, exact.body_acc, max_relative = 1e-6);
        assert_relative_eq!(quad.body_acc_wk, exact.body_acc_wk, max_relative = 1e-6);
        assert_relative_eq!(quad.tyre_load, exact.tyre_load, max_relative = 1e-6);
        assert_relative_eq!(quad.travel, exact.travel, max_relative = 1e-6);
    }
}

/// The smallest damping ratio of a set of poles (in the upper half plane).
fn zeta_min(poles: &[nalgebra::Complex<f64>]) -> f64 {
    poles.iter().filter(|p| p.im > 0.0).map(|p| -p.re / p.norm()).fold(1.0, f64::min)
}

/// Every RMS of a quarter car within `rtol` of the reference, and the estimate saying so.
fn check_quarter_car(car: &QuarterCar, road: RoadPoint, lo: f64, hi: f64) -> Result<(), TestCaseError> {
    let s = setup_w(Band::Hz(lo, hi), 512, Method::Auto, road.w);
    let r = s.quarter_car(car, road, true, &mut RoadWorkspace::default()).unwrap();
    let a = crate::models::quarter_car::characteristic_polynomial(car);
    let zeta = zeta_min(&crate::numeric::roots::quartic(a).unwrap().roots);
    let p = car.p;
    let want = quadrature::reference_variances(
        |w| {
            let g = car.squared_gains(w * w);
            [g.body_acc, g.body_acc, g.tyre_load, g.travel]
        },
        [false, true, false, false],
        road,
        lo,
        hi,
        zeta,
    );
    let got = [r.body_acc, r.body_acc_wk, r.tyre_load, r.travel].map(|x| x * x);
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        prop_assert!((g / w - 1.0).abs() <= RTOL, "response {i}: {g} vs {w} (ζ = {zeta}, p = {p}, c = {})", car.c);
    }
    prop_assert!(r.error <= 0.5 * RTOL, "estimate {} above rtol for ζ = {zeta}", r.error);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 40, rng_seed: proptest::test_runner::RngSeed::Fixed(14), ..ProptestConfig::default() })]

    /// Random cars with ζ from 1e-3 to beyond 1, with and without inerter, random bands,
    /// w = 2 (partial fractions) and w ≠ 2 (adaptive quadrature).
    #[test]
    fn quarter_car_certified(
        m_s in 300.0..2500.0f64, r in 0.04..0.25f64, k in 1e4..3e5f64, lc in -2.7..0.8f64,
        b in prop_oneof![Just(0.0), 0.0..300.0f64], pk in 1.5..15.0f64,
        lo in 0.1..2.0f64, hi in 15.0..200.0f64, w in prop_oneof![Just(2.0), 1.5..3.5f64],
    ) {
        let car = QuarterCar::new(m_s, r * m_s, k, 1.0, b, pk * k).unwrap();
        let car = car.with_c(10f64.powf(lc) * car.c_opt());
        check_quarter_car(&car, RoadPoint { w, ..ROAD }, lo, hi)?;
    }
}

/// The case: k = 77.5 kN/m, c = 200 N s/m (ζ1 = 0.011), off by 0.9 % on the old
/// 512-point grid; and a ζ = 1e-3 car whose resonance sits exactly on the band's edge.
#[test]
fn lightly_damped_cars() {
    let car = QuarterCar::new(1000.0, 100.0, 77.5e3, 200.0, 0.0, 560e3).unwrap();
    check_quarter_car(&car, ROAD, 0.5, 80.0).unwrap();
    let light = QuarterCar::new(1000.0, 100.0, 70e3, 8.3, 0.0, 560e3).unwrap();
    let [w1, _] = light.undamped_omegas();
    check_quarter_car(&light, ROAD, w1 / TAU, 80.0).unwrap();
    check_quarter_car(&light, RoadPoint { w: 2.7, ..ROAD }, 0.3, w1 / TAU).unwrap();
}

fn layout_values(pairs: &[(&str, f64)]) -> [f64; ELEMENTS.len()] {
    let mut v = [0.0; ELEMENTS.len()];
    for (name, value) in pairs {
        v[ELEMENTS.iter().position(|e| e == name).unwrap()] = *value;
    }
    v
}

/// Layouts: an inerter in series with a damper (the ζ = 0.005 body mode), and a
/// Maxwell branch, against the reference for w = 2 and w ≠ 2.
#[test]
fn layouts_certified() {
    let cases = [
        ("k | (c_s - b_s)", layout_values(&[("k", 70e3), ("c_s", 8000.0), ("b_s", 80.0)])),
        (
            "k | (c_s - b_s) | (c_n - b_n)",
            layout_values(&[("k", 70e3), ("c_s", 3000.0), ("b_s", 40.0), ("c_n", 900.0), ("b_n", 15.0)]),
        ),
        (
            "k | c | ((k_s | c_s) - b_s)",
            layout_values(&[("k", 70e3), ("c", 3000.0), ("k_s", 30e3), ("c_s", 2000.0), ("b_s", 50.0)]),
        ),
    ];
    for (text, values) in cases {
        let net = Network::parse(text).unwrap();
        let car = LayoutCar::new(1000.0, 100.0, 560e3, &net, values).unwrap();
        let roots = car.characteristic_roots(&mut EigenWorkspace::new(4)).unwrap();
        let zeta = zeta_min(&roots.roots[..roots.n]);
        let spectrum = car.spectrum();
        for w in [2.0, 2.6] {
            let road = RoadPoint { w, ..ROAD };
            let s = setup_w(Band::Hz(0.5, 80.0), 512, Method::Auto, w);
            let r = s.layout_car(&car, road, true, &mut EigenWorkspace::new(4), &mut RoadWorkspace::default()).unwrap();
            let want = quadrature::reference_variances(
                |om| {
                    let [a, t, tr] = spectrum.squared_gains(om);
                    [a, a, t, tr]
                },
                [false, true, false, false],
                road,
                0.5,
                80.0,
                zeta,
            );
            let got = [r.body_acc, r.body_acc_wk, r.tyre_load, r.travel].map(|x| x * x);
            for (g, w) in got.iter().zip(want) {
                assert!((g / w - 1.0).abs() <= RTOL, "{text}: {g} vs {w} (ζ = {zeta})");
            }
            assert!(r.error <= 0.5 * RTOL, "{text}: estimate {}", r.error);
        }
    }
}

/// A spectrum whose poles nearly coincide: the partial fractions cancel, their estimate
/// says so, and the adaptive quadrature still certifies the value.
#[test]
fn coalescing_poles_fall_back_to_quadrature() {
    use nalgebra::Complex;
    struct Twin(Complex<f64>, Complex<f64>);
    impl Spectrum<1> for Twin {
        fn poles(&self, out: &mut Poles) -> Result<(), ModelError> {
            out.reset(1.0);
            for p in [self.0, self.0.conj(), self.1, self.1.conj()] {
                out.push(p, 4.0 * f64::EPSILON);
            }
            Ok(())
        }
        fn rational(&self) -> bool {
            true
        }
        fn velocity_products(&self, s: Complex<f64>) -> Option<[Complex<f64>; 1]> {
            Some([s * 1e4 * (-s * 1e4)])
        }
        fn squared_gains(&self, omega: f64) -> [f64; 1] {
            let s = Complex::new(0.0, omega);
            let d = (s - self.0) * (s - self.0.conj()) * (s - self.1) * (s - self.1.conj());
            // the response to road velocity, times Ω² for road displacement
            [(1e4 / d.norm()).powi(2) * omega.powi(4)]
        }
    }
    let p = Complex::new(-0.4, 20.0);
    let twin = Twin(p, p * (1.0 + 1e-7));
    let s = setup(Band::Hz(0.5, 80.0), 512, Method::Auto);
    let request = Request { wanted: [true], weighted: [false] };
    let v = s.variances(&twin, ROAD, request, &mut RoadWorkspace::default()).unwrap();
    let want = quadrature::reference_variances(|om| twin.squared_gains(om), [false], ROAD, 0.5, 80.0, 0.02);
    assert!((v.value[0] / want[0] - 1.0).abs() <= RTOL, "{} vs {}", v.value[0], want[0]);
    assert!(v.error[0] <= RTOL * v.value[0]);
}

/// c = 0 and c = ∞: infinite where a resonance is in the band, a number otherwise.
#[test]
fn undamped_and_stuck() {
    let car = fig_10_7();
    let mut ws = RoadWorkspace::default();
    for band in [Band::Full, Band::Hz(0.5, 80.0)] {
        for c in [0.0, f64::INFINITY] {
            let r = setup(band, 512, Method::Auto).quarter_car(&car.with_c(c), ROAD, true, &mut ws).unwrap();
            assert!(r.infinite(), "c = {c}: {r:?}");
            assert!(r.body_acc.is_infinite() && r.body_acc > 0.0);
        }
    }
    // ω_c = 3.59 Hz lies outside 5–80 Hz: a finite, certified stuck-damper value, zero travel
    let r = setup(Band::Hz(5.0, 80.0), 512, Method::Auto)
        .quarter_car(&car.with_c(f64::INFINITY), ROAD, true, &mut ws)
        .unwrap();
    assert!(r.body_acc.is_finite() && r.body_acc > 0.0 && !r.infinite());
    assert_relative_eq!(r.travel, 0.0);
    assert!(r.error <= 0.5 * RTOL);
    // and the undamped car between its modes (1.25 and 12.6 Hz): finite
    let r = setup(Band::Hz(2.0, 10.0), 512, Method::Auto).quarter_car(&car.with_c(0.0), ROAD, true, &mut ws).unwrap();
    assert!(r.body_acc.is_finite() && r.error <= 0.5 * RTOL, "{r:?}");
}

/// A deliberately coarse fixed grid on a lightly damped car says it is not within rtol;
/// a fine one on a well-damped car is, and its estimate covers its true error.
#[test]
fn fixed_grid_estimates_its_error() {
    let light = QuarterCar::new(1000.0, 100.0, 77.5e3, 200.0, 0.0, 560e3).unwrap();
    let mut ws = RoadWorkspace::default();
    let coarse = setup(Band::Hz(0.5, 80.0), 64, Method::Quadrature).quarter_car(&light, ROAD, true, &mut ws).unwrap();
    assert!(coarse.error > 0.5 * RTOL, "{coarse:?}");
    let exact = setup(Band::Hz(0.5, 80.0), 512, Method::Auto).quarter_car(&light, ROAD, true, &mut ws).unwrap();
    let true_error = (coarse.tyre_load / exact.tyre_load - 1.0).abs();
    assert!(coarse.error >= true_error, "estimate {} below the true error {true_error}", coarse.error);
    let car = fig_10_7();
    let fine = setup(Band::Hz(0.5, 80.0), 2048, Method::Quadrature).quarter_car(&car, ROAD, true, &mut ws).unwrap();
    let exact = setup(Band::Hz(0.5, 80.0), 512, Method::Auto).quarter_car(&car, ROAD, true, &mut ws).unwrap();
    assert!(fine.error <= 0.5 * RTOL, "{fine:?}");
    for (a, b) in
        [(fine.body_acc, exact.body_acc), (fine.tyre_load, exact.tyre_load), (fine.body_acc_wk, exact.body_acc_wk)]
    {
        assert!((a / b - 1.0).abs() <= fine.error.max(1e-14), "{a} vs {b}, estimate {}", fine.error);
    }
}

/// Errata: the c minimising RMS body acceleration (full band) is 3102.42 N s/m, equal to
/// k √((m_s + m_n)/p); tyre load 6571.05; Wk-weighted body acceleration 1871.57.
#[test]
fn optimal_dampers() {
    let s = setup(Band::Full, 512, Method::Auto);
    let car = fig_10_7();
    let mut ws = RoadWorkspace::default();
    let acc = s.quarter_car_optimal_damper(&car, ROAD, Target::BodyAcc, &mut ws).unwrap();
    let c_acc = acc.x;
    assert_relative_eq!(c_acc, 3102.42, max_relative = 2e-6);
    // the value reached is the RMS there, and no damping does better
    let at = |c: f64, ws: &mut RoadWorkspace| s.quarter_car(&car.with_c(c), ROAD, false, ws).unwrap().body_acc;
    assert_relative_eq!(acc.value, at(c_acc, &mut ws), max_relative = 1e-12);
    assert!(acc.value < at(c_acc * 1.01, &mut ws) && acc.value < at(c_acc / 1.01, &mut ws));
    assert_relative_eq!(c_acc, car.k * (car.total_mass() / car.p).sqrt(), max_relative = 1e-7);
    let c_tyre = s.quarter_car_optimal_damper(&car, ROAD, Target::TyreLoad, &mut ws).unwrap().x;
    assert_relative_eq!(c_tyre, 6571.05, max_relative = 2e-6);
    let c_wk = s.quarter_car_optimal_damper(&car, ROAD, Target::BodyAccWk, &mut ws).unwrap().x;
    assert_relative_eq!(c_wk, 1871.57, max_relative = 3e-6);
}

/// An exact value where it does not apply is an error, not a number; a full band that
/// diverges too.
#[test]
fn exact_where_it_does_not_apply() {
    let mut ws = RoadWorkspace::default();
    let s = setup_w(Band::Full, 512, Method::Exact, 2.5);
    assert!(s.quarter_car(&fig_10_7(), RoadPoint { w: 2.5, ..ROAD }, false, &mut ws).is_err());
    let s = setup_w(Band::Full, 512, Method::Quadrature, 5.5);
    assert!(s.quarter_car(&fig_10_7(), RoadPoint { w: 5.5, ..ROAD }, false, &mut ws).is_err());
}

/// The full band for w ≠ 2 (adaptive, with its tails) against the reference over 20
/// decades with the tails' power laws.
#[test]
fn full_band_adaptive() {
    let car = fig_10_7();
    let road = RoadPoint { w: 2.5, ..ROAD };
    let r = setup_w(Band::Full, 512, Method::Auto, 2.5)
        .quarter_car(&car, road, false, &mut RoadWorkspace::default())
        .unwrap();
    let g = |f: f64| {
        let s = car.squared_gains((TAU * f).powi(2));
        [s.body_acc, s.tyre_load, s.travel].map(|x| x * road_psd(road.b, road.w, road.u, f))
    };
    let (lo, hi) = (1e-8, 1e10);
    for (i, got) in [r.body_acc, r.tyre_load, r.travel].iter().enumerate() {
        let body = quadrature::reference_log(|f| g(f)[i], lo, hi, 0.02);
        // power-law tails: g ∝ f^α beyond the ends, α from the local slope
        let slope = |f: f64| (g(f * 1.001)[i] / g(f)[i]).ln() / 1.001f64.ln();
        let tails = g(lo)[i] * lo / (slope(lo) + 1.0) - g(hi)[i] * hi / (slope(hi) + 1.0);
        let want = body + tails;
        assert!((got * got / want - 1.0).abs() <= RTOL, "response {i}: {} vs {want}", got * got);
    }
    assert!(r.error <= 0.5 * RTOL, "{}", r.error);
}
