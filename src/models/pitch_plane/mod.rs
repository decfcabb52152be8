//! Bounce and pitch of the sprung mass on rigid tyres, Guiggiani sections 10.6–10.9
//! (Fig. 10.15), with the bounce-only interconnection of section 10.9.
//!
//! Coordinates w = (z_s, θ): vertical displacement of G_s \[m\] and pitch \[rad\], positive up and
//! front up, from static equilibrium, so the body moves by z_1 = z_s + a_1 θ over the front
//! axle and z_2 = z_s − a_2 θ over the rear one (10.52). With M ẅ + C ẇ + K w = 0 (10.56):
//!
//! ```text
//! M = [m_s  0 ]   C = [c1 + c2 + c3   c1 a1 − c2 a2  ]   K = [k1 + k2 + k3   k1 a1 − k2 a2  ]
//!     [ 0  J_y]       [c1 a1 − c2 a2  c1 a1² + c2 a2²]       [k1 a1 − k2 a2  k1 a1² + k2 a2²]
//! ```
//!
//! (10.57–10.59; k3, c3 act on bounce only, section 10.9). Units: kg, kg m², m, N/m, N s/m;
//! the off-diagonal entries are in N and N s, the θθ ones in N m and N m s.
//!
//! The undamped problem A x = λ x, A = −M⁻¹K (10.64–10.65), gives λ_j = −ω_j² and the mode
//! shapes x_j = (d_j, 1) (10.73), where d_j is the node: the point of the body, at d_j metres
//! behind G_s, that does not move in mode j. All node distances here are **positive
//! rearward** (d = +z_s/θ, the errata's convention). Proportional damping C = βK (10.70)
//! keeps these shapes and gives μ² − βλμ − λ = 0 (10.107); general damping is solved in
//! state space with time-varying nodes (10.110). [`nodes_closed_form`] is
//! eq. 10.97 in the ratios ρ, η, l, χ of 10.80–10.81.

mod damped;
mod free;
mod point;
mod proportional;
mod resolve;
pub mod spec;
mod undamped;

pub use point::{Pitch, PitchPlanePoints};

/// The pitch plane as the engine, the validator and the listing see it.
pub const SPEC: super::ModelSpec = super::ModelSpec {
    name: "pitch_plane",
    doc: "bounce and pitch on rigid tyres (Fig. 10.15), interconnection (10.9)",
    inputs: spec::INPUTS,
    outputs: spec::OUTPUTS,
    frf: &[],
    road: Err((
        "the pitch-plane model has rigid tyres and no road input",
        "remove [road], or use model = \"half_car\"",
    )),
    exact: Err("the pitch plane has no road"),
    labels: None,
    named: None,
    part_points: 1 << 20,
    headline: &["d_front", "d_rear"],
    resolve: resolve::resolve,
    check_car: |v| point::car(v).map(|_| ()),
};

pub use damped::{NodeMotion, PitchDampedMode, SYNCHRONOUS_RTOL};
pub use free::{FreeOscillation, FreeSample, InitialConditions, ModalState};
pub use proportional::{PROPORTIONAL_RTOL, PrincipalCoordinates};
pub use undamped::{DEGENERATE_GAP, ModeShapes, UndampedModes, nodes_closed_form};

use super::{ModelError, finite_damping, non_negative, positive};
use crate::models::TwoAxle;
use nalgebra::Matrix2;

/// A pitch-plane car. Build it with [`PitchPlane::new`] (or [`PitchPlane::validated`] after
/// a struct literal), which checks the parameters; every method assumes valid parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PitchPlane {
    /// Sprung mass m_s \[kg\], eq. 10.57.
    pub m_s: f64,
    /// Pitch moment of inertia J_y of the sprung mass about G_s [kg m²], eq. 10.57.
    pub j_y: f64,
    /// Distance a_1 of G_s behind the front axle \[m\], eq. 10.52.
    pub a1: f64,
    /// Distance a_2 of G_s ahead of the rear axle \[m\], eq. 10.52.
    pub a2: f64,
    /// Front suspension stiffness k_1 (both wheels) [N/m], eq. 10.54.
    pub k1: f64,
    /// Rear suspension stiffness k_2 (both wheels) [N/m], eq. 10.54.
    pub k2: f64,
    /// Front damping coefficient c_1 [N s/m], eq. 10.54.
    pub c1: f64,
    /// Rear damping coefficient c_2 [N s/m], eq. 10.54.
    pub c2: f64,
    /// Bounce-only interconnection stiffness k_3 [N/m] (section 10.9, Fig. 10.23), added to
    /// K_zz only; 0 without interconnection.
    pub k3: f64,
    /// Damping c_3 [N s/m] in parallel with k_3, added to C_zz only; 0 by default.
    pub c3: f64,
}

/// The three entries of a general symmetric pitch-plane stiffness matrix (10.111).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StiffnessMatrix {
    /// k_zz: vertical force per unit bounce [N/m].
    pub k_zz: f64,
    /// k_zθ = k_θz: force per unit pitch, or moment per unit bounce [N/rad = N m/m].
    pub k_ztheta: f64,
    /// k_θθ: pitch moment per unit pitch [N m/rad].
    pub k_thetatheta: f64,
}

impl PitchPlane {
    /// Validates and builds a car without interconnection (k3 = c3 = 0): m_s, J_y, a1, a2,
    /// k1, k2 finite and > 0; c1, c2 finite and ≥ 0. The arguments follow the chapter's
    /// parameter list (Fig. 10.15).
    #[allow(clippy::too_many_arguments)]
    pub fn new(m_s: f64, j_y: f64, a1: f64, a2: f64, k1: f64, k2: f64, c1: f64, c2: f64) -> Result<Self, ModelError> {
        Self { m_s, j_y, a1, a2, k1, k2, c1, c2, k3: 0.0, c3: 0.0 }.validated()
    }

    /// Checks every field (as [`Self::new`], plus k3, c3 finite and ≥ 0).
    pub fn validated(self) -> Result<Self, ModelError> {
        positive("m_s", self.m_s)?;
        positive("J_y", self.j_y)?;
        positive("a1", self.a1)?;
        positive("a2", self.a2)?;
        positive("k1", self.k1)?;
        positive("k2", self.k2)?;
        finite_damping("c1", self.c1)?;
        finite_damping("c2", self.c2)?;
        non_negative("k3", self.k3)?;
        finite_damping("c3", self.c3)?;
        Ok(self)
    }

    /// The same car with the interconnection spring k3 [N/m] and damper c3 [N s/m].
    pub fn with_interconnection(self, k3: f64, c3: f64) -> Result<Self, ModelError> {
        Self { k3, c3, ..self }.validated()
    }

    /// The same car with dampers c1, c2, c3 [N s/m].
    pub fn with_damping(self, c1: f64, c2: f64, c3: f64) -> Result<Self, ModelError> {
        Self { c1, c2, c3, ..self }.validated()
    }

    /// The same car with proportional damping C = βK (10.70): c_i = β k_i, c3 = β k3; β \[s\].
    pub fn with_proportional_damping(self, beta: f64) -> Result<Self, ModelError> {
        finite_damping("beta", beta)?;
        self.with_damping(beta * self.k1, beta * self.k2, beta * self.k3)
    }

    /// The car whose stiffness matrix is `k` (10.111), undamped: solves the last two of
    /// eqs. 10.112 for the axle springs, k1 = (k_θθ + a2 k_zθ)/(a1 l) and
    /// k2 = (k_θθ − a1 k_zθ)/(a2 l), and puts the rest of k_zz into the interconnection,
    /// k3 = k_zz − k1 − k2.
    ///
    /// Refuses a matrix that is not positive definite, and one this layout cannot realise
    /// (an axle spring ≤ 0, or k3 < 0: the interconnection is a spring).
    pub fn from_stiffness_matrix(m_s: f64, j_y: f64, a1: f64, a2: f64, k: StiffnessMatrix) -> Result<Self, ModelError> {
        let StiffnessMatrix { k_zz, k_ztheta, k_thetatheta } = k;
        positive("k_zz", k_zz)?;
        positive("k_thetatheta", k_thetatheta)?;
        if !k_ztheta.is_finite() || k_zz * k_thetatheta - k_ztheta * k_ztheta <= 0.0 {
            return Err(ModelError::InvalidParameter {
                name: "k_ztheta",
                value: k_ztheta,
                requirement: "needs k_ztheta² < k_zz k_thetatheta: the stiffness matrix (eq. 10.111) must be positive definite",
            });
        }
        let l = positive("a1", a1)? + positive("a2", a2)?;
        let k1 = (k_thetatheta + a2 * k_ztheta) / (a1 * l);
        let k2 = (k_thetatheta - a1 * k_ztheta) / (a2 * l);
        if k1 <= 0.0 || k2 <= 0.0 {
            return Err(ModelError::InvalidParameter {
                name: "k_ztheta",
                value: k_ztheta,
                requirement: "must lie in (−k_thetatheta/a2, k_thetatheta/a1) so that both axle springs of eq. 10.112 are > 0",
            });
        }
        let k3 = k_zz - k1 - k2;
        if k3 < -1e-12 * k_zz {
            return Err(ModelError::InvalidParameter {
                name: "k_zz",
                value: k_zz,
                requirement: "must be >= k1 + k2 of eq. 10.112: the bounce-only interconnection k3 = k_zz − k1 − k2 is a spring (>= 0)",
            });
        }
        Self { m_s, j_y, a1, a2, k1, k2, c1: 0.0, c2: 0.0, k3: k3.max(0.0), c3: 0.0 }.validated()
    }

    /// The entries k_zz, k_zθ, k_θθ of K (10.59 with k3; the k's of 10.111–10.112).
    pub fn stiffness_entries(&self) -> StiffnessMatrix {
        let (a1, a2) = (self.a1, self.a2);
        StiffnessMatrix {
            k_zz: self.k1 + self.k2 + self.k3,
            k_ztheta: self.k1 * a1 - self.k2 * a2,
            k_thetatheta: self.k1 * a1 * a1 + self.k2 * a2 * a2,
        }
    }

    /// Mass matrix M (10.57) [kg, kg m²].
    pub fn mass_matrix(&self) -> Matrix2<f64> {
        Matrix2::new(self.m_s, 0.0, 0.0, self.j_y)
    }

    /// Damping matrix C (10.58, plus c3 on the zz entry) [N s/m, N s, N m s].
    pub fn damping_matrix(&self) -> Matrix2<f64> {
        let (a1, a2) = (self.a1, self.a2);
        let cross = self.c1 * a1 - self.c2 * a2;
        Matrix2::new(self.c1 + self.c2 + self.c3, cross, cross, self.c1 * a1 * a1 + self.c2 * a2 * a2)
    }

    /// Stiffness matrix K (10.59, plus k3 on the zz entry) [N/m, N, N m].
    pub fn stiffness_matrix(&self) -> Matrix2<f64> {
        let s = self.stiffness_entries();
        Matrix2::new(s.k_zz, s.k_ztheta, s.k_ztheta, s.k_thetatheta)
    }

    /// det K = k1 k2 l² + k3 k_θθ, without the cancellation of k_zz k_θθ − k_zθ² \[N²\].
    fn stiffness_determinant(&self) -> f64 {
        let l = self.l();
        self.k1 * self.k2 * l * l + self.k3 * self.stiffness_entries().k_thetatheta
    }

    /// The matrix A = −M⁻¹K of 10.64 [1/s²].
    pub fn a_matrix(&self) -> Matrix2<f64> {
        let s = self.stiffness_entries();
        -Matrix2::new(s.k_zz / self.m_s, s.k_ztheta / self.m_s, s.k_ztheta / self.j_y, s.k_thetatheta / self.j_y)
    }
}

#[cfg(test)]
mod dense_tests;
#[cfg(test)]
mod tests;

impl super::TwoAxle for PitchPlane {
    fn body(&self) -> (f64, f64, f64, f64) {
        (self.m_s, self.j_y, self.a1, self.a2)
    }

    fn axle_stiffness(&self) -> (f64, f64) {
        (self.k1, self.k2)
    }
}
