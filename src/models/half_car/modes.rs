//! Damped modes of the half car: the roots of det(μ²M + μC + K) = 0 (10.32) from the 8×8
//! state-space matrix, ordered by ω (body modes first on a road car, then wheel hop).

use super::HalfCar;
use crate::models::ModelError;
use crate::numeric::eig::{DampedMode, EigenWorkspace, damped_modes};
use nalgebra::Complex;

impl HalfCar {
    /// A workspace sized for [`Self::damped_modes`] (8×8 state space).
    pub fn eigen_workspace() -> EigenWorkspace {
        EigenWorkspace::new(8)
    }

    /// The four damped modes, ordered by ω (f_d1…f_d4, ζ_1…ζ_4 of the conventions); an
    /// overdamped mode is reported with ζ ≥ 1 and f_d = 0. The eigenvectors stay in `ws`
    /// (`DampedMode::index`), components (z_s, θ, y_1, y_2, and their rates).
    ///
    /// # Panics
    /// If `ws` is not 8×8 (use [`Self::eigen_workspace`]).
    pub fn damped_modes(&self, ws: &mut EigenWorkspace) -> Result<[DampedMode; 4], ModelError> {
        assert_eq!(ws.dim(), 8, "the half car needs an 8×8 eigen workspace");
        let minv = self.mass_matrix().try_inverse().ok_or(ModelError::Numerical("singular mass matrix"))?;
        let (minv_k, minv_c) = (minv * self.stiffness_matrix(), minv * self.damping_matrix());
        ws.set_state_space(|i, j| minv_k[(i, j)], |i, j| minv_c[(i, j)]);
        ws.solve().map_err(|_| ModelError::Numerical("eigensolver did not converge"))?;
        let blank = DampedMode { mu: Complex::new(0.0, 0.0), omega: 0.0, zeta: 0.0, omega_d: 0.0, index: 0 };
        let mut modes = [blank; 4];
        if damped_modes(ws, &mut modes) != 4 {
            return Err(ModelError::Numerical("unexpected spectrum: an odd number of real roots"));
        }
        Ok(modes)
    }
}
