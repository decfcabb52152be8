//! General (non-proportional) damping, section 10.8: the damped modes of
//! det(μ²M + μC + K) = 0 from the 4×4 state space, and their time-varying nodes (10.110).
//!
//! In one damped mode w(t) = Re(x e^{μt}) with a complex shape x = (x_z, x_θ), so the node
//! d(t) = +ż_s/θ̇ (rearward positive) is Re(μx_z e^{μt})/Re(μx_θ e^{μt}): the decay cancels
//! and, writing q = x_z/x_θ, d = Re q − Im q · tan φ with the phase φ = ω_d t + const
//! running uniformly. Over each period the node therefore sweeps the whole line once, from
//! −∞ to +∞ (the book's "from zero to ±∞"), distributed in time as a Cauchy variable with
//! median Re q and half-width |Im q|, unless Im q = 0: synchronous motion with a fixed node,
//! which proportional damping guarantees (section 10.6.3). The velocity ratio at t equals
//! the displacement ratio a fixed time later (multiplying by μ only shifts the phase), so
//! both have the same summary, although not at the same instant (the book's remark on
//! 10.110).

use super::PitchPlane;
use crate::models::ModelError;
use crate::models::TwoAxle;
use crate::numeric::eig::{DampedMode, EigenWorkspace, damped_modes};
use nalgebra::Complex;
use std::f64::consts::PI;

/// Relative size of Im q, against max(|q|, l), below which a mode counts as synchronous.
pub const SYNCHRONOUS_RTOL: f64 = 1e-9;

/// Where the node of one damped mode goes during a period (10.110), positions in metres
/// behind G_s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NodeMotion {
    /// Whether z_s and θ move in phase (fixed node; always so with proportional damping).
    pub synchronous: bool,
    /// Median node position Re(x_z/x_θ): the node is behind it half of each period \[m\];
    /// the fixed node when synchronous (+∞ for a pure bounce).
    pub median: f64,
    /// |Im(x_z/x_θ)|: the node spends half of each period within median ± spread \[m\];
    /// 0 when synchronous.
    pub spread: f64,
    /// Smallest node position over a period \[m\]: the fixed node, or −∞.
    pub min: f64,
    /// Largest node position over a period \[m\]: the fixed node, or +∞.
    pub max: f64,
    /// Fraction of each period with the node between the axles, d ∈ [−a1, a2] [-].
    pub fraction_in_wheelbase: f64,
}

/// One damped mode of the pitch plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PitchDampedMode {
    /// Root μ, ω, ζ, ω_d (conventions: Im μ > 0, or the slower real root if overdamped).
    pub mode: DampedMode,
    /// Complex shape (x_z \[m\], x_θ \[rad\]) of the root μ, arbitrary complex scale. For an
    /// overdamped mode, the (real) shape of its slower root.
    pub shape: [Complex<f64>; 2],
    /// Summary of the time-varying node.
    pub node: NodeMotion,
}

impl PitchDampedMode {
    /// The node d(t) = ż_s/θ̇ of 10.110 (rearward positive) at time t \[s\] of the free motion
    /// Re(x e^{μt}) of this mode alone \[m\]; ±∞ when θ̇ = 0.
    pub fn node_at(&self, t: f64) -> f64 {
        let e = self.mode.mu * (self.mode.mu * t).exp();
        (e * self.shape[0]).re / (e * self.shape[1]).re
    }
}

impl PitchPlane {
    /// A workspace sized for [`Self::damped_modes`] (4×4 state space).
    pub fn eigen_workspace() -> EigenWorkspace {
        EigenWorkspace::new(4)
    }

    /// Loads and decomposes the 4×4 state-space matrix of M ẅ + C ẇ + K w = 0.
    ///
    /// # Panics
    /// If `ws` is not 4×4 (use [`Self::eigen_workspace`]).
    pub(super) fn solve_state_space(&self, ws: &mut EigenWorkspace) -> Result<(), ModelError> {
        assert_eq!(ws.dim(), 4, "the pitch plane needs a 4×4 eigen workspace");
        let minv = nalgebra::Matrix2::new(1.0 / self.m_s, 0.0, 0.0, 1.0 / self.j_y);
        let (minv_k, minv_c) = (minv * self.stiffness_matrix(), minv * self.damping_matrix());
        ws.set_state_space(|i, j| minv_k[(i, j)], |i, j| minv_c[(i, j)]);
        ws.solve().map_err(|_| ModelError::Numerical("eigensolver did not converge"))
    }

    /// The two damped modes, ordered by ω, with their shapes and node motions (sections
    /// 10.6.1 and 10.8). Works for any damping, including overdamped modes.
    ///
    /// # Panics
    /// If `ws` is not 4×4 (use [`Self::eigen_workspace`]).
    pub fn damped_modes(&self, ws: &mut EigenWorkspace) -> Result<[PitchDampedMode; 2], ModelError> {
        self.solve_state_space(ws)?;
        let blank = DampedMode { mu: Complex::new(0.0, 0.0), omega: 0.0, zeta: 0.0, omega_d: 0.0, index: 0 };
        let mut modes = [blank; 2];
        if damped_modes(ws, &mut modes) != 2 {
            return Err(ModelError::Numerical("unexpected spectrum: an odd number of real roots"));
        }
        Ok(modes.map(|mode| {
            let shape = [ws.vector(mode.index, 0), ws.vector(mode.index, 1)];
            PitchDampedMode { mode, shape, node: self.node_motion(shape) }
        }))
    }

    /// The node summary of a complex shape (x_z, x_θ).
    pub fn node_motion(&self, shape: [Complex<f64>; 2]) -> NodeMotion {
        let [xz, xt] = shape;
        let q = if xt.norm() == 0.0 { Complex::new(f64::INFINITY, 0.0) } else { xz / xt };
        let synchronous = q.re.is_infinite() || q.im.abs() <= SYNCHRONOUS_RTOL * q.norm().max(self.l());
        // A node within SYNCHRONOUS_RTOL·l of an axle is on it, and a node on an axle is in
        // the wheelbase: at ρ = 1 the nodes sit exactly on the axles (10.80), and rounding
        // must not flip the answer between 0 and 1.
        let on_axle = SYNCHRONOUS_RTOL * self.l();
        if synchronous {
            let inside = q.re >= -self.a1 - on_axle && q.re <= self.a2 + on_axle;
            return NodeMotion {
                synchronous,
                median: q.re,
                spread: 0.0,
                min: q.re,
                max: q.re,
                fraction_in_wheelbase: if inside { 1.0 } else { 0.0 },
            };
        }
        // The node lies between the axles when the body points over them move in opposite
        // directions; two sinusoids with phase gap Δ ∈ [0, π] do so for Δ/π of a period.
        let (front, rear) = (xz + xt * self.a1, xz - xt * self.a2);
        if front.norm().min(rear.norm()) <= SYNCHRONOUS_RTOL * (front.norm() + rear.norm()) {
            // one axle point does not move: the node stays on that axle
            return NodeMotion {
                synchronous,
                median: q.re,
                spread: q.im.abs(),
                min: q.re,
                max: q.re,
                fraction_in_wheelbase: 1.0,
            };
        }
        let cross = front * rear.conj();
        let gap = cross.im.abs().atan2(cross.re);
        NodeMotion {
            synchronous,
            median: q.re,
            spread: q.im.abs(),
            min: f64::NEG_INFINITY,
            max: f64::INFINITY,
            fraction_in_wheelbase: gap / PI,
        }
    }
}
