//! Published values: section 10.7.2 and exercises 10.10.1–10.10.2, as corrected in
//! `reference/errata.md`, and the special cases of section 10.6.5.

use super::*;
use crate::models::TwoAxle;
use std::f64::consts::TAU;

/// Errata, pitch-plane table: A (10.103) = −[59.5, −4.2; −2.592593, 66.8889] (the printed
/// A21 = 2.592 is truncated and its sign lost), λ1 = −58.2409, λ2 = −68.1480 s⁻² (10.104);
/// f = √(−λ)/2π = 1.21, 1.31 Hz at the book's rounding (10.106).
#[test]
fn section_10_7_2_matrix_and_eigenvalues() {
    let car = section_10_7_2();
    let a = car.a_matrix();
    let want = -Matrix2::new(59.5, -4.2, -2.592593, 66.8889);
    for (got, want) in a.iter().zip(want.iter()) {
        assert_relative_eq!(*got, *want, max_relative = 1e-6);
    }
    assert_relative_eq!(car.rho(), 0.9, max_relative = 1e-14);
    assert_relative_eq!(car.eta(), 0.9, max_relative = 1e-14);
    let modes = car.undamped_modes();
    let [l1, l2] = modes.lambda();
    assert_relative_eq!(l1, -58.2409, max_relative = 1e-6);
    assert_relative_eq!(l2, -68.1480, max_relative = 1e-6);
    let [f1, f2] = modes.f();
    assert_relative_eq!(f1, 1.21, epsilon = 0.005);
    assert_relative_eq!(f2, 1.31, epsilon = 0.005);
    assert_eigenpairs(&car, &modes);
    let [s1, s2] = symmetric_omega2(&car);
    assert_relative_eq!(-l1, s1, max_relative = 1e-13);
    assert_relative_eq!(-l2, s2, max_relative = 1e-13);
}

/// Errata: nodes 3.33566 and −0.485661 m (10.105, printed 3.336, −0.486); the bounce node is
/// 1.8357 m behind the rear axle (printed 1.83, truncated); bounce is mode 1 here. 10.85
/// estimates f1 ≈ 1.23, f2 ≈ 1.30 Hz (section 10.7.2).
#[test]
fn section_10_7_2_nodes_and_estimates() {
    let car = section_10_7_2();
    let modes = car.undamped_modes();
    assert_relative_eq!(modes.d[0], 3.33566, max_relative = 2e-6);
    assert_relative_eq!(modes.d[1], -0.485661, max_relative = 2e-6);
    assert_relative_eq!(modes.d_rear(), modes.d[0]);
    assert_relative_eq!(modes.d_front(), modes.d[1]);
    assert_relative_eq!(modes.d_rear() - car.a2, 1.8357, max_relative = 5e-5);
    assert_eq!(modes.bounce_mode, Some(1));
    assert_eq!(modes.shapes, ModeShapes::Distinct);
    let [e1, e2] = car.uncoupled_omegas().map(|w| w / TAU);
    assert_relative_eq!(e1, 1.23, epsilon = 0.005);
    assert_relative_eq!(e2, 1.30, epsilon = 0.005);
}

/// Errata: with the printed β = 0.0936 s, μ = −2.72567 ± 7.12822i and −3.18933 ± 7.61421i;
/// the printed μ (−2.73458 ± 7.12481i, −3.19975 ± 7.60983i) belong to β = 0.0939060 =
/// √(m_s a2/(2 l k1)). Both give f_s = 1.13, 1.21 Hz and ζ = 0.36, 0.39 (10.107–10.109).
/// Checked through 10.107 and through the state-space eigensolver.
#[test]
fn section_10_7_2_proportional_damping() {
    let car = section_10_7_2();
    let beta_book = (car.m_s * car.a2 / (2.0 * car.l() * car.k1)).sqrt();
    assert_relative_eq!(beta_book, 0.0939060, max_relative = 1e-6);
    let cases = [(0.0936, [-2.72567, 7.12822, -3.18933, 7.61421]), (beta_book, [-2.73458, 7.12481, -3.19975, 7.60983])];
    let mut ws = PitchPlane::eigen_workspace();
    for (beta, mu) in cases {
        let damped = car.with_proportional_damping(beta).unwrap();
        assert!(damped.proportional());
        assert_relative_eq!(damped.beta().unwrap(), beta, max_relative = 1e-14);
        let analytic = damped.proportional_modes().unwrap();
        for (i, m) in analytic.iter().enumerate() {
            assert_relative_eq!(m.mu.re, mu[2 * i], max_relative = 3e-6);
            assert_relative_eq!(m.mu.im, mu[2 * i + 1], max_relative = 2e-6);
            assert_relative_eq!(m.f_d(), [1.13, 1.21][i], epsilon = 0.005);
            assert_relative_eq!(m.zeta, [0.36, 0.39][i], epsilon = 0.005);
        }
        for (m, a) in damped.damped_modes(&mut ws).unwrap().iter().zip(analytic) {
            assert_relative_eq!(m.mode.mu.re, a.mu.re, max_relative = 1e-12);
            assert_relative_eq!(m.mode.mu.im, a.mu.im, max_relative = 1e-12);
            assert_relative_eq!(m.mode.zeta, a.zeta, max_relative = 1e-12);
        }
    }
}

/// Errata: with J_y = 1980 kg m² (ρ = 1.1) bounce has 1.2424 Hz and its node at d = −2.9266
/// m (ahead), pitch 1.1619 Hz with d = +0.6766 m; "bounce" is then the higher mode.
#[test]
fn section_10_7_2_with_rho_above_one() {
    let car = PitchPlane { j_y: 1980.0, ..section_10_7_2() }.validated().unwrap();
    let modes = car.undamped_modes();
    assert_eq!(modes.bounce_mode, Some(2));
    let [f1, f2] = modes.f();
    assert_relative_eq!(f1, 1.1619, max_relative = 5e-5);
    assert_relative_eq!(f2, 1.2424, max_relative = 5e-5);
    assert_relative_eq!(modes.d[0], 0.6766, max_relative = 1e-4);
    assert_relative_eq!(modes.d[1], -2.9266, max_relative = 2e-5);
    assert_eigenpairs(&car, &modes);
}

/// Exercises 10.10.1 (cases 1–5) and 10.10.2 (cases 1–6): (η, ρ) and the book's solution
/// (d_rear, d_front) with the number of decimals printed; l = 2.6 m, χ = 0.5.
const EXERCISES: [(f64, f64, f64, f64, u32); 11] = [
    (0.95, 0.95, 3.06, -0.52, 2),
    (0.99, 0.95, 13.06, -0.12, 2),
    (0.9, 0.95, 2.03, -0.79, 2),
    (0.6, 0.95, 1.40, -1.14, 2),
    (0.3, 0.95, 1.33, -1.21, 2),
    (0.95, 0.95, 3.06, -0.52, 2),
    (0.95, 0.9, 5.35, -0.28, 2),
    (0.95, 0.8, 10.27, -0.13, 2),
    (0.95, 1.0, 1.3, -1.3, 1),
    (0.95, 1.1, 0.34, -5.41, 2),
    (1.1, 1.1, 3.29, -0.56, 2),
];

/// All eleven printed solutions of exercises 10.10.1–10.10.2 reproduce at the book's
/// rounding, both through 10.97 and through the eigenvectors of a concrete car
/// (m_s = 1000 kg, k2 = 28000 N/m; the nodes do not depend on them).
#[test]
fn exercise_tables_at_book_rounding() {
    for (eta, rho, rear, front, decimals) in EXERCISES {
        let half_unit = 0.5 * 10f64.powi(-(decimals as i32)) + 1e-12;
        let modes = car_from_ratios(eta, rho, 2.6, 0.5, 1000.0, 28000.0).undamped_modes();
        for (r, f) in [nodes_closed_form(eta, rho, 2.6, 0.5), (modes.d_rear(), modes.d_front())] {
            assert!((r - rear).abs() <= half_unit, "η = {eta}, ρ = {rho}: d_rear {r} vs {rear}");
            assert!((f - front).abs() <= half_unit, "η = {eta}, ρ = {rho}: d_front {f} vs {front}");
        }
    }
}

/// Errata, exercises: η = ρ = 0.95 → 3.05972, −0.524721; η = 0.95, ρ = 1.1 → 0.343407,
/// −5.41341; η = ρ = 1.1 → 3.29431, −0.564307 (six digits). The tables' d1, d2 are the rear
/// and the front node, not modes 1 and 2: in 10.10.2 case 6 the rear node is mode 2's.
#[test]
fn exercise_precise_values_and_pairing() {
    let cases =
        [(0.95, 0.95, 3.05972, -0.524721, 1), (0.95, 1.1, 0.343407, -5.41341, 1), (1.1, 1.1, 3.29431, -0.564307, 2)];
    for (eta, rho, rear, front, rear_mode) in cases {
        let modes = car_from_ratios(eta, rho, 2.6, 0.5, 1000.0, 28000.0).undamped_modes();
        let (r, f) = nodes_closed_form(eta, rho, 2.6, 0.5);
        for (got_r, got_f) in [(r, f), (modes.d_rear(), modes.d_front())] {
            assert_relative_eq!(got_r, rear, max_relative = 2e-6);
            assert_relative_eq!(got_f, front, max_relative = 2e-6);
        }
        assert_relative_eq!(modes.d[rear_mode - 1], rear, max_relative = 2e-6);
    }
}

/// Section 10.6.5.1 (η = 1): z_s and θ decouple, x = (1, 0) and (0, 1) (10.87), so the nodes
/// are +∞ (bounce) and 0 (pitch), the frequencies are exactly 10.85 and
/// (ω_bounce/ω_pitch)² = ρ (10.86).
#[test]
fn eta_one_decouples() {
    for rho in [0.8, 1.2] {
        let car = car_from_ratios(1.0, rho, 2.6, 0.5, 1000.0, 28000.0);
        assert_relative_eq!(car.stiffness_entries().k_ztheta, 0.0);
        let modes = car.undamped_modes();
        let bounce = usize::from(modes.bounce_mode.unwrap() - 1);
        assert_eq!(bounce, if rho < 1.0 { 0 } else { 1 });
        assert!(is_plus_infinity(modes.d[bounce]));
        assert_relative_eq!(modes.d[1 - bounce], 0.0);
        let [wb, wp] = car.uncoupled_omegas();
        assert_relative_eq!(modes.omega[bounce], wb, max_relative = 1e-14);
        assert_relative_eq!(modes.omega[1 - bounce], wp, max_relative = 1e-14);
        assert_relative_eq!((wb / wp).powi(2), rho, max_relative = 1e-14);
        let (rear, front) = nodes_closed_form(1.0, rho, 2.6, 0.5);
        assert!(is_plus_infinity(rear) && front.abs() < 1e-300);
        assert_eigenpairs(&car, &modes);
    }
}

/// Section 10.6.5.2 (ρ = 1): the nodes sit over the axles, x = (a2, 1) and (−a1, 1)
/// (10.93), with ω² = k_i/m_si (10.90–10.91) and (ω_1/ω_2)² = η (10.92) when η < 1.
#[test]
fn rho_one_nodes_over_the_axles() {
    let car = car_from_ratios(0.8, 1.0, 2.6, 0.4, 1000.0, 28000.0);
    let modes = car.undamped_modes();
    assert_relative_eq!(modes.d[0], car.a2, max_relative = 1e-13);
    assert_relative_eq!(modes.d[1], -car.a1, max_relative = 1e-13);
    let m_s1 = car.m_s * car.a2 / car.l();
    let m_s2 = car.m_s * car.a1 / car.l();
    assert_relative_eq!(modes.omega[0], (car.k1 / m_s1).sqrt(), max_relative = 1e-13);
    assert_relative_eq!(modes.omega[1], (car.k2 / m_s2).sqrt(), max_relative = 1e-13);
    assert_relative_eq!((modes.omega[0] / modes.omega[1]).powi(2), 0.8, max_relative = 1e-13);
}
