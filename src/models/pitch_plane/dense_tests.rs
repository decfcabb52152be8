//! The pitch plane through the engine (its adapter and resolution) against the dense reference
//! model assembled here independently from the elements: the undamped frequencies and nodes
//! (from nalgebra's symmetric eigen-decomposition of M^-1/2 K M^-1/2), the principal
//! coordinates, the damped modes (the dense model's state matrix) and the fraction of a period
//! the moving node of each damped mode stays between the axles (sampled over a period).

use super::PitchPlanePoints;
use super::spec::{In, Out};
use crate::models::dense::{self, DenseModel};
use nalgebra::{Complex, DMatrix};
use std::f64::consts::TAU;

/// The body (m_s, J_y, a1, a2) and the springs and dampers (k1, k2, k3, c1, c2, c3).
type Car = ((f64, f64, f64, f64), [f64; 6]);

/// The dense pitch plane: w = (z_s, θ), each axle an element on z_s ± a θ, the
/// interconnection an element on z_s alone.
fn dense_pitch_plane(((m_s, j_y, a1, a2), [k1, k2, k3, c1, c2, c3]): Car) -> DenseModel {
    let mut d = DenseModel::new(2);
    d.m[(0, 0)] = m_s;
    d.m[(1, 1)] = j_y;
    for (t, k, c) in [([1.0, a1], k1, c1), ([1.0, -a2], k2, c2), ([1.0, 0.0], k3, c3)] {
        DenseModel::element(&mut d.k, &t, k);
        DenseModel::element(&mut d.c, &t, c);
    }
    d
}

/// The undamped modes by increasing frequency: (f \[Hz\], node d = z_s/θ [m, rearward]).
fn undamped(d: &DenseModel) -> Vec<(f64, f64)> {
    let half = d.m.map_diagonal(|x| 1.0 / x.sqrt());
    let half = DMatrix::from_diagonal(&half);
    let eig = (&half * &d.k * &half).symmetric_eigen();
    let mut modes: Vec<(f64, f64)> = (0..2)
        .map(|j| {
            let x = &half * eig.eigenvectors.column(j);
            (eig.eigenvalues[j].sqrt() / TAU, x[0] / x[1])
        })
        .collect();
    modes.sort_by(|a, b| a.0.total_cmp(&b.0));
    modes
}

/// The fraction of a period the moving node of the damped mode μ stays in [−a1, a2] (the
/// axles, rearward positive): the mode shape from the null vector of K + μC + μ²M, the node
/// z_s(t)/θ(t) of its real motion sampled at 200 000 instants of a period.
fn fraction_in_wheelbase(d: &DenseModel, mu: Complex<f64>, a1: f64, a2: f64) -> f64 {
    let c = |x: f64| Complex::new(x, 0.0);
    let row = |j: usize| c(d.k[(0, j)]) + mu * c(d.c[(0, j)]) + mu * mu * c(d.m[(0, j)]);
    let (z, theta) = (-row(1), row(0));
    let n = 200_000;
    let inside = (0..n)
        .filter(|&i| {
            let phase = Complex::from_polar(1.0, TAU * (i as f64 + 0.5) / n as f64);
            let node = (z * phase).re / (theta * phase).re;
            (-a1..=a2).contains(&node)
        })
        .count();
    inside as f64 / n as f64
}

fn check(car: Car) {
    let ((m_s, j_y, a1, a2), [k1, k2, k3, c1, c2, c3]) = car;
    let columns = dense::default_columns(&super::SPEC);
    let config = dense::config(&columns, None, vec![]);
    let mut v = [f64::NAN; crate::models::MAX_INPUTS];
    let given = [
        (In::m_s, m_s),
        (In::J_y, j_y),
        (In::a1, a1),
        (In::a2, a2),
        (In::k1, k1),
        (In::k2, k2),
        (In::k3, k3),
        (In::c1, c1),
        (In::c2, c2),
        (In::c3, c3),
    ];
    for (slot, value) in given {
        v[slot] = value;
    }
    let (status, out) = dense::evaluate(&PitchPlanePoints::new(&config), &mut v);
    assert!(status.is_ok(), "{car:?}: {status:?}");
    let d = dense_pitch_plane(car);
    let modes = undamped(&d);
    // the engine's mode j, matched to the reference's by frequency
    let engine_f = [out[Out::f_1], out[Out::f_2]];
    let order: Vec<usize> = if engine_f[0] <= engine_f[1] { vec![0, 1] } else { vec![1, 0] };
    let mut pairs: Vec<(String, f64, f64)> = Vec::new();
    let slots = [
        (Out::f_1, Out::d_1, Out::modal_m1, Out::modal_k1, Out::modal_c1),
        (Out::f_2, Out::d_2, Out::modal_m2, Out::modal_k2, Out::modal_c2),
    ];
    for (rank, &j) in order.iter().enumerate() {
        let (f, node) = modes[rank];
        let (sf, sd, sm, sk, sc) = slots[j];
        let x = nalgebra::Vector2::new(node, 1.0);
        let quad = |m: &DMatrix<f64>| x[0] * x[0] * m[(0, 0)] + 2.0 * x[0] * m[(0, 1)] + m[(1, 1)];
        pairs.push((sf.name().into(), out[sf], f));
        pairs.push((sd.name().into(), out[sd], node));
        pairs.push((sm.name().into(), out[sm], quad(&d.m)));
        pairs.push((sk.name().into(), out[sk], quad(&d.k)));
        pairs.push((sc.name().into(), out[sc], quad(&d.c)));
    }
    let nodes = [modes[0].1, modes[1].1];
    let rear = nodes.into_iter().fold(f64::NEG_INFINITY, f64::max);
    let front = nodes.into_iter().fold(f64::INFINITY, f64::min);
    pairs.push(("d_rear".into(), out[Out::d_rear], rear));
    pairs.push(("d_front".into(), out[Out::d_front], front));
    let pairs_ref: Vec<(&str, f64, f64)> = pairs.iter().map(|(n, a, b)| (n.as_str(), *a, *b)).collect();
    dense::compare(&pairs_ref, 1e-9).unwrap_or_else(|e| panic!("{car:?} undamped:\n{e}"));
    // the bounce mode: the one whose node is farther from G_s
    let farther: u32 = if out[Out::d_1].abs() > out[Out::d_2].abs() { 1 } else { 2 };
    assert_eq!(out[Out::bounce_mode] as u32, farther, "{car:?}: bounce mode");
    // damped modes, matched by damped frequency
    let damped = d.modes();
    let engine = [
        (out[Out::f_d1], out[Out::zeta_1], Out::node_in_wheelbase_1),
        (out[Out::f_d2], out[Out::zeta_2], Out::node_in_wheelbase_2),
    ];
    for (f_d, zeta, fraction) in engine {
        let mu = *damped.iter().min_by(|a, b| (a.im / TAU - f_d).abs().total_cmp(&(b.im / TAU - f_d).abs())).unwrap();
        let pairs = [("f_d", f_d, mu.im / TAU), ("zeta", zeta, -mu.re / mu.norm())];
        dense::compare(&pairs, 1e-9).unwrap_or_else(|e| panic!("{car:?} damped:\n{e}"));
        let want = fraction_in_wheelbase(&d, mu, a1, a2);
        assert!(
            (out[fraction] - want).abs() <= 2e-5,
            "{car:?}: {} = {}, sampled {want}",
            fraction.name(),
            out[fraction]
        );
    }
}

/// The book's car (section 10.7.2's proportions), proportional and not, light and heavy
/// damping, with and without the bounce-only interconnection, and an unequal long car.
#[test]
fn pitch_plane_against_the_dense_reference() {
    let body = (1000.0, 1620.0, 1.2, 1.5);
    for (c_scale, k3, c3) in [(1.0, 0.0, 0.0), (0.05, 0.0, 0.0), (2.5, 0.0, 0.0), (1.0, 9000.0, 400.0)] {
        check((body, [31500.0, 28000.0, k3, 2900.0 * c_scale, 1800.0 * c_scale, c3]));
    }
    // proportional damping: c_i = 0.08 k_i
    check((body, [31500.0, 28000.0, 0.0, 0.08 * 31500.0, 0.08 * 28000.0, 0.0]));
    check(((1800.0, 4100.0, 1.1, 1.9), [52000.0, 61000.0, 0.0, 4100.0, 3900.0, 0.0]));
}
