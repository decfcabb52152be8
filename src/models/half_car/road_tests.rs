//! The half car's road statistics with the wheelbase delay, certified by adaptive
//! quadrature, and their error estimate, against the independent reference band integral of
//! the dense model's responses (`dense_tests::dense_half_car`, assembled from the elements:
//! nothing of the model's own frequency response is reused).

use super::dense_tests::dense_half_car;
use super::{Axle, HalfCar};
use crate::models::{Solved, TwoAxle};
use crate::road::quadrature;
use crate::road::{Band, Method, Road, RoadPoint, RoadSetup, RoadWorkspace};
use std::f64::consts::TAU;

const ROAD: RoadPoint = RoadPoint { b: 1e-6, w: 2.0, u: 20.0 };
const RTOL: f64 = 1e-8;

fn setup(band: Band, points: usize, method: Method) -> RoadSetup {
    RoadSetup::new(&Road { band, points, method, rtol: RTOL }, &[2.0])
}

fn half_car(c_scale: f64, u_delay: f64) -> (HalfCar, f64) {
    let front = Axle { m_n: 45.0, k: 31500.0, c: 2900.0 * c_scale, b: 0.0, p: 260e3 };
    let rear = Axle { m_n: 40.0, k: 28000.0, c: 2600.0 * c_scale, b: 8.0, p: 250e3 };
    (HalfCar::new(1000.0, 1620.0, 1.2, 1.5, front, rear, -0.3).unwrap(), u_delay)
}

/// The half car's seven responses with the wheelbase delay, certified by adaptive
/// quadrature, against the reference: normal and light damping, high and low speed.
#[test]
fn half_car_certified() {
    for (c_scale, u) in [(1.0, 25.0), (0.05, 25.0), (1.0, 3.0), (0.2, 8.0)] {
        let (car, u) = half_car(c_scale, u);
        let road = RoadPoint { u, ..ROAD };
        let mut eig = HalfCar::eigen_workspace();
        let modes = car.damped_modes(&mut eig).unwrap();
        let zeta = modes.iter().map(|m| m.zeta).fold(1.0, f64::min);
        let s = setup(Band::Hz(0.5, 80.0), 512, Method::Auto);
        // the modes just decomposed in `eig` serve the statistics, which decompose the car
        // themselves when told the workspace holds none: the same numbers either way
        let r = s.half_car(&car, road, Solved::Yes, &mut eig, &mut RoadWorkspace::default()).unwrap();
        let mut fresh = HalfCar::eigen_workspace();
        let again = s.half_car(&car, road, Solved::No, &mut fresh, &mut RoadWorkspace::default()).unwrap();
        assert_eq!(format!("{r:?}"), format!("{again:?}"), "c×{c_scale}, u = {u}: solved and not");
        let tau = car.l() / u;
        let front = (car.m_n1, car.k1, car.c1, car.b1, car.p1);
        let rear = (car.m_n2, car.k2, car.c2, car.b2, car.p2);
        let dense = dense_half_car((car.m_s, car.j_y, car.a1, car.a2), front, rear, car.x_seat, u);
        let want = quadrature::reference_variances(
            |om| {
                let g = dense.gains(om);
                std::array::from_fn(|i| g[i].norm_sqr())
            },
            [false, true, false, false, false, false, false],
            road,
            0.5,
            80.0,
            // the delay oscillates with period 1/τ in f: the panels resolve it too
            zeta.min(0.5 / (80.0 * tau)),
        );
        let got = [r.seat_acc, r.seat_acc_wk, r.pitch_acc, r.tyre_load[0], r.tyre_load[1], r.travel[0], r.travel[1]];
        for (i, (g, w)) in got.map(|x| x * x).iter().zip(want).enumerate() {
            assert!((g / w - 1.0).abs() <= RTOL, "c×{c_scale}, u = {u}: response {i}: {g} vs {w}");
        }
        assert!(r.error <= 0.5 * RTOL, "estimate {}", r.error);
    }
}

/// A deterministic stream of uniform numbers in [0, 1) (64-bit LCG, Knuth's constants).
struct Uniform(u64);

impl Uniform {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    fn between(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }

    /// Log-uniform in [lo, hi].
    fn log_between(&mut self, lo: f64, hi: f64) -> f64 {
        self.between(lo.ln(), hi.ln()).exp()
    }
}

/// A random road car: every mode underdamped, the dampers from ζ ≈ 0.3 down to about
/// 3·10⁻⁴ (`light` the smallest factor on c), inerters on half of them.
fn random_car(rng: &mut Uniform, light: f64) -> HalfCar {
    let m_s = rng.between(500.0, 2000.0);
    let mut axle = |m_s: f64| {
        let k = rng.between(15e3, 60e3);
        let c = rng.log_between(light, 1.0) * 0.6 * (k * m_s).sqrt();
        let b = if rng.next() < 0.5 { 0.0 } else { rng.between(1.0, 20.0) };
        Axle { m_n: rng.between(20.0, 80.0), k, c, b, p: rng.between(150e3, 300e3) }
    };
    let (front, rear) = (axle(0.5 * m_s), axle(0.5 * m_s));
    let (a1, a2) = (rng.between(0.8, 1.8), rng.between(0.8, 1.8));
    let j_y = m_s * a1 * a2 * rng.between(0.7, 1.3);
    HalfCar::new(m_s, j_y, a1, a2, front, rear, rng.between(-1.0, 1.0)).unwrap()
}

/// The modal sum equals the direct solve of the dynamic stiffness on random cars, lightly
/// damped ones among them, at 300 frequencies from 0.05 to 300 Hz: each gain within 10⁻¹⁰
/// of the direct one (floored at 10⁻³ of its largest), and the sum accepted at that
/// tolerance.
#[test]
fn modal_gains_equal_the_direct_solve_on_random_cars() {
    let mut rng = Uniform(31);
    for case in 0..40 {
        let car = random_car(&mut rng, 1e-3);
        let mut eig = HalfCar::eigen_workspace();
        car.damped_modes(&mut eig).unwrap();
        let frf = car.frf();
        let (sum, _) = frf.modal(&eig, 1e-10).unwrap_or_else(|| panic!("case {case}: {car:?} kept the direct solve"));
        let omegas: Vec<f64> = (0..300).map(|i| TAU * 0.05 * 6000f64.powf(i as f64 / 299.0)).collect();
        let direct: Vec<_> = omegas.iter().map(|&w| frf.plane_gains(w)).collect();
        for e in 0..12 {
            let largest = direct.iter().map(|d| d[e].norm()).fold(0.0, f64::max);
            for (&w, d) in omegas.iter().zip(&direct) {
                let g = sum.eval(w)[e];
                let bound = 1e-10 * d[e].norm().max(1e-3 * largest);
                assert!((g - d[e]).norm() <= bound, "case {case}, gain {e} at {w} rad/s: {g} vs {}", d[e]);
            }
        }
    }
}

/// The certified RMS values with the modal sum at the quadrature's nodes against the same
/// quadrature on the direct solve, on random cars down to ζ ≈ 10⁻³ and at speeds down to
/// 1 m/s (τ·f_hi up to about 290, hundreds of the delay's periods in the band): within
/// `rtol` of each other, both certified.
#[test]
fn modal_rms_equal_the_direct_quadrature_on_random_cars() {
    let mut rng = Uniform(2031);
    let s = setup(Band::Hz(0.5, 80.0), 512, Method::Auto);
    for case in 0..16 {
        let car = random_car(&mut rng, 3e-3);
        let u = [1.0, 4.0, 12.0, 40.0][case % 4];
        let road = RoadPoint { u, ..ROAD };
        let mut eig = HalfCar::eigen_workspace();
        car.damped_modes(&mut eig).unwrap();
        assert!(car.frf().modal(&eig, 0.1 * RTOL).is_some(), "case {case}: the modal sum is not used");
        let mut ws = RoadWorkspace::default();
        let modal = s.half_car_with(&car, road, Solved::Yes, &mut eig, &mut ws, true).unwrap();
        let direct = s.half_car_with(&car, road, Solved::Yes, &mut eig, &mut ws, false).unwrap();
        let rms = |r: &super::HalfCarRms| {
            [r.seat_acc, r.seat_acc_wk, r.pitch_acc, r.tyre_load[0], r.tyre_load[1], r.travel[0], r.travel[1]]
        };
        for (i, (m, d)) in rms(&modal).iter().zip(rms(&direct)).enumerate() {
            assert!((m / d - 1.0).abs() <= RTOL, "case {case}, u = {u}: response {i}: {m} vs {d}");
        }
        assert!(modal.error <= 0.5 * RTOL && direct.error <= 0.5 * RTOL, "case {case}: {modal:?} {direct:?}");
    }
}

/// A car whose front wheel-hop mode is damped to within 10⁻¹² of critical (its two roots
/// all but coalesced, a near-defective pencil): the modal sum is refused and the statistics
/// are those of the direct solve, number for number.
#[test]
fn coalescing_modes_keep_the_direct_solve() {
    let (base, u) = half_car(1.0, 20.0);
    let with_c1 = |c1: f64| HalfCar { c1, ..base };
    let reals = |car: &HalfCar| {
        let mut eig = HalfCar::eigen_workspace();
        car.damped_modes(&mut eig).unwrap();
        (0..8).filter(|&k| eig.value(k).im == 0.0).count()
    };
    // bisect c1 between all modes underdamped and one overdamped
    let (mut lo, mut hi) = (base.c1, 1e6);
    assert!(reals(&with_c1(lo)) == 0 && reals(&with_c1(hi)) > 0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if reals(&with_c1(mid)) == 0 { lo = mid } else { hi = mid }
    }
    assert!(hi - lo <= 1e-12 * hi, "{lo} {hi}");
    for car in [with_c1(lo), with_c1(hi)] {
        let mut eig = HalfCar::eigen_workspace();
        car.damped_modes(&mut eig).unwrap();
        assert!(car.frf().modal(&eig, 0.1 * RTOL).is_none(), "c1 = {}: the modal sum was used", car.c1);
        let s = setup(Band::Hz(0.5, 80.0), 512, Method::Auto);
        let road = RoadPoint { u, ..ROAD };
        let mut ws = RoadWorkspace::default();
        let used = s.half_car(&car, road, Solved::Yes, &mut eig, &mut ws).unwrap();
        let direct = s.half_car_with(&car, road, Solved::Yes, &mut eig, &mut ws, false).unwrap();
        assert_eq!(format!("{used:?}"), format!("{direct:?}"));
    }
}
