//! Damped modes of the quarter car: the roots of det(μ²M + μC + K) = 0 (10.32) from the 4×4
//! state-space matrix with faer, the characteristic polynomial as an independent check, and
//! the stuck damper's limit.

use super::QuarterCar;
use crate::models::ModelError;
use crate::numeric::eig::{DampedMode, EigenWorkspace, damped_modes};
use nalgebra::Complex;

/// Both damped modes of a quarter car, ordered by ω.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuarterCarModes {
    /// Mode 1 (body) and mode 2 (wheel hop).
    pub modes: [DampedMode; 2],
    /// |Z/Y| of mode 1 [-].
    pub shape_1: f64,
    /// |Y/Z| of mode 2 [-].
    pub shape_2: f64,
}

/// Coefficients (ascending powers of μ) of det(μ²M + μC + K):
/// kp + cp μ + (kM + p(m_s + b)) μ² + cM μ³ + (m_s m_n + bM) μ⁴, M = m_s + m_n.
pub fn characteristic_polynomial(car: &QuarterCar) -> [f64; 5] {
    let mt = car.total_mass();
    [car.k * car.p, car.c * car.p, car.k * mt + car.p * (car.m_s + car.b), car.c * mt, car.m_s * car.m_n + car.b * mt]
}

impl QuarterCar {
    /// A workspace sized for [`Self::damped_modes`].
    pub fn eigen_workspace() -> EigenWorkspace {
        EigenWorkspace::new(4)
    }

    /// The damped modes (10.33–10.34) with their shape ratios. Without damping they are the
    /// undamped modes with ζ = 0 exactly (10.37 and the undamped shapes). With the stuck damper the
    /// car is one mass on the tyre (ω_c, ζ = 0, |Z/Y| = 1) plus the limit of the overdamped
    /// relative mode, ω² = kM/(m_s m_n + bM), ζ = ∞, |Y/Z| = 0 (its slow root keeps the
    /// wheel still). An overdamped mode's shape is that of its slower root.
    pub fn damped_modes(&self, ws: &mut EigenWorkspace) -> Result<QuarterCarModes, ModelError> {
        if self.stuck() {
            return Ok(self.stuck_modes());
        }
        if self.c == 0.0 {
            return Ok(self.undamped_modes());
        }
        let m = self.mass_matrix();
        let minv = m.try_inverse().ok_or(ModelError::Numerical("singular mass matrix"))?;
        let minv_k = minv * self.stiffness_matrix();
        let minv_c = minv * self.damping_matrix();
        ws.set_state_space(|i, j| minv_k[(i, j)], |i, j| minv_c[(i, j)]);
        ws.solve().map_err(|_| ModelError::Numerical("eigensolver did not converge"))?;
        let mut modes = [placeholder(); 2];
        if damped_modes(ws, &mut modes) != 2 {
            return Err(ModelError::Numerical("unexpected spectrum"));
        }
        let ratio = |mode: &DampedMode, num: usize, den: usize| {
            (ws.vector(mode.index, num) / ws.vector(mode.index, den)).norm()
        };
        Ok(QuarterCarModes { shape_1: ratio(&modes[0], 0, 1), shape_2: ratio(&modes[1], 1, 0), modes })
    }

    /// Without damping the modes are the undamped ones (10.37), ζ = 0 exactly.
    fn undamped_modes(&self) -> QuarterCarModes {
        let [w1, w2] = self.undamped_omegas();
        let [s1, s2] = self.undamped_shapes();
        let mode = |w: f64, index| DampedMode { mu: Complex::new(0.0, w), omega: w, zeta: 0.0, omega_d: w, index };
        QuarterCarModes { modes: [mode(w1, 0), mode(w2, 2)], shape_1: s1.abs(), shape_2: s2.abs() }
    }

    fn stuck_modes(&self) -> QuarterCarModes {
        let wc = self.stuck_omega();
        let locked = DampedMode { mu: Complex::new(0.0, wc), omega: wc, zeta: 0.0, omega_d: wc, index: 0 };
        let mt = self.total_mass();
        let w2 = (self.k * mt / (self.m_s * self.m_n + self.b * mt)).sqrt();
        let relative =
            DampedMode { mu: Complex::new(0.0, 0.0), omega: w2, zeta: f64::INFINITY, omega_d: 0.0, index: 1 };
        let mut modes = [locked, relative];
        let (shape_1, shape_2) = if w2 < wc {
            modes.swap(0, 1);
            (f64::INFINITY, 1.0)
        } else {
            (1.0, 0.0)
        };
        QuarterCarModes { modes, shape_1, shape_2 }
    }
}

fn placeholder() -> DampedMode {
    DampedMode { mu: Complex::new(0.0, 0.0), omega: 0.0, zeta: 0.0, omega_d: 0.0, index: 0 }
}
