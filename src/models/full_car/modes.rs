//! Damped modes of the full car: the roots of det(μ²M + μC + K) = 0 from the 14×14 state
//! space of the assembled M, C, K, ordered by ω.

use super::FullCar;
use crate::models::ModelError;
use crate::numeric::eig::{DampedMode, EigenWorkspace, damped_modes};
use nalgebra::Complex;

impl FullCar {
    /// A workspace sized for [`Self::damped_modes`] (14×14 state space).
    pub fn eigen_workspace() -> EigenWorkspace {
        EigenWorkspace::new(14)
    }

    /// The seven damped modes, ordered by ω (f_d1…f_d7, ζ_1…ζ_7); an overdamped mode is
    /// reported with ζ ≥ 1 and f_d = 0. The eigenvalues stay in `ws`.
    ///
    /// # Panics
    /// If `ws` is not 14×14 (use [`Self::eigen_workspace`]).
    pub fn damped_modes(&self, ws: &mut EigenWorkspace) -> Result<[DampedMode; 7], ModelError> {
        assert_eq!(ws.dim(), 14, "the full car needs a 14×14 eigen workspace");
        let minv = self.mass_matrix().try_inverse().ok_or(ModelError::Numerical("singular mass matrix"))?;
        let (minv_k, minv_c) = (minv * self.stiffness_matrix(), minv * self.damping_matrix());
        ws.set_state_space(|i, j| minv_k[(i, j)], |i, j| minv_c[(i, j)]);
        ws.solve().map_err(|_| ModelError::Numerical("eigensolver did not converge"))?;
        let blank = DampedMode { mu: Complex::new(0.0, 0.0), omega: 0.0, zeta: 0.0, omega_d: 0.0, index: 0 };
        let mut modes = [blank; 7];
        if damped_modes(ws, &mut modes) != 7 {
            return Err(ModelError::Numerical("unexpected spectrum: an odd number of real roots"));
        }
        Ok(modes)
    }
}
