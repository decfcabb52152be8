//! The full car's road statistics with the planes' modal sums at the quadrature's nodes
//! against the same quadrature on the direct solves, on random cars.

use super::FullCar;
use crate::models::Solved;
use crate::models::half_car::Axle;
use crate::road::coherence::Coherence;
use crate::road::{Band, Method, Road, RoadPoint, RoadSetup, RoadWorkspace};
use nalgebra::Complex;

const RTOL: f64 = 1e-8;

/// A deterministic stream of uniform numbers in [0, 1) (64-bit LCG, Knuth's constants).
struct Uniform(u64);

impl Uniform {
    fn between(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// A random road car, the dampers from ζ ≈ 0.3 down to about 10⁻³ (log-uniform factor),
/// inerters and anti-roll bars on some.
fn random_car(rng: &mut Uniform) -> FullCar {
    let m_s = rng.between(900.0, 2200.0);
    let mut axle = |m_s: f64| {
        let k = rng.between(15e3, 40e3);
        let c = rng.between(3e-3f64.ln(), 0.0).exp() * 0.6 * (k * m_s).sqrt();
        let b = if rng.between(0.0, 1.0) < 0.5 { 0.0 } else { rng.between(1.0, 10.0) };
        Axle { m_n: rng.between(25.0, 60.0), k, c, b, p: rng.between(150e3, 300e3) }
    };
    let (front, rear) = (axle(0.25 * m_s), axle(0.25 * m_s));
    let (a1, a2) = (rng.between(1.0, 1.6), rng.between(1.0, 1.6));
    FullCar {
        m_s,
        j_x: m_s * rng.between(0.25, 0.45),
        j_y: m_s * a1 * a2 * rng.between(0.7, 1.3),
        a1,
        a2,
        t1: rng.between(1.4, 1.7),
        t2: rng.between(1.4, 1.7),
        front,
        rear,
        k_arb: [rng.between(0.0, 40e3), rng.between(0.0, 20e3)],
        x_seat: rng.between(-1.0, 1.0),
        y_seat: rng.between(-0.5, 0.5),
    }
    .validated()
    .unwrap()
}

/// Every RMS of random full cars, lightly damped ones among them, at speeds down to 1 m/s
/// (τ·f_hi up to about 220) and on identical, independent and isotropic tracks, with the
/// modal sums (which each case must use) against the direct solves: within `rtol` of each
/// other, both certified.
#[test]
fn modal_rms_equal_the_direct_quadrature_on_random_full_cars() {
    let mut rng = Uniform(7031);
    let road_config = Road { band: Band::Hz(0.5, 80.0), points: 512, method: Method::Auto, rtol: RTOL };
    let setup = RoadSetup::new(&road_config, &[2.0]).with_coherence_tables(&[2.0]);
    for case in 0..12 {
        let car = random_car(&mut rng);
        let road = RoadPoint { b: 2.56e-6, w: 2.0, u: [1.0, 5.0, 15.0, 40.0][case % 4] };
        let coherence = [Coherence::Isotropic, Coherence::Independent, Coherence::Identical][case % 3];
        let mut eig = FullCar::eigen_workspace();
        car.damped_modes(&mut eig).unwrap();
        assert!(car.frf().modal(&eig, 0.1 * RTOL).is_some(), "case {case}: the modal sums are not used");
        let mut ws = RoadWorkspace::default();
        let modal = setup.full_car_with(&car, road, coherence, Solved::Yes, &mut eig, &mut ws, true).unwrap();
        let direct = setup.full_car_with(&car, road, coherence, Solved::Yes, &mut eig, &mut ws, false).unwrap();
        let rms = |r: &super::FullCarRms| {
            let mut v = vec![r.seat_acc, r.seat_acc_wk, r.pitch_acc, r.roll_acc];
            v.extend(r.tyre_load);
            v.extend(r.travel);
            v
        };
        for (i, (m, d)) in rms(&modal).iter().zip(rms(&direct)).enumerate() {
            // identical tracks: no roll at all, both paths exactly 0
            let off = if d == 0.0 { m.abs() } else { (m / d - 1.0).abs() };
            assert!(off <= RTOL, "case {case}, u = {}, {coherence:?}: response {i}: {m} vs {d}", road.u);
        }
        assert!(modal.error <= 0.5 * RTOL && direct.error <= 0.5 * RTOL, "case {case}: {modal:?} {direct:?}");
    }
}

/// A car whose roll plane is its pitch motion again (a1 = a2 = a, both tracks 2a, J_x = J_y,
/// the axles alike, no bars): the pitch and roll modes coincide to round-off, so the
/// eigensolver's vectors for them may mix the planes. Whatever it returns, the statistics
/// with the modal sums allowed are those of the direct solves within `rtol`, certified; and
/// when a returned vector does mix the planes, the modal sums are refused and the direct
/// solves answer alone, to the bit.
#[test]
fn coinciding_pitch_and_roll_modes_keep_every_rms_right() {
    let road_config = Road { band: Band::Hz(0.5, 80.0), points: 512, method: Method::Auto, rtol: RTOL };
    let setup = RoadSetup::new(&road_config, &[2.0]).with_coherence_tables(&[2.0]);
    let mut mixed_cases = 0;
    for (m_s, a, c) in [(1200.0, 1.3, 1500.0), (1600.0, 1.45, 300.0), (900.0, 1.1, 2500.0)] {
        let axle = Axle { m_n: 40.0, k: 25e3, c, b: 0.0, p: 200e3 };
        let j = m_s * a * a * 0.9;
        let car = FullCar {
            m_s,
            j_x: j,
            j_y: j,
            a1: a,
            a2: a,
            t1: 2.0 * a,
            t2: 2.0 * a,
            front: axle,
            rear: axle,
            k_arb: [0.0, 0.0],
            x_seat: 0.3,
            y_seat: 0.2,
        }
        .validated()
        .unwrap();
        let mut eig = FullCar::eigen_workspace();
        let modes = car.damped_modes(&mut eig).unwrap();
        // the coincidence itself: every pitch mode has a roll twin at its eigenvalue
        let close = |x: Complex<f64>, y: Complex<f64>| (x - y).norm() <= 1e-9 * x.norm();
        let twins = modes.iter().filter(|m| modes.iter().filter(|n| close(m.mu, n.mu)).count() == 2).count();
        assert!(twins >= 4, "m_s {m_s}: {twins} modes with a twin");
        let used = car.frf().modal(&eig, 0.1 * RTOL);
        let mixed = (0..14).filter(|&k| eig.value(k).im >= 0.0).any(|k| {
            let x: [Complex<f64>; 7] = std::array::from_fn(|j| eig.vector(k, j));
            let s = (x[0].norm_sqr()
                + x[1].norm_sqr()
                + ((x[3] + x[4]) * 0.5).norm_sqr()
                + ((x[5] + x[6]) * 0.5).norm_sqr())
            .sqrt();
            let r = (x[2].norm_sqr() + ((x[3] - x[4]) * 0.5).norm_sqr() + ((x[5] - x[6]) * 0.5).norm_sqr()).sqrt();
            s.min(r) > 1e-6 * s.max(r)
        });
        if mixed {
            mixed_cases += 1;
            assert!(used.is_none(), "m_s {m_s}: a mixed vector's plane was taken for one plane");
        }
        for coherence in [Coherence::Isotropic, Coherence::Independent] {
            let road = RoadPoint { b: 2.56e-6, w: 2.0, u: 15.0 };
            let mut ws = RoadWorkspace::default();
            let modal = setup.full_car_with(&car, road, coherence, Solved::Yes, &mut eig, &mut ws, true).unwrap();
            let direct = setup.full_car_with(&car, road, coherence, Solved::Yes, &mut eig, &mut ws, false).unwrap();
            if used.is_none() {
                assert_eq!(modal, direct, "m_s {m_s}, {coherence:?}: not the direct solves alone");
            }
            let pairs = [
                (modal.seat_acc, direct.seat_acc),
                (modal.pitch_acc, direct.pitch_acc),
                (modal.roll_acc, direct.roll_acc),
            ];
            for (i, (m, d)) in pairs.into_iter().chain(modal.tyre_load.into_iter().zip(direct.tyre_load)).enumerate() {
                assert!((m / d - 1.0).abs() <= RTOL, "m_s {m_s}, {coherence:?}: response {i}: {m} vs {d}");
            }
            assert!(modal.error <= 0.5 * RTOL, "m_s {m_s}, {coherence:?}: {modal:?}");
        }
    }
    eprintln!("{mixed_cases} of 3 cars had a vector mixing the planes");
}
