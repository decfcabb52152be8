//! Criterion benchmarks, one group per model kernel, so that regressions show up per kernel:
//! `cargo bench --bench kernels`. The whole-run workloads W1–W8 are in `benches/README.md`.

use criterion::{Criterion, criterion_group, criterion_main};
use ridestudy::models::Solved;
use ridestudy::models::full_car::FullCar;
use ridestudy::models::half_car::{Axle, HalfCar};
use ridestudy::models::pitch_plane::PitchPlane;
use ridestudy::models::quarter_car::{
    PeakWorkspace, QuarterCar, Response, kernel, quarter_car_variances_closed, quarter_car_variances_lyapunov,
};
use ridestudy::numeric::roots::quartic;
use ridestudy::numeric::state_space::CovarianceWorkspace;
use ridestudy::road::coherence::Coherence;
use ridestudy::road::quadrature::FrequencyGrid;
use ridestudy::road::{Band, DEFAULT_RTOL, Method, Road, RoadPoint, RoadSetup, RoadWorkspace};
use std::f64::consts::TAU;
use std::hint::black_box;

fn road_car() -> QuarterCar {
    let car = QuarterCar::new(1000.0, 100.0, 70e3, 1.0, 40.0, 560e3).unwrap();
    car.with_c(car.c_opt())
}

const ROAD: RoadPoint = RoadPoint { b: 1e-6, w: 2.0, u: 25.0 };

fn quarter_car(c: &mut Criterion) {
    let mut g = c.benchmark_group("quarter_car");
    let car = road_car();
    let grid = FrequencyGrid::new(0.5, 50.0, 512, false);
    g.bench_function("complex gains at 512 frequencies", |b| {
        b.iter(|| grid.f.iter().map(|&f| black_box(&car).gains(TAU * f).body_acc.norm()).sum::<f64>())
    });
    let mut eig = QuarterCar::eigen_workspace();
    g.bench_function("damped modes (faer, 4x4 state space)", |b| {
        b.iter(|| black_box(&car).damped_modes(&mut eig).unwrap())
    });
    let mut peaks = PeakWorkspace::new(0.1, 100.0, 241);
    g.bench_function("peak of body acceleration (scan + Brent)", |b| {
        b.iter(|| black_box(&car).peak(Response::BodyAcc, &mut peaks))
    });
    g.bench_function("c_tangent (10.42 exact)", |b| b.iter(|| black_box(&car).c_tangent().unwrap()));
    g.finish();
}

fn road_setup(band: Band, method: Method, w: f64) -> RoadSetup {
    RoadSetup::new(&Road { band, points: 512, method, rtol: DEFAULT_RTOL }, &[w])
}

fn road(c: &mut Criterion) {
    let mut g = c.benchmark_group("road");
    let car = road_car();
    let grid = FrequencyGrid::new(0.5, 50.0, 512, false);
    let (weights, _) = grid.road_weights(2.0);
    g.bench_function("quadrature kernel, 512 frequencies", |b| {
        b.iter(|| kernel::sums(black_box(&car), &grid.x, &weights, &grid.wk2, false))
    });
    g.bench_function("quadrature kernel, 512 frequencies, with Wk", |b| {
        b.iter(|| kernel::sums(black_box(&car), &grid.x, &weights, &grid.wk2, true))
    });
    let a = ridestudy::models::quarter_car::characteristic_polynomial(&car);
    g.bench_function("quartic roots with bounds", |b| b.iter(|| quartic(black_box(a))));
    let mut ws = RoadWorkspace::default();
    for (label, band, method, w, with_wk) in [
        ("certified, band, w = 2 (partial fractions)", Band::Hz(0.5, 50.0), Method::Auto, 2.0, false),
        ("certified, band, w = 2, with Wk (partial fractions)", Band::Hz(0.5, 50.0), Method::Auto, 2.0, true),
        ("certified, band, w = 2.5 (adaptive Gauss-Kronrod)", Band::Hz(0.5, 50.0), Method::Auto, 2.5, false),
        ("fixed grid with its estimate, 513 frequencies", Band::Hz(0.5, 50.0), Method::Quadrature, 2.0, false),
        ("certified, full band, w = 2 (I4)", Band::Full, Method::Auto, 2.0, false),
    ] {
        let setup = road_setup(band, method, w);
        let road = RoadPoint { w, ..ROAD };
        g.bench_function(label, |b| b.iter(|| setup.quarter_car(black_box(&car), road, with_wk, &mut ws).unwrap()));
    }
    g.bench_function("exact variances, closed form (I4)", |b| {
        b.iter(|| quarter_car_variances_closed(black_box(&car), 1e-6, 25.0))
    });
    let mut ws = CovarianceWorkspace::default();
    g.bench_function("exact variances, Lyapunov (4 states)", |b| {
        b.iter(|| quarter_car_variances_lyapunov(black_box(&car), 1e-6, 25.0, false, &mut ws))
    });
    g.bench_function("exact variances with Wk, Lyapunov (12 states)", |b| {
        b.iter(|| quarter_car_variances_lyapunov(black_box(&car), 1e-6, 25.0, true, &mut ws))
    });
    g.finish();
}

fn pitch_plane(c: &mut Criterion) {
    let mut g = c.benchmark_group("pitch_plane");
    let car = PitchPlane::new(1000.0, 1620.0, 1.2, 1.5, 31500.0, 28000.0, 0.0936 * 31500.0, 0.0936 * 28000.0).unwrap();
    g.bench_function("undamped modes and nodes", |b| b.iter(|| black_box(&car).undamped_modes()));
    let mut eig = PitchPlane::eigen_workspace();
    g.bench_function("damped modes with moving nodes (faer)", |b| {
        b.iter(|| black_box(&car).damped_modes(&mut eig).unwrap())
    });
    g.finish();
}

fn half_car(c: &mut Criterion) {
    let mut g = c.benchmark_group("half_car");
    let axle = |m_n: f64, k: f64| Axle { m_n, k, c: 0.0936 * k, b: 0.0, p: 8.0 * k };
    let car = HalfCar::new(1000.0, 1620.0, 1.2, 1.5, axle(55.6, 31500.0), axle(44.4, 28000.0), -0.3).unwrap();
    let mut eig = HalfCar::eigen_workspace();
    let mut ws = RoadWorkspace::default();
    for (label, method) in [
        ("certified RMS with the wheelbase delay (adaptive)", Method::Auto),
        ("RMS on the fixed grid, 513 frequencies", Method::Quadrature),
    ] {
        let setup = road_setup(Band::Hz(0.5, 80.0), method, 2.0);
        g.bench_function(label, |b| {
            b.iter(|| setup.half_car(black_box(&car), ROAD, Solved::No, &mut eig, &mut ws).unwrap())
        });
    }
    g.bench_function("damped modes (faer, 8x8 state space)", |b| {
        b.iter(|| black_box(&car).damped_modes(&mut eig).unwrap())
    });
    g.finish();
}

/// The full car of `studies/full-car-arb.toml` (1400 kg, tracks 1.55/1.53 m, front bar
/// 20 kN/m) on the class C road at 25 m/s, the seat off the centre line: one certified RMS
/// point (12 responses, the 14 poles placing the panels) per coherence.
fn full_car(c: &mut Criterion) {
    let mut g = c.benchmark_group("full_car");
    let axle = |m_n: f64, k: f64| Axle { m_n, k, c: 0.08 * k, b: 0.0, p: 9.0 * k };
    let car = FullCar {
        m_s: 1400.0,
        j_x: 504.0,
        j_y: 2526.0,
        a1: 1.215,
        a2: 1.485,
        t1: 1.55,
        t2: 1.53,
        front: axle(42.35, 24000.0),
        rear: axle(34.65, 19636.0),
        k_arb: [20000.0, 0.0],
        x_seat: 0.1,
        y_seat: 0.37,
    }
    .validated()
    .unwrap();
    let mut eig = FullCar::eigen_workspace();
    let mut ws = RoadWorkspace::default();
    let setup = road_setup(Band::Hz(0.5, 80.0), Method::Auto, 2.0);
    let road = RoadPoint { b: 2.56e-6, w: 2.0, u: 25.0 };
    for (label, coherence) in [
        ("certified RMS, isotropic tracks (adaptive)", Coherence::Isotropic),
        ("certified RMS, independent tracks (adaptive)", Coherence::Independent),
    ] {
        g.bench_function(label, |b| {
            b.iter(|| setup.full_car(black_box(&car), road, coherence, Solved::No, &mut eig, &mut ws).unwrap())
        });
    }
    g.bench_function("damped modes (faer, 14x14 state space)", |b| {
        b.iter(|| black_box(&car).damped_modes(&mut eig).unwrap())
    });
    g.finish();
}

fn samples(c: &mut Criterion) {
    use ridestudy::numeric::sample::{Method, unit};
    let mut g = c.benchmark_group("samples");
    for (label, method) in [
        ("Sobol' point, 6 coordinates", Method::Sobol),
        ("LHS point, 6 coordinates", Method::Lhs),
        ("random point, 6 coordinates", Method::Random),
    ] {
        let mut i = 0u64;
        g.bench_function(label, |b| {
            b.iter(|| {
                i = (i + 7919) % (1 << 20);
                (0..6).map(|d| unit(method, 1, 1 << 20, black_box(i), d)).sum::<f64>()
            })
        });
    }
    // what a run pays: the next point of a walk (Gray-code step and the scrambles)
    let mut walker = ridestudy::numeric::sample::Walker::new(Method::Sobol, 1, 1 << 30, 6, 0);
    g.bench_function("Sobol' walk, next point, 6 coordinates", |b| {
        b.iter(|| {
            walker.advance();
            (0..6).map(|d| walker.coordinate(black_box(d))).sum::<f64>()
        })
    });
    g.finish();
}

fn time_domain(c: &mut Criterion) {
    use ridestudy::models::G;
    use ridestudy::models::time::car::{Drive, MAX_WHEELS};
    use ridestudy::models::time::{Car, Corner, DamperLaw, Simulation, Stops};
    use ridestudy::road::profile::{Profile, Synth};
    let mut g = c.benchmark_group("time domain");
    g.sample_size(10);
    // W8's quarter car (bilinear damper, bump stop, lift-off) on 10 s of a synthesised class C
    // road at 20 m/s, certified (both integrations)
    let stops = Stops { bump_gap: 0.045, k_bump: 260e3, rebound_gap: f64::INFINITY, k_rebound: 0.0 };
    let damper = DamperLaw::Bilinear { bump: 1200.0, rebound: 3000.0 };
    let corner =
        Corner { x: 0.0, y: 0.0, track: 0, m_n: 42.0, k: 24e3, b: 0.0, p: 210e3, damper, stops, n0: 362.0 * G };
    let car = Car {
        nb: 1,
        body: [320.0, 0.0, 0.0],
        corners: [corner; MAX_WHEELS],
        nw: 1,
        bars: [(0, 0, 0.0); 2],
        seat: [1.0, 0.0, 0.0],
        a1: 0.0,
        lift_off: true,
        curves: &[],
    };
    let road = Profile::new_synthesized(
        &Synth { seed: 1, length: 200.0 },
        1,
        256e-8,
        2.0,
        (0.5, 80.0),
        20.0,
        &|_| 0.0,
        vec![],
    );
    let drive = Drive::new(&car, &road, 20.0, 0.0, 0.0).expect("a regular car");
    let mut sim = Simulation::new();
    g.bench_function("quarter car, 10 s on class C, certified", |b| b.iter(|| sim.run(black_box(&drive), 10.0, 1e-6)));
    g.finish();
}

criterion_group!(benches, quarter_car, road, pitch_plane, half_car, full_car, samples, time_domain);
criterion_main!(benches);
