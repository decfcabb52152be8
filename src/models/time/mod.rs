//! The time domain: every car driven at constant speed over a road profile and integrated in
//! time, so that nonlinear elements (bilinear and tabulated dampers, bump and rebound stops,
//! tyre lift-off) and single obstacles can be studied (CONVENTIONS.md, "Time-domain
//! simulation").
//!
//! One formulation serves the three cars ([`car`]): a rigid body with up to three
//! coordinates (bounce z_s \[m\], pitch θ \[rad\], roll φ \[rad\]) and one to four wheels, each
//! wheel under a corner at (x, y) of the body (x forward, y left: z_corner = z_s + xθ + yφ).
//! The linear elements are assembled as in the frequency domain (springs, anti-roll bars and
//! inerters, eqs. 10.5–10.8 element by element); the dampers, stops and tyres are forces
//! evaluated per corner. The equations M q̈ = f(q, q̇, t) are integrated by
//! [`crate::numeric::ode::Dopri5`] with its steps landing on every kink of the road and of the
//! forces. The ISO 2631-1 Wk cascade of the seat acceleration is propagated exactly over each
//! accepted step ([`wk`]) and the statistics are taken on the steps' dense output
//! ([`stats`]). Each point is integrated twice (three times when two disagree), at
//! tolerances a decade apart, and a column is `ok` only when the last two agree within its
//! tolerance ([`simulate`]).

pub mod car;
pub mod cars;
pub mod config;
pub(crate) mod point;
#[cfg(test)]
mod reference_tests;
pub(crate) mod resolve;
pub mod simulate;
pub(crate) mod spec;
pub mod stats;
pub mod wk;

pub use car::{Car, Corner, DamperLaw, Stops};
pub use config::{Curve, ProfileSource, TimeConfig};
pub use point::{Body, FullBody, HalfBody, QuarterBody, Time, TimeBody, TimePoints};
pub use simulate::{Outcome, Simulation};
pub use stats::Summary;

/// The history columns of a time-domain model (after `point` and `t`): the road under each
/// wheel, the seat's acceleration plain and Wk-weighted, the angular accelerations, then per
/// wheel the travel, the total tyre load and the damper force.
pub fn history_fields(model: super::ModelKind) -> &'static [crate::table::Field] {
    match model {
        super::ModelKind::HalfCarTime => spec::HALF_HISTORY,
        super::ModelKind::FullCarTime => spec::FULL_HISTORY,
        _ => spec::QUARTER_HISTORY,
    }
}
