//! The chapter's ride models, each in its own file with its equations and units:
//! [`quarter_car`] (sections 10.2–10.3, with inerter), [`pitch_plane`] (bounce and pitch on
//! rigid tyres, sections 10.6–10.9) and [`half_car`] (the 4-DOF model of eqs. 10.5–10.8).
//! Models map parameters to outputs; they know nothing of grids, threads or files.

pub mod half_car;
pub mod network;
pub mod pitch_plane;
pub mod quarter_car;

/// The ratios of a two-axle car (sections 10.6.5 and 10.7), shared by the pitch plane and the
/// half car.
pub trait TwoAxle {
    /// (m_s [kg], J_y [kg m²], a1 [m], a2 [m]).
    fn body(&self) -> (f64, f64, f64, f64);
    /// (k1, k2) [N/m].
    fn axle_stiffness(&self) -> (f64, f64);

    /// Wheelbase l = a1 + a2 [m].
    fn l(&self) -> f64 {
        let (_, _, a1, a2) = self.body();
        a1 + a2
    }

    /// Dynamic index ρ = J_y/(m_s a1 a2) (10.80) [-].
    fn rho(&self) -> f64 {
        let (m_s, j_y, a1, a2) = self.body();
        j_y / (m_s * a1 * a2)
    }

    /// Stiffness ratio η = k1 a1/(k2 a2) (10.81) [-].
    fn eta(&self) -> f64 {
        let ((_, _, a1, a2), (k1, k2)) = (self.body(), self.axle_stiffness());
        k1 * a1 / (k2 * a2)
    }

    /// χ = a2/l (10.97) [-].
    fn chi(&self) -> f64 {
        let (_, _, _, a2) = self.body();
        a2 / self.l()
    }
}

/// Why a model refused its parameters or could not produce an output.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// A parameter is out of its physical range.
    #[error("parameter `{name}` = {value} is invalid: {requirement}")]
    InvalidParameter {
        /// Parameter name as in the study file (`m_s`, `k`, …).
        name: &'static str,
        /// The offending value.
        value: f64,
        /// What would be valid, e.g. "must be finite and > 0".
        requirement: &'static str,
    },
    /// The parameters are valid but the quantity asked for does not exist for them.
    #[error("{0}")]
    Undefined(&'static str),
    /// A numerical method failed (eigensolver, Lyapunov).
    #[error("numerical failure: {0}")]
    Numerical(&'static str),
}

impl ModelError {
    /// A short reason for the `status` column.
    pub fn status(&self) -> String {
        match self {
            ModelError::InvalidParameter { name, requirement, .. } => format!("invalid {name}: {requirement}"),
            ModelError::Undefined(why) => (*why).to_string(),
            ModelError::Numerical(why) => format!("numerical: {why}"),
        }
    }
}

/// Requires a finite, strictly positive value (masses, stiffnesses, lengths).
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ModelError::InvalidParameter { name, value, requirement: "must be finite and > 0" })
    }
}

/// Requires a finite value ≥ 0 (inertances, interconnection springs).
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ModelError::InvalidParameter { name, value, requirement: "must be finite and >= 0" })
    }
}

/// Requires a damping coefficient ≥ 0, allowing +∞ (the stuck damper of section 10.2.2.2).
pub(crate) fn damping(name: &'static str, value: f64) -> Result<f64, ModelError> {
    if value >= 0.0 && !value.is_nan() {
        Ok(value)
    } else {
        Err(ModelError::InvalidParameter { name, value, requirement: "must be >= 0 (inf means a stuck damper)" })
    }
}
