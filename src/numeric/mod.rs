//! Small numerical building blocks shared by the models and the road statistics: the
//! state-space eigenproblem (faer), damped-mode extraction, state spaces and their Lyapunov
//! equations, bounded
//! scalar minimisation, polynomial roots, exact band integrals of rational spectra and
//! adaptive Gauss–Kronrod quadrature, frequency responses by modal superposition, space-filling samples of the unit cube
//! (scrambled Sobol', Latin hypercube, random) and variance-based sensitivity estimators. Nothing here knows about vehicles.

pub mod constrained;
pub mod eig;
pub mod integrate;
pub mod lyapunov;
pub mod minimize;
pub mod modal;
pub mod ode;
pub mod poly;
pub mod rational;
pub mod roots;
pub mod sample;
pub mod sensitivity;
pub mod state_space;

pub use eig::{DampedMode, EigenWorkspace};
