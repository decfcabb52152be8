//! Layout tests: the default layout against the plain model, the realisation's modes against
//! the physical determinant evaluated from the network, Lyapunov against wide-band quadrature.

use super::*;
use crate::models::quarter_car::QuarterCar;
use crate::models::quarter_car::quarter_car_variances_lyapunov;
use crate::road::quadrature::FrequencyGrid;
use approx::assert_relative_eq;

fn values(pairs: &[(&str, f64)]) -> [f64; ELEMENTS.len()] {
    let mut v = [0.0; ELEMENTS.len()];
    for (name, value) in pairs {
        v[ELEMENTS.iter().position(|e| e == name).unwrap()] = *value;
    }
    v
}

fn placeholder() -> DampedMode {
    DampedMode { mu: Complex::new(0.0, 0.0), omega: 0.0, zeta: 0.0, omega_d: 0.0, index: 0 }
}

const Q: f64 = 2.0 * std::f64::consts::PI * std::f64::consts::PI * 1e-6 * 20.0;

/// `k | c | b` reproduces the plain quarter car to 1e-12: gains, modes, exact variances.
#[test]
fn default_layout_equals_the_plain_model() {
    let net = Network::parse("k | c | b").unwrap();
    let plain = QuarterCar::new(1000.0, 100.0, 70e3, 6614.4, 60.0, 560e3).unwrap();
    let car = LayoutCar::new(1000.0, 100.0, 560e3, &net, values(&[("k", 70e3), ("c", 6614.4), ("b", 60.0)])).unwrap();
    for f in [0.1, 1.0, 1.3, 5.0, 12.0, 40.0, 150.0] {
        let (a, b) = (car.gains(TAU * f), plain.gains(TAU * f));
        for (u, v) in
            [(a.z, b.z), (a.y, b.y), (a.tyre_load, b.tyre_load), (a.travel, b.travel), (a.body_acc, b.body_acc)]
        {
            assert!((u - v).norm() <= 1e-12 * v.norm().max(1e-3), "f = {f}: {u} vs {v}");
        }
    }
    let mut modes = [placeholder(); 4];
    let n = car.damped_modes(&mut EigenWorkspace::new(4), &mut modes).unwrap();
    assert_eq!(n, 2);
    let reference = plain.damped_modes(&mut EigenWorkspace::new(4)).unwrap();
    for (m, r) in modes.iter().zip(&reference.modes) {
        assert_relative_eq!(m.omega, r.omega, max_relative = 1e-12);
        assert_relative_eq!(m.zeta, r.zeta, max_relative = 1e-12);
    }
    assert_relative_eq!(car.shape(modes[0].mu), reference.shape_1, max_relative = 1e-10);
    let mut ws = CovarianceWorkspace::default();
    let got = car.variances(Q, true, &mut ws).unwrap();
    let want = quarter_car_variances_lyapunov(&plain, 1e-6, 20.0, true, &mut ws).unwrap();
    assert_relative_eq!(got.body_acc, want.body_acc, max_relative = 1e-12);
    assert_relative_eq!(got.body_acc_wk, want.body_acc_wk, max_relative = 1e-11);
    assert_relative_eq!(got.tyre_load, want.tyre_load, max_relative = 1e-12);
    assert_relative_eq!(got.travel, want.travel, max_relative = 1e-12);
}

/// The road car with two networks from Smith's paper: a damper in series with an inerter
/// beside the spring, and a spring–damper (Maxwell) in series with a parallel inerter.
fn layouts() -> Vec<(Network, [f64; ELEMENTS.len()])> {
    vec![
        // b_s = 800 kg: with less the body mode is nearly undamped (ζ = 0.002 at 80 kg), which
        // the exact path handles but a quadrature cannot resolve
        (Network::parse("k | (c_s - b_s)").unwrap(), values(&[("k", 70e3), ("c_s", 8000.0), ("b_s", 800.0)])),
        (
            Network::parse("k | c | ((k_s | c_s) - b_s)").unwrap(),
            values(&[("k", 70e3), ("c", 3000.0), ("k_s", 30e3), ("c_s", 2000.0), ("b_s", 50.0)]),
        ),
    ]
}

/// Every mode of the realisation is a root of the physical determinant
/// (m_s μ² + S)(m_n μ² + S + p) − S², with S(μ) = μY(μ) evaluated from the network itself.
#[test]
fn realisation_modes_are_roots_of_the_physical_determinant() {
    for (net, v) in layouts() {
        let car = LayoutCar::new(1000.0, 100.0, 560e3, &net, v).unwrap();
        let mut ws = EigenWorkspace::new(4);
        let mut modes = [placeholder(); 8];
        let n = car.damped_modes(&mut ws, &mut modes).unwrap();
        assert!(n >= 2);
        for mode in &modes[..n] {
            let mu = mode.mu;
            let s = mu * net.admittance(&v, mu);
            let det = (mu * mu * car.m_s + s) * (mu * mu * car.m_n + s + car.p) - s * s;
            let scale = (mu * mu * car.m_s).norm() * (mu * mu * car.m_n + car.p).norm();
            assert!(det.norm() < 1e-9 * scale, "{mu}: |det| = {} vs {scale}", det.norm());
        }
    }
}

/// Lyapunov (realisation) against wide-band quadrature of the gains (network evaluated at
/// iΩ, tails added): two independent routes, 1e-6.
#[test]
fn lyapunov_equals_wide_band_quadrature() {
    let grid = FrequencyGrid::new(0.0, 0.0, 4096, true);
    for (net, v) in layouts() {
        let car = LayoutCar::new(1000.0, 100.0, 560e3, &net, v).unwrap();
        let exact = car.variances(Q, true, &mut CovarianceWorkspace::default()).unwrap();
        let shape = |f: f64| 1e-6 * 20.0 * f.powi(-2);
        let quad = |r: usize| {
            grid.integrate(|i| {
                let g = car.gains(TAU * grid.f[i]);
                let h2 = match r {
                    0 => g.body_acc.norm_sqr(),
                    1 => g.body_acc.norm_sqr() * grid.wk2[i],
                    2 => (g.tyre_load * car.p).norm_sqr(),
                    _ => g.travel.norm_sqr(),
                };
                h2 * shape(grid.f[i])
            })
            .unwrap()
        };
        assert_relative_eq!(exact.body_acc, quad(0), max_relative = 1e-6);
        assert_relative_eq!(exact.body_acc_wk, quad(1), max_relative = 1e-6);
        assert_relative_eq!(exact.tyre_load, quad(2), max_relative = 1e-6);
        assert_relative_eq!(exact.travel, quad(3), max_relative = 1e-6);
    }
}

/// A layout without any damping has an undamped mode: its variances are an error, not a
/// number.
#[test]
fn undamped_layout_has_no_variance() {
    let net = Network::parse("k | (k_s - b_s)").unwrap();
    let car = LayoutCar::new(1000.0, 100.0, 560e3, &net, values(&[("k", 70e3), ("k_s", 2e4), ("b_s", 50.0)])).unwrap();
    assert!(car.variances(Q, false, &mut CovarianceWorkspace::default()).is_err());
}

/// The real-polynomial spectrum equals the squared moduli of the complex gains.
#[test]
fn spectrum_equals_the_squared_gains() {
    let more = [
        (Network::parse("k | c | b").unwrap(), values(&[("k", 70e3), ("c", 6614.4), ("b", 60.0)])),
        (Network::parse("k | (k_s - c_s)").unwrap(), values(&[("k", 70e3), ("k_s", 35e3), ("c_s", 6614.0)])),
    ];
    for (net, v) in layouts().into_iter().chain(more) {
        let car = LayoutCar::new(1000.0, 100.0, 560e3, &net, v).unwrap();
        let spectrum = car.spectrum();
        for f in [0.05, 0.5, 1.0, 1.25, 3.0, 8.0, 12.6, 30.0, 100.0, 400.0] {
            let g = car.gains(TAU * f);
            let want = [g.body_acc.norm_sqr(), (g.tyre_load * car.p).norm_sqr(), g.travel.norm_sqr()];
            for (got, want) in spectrum.squared_gains(TAU * f).into_iter().zip(want) {
                assert_relative_eq!(got, want, max_relative = 1e-10);
            }
        }
    }
}

/// One eigen-decomposition serves a point: the modes read from the workspace that
/// `characteristic_roots` solved are the ones `damped_modes` solves afresh, and the roots are
/// those modes (a three-element layout, whose realisation has more states than the car).
#[test]
fn the_roots_workspace_holds_the_modes() {
    let net = Network::parse("k | (c - k_s)").unwrap();
    let car = LayoutCar::new(1000.0, 100.0, 560e3, &net, values(&[("k", 70e3), ("c", 5000.0), ("k_s", 9e4)])).unwrap();
    let mut shared = EigenWorkspace::new(4);
    let roots = car.characteristic_roots(&mut shared).unwrap();
    let mut from_roots = [placeholder(); 12];
    let n = crate::numeric::eig::damped_modes(&shared, &mut from_roots);
    let mut fresh = [placeholder(); 12];
    let m = car.damped_modes(&mut EigenWorkspace::new(2), &mut fresh).unwrap();
    assert_eq!((n, roots.n), (m, 5), "the car's two modes among the five roots of its realisation");
    for (a, b) in from_roots[..n].iter().zip(&fresh[..m]) {
        assert_eq!((a.mu, a.omega, a.zeta), (b.mu, b.omega, b.zeta));
        let root = roots.roots[..roots.n].iter().find(|r| (**r - a.mu).norm() <= 1e-12 * a.mu.norm());
        assert!(root.is_some() || a.mu.im == 0.0, "mode {} not among the roots {:?}", a.mu, &roots.roots[..roots.n]);
    }
}
