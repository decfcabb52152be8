//! A sampled study's rows: the model's own evaluation, with the row's place in the sample
//! group written beside it (`sample`, and `block` for the Saltelli design), from the point
//! index alone, so that every part, shard and resume writes the same values.

use super::{FrfRows, MAX_OUTPUTS, PointModel, Status};
use crate::models::Values;
use crate::study::{Sample, Study};

/// A sampled study's model.
pub struct Sampled<'a, M> {
    model: &'a M,
    sample: &'a Sample,
    /// The points after the sample group: its row advances every `stride` points.
    stride: u64,
    /// Output slots of `sample` and `block`.
    slots: [usize; 2],
}

impl<'a, M: PointModel> Sampled<'a, M> {
    /// The rows of `study` (which samples) evaluated by `model`.
    pub fn new(study: &'a Study, model: &'a M) -> Self {
        let sample = study.sample.as_ref().expect("a sampled study");
        let slot = |k| Sample::extra_slot(study.model, k);
        Self { model, sample, stride: study.sample_stride(), slots: [slot(0), slot(1)] }
    }
}

impl<M: PointModel> PointModel for Sampled<'_, M> {
    type Workspace = M::Workspace;

    fn workspace(&self) -> Self::Workspace {
        self.model.workspace()
    }

    fn evaluate(&self, values: &mut Values, ws: &mut Self::Workspace, out: &mut [f64; MAX_OUTPUTS]) -> Status {
        self.model.evaluate(values, ws, out)
    }

    fn evaluate_at(
        &self,
        point: u64,
        values: &mut Values,
        ws: &mut Self::Workspace,
        out: &mut [f64; MAX_OUTPUTS],
    ) -> Status {
        let status = self.model.evaluate_at(point, values, ws, out);
        let (sample, block) = self.sample.row((point / self.stride) % self.sample.rows());
        out[self.slots[0]] = sample as f64;
        out[self.slots[1]] = block as f64;
        status
    }

    fn frf(&self, point: u64, values: &Values, ws: &mut Self::Workspace, rows: &mut FrfRows) {
        self.model.frf(point, values, ws, rows);
    }
}
