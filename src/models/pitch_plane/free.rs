//! Free oscillations after a bump (Figs. 10.16 and 10.22): the modal solution
//! y(t) = Σ_k γ_k v_k e^{μ_k t} of the state y = (z_s, θ, ż_s, θ̇), with the four state-space
//! eigenpairs (μ_k, v_k) and γ = V⁻¹ y(0) (the general solution 10.35 / 10.66). Each mode is
//! the sum over its conjugate pair (or, if overdamped, its two real roots), so the
//! contributions of modes 1 and 2 add up to the whole motion.

use super::PitchPlane;
use crate::models::ModelError;
use crate::numeric::eig::EigenWorkspace;
use nalgebra::{Complex, Matrix4, Vector4};

/// Initial state at t = 0.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct InitialConditions {
    /// z_s(0) \[m\].
    pub z_s: f64,
    /// θ(0) \[rad\].
    pub theta: f64,
    /// ż_s(0) [m/s].
    pub z_s_dot: f64,
    /// θ̇(0) [rad/s].
    pub theta_dot: f64,
}

/// State of the body at one instant, whole or one mode's share.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ModalState {
    /// z_s \[m\].
    pub z_s: f64,
    /// θ \[rad\].
    pub theta: f64,
    /// ż_s [m/s].
    pub z_s_dot: f64,
    /// θ̇ [rad/s].
    pub theta_dot: f64,
}

/// One sample of a time history.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FreeSample {
    /// Time t \[s\].
    pub t: f64,
    /// The whole motion.
    pub total: ModalState,
    /// The shares of modes 1 and 2 (they sum to `total`).
    pub modes: [ModalState; 2],
}

/// The free motion of a car from given initial conditions, ready to evaluate at any time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FreeOscillation {
    /// Eigenvalues μ_k [1/s].
    mu: [Complex<f64>; 4],
    /// γ_k v_k, the coefficient times the state eigenvector.
    terms: [Vector4<Complex<f64>>; 4],
    /// The mode (0 or 1) each eigenvalue belongs to.
    mode_of: [usize; 4],
}

impl FreeOscillation {
    fn sum(&self, t: f64, keep: impl Fn(usize) -> bool) -> ModalState {
        let mut y = Vector4::zeros();
        for k in (0..4).filter(|&k| keep(self.mode_of[k])) {
            y += self.terms[k] * (self.mu[k] * t).exp();
        }
        ModalState { z_s: y[0].re, theta: y[1].re, z_s_dot: y[2].re, theta_dot: y[3].re }
    }

    /// The whole state at time t \[s\].
    pub fn state(&self, t: f64) -> ModalState {
        self.sum(t, |_| true)
    }

    /// The share of mode j (0 or 1) at time t \[s\].
    pub fn mode_state(&self, j: usize, t: f64) -> ModalState {
        self.sum(t, |m| m == j)
    }

    /// The node d_j(t) = +ż_j/θ̇_j of mode j at time t (10.110, rearward positive) \[m\].
    pub fn node(&self, j: usize, t: f64) -> f64 {
        let s = self.mode_state(j, t);
        s.z_s_dot / s.theta_dot
    }

    /// Samples at the given times.
    pub fn history(&self, times: &[f64]) -> Vec<FreeSample> {
        times
            .iter()
            .map(|&t| FreeSample { t, total: self.state(t), modes: [0, 1].map(|j| self.mode_state(j, t)) })
            .collect()
    }
}

impl PitchPlane {
    /// The free oscillation from `ic`, through the damped modes (any damping).
    ///
    /// `Numerical` error if the state-space eigenvectors are not a basis (a critically damped
    /// mode, where the modal solution needs t e^{μt} terms).
    ///
    /// # Panics
    /// If `ws` is not 4×4 (use [`Self::eigen_workspace`]).
    pub fn free_oscillation(
        &self,
        ws: &mut EigenWorkspace,
        ic: InitialConditions,
    ) -> Result<FreeOscillation, ModelError> {
        let modes = self.damped_modes(ws)?;
        let mu: [Complex<f64>; 4] = std::array::from_fn(|k| ws.value(k));
        let v = Matrix4::from_fn(|row, k| ws.vector(k, row));
        let y0 = Vector4::new(ic.z_s, ic.theta, ic.z_s_dot, ic.theta_dot).map(|x| Complex::new(x, 0.0));
        let defective = ModelError::Numerical("the eigenvectors are not a basis (critically damped mode)");
        let gamma = v.lu().solve(&y0).ok_or(defective.clone())?;
        if !gamma.iter().all(|g| g.re.is_finite() && g.im.is_finite()) {
            return Err(defective);
        }
        let mode_of = mu.map(|m| owner(&modes.map(|pm| pm.mode), m));
        Ok(FreeOscillation { mu, terms: std::array::from_fn(|k| v.column(k) * gamma[k]), mode_of })
    }
}

/// The mode whose roots include μ: {μ_j, μ̄_j} or, overdamped, {slow_j, ω_j²/slow_j}.
fn owner(modes: &[crate::numeric::eig::DampedMode; 2], mu: Complex<f64>) -> usize {
    let distance = |j: usize| {
        let m = modes[j];
        let other = if m.overdamped() { Complex::new(m.omega * m.omega / m.mu.re, 0.0) } else { m.mu.conj() };
        (mu - m.mu).norm().min((mu - other).norm())
    };
    if distance(0) <= distance(1) { 0 } else { 1 }
}
