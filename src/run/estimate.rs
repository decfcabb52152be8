//! An estimate of a run's time and disk space from a sample of its points, shown before a
//! very large study starts.

use crate::eval::{self, Chunk, Job, Layout, ModelVisitor, PointModel, Progress};
use crate::grid::{Grid, Part};
use crate::sink::{Sink, SinkError};
use crate::study::Study;
use std::time::Instant;

/// Points evaluated for the estimate.
const SAMPLE: u64 = 4096;

/// Estimated cost of a whole study.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// Wall time on this machine [s].
    pub seconds: f64,
    /// Parquet size [bytes] (about 0.6 of the raw 8 bytes per cell, after compression).
    pub bytes: f64,
}

struct Discard;

impl Sink for Discard {
    fn write(&mut self, _: Chunk) -> Result<(), SinkError> {
        Ok(())
    }
}

struct Sample<'a> {
    study: &'a Study,
    threads: usize,
}

impl ModelVisitor for Sample<'_> {
    type Output = Result<f64, eval::RunError>;

    fn visit<M: PointModel>(self, model: &M) -> Self::Output {
        let layout = Layout::new(self.study);
        let n = SAMPLE.min(self.study.points());
        let executor = eval::Executor::new(self.threads, n.div_ceil(4).max(1), false)?;
        let start = Instant::now();
        executor.run(
            model,
            Job { grid: &Grid::new(self.study), layout: &layout, parts: &[Part { index: 0, start: 0, end: n }] },
            &mut Discard,
            &Progress::default(),
            || {},
        )?;
        Ok(start.elapsed().as_secs_f64() / n as f64)
    }
}

/// Estimates the run of a whole study with `threads` workers.
pub fn estimate(study: &Study, threads: usize) -> Result<Estimate, eval::RunError> {
    let per_point = eval::with_model(study, Sample { study, threads })?;
    let cells = (Layout::new(study).fields.len() + 2) as f64;
    let points = study.points() as f64;
    Ok(Estimate { seconds: per_point * points, bytes: points * cells * 8.0 * 0.6 })
}
