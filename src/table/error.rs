//! Why a row's outputs could not be computed.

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
