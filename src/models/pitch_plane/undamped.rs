//! The undamped eigenproblem A x = λ x, A = −M⁻¹K (10.64–10.65), solved in closed form in a
//! way that stays accurate near η = 1, and eq. 10.97 for the nodes.
//!
//! With x = (d, 1), the rows of (K − ω²M) x = 0 are (k_zz − ω² m_s) d + k_zθ = 0 and
//! k_zθ d + k_θθ − ω² J_y = 0. Eliminating ω² gives the node equation
//!
//! ```text
//! k_zθ d² + (k_θθ − r² k_zz) d − r² k_zθ = 0,      r² = J_y/m_s
//! ```
//!
//! whatever k3 is (k3 enters only k_zz). The product of its roots is d_1 d_2 = −r² = −J_y/m_s,
//! which is also M-orthogonality, x_1ᵀ M x_2 = m_s d_1 d_2 + J_y = 0: one node is behind G_s,
//! the other ahead. As η → 1 (k_zθ → 0) one root grows like 1/k_zθ and the other shrinks
//! like k_zθ; the literal quadratic formula then cancels in the small root, so the large
//! root is taken with the sign that adds magnitudes and the small one from the product.

use super::PitchPlane;
use nalgebra::Vector2;
use std::f64::consts::TAU;

/// Relative eigenvalue gap (ω_2² − ω_1²)/(ω_2² + ω_1²) at or below which the two undamped
/// frequencies count as equal (η = ρ = 1 with k3 = 0: A ∝ I, every point is a node).
pub const DEGENERATE_GAP: f64 = 1e-12;

/// Whether the undamped mode shapes are determined.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModeShapes {
    /// Two distinct frequencies, each with its own node.
    Distinct,
    /// ω_1 = ω_2 (section 10.6.5.3): A is a multiple of I, every vector is an eigenvector and
    /// every point of the body is a node; the nodes are reported as NaN.
    Degenerate,
}

/// The undamped modes of a pitch-plane car (10.64–10.75), ordered by frequency.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UndampedModes {
    /// Natural angular frequencies ω_1 ≤ ω_2, ω_j = √(−λ_j) (10.69) [rad/s].
    pub omega: [f64; 2],
    /// Nodes d_1, d_2 of modes 1 and 2 \[m\], positive rearward: x_j = (d_j, 1) (10.73). A pure
    /// bounce (k_zθ = 0, η = 1 with k3 = 0) has its node at +∞; NaN when degenerate.
    pub d: [f64; 2],
    /// The bounce mode, 1 or 2: the one whose node is farther from G_s (ties, |d_1| = |d_2|,
    /// go to mode 1). `None` when degenerate.
    pub bounce_mode: Option<u8>,
    /// Whether the shapes are determined.
    pub shapes: ModeShapes,
}

impl UndampedModes {
    /// Natural frequencies f_1, f_2 \[Hz\].
    pub fn f(&self) -> [f64; 2] {
        self.omega.map(|w| w / TAU)
    }

    /// Eigenvalues λ_j = −ω_j² of A (10.65) [1/s²].
    pub fn lambda(&self) -> [f64; 2] {
        self.omega.map(|w| -w * w)
    }

    /// Whether every point is a node (η = ρ = 1).
    pub fn degenerate(&self) -> bool {
        self.shapes == ModeShapes::Degenerate
    }

    /// The node behind G_s, d_rear > 0 (+∞ for pure bounce; the exercise tables' d1) \[m\].
    pub fn d_rear(&self) -> f64 {
        self.d[0].max(self.d[1])
    }

    /// The node ahead of G_s, d_front < 0 (0 for the pure pitch of η = 1; the exercise tables'
    /// d2) \[m\].
    pub fn d_front(&self) -> f64 {
        self.d[0].min(self.d[1])
    }

    /// The direction of mode j (0 or 1): x_j = (d_j, 1) of 10.73 [m, rad], or (1, 0) for a node
    /// at infinity (pure bounce). When degenerate, (1, 0) and (0, 1), one valid choice.
    pub fn direction(&self, j: usize) -> Vector2<f64> {
        match (self.shapes, self.d[j]) {
            (ModeShapes::Degenerate, _) => Vector2::new((1 - j) as f64, j as f64),
            (_, d) if d.is_infinite() => Vector2::new(1.0, 0.0),
            (_, d) => Vector2::new(d, 1.0),
        }
    }
}

impl PitchPlane {
    /// The undamped modes: frequencies from the symmetric form M^{-1/2} K M^{-1/2} (the lower
    /// one as det/larger, no cancellation), nodes from the node equation with the small root
    /// taken from d_1 d_2 = −J_y/m_s. Never panics; η = 1 gives d = (+∞, 0) for (bounce,
    /// pitch) and η = ρ = 1 the degenerate case.
    pub fn undamped_modes(&self) -> UndampedModes {
        let k = self.stiffness_entries();
        let r2 = self.j_y / self.m_s;
        // p = k_θθ − r² k_zz ∝ c − a, the split of the diagonal of M^{-1/2} K M^{-1/2}
        let p = k.k_thetatheta - r2 * k.k_zz;
        let disc = p.hypot(2.0 * k.k_ztheta * r2.sqrt());
        let sum = k.k_zz / self.m_s + k.k_thetatheta / self.j_y;
        let high = 0.5 * (sum + disc / self.j_y);
        if disc <= DEGENERATE_GAP * (k.k_thetatheta + r2 * k.k_zz) {
            let w = (0.5 * sum).sqrt();
            return UndampedModes {
                omega: [w, w],
                d: [f64::NAN; 2],
                bounce_mode: None,
                shapes: ModeShapes::Degenerate,
            };
        }
        let low = self.stiffness_determinant() / (self.m_s * self.j_y * high);
        // q = p ± disc with the sign of p adds magnitudes: |q| ≥ disc > 0 (p = 0 takes +)
        let q = if p >= 0.0 { p + disc } else { p - disc };
        let far = if k.k_ztheta == 0.0 { f64::INFINITY } else { -q / (2.0 * k.k_ztheta) };
        let near = 2.0 * r2 * k.k_ztheta / q;
        // the far (bounce) node belongs to the lower frequency exactly when p ≥ 0
        let (d, bounce_mode) = if p >= 0.0 { ([far, near], 1) } else { ([near, far], 2) };
        UndampedModes {
            omega: [low.sqrt(), high.sqrt()],
            d,
            bounce_mode: Some(bounce_mode),
            shapes: ModeShapes::Distinct,
        }
    }

    /// The uncoupled estimates of 10.85, √(k_zz/m_s) for bounce and √(k_θθ/J_y) for pitch
    /// [rad/s] (k_zz = k1 + k2 + k3): exact when η = 1, close when η ≈ 1 (section 10.7.2).
    pub fn uncoupled_omegas(&self) -> [f64; 2] {
        let k = self.stiffness_entries();
        [(k.k_zz / self.m_s).sqrt(), (k.k_thetatheta / self.j_y).sqrt()]
    }
}

/// Eq. 10.97: the nodes (d_rear, d_front) \[m\] of a car with ratios η, ρ, wheelbase l \[m\] and
/// χ = a2/l, without interconnection. The exercise tables' "d1, d2" are these two.
///
/// With u = η − 1 and X = ρ − η + u(ρ + 1)χ, 10.97 reads d = l (X ± √Δ)/(2u). The radicand
/// is written as X² + 4ρχ(1 − χ)u², algebraically identical to the book's
/// [u(ρ − 1)χ + η + ρ]² − 4ηρ but a sum of squares that cannot cancel or go negative. The
/// root with sign(√Δ) = sign(X) is computed as printed (the "+√" root is the front node when
/// η < 1 and the rear node when η > 1, errata); the other from the product
/// d_rear d_front = −ρ a1 a2 = −ρ χ (1 − χ) l², since it cancels near η = 1.
///
/// η = 1 gives (+∞, 0): pure bounce and pitch about G_s; η = ρ = 1 gives (NaN, NaN).
pub fn nodes_closed_form(eta: f64, rho: f64, l: f64, chi: f64) -> (f64, f64) {
    let u = eta - 1.0;
    let x = rho - eta + chi * u * (rho + 1.0);
    let disc = x.hypot(2.0 * u * (rho * chi * (1.0 - chi)).sqrt());
    // same relative gap as UndampedModes: disc over the scaled trace
    let scale = (1.0 - chi) * (eta + rho) + chi * (1.0 + rho * eta);
    if disc <= DEGENERATE_GAP * scale {
        return (f64::NAN, f64::NAN);
    }
    if u == 0.0 {
        return (f64::INFINITY, 0.0);
    }
    let far = l * (x + disc.copysign(x)) / (2.0 * u);
    let near = -rho * chi * (1.0 - chi) * l * l / far;
    (far.max(near), far.min(near))
}
