//! The Sobol' index estimators (Saltelli 2010 first order, Jansen 1999 total) against the
//! analytic indices of the Ishigami function, on the design a sampled study writes: per
//! sample the rows A, B, AB⁽¹⁾ … AB⁽ᵈ⁾ of one scrambled Sobol' sequence of 2d dimensions.

use ridestudy::numeric::sample::{Method, unit};
use ridestudy::numeric::sensitivity::{Indices, indices};
use std::f64::consts::PI;

const A: f64 = 7.0;
const B: f64 = 0.1;

fn ishigami(x: [f64; 3]) -> f64 {
    x[0].sin() + A * x[1].sin().powi(2) + B * x[2].powi(4) * x[0].sin()
}

/// The analytic first-order and total indices (Ishigami and Homma 1990; Sobol' and
/// Levitan 1999).
fn analytic() -> ([f64; 3], [f64; 3]) {
    let v1 = 0.5 * (1.0 + B * PI.powi(4) / 5.0).powi(2);
    let v2 = A * A / 8.0;
    let v13 = B * B * PI.powi(8) * (1.0 / 18.0 - 1.0 / 50.0);
    let v = v1 + v2 + v13;
    ([v1 / v, v2 / v, 0.0], [(v1 + v13) / v, v2 / v, v13 / v])
}

/// The Saltelli rows of the Ishigami function for `n` samples.
fn design(n: u64, seed: u64) -> Vec<f64> {
    let d = 3;
    let mut rows = Vec::with_capacity(n as usize * (d + 2));
    for i in 0..n {
        let a: Vec<f64> = (0..d).map(|j| -PI + 2.0 * PI * unit(Method::Sobol, seed, n, i, j)).collect();
        let b: Vec<f64> = (0..d).map(|j| -PI + 2.0 * PI * unit(Method::Sobol, seed, n, i, j + d)).collect();
        rows.push(ishigami([a[0], a[1], a[2]]));
        rows.push(ishigami([b[0], b[1], b[2]]));
        for j in 0..d {
            let mut x = [a[0], a[1], a[2]];
            x[j] = b[j];
            rows.push(ishigami(x));
        }
    }
    rows
}

#[test]
fn ishigami_indices_are_recovered() {
    let (s1, st) = analytic();
    let n = 1 << 14;
    let Indices { inputs, samples } = indices(&design(n, 7), 3, 500, 11);
    assert_eq!(samples, n as usize);
    for j in 0..3 {
        let got = &inputs[j];
        assert!((got.s1 - s1[j]).abs() < 0.015, "S1_{j} = {} against {}", got.s1, s1[j]);
        assert!((got.st - st[j]).abs() < 0.015, "ST_{j} = {} against {}", got.st, st[j]);
        // the 95 % half-widths are honest: small, and the error within a few of them
        assert!(got.s1_conf > 0.0 && got.s1_conf < 0.05 && got.st_conf > 0.0 && got.st_conf < 0.05, "{got:?}");
        assert!((got.s1 - s1[j]).abs() < 3.0 * got.s1_conf, "S1_{j}: {got:?} against {}", s1[j]);
        assert!((got.st - st[j]).abs() < 3.0 * got.st_conf, "ST_{j}: {got:?} against {}", st[j]);
    }
}

/// Doubling n narrows the confidence half-widths by about √2, and the estimates move less
/// than the half-widths.
#[test]
fn estimates_settle_as_n_doubles() {
    let small = indices(&design(1 << 12, 3), 3, 400, 5);
    let large = indices(&design(1 << 13, 3), 3, 400, 5);
    for j in 0..3 {
        let (s, l) = (&small.inputs[j], &large.inputs[j]);
        let ratio = s.st_conf / l.st_conf;
        assert!((1.1..2.0).contains(&ratio), "ST_{j} half-widths {} then {}", s.st_conf, l.st_conf);
        assert!((s.st - l.st).abs() < 2.0 * s.st_conf, "{s:?} then {l:?}");
        assert!((s.s1 - l.s1).abs() < 2.0 * s.s1_conf, "{s:?} then {l:?}");
    }
}

/// A sample with a failed row (NaN) is left out whole; the rest still give the indices.
#[test]
fn failed_samples_are_left_out() {
    let mut rows = design(1 << 10, 1);
    let clean = indices(&rows, 3, 50, 2);
    rows[5 * 7 + 3] = f64::NAN;
    rows[9 * 5 + 1] = f64::INFINITY;
    let holed = indices(&rows, 3, 50, 2);
    assert_eq!(holed.samples, (1 << 10) - 2);
    assert!((holed.inputs[1].st - clean.inputs[1].st).abs() < 0.02);
    // too few samples: NaN, never a number from nothing
    let one = indices(&rows[..5], 3, 50, 2);
    assert!(one.inputs.iter().all(|i| i.s1.is_nan() && i.st.is_nan()));
}

/// The same seed gives the same half-widths; another seed others.
#[test]
fn bootstrap_is_seeded() {
    let rows = design(1 << 10, 1);
    let (a, b, c) = (indices(&rows, 3, 100, 9), indices(&rows, 3, 100, 9), indices(&rows, 3, 100, 10));
    assert_eq!(a.inputs[0].s1_conf.to_bits(), b.inputs[0].s1_conf.to_bits());
    assert_ne!(a.inputs[0].s1_conf.to_bits(), c.inputs[0].s1_conf.to_bits());
    assert_eq!(a.inputs[0].s1.to_bits(), c.inputs[0].s1.to_bits());
}
