//! One car in the time domain: a body of one to three coordinates on one to four wheels,
//! its linear elements assembled into constant matrices, its dampers, stops and tyres
//! evaluated as forces, and the equations of motion as a [`System`] for the integrator (the
//! Wk filter and the statistics follow the accepted steps outside it: [`super::stats`]).
//!
//! Coordinates q = (body: z_s, θ, φ as the car has them; wheels y_i), from static
//! equilibrium, positive up. Corner i at (x_i, y_i) on the body moves by g_iᵀq_body with
//! g_i = (1, x_i, y_i); its travel is δ_i = z_corner − y_i = t_iᵀq, t_i = (g_i, −e_i) (the
//! half car's t_i of eq. 10.2). A force F_i of the suspension in compression (pushing the
//! body up and the wheel down) enters the equations as +F_i t_i; the springs and bars are
//! the potential ½Σk_iδ_i² + ½Σk_arb(δ_L − δ_R)², the inerters the kinetic ½Σb_iδ̇_i², so
//! that M = diag(m_s, J_y, J_x, m_n…) + Σ b_i t_i t_iᵀ, as in eqs. 10.5–10.8.

use super::config::Curve;
use crate::numeric::ode::System;
use crate::road::profile::{Cursor, Profile};
use nalgebra::{SMatrix, SVector};
use std::cell::Cell;

/// Most body coordinates.
pub const MAX_BODY: usize = 3;
/// Most wheels.
pub const MAX_WHEELS: usize = 4;
/// Most coordinates.
pub const MAX_DOF: usize = MAX_BODY + MAX_WHEELS;

type Mat = SMatrix<f64, MAX_DOF, MAX_DOF>;
/// From this many coordinates on (the full car), one fixed-size product with K or M⁻¹
/// (zero, or the identity, on the unused coordinates) costs less than loops over the used
/// ones; the same sums in the same order either way.
const FIXED_PRODUCTS: usize = 5;
type Vct = SVector<f64, MAX_DOF>;

/// A damper's force–velocity law; v = ẏ − ż is the compression velocity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DamperLaw {
    /// F = c v.
    Linear(f64),
    /// F = c_bump v for v ≥ 0, c_rebound v for v < 0.
    Bilinear {
        /// c_bump [N s/m].
        bump: f64,
        /// c_rebound [N s/m].
        rebound: f64,
    },
    /// A tabulated curve of the study's `[dampers]` times `damper_scale`.
    Curve {
        /// Position in the study's curves.
        curve: usize,
        /// damper_scale [-].
        scale: f64,
    },
}

/// A corner's stops: gaps from the static position \[m\] (+inf: none) and stiffnesses [N/m].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stops {
    /// Compression at which the bump stop engages \[m\].
    pub bump_gap: f64,
    /// Bump-stop stiffness [N/m].
    pub k_bump: f64,
    /// Extension at which the rebound stop engages \[m\].
    pub rebound_gap: f64,
    /// Rebound-stop stiffness [N/m].
    pub k_rebound: f64,
}

impl Stops {
    /// No stops.
    pub const NONE: Stops = Stops { bump_gap: f64::INFINITY, k_bump: 0.0, rebound_gap: f64::INFINITY, k_rebound: 0.0 };

    /// The stops' force at travel δ (compression positive, like a damper's) \[N\], and how far
    /// the corner is onto a stop (> 0 on one) \[m\].
    fn force(&self, delta: f64) -> (f64, f64) {
        let (compression, extension) = (-delta - self.bump_gap, delta - self.rebound_gap);
        let f = if compression > 0.0 {
            self.k_bump * compression
        } else if extension > 0.0 {
            -self.k_rebound * extension
        } else {
            0.0
        };
        (f, compression.max(extension))
    }
}

/// One corner: where it is, its wheel, its suspension and its tyre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Corner {
    /// Position ahead of G_s \[m\] (a1 at the front, −a2 at the rear).
    pub x: f64,
    /// Position to the left of G_s \[m\].
    pub y: f64,
    /// The track it runs on (0 left or the only one, 1 right).
    pub track: usize,
    /// Unsprung mass m_n \[kg\].
    pub m_n: f64,
    /// Suspension stiffness k [N/m].
    pub k: f64,
    /// Inertance b \[kg\].
    pub b: f64,
    /// Tyre stiffness p [N/m].
    pub p: f64,
    /// The damper.
    pub damper: DamperLaw,
    /// The stops.
    pub stops: Stops,
    /// Static wheel load N₀ \[N\] (that of the frequency domain's dlc).
    pub n0: f64,
}

/// A car in the time domain.
#[derive(Clone, Debug)]
pub struct Car<'a> {
    /// Body coordinates (1: bounce; 2: bounce, pitch; 3: bounce, pitch, roll).
    pub nb: usize,
    /// m_s \[kg\], J_y, J_x [kg m²] (as many as `nb`).
    pub body: [f64; MAX_BODY],
    /// The corners, front first (`nw` of them).
    pub corners: [Corner; MAX_WHEELS],
    /// Wheels.
    pub nw: usize,
    /// Anti-roll bars: (left corner, right corner, k_arb [N/m]).
    pub bars: [(usize, usize, f64); 2],
    /// The seat's gather over the body coordinates: z_seat = sᵀq_body, s = (1, −x_seat, y_seat).
    pub seat: [f64; MAX_BODY],
    /// Distance of the front axle ahead of G_s \[m\]: wheel i sees the road a1 − x_i behind the front.
    pub a1: f64,
    /// The tyres cannot pull.
    pub lift_off: bool,
    /// The study's curves.
    pub curves: &'a [Curve],
}

/// Everything about the car at one instant.
#[derive(Clone, Copy, Debug, Default)]
pub struct Signals {
    /// q̈.
    pub qdd: [f64; MAX_DOF],
    /// Seat (body) vertical acceleration [m/s²].
    pub seat_acc: f64,
    /// Its Wk-weighted value [m/s²] (set by the filter that follows the steps; 0 from
    /// [`Drive::signals`]).
    pub seat_acc_wk: f64,
    /// Road height under each wheel \[m\].
    pub road: [f64; MAX_WHEELS],
    /// Travel z_corner − y \[m\].
    pub travel: [f64; MAX_WHEELS],
    /// Damper force, compression positive \[N\].
    pub damper: [f64; MAX_WHEELS],
    /// Total tyre load (clipped at 0 with lift-off) \[N\].
    pub tyre_load: [f64; MAX_WHEELS],
    /// N₀ + p(h − y) unclipped, negated: > 0 while the wheel is off the ground (lift-off) \[N\].
    pub lift: [f64; MAX_WHEELS],
    /// How far onto a stop \[m\] (> 0 on one).
    pub stop: [f64; MAX_WHEELS],
}

impl Car<'_> {
    /// Coordinates.
    pub fn dof(&self) -> usize {
        self.nb + self.nw
    }

    /// t_i: δ_i = t_iᵀq.
    fn gather(&self, i: usize) -> Vct {
        let c = &self.corners[i];
        let mut t = Vct::zeros();
        let g = [1.0, c.x, c.y];
        t.as_mut_slice()[..self.nb].copy_from_slice(&g[..self.nb]);
        t[self.nb + i] = -1.0;
        t
    }

    /// Σ x_i t_i t_iᵀ, plus the bars when `bars`.
    fn assemble(&self, x: impl Fn(&Corner) -> f64, bars: bool) -> Mat {
        let mut m = Mat::zeros();
        for i in 0..self.nw {
            let t = self.gather(i);
            m += t * t.transpose() * x(&self.corners[i]);
        }
        for &(l, r, k) in self.bars.iter().filter(|_| bars) {
            if k > 0.0 {
                let d = self.gather(l) - self.gather(r);
                m += d * d.transpose() * k;
            }
        }
        m
    }

    /// The mass matrix, the unused coordinates as identity.
    pub fn mass_matrix(&self) -> Mat {
        let mut m = self.assemble(|c| c.b, false);
        for j in 0..MAX_DOF {
            m[(j, j)] += match j {
                _ if j < self.nb => self.body[j],
                _ if j < self.dof() => self.corners[j - self.nb].m_n,
                _ => 1.0,
            };
        }
        m
    }

    /// The stiffness of the springs and bars (no tyres).
    pub fn spring_matrix(&self) -> Mat {
        self.assemble(|c| c.k, true)
    }

    /// The linear car's damping matrix (each damper at its linear equivalent `c`).
    pub fn damping_matrix(&self) -> Mat {
        self.assemble(|c| self.linear_c(&c.damper), false)
    }

    /// The damping of a law's linear car: c, the mean of c_bump and c_rebound, a curve's
    /// mean slope at 0.
    pub fn linear_c(&self, law: &DamperLaw) -> f64 {
        match *law {
            DamperLaw::Linear(c) => c,
            DamperLaw::Bilinear { bump, rebound } => 0.5 * (bump + rebound),
            DamperLaw::Curve { curve, scale } => scale * self.curves[curve].equivalent_c(),
        }
    }

    /// The linear tyres' stiffness on the wheel coordinates.
    fn tyre_matrix(&self) -> Mat {
        let mut m = Mat::zeros();
        for i in 0..self.nw {
            m[(self.nb + i, self.nb + i)] = self.corners[i].p;
        }
        m
    }

    /// The static equilibrium of the linear springs on road heights `h` under the wheels:
    /// (K + P) q = P h. `None` when singular.
    pub fn equilibrium(&self, h: &[f64; MAX_WHEELS]) -> Option<Vct> {
        let mut k = self.spring_matrix() + self.tyre_matrix();
        for j in self.dof()..MAX_DOF {
            k[(j, j)] = 1.0;
        }
        let mut rhs = Vct::zeros();
        for i in 0..self.nw {
            rhs[self.nb + i] = self.corners[i].p * h[i];
        }
        k.lu().solve(&rhs)
    }

    /// The damper's force at compression velocity v \[N\].
    fn damper_force(&self, law: &DamperLaw, v: f64) -> f64 {
        match *law {
            DamperLaw::Linear(c) => c * v,
            DamperLaw::Bilinear { bump, rebound } => {
                if v >= 0.0 {
                    bump * v
                } else {
                    rebound * v
                }
            }
            DamperLaw::Curve { curve, scale } => scale * self.curves[curve].force(v),
        }
    }
}

/// A car driven over a road: the system the integrator solves. States: q, q̇.
pub struct Drive<'a> {
    /// The car.
    pub car: &'a Car<'a>,
    /// The road.
    pub profile: &'a Profile,
    /// Speed [m/s].
    pub u: f64,
    /// The front wheels' road coordinate at t = 0 \[m\].
    pub x0: f64,
    /// Start of the statistics \[s\].
    pub settle: f64,
    m_inv: Mat,
    k: Mat,
    /// Where each wheel's last road lookup fell in a file track's samples: the next starts
    /// there, O(1) as the wheel moves along.
    cursors: [Cell<Cursor>; MAX_WHEELS],
}

/// One corner's forces and margins at an instant.
#[derive(Clone, Copy)]
struct CornerState {
    road: f64,
    travel: f64,
    damper: f64,
    load: f64,
    total: f64,
    stop: f64,
}

impl<'a> Drive<'a> {
    /// The system of `car` on `profile` at speed u from road coordinate x0.
    pub fn new(car: &'a Car<'a>, profile: &'a Profile, u: f64, x0: f64, settle: f64) -> Option<Self> {
        let m_inv = car.mass_matrix().try_inverse()?;
        let cursors = Default::default();
        Some(Self { car, profile, u, x0, settle, m_inv, k: car.spring_matrix(), cursors })
    }

    /// The road coordinate of wheel i at time t \[m\].
    pub fn road_x(&self, i: usize, t: f64) -> f64 {
        self.x0 + self.u * t - (self.car.a1 - self.car.corners[i].x)
    }

    /// The track of wheel i on this profile (a one-track profile under every wheel).
    fn track(&self, i: usize) -> usize {
        self.car.corners[i].track.min(self.profile.tracks() - 1)
    }

    /// The road under every wheel at time t.
    pub fn road(&self, t: f64) -> [f64; MAX_WHEELS] {
        let mut h = [0.0; MAX_WHEELS];
        for (i, h) in h.iter_mut().enumerate().take(self.car.nw) {
            *h = self.height(i, t);
        }
        h
    }

    /// The road under wheel i at time t, the search starting where the wheel's last ended.
    fn height(&self, i: usize, t: f64) -> f64 {
        let mut cursor = self.cursors[i].get();
        let h = self.profile.height_with(self.track(i), self.road_x(i, t), &mut cursor);
        self.cursors[i].set(cursor);
        h
    }

    /// The first kink of the road under any wheel strictly after time t \[s\].
    pub fn next_break(&self, t: f64) -> f64 {
        (0..self.car.nw)
            .map(|i| {
                let x = self.profile.next_break(self.track(i), self.road_x(i, t));
                t + (x - self.road_x(i, t)) / self.u
            })
            .filter(|&b| b > t)
            .fold(f64::INFINITY, f64::min)
    }

    /// The initial state: at rest in the linear springs' equilibrium on the road at t = 0.
    pub fn initial(&self, y: &mut [f64]) -> bool {
        y.fill(0.0);
        match self.car.equilibrium(&self.road(0.0)) {
            Some(q) => {
                y[..self.car.dof()].copy_from_slice(&q.as_slice()[..self.car.dof()]);
                true
            }
            None => false,
        }
    }

    /// Corner i's travel δ = z_corner − y and its rate, from the coordinates and their rates.
    #[inline(always)]
    fn travel(&self, i: usize, q: &[f64], qd: &[f64]) -> (f64, f64) {
        let (nb, c) = (self.car.nb, &self.car.corners[i]);
        let g = [1.0, c.x, c.y];
        let (mut delta, mut rate) = (-q[nb + i], -qd[nb + i]);
        for j in 0..nb {
            delta += g[j] * q[j];
            rate += g[j] * qd[j];
        }
        (delta, rate)
    }

    /// The generalised forces at (t, q, q̇) into `f`, handing `corner` each corner's state as
    /// it is evaluated (a no-op for the right-hand side, inlined away).
    #[inline(always)]
    fn forces(&self, t: f64, q: &[f64], qd: &[f64], f: &mut Vct, mut corner: impl FnMut(usize, &CornerState)) {
        let car = self.car;
        let (n, nb) = (car.dof(), car.nb);
        // the springs and bars ([`FIXED_PRODUCTS`]), then the dampers and stops, corner by corner
        if n < FIXED_PRODUCTS {
            for r in 0..n {
                f[r] = -(0..n).map(|c| self.k[(r, c)] * q[c]).sum::<f64>();
            }
        } else {
            let mut qv = Vct::zeros();
            qv.as_mut_slice()[..n].copy_from_slice(q);
            *f = -(self.k * qv);
        }
        for i in 0..car.nw {
            let c = &car.corners[i];
            let g = [1.0, c.x, c.y];
            let (delta, rate) = self.travel(i, q, qd);
            let fd = car.damper_force(&c.damper, -rate);
            let (fs, stop) = c.stops.force(delta);
            let force = fd + fs;
            for j in 0..nb {
                f[j] += force * g[j];
            }
            f[nb + i] -= force;
            let h = self.height(i, t);
            let total = c.n0 + c.p * (h - q[nb + i]);
            let load = if car.lift_off { total.max(0.0) } else { total };
            f[nb + i] += load - c.n0;
            corner(i, &CornerState { road: h, travel: delta, damper: fd, load, total, stop });
        }
    }

    /// q̈ = M⁻¹f into `qdd[..dof]`.
    #[inline(always)]
    fn accelerations(&self, f: &Vct, qdd: &mut [f64]) {
        // [`FIXED_PRODUCTS`]; f is zero on the unused coordinates
        let n = self.car.dof();
        if n < FIXED_PRODUCTS {
            for (r, a) in qdd[..n].iter_mut().enumerate() {
                *a = (0..n).map(|c| self.m_inv[(r, c)] * f[c]).sum();
            }
        } else {
            qdd[..n].copy_from_slice(&(self.m_inv * f).as_slice()[..n]);
        }
    }

    /// Every signal at (t, y).
    pub fn signals(&self, t: f64, y: &[f64], s: &mut Signals) {
        let car = self.car;
        let (n, nb) = (car.dof(), car.nb);
        let mut f = Vct::zeros();
        self.forces(t, &y[..n], &y[n..2 * n], &mut f, |i, c| {
            s.road[i] = c.road;
            s.travel[i] = c.travel;
            s.damper[i] = c.damper;
            s.tyre_load[i] = c.load;
            s.lift[i] = -c.total;
            s.stop[i] = c.stop;
        });
        self.accelerations(&f, &mut s.qdd);
        s.seat_acc = (0..nb).map(|j| car.seat[j] * s.qdd[j]).sum();
        s.seat_acc_wk = 0.0;
    }

    /// Number of states.
    pub fn states(&self) -> usize {
        2 * self.car.dof()
    }
}

impl System for Drive<'_> {
    fn len(&self) -> usize {
        self.states()
    }

    /// The kinks of the forces: a nonlinear damper's v = 0 (and a curve's other points),
    /// the stops' contacts and the tyres' lift-off.
    fn switches(&self, t: f64, y: &[f64], g: &mut [f64]) -> usize {
        let car = self.car;
        let (n, nb) = (car.dof(), car.nb);
        let mut m = 0;
        // the study's curves are short enough for every function to fit (checked at its line)
        let mut push = |g: &mut [f64], value: f64| {
            debug_assert!(m < g.len(), "more switching functions than the integrator holds");
            if m < g.len() {
                g[m] = value;
                m += 1;
            }
        };
        for i in 0..car.nw {
            let c = &car.corners[i];
            let (delta, rate) = self.travel(i, &y[..n], &y[n..2 * n]);
            match c.damper {
                DamperLaw::Linear(_) => {}
                DamperLaw::Bilinear { .. } => push(g, -rate),
                DamperLaw::Curve { curve, .. } => {
                    for &v in &car.curves[curve].v {
                        push(g, -rate - v);
                    }
                }
            }
            if c.stops.bump_gap.is_finite() {
                push(g, -delta - c.stops.bump_gap);
            }
            if c.stops.rebound_gap.is_finite() {
                push(g, delta - c.stops.rebound_gap);
            }
            if car.lift_off {
                let h = self.height(i, t);
                push(g, c.n0 + c.p * (h - y[nb + i]));
            }
        }
        m
    }

    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        let n = self.car.dof();
        let mut f = Vct::zeros();
        self.forces(t, &y[..n], &y[n..2 * n], &mut f, |_, _| {});
        dy[..n].copy_from_slice(&y[n..2 * n]);
        self.accelerations(&f, &mut dy[n..2 * n]);
    }
}
