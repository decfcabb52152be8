//! Evaluation: a study's points are handed to their model's [`PointModel`] and turned into
//! rows, chunk by chunk, in parallel. [`executor`] is the one place that touches rayon; the
//! rows flow to a sink as [`Chunk`]s of the study's [`TableSchema`].

pub mod executor;
pub mod stop;

pub use executor::{Executor, Job, Progress, RunError};

pub use crate::models::{ModelVisitor, PointModel};
pub use crate::table::{Chunk, FrfRows, MAX_OUTPUTS, OK, Status, TableSchema};

use crate::study::Study;

/// Runs `f` with the study's model adapter.
pub fn with_model<R>(study: &Study, f: impl ModelVisitor<Output = R>) -> R {
    study.model.visit(&study.model_config(), f)
}
