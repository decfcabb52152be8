//! The road statistics' settings of a study (`[road]` without the road inputs u, B, w and
//! class, which are ordinary inputs of every point): the band, the method and its accuracy.

/// The frequency band of the road statistics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Band {
    /// `[f_lo, f_hi]` Hz.
    Hz(f64, f64),
    /// `"full"`: [0, ∞).
    Full,
}

/// How the RMS integrals are evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Certified (default): exact where the mathematics allows (w = 2 and a rational model:
    /// partial fractions over a band, the Lyapunov equation over the full band),
    /// error-controlled adaptive quadrature elsewhere; every variance within `rtol`.
    Auto,
    /// Exact only; an error where it does not apply.
    Exact,
    /// The fixed log grid of `points` frequencies (for speed studies), with its error
    /// estimated and reported like the others.
    Quadrature,
}

/// `[road]`, validated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Road {
    /// Integration band.
    pub band: Band,
    /// Frequencies of the fixed grid (`method = "quadrature"`).
    pub points: usize,
    /// Evaluation method.
    pub method: Method,
    /// Relative tolerance of every variance (default [`DEFAULT_RTOL`]).
    pub rtol: f64,
}

/// Default `[road] rtol`.
pub const DEFAULT_RTOL: f64 = 1e-8;

/// The tightest `rtol` a study may ask for: a few hundred times the rounding of double
/// precision, which the sums of the integrals cannot beat.
pub const MIN_RTOL: f64 = 1e-13;
