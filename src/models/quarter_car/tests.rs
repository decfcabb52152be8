//! Quarter-car tests. Reference values: `reference/errata.md` (the corrected values of the
//! chapter's Fig. 10.7 car: m_s = 1000 kg, m_n = 100 kg, k = 70 kN/m, p = 560 kN/m).

use super::*;
use crate::numeric::eig::EigenWorkspace;
use approx::assert_relative_eq;
use nalgebra::{Complex, Matrix4, Vector2};
use proptest::prelude::*;
use std::f64::consts::TAU;

/// The Fig. 10.7 road car, with damping c.
fn fig_10_7(c: f64) -> QuarterCar {
    QuarterCar::new(1000.0, 100.0, 70e3, c, 0.0, 560e3).unwrap()
}

fn modes(car: &QuarterCar) -> QuarterCarModes {
    car.damped_modes(&mut EigenWorkspace::new(4)).unwrap()
}

/// Errata, quarter-car table: f_u1 = 1.254649, f_u2 = 12.6404 Hz (10.37); approximations
/// 1.255428, 12.6325 Hz (10.39); undamped shapes Z/Y = 8.911, Y/Z = −89.11. (10.39 gives
/// f_u1 ≈ √(kp/((p + k)m_s))/2π = 1.2554311 Hz exactly; the errata's sixth digit differs, so
/// that value is held to the five digits both agree on.)
#[test]
fn undamped_frequencies_and_shapes() {
    let car = fig_10_7(0.0);
    let [w1, w2] = car.undamped_omegas();
    assert_relative_eq!(w1 / TAU, 1.254649, max_relative = 5e-7);
    assert_relative_eq!(w2 / TAU, 12.6404, max_relative = 5e-6);
    let [a1, a2] = car.undamped_omegas_approx();
    assert_relative_eq!(a1 / TAU, 1.255428, max_relative = 5e-6);
    assert_relative_eq!(a2 / TAU, 12.6325, max_relative = 5e-6);
    let [s1, s2] = car.undamped_shapes();
    assert_relative_eq!(s1, 8.911, max_relative = 1e-4);
    assert_relative_eq!(s2, -89.11, max_relative = 1e-4);
}

/// Errata: eq. 10.36 as printed ends in "+ pk"; the right term is p(k − bω²) as in d of
/// 10.22. The exact frequencies must make det(K − ω²M) vanish, and the printed form is
/// 2.6 % off at b = 60 kg.
#[test]
fn corrected_10_36_with_inerter() {
    let car = QuarterCar::new(1000.0, 100.0, 70e3, 0.0, 60.0, 560e3).unwrap();
    for w in car.undamped_omegas() {
        let det = (car.stiffness_matrix() - car.mass_matrix() * (w * w)).determinant();
        assert!(det.abs() < 1e-6 * car.k * car.p, "det = {det}");
    }
    // printed 10.36: ms mn ω⁴ − {[p + k_b] ms + k_b mn} ω² + p k = 0, a cubic in X = ω²
    let printed = |x: f64| {
        let kb = car.k - car.b * x;
        car.m_s * car.m_n * x * x - ((car.p + kb) * car.m_s + kb * car.m_n) * x + car.p * car.k
    };
    let x2 = car.undamped_omegas()[1].powi(2);
    let root = crate::numeric::minimize::brent(|x| printed(x).abs(), 0.5 * x2, 2.0 * x2, 1e-9).x;
    let off = (root.sqrt() / x2.sqrt() - 1.0).abs();
    assert!((0.02..0.035).contains(&off), "printed 10.36 is {off} off");
}

/// Errata: c_opt = 6614.378 N s/m (10.43); ω_c = 22.563 rad/s, 3.5910 Hz (10.41).
#[test]
fn c_opt_and_stuck_damper() {
    let car = fig_10_7(0.0);
    assert_relative_eq!(car.c_opt(), 6614.378, max_relative = 1e-7);
    assert_relative_eq!(car.stuck_omega(), 22.563, max_relative = 2e-5);
    assert_relative_eq!(car.stuck_omega() / TAU, 3.5910, max_relative = 2e-5);
}

/// Errata: at c_opt, μ1 = −2.746442 + 7.649306i, μ2 = −33.632639 + 69.305919i; ζ = 0.33792,
/// 0.43659; ω = |μ| = 8.12741, 77.0355 rad/s; ω_d = 7.64931, 69.3059 rad/s; f_d = 1.21742,
/// 11.0304 Hz; |Z/Y| of mode 1 = 8.40089, |Y/Z| of mode 2 = 11.7636; decay in 1 s e^{Re μ} =
/// 0.0642 and 2.5e-15.
#[test]
fn damped_modes_at_c_opt() {
    let car = fig_10_7(0.0);
    let car = car.with_c(car.c_opt());
    let m = modes(&car);
    let [m1, m2] = m.modes;
    assert_relative_eq!(m1.mu.re, -2.746442, max_relative = 5e-7);
    assert_relative_eq!(m1.mu.im, 7.649306, max_relative = 5e-7);
    assert_relative_eq!(m2.mu.re, -33.632639, max_relative = 5e-8);
    assert_relative_eq!(m2.mu.im, 69.305919, max_relative = 5e-8);
    assert_relative_eq!(m1.zeta, 0.33792, max_relative = 2e-5);
    assert_relative_eq!(m2.zeta, 0.43659, max_relative = 2e-5);
    assert_relative_eq!(m1.omega, 8.12741, max_relative = 1e-6);
    assert_relative_eq!(m2.omega, 77.0355, max_relative = 1e-6);
    assert_relative_eq!(m1.omega_d, 7.64931, max_relative = 1e-6);
    assert_relative_eq!(m2.omega_d, 69.3059, max_relative = 1e-6);
    assert_relative_eq!(m1.f_d(), 1.21742, max_relative = 5e-6);
    assert_relative_eq!(m2.f_d(), 11.0304, max_relative = 5e-6);
    assert_relative_eq!(m.shape_1, 8.40089, max_relative = 1e-6);
    assert_relative_eq!(m.shape_2, 11.7636, max_relative = 1e-5);
    assert_relative_eq!(m1.mu.re.exp(), 0.0642, max_relative = 1e-3);
    assert_relative_eq!(m2.mu.re.exp(), 2.5e-15, max_relative = 2e-2);
}

/// Errata: fixed points of Ω²|G_z| at Ω_A = 10.561562, Ω_B = 74.833148 = √(p/m_n),
/// Ω_C = 83.835872 rad/s; their gains do not depend on c.
#[test]
fn comfort_fixed_points() {
    let car = fig_10_7(0.0);
    let fp = car.comfort_fixed_points();
    assert_relative_eq!(fp.a.omega, 10.561562, max_relative = 1e-7);
    assert_relative_eq!(fp.b.omega, 74.833148, max_relative = 1e-7);
    assert_relative_eq!(fp.c.omega, 83.835872, max_relative = 1e-7);
    for point in [fp.a, fp.b, fp.c] {
        for c in [1.0, 500.0, 6614.0, 4e4, 1e7, f64::INFINITY] {
            let g = car.with_c(c).gains(point.omega).body_acc.norm();
            assert_relative_eq!(g, point.gain, max_relative = 1e-9);
        }
    }
}

/// Road-holding fixed points Â, B̂: N/(pH) there does not depend on c.
#[test]
fn road_holding_fixed_points() {
    for b in [0.0, 40.0] {
        let car = QuarterCar::new(1000.0, 100.0, 70e3, 0.0, b, 560e3).unwrap();
        let fp = car.road_holding_fixed_points();
        assert!(fp.a.omega < fp.b.omega);
        for point in [fp.a, fp.b] {
            for c in [1.0, 3000.0, 2e4, 1e6, f64::INFINITY] {
                let g = car.with_c(c).gains(point.omega).tyre_load.norm();
                assert_relative_eq!(g, point.gain, max_relative = 1e-9);
            }
        }
    }
}

/// Slope of Ω²|G_z| in Ω by a central difference, for the tangent checks.
fn comfort_slope(car: &QuarterCar, omega: f64) -> f64 {
    let h = omega * 1e-6;
    (car.gains(omega + h).body_acc.norm() - car.gains(omega - h).body_acc.norm()) / (2.0 * h)
}

/// Errata: solving 10.42 exactly gives c = 6521.77 N s/m (1.40 % below c_opt); with c_opt
/// the slope at A is +0.48 s⁻¹. Cross-checked by a finite difference of the gain.
#[test]
fn c_tangent_is_exact_horizontal_tangent() {
    let car = fig_10_7(0.0);
    let c_tan = car.c_tangent().unwrap();
    assert_relative_eq!(c_tan, 6521.77, max_relative = 1e-6);
    assert_relative_eq!(1.0 - c_tan / car.c_opt(), 0.0140, epsilon = 5e-5);
    let omega_a = car.comfort_fixed_points().a.omega;
    assert!(comfort_slope(&car.with_c(c_tan), omega_a).abs() < 1e-6);
    assert_relative_eq!(comfort_slope(&car.with_c(car.c_opt()), omega_a), 0.48, epsilon = 5e-3);
}

/// Errata: the c minimising the peak of N/(pH) over 0.1–100 Hz is 18074.7 N s/m
/// (2.733 c_opt) with peak 1.15859, sitting on the fixed point B̂; so it is also the
/// damping with a horizontal tangent at B̂ (two ways to the same number).
#[test]
fn road_holding_optimum() {
    let car = fig_10_7(0.0);
    let mut ws = PeakWorkspace::new(0.1, 100.0, 241);
    let (c, peak) = car.c_road_holding(&mut ws);
    assert_relative_eq!(c, 18074.7, max_relative = 1e-5);
    assert_relative_eq!(c / car.c_opt(), 2.733, max_relative = 2e-4);
    assert_relative_eq!(peak.value, 1.15859, max_relative = 5e-6);
    let fp = car.road_holding_fixed_points();
    assert_relative_eq!(peak.value, fp.b.gain, max_relative = 1e-6);
    assert_relative_eq!(peak.f, fp.b.omega / TAU, max_relative = 1e-4);
    assert_relative_eq!(car.c_tangent_road_holding().unwrap(), c, max_relative = 1e-5);
}

/// Peaks are continuous maxima: no grid point of a much finer scan exceeds them, and the
/// derivative vanishes at the reported frequency.
#[test]
fn peaks_are_refined_maxima() {
    let car = fig_10_7(3000.0);
    let mut ws = PeakWorkspace::new(0.1, 100.0, 241);
    for response in [Response::BodyAcc, Response::TyreLoad] {
        let peak = car.peak(response, &mut ws);
        let fine = (0..200_001)
            .map(|i| 0.1 * 1000f64.powf(i as f64 / 200_000.0))
            .map(|f| car.response(response, f))
            .fold(0.0, f64::max);
        assert!(peak.value >= fine * (1.0 - 1e-12), "{response:?}: {} < {fine}", peak.value);
        let h = peak.f * 1e-5;
        let slope = (car.response(response, peak.f + h) - car.response(response, peak.f - h)) / (2.0 * h);
        assert!(slope.abs() * peak.f < 1e-6 * peak.value, "{response:?} slope {slope}");
    }
    // undamped and stuck cars: infinite peaks at their resonance
    let p0 = fig_10_7(0.0).peak(Response::BodyAcc, &mut ws);
    assert!(p0.value.is_infinite());
    assert_relative_eq!(p0.f, 1.254649, max_relative = 1e-6);
    let pinf = fig_10_7(f64::INFINITY).peak(Response::TyreLoad, &mut ws);
    assert!(pinf.value.is_infinite());
    assert_relative_eq!(pinf.f, 3.5910, max_relative = 2e-5);
}

/// A peak far sharper than the scan's spacing (ζ = 5e-5, a width of 1e-4 in ln f against a
/// spacing of 0.029) is still found: its value is the undamped-like 1/(2ζ)-scale maximum,
/// checked against a brute-force search on a grid a hundredth of the peak's width around
/// the damped frequency.
#[test]
fn sharp_peaks_are_found() {
    let car = fig_10_7(0.33);
    let modes = car.damped_modes(&mut QuarterCar::eigen_workspace()).unwrap();
    assert!(modes.modes[0].zeta < 1e-4, "{}", modes.modes[0].zeta);
    let mut ws = PeakWorkspace::new(0.1, 100.0, 241);
    for response in [Response::BodyAcc, Response::TyreLoad] {
        let peak = car.peak(response, &mut ws);
        let (brute, f_brute) = modes
            .modes
            .iter()
            .flat_map(|m| (-20_000..=20_000).map(move |i| m.f_d() * (1.0 + 4.0 * m.zeta * i as f64 / 20_000.0)))
            .map(|f| (car.response(response, f), f))
            .fold((0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a });
        assert!(peak.value >= brute * (1.0 - 1e-9), "{response:?}: {} < {brute}", peak.value);
        assert!(peak.value <= brute * (1.0 + 1e-6), "{response:?}: {} > {brute}", peak.value);
        assert!((peak.f / f_brute - 1.0).abs() < 1e-6, "{response:?} at {} Hz, brute force {f_brute}", peak.f);
    }
}

/// The closed forms 10.20–10.28 against a direct complex solve of (K − Ω²M + iΩC) w = (0, pH).
fn check_against_direct_solve(car: &QuarterCar, omega: f64) {
    let x = omega * omega;
    let dyn_stiff = (car.stiffness_matrix() - car.mass_matrix() * x).map(|v| Complex::new(v, 0.0))
        + car.damping_matrix().map(|v| Complex::new(0.0, v * omega));
    let w = dyn_stiff.lu().solve(&Vector2::new(Complex::new(0.0, 0.0), Complex::new(car.p, 0.0))).unwrap();
    let g = car.gains(omega);
    let close = |a: Complex<f64>, b: Complex<f64>| (a - b).norm() <= 1e-9 * (1.0 + b.norm());
    assert!(close(g.z, w[0]) && close(g.y, w[1]), "Ω = {omega}: {g:?} vs {w:?}");
    assert!(close(g.tyre_load, Complex::new(1.0, 0.0) - w[1]));
    assert!(close(g.travel, w[0] - w[1]));
    assert!(close(g.body_acc, -w[0] * x));
    let sq = car.squared_gains(x);
    assert_relative_eq!(sq.body_acc, g.body_acc.norm_sqr(), max_relative = 1e-9);
    assert_relative_eq!(sq.tyre_load, (g.tyre_load * car.p).norm_sqr(), max_relative = 1e-9);
    assert_relative_eq!(sq.travel, g.travel.norm_sqr(), max_relative = 1e-9);
}

#[test]
fn closed_forms_match_direct_solve() {
    for b in [0.0, 60.0] {
        let car = QuarterCar::new(1000.0, 100.0, 70e3, 6614.0, b, 560e3).unwrap();
        for f in [0.05, 1.0, 1.25, 3.0, 11.0, 12.6, 40.0, 200.0] {
            check_against_direct_solve(&car, TAU * f);
        }
    }
}

/// Roots of the characteristic polynomial (companion matrix, nalgebra's Schur) against the
/// state-space eigenvalues (faer).
fn check_polynomial_roots(car: &QuarterCar) {
    let a = characteristic_polynomial(car);
    let lead = a[4];
    let companion = Matrix4::new(
        0.0,
        0.0,
        0.0,
        -a[0] / lead,
        1.0,
        0.0,
        0.0,
        -a[1] / lead,
        0.0,
        1.0,
        0.0,
        -a[2] / lead,
        0.0,
        0.0,
        1.0,
        -a[3] / lead,
    );
    let roots = companion.complex_eigenvalues();
    let m = modes(car);
    for mode in m.modes {
        let closest = roots.iter().map(|r| (r - mode.mu).norm()).fold(f64::INFINITY, f64::min);
        assert!(closest < 1e-7 * mode.omega, "{:?} not among {roots:?}", mode.mu);
    }
}

#[test]
fn polynomial_roots_match_eigenvalues() {
    for (c, b) in [(6614.378, 0.0), (2000.0, 0.0), (6614.378, 80.0), (40_000.0, 30.0)] {
        check_polynomial_roots(&QuarterCar::new(1000.0, 100.0, 70e3, c, b, 560e3).unwrap());
    }
}

/// Footnote 2: ω1 ω2 = ω_u1 ω_u2, ω_u1 < ω1 and ω2 < ω_u2.
fn check_footnote_2(car: &QuarterCar) {
    let [wu1, wu2] = car.undamped_omegas();
    let [m1, m2] = modes(car).modes;
    if m1.overdamped() || m2.overdamped() {
        return;
    }
    assert_relative_eq!(m1.omega * m2.omega, wu1 * wu2, max_relative = 1e-9);
    assert!(wu1 < m1.omega && m2.omega < wu2);
}

/// c = 0: the undamped modes exactly (ζ = 0, ω = ω_u), continuous with a tiny damping.
#[test]
fn undamped_modes_are_exact() {
    let m = modes(&fig_10_7(0.0));
    assert!(m.modes.iter().all(|mode| mode.zeta == 0.0));
    let tiny = modes(&fig_10_7(1e-6));
    for (a, b) in m.modes.iter().zip(&tiny.modes) {
        assert_relative_eq!(a.omega, b.omega, max_relative = 1e-9);
    }
    assert_relative_eq!(m.shape_1, tiny.shape_1, max_relative = 1e-6);
    assert_relative_eq!(m.shape_2, tiny.shape_2, max_relative = 1e-6);
}

#[test]
fn overdamped_and_stuck_modes() {
    let car = fig_10_7(2e5);
    let m = modes(&car);
    assert!(m.modes.iter().any(|mode| mode.zeta >= 1.0 && mode.omega_d == 0.0));
    let stuck = modes(&fig_10_7(f64::INFINITY));
    assert_relative_eq!(stuck.modes[0].omega, 22.563, max_relative = 2e-5);
    assert!(stuck.modes[1].zeta.is_infinite());
    // the stuck limit is the limit of large c
    let big = modes(&fig_10_7(1e9));
    assert_relative_eq!(big.modes[0].omega, stuck.modes[0].omega, max_relative = 1e-5);
    assert_relative_eq!(big.modes[1].omega, stuck.modes[1].omega, max_relative = 1e-5);
}

/// Bad input names the parameter.
#[test]
fn bad_input_names_the_parameter() {
    let cases = [
        (QuarterCar::new(0.0, 100.0, 1.0, 1.0, 0.0, 1.0), "m_s"),
        (QuarterCar::new(1.0, f64::NAN, 1.0, 1.0, 0.0, 1.0), "m_n"),
        (QuarterCar::new(1.0, 1.0, -1.0, 1.0, 0.0, 1.0), "k"),
        (QuarterCar::new(1.0, 1.0, 1.0, -1.0, 0.0, 1.0), "c"),
        (QuarterCar::new(1.0, 1.0, 1.0, f64::NAN, 0.0, 1.0), "c"),
        (QuarterCar::new(1.0, 1.0, 1.0, 1.0, -2.0, 1.0), "b"),
        (QuarterCar::new(1.0, 1.0, 1.0, 1.0, f64::INFINITY, 1.0), "b"),
        (QuarterCar::new(1.0, 1.0, 1.0, 1.0, 0.0, f64::INFINITY), "p"),
    ];
    for (result, name) in cases {
        let err = result.unwrap_err();
        assert!(err.to_string().contains(&format!("`{name}`")), "{err}");
    }
    assert!(QuarterCar::new(1.0, 1.0, 1.0, f64::INFINITY, 0.0, 1.0).is_ok());
}

fn plausible_car() -> impl Strategy<Value = QuarterCar> {
    (200.0..3000.0f64, 0.03..0.3f64, 1e4..3e5f64, 0.1..4.0f64, 0.0..150.0f64, 1.0..14.0f64).prop_map(
        |(m_s, mn_ms, k, c_rel, b, p_k)| {
            let car = QuarterCar::new(m_s, mn_ms * m_s, k, 1.0, b, p_k * k).unwrap();
            car.with_c(c_rel * car.c_opt())
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, rng_seed: proptest::test_runner::RngSeed::Fixed(10), ..ProptestConfig::default() })]

    #[test]
    fn prop_closed_forms(car in plausible_car(), f in 0.05..150.0f64) {
        check_against_direct_solve(&car, TAU * f);
    }

    #[test]
    fn prop_roots_and_footnote(car in plausible_car()) {
        check_polynomial_roots(&car);
        check_footnote_2(&car);
    }

    #[test]
    fn prop_fixed_points_independent_of_c(car in plausible_car(), c2 in 0.0..1e6f64) {
        let fp = car.comfort_fixed_points();
        for point in [fp.a, fp.b, fp.c] {
            prop_assert!((car.with_c(c2).gains(point.omega).body_acc.norm() / point.gain - 1.0).abs() < 1e-7);
        }
    }
}
