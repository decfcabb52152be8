//! The half car's road statistics with the wheelbase delay, certified by adaptive
//! quadrature, and their error estimate, against the independent reference band integral of
//! the dense model's responses (`dense_tests::dense_half_car`, assembled from the elements:
//! nothing of the model's own frequency response is reused).

use super::dense_tests::dense_half_car;
use super::{Axle, HalfCar};
use crate::models::{Solved, TwoAxle};
use crate::road::quadrature;
use crate::road::{Band, Method, Road, RoadPoint, RoadSetup, RoadWorkspace};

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
