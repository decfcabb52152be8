//! Evaluation: a study's points are resolved, handed to their model and turned into rows,
//! chunk by chunk, in parallel. [`PointModel`] is the per-model adapter (argmin's
//! `CostFunction` shape: `Sync`, one call per point, a reusable workspace, no allocation),
//! [`executor`] the one place that touches rayon, and [`Chunk`] the block of rows that
//! flows to a sink.

pub mod executor;
mod frf;
mod half_car;
mod layout;
mod pitch_plane;
mod quarter_car;

pub use executor::{Executor, Job, Progress, RunError};
pub use frf::FrfGrid;
pub use layout::{Field, Layout};

use crate::params::Values;
use crate::study::Study;
use std::borrow::Cow;

/// Largest number of output columns of any model.
pub const MAX_OUTPUTS: usize = 40;

/// Outcome of one point: `Ok` or a short reason for the `status` column.
pub type Status = Result<(), Cow<'static, str>>;

/// The status text written for a good point.
pub const OK: &str = "ok";

/// Rows of the frequency-response table for the points of a chunk.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrfRows {
    /// Point index of each row.
    pub points: Vec<u64>,
    /// Frequency of each row [Hz].
    pub f: Vec<f64>,
    /// One vector per frequency-response column.
    pub columns: Vec<Vec<f64>>,
}

/// A block of consecutive points of one part, evaluated.
#[derive(Clone, Debug, PartialEq)]
pub struct Chunk {
    /// The part the points belong to.
    pub part: u64,
    /// Whether this is the part's last chunk.
    pub last_in_part: bool,
    /// Point indices.
    pub points: Vec<u64>,
    /// Status of each point.
    pub status: Vec<Cow<'static, str>>,
    /// One vector per column of the layout after `point` and `status`: every input, then the
    /// requested outputs (labels and booleans encoded as numbers, see [`Layout`]).
    pub columns: Vec<Vec<f64>>,
    /// Frequency-response rows, when the study asks for them.
    pub frf: Option<FrfRows>,
}

/// A model as the engine sees it: one call per point.
pub trait PointModel: Sync {
    /// Per-thread scratch storage, allocated once per worker.
    type Workspace: Send;

    /// A fresh workspace.
    fn workspace(&self) -> Self::Workspace;

    /// Evaluates one point: `values` holds the given inputs and receives the resolved ones;
    /// `out` (indexed like the model's output list, NaN-filled) receives the outputs. Outputs
    /// that cannot be computed stay NaN and the status says why.
    fn evaluate(&self, values: &mut Values, ws: &mut Self::Workspace, out: &mut [f64; MAX_OUTPUTS]) -> Status;

    /// Appends the frequency-response rows of a resolved point (one per frequency).
    fn frf(&self, _point: u64, _values: &Values, _ws: &mut Self::Workspace, _rows: &mut FrfRows) {}
}

/// The status of a point whose road statistics came back infinite (an undamped resonance in
/// the band) or with an error estimate above the study's `rtol`.
pub(crate) fn note_accuracy(status: &mut Status, error: f64, infinite: bool, rtol: f64) {
    if status.is_err() {
        return;
    }
    if infinite {
        *status = Err(Cow::Borrowed("an undamped resonance inside the band makes the variance infinite"));
    } else if error.is_nan() || error > 0.5 * rtol {
        *status = Err(Cow::Borrowed("uncertified: the estimated rms error is above [road] rtol"));
    }
}

/// Runs `f` with the study's model adapter.
pub fn with_model<R>(study: &Study, f: impl ModelVisitor<Output = R>) -> R {
    match study.model {
        crate::schema::ModelKind::QuarterCar => f.visit(&quarter_car::QuarterCarPoints::new(study)),
        crate::schema::ModelKind::PitchPlane => f.visit(&pitch_plane::PitchPlanePoints::new(study)),
        crate::schema::ModelKind::HalfCar => f.visit(&half_car::HalfCarPoints::new(study)),
    }
}

/// Checks that a resolved point describes a valid car (the model's own validation).
pub fn check_car(study: &Study, values: &Values) -> Result<(), crate::models::ModelError> {
    match study.model {
        crate::schema::ModelKind::QuarterCar => quarter_car::check(study, values),
        crate::schema::ModelKind::PitchPlane => pitch_plane::car(values).map(|_| ()),
        crate::schema::ModelKind::HalfCar => half_car::car(values).map(|_| ()),
    }
}

/// A generic operation over whichever [`PointModel`] a study names.
pub trait ModelVisitor {
    /// Result of the operation.
    type Output;
    /// Runs on the model.
    fn visit<M: PointModel>(self, model: &M) -> Self::Output;
}
