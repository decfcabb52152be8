//! Damped modes, moving nodes, principal coordinates and free oscillations (sections
//! 10.6.2–10.8), against the closed forms of the chapter and against RK4.

use super::*;
use crate::numeric::eig::DampedMode;
use std::f64::consts::{PI, TAU};

/// The section 10.7.2 car with β = 0.0936 s (proportional) and its Fig. 10.22 variant, front
/// damper −10 %, rear +10 % (non-proportional).
fn proportional_and_fig_10_22() -> (PitchPlane, PitchPlane) {
    let prop = section_10_7_2().with_proportional_damping(0.0936).unwrap();
    let skew = prop.with_damping(0.9 * prop.c1, 1.1 * prop.c2, 0.0).unwrap();
    (prop, skew)
}

/// Section 10.6.2: with C = βK the damped shapes are the undamped ones, so each node is
/// fixed (10.75) and equal to the undamped node; the modal time histories are synchronous
/// (Fig. 10.16), z_sj(t) = d_j θ_j(t) at every t.
#[test]
fn proportional_damping_keeps_fixed_nodes() {
    let (car, _) = proportional_and_fig_10_22();
    let undamped = car.undamped_modes();
    let damped = car.damped_modes(&mut PitchPlane::eigen_workspace()).unwrap();
    let ic = InitialConditions { z_s: 0.02, theta: 0.01, z_s_dot: -0.05, theta_dot: 0.03 };
    let free = car.free_oscillation(&mut PitchPlane::eigen_workspace(), ic).unwrap();
    for (j, mode) in damped.iter().enumerate() {
        let node = mode.node;
        assert!(node.synchronous, "mode {j}: {node:?}");
        assert_relative_eq!(node.median, undamped.d[j], max_relative = 1e-10);
        assert_relative_eq!(node.min, undamped.d[j], max_relative = 1e-10);
        assert_relative_eq!(node.max, undamped.d[j], max_relative = 1e-10);
        for t in [0.0, 0.1, 0.37, 0.8] {
            assert_relative_eq!(mode.node_at(t), undamped.d[j], max_relative = 1e-9);
            let s = free.mode_state(j, t);
            assert_relative_eq!(s.z_s, undamped.d[j] * s.theta, epsilon = 1e-12, max_relative = 1e-8);
            assert_relative_eq!(free.node(j, t), undamped.d[j], max_relative = 1e-8);
        }
    }
    // the bounce node (3.34 m) is behind the rear axle, the pitch node between the axles
    assert_relative_eq!(damped[0].node.fraction_in_wheelbase, 0.0);
    assert_relative_eq!(damped[1].node.fraction_in_wheelbase, 1.0);
}

/// Section 10.8, Fig. 10.22 (front damping −10 %, rear +10 %): the motion is not
/// synchronous, the node sweeps from −∞ to +∞ each period. The closed-form fraction of time
/// spent between the axles agrees with (a) sampling d(t) = ż/θ̇ of the mode over a period and
/// (b) the Cauchy law d = median − spread·tan φ; and the free oscillation's own modal node
/// (10.110) reaches both signs.
#[test]
fn non_proportional_nodes_move() {
    let (_, car) = proportional_and_fig_10_22();
    assert!(!car.proportional());
    let modes = car.damped_modes(&mut PitchPlane::eigen_workspace()).unwrap();
    for mode in modes {
        let node = mode.node;
        assert!(!node.synchronous && node.spread > 1e-3, "{node:?}");
        assert!(node.min.is_infinite() && node.min < 0.0 && node.max.is_infinite() && node.max > 0.0);
        let n = 200_000;
        let period = TAU / mode.mode.omega_d;
        let inside = (0..n)
            .filter(|&i| (-car.a1..=car.a2).contains(&mode.node_at(period * (i as f64 + 0.5) / n as f64)))
            .count();
        assert_relative_eq!(node.fraction_in_wheelbase, inside as f64 / n as f64, epsilon = 1e-4);
        let cdf = |x: f64| ((x - node.median) / node.spread).atan() / PI;
        assert_relative_eq!(node.fraction_in_wheelbase, cdf(car.a2) - cdf(-car.a1), epsilon = 1e-12);
        // half of the period within median ± spread
        let half = (0..n)
            .filter(|&i| (mode.node_at(period * (i as f64 + 0.5) / n as f64) - node.median).abs() <= node.spread)
            .count();
        assert_relative_eq!(half as f64 / n as f64, 0.5, epsilon = 1e-4);
    }
    let ic = InitialConditions { z_s: 0.02, ..Default::default() };
    let free = car.free_oscillation(&mut PitchPlane::eigen_workspace(), ic).unwrap();
    for j in 0..2 {
        let d: Vec<f64> = (0..400).map(|i| free.node(j, i as f64 * 0.005)).collect();
        assert!(d.iter().any(|&x| x > 5.0) && d.iter().any(|&x| x < -5.0), "mode {j} node stays put");
    }
}

/// Eq. 10.79 under proportional damping: ω_j² = k_j/m_j and 2ζ_jω_j = c_j/m_j, with
/// m_j = m_s d_j² + J_y (the inertia about the node, 10.78) and the couplings zero.
#[test]
fn principal_coordinates_10_79() {
    let (car, skew) = proportional_and_fig_10_22();
    let undamped = car.undamped_modes();
    let pc = car.principal_coordinates();
    let modes = car.proportional_modes().unwrap();
    for (j, mode) in modes.iter().enumerate() {
        assert_relative_eq!(pc.m[j], car.m_s * undamped.d[j].powi(2) + car.j_y, max_relative = 1e-14);
        assert_relative_eq!(pc.k[j] / pc.m[j], undamped.omega[j].powi(2), max_relative = 1e-12);
        assert_relative_eq!(pc.c[j] / pc.m[j], 2.0 * mode.zeta * mode.omega, max_relative = 1e-12);
        assert_relative_eq!(pc.s.column(j).into_owned(), undamped.direction(j));
    }
    assert!(pc.diagonal(1e-12), "{:?}", pc.coupling);
    let pc_skew = skew.principal_coordinates();
    assert!(pc_skew.coupling[0].abs() < 1e-12 && pc_skew.coupling[2].abs() < 1e-12);
    assert!(pc_skew.coupling[1].abs() > 1e-3, "{:?}", pc_skew.coupling);
    assert!(!pc_skew.diagonal(1e-6));
}

/// The modal free oscillation matches RK4 to 1e-6 (section 10.6.2 general solution 10.66,
/// section 10.8): proportional, Fig. 10.22's non-proportional, interconnected with c3 = 0
/// (non-proportional, section 10.9), and a car with one overdamped mode.
#[test]
fn free_oscillation_matches_rk4() {
    let (prop, skew) = proportional_and_fig_10_22();
    let inter = prop.with_interconnection(15_000.0, 0.0).unwrap();
    let over = section_10_7_2().with_damping(31500.0 * 0.6, 28000.0 * 0.05, 0.0).unwrap();
    let modes = over.damped_modes(&mut PitchPlane::eigen_workspace()).unwrap();
    assert!(modes.iter().any(|m| m.mode.overdamped()) && !modes.iter().all(|m| m.mode.overdamped()));
    let ic = InitialConditions { z_s: 0.03, theta: -0.01, z_s_dot: 0.1, theta_dot: 0.05 };
    for car in [prop, skew, inter, over] {
        assert_free_matches_rk4(&car, ic);
    }
    let history = prop.free_oscillation(&mut PitchPlane::eigen_workspace(), ic).unwrap().history(&[0.0, 0.5]);
    assert_eq!(history.len(), 2);
    assert_relative_eq!(history[0].total.z_s, ic.z_s, epsilon = 1e-15);
    assert_relative_eq!(history[0].total.theta_dot, ic.theta_dot, epsilon = 1e-15);
}

/// Section 10.9: an interconnection spring k3 without its damper breaks proportionality
/// ("if the floating device adds k3 without also adding c3"); with c3 = βk3 it is kept, and
/// the state-space modes then match 10.107.
#[test]
fn interconnection_and_proportionality() {
    let (car, _) = proportional_and_fig_10_22();
    let beta = car.beta().unwrap();
    let bare = car.with_interconnection(20_000.0, 0.0).unwrap();
    assert!(!bare.proportional() && bare.beta().is_none() && bare.proportional_modes().is_none());
    let matched = car.with_interconnection(20_000.0, beta * 20_000.0).unwrap();
    assert!(matched.proportional());
    let analytic = matched.proportional_modes().unwrap();
    let numeric = matched.damped_modes(&mut PitchPlane::eigen_workspace()).unwrap();
    for (a, n) in analytic.iter().zip(numeric) {
        assert_relative_eq!(a.mu.re, n.mode.mu.re, max_relative = 1e-12);
        assert_relative_eq!(a.mu.im, n.mode.mu.im, max_relative = 1e-12);
        assert!(n.node.synchronous);
    }
    assert!(matched.principal_coordinates().diagonal(1e-12));
}

/// 10.107 across the overdamped limit: β = 0.25 s gives ζ_1 = 0.954 < 1 ≤ ζ_2 = 1.032 on the
/// section 10.7.2 car; the overdamped mode reports its slower real root, matching the
/// state-space eigensolver's. (With both modes overdamped the solver pairs real roots by
/// magnitude, which need not be the pairing of 10.107, so that case is not compared.)
#[test]
fn overdamped_proportional_modes() {
    let beta = 0.25;
    let car = section_10_7_2().with_proportional_damping(beta).unwrap();
    let analytic: [DampedMode; 2] = car.proportional_modes().unwrap();
    assert!(!analytic[0].overdamped() && analytic[0].zeta < 1.0);
    assert!(analytic[1].overdamped() && analytic[1].zeta >= 1.0);
    let numeric = car.damped_modes(&mut PitchPlane::eigen_workspace()).unwrap();
    for (a, n) in analytic.iter().zip(numeric) {
        assert_eq!(a.overdamped(), n.mode.overdamped());
        assert_relative_eq!(a.mu.im, n.mode.mu.im, max_relative = 1e-10);
        assert_relative_eq!(a.mu.re, n.mode.mu.re, max_relative = 1e-10);
        assert_relative_eq!(a.omega, n.mode.omega, max_relative = 1e-10);
        assert_relative_eq!(a.zeta, n.mode.zeta, max_relative = 1e-10);
        // the root satisfies μ² + βω²μ + ω² = 0
        let w2 = a.omega * a.omega;
        assert!((a.mu * a.mu + a.mu * (beta * w2) + w2).norm() < 1e-10 * w2);
    }
}

/// Section 10.6.5.2 extended to damping: with ρ = 1 the axle displacements z1, z2 are the
/// principal coordinates (10.89) and each damper acts on one of them, so *any* c1, c2 keep
/// the modes synchronous with nodes over the axles (10.93) and SᵀCS diagonal, although
/// C ≠ βK. (So the principal-coordinate check, not `proportional()`, decides decoupling.)
#[test]
fn rho_one_decouples_any_damping() {
    let car = car_from_ratios(0.8, 1.0, 2.6, 0.4, 1000.0, 28000.0);
    let car = car.with_damping(0.05 * car.k1, 0.12 * car.k2, 0.0).unwrap();
    assert!(!car.proportional());
    let modes = car.damped_modes(&mut PitchPlane::eigen_workspace()).unwrap();
    for (mode, node) in modes.iter().zip([car.a2, -car.a1]) {
        assert!(mode.node.synchronous, "{:?}", mode.node);
        assert_relative_eq!(mode.node.median, node, max_relative = 1e-10);
    }
    assert!(car.principal_coordinates().diagonal(1e-12), "{:?}", car.principal_coordinates().coupling);
}
