//! The four-degree-of-freedom half car with inerters, Guiggiani section 10.1 (Fig. 10.2,
//! eqs. 10.2–10.8).
//!
//! Coordinates w = (z_s, θ, y_1, y_2): body bounce at G_s \[m\], pitch \[rad\] (θ > 0 lifts the
//! front), front and rear wheel hop \[m\], all from static equilibrium; road input
//! h = (0, 0, p_1 h_1, p_2 h_2) with the profiles h_1, h_2 \[m\] under the two axles. The model
//! is M ẅ + C ẇ + K w = h (10.5), assembled here element by element rather than typed: the
//! suspension of axle i acts on its travel δ_i = z_i − y_i with z_1 = z_s + a_1 θ and
//! z_2 = z_s − a_2 θ (10.2), i.e. δ_i = t_iᵀ w with t_1 = (1, a_1, −1, 0) and
//! t_2 = (1, −a_2, 0, −1); its spring, damper and inerter (10.1, 10.4) contribute
//! k_i t_i t_iᵀ, c_i t_i t_iᵀ and b_i t_i t_iᵀ, and tyre i, acting on y_i − h_i, contributes
//! p_i e_{2+i} e_{2+i}ᵀ to K. The result is the printed 10.6–10.8.
//!
//! Units: kg, kg m², m, N/m, N s/m, kg (inertance). Frequency responses are per metre of
//! road input ([`HalfCarFrf`]); the damped modes come from the 8×8 state space (10.32).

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

pub use point::{Half, HalfCarPoints};
pub use road::HalfCarRms;
pub(crate) use road::MODAL_TOLERANCE;

/// The half car as the engine, the validator and the listing see it.
pub const SPEC: super::ModelSpec = super::ModelSpec {
    name: "half_car",
    doc: "the 4-DOF half car (eqs. 10.5-10.8), inerters, wheelbase delay",
    inputs: spec::INPUTS,
    outputs: spec::OUTPUTS,
    frf: spec::FRF,
    road: Ok(()),
    exact: Err("the exact path does not apply to the half car: the wheelbase delay l/u has no finite state space"),
    labels: None,
    named: None,
    part_points: 1 << 15,
    headline: &["rms_seat_acc_wk", "f_d1", "f_d2"],
    resolve: resolve::resolve,
    check_car: |v| point::car(v).map(|_| ()),
};

pub use modal::{PER_INPUT, PlaneGains, check_frequencies, refined_mode, usable};
pub use response::{AxleResponses, HalfCarFrf, Outputs};

use super::pitch_plane::PitchPlane;
use super::quarter_car::QuarterCar;
use super::{ModelError, finite_damping, non_negative, positive};
use crate::models::TwoAxle;
use nalgebra::{Matrix4, Vector4};

/// The parameters of one axle, as [`HalfCar::new`] takes them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Axle {
    /// Unsprung mass m_n \[kg\].
    pub m_n: f64,
    /// Suspension stiffness k [N/m].
    pub k: f64,
    /// Damping coefficient c [N s/m].
    pub c: f64,
    /// Inertance b \[kg\].
    pub b: f64,
    /// Tyre vertical stiffness p [N/m].
    pub p: f64,
}

/// A half car. Build it with [`HalfCar::new`] (or [`HalfCar::validated`] after a struct
/// literal), which checks the parameters; every method assumes valid parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfCar {
    /// Sprung mass m_s \[kg\], eq. 10.3.
    pub m_s: f64,
    /// Pitch moment of inertia J_y of the sprung mass about G_s [kg m²], eq. 10.3.
    pub j_y: f64,
    /// Distance a_1 of G_s behind the front axle \[m\], eq. 10.2.
    pub a1: f64,
    /// Distance a_2 of G_s ahead of the rear axle \[m\], eq. 10.2.
    pub a2: f64,
    /// Front unsprung mass m_n1 \[kg\], eq. 10.3.
    pub m_n1: f64,
    /// Rear unsprung mass m_n2 \[kg\], eq. 10.3.
    pub m_n2: f64,
    /// Front suspension stiffness k_1 [N/m], eq. 10.4.
    pub k1: f64,
    /// Rear suspension stiffness k_2 [N/m], eq. 10.4.
    pub k2: f64,
    /// Front damping coefficient c_1 [N s/m], eq. 10.4.
    pub c1: f64,
    /// Rear damping coefficient c_2 [N s/m], eq. 10.4.
    pub c2: f64,
    /// Front inertance b_1 \[kg\], eq. 10.4.
    pub b1: f64,
    /// Rear inertance b_2 \[kg\], eq. 10.4.
    pub b2: f64,
    /// Front tyre stiffness p_1 [N/m], eq. 10.4.
    pub p1: f64,
    /// Rear tyre stiffness p_2 [N/m], eq. 10.4.
    pub p2: f64,
    /// Seat position x_seat, from G_s, positive rearward \[m\]: z_seat = z_s − x_seat θ.
    pub x_seat: f64,
}

impl HalfCar {
    /// Validates and builds a half car: m_s, J_y, a1, a2 and each axle's m_n, k, p finite and
    /// > 0; c finite and ≥ 0; b finite and ≥ 0; x_seat finite.
    pub fn new(m_s: f64, j_y: f64, a1: f64, a2: f64, front: Axle, rear: Axle, x_seat: f64) -> Result<Self, ModelError> {
        Self::from_axles(m_s, j_y, a1, a2, front, rear, x_seat).validated()
    }

    /// The half car of a body and its two axles, unchecked (for parameters already valid).
    pub fn from_axles(m_s: f64, j_y: f64, a1: f64, a2: f64, front: Axle, rear: Axle, x_seat: f64) -> Self {
        Self {
            m_s,
            j_y,
            a1,
            a2,
            m_n1: front.m_n,
            m_n2: rear.m_n,
            k1: front.k,
            k2: rear.k,
            c1: front.c,
            c2: rear.c,
            b1: front.b,
            b2: rear.b,
            p1: front.p,
            p2: rear.p,
            x_seat,
        }
    }

    /// Checks every field (as [`Self::new`]).
    pub fn validated(self) -> Result<Self, ModelError> {
        for (name, value) in [("m_s", self.m_s), ("J_y", self.j_y), ("a1", self.a1), ("a2", self.a2)] {
            positive(name, value)?;
        }
        for (name, value) in [("m_n1", self.m_n1), ("m_n2", self.m_n2), ("k1", self.k1), ("k2", self.k2)] {
            positive(name, value)?;
        }
        positive("p1", self.p1)?;
        positive("p2", self.p2)?;
        finite_damping("c1", self.c1)?;
        finite_damping("c2", self.c2)?;
        non_negative("b1", self.b1)?;
        non_negative("b2", self.b2)?;
        if !self.x_seat.is_finite() {
            return Err(ModelError::InvalidParameter {
                name: "x_seat",
                value: self.x_seat,
                requirement: "must be finite",
            });
        }
        Ok(self)
    }

    /// The front (0) or rear (1) axle's parameters.
    pub fn axle(&self, i: usize) -> Axle {
        match i {
            0 => Axle { m_n: self.m_n1, k: self.k1, c: self.c1, b: self.b1, p: self.p1 },
            _ => Axle { m_n: self.m_n2, k: self.k2, c: self.c2, b: self.b2, p: self.p2 },
        }
    }

    /// t_i with δ_i = z_i − y_i = t_iᵀ w (10.2): the suspension travel of axle i (0 front).
    pub fn travel_gather(&self, i: usize) -> Vector4<f64> {
        match i {
            0 => Vector4::new(1.0, self.a1, -1.0, 0.0),
            _ => Vector4::new(1.0, -self.a2, 0.0, -1.0),
        }
    }

    /// Σ_i x_i t_i t_iᵀ for per-axle element constants x = (front, rear).
    fn assemble_suspensions(&self, x: [f64; 2]) -> Matrix4<f64> {
        (0..2).map(|i| self.travel_gather(i) * self.travel_gather(i).transpose() * x[i]).sum()
    }

    /// Mass matrix M = M_m + M_b (10.6) [kg, kg m, kg m²].
    pub fn mass_matrix(&self) -> Matrix4<f64> {
        let masses = Matrix4::from_diagonal(&Vector4::new(self.m_s, self.j_y, self.m_n1, self.m_n2));
        masses + self.assemble_suspensions([self.b1, self.b2])
    }

    /// Damping matrix C (10.7) [N s/m, N s, N m s].
    pub fn damping_matrix(&self) -> Matrix4<f64> {
        self.assemble_suspensions([self.c1, self.c2])
    }

    /// Stiffness matrix K = K_k + K_p (10.8) [N/m, N, N m].
    pub fn stiffness_matrix(&self) -> Matrix4<f64> {
        let tyres = Matrix4::from_diagonal(&Vector4::new(0.0, 0.0, self.p1, self.p2));
        self.assemble_suspensions([self.k1, self.k2]) + tyres
    }

    /// The two quarter cars of Fig. 10.3 (bottom) with m_s1 = m_s a2/l and m_s2 = m_s a1/l
    /// (10.9), front then rear. They are exactly the half car when ρ = 1 (10.88–10.90), an
    /// approximation otherwise.
    pub fn quarter_cars(&self) -> Result<[QuarterCar; 2], ModelError> {
        let sprung = [self.m_s * self.a2 / self.l(), self.m_s * self.a1 / self.l()];
        let car = |i: usize| {
            let a = self.axle(i);
            QuarterCar::new(sprung[i], a.m_n, a.k, a.c, a.b, a.p)
        };
        Ok([car(0)?, car(1)?])
    }

    /// The rigid-tyre model of Fig. 10.3 (top), the limit p → ∞. `Undefined` with an
    /// inerter, which on rigid tyres would add a non-diagonal mass the pitch plane lacks.
    pub fn pitch_plane(&self) -> Result<PitchPlane, ModelError> {
        if self.b1 > 0.0 || self.b2 > 0.0 {
            return Err(ModelError::Undefined("the pitch-plane model has no inerters: set b1 = b2 = 0"));
        }
        PitchPlane::new(self.m_s, self.j_y, self.a1, self.a2, self.k1, self.k2, self.c1, self.c2)
    }
}

#[cfg(test)]
mod tests;

impl super::TwoAxle for HalfCar {
    fn body(&self) -> (f64, f64, f64, f64) {
        (self.m_s, self.j_y, self.a1, self.a2)
    }

    fn axle_stiffness(&self) -> (f64, f64) {
        (self.k1, self.k2)
    }
}
