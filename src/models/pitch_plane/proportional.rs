//! Proportional damping C = βK (10.61 with α = 0, 10.70) and the principal coordinates of
//! section 10.6.4.
//!
//! With C = βK the damped modes keep the undamped shapes and each λ_j = −ω_j² gives
//! μ² − βλ_jμ − λ_j = 0 (10.107), i.e. μ² + 2ζ_jω_jμ + ω_j² = 0 with ζ_j = βω_j/2. The matrix
//! S = [x_1 | x_2] of the undamped shapes x_j = (d_j, 1) (10.76) makes SᵀMS and SᵀKS diagonal
//! for any damping, and SᵀCS diagonal when C = βK (10.78). With that scaling the principal
//! coordinate of mode j is the rotation about its node, so m_j = m_s d_j² + J_y is the pitch
//! inertia about the node [kg m²], k_j [N m] and c_j [N m s] its rotational spring and damper.

use super::PitchPlane;
use super::undamped::ModeShapes;
use crate::numeric::eig::DampedMode;
use nalgebra::{Complex, Matrix2, Vector2};

/// Relative tolerance of [`PitchPlane::proportional`]: the element dampers may depart from
/// β times their springs by this fraction of the total damping, Σ|c_i − βk_i| ≤ tol Σc_i.
pub const PROPORTIONAL_RTOL: f64 = 1e-9;

/// Principal coordinates (10.76–10.79) of modes 1 and 2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PrincipalCoordinates {
    /// S = [x_1 | x_2] (10.76): x_j = (d_j, 1), or the direction (1, 0) of a node at infinity.
    pub s: Matrix2<f64>,
    /// Modal masses m_1, m_2 = diag SᵀMS (10.78) [kg m²]; +∞ for a node at infinity.
    pub m: [f64; 2],
    /// Modal dampers c_1, c_2 = diag SᵀCS [N m s]; +∞ for a node at infinity unless C_zz = 0.
    pub c: [f64; 2],
    /// Modal springs k_1, k_2 = diag SᵀKS [N m]; +∞ for a node at infinity.
    pub k: [f64; 2],
    /// Scale-free coupling of modes 1 and 2 in (SᵀMS, SᵀCS, SᵀKS): each off-diagonal entry
    /// over the geometric mean of its diagonal entries, X₁₂/√(X₁₁X₂₂) [-] (0 when that is
    /// 0/0). The mass and stiffness couplings vanish for every car; the damping coupling
    /// vanishes when C = βK (for ρ ≠ 1 and c3 = 0 only then).
    pub coupling: [f64; 3],
}

impl PrincipalCoordinates {
    /// Whether all three couplings are below `tol`.
    pub fn diagonal(&self, tol: f64) -> bool {
        self.coupling.iter().all(|c| c.abs() <= tol)
    }
}

impl PitchPlane {
    /// β = C_zz/K_zz = (c1 + c2 + c3)/(k1 + k2 + k3) \[s\], the only candidate for C = βK.
    fn beta_candidate(&self) -> f64 {
        (self.c1 + self.c2 + self.c3) / (self.k1 + self.k2 + self.k3)
    }

    /// Whether C = βK (10.70, with c3 = βk3) to the relative tolerance [`PROPORTIONAL_RTOL`]
    /// on the element dampers. An undamped car is proportional with β = 0.
    pub fn proportional(&self) -> bool {
        let beta = self.beta_candidate();
        let off =
            (self.c1 - beta * self.k1).abs() + (self.c2 - beta * self.k2).abs() + (self.c3 - beta * self.k3).abs();
        off <= PROPORTIONAL_RTOL * (self.c1 + self.c2 + self.c3)
    }

    /// β = c1/k1 = c2/k2 (10.70) \[s\] when the damping is proportional.
    pub fn beta(&self) -> Option<f64> {
        self.proportional().then(|| self.beta_candidate())
    }

    /// The damped modes of 10.107 when C = βK: ω_j undamped, ζ_j = βω_j/2, μ_j =
    /// −ζ_jω_j + iω_j√(1 − ζ_j²); an overdamped mode (ζ_j ≥ 1) reports its slower real root.
    /// `index` is the mode number 0 or 1 (no eigensolver is involved). `None` if the damping
    /// is not proportional.
    pub fn proportional_modes(&self) -> Option<[DampedMode; 2]> {
        let beta = self.beta()?;
        let omega = self.undamped_modes().omega;
        Some([0, 1].map(|j| mode_10_107(beta, omega[j], j)))
    }

    /// The principal coordinates of the undamped shapes (10.76–10.79); all NaN when the shapes
    /// are degenerate (η = ρ = 1: any M-orthogonal pair would do).
    pub fn principal_coordinates(&self) -> PrincipalCoordinates {
        let modes = self.undamped_modes();
        if modes.shapes == ModeShapes::Degenerate {
            let nan = [f64::NAN; 2];
            return PrincipalCoordinates {
                s: Matrix2::from_element(f64::NAN),
                m: nan,
                c: nan,
                k: nan,
                coupling: [f64::NAN; 3],
            };
        }
        let u = [modes.direction(0), modes.direction(1)];
        // 1 for x = (d, 1); ∞ for the direction (1, 0) standing in for x = (d, 1), d → ∞
        let scale = modes.d.map(|d| if d.is_infinite() { f64::INFINITY } else { 1.0 });
        let mats = [self.mass_matrix(), self.damping_matrix(), self.stiffness_matrix()];
        let diag = |x: &Matrix2<f64>| [0, 1].map(|j| scaled(quad(x, &u[j], &u[j]), scale[j] * scale[j]));
        let coupling = mats.map(|x| normalised_coupling(&x, &u));
        PrincipalCoordinates {
            s: Matrix2::from_columns(&u),
            m: diag(&mats[0]),
            c: diag(&mats[1]),
            k: diag(&mats[2]),
            coupling,
        }
    }
}

/// 10.107 for one mode: the root of μ² + βω²μ + ω² = 0 with Im μ > 0, or the slower real root.
fn mode_10_107(beta: f64, omega: f64, index: usize) -> DampedMode {
    let zeta = 0.5 * beta * omega;
    if zeta < 1.0 {
        let omega_d = omega * (1.0 - zeta * zeta).sqrt();
        return DampedMode { mu: Complex::new(-zeta * omega, omega_d), omega, zeta, omega_d, index };
    }
    // roots −ω(ζ ± √(ζ² − 1)); the slow one from their product ω²
    let slow = -omega / (zeta + (zeta * zeta - 1.0).sqrt());
    DampedMode { mu: Complex::new(slow, 0.0), omega, zeta, omega_d: 0.0, index }
}

/// aᵀ X b.
fn quad(x: &Matrix2<f64>, a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.dot(&(x * b))
}

/// `value · factor`, with 0 · ∞ = 0 (an infinite scale of an entry that is exactly zero).
fn scaled(value: f64, factor: f64) -> f64 {
    if value == 0.0 { 0.0 } else { value * factor }
}

/// X₁₂/√(X₁₁X₂₂) for the directions `u`, which is invariant to how each is scaled.
fn normalised_coupling(x: &Matrix2<f64>, u: &[Vector2<f64>; 2]) -> f64 {
    let den = (quad(x, &u[0], &u[0]) * quad(x, &u[1], &u[1])).abs().sqrt();
    let off = quad(x, &u[0], &u[1]);
    if den == 0.0 { if off == 0.0 { 0.0 } else { f64::INFINITY } } else { off / den }
}
