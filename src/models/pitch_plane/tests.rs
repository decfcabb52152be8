//! Pitch-plane tests. Reference values: `reference/errata.md` (section 10.7.2 and the
//! exercises 10.10.1–10.10.2, corrected), the chapter's closed forms (10.85–10.97, 10.107),
//! and slow paths (nalgebra's symmetric eigensolver, a fixed-step RK4 integration).

mod dynamics;
mod edge;
mod properties;
mod reference;

use super::*;
use approx::assert_relative_eq;
use nalgebra::{Matrix2, Vector2};

/// The car of section 10.7.2: m_s = 1000 kg, J_y = 1620 kg m², a1 = 1.2 m, a2 = 1.5 m,
/// k1 = 31500 N/m, k2 = 28000 N/m, undamped.
fn section_10_7_2() -> PitchPlane {
    PitchPlane::new(1000.0, 1620.0, 1.2, 1.5, 31500.0, 28000.0, 0.0, 0.0).unwrap()
}

/// A concrete undamped car with the given ratios (10.80, 10.81, χ = a2/l), m_s and k2.
fn car_from_ratios(eta: f64, rho: f64, l: f64, chi: f64, m_s: f64, k2: f64) -> PitchPlane {
    let a2 = chi * l;
    let a1 = l - a2;
    PitchPlane::new(m_s, rho * m_s * a1 * a2, a1, a2, eta * k2 * a2 / a1, k2, 0.0, 0.0).unwrap()
}

/// Whether `x` is +∞ (a node at infinity).
fn is_plus_infinity(x: f64) -> bool {
    x.is_infinite() && x > 0.0
}

/// (K − ω²M) x = 0 for both undamped modes, relative to the size of the terms.
fn assert_eigenpairs(car: &PitchPlane, modes: &UndampedModes) {
    let (k, m) = (car.stiffness_matrix(), car.mass_matrix());
    for j in 0..2 {
        let x = modes.direction(j);
        let w2 = modes.omega[j] * modes.omega[j];
        let r = (k - m * w2) * x;
        let scale = (k.abs() * x.abs()).norm() + (m.abs() * x.abs()).norm() * w2;
        assert!(r.norm() <= 1e-12 * scale, "mode {j}: residual {r:?} of {scale}");
    }
}

/// The eigenvalues of A from nalgebra's symmetric solver on M^{-1/2} K M^{-1/2}: an
/// independent slow path for the frequencies, ascending [1/s²].
fn symmetric_omega2(car: &PitchPlane) -> [f64; 2] {
    let s = Matrix2::new(1.0 / car.m_s.sqrt(), 0.0, 0.0, 1.0 / car.j_y.sqrt());
    let e = (s * car.stiffness_matrix() * s).symmetric_eigenvalues();
    [e.min(), e.max()]
}

/// Fixed-step classical RK4 of M ẅ + C ẇ + K w = 0 from `ic`, returning the state at each
/// multiple of `dt` up to `steps` (the slow path for the modal solution).
fn rk4(car: &PitchPlane, ic: InitialConditions, dt: f64, steps: usize) -> Vec<[f64; 4]> {
    let minv = car.mass_matrix().try_inverse().unwrap();
    let (a, b) = (minv * car.stiffness_matrix(), minv * car.damping_matrix());
    let f = |y: [f64; 4]| {
        let acc = -(a * Vector2::new(y[0], y[1])) - b * Vector2::new(y[2], y[3]);
        [y[2], y[3], acc[0], acc[1]]
    };
    let add = |y: [f64; 4], k: [f64; 4], h: f64| std::array::from_fn(|i| y[i] + h * k[i]);
    let mut y = [ic.z_s, ic.theta, ic.z_s_dot, ic.theta_dot];
    let mut out = vec![y];
    for _ in 0..steps {
        let k1 = f(y);
        let k2 = f(add(y, k1, dt / 2.0));
        let k3 = f(add(y, k2, dt / 2.0));
        let k4 = f(add(y, k3, dt));
        y = std::array::from_fn(|i| y[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        out.push(y);
    }
    out
}

/// The modal free oscillation against RK4 (dt = 1e-3 s over 4 s) to 1e-6 of the largest
/// state component, for z_s, θ and both rates; and the two modes sum to the whole.
fn assert_free_matches_rk4(car: &PitchPlane, ic: InitialConditions) {
    let free = car.free_oscillation(&mut PitchPlane::eigen_workspace(), ic).unwrap();
    let (dt, steps) = (1e-3, 4000);
    let reference = rk4(car, ic, dt, steps);
    let scale = reference.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    for (n, want) in reference.iter().enumerate().step_by(7) {
        let t = n as f64 * dt;
        let got = free.state(t);
        let got = [got.z_s, got.theta, got.z_s_dot, got.theta_dot];
        for i in 0..4 {
            assert!((got[i] - want[i]).abs() <= 1e-6 * scale, "t = {t}, component {i}: {} vs {}", got[i], want[i]);
        }
        let [m1, m2] = [free.mode_state(0, t), free.mode_state(1, t)];
        assert_relative_eq!(m1.z_s + m2.z_s, got[0], epsilon = 1e-12 * scale);
        assert_relative_eq!(m1.theta_dot + m2.theta_dot, got[3], epsilon = 1e-12 * scale);
    }
}
