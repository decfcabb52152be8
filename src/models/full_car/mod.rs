//! The seven-degree-of-freedom full car: bounce, pitch, roll and four wheels, with inerters
//! and anti-roll bars, on a two-track road. The chapter stops at the half car (section 10.1,
//! eqs. 10.2–10.8); this is the same assembly with roll.
//!
//! Coordinates w = (z_s, θ, φ, y_fl, y_fr, y_rl, y_rr): body bounce at G_s \[m\], pitch \[rad\]
//! (θ > 0 lifts the front), roll \[rad\] (φ > 0 lifts the left side, y positive to the left),
//! and the wheel hops \[m\]. A corner at (x, y) moves by z_s + xθ + yφ; the wheels sit at
//! x = a1 (front), −a2 (rear), y = ±t_i/2. Each wheel's suspension acts on its travel
//! δ_j = t_jᵀw with t_j = (1, x_j, y_j, −e_j) and contributes k t tᵀ, c t tᵀ, b t tᵀ to K, C, M
//! (10.1, 10.4); each tyre p (y_j − h_j) to K; each axle's anti-roll bar adds
//! ½ k_arb (δ_left − δ_right)² to the potential energy, k_arb (t_l − t_r)(t_l − t_r)ᵀ to K.
//! The wheels of an axle are alike (m_n, k, c, b, p per wheel).
//!
//! The car is symmetric about its centre plane, so its motion splits exactly into a
//! symmetric part (bounce, pitch and the axles' mean wheel hop: the half car of 10.5 with
//! every per-axle element doubled, [`FullCar::symmetric`]) and an antisymmetric one (roll and
//! the axles' half-difference wheel hop, where the bars act: [`RollPlane`]). The road's
//! common track part drives the first, its difference the second (see `road.rs`).
//!
//! Units: kg, kg m², m, N/m, N s/m, kg (inertance). Frequency responses are per metre of
//! road input; the seven damped modes come from the 14×14 state space of the assembled
//! M, C, K.

#[cfg(test)]
mod dense_tests;
mod modal;
mod modes;
mod point;
mod resolve;
mod response;
mod road;
#[cfg(test)]
mod road_tests;
pub mod spec;
#[cfg(test)]
mod tests;

pub use point::{Full, FullCarPoints};
pub use response::{FullCarFrf, RollPlane};
pub use road::FullCarRms;

use super::half_car::{Axle, HalfCar};
use super::{ModelError, finite_damping, non_negative, positive};
use nalgebra::{SMatrix, SVector};

/// 7×7 matrices of the full car.
pub type Matrix7 = SMatrix<f64, 7, 7>;
/// Vectors of the full car's coordinates.
pub type Vector7 = SVector<f64, 7>;

/// The full car as the engine, the validator and the listing see it.
pub const SPEC: super::ModelSpec = super::ModelSpec {
    name: "full_car",
    doc: "the 7-DOF full car: bounce, pitch, roll, four wheels, anti-roll bars, two-track road",
    inputs: spec::INPUTS,
    outputs: spec::OUTPUTS,
    frf: spec::FRF,
    road: Ok(()),
    exact: Err("the exact path does not apply to the full car: the wheelbase delay l/u has no finite state space"),
    labels: None,
    named: None,
    part_points: 1 << 13,
    headline: &["rms_seat_acc_wk", "rms_roll_acc", "dlc_fl", "dlc_rl"],
    resolve: resolve::resolve,
    check_car: |v| point::car(v).map(|_| ()),
};

/// The wheels of the full car, in the order of the coordinates and the columns.
pub const WHEELS: [&str; 4] = ["fl", "fr", "rl", "rr"];

/// A full car. Build it with [`FullCar::validated`], which checks the parameters; every
/// method assumes valid parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FullCar {
    /// Sprung mass m_s \[kg\].
    pub m_s: f64,
    /// Roll moment of inertia J_x of the sprung mass about G_s [kg m²].
    pub j_x: f64,
    /// Pitch moment of inertia J_y of the sprung mass about G_s [kg m²], eq. 10.3.
    pub j_y: f64,
    /// Distance a_1 of G_s behind the front axle \[m\], eq. 10.2.
    pub a1: f64,
    /// Distance a_2 of G_s ahead of the rear axle \[m\], eq. 10.2.
    pub a2: f64,
    /// Front track width t_1 \[m\].
    pub t1: f64,
    /// Rear track width t_2 \[m\].
    pub t2: f64,
    /// Each front wheel.
    pub front: Axle,
    /// Each rear wheel.
    pub rear: Axle,
    /// Anti-roll bar stiffnesses (front, rear) [N/m].
    pub k_arb: [f64; 2],
    /// Seat position x_seat from G_s, positive rearward \[m\].
    pub x_seat: f64,
    /// Seat position y_seat from G_s, positive to the left \[m\] (a seat outside the car is
    /// allowed: it is a point of the rigid body).
    pub y_seat: f64,
}

impl FullCar {
    /// Checks every field: m_s, J_x, J_y, a1, a2, t1, t2 and each wheel's m_n, k, p finite
    /// and > 0; c, b and the bars finite and ≥ 0; the seat finite.
    pub fn validated(self) -> Result<Self, ModelError> {
        let body = [("m_s", self.m_s), ("J_x", self.j_x), ("J_y", self.j_y), ("a1", self.a1), ("a2", self.a2)];
        for (name, value) in body.into_iter().chain([("t1", self.t1), ("t2", self.t2)]) {
            positive(name, value)?;
        }
        let names = [["m_n1", "k1", "c1", "b1", "p1", "k_arb1"], ["m_n2", "k2", "c2", "b2", "p2", "k_arb2"]];
        for (axle, n) in [self.front, self.rear].into_iter().zip(names) {
            positive(n[0], axle.m_n)?;
            positive(n[1], axle.k)?;
            finite_damping(n[2], axle.c)?;
            non_negative(n[3], axle.b)?;
            positive(n[4], axle.p)?;
        }
        non_negative("k_arb1", self.k_arb[0])?;
        non_negative("k_arb2", self.k_arb[1])?;
        for (name, value) in [("x_seat", self.x_seat), ("y_seat", self.y_seat)] {
            if !value.is_finite() {
                return Err(ModelError::InvalidParameter { name, value, requirement: "must be finite" });
            }
        }
        Ok(self)
    }

    /// Wheelbase l = a1 + a2 \[m\].
    pub fn l(&self) -> f64 {
        self.a1 + self.a2
    }

    /// The wheel `j` (0 fl, 1 fr, 2 rl, 3 rr): its axle's parameters, position (x, y) \[m\]
    /// and anti-roll bar.
    pub fn wheel(&self, j: usize) -> (Axle, f64, f64) {
        let side = if j.is_multiple_of(2) { 0.5 } else { -0.5 };
        if j < 2 { (self.front, self.a1, side * self.t1) } else { (self.rear, -self.a2, side * self.t2) }
    }

    /// t_j with δ_j = z_corner − y_j = t_jᵀw, the suspension travel of wheel j.
    pub fn travel_gather(&self, j: usize) -> Vector7 {
        let (_, x, y) = self.wheel(j);
        let mut t = Vector7::zeros();
        t[0] = 1.0;
        t[1] = x;
        t[2] = y;
        t[3 + j] = -1.0;
        t
    }

    /// Σ_j x(wheel j) t_j t_jᵀ for a per-wheel element constant.
    fn assemble_suspensions(&self, x: impl Fn(&Axle) -> f64) -> Matrix7 {
        (0..4).map(|j| self.travel_gather(j) * self.travel_gather(j).transpose() * x(&self.wheel(j).0)).sum()
    }

    /// Mass matrix: the body, the wheels and the inerters [kg, kg m, kg m²].
    pub fn mass_matrix(&self) -> Matrix7 {
        let mut m = self.assemble_suspensions(|a| a.b);
        for (i, mass) in [self.m_s, self.j_y, self.j_x].into_iter().enumerate() {
            m[(i, i)] += mass;
        }
        for j in 0..4 {
            m[(3 + j, 3 + j)] += self.wheel(j).0.m_n;
        }
        m
    }

    /// Damping matrix [N s/m, N s, N m s].
    pub fn damping_matrix(&self) -> Matrix7 {
        self.assemble_suspensions(|a| a.c)
    }

    /// Stiffness matrix: springs, tyres and anti-roll bars [N/m, N, N m].
    pub fn stiffness_matrix(&self) -> Matrix7 {
        let mut k = self.assemble_suspensions(|a| a.k);
        for j in 0..4 {
            k[(3 + j, 3 + j)] += self.wheel(j).0.p;
        }
        for (axle, k_arb) in self.k_arb.into_iter().enumerate() {
            let d = self.travel_gather(2 * axle) - self.travel_gather(2 * axle + 1);
            k += d * d.transpose() * k_arb;
        }
        k
    }

    /// The symmetric motion (z_s, θ and each axle's common wheel hop): the half car with
    /// each axle's two wheels as one (m_n, k, c, b, p doubled) and the seat at x_seat. The
    /// bars do not act on it.
    pub fn symmetric(&self) -> HalfCar {
        let double = |a: Axle| Axle { m_n: 2.0 * a.m_n, k: 2.0 * a.k, c: 2.0 * a.c, b: 2.0 * a.b, p: 2.0 * a.p };
        HalfCar::from_axles(self.m_s, self.j_y, self.a1, self.a2, double(self.front), double(self.rear), self.x_seat)
    }

    /// The car of a point's resolved inputs (the columns of a results row), validated.
    pub fn from_values(v: &crate::models::Values) -> Result<Self, ModelError> {
        point::car(v)
    }

    /// The undamped modes, K φ = ω² M φ, by increasing frequency: (f \[Hz\], φ) with φ in
    /// the coordinates (z_s, θ, φ, y_fl, y_fr, y_rl, y_rr), scaled to a largest corner or
    /// wheel displacement of 1 (see [`FullCar::mode_displacements`]). `None` when M is not
    /// positive definite.
    pub fn undamped_modes(&self) -> Option<Vec<(f64, Vector7)>> {
        let m = self.mass_matrix();
        let l = m.cholesky()?.l();
        let l_inv = l.try_inverse()?;
        let a = l_inv * self.stiffness_matrix() * l_inv.transpose();
        let eig = nalgebra::SymmetricEigen::new((a + a.transpose()) * 0.5);
        let mut modes: Vec<(f64, Vector7)> = (0..7)
            .map(|i| {
                let shape = l_inv.transpose() * eig.eigenvectors.column(i);
                (eig.eigenvalues[i].max(0.0).sqrt() / std::f64::consts::TAU, shape)
            })
            .collect();
        modes.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (_, shape) in &mut modes {
            let d = self.mode_displacements(shape);
            let (big, sign) =
                d.iter().fold((0.0f64, 1.0), |(m, s), &v| if v.abs() > m { (v.abs(), v.signum()) } else { (m, s) });
            *shape *= sign / big.max(f64::MIN_POSITIVE);
        }
        Some(modes)
    }

    /// A mode shape as displacements \[m\]: the body's bounce z_s, its front lift a1·θ and
    /// left lift (t1/2)·φ, then the four wheel hops.
    pub fn mode_displacements(&self, shape: &Vector7) -> [f64; 7] {
        [shape[0], self.a1 * shape[1], 0.5 * self.t1 * shape[2], shape[3], shape[4], shape[5], shape[6]]
    }

    /// The static load of each wheel of axle `i` (0 front), (m_s a_other/(2l) + m_n) g \[N\].
    pub fn static_load(&self, i: usize) -> f64 {
        let (share, m_n) = if i == 0 { (self.a2, self.front.m_n) } else { (self.a1, self.rear.m_n) };
        (self.m_s * share / (2.0 * self.l()) + m_n) * super::G
    }
}
