//! Small numerical building blocks shared by the models and the road statistics: the
//! state-space eigenproblem (faer), damped-mode extraction, Lyapunov equations, bounded
//! scalar minimisation and polynomial helpers. Nothing here knows about vehicles.

pub mod eig;
pub mod lyapunov;
pub mod minimize;
pub mod poly;

pub use eig::{DampedMode, EigenWorkspace};
