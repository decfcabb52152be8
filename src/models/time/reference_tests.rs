//! The time-domain engine against references written for the tests alone: the frequency
//! domain's dense linear model (`models::dense`) summed over a synthesised road's lines,
//! and a naive integrator (classical RK4 at a fixed tiny step, statistics by the trapezoid
//! rule on every step) on equations of motion assembled here again from the elements.
//! Plus the contract's reductions and the convergence of every certified column.
#![allow(clippy::needless_range_loop)] // the references index like the equations

use super::car::{Car, Corner, DamperLaw, Drive, MAX_WHEELS, Signals, Stops};
use super::config::Curve;
use super::simulate::Simulation;
use super::stats::Summary;
use crate::models::G;
use crate::models::dense::{DenseModel, Input, Output};
use crate::road::iso2631::{SECTIONS, wk};
use crate::road::profile::{Event, EventKind, Profile, Side, Synth};
use nalgebra::{DMatrix, DVector};
use std::f64::consts::TAU;

/// A corner with a linear damper and no stops.
#[allow(clippy::too_many_arguments)] // a corner's eight numbers, named at the call
fn corner(x: f64, y: f64, track: usize, m_n: f64, k: f64, c: f64, p: f64, n0: f64) -> Corner {
    Corner { x, y, track, m_n, k, b: 0.0, p, damper: DamperLaw::Linear(c), stops: Stops::NONE, n0 }
}

/// The W8 quarter car of `../shared/bench/scipy_quarter_car_time.py` (m_s 320, m_n 42,
/// k 24 kN/m, p 210 kN/m) with damping c.
fn quarter(c: f64) -> Car<'static> {
    let n0 = (320.0 + 42.0) * G;
    let blank = corner(0.0, 0.0, 0, 42.0, 24e3, c, 210e3, n0);
    Car {
        nb: 1,
        body: [320.0, 0.0, 0.0],
        corners: [blank; MAX_WHEELS],
        nw: 1,
        bars: [(0, 0, 0.0); 2],
        seat: [1.0, 0.0, 0.0],
        a1: 0.0,
        lift_off: true,
        curves: &[],
    }
}

/// A half car (1200 kg, J_y 1800, a1 1.1, a2 1.5, seat 0.3 m behind G_s).
fn half(c: [f64; 2]) -> Car<'static> {
    let (m_s, a1, a2) = (1200.0, 1.1, 1.5);
    let l = a1 + a2;
    let front = corner(a1, 0.0, 0, 40.0, 38e3, c[0], 200e3, (m_s * a2 / l + 40.0) * G);
    let rear = corner(-a2, 0.0, 0, 45.0, 32e3, c[1], 200e3, (m_s * a1 / l + 45.0) * G);
    Car {
        nb: 2,
        body: [m_s, 1800.0, 0.0],
        corners: [front, rear, front, rear],
        nw: 2,
        bars: [(0, 0, 0.0); 2],
        seat: [1.0, -0.3, 0.0],
        a1,
        lift_off: true,
        curves: &[],
    }
}

/// A full car (1400 kg, J_y 2100, J_x 500, tracks 1.5 and 1.48, bars 15 and 5 kN/m, seat at
/// (0.2 m behind, 0.35 m left)).
fn full(c: [f64; 2]) -> Car<'static> {
    let (m_s, a1, a2) = (1400.0, 1.2, 1.4);
    let l = a1 + a2;
    let n0 = [(m_s * a2 / (2.0 * l) + 35.0) * G, (m_s * a1 / (2.0 * l) + 38.0) * G];
    let fl = corner(a1, 0.75, 0, 35.0, 22e3, c[0], 190e3, n0[0]);
    let fr = Corner { y: -0.75, track: 1, ..fl };
    let rl = corner(-a2, 0.74, 0, 38.0, 20e3, c[1], 190e3, n0[1]);
    let rr = Corner { y: -0.74, track: 1, ..rl };
    Car {
        nb: 3,
        body: [m_s, 2100.0, 500.0],
        corners: [fl, fr, rl, rr],
        nw: 4,
        bars: [(0, 1, 15e3), (2, 3, 5e3)],
        seat: [1.0, -0.2, 0.35],
        a1,
        lift_off: true,
        curves: &[],
    }
}

/// The car's linear model, assembled again from its elements, with its outputs in the order
/// seat acceleration, its Wk-weighted copy, then per wheel the dynamic tyre load and the
/// travel; road inputs per wheel with the wheel's delay at speed u.
fn dense(car: &Car, u: f64) -> DenseModel {
    let (nb, nw) = (car.nb, car.nw);
    let n = nb + nw;
    let mut m = DenseModel::new(n);
    let gather = |i: usize| {
        let c = &car.corners[i];
        let mut t = vec![0.0; n];
        t[..nb].copy_from_slice(&[1.0, c.x, c.y][..nb]);
        t[nb + i] = -1.0;
        t
    };
    for j in 0..nb {
        m.m[(j, j)] = car.body[j];
    }
    for i in 0..nw {
        let c = &car.corners[i];
        m.m[(nb + i, nb + i)] += c.m_n;
        DenseModel::element(&mut m.m, &gather(i), c.b);
        DenseModel::element(&mut m.k, &gather(i), c.k);
        DenseModel::element(&mut m.c, &gather(i), car.linear_c(&c.damper));
        m.k[(nb + i, nb + i)] += c.p;
        let mut f = DVector::zeros(n);
        f[nb + i] = c.p;
        m.inputs.push(Input { f, g: DVector::zeros(n), delay: (car.a1 - c.x) / u });
    }
    for &(l, r, k) in &car.bars {
        if k > 0.0 {
            let d: Vec<f64> = gather(l).iter().zip(gather(r)).map(|(a, b)| a - b).collect();
            DenseModel::element(&mut m.k, &d, k);
        }
    }
    let mut seat = Output::zero(n, nw);
    seat.acc.as_mut_slice()[..nb].copy_from_slice(&car.seat[..nb]);
    let mut weighted = seat.clone();
    weighted.weighted = true;
    m.outputs.extend([seat, weighted]);
    for i in 0..nw {
        let mut load = Output::zero(n, nw);
        load.disp[nb + i] = -car.corners[i].p;
        load.road[i] = car.corners[i].p;
        let mut travel = Output::zero(n, nw);
        travel.disp = DVector::from_vec(gather(i));
        m.outputs.extend([load, travel]);
    }
    m
}

/// The variances of the dense model's outputs on a synthesised road, as the contract's line
/// sums: Σ_j |v_L + γ_j v_R|² a_j²/2 + Σ_k |v_R|² a_k²/2 (one track: v_R = 0, no own lines).
fn line_sums(model: &DenseModel, car: &Car, profile: &Profile, u: f64) -> Vec<f64> {
    let lines = profile.lines().expect("a synthesised profile");
    let outputs = model.outputs.len();
    let mut var = vec![0.0; outputs];
    let weight = |r: usize, f: f64| if model.outputs[r].weighted { wk(f).norm_sqr() } else { 1.0 };
    let right = |i: usize| car.corners[i].track == 1 && profile.tracks() == 2;
    for (j, line) in lines.left.iter().enumerate() {
        let f = u * line.s;
        let g = model.input_gains(TAU * f);
        let gamma = lines.gamma.get(j).copied().unwrap_or(0.0);
        for r in 0..outputs {
            let v: nalgebra::Complex<f64> = (0..car.nw).map(|i| if right(i) { g[r][i] * gamma } else { g[r][i] }).sum();
            var[r] += v.norm_sqr() * weight(r, f) * line.amp * line.amp / 2.0;
        }
    }
    for line in &lines.own {
        let f = u * line.s;
        let g = model.input_gains(TAU * f);
        for r in 0..outputs {
            let v: nalgebra::Complex<f64> = (0..car.nw).filter(|&i| right(i)).map(|i| g[r][i]).sum();
            var[r] += v.norm_sqr() * weight(r, f) * line.amp * line.amp / 2.0;
        }
    }
    var
}

/// Simulates `car` on `profile` and returns the certified run's summary.
fn simulate(car: &Car, profile: &Profile, u: f64, settle: f64, duration: f64, rtol: f64) -> (Summary, bool) {
    let drive = Drive::new(car, profile, u, profile.x0(), settle).expect("a regular car");
    let outcome = Simulation::new().run(&drive, duration, rtol);
    if let Err(e) = &outcome.status {
        eprintln!("status: {e} (error {:e})", outcome.error);
    }
    (outcome.summary, outcome.status.is_ok())
}

/// The summary's RMS values in the dense model's output order.
fn rms_of(s: &Summary, nw: usize) -> Vec<f64> {
    let mut v = vec![s.rms_acc, s.rms_acc_wk];
    for w in &s.wheels[..nw] {
        v.extend([w.rms_tyre_load, w.rms_travel]);
    }
    v
}

/// Linear limit: over whole periods of a synthesised road, after the start's transient has
/// died away, the time-domain RMS of a linear car is the line sum of its frequency
/// response, for every model and RMS column, a lightly damped car included.
#[test]
fn linear_cars_meet_the_line_sums() {
    let band = (0.5, 30.0);
    let cases: [(&str, Car, f64, f64); 4] = [
        ("quarter", quarter(1500.0), 20.0, 25.0),
        ("quarter, zeta 0.05", quarter(300.0), 20.0, 60.0),
        ("half", half([2500.0, 2200.0]), 15.0, 25.0),
        ("full, isotropic", full([1800.0, 1700.0]), 15.0, 25.0),
    ];
    for (name, mut car, u, settle) in cases {
        car.lift_off = false;
        let tracks = if car.nw == 4 { 2 } else { 1 };
        let length = 40.0 * u / tracks as f64;
        let gamma = |s: f64| (-TAU * s * 1.5).exp();
        let profile = Profile::new_synthesized(&Synth { seed: 7, length }, tracks, 4e-6, 2.0, band, u, &gamma, vec![]);
        let duration = settle + tracks as f64 * length / u;
        let (s, ok) = simulate(&car, &profile, u, settle, duration, 1e-7);
        assert!(ok, "{name}: uncertified");
        let reference = line_sums(&dense(&car, u), &car, &profile, u);
        for (r, (got, want)) in rms_of(&s, car.nw).iter().zip(&reference).enumerate() {
            let want = want.sqrt();
            assert!((got - want).abs() <= 2e-6 * want, "{name}, output {r}: {got} vs the line sum {want}");
        }
        if car.nb > 1 {
            assert!(s.rms_pitch_acc > 0.0);
        }
    }
}

/// A history comes from the run its row was written from: for a lightly damped car that
/// takes a third run, the history's samples are those of an integration at that run's
/// tolerance, and not those of the second run's (the rule before: red with it).
#[test]
fn a_history_comes_from_the_run_of_its_row() {
    let car = quarter(300.0);
    let (u, settle) = (20.0, 20.0);
    let gamma = |s: f64| (-TAU * s * 1.5).exp();
    let profile =
        Profile::new_synthesized(&Synth { seed: 7, length: 400.0 }, 1, 4e-6, 2.0, (0.5, 30.0), u, &gamma, vec![]);
    let drive = Drive::new(&car, &profile, u, profile.x0(), settle).expect("a regular car");
    let (duration, rtol, dt) = (40.0, 1e-7, 0.01);
    let mut sim = Simulation::new();
    let outcome = sim.run(&drive, duration, rtol);
    assert!(outcome.status.is_ok(), "{:?}", outcome.status);
    assert!(
        outcome.tolerance < rtol * super::simulate::FINE * 0.5,
        "the case takes a third run: {}",
        outcome.tolerance
    );
    let record = |sim: &mut Simulation, tol: Option<f64>| {
        let mut samples = Vec::new();
        let emit = |t: f64, s: &Signals| samples.push((t, s.seat_acc, s.seat_acc_wk, s.travel[0]));
        match tol {
            None => sim.history(&drive, duration, rtol, dt, emit),
            Some(tol) => sim.history_at(&drive, duration, tol, dt, emit),
        }
        .expect("integrates");
        samples
    };
    let history = record(&mut sim, None);
    assert_eq!(history.len(), (duration / dt).round() as usize + 1);
    assert!(history == record(&mut sim, Some(outcome.tolerance)), "not the samples of the row's run");
    assert!(history != record(&mut sim, Some(rtol * super::simulate::FINE)), "the second run's samples");
}

/// The naive reference's last sample: (t, seat acc, a_w, per wheel signals, pitch acc).
type Sample = (f64, f64, f64, Vec<[f64; 5]>, f64);

/// The naive reference: RK4 at a fixed step on equations written again here (dense M, K,
/// C⁻ from [`dense`], the nonlinear forces corner by corner, the Wk cascade as its own
/// sections), sampled every step.
struct Naive<'a> {
    car: &'a Car<'a>,
    profile: &'a Profile,
    u: f64,
    m_inv: DMatrix<f64>,
    k: DMatrix<f64>,
}

impl Naive<'_> {
    fn n(&self) -> usize {
        self.car.nb + self.car.nw
    }

    /// q̈ and the signals (seat acc, then per wheel total load, travel, damper force, on a
    /// stop, lifted).
    fn accel(&self, t: f64, q: &[f64], qd: &[f64]) -> (DVector<f64>, f64, Vec<[f64; 5]>) {
        let nb = self.car.nb;
        let mut f = -&self.k * DVector::from_column_slice(q);
        let mut wheels = Vec::new();
        for (i, c) in self.car.corners[..self.car.nw].iter().enumerate() {
            let g = [1.0, c.x, c.y];
            let z: f64 = (0..nb).map(|j| g[j] * q[j]).sum();
            let zd: f64 = (0..nb).map(|j| g[j] * qd[j]).sum();
            let (travel, v) = (z - q[nb + i], qd[nb + i] - zd);
            let fd = match c.damper {
                DamperLaw::Linear(c) => c * v,
                DamperLaw::Bilinear { bump, rebound } => v * if v >= 0.0 { bump } else { rebound },
                DamperLaw::Curve { curve, scale } => scale * self.car.curves[curve].force(v),
            };
            let s = &c.stops;
            let stop = if -travel > s.bump_gap {
                s.k_bump * (-travel - s.bump_gap)
            } else if travel > s.rebound_gap {
                -s.k_rebound * (travel - s.rebound_gap)
            } else {
                0.0
            };
            for j in 0..nb {
                f[j] += (fd + stop) * g[j];
            }
            f[nb + i] -= fd + stop;
            let track = c.track.min(self.profile.tracks() - 1);
            let h = self.profile.height(track, self.profile.x0() + self.u * t - (self.car.a1 - c.x));
            let total = c.n0 + c.p * (h - q[nb + i]);
            let load = if self.car.lift_off { total.max(0.0) } else { total };
            f[nb + i] += load - c.n0;
            let on = f64::from(-travel > s.bump_gap || travel > s.rebound_gap);
            wheels.push([load, travel, fd, on, f64::from(total <= 0.0)]);
        }
        let qdd = &self.m_inv * f;
        let seat = (0..nb).map(|j| self.car.seat[j] * qdd[j]).sum();
        (qdd, seat, wheels)
    }

    /// The state derivative: q, q̇, then the Wk sections (controllable canonical form).
    fn rhs(&self, t: f64, y: &[f64]) -> (Vec<f64>, f64, f64, Vec<[f64; 5]>) {
        let n = self.n();
        let (qdd, seat, wheels) = self.accel(t, &y[..n], &y[n..2 * n]);
        let mut dy = y[n..2 * n].to_vec();
        dy.extend(qdd.iter());
        let mut input = seat;
        for (k, s) in SECTIONS.iter().enumerate() {
            let (x1, x2) = (y[2 * n + 2 * k], y[2 * n + 2 * k + 1]);
            dy.push(x2);
            dy.push(input - s.a[0] * x1 - s.a[1] * x2);
            input = s.b[2] * (input - s.a[0] * x1 - s.a[1] * x2) + s.b[1] * x2 + s.b[0] * x1;
        }
        (dy, seat, input, wheels)
    }

    fn run(&self, settle: f64, duration: f64, h: f64) -> Summary {
        let n = self.n();
        // the static equilibrium on the road at t = 0, from the dense matrices
        let mut k_tot = self.k.clone();
        let mut rhs0 = DVector::zeros(n);
        for (i, c) in self.car.corners[..self.car.nw].iter().enumerate() {
            k_tot[(self.car.nb + i, self.car.nb + i)] += c.p;
            let track = c.track.min(self.profile.tracks() - 1);
            rhs0[self.car.nb + i] = c.p * self.profile.height(track, self.profile.x0() - (self.car.a1 - c.x));
        }
        let q0 = k_tot.lu().solve(&rhs0).expect("regular");
        let mut y = vec![0.0; 2 * n + 8];
        y[..n].copy_from_slice(q0.as_slice());
        let steps = (duration / h).round() as usize;
        let nw = self.car.nw;
        let (mut i2, mut iw2, mut iw4, mut ip2) = (0.0, 0.0, 0.0, 0.0);
        let mut wheel = vec![[0.0f64; 8]; nw];
        let mut prev: Option<Sample> = None;
        let mut summary = Summary::default();
        for w in summary.wheels.iter_mut() {
            w.min_tyre_load = f64::INFINITY;
            w.max_travel = f64::NEG_INFINITY;
            w.min_travel = f64::INFINITY;
        }
        for step in 0..=steps {
            let t = step as f64 * h;
            let (dy, seat, aw, wheels) = self.rhs(t, &y);
            let pitch = if self.car.nb > 1 { dy[n + 1] } else { 0.0 };
            if t >= settle - 1e-12 {
                if let Some((_, ps, paw, pw, pp)) = &prev {
                    i2 += 0.5 * h * (ps * ps + seat * seat);
                    iw2 += 0.5 * h * (paw * paw + aw * aw);
                    iw4 += 0.5 * h * (paw.powi(4) + aw.powi(4));
                    ip2 += 0.5 * h * (pp * pp + pitch * pitch);
                    for i in 0..nw {
                        let (dn0, dn1) = (pw[i][0] - self.car.corners[i].n0, wheels[i][0] - self.car.corners[i].n0);
                        wheel[i][0] += 0.5 * h * (dn0 * dn0 + dn1 * dn1);
                        wheel[i][1] += 0.5 * h * (pw[i][1] * pw[i][1] + wheels[i][1] * wheels[i][1]);
                        wheel[i][2] += 0.5 * h * (pw[i][3] + wheels[i][3]);
                        wheel[i][3] += 0.5 * h * (pw[i][4] + wheels[i][4]);
                    }
                }
                summary.max_acc = summary.max_acc.max(seat.abs());
                summary.crest_wk = summary.crest_wk.max(aw.abs());
                for i in 0..nw {
                    let w = &mut summary.wheels[i];
                    w.min_tyre_load = w.min_tyre_load.min(wheels[i][0]);
                    w.max_travel = w.max_travel.max(wheels[i][1]);
                    w.min_travel = w.min_travel.min(wheels[i][1]);
                    w.max_damper_force = w.max_damper_force.max(wheels[i][2].abs());
                }
                prev = Some((t, seat, aw, wheels.clone(), pitch));
            }
            if step == steps {
                break;
            }
            // classical RK4
            let k1 = dy;
            let y2: Vec<f64> = y.iter().zip(&k1).map(|(a, b)| a + 0.5 * h * b).collect();
            let k2 = self.rhs(t + 0.5 * h, &y2).0;
            let y3: Vec<f64> = y.iter().zip(&k2).map(|(a, b)| a + 0.5 * h * b).collect();
            let k3 = self.rhs(t + 0.5 * h, &y3).0;
            let y4: Vec<f64> = y.iter().zip(&k3).map(|(a, b)| a + h * b).collect();
            let k4 = self.rhs(t + h, &y4).0;
            for i in 0..y.len() {
                y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        let span = duration - settle;
        summary.rms_acc = (i2 / span).sqrt();
        summary.rms_acc_wk = (iw2 / span).sqrt();
        summary.vdv_wk = iw4.powf(0.25);
        summary.crest_wk /= summary.rms_acc_wk;
        summary.rms_pitch_acc = (ip2 / span).sqrt();
        for i in 0..nw {
            let w = &mut summary.wheels[i];
            w.rms_tyre_load = (wheel[i][0] / span).sqrt();
            w.rms_travel = (wheel[i][1] / span).sqrt();
            w.stop_time = wheel[i][2];
            w.lift_off_time = wheel[i][3];
        }
        summary
    }
}

impl<'a> Naive<'a> {
    fn new(car: &'a Car<'a>, profile: &'a Profile, u: f64) -> Self {
        let model = dense(car, u);
        let mut k = model.k.clone();
        for i in 0..car.nw {
            k[(car.nb + i, car.nb + i)] -= car.corners[i].p;
        }
        Self { car, profile, u, m_inv: model.m.try_inverse().expect("regular"), k }
    }
}

/// Compares the engine's summary with the naive reference's.
fn compare(name: &str, got: &Summary, want: &Summary, nw: usize) {
    let close = |what: &str, a: f64, b: f64, rtol: f64, scale: f64| {
        assert!((a - b).abs() <= rtol * b.abs().max(scale), "{name}: {what} = {a}, the reference gives {b}");
    };
    close("rms_acc", got.rms_acc, want.rms_acc, 2e-5, 0.0);
    close("rms_acc_wk", got.rms_acc_wk, want.rms_acc_wk, 2e-5, 0.0);
    close("vdv_wk", got.vdv_wk, want.vdv_wk, 2e-5, 0.0);
    close("max_acc", got.max_acc, want.max_acc, 1e-3, 0.0);
    close("crest_wk", got.crest_wk, want.crest_wk, 1e-3, 0.0);
    if got.rms_pitch_acc.is_finite() {
        close("rms_pitch_acc", got.rms_pitch_acc, want.rms_pitch_acc, 2e-5, 0.0);
    }
    for (i, (g, w)) in got.wheels.iter().zip(&want.wheels).take(nw).enumerate() {
        let load = w.rms_tyre_load.max(100.0);
        close(&format!("rms_tyre_load {i}"), g.rms_tyre_load, w.rms_tyre_load, 2e-5, 0.0);
        close(&format!("rms_travel {i}"), g.rms_travel, w.rms_travel, 2e-5, 0.0);
        close(&format!("min_tyre_load {i}"), g.min_tyre_load, w.min_tyre_load, 1e-3, load);
        close(&format!("max_travel {i}"), g.max_travel, w.max_travel, 1e-3, 0.0);
        close(&format!("min_travel {i}"), g.min_travel, w.min_travel, 1e-3, 0.0);
        close(&format!("max_damper_force {i}"), g.max_damper_force, w.max_damper_force, 1e-3, 0.0);
        assert!((g.stop_time - w.stop_time).abs() <= 1e-3, "{name}: stop time {} vs {}", g.stop_time, w.stop_time);
        assert!(
            (g.lift_off_time - w.lift_off_time).abs() <= 1e-3,
            "{name}: lift-off {} vs {}",
            g.lift_off_time,
            w.lift_off_time
        );
    }
}

fn bump(height: f64, length: f64, at: f64, side: Side) -> Event {
    Event { kind: EventKind::Bump, height, length, at, side }
}

/// Nonlinear cases of every model against the naive reference: bilinear and tabulated
/// dampers, bump and rebound stops, lift-off, on bumps, potholes and a one-sided step.
#[test]
fn nonlinear_cars_against_the_naive_reference() {
    let curve =
        [Curve { name: "d".into(), v: vec![-1.0, -0.2, 0.0, 0.1, 1.0], f: vec![-5000.0, -1600.0, 0.0, 500.0, 1800.0] }];
    let stops = Stops { bump_gap: 0.04, k_bump: 250e3, rebound_gap: 0.06, k_rebound: 150e3 };
    let mut q = quarter(0.0);
    q.corners[0].damper = DamperLaw::Bilinear { bump: 900.0, rebound: 2700.0 };
    q.corners[0].stops = stops;
    let q_road = Profile::flat(
        1,
        vec![bump(0.08, 0.5, 3.0, Side::Both), Event { kind: EventKind::Pothole, ..bump(0.06, 0.4, 14.0, Side::Both) }],
    );
    let mut h = half([0.0, 0.0]);
    h.curves = &curve;
    for c in &mut h.corners[..2] {
        c.damper = DamperLaw::Curve { curve: 0, scale: 1.5 };
        c.stops = stops;
    }
    let h_road = Profile::flat(1, vec![bump(0.07, 0.6, 4.0, Side::Both)]);
    let mut f = full([0.0, 0.0]);
    for c in &mut f.corners {
        c.damper = DamperLaw::Bilinear { bump: 800.0, rebound: 2400.0 };
        c.stops = stops;
    }
    let f_road = Profile::flat(
        2,
        vec![Event { kind: EventKind::Step, ..bump(0.05, 0.3, 3.0, Side::Left) }, bump(0.06, 0.5, 8.0, Side::Right)],
    );
    let cases: [(&str, &Car, &Profile, f64, f64); 3] =
        [("quarter", &q, &q_road, 10.0, 2.5), ("half", &h, &h_road, 12.0, 1.5), ("full", &f, &f_road, 12.0, 1.6)];
    for (name, car, road, u, duration) in cases {
        let (got, ok) = simulate(car, road, u, 0.1, duration, 1e-7);
        assert!(ok, "{name}: uncertified");
        let want = Naive::new(car, road, u).run(0.1, duration, 2e-5);
        assert!(got.wheels[..car.nw].iter().any(|w| w.stop_time > 0.0), "{name}: the case must reach a stop");
        compare(name, &got, &want, car.nw);
    }
    // the quarter car's wheel leaves the ground over the bump at 10 m/s
    let (got, _) = simulate(&q, &q_road, 10.0, 0.1, 2.5, 1e-7);
    assert!(got.wheels[0].lift_off_time > 0.0 && got.wheels[0].min_tyre_load.abs() < 1e-9, "{:?}", got.wheels[0]);
}

/// Reductions: each nonlinear element made inactive, or equal to the linear one, gives the
/// linear car's statistics.
#[test]
fn nonlinear_elements_reduce_to_the_linear_car() {
    let road = Profile::flat(1, vec![bump(0.012, 1.0, 4.0, Side::Both)]);
    let linear = quarter(1500.0);
    let (base, ok) = simulate(&linear, &road, 10.0, 0.0, 3.0, 1e-7);
    assert!(ok && base.wheels[0].lift_off_time <= 0.0, "the linear case never lifts off: {base:?}");
    let same = |car: &Car, what: &str, rtol: f64| {
        let (s, ok) = simulate(car, &road, 10.0, 0.0, 3.0, 1e-7);
        assert!(ok, "{what}: uncertified");
        let (a, b) = (rms_of(&s, 1), rms_of(&base, 1));
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() <= rtol * y.abs(), "{what}: {x} vs {y}");
        }
        assert!((s.vdv_wk - base.vdv_wk).abs() <= rtol * base.vdv_wk, "{what}: vdv");
        // the extremes to their own tolerance (a switch landed on moves the samples)
        let (x, y) = (s.wheels[0].min_travel, base.wheels[0].min_travel);
        assert!((x - y).abs() <= rtol.max(1e-4) * y.abs(), "{what}: min_travel {x} vs {y}");
    };
    let mut bilinear = quarter(0.0);
    bilinear.corners[0].damper = DamperLaw::Bilinear { bump: 1500.0, rebound: 1500.0 };
    same(&bilinear, "c_bump = c_rebound", 1e-6);
    let line = [Curve { name: "line".into(), v: vec![-2.0, 0.0, 0.5, 2.0], f: vec![-3000.0, 0.0, 750.0, 3000.0] }];
    let mut tabulated = quarter(0.0);
    tabulated.curves = &line;
    tabulated.corners[0].damper = DamperLaw::Curve { curve: 0, scale: 1.0 };
    same(&tabulated, "a straight-line curve", 1e-6);
    let mut far = quarter(1500.0);
    far.corners[0].stops = Stops { bump_gap: 0.5, k_bump: 1e6, rebound_gap: 0.5, k_rebound: 1e6 };
    same(&far, "stops beyond the travel", 1e-12);
    let mut stiff_tyre = quarter(1500.0);
    stiff_tyre.lift_off = false;
    same(&stiff_tyre, "lift-off never reached", 1e-12);
}

/// A left–right symmetric full car on identical tracks is the half car with each axle's
/// elements doubled, and does not roll.
#[test]
fn symmetric_full_car_is_the_doubled_half_car() {
    let mut f = full([1800.0, 1700.0]);
    f.seat = [1.0, -0.2, 0.0];
    for c in &mut f.corners {
        c.damper = DamperLaw::Bilinear { bump: 900.0, rebound: 2600.0 };
        c.stops = Stops { bump_gap: 0.03, k_bump: 200e3, rebound_gap: f64::INFINITY, k_rebound: 0.0 };
    }
    f.corners[2].y = 0.75;
    f.corners[3].y = -0.75;
    let mut h = half([0.0, 0.0]);
    (h.body, h.a1, h.seat) = ([f.body[0], f.body[1], 0.0], f.a1, [1.0, -0.2, 0.0]);
    for (axle, c) in h.corners[..2].iter_mut().enumerate() {
        let w = f.corners[2 * axle];
        *c = Corner { y: 0.0, m_n: 2.0 * w.m_n, k: 2.0 * w.k, p: 2.0 * w.p, n0: 2.0 * w.n0, ..w };
        c.damper = DamperLaw::Bilinear { bump: 1800.0, rebound: 5200.0 };
        c.stops = Stops { k_bump: 400e3, ..w.stops };
    }
    let road = Profile::flat(2, vec![bump(0.06, 0.5, 2.0, Side::Both)]);
    let one = Profile::flat(1, vec![bump(0.06, 0.5, 2.0, Side::Both)]);
    let (sf, ok_f) = simulate(&f, &road, 12.0, 0.0, 1.5, 1e-7);
    let (sh, ok_h) = simulate(&h, &one, 12.0, 0.0, 1.5, 1e-7);
    assert!(ok_f && ok_h);
    assert!(sf.rms_roll_acc <= 1e-9 * sf.rms_pitch_acc, "roll {}", sf.rms_roll_acc);
    for (a, b, what) in
        [(sf.rms_acc, sh.rms_acc, "seat"), (sf.rms_pitch_acc, sh.rms_pitch_acc, "pitch"), (sf.vdv_wk, sh.vdv_wk, "vdv")]
    {
        assert!((a - b).abs() <= 1e-6 * b, "{what}: {a} vs {b}");
    }
    for axle in 0..2 {
        let (w, hw) = (&sf.wheels[2 * axle], &sh.wheels[axle]);
        assert!((2.0 * w.rms_tyre_load - hw.rms_tyre_load).abs() <= 1e-6 * hw.rms_tyre_load, "axle {axle} load");
        assert!((w.min_travel - hw.min_travel).abs() <= 1e-3 * hw.min_travel.abs(), "axle {axle} travel");
        assert!((w.stop_time - hw.stop_time).abs() <= 1e-3, "axle {axle} stop time");
    }
}

/// Convergence: tightening rtol tenfold moves no certified column by more than its
/// tolerance (RMS and VDV: rtol; extremes: 1e-3; times: 1 ms).
#[test]
fn tightening_rtol_moves_no_certified_output_beyond_its_tolerance() {
    let mut q = quarter(0.0);
    q.corners[0].damper = DamperLaw::Bilinear { bump: 1000.0, rebound: 3000.0 };
    q.corners[0].stops = Stops { bump_gap: 0.045, k_bump: 260e3, rebound_gap: 0.08, k_rebound: 1e5 };
    let road = Profile::flat(1, vec![bump(0.08, 0.6, 5.0, Side::Both)]);
    for u in [5.0, 12.0, 25.0] {
        for rtol in [1e-5, 1e-6] {
            let (a, ok_a) = simulate(&q, &road, u, 0.2, 3.0, rtol);
            let (b, _) = simulate(&q, &road, u, 0.2, 3.0, rtol / 10.0);
            assert!(ok_a, "u = {u}, rtol {rtol}: uncertified");
            for (x, y) in rms_of(&a, 1).iter().chain([&a.vdv_wk]).zip(rms_of(&b, 1).iter().chain([&b.vdv_wk])) {
                assert!((x - y).abs() <= rtol * y.abs(), "u = {u}, rtol {rtol}: {x} vs {y}");
            }
            let (wa, wb) = (&a.wheels[0], &b.wheels[0]);
            for (x, y) in [
                (a.max_acc, b.max_acc),
                (a.mtvv_wk, b.mtvv_wk),
                (wa.min_travel, wb.min_travel),
                (wa.max_damper_force, wb.max_damper_force),
            ] {
                assert!((x - y).abs() <= 1e-3 * y.abs(), "u = {u}: {x} vs {y}");
            }
            assert!((wa.stop_time - wb.stop_time).abs() <= 1e-3 && (wa.lift_off_time - wb.lift_off_time).abs() <= 1e-3);
        }
    }
}

/// The statistics' start on a kink of the road (settle = 0.5 s, the front wheel on a knot of
/// the profile at 10 m/s) is reached and continued from, with the step size carried on.
#[test]
fn settle_on_a_profile_knot() {
    let mut text = String::from("x,z\n");
    for i in 0..=160 {
        let x = 0.25 * f64::from(i);
        text.push_str(&format!("{x},{:.6}\n", 0.005 * (TAU * x / 4.0).sin() + 0.002 * (TAU * x / 1.3).sin()));
    }
    let road = Profile::parse_csv(&text, vec![]).expect("a valid profile");
    let curve =
        [Curve { name: "d".into(), v: vec![-1.0, -0.1, 0.0, 0.1, 1.0], f: vec![-3000.0, -600.0, 0.0, 300.0, 1500.0] }];
    let mut h = half([0.0, 0.0]);
    h.curves = &curve;
    for c in &mut h.corners[..2] {
        c.damper = DamperLaw::Curve { curve: 0, scale: 1.0 };
    }
    for settle in [0.5, 0.51, 0.0] {
        let (s, ok) = simulate(&h, &road, 10.0, settle, 3.0, 1e-6);
        assert!(ok && s.rms_acc > 0.0, "settle {settle}");
    }
}

/// On a rough road of 5 cm stations (a knot every 2.5 ms at 20 m/s, the W8 kind of profile:
/// where a first design with Wk out of the error control was certified 1.24 rtol off), every
/// column of a certified nonlinear quarter car is within its tolerance of a run at rtol 1e-10.
#[test]
fn certified_outputs_on_a_rough_road_are_within_their_tolerance() {
    // a rough road: a seeded random walk of slopes, about 1 cm high
    let mut text = String::from("x,z\n");
    let (mut z, mut slope, mut seed) = (0.0f64, 0.0f64, 12345u64);
    for i in 0..=2000 {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let r = (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
        slope = 0.9 * slope + 0.02 * r - 0.02 * z;
        z += slope * 0.05;
        text.push_str(&format!("{},{z:.6}\n", 0.05 * f64::from(i)));
    }
    let road = Profile::parse_csv(&text, vec![]).expect("a valid profile");
    let mut q = quarter(0.0);
    q.corners[0].damper = DamperLaw::Bilinear { bump: 1000.0, rebound: 3000.0 };
    q.corners[0].stops = Stops { bump_gap: 0.02, k_bump: 260e3, rebound_gap: f64::INFINITY, k_rebound: 0.0 };
    let (exact, ok) = simulate(&q, &road, 20.0, 0.5, 4.0, 1e-10);
    assert!(ok, "the reference run is uncertified");
    assert!(exact.wheels[0].stop_time > 0.0, "the stop is reached");
    for rtol in [1e-4, 1e-6] {
        let (s, ok) = simulate(&q, &road, 20.0, 0.5, 4.0, rtol);
        assert!(ok, "rtol {rtol}: uncertified");
        let (w, e) = (&s.wheels[0], &exact.wheels[0]);
        let rms = [(s.rms_acc, exact.rms_acc), (s.rms_acc_wk, exact.rms_acc_wk), (s.vdv_wk, exact.vdv_wk)];
        for (name, (x, y)) in ["rms_acc", "rms_acc_wk", "vdv_wk", "rms_tyre_load", "rms_travel"]
            .iter()
            .zip(rms.into_iter().chain([(w.rms_tyre_load, e.rms_tyre_load), (w.rms_travel, e.rms_travel)]))
        {
            assert!(
                (x - y).abs() <= rtol * y.abs(),
                "rtol {rtol}, {name}: {x} vs {y} ({:.2} rtol)",
                (x - y).abs() / (rtol * y)
            );
        }
        let extremes = [
            (s.max_acc, exact.max_acc),
            (s.crest_wk, exact.crest_wk),
            (w.min_tyre_load, e.min_tyre_load),
            (w.min_travel, e.min_travel),
            (w.max_travel, e.max_travel),
            (w.max_damper_force, e.max_damper_force),
        ];
        for (x, y) in extremes {
            assert!((x - y).abs() <= 1e-3 * y.abs(), "rtol {rtol}: {x} vs {y}");
        }
        assert!((w.stop_time - e.stop_time).abs() <= 1e-3, "rtol {rtol}: stop time {} vs {}", w.stop_time, e.stop_time);
    }
}
