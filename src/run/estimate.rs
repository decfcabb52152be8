//! An estimate of a run's time and disk space from a sample of its points, shown before a
//! very large study starts.

use crate::eval::{self, Job, ModelVisitor, PointModel, Progress};
use crate::points::{Part, StudyPoints};
use crate::sink::{EncodedChunk, Sink, SinkError, TableEncoder};
use crate::study::Study;
use std::time::Instant;

/// Points evaluated for the estimate.
const SAMPLE: u64 = 4096;

/// Estimated cost of a whole study.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// Wall time on this machine \[s\].
    pub seconds: f64,
    /// Parquet size \[bytes\], from the encoded sample.
    pub bytes: f64,
}

/// Encodes like the Parquet sink and counts the bytes, writing nothing.
struct Measure {
    encoder: TableEncoder,
    bytes: usize,
}

impl Sink for Measure {
    type Encoder = TableEncoder;

    fn encoder(&self) -> TableEncoder {
        self.encoder.clone()
    }

    fn write(&mut self, chunk: EncodedChunk) -> Result<(), SinkError> {
        self.bytes += chunk.bytes();
        Ok(())
    }
}

struct Sample<'a> {
    study: &'a Study,
    threads: usize,
}

impl ModelVisitor for Sample<'_> {
    /// Seconds and bytes per point.
    type Output = Result<(f64, f64), eval::RunError>;

    fn visit<M: PointModel>(self, model: &M) -> Self::Output {
        let schema = self.study.table();
        let n = SAMPLE.min(self.study.points());
        let executor = eval::Executor::new(self.threads, n.div_ceil(4).max(1), false)?;
        let mut sink = Measure { encoder: TableEncoder::new(&schema)?, bytes: 0 };
        let start = Instant::now();
        let parts = [Part { index: 0, start: 0, end: n }];
        let job = Job { points: &StudyPoints::new(self.study), schema: &schema, parts: &parts };
        executor.run(model, job, &mut sink, &Progress::default(), || {})?;
        Ok((start.elapsed().as_secs_f64() / n as f64, sink.bytes as f64 / n as f64))
    }
}

/// Estimates the run of a whole study with `threads` workers, from its first points.
pub fn estimate(study: &Study, threads: usize) -> Result<Estimate, eval::RunError> {
    let (seconds, bytes) = eval::with_model(study, Sample { study, threads })?;
    let points = study.points() as f64;
    Ok(Estimate { seconds: seconds * points, bytes: bytes * points })
}
