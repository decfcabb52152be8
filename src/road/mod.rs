//! Random road excitation and the statistics of the ride (section 10.5): the road PSD
//! S_g(s) = B s^−w (10.50) seen at speed u as S_h(f) = B u^(w−1) f^−w (10.47, 10.51), the
//! response PSDs |H(2πf)|² S_h (10.48, 10.49), and their integrals, the variances of body
//! acceleration (plain and ISO 2631-1 Wk-weighted), tyre load and travel.
//!
//! Every variance comes from one service, [`certified`], with an error estimate: exact where
//! the mathematics allows (w = 2: partial fractions over a band, the covariance of a state
//! space over the full band), error-controlled adaptive quadrature elsewhere, and the fixed
//! grid of [`quadrature`] on request. Each model plugs its responses in through
//! [`certified::Spectrum`], in its own folder of [`crate::models`]. The road's inputs
//! (u, B, w, an ISO class) and their resolution are in [`inputs`], its configuration
//! (`[road]`) in [`Road`].

pub mod certified;
pub mod coherence;
mod config;
pub mod inputs;
pub mod iso2631;
pub mod profile;
pub mod quadrature;

pub use certified::{Poles, Request, RoadWorkspace, Spectrum, Variances};
pub use config::{Band, DEFAULT_RTOL, MIN_RTOL, Method, Road};
pub use inputs::{ISO_N0, ROAD_CLASSES, iso_class_roughness};

use crate::table::ModelError;
use quadrature::FrequencyGrid;

/// One-sided time-frequency PSD of the road profile at speed u, S_h(f) = B u^(w−1) f^−w
/// (10.51) [m²/Hz].
pub fn road_psd(b: f64, w: f64, u: f64, f: f64) -> f64 {
    RoadPoint { b, w, u }.psd_scale() * f.powf(-w)
}

/// Whether the waviness makes the road velocity white (w = 2), the case with an exact
/// value.
pub fn is_white_velocity(w: f64) -> bool {
    (w - 2.0).abs() < 1e-12
}

/// The road of one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoadPoint {
    /// Roughness B of S_g = B s^−w.
    pub b: f64,
    /// Waviness w.
    pub w: f64,
    /// Speed u [m/s].
    pub u: f64,
}

impl RoadPoint {
    /// B u^(w−1), the factor of the time-frequency PSD S_h(f) = B u^(w−1) f^−w (10.51).
    pub fn psd_scale(&self) -> f64 {
        // the common w = 2 without a power
        if is_white_velocity(self.w) { self.b * self.u } else { self.b * self.u.powf(self.w - 1.0) }
    }
}

/// What an optimal damper minimises.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// RMS body acceleration.
    BodyAcc,
    /// Wk-weighted RMS body acceleration.
    BodyAccWk,
    /// RMS tyre load.
    TyreLoad,
}

/// The fixed grid's weights of one value of w, computed once per study.
#[derive(Clone, Debug)]
pub struct WeightsOfW {
    w: f64,
    /// q_i f_i^−w Ω_i⁴ on every node (the quarter-car kernel's weights).
    pub kernel: Vec<f64>,
    /// The same for the coarse rule, on the even nodes only.
    pub kernel_coarse: Vec<f64>,
    /// f_i^−w, for the integrands sampled directly.
    pub f_w: Vec<f64>,
}

/// Everything about the road statistics that one study shares between its points.
#[derive(Clone, Debug)]
pub struct RoadSetup {
    pub(crate) band: Band,
    pub(crate) method: Method,
    pub(crate) rtol: f64,
    /// The fixed grid, with `method = "quadrature"` only.
    pub(crate) grid: Option<FrequencyGrid>,
    pub(crate) weights: Vec<WeightsOfW>,
    /// The Wk weighting prepared for the band's partial fractions.
    pub(crate) wk_filter: crate::numeric::rational::Filter,
    /// The isotropic coherence tabulated for each w of the study (two-track models only,
    /// [`Self::with_coherence_tables`]).
    pub(crate) isotropic: Vec<coherence::IsotropicTable>,
}

impl RoadSetup {
    /// The setup of a study's `[road]`, for the values `w_values` that w takes in it.
    pub fn new(road: &Road, w_values: &[f64]) -> Self {
        let grid = (road.method == Method::Quadrature).then(|| match road.band {
            Band::Hz(lo, hi) => FrequencyGrid::new(lo, hi, road.points, false),
            Band::Full => FrequencyGrid::new(0.0, 0.0, road.points.max(1024), true),
        });
        let mut weights: Vec<WeightsOfW> = Vec::new();
        if let Some(grid) = &grid {
            for &w in w_values {
                if !weights.iter().any(|e| e.w.to_bits() == w.to_bits()) {
                    let f_w: Vec<f64> = grid.f.iter().map(|f| f.powf(-w)).collect();
                    let (kernel, kernel_coarse) = grid.road_weights(w);
                    weights.push(WeightsOfW { w, kernel, kernel_coarse, f_w });
                }
            }
        }
        let omega_band = match road.band {
            Band::Hz(lo, hi) => (std::f64::consts::TAU * lo, std::f64::consts::TAU * hi),
            Band::Full => (0.0, f64::INFINITY),
        };
        let wk_filter = certified::wk_filter(omega_band);
        Self { band: road.band, method: road.method, rtol: road.rtol, grid, weights, wk_filter, isotropic: Vec::new() }
    }

    /// The setup with the isotropic coherence tabulated once for each w > 0 of `w_values`
    /// (what a two-track model evaluates at every frequency of every point).
    pub fn with_coherence_tables(mut self, w_values: &[f64]) -> Self {
        for &w in w_values {
            let nu = 0.5 * w;
            if w > 0.0 && w.is_finite() && !self.isotropic.iter().any(|t| t.order().to_bits() == nu.to_bits()) {
                self.isotropic.extend(coherence::IsotropicTable::new(nu));
            }
        }
        self
    }

    /// The band.
    pub fn band(&self) -> Band {
        self.band
    }

    /// The method.
    pub fn method(&self) -> Method {
        self.method
    }

    /// The relative tolerance of every variance.
    pub fn rtol(&self) -> f64 {
        self.rtol
    }

    pub(crate) fn entry(&self, w: f64) -> Result<&WeightsOfW, ModelError> {
        self.weights
            .iter()
            .find(|e| e.w.to_bits() == w.to_bits())
            .ok_or(ModelError::Undefined("internal: no road weights for this w"))
    }

    /// f_i^−w at the fixed grid's nodes.
    pub(crate) fn f_w(&self, w: f64) -> Result<&[f64], ModelError> {
        self.entry(w).map(|e| e.f_w.as_slice())
    }
}
