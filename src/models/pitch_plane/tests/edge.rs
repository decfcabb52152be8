//! Accuracy near η = 1, the degenerate η = ρ = 1, infinite nodes, the stiffness-matrix
//! constructor and bad input.

use super::*;

/// Literal 10.97 as printed (with the errata's pairing), the cancelling form.
fn literal_10_97(eta: f64, rho: f64, l: f64, chi: f64) -> (f64, f64) {
    let u = eta - 1.0;
    let x = rho - eta + u * (rho + 1.0) * chi;
    let root = ((u * (rho - 1.0) * chi + eta + rho).powi(2) - 4.0 * eta * rho).sqrt();
    let (a, b) = (l * (x + root) / (2.0 * u), l * (x - root) / (2.0 * u));
    (a.max(b), a.min(b))
}

/// Errata: at η = 1 ± 1e-6 the literal 10.97 gets the small root wrong in the 4th digit.
/// Reference: 10.97 evaluated with mpmath at 40 digits on the exact binary values of η, ρ, l,
/// χ (no cancellation issue at that precision). The closed form must agree to 1e-12; the
/// eigenvectors of a concrete car to 1e-8 (its k_zθ = k1 a1 − k2 a2 ≈ 1e-6 k2 a2 is itself
/// rounded to ~1e-10 relative); the literal form is shown to be off by more than 1e-5.
#[test]
fn accurate_near_eta_one() {
    let cases = [
        (1.0 + 1e-6, 0.95, 0.000012349993822813836, -130_000.065_023_044_78),
        (1.0 + 1e-6, 1.1, 260_000.130_028_539_57, -7.149_996_424_216_951e-6),
        (1.0 - 1e-6, 0.95, 129_999.935_008_611_9, -0.000012350006174184957),
        (1.0 - 1e-6, 1.1, 7.150_003_575_010_76e-6, -259_999.869_999_673_77),
    ];
    for (eta, rho, rear, front) in cases {
        let (r, f) = nodes_closed_form(eta, rho, 2.6, 0.5);
        assert_relative_eq!(r, rear, max_relative = 1e-12);
        assert_relative_eq!(f, front, max_relative = 1e-12);
        let modes = car_from_ratios(eta, rho, 2.6, 0.5, 1000.0, 28000.0).undamped_modes();
        assert_relative_eq!(modes.d_rear(), rear, max_relative = 1e-8);
        assert_relative_eq!(modes.d_front(), front, max_relative = 1e-8);
        let (lr, lf) = literal_10_97(eta, rho, 2.6, 0.5);
        let small_error = if rear.abs() < 1.0 { (lr / rear - 1.0).abs() } else { (lf / front - 1.0).abs() };
        assert!(small_error > 1e-5, "literal 10.97 was expected to lose digits: {small_error}");
    }
}

/// The literal and the stable 10.97 agree away from η = 1, and the sum-of-squares radicand
/// equals the book's (the identity the stable form relies on).
#[test]
fn stable_form_is_10_97() {
    for (eta, rho, chi) in [(0.3, 0.95, 0.5), (0.9, 1.3, 0.4), (1.7, 0.8, 0.6), (0.95, 0.95, 0.45)] {
        let (r, f) = nodes_closed_form(eta, rho, 2.7, chi);
        let (lr, lf) = literal_10_97(eta, rho, 2.7, chi);
        assert_relative_eq!(r, lr, max_relative = 1e-11);
        assert_relative_eq!(f, lf, max_relative = 1e-11);
    }
}

/// Section 10.6.5.3 (η = ρ = 1): A = −ω²I (10.94), every point is a node. Reported as
/// degenerate with NaN nodes, never a panic; the damped modes and the free oscillation are
/// still computed (and the latter still matches RK4).
#[test]
fn eta_rho_one_is_degenerate() {
    let car = car_from_ratios(1.0, 1.0, 2.6, 0.5, 1000.0, 28000.0);
    let a = car.a_matrix();
    assert_relative_eq!(a[(0, 1)], 0.0);
    assert_relative_eq!(a[(0, 0)], a[(1, 1)], max_relative = 1e-14);
    let modes = car.undamped_modes();
    assert!(modes.degenerate() && modes.bounce_mode.is_none());
    assert!(modes.d.iter().all(|d| d.is_nan()) && modes.d_rear().is_nan() && modes.d_front().is_nan());
    assert_relative_eq!(modes.omega[0], (-a[(0, 0)]).sqrt(), max_relative = 1e-14);
    assert_relative_eq!(modes.omega[1], modes.omega[0]);
    let (r, f) = nodes_closed_form(1.0, 1.0, 2.6, 0.5);
    assert!(r.is_nan() && f.is_nan());
    assert!(car.principal_coordinates().m.iter().all(|m| m.is_nan()));
    let ic = InitialConditions { z_s: 0.01, theta: 0.02, z_s_dot: 0.0, theta_dot: -0.1 };
    let undamped = car.damped_modes(&mut PitchPlane::eigen_workspace()).unwrap();
    for m in undamped {
        assert_relative_eq!(m.mode.omega, modes.omega[0], max_relative = 1e-12);
    }
    for damped in [car, car.with_proportional_damping(0.09).unwrap(), car.with_damping(3000.0, 1000.0, 0.0).unwrap()] {
        assert_free_matches_rk4(&damped, ic);
    }
}

/// With an interconnection a car can be degenerate away from η = ρ = 1: at η = 1 and
/// k3 = m_s k_θθ/J_y − k1 − k2 bounce and pitch have the same frequency (ρ < 1 here).
#[test]
fn interconnection_can_degenerate() {
    let car = car_from_ratios(1.0, 0.9, 2.6, 0.5, 1000.0, 28000.0);
    let k = car.stiffness_entries();
    let k3 = car.m_s * k.k_thetatheta / car.j_y - car.k1 - car.k2;
    assert!(k3 > 0.0);
    assert!(car.with_interconnection(k3, 0.0).unwrap().undamped_modes().degenerate());
    let near = car.with_interconnection(0.5 * k3, 0.0).unwrap().undamped_modes();
    assert_eq!(near.bounce_mode, Some(1));
    assert!(is_plus_infinity(near.d[0]) && near.d[1].abs() < 1e-300);
}

/// A node at infinity (η = 1) scales its principal coordinate by d → ∞: m, k (and c, since
/// C_zz > 0) are +∞, while the couplings, being scale-free, stay finite and zero.
#[test]
fn principal_coordinates_with_node_at_infinity() {
    let car = car_from_ratios(1.0, 0.9, 2.6, 0.5, 1000.0, 28000.0).with_proportional_damping(0.09).unwrap();
    let pc = car.principal_coordinates();
    assert!([pc.m[0], pc.k[0], pc.c[0]].into_iter().all(is_plus_infinity));
    assert_relative_eq!(pc.m[1], car.j_y, max_relative = 1e-14);
    assert!(pc.diagonal(1e-14));
    assert!(pc.coupling.iter().all(|c| c.is_finite()));
}

/// 10.111–10.112: a car rebuilt from its own stiffness matrix has the same springs, with the
/// remainder in k3; non-positive-definite or unrealisable matrices are refused with an error
/// naming the entry to change.
#[test]
fn from_stiffness_matrix() {
    let car = section_10_7_2().with_interconnection(12_000.0, 0.0).unwrap();
    let rebuilt = PitchPlane::from_stiffness_matrix(car.m_s, car.j_y, car.a1, car.a2, car.stiffness_entries()).unwrap();
    for (got, want) in [(rebuilt.k1, car.k1), (rebuilt.k2, car.k2), (rebuilt.k3, car.k3)] {
        assert_relative_eq!(got, want, max_relative = 1e-12);
    }
    let build = |k_zz, k_ztheta, k_thetatheta| {
        PitchPlane::from_stiffness_matrix(1000.0, 1620.0, 1.2, 1.5, StiffnessMatrix { k_zz, k_ztheta, k_thetatheta })
    };
    let expect = |r: Result<PitchPlane, ModelError>, name: &str| {
        let msg = r.unwrap_err().to_string();
        assert!(msg.contains(&format!("`{name}`")), "{msg}");
    };
    expect(build(1e4, 5e4, 1e5), "k_ztheta"); // 2.5e9 > 1e9: indefinite
    expect(build(1e5, 9e4, 1e5), "k_ztheta"); // positive definite but k2 < 0
    expect(build(3e4, 0.0, 1e5), "k_zz"); // k1 + k2 = 55556 > k_zz: k3 < 0
    expect(build(-1.0, 0.0, 1e5), "k_zz");
    expect(build(1e5, 0.0, f64::NAN), "k_thetatheta");
}

/// Bad input gives an error naming the parameter (study-file key).
#[test]
fn bad_input_names_the_parameter() {
    let ok = section_10_7_2();
    let cases = [
        (PitchPlane { m_s: 0.0, ..ok }, "m_s"),
        (PitchPlane { j_y: f64::NAN, ..ok }, "J_y"),
        (PitchPlane { a1: -1.2, ..ok }, "a1"),
        (PitchPlane { a2: f64::INFINITY, ..ok }, "a2"),
        (PitchPlane { k1: 0.0, ..ok }, "k1"),
        (PitchPlane { k2: -5.0, ..ok }, "k2"),
        (PitchPlane { c1: f64::INFINITY, ..ok }, "c1"),
        (PitchPlane { c2: -1.0, ..ok }, "c2"),
        (PitchPlane { k3: -1.0, ..ok }, "k3"),
        (PitchPlane { c3: f64::NAN, ..ok }, "c3"),
    ];
    for (car, name) in cases {
        let msg = car.validated().unwrap_err().to_string();
        assert!(msg.contains(&format!("`{name}`")), "{msg}");
    }
    assert!(ok.with_proportional_damping(-0.1).unwrap_err().to_string().contains("`beta`"));
}

/// η = 1 with damping never panics: with C = βK the bounce mode is a pure translation (node
/// at ±∞ or beyond 1e6 m, θ̇ ≈ 0) and pitch turns about G_s; with c1 a1 ≠ c2 a2 the modes
/// couple and their nodes move. Both free oscillations match RK4.
#[test]
fn eta_one_damped() {
    let car = car_from_ratios(1.0, 0.9, 2.6, 0.5, 1000.0, 28000.0);
    let ic = InitialConditions { z_s: 0.02, theta: 0.01, z_s_dot: 0.0, theta_dot: 0.0 };
    let prop = car.with_proportional_damping(0.09).unwrap();
    let modes = prop.damped_modes(&mut PitchPlane::eigen_workspace()).unwrap();
    assert!(modes.iter().all(|m| m.node.synchronous));
    assert!(modes[0].node.median.abs() > 1e6, "{:?}", modes[0].node);
    assert!(modes[1].node.median.abs() < 1e-9, "{:?}", modes[1].node);
    let skew = car.with_damping(2000.0, 3500.0, 0.0).unwrap();
    let modes = skew.damped_modes(&mut PitchPlane::eigen_workspace()).unwrap();
    assert!(modes.iter().all(|m| !m.node.synchronous));
    for c in [prop, skew] {
        assert_free_matches_rk4(&c, ic);
    }
}
