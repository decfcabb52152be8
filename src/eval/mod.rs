//! Evaluation: a study's points are handed to their model's [`PointModel`] and turned into
//! rows, chunk by chunk, in parallel. [`executor`] is the one place that touches rayon; the
//! rows flow to a sink as [`Chunk`]s of the study's [`TableSchema`].

pub mod executor;
pub mod optimize;
pub mod sampled;
pub mod stop;

pub use executor::{Executor, Job, Progress, RunError};

pub use crate::models::{ModelVisitor, PointModel};
pub use crate::table::{Chunk, FrfRows, MAX_OUTPUTS, OK, Status, TableSchema};

use crate::study::Study;

/// Runs `f` with the study's model adapter: the model's own; for an `[optimize]` study, the
/// optimisation over it ([`optimize::Optimizing`]); for a sampled study, the model with the
/// row's place in the sample written beside it ([`sampled::Sampled`]).
pub fn with_model<R>(study: &Study, f: impl ModelVisitor<Output = R>) -> R {
    let config = study.model_config();
    match &study.optimize {
        None if study.sample.is_some() => study.model.visit(&config, Sample { study, f }),
        None => study.model.visit(&config, f),
        Some(spec) => {
            // the search computes the objective and the constrained columns, nothing else
            let columns = spec.searched_outputs(study.model);
            let search = crate::models::ModelConfig { columns: &columns, frf: None, ..study.model_config() };
            study.model.visit_pair(&search, &config, Optimize { study, f })
        }
    }
}

/// [`with_model`]'s visitor for a sampled study.
struct Sample<'a, F> {
    study: &'a Study,
    f: F,
}

impl<R, F: ModelVisitor<Output = R>> ModelVisitor for Sample<'_, F> {
    type Output = R;

    fn visit<M: PointModel>(self, model: &M) -> R {
        self.f.visit(&sampled::Sampled::new(self.study, model))
    }
}

/// [`with_model`]'s visitor for an optimisation study.
struct Optimize<'a, F> {
    study: &'a Study,
    f: F,
}

impl<R, F: ModelVisitor<Output = R>> crate::models::PairVisitor for Optimize<'_, F> {
    type Output = R;

    fn visit<M: PointModel>(self, search: &M, full: &M) -> R {
        let spec = self.study.optimize.as_ref().expect("an optimisation study");
        self.f.visit(&optimize::Optimizing::new(spec, self.study.model, search, full))
    }
}
