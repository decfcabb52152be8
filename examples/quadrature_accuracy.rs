//! Measures the accuracy of the road statistics (README, "Accuracy"):
//! `cargo run --release --example quadrature_accuracy`.
//!
//! For lightly to heavily damped cars, every variance over 0.5–80 Hz is compared with an
//! independent slow rule (8-point Gauss–Legendre on panels of a quarter of the lightest
//! damping ratio in ln f): the certified default (`method = "auto"`, exact partial fractions
//! for w = 2 and adaptive Gauss–Kronrod for w = 2.5) and the fixed grid of
//! `method = "quadrature"` at 512 points, each with the error it estimates for itself. Road:
//! B = 1e-6, u = 20 m/s.

use ridestudy::models::quarter_car::QuarterCar;
use ridestudy::numeric::roots::quartic;
use ridestudy::road::quadrature::reference_log;
use ridestudy::road::{Band, DEFAULT_RTOL, Method, Road, RoadPoint, RoadSetup, RoadWorkspace, iso2631, road_psd};
use std::f64::consts::TAU;

/// The reference variances [body acceleration, Wk-weighted, tyre load, travel].
fn reference(car: &QuarterCar, road: RoadPoint, lo: f64, hi: f64) -> [f64; 4] {
    let a = ridestudy::models::quarter_car::characteristic_polynomial(car);
    let zeta = quartic(a).unwrap().roots.iter().filter(|p| p.im > 0.0).map(|p| -p.re / p.norm()).fold(1.0, f64::min);
    std::array::from_fn(|r| {
        reference_log(
            |f| {
                let g = car.squared_gains((TAU * f).powi(2));
                let h2 = [g.body_acc, g.body_acc * iso2631::wk_squared(f), g.tyre_load, g.travel][r];
                h2 * road_psd(road.b, road.w, road.u, f)
            },
            lo,
            hi,
            (zeta / 4.0).min(0.05),
        )
    })
}

fn main() {
    let road_car = |k: f64, c: f64, b: f64| QuarterCar::new(1000.0, 100.0, k, c, b, 560e3).unwrap();
    let formula = QuarterCar::new(700.0, 70.0, 1_151_453.0, 1.0, 0.0, 1_796_267.0).unwrap();
    let cars = [
        ("road car, c = 8.3 (zeta 0.0005)", road_car(70e3, 8.3, 0.0)),
        ("road car, c = 200 (zeta 0.011)", road_car(77.5e3, 200.0, 0.0)),
        ("road car, c_opt/4", road_car(70e3, 6614.378 / 4.0, 0.0)),
        ("road car, c_opt", road_car(70e3, 6614.378, 0.0)),
        ("road car, c_opt, b = 80 kg", road_car(70e3, 6614.378, 80.0)),
        ("road car, 20 c_opt", road_car(70e3, 20.0 * 6614.378, 0.0)),
        ("Formula car, c_opt", formula.with_c(formula.c_opt())),
    ];
    let (lo, hi) = (0.5, 80.0);
    println!("largest relative error of the four variances over {lo}-{hi} Hz: measured (estimated)");
    println!("{:32} {:>22} {:>22} {:>22}", "car", "auto, w = 2", "auto, w = 2.5", "quadrature 512, w = 2");
    let mut ws = RoadWorkspace::default();
    for (name, car) in cars {
        let mut cells = Vec::new();
        for (w, method, points) in [(2.0, Method::Auto, 512), (2.5, Method::Auto, 512), (2.0, Method::Quadrature, 512)]
        {
            let road = RoadPoint { b: 1e-6, w, u: 20.0 };
            let setup = RoadSetup::new(&Road { band: Band::Hz(lo, hi), points, method, rtol: DEFAULT_RTOL }, &[w]);
            let r = setup.quarter_car(&car, road, true, &mut ws).unwrap();
            let got = [r.body_acc, r.body_acc_wk, r.tyre_load, r.travel].map(|x| x * x);
            let want = reference(&car, road, lo, hi);
            let err = got.iter().zip(want).map(|(g, e)| (g / e - 1.0).abs()).fold(0.0, f64::max);
            // the estimate is of the RMS: twice it for the variances
            cells.push(format!("{err:9.1e} ({:9.1e})", 2.0 * r.error));
        }
        println!("{name:32} {}", cells.join(" "));
    }
}
