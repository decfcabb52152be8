//! Measures the accuracy of the road-statistics quadrature (README, "Accuracy"):
//! `cargo run --release --example quadrature_accuracy`.
//!
//! Band values (0.5–80 Hz, Simpson in ln f on n log-spaced points) are compared with an
//! independent slow rule (4-point Gauss–Legendre on 200 000 panels uniform in f); full-band
//! quadrature (with power-law tails) with the exact Lyapunov values. Cars: the Fig. 10.7 road
//! car at c_opt/4, c_opt/2, c_opt and 2 c_opt, and with an 80 kg inerter; the Formula car of
//! `studies/fig-10-12.toml` at c_opt. Road: B = 1e-6, w = 2, u = 20 m/s.

use ridestudy::models::quarter_car::{QuarterCar, SquaredGains};
use ridestudy::road::exact::ExactWorkspace;
use ridestudy::road::quadrature::reference_integral;
use ridestudy::road::{RoadPoint, RoadSetup, road_psd};
use ridestudy::study::{Band, Method, Road};
use std::f64::consts::TAU;

const ROAD: RoadPoint = RoadPoint { b: 1e-6, w: 2.0, u: 20.0 };

fn reference(car: &QuarterCar, lo: f64, hi: f64) -> [f64; 3] {
    let integrand = |pick: fn(&SquaredGains) -> f64| {
        move |f: f64| pick(&car.squared_gains((TAU * f).powi(2))) * road_psd(ROAD.b, ROAD.w, ROAD.u, f)
    };
    [
        reference_integral(integrand(|g| g.body_acc), lo, hi, 200_000),
        reference_integral(integrand(|g| g.tyre_load), lo, hi, 200_000),
        reference_integral(integrand(|g| g.travel), lo, hi, 200_000),
    ]
}

fn main() {
    let road_car = |c: f64, b: f64| {
        let car = QuarterCar::new(1000.0, 100.0, 70e3, 1.0, b, 560e3).unwrap();
        car.with_c(c * car.c_opt())
    };
    let formula = QuarterCar::new(700.0, 70.0, 1_151_453.0, 1.0, 0.0, 1_796_267.0).unwrap();
    let cars = [
        ("road car, c_opt/4", road_car(0.25, 0.0)),
        ("road car, c_opt/2", road_car(0.5, 0.0)),
        ("road car, c_opt", road_car(1.0, 0.0)),
        ("road car, 2 c_opt", road_car(2.0, 0.0)),
        ("road car, c_opt, b = 80 kg", road_car(1.0, 80.0)),
        ("Formula car, c_opt", formula.with_c(formula.c_opt())),
    ];
    let mut ws = ExactWorkspace::default();
    println!("largest relative error of the variances (body acceleration, tyre load, travel)");
    println!("{:28} {:>10} {:>10} {:>10} {:>10} | {:>14}", "car", "n = 128", "256", "512", "1024", "full, n = 1024");
    for (name, car) in cars {
        let exact_band = reference(&car, 0.5, 80.0);
        let mut row = Vec::new();
        for n in [128, 256, 512, 1024] {
            let setup = RoadSetup::new(&Road { band: Band::Hz(0.5, 80.0), points: n, method: Method::Auto }, &[2.0]);
            let r = setup.quarter_car(&car, ROAD, false, &mut ws).unwrap();
            let got = [r.body_acc.powi(2), r.tyre_load.powi(2), r.travel.powi(2)];
            let err = got.iter().zip(exact_band).map(|(g, e)| (g / e - 1.0).abs()).fold(0.0, f64::max);
            row.push(format!("{err:10.1e}"));
        }
        let exact = RoadSetup::new(&Road { band: Band::Full, points: 512, method: Method::Auto }, &[2.0])
            .quarter_car(&car, ROAD, true, &mut ws)
            .unwrap();
        let quad = RoadSetup::new(&Road { band: Band::Full, points: 1024, method: Method::Quadrature }, &[2.0])
            .quarter_car(&car, ROAD, true, &mut ws)
            .unwrap();
        let full = [
            (quad.body_acc, exact.body_acc),
            (quad.body_acc_wk, exact.body_acc_wk),
            (quad.tyre_load, exact.tyre_load),
            (quad.travel, exact.travel),
        ]
        .iter()
        .map(|(q, e)| ((q / e).powi(2) - 1.0).abs())
        .fold(0.0, f64::max);
        println!("{name:28} {} | {full:14.1e}", row.join(" "));
    }
}
