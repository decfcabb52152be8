//! Half-car tests. References: the printed matrices 10.6–10.8 and the equations 10.2–10.4
//! they come from, the exact split into two quarter cars when ρ = 1 (10.9, 10.88–10.90), the
//! rigid-tyre pitch plane as p → ∞ (Fig. 10.3), and static and symmetry limits.

use super::*;
use crate::models::TwoAxle;
use crate::numeric::eig::{DampedMode, EigenWorkspace};
use approx::assert_relative_eq;
use nalgebra::{Complex, Matrix4, Vector4};
use std::f64::consts::TAU;

/// A road car with inerters and different axles (section 10.7.2 body, seat ahead of G_s).
fn road_car() -> HalfCar {
    let front = Axle { m_n: 60.0, k: 31500.0, c: 2900.0, b: 20.0, p: 250e3 };
    let rear = Axle { m_n: 50.0, k: 28000.0, c: 2600.0, b: 10.0, p: 230e3 };
    HalfCar::new(1000.0, 1620.0, 1.2, 1.5, front, rear, -0.3).unwrap()
}

/// The same car with ρ = 1 (J_y = m_s a1 a2).
fn rho_one_car() -> HalfCar {
    let car = road_car();
    HalfCar { j_y: car.m_s * car.a1 * car.a2, ..car }
}

fn close(a: Complex<f64>, b: Complex<f64>, tol: f64) -> bool {
    (a - b).norm() <= tol * (1.0 + b.norm())
}

/// Eqs. 10.6–10.8 typed as printed; the assembly from the element relations equals them.
#[test]
fn matrices_equal_printed_10_6_to_10_8() {
    let car = road_car();
    let HalfCar { m_s, j_y, a1, a2, m_n1, m_n2, k1, k2, c1, c2, b1, b2, p1, p2, .. } = car;
    #[rustfmt::skip]
    let printed = |x1: f64, x2: f64| Matrix4::new(
        x1 + x2,         x1 * a1 - x2 * a2,             -x1,      -x2,
        x1 * a1 - x2 * a2, x1 * a1 * a1 + x2 * a2 * a2, -x1 * a1, x2 * a2,
        -x1,             -x1 * a1,                      x1,       0.0,
        -x2,             x2 * a2,                       0.0,      x2,
    );
    let m = Matrix4::from_diagonal(&Vector4::new(m_s, j_y, m_n1, m_n2)) + printed(b1, b2);
    let k = printed(k1, k2) + Matrix4::from_diagonal(&Vector4::new(0.0, 0.0, p1, p2));
    assert_relative_eq!(car.mass_matrix(), m, max_relative = 1e-15);
    assert_relative_eq!(car.damping_matrix(), printed(c1, c2), max_relative = 1e-15);
    assert_relative_eq!(car.stiffness_matrix(), k, max_relative = 1e-15);
}

/// The residuals of the equilibrium equations 10.3 with the constitutive equations 10.4 and
/// the congruence 10.2, written out force by force, for a state (w, ẇ, ẅ) and road h.
fn residual_10_2_to_10_4(car: &HalfCar, w: [f64; 4], wd: [f64; 4], wdd: [f64; 4], h: [f64; 2]) -> Vector4<f64> {
    let body = |v: [f64; 4]| [v[0] + car.a1 * v[1], v[0] - car.a2 * v[1]];
    let (z, zd, zdd) = (body(w), body(wd), body(wdd));
    let f1 = -car.k1 * (z[0] - w[2]) - car.c1 * (zd[0] - wd[2]) - car.b1 * (zdd[0] - wdd[2]);
    let f2 = -car.k2 * (z[1] - w[3]) - car.c2 * (zd[1] - wd[3]) - car.b2 * (zdd[1] - wdd[3]);
    let (n1, n2) = (-car.p1 * (w[2] - h[0]), -car.p2 * (w[3] - h[1]));
    Vector4::new(
        car.m_s * wdd[0] - f1 - f2,
        car.j_y * wdd[1] - f1 * car.a1 + f2 * car.a2,
        car.m_n1 * wdd[2] - n1 + f1,
        car.m_n2 * wdd[3] - n2 + f2,
    )
}

/// M ẅ + C ẇ + K w − h equals the force balance of 10.2–10.4 for arbitrary states (the
/// derivation the printed matrices must agree with).
#[test]
fn matrices_follow_from_10_2_to_10_4() {
    let car = road_car();
    let (m, c, k) = (car.mass_matrix(), car.damping_matrix(), car.stiffness_matrix());
    let states = [
        ([0.01, 0.002, -0.003, 0.004], [0.1, -0.05, 0.2, 0.3], [1.0, 2.0, -3.0, 0.5], [0.02, -0.01]),
        ([-0.2, 0.1, 0.05, 0.0], [0.0, 0.3, -0.1, 0.7], [-2.0, 0.4, 9.0, -1.5], [0.0, 0.03]),
    ];
    for (w, wd, wdd, h) in states {
        let v = |a: [f64; 4]| Vector4::from(a);
        let lhs = m * v(wdd) + c * v(wd) + k * v(w) - Vector4::new(0.0, 0.0, car.p1 * h[0], car.p2 * h[1]);
        let rhs = residual_10_2_to_10_4(&car, w, wd, wdd, h);
        assert_relative_eq!(lhs, rhs, epsilon = 1e-9, max_relative = 1e-12);
    }
}

/// Every damped mode is a root of det(μ²M + μC + K) = 0 with its eigenvector, the modes are
/// ordered by ω, and the eigenvector's rates are μ times its displacements.
#[test]
fn damped_modes_solve_10_32() {
    let car = road_car();
    let mut ws = HalfCar::eigen_workspace();
    let modes = car.damped_modes(&mut ws).unwrap();
    assert!(modes.windows(2).all(|p| p[0].omega <= p[1].omega));
    let (m, c, k) = (car.mass_matrix(), car.damping_matrix(), car.stiffness_matrix());
    let cplx = |a: Matrix4<f64>| a.map(|v| Complex::new(v, 0.0));
    for mode in modes {
        let mu = mode.mu;
        let q = cplx(m) * (mu * mu) + cplx(c) * mu + cplx(k);
        let x = Vector4::from_fn(|i, _| ws.vector(mode.index, i));
        let rate = Vector4::from_fn(|i, _| ws.vector(mode.index, 4 + i));
        assert!((q * x).norm() <= 1e-10 * q.norm() * x.norm(), "mode {mode:?}");
        assert!((rate - x * mu).norm() <= 1e-10 * rate.norm());
        assert!(mode.zeta > 0.0 && mode.zeta < 1.0 && mode.f_d() > 0.5);
    }
    // two body modes near 1.2 Hz, two wheel-hop modes near 10 Hz
    assert!(modes[1].f_d() < 2.0 && modes[2].f_d() > 5.0);
}

/// Eq. 10.9 with ρ = 1: the half car is exactly two quarter cars with sprung masses m_s a2/l
/// and m_s a1/l, each with its own axle (including the inerters). Their damped modes, taken
/// together and sorted by ω, are the half car's to 1e-9.
#[test]
fn rho_one_modes_are_two_quarter_cars() {
    let car = rho_one_car();
    let qcs = car.quarter_cars().unwrap();
    let mut ws4 = EigenWorkspace::new(4);
    let mut expected: Vec<DampedMode> = qcs.iter().flat_map(|qc| qc.damped_modes(&mut ws4).unwrap().modes).collect();
    expected.sort_by(|a, b| a.omega.total_cmp(&b.omega));
    let modes = car.damped_modes(&mut HalfCar::eigen_workspace()).unwrap();
    for (got, want) in modes.iter().zip(&expected) {
        assert!(close(got.mu, want.mu, 1e-9), "{:?} vs {:?}", got.mu, want.mu);
        assert_relative_eq!(got.zeta, want.zeta, max_relative = 1e-9);
    }
}

/// Eq. 10.9 with ρ = 1, frequency response: per unit h1 the front body point z1 = z_s + a1 θ,
/// travel and tyre load are the front quarter car's (10.20–10.28) and the rear axle does not
/// move; per unit h2 the same for the rear; and on one road with delay τ = l/u,
/// z_s = (a2 G_1 + a1 G_2 e^{−iΩτ})/l, θ = (G_1 − G_2 e^{−iΩτ})/l. All to 1e-9.
#[test]
fn rho_one_response_is_two_quarter_cars() {
    let car = rho_one_car();
    let [front, rear] = car.quarter_cars().unwrap();
    let frf = car.frf();
    let (l, u) = (car.l(), 15.0);
    for f in [0.3, 1.1, 1.4, 3.0, 9.0, 11.5, 40.0] {
        let omega = TAU * f;
        let r = frf.axle_inputs(omega);
        let (g1, g2) = (front.gains(omega), rear.gains(omega));
        assert!(close(r.front.z_s + r.front.theta * car.a1, g1.z, 1e-9));
        assert!(close(r.front.travel[0], g1.travel, 1e-9) && close(r.front.tyre_load[0], g1.tyre_load * car.p1, 1e-9));
        assert!(close(r.front.z_s - r.front.theta * car.a2, Complex::new(0.0, 0.0), 1e-9));
        assert!(close(r.front.tyre_load[1], Complex::new(0.0, 0.0), 1e-9 * car.p2));
        assert!(close(r.rear.z_s - r.rear.theta * car.a2, g2.z, 1e-9));
        assert!(close(r.rear.travel[1], g2.travel, 1e-9) && close(r.rear.tyre_load[1], g2.tyre_load * car.p2, 1e-9));
        let delay = Complex::from_polar(1.0, -omega * l / u);
        let road = frf.road(omega, u);
        assert!(close(road.z_s, (g1.z * car.a2 + g2.z * delay * car.a1) / l, 1e-9));
        assert!(close(road.theta, (g1.z - g2.z * delay) / l, 1e-9));
        assert!(close(road.z_seat, road.z_s - road.theta * car.x_seat, 1e-12));
        assert!(close(road.travel[1], g2.travel * delay, 1e-9));
        assert!(close(road.tyre_load[1], g2.tyre_load * delay * car.p2, 1e-9));
    }
}

/// Static limit Ω → 0 of a unit front input: no spring deflects (the body is free), so the
/// front axle rises by 1, the rear stays: z_s = a2/l, θ = 1/l, z_seat = (a2 − x_seat)/l,
/// zero travel and tyre load.
#[test]
fn static_front_input_tilts_the_body() {
    let car = road_car();
    let r = car.frf().axle_inputs(1e-7).front;
    let l = car.l();
    assert!(close(r.z_s, Complex::new(car.a2 / l, 0.0), 1e-9));
    assert!(close(r.theta, Complex::new(1.0 / l, 0.0), 1e-9));
    assert!(close(r.z_seat, Complex::new((car.a2 - car.x_seat) / l, 0.0), 1e-9));
    for i in 0..2 {
        assert!(r.travel[i].norm() < 1e-9 && r.tyre_load[i].norm() < 1e-9 * car.p1);
    }
}

/// A symmetric car (a1 = a2, equal axles) on in-phase input (delay 0) does not pitch; with
/// the wheelbase delay of a real road it does.
#[test]
fn symmetric_car_in_phase_does_not_pitch() {
    let axle = Axle { m_n: 45.0, k: 30000.0, c: 2800.0, b: 15.0, p: 240e3 };
    let car = HalfCar::new(1000.0, 1500.0, 1.35, 1.35, axle, axle, 0.4).unwrap();
    let frf = car.frf();
    let mut pitched = 0.0f64;
    for f in [0.2, 1.0, 1.3, 4.0, 10.0, 30.0] {
        let r = frf.axle_inputs(TAU * f);
        let in_phase = r.delayed(0.0);
        assert!(in_phase.theta.norm() * car.l() <= 1e-12 * in_phase.z_s.norm(), "f = {f}: {:?}", in_phase.theta);
        assert!((in_phase.travel[0] - in_phase.travel[1]).norm() <= 1e-12 * in_phase.travel[0].norm());
        let road = frf.road(TAU * f, 20.0);
        pitched = pitched.max(road.theta.norm() * car.l() / road.z_s.norm());
    }
    assert!(pitched > 0.1, "the delayed road should pitch the car: {pitched}");
}

/// Maximum relative distance of the half car's two body modes from the pitch plane's.
fn body_mode_error(car: &HalfCar) -> f64 {
    let pp = car.pitch_plane().unwrap().damped_modes(&mut crate::models::pitch_plane::PitchPlane::eigen_workspace());
    let half = car.damped_modes(&mut HalfCar::eigen_workspace()).unwrap();
    pp.unwrap().iter().zip(half).map(|(a, b)| (a.mode.mu - b.mu).norm() / a.mode.mu.norm()).fold(0.0, f64::max)
}

/// Fig. 10.3 (top): as the tyres stiffen, the two body modes converge to the rigid-tyre
/// pitch plane's, with an error of order k/p (the series spring kp/(k + p) = k(1 − k/p + …)):
/// each tenfold stiffening divides the error by about ten.
#[test]
fn stiff_tyres_converge_to_pitch_plane() {
    let base = HalfCar { b1: 0.0, b2: 0.0, ..road_car() };
    let errors: Vec<f64> = [1e2, 1e3, 1e4, 1e5]
        .iter()
        .map(|s| body_mode_error(&HalfCar { p1: s * base.k1, p2: s * base.k2, ..base }))
        .collect();
    for pair in errors.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!((8.0..12.5).contains(&ratio), "errors {errors:?}");
    }
    assert!(errors[0] > 1e-3 && errors[3] < 1e-5, "errors {errors:?}");
    assert!(road_car().pitch_plane().is_err());
}

/// Bad input gives an error naming the parameter; the stuck damper is refused.
#[test]
fn bad_input_names_the_parameter() {
    let ok = road_car();
    let cases = [
        (HalfCar { m_s: -1.0, ..ok }, "m_s"),
        (HalfCar { j_y: 0.0, ..ok }, "J_y"),
        (HalfCar { a1: f64::NAN, ..ok }, "a1"),
        (HalfCar { a2: 0.0, ..ok }, "a2"),
        (HalfCar { m_n1: 0.0, ..ok }, "m_n1"),
        (HalfCar { m_n2: f64::INFINITY, ..ok }, "m_n2"),
        (HalfCar { k1: -3.0, ..ok }, "k1"),
        (HalfCar { k2: 0.0, ..ok }, "k2"),
        (HalfCar { c1: f64::INFINITY, ..ok }, "c1"),
        (HalfCar { c2: -1.0, ..ok }, "c2"),
        (HalfCar { b1: -1.0, ..ok }, "b1"),
        (HalfCar { b2: f64::NAN, ..ok }, "b2"),
        (HalfCar { p1: 0.0, ..ok }, "p1"),
        (HalfCar { p2: f64::INFINITY, ..ok }, "p2"),
        (HalfCar { x_seat: f64::NAN, ..ok }, "x_seat"),
    ];
    for (car, name) in cases {
        let msg = car.validated().unwrap_err().to_string();
        assert!(msg.contains(&format!("`{name}`")), "{msg}");
    }
    let stuck = HalfCar { c1: f64::INFINITY, ..ok }.validated().unwrap_err().to_string();
    assert!(stuck.contains("stuck damper"), "{stuck}");
}

/// The wheel-eliminating solve equals the pivoted 4×4 LU of the whole dynamic stiffness, for
/// inerters, asymmetric axles and frequencies from 0.01 to 300 Hz.
#[test]
fn schur_solve_equals_full_lu() {
    let front = Axle { m_n: 52.0, k: 31500.0, c: 2900.0, b: 20.0, p: 250e3 };
    let rear = Axle { m_n: 41.0, k: 26000.0, c: 2300.0, b: 0.0, p: 200e3 };
    for car in [road_car(), HalfCar::new(950.0, 1700.0, 1.1, 1.6, front, rear, -0.4).unwrap()] {
        let frf = car.frf();
        for f in [0.01, 0.5, 1.2, 3.0, 11.0, 40.0, 300.0] {
            let (a, b) = (frf.axle_inputs(TAU * f), frf.axle_inputs_lu(TAU * f));
            for (x, y) in [(a.front, b.front), (a.rear, b.rear)] {
                let pairs =
                    [(x.z_s, y.z_s), (x.theta, y.theta), (x.travel[0], y.travel[0]), (x.travel[1], y.travel[1])];
                for (u, v) in pairs {
                    // displacements per unit road input are O(1): travel at 0.01 Hz is a
                    // difference of such numbers, exact only to ~1e-16 absolute
                    assert!((u - v).norm() <= 1e-10 * v.norm() + 1e-14, "f = {f}: {u} vs {v}");
                }
                for i in 0..2 {
                    assert!((x.tyre_load[i] - y.tyre_load[i]).norm() <= 1e-10 * y.tyre_load[i].norm() + 1e-14 * car.p1);
                }
            }
        }
    }
}
