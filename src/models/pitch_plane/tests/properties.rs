//! Invariants over plausible cars (proptest, fixed seeds).

use super::*;
use crate::models::TwoAxle;
use proptest::prelude::*;

/// Plausible road and old cars: m_s 300–3000 kg, ρ 0.6–1.4 (kept 0.03 away from 1, where
/// the nodes sit on the axles), a1, a2 0.8–1.8 m, k2 10–100 kN/m, η 0.3–2 (0.01 away from 1),
/// no interconnection.
fn plausible_car() -> impl Strategy<Value = PitchPlane> {
    let away = |lo: f64, hi: f64, gap: f64| (lo..hi).prop_filter("near 1", move |x: &f64| (x - 1.0).abs() > gap);
    (300.0..3000.0f64, away(0.6, 1.4, 0.03), 0.8..1.8f64, 0.8..1.8f64, 1e4..1e5f64, away(0.3, 2.0, 0.01)).prop_map(
        |(m_s, rho, a1, a2, k2, eta)| {
            PitchPlane::new(m_s, rho * m_s * a1 * a2, a1, a2, eta * k2 * a2 / a1, k2, 0.0, 0.0).unwrap()
        },
    )
}

/// A plausible car with an interconnection spring k3 up to k1 + k2.
fn interconnected_car() -> impl Strategy<Value = PitchPlane> {
    (plausible_car(), 0.0..1.0f64).prop_map(|(car, k3)| car.with_interconnection(k3 * (car.k1 + car.k2), 0.0).unwrap())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, rng_seed: proptest::test_runner::RngSeed::Fixed(102), ..ProptestConfig::default() })]

    /// Section 10.6.5: the nodes depend on ρ, η (and k3/k) only, not on the mass level
    /// (m_s and J_y scaled together) nor on the stiffness level; the frequencies scale as
    /// √(stiffness/mass).
    #[test]
    fn prop_nodes_independent_of_levels(car in interconnected_car(), sm in 0.1..10.0f64, sk in 0.1..10.0f64) {
        let scaled = PitchPlane {
            m_s: car.m_s * sm, j_y: car.j_y * sm, k1: car.k1 * sk, k2: car.k2 * sk, k3: car.k3 * sk, ..car
        };
        let (a, b) = (car.undamped_modes(), scaled.undamped_modes());
        for j in 0..2 {
            prop_assert!((a.d[j] / b.d[j] - 1.0).abs() < 1e-12, "{:?} vs {:?}", a.d, b.d);
            prop_assert!((b.omega[j] / (a.omega[j] * (sk / sm).sqrt()) - 1.0).abs() < 1e-12);
        }
        prop_assert_eq!(a.bounce_mode, b.bounce_mode);
    }

    /// d_rear · d_front = −J_y/m_s (M-orthogonality of x = (d, 1)), with and without the
    /// interconnection (k3 enters only the linear term of the node equation).
    #[test]
    fn prop_node_product(car in interconnected_car()) {
        let m = car.undamped_modes();
        prop_assert!(m.d_rear() > 0.0 && m.d_front() < 0.0);
        prop_assert!((m.d_rear() * m.d_front() / (-car.j_y / car.m_s) - 1.0).abs() < 1e-12);
    }

    /// The shapes are eigenvectors, M- and K-orthogonal, and the frequencies equal those of
    /// nalgebra's symmetric eigensolver; the bounce mode is the one with the farther node.
    #[test]
    fn prop_eigenpairs(car in interconnected_car()) {
        let m = car.undamped_modes();
        assert_eigenpairs(&car, &m);
        let pc = car.principal_coordinates();
        prop_assert!(pc.coupling[0].abs() < 1e-12 && pc.coupling[2].abs() < 1e-12, "{:?}", pc.coupling);
        let w2 = symmetric_omega2(&car);
        for (w, w2) in m.omega.iter().zip(w2) {
            prop_assert!((w * w / w2 - 1.0).abs() < 1e-12);
        }
        let bounce = usize::from(m.bounce_mode.unwrap() - 1);
        prop_assert!(m.d[bounce].abs() >= m.d[1 - bounce].abs());
    }

    /// 10.97 (stable form) agrees with the eigenvectors of the car (k3 = 0).
    #[test]
    fn prop_closed_form_matches_eigenvectors(car in plausible_car()) {
        let m = car.undamped_modes();
        let (r, f) = nodes_closed_form(car.eta(), car.rho(), car.l(), car.chi());
        prop_assert!((r / m.d_rear() - 1.0).abs() < 1e-10 && (f / m.d_front() - 1.0).abs() < 1e-10,
            "{r}, {f} vs {:?}", m.d);
    }

    /// Principal coordinates (10.78) are diagonal under C = βK and not otherwise: skewing one
    /// damper by 5–50 % couples the modes through SᵀCS (ρ ≠ 1, c3 = 0; at ρ = 1 an α M part
    /// could also diagonalise it).
    #[test]
    fn prop_principal_coordinates_diagonal_iff_proportional(
        car in plausible_car(), beta in 0.01..0.2f64, skew in 0.05..0.5f64, front in any::<bool>()
    ) {
        let prop = car.with_proportional_damping(beta).unwrap();
        prop_assert!(prop.proportional());
        prop_assert!(prop.principal_coordinates().diagonal(1e-12), "{:?}", prop.principal_coordinates().coupling);
        let (c1, c2) = if front { (prop.c1 * (1.0 + skew), prop.c2) } else { (prop.c1, prop.c2 * (1.0 - skew)) };
        let skewed = prop.with_damping(c1, c2, 0.0).unwrap();
        prop_assert!(!skewed.proportional());
        let coupling = skewed.principal_coordinates().coupling[1];
        prop_assert!(coupling.abs() > 1e-4, "coupling {coupling}");
    }

    /// 10.111–10.112: the springs are recovered from the stiffness matrix.
    #[test]
    fn prop_stiffness_matrix_round_trip(car in interconnected_car()) {
        let back = PitchPlane::from_stiffness_matrix(car.m_s, car.j_y, car.a1, car.a2, car.stiffness_entries()).unwrap();
        prop_assert!((back.k1 / car.k1 - 1.0).abs() < 1e-12 && (back.k2 / car.k2 - 1.0).abs() < 1e-12);
        prop_assert!((back.k3 - car.k3).abs() < 1e-11 * (car.k1 + car.k2 + car.k3));
    }
}
