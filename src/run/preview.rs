//! What a study will give before it runs (`ridestudy check`): the statuses of its points,
//! on every point of a small study or on a sample spread over a large one, evaluated by the
//! same executor and model adapter as the run, so that an over-determined, degenerate or
//! undamped point is counted exactly as the run will write it.

use super::max_part_points;
use crate::eval::{self, Chunk, Executor, Job, ModelVisitor, PointModel, Progress, RunError};
use crate::points::{Part, Spread, StudyPoints};
use crate::sink::{ChunkEncoder, Sink, SinkError};
use crate::study::Study;
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// Statuses of (a sample of) a study's points.
#[derive(Clone, Debug, PartialEq)]
pub struct StatusPreview {
    /// Points evaluated.
    pub evaluated: u64,
    /// Points in the study.
    pub points: u64,
    /// Points per status (`ok` or a reason).
    pub counts: BTreeMap<String, u64>,
}

impl StatusPreview {
    /// Whether every point of the study was evaluated (the counts are exact).
    pub fn whole(&self) -> bool {
        self.evaluated == self.points
    }

    /// Points whose status is not `ok`.
    pub fn failing(&self) -> u64 {
        self.counts.iter().filter(|(s, _)| s.as_str() != crate::table::OK).map(|(_, n)| n).sum()
    }

    /// The lines `check` prints.
    pub fn render(&self) -> String {
        let mut out = String::new();
        if self.whole() {
            let _ = writeln!(out, "statuses of all {} points, evaluated as the run will:", self.points);
        } else {
            let _ = writeln!(
                out,
                "statuses of {} of the {} points, spread over the study (the run counts them all):",
                self.evaluated, self.points
            );
        }
        let width = self.counts.values().map(|n| n.to_string().len()).max().unwrap_or(1);
        let mut rows: Vec<(&String, &u64)> = self.counts.iter().collect();
        rows.sort_by(|a, b| b.1.cmp(a.1).then(a.0.cmp(b.0)));
        for (status, &n) in rows {
            let share = if self.whole() {
                String::new()
            } else {
                let f = n as f64 / self.evaluated as f64;
                format!("  ({:.3} %, about {:.0} points)", 100.0 * f, f * self.points as f64)
            };
            let _ = writeln!(out, "  {n:>width$}  {status}{share}");
        }
        out
    }
}

/// Points a preview evaluates: about a sixty-fourth of a part's work (a fraction of a second
/// on one core), at least 256 and at most 16 384; 16 of a time-domain study.
pub fn preview_points(study: &Study) -> u64 {
    if study.time.is_some() {
        // a time-domain point integrates seconds of driving, twice
        return TIME_PREVIEW.min(study.points());
    }
    (max_part_points(study) / 64).clamp(256, 16_384).min(study.points())
}

/// Points a time-domain study's preview evaluates.
const TIME_PREVIEW: u64 = 16;

/// Evaluates [`preview_points`] points of `study` spread over it (all of a small study) on
/// `threads` workers (0: one per core), and counts their statuses.
pub fn preview_statuses(study: &Study, threads: usize) -> Result<StatusPreview, RunError> {
    let grid = StudyPoints::new(study);
    let sample = Spread::new(&grid, preview_points(study));
    let evaluated = crate::points::PointSource::len(&sample);
    let counts = eval::with_model(study, Preview { study, sample: &sample, threads })?;
    Ok(StatusPreview { evaluated, points: study.points(), counts })
}

struct Preview<'a> {
    study: &'a Study,
    sample: &'a Spread<'a>,
    threads: usize,
}

impl ModelVisitor for Preview<'_> {
    type Output = Result<BTreeMap<String, u64>, RunError>;

    fn visit<M: PointModel>(self, model: &M) -> Self::Output {
        let mut schema = self.study.table();
        schema.frf = None;
        let n = crate::points::PointSource::len(self.sample);
        let parts = [Part { index: 0, start: 0, end: n }];
        let chunk = if self.study.time.is_some() { 1 } else { 1024 };
        let executor = Executor::new(self.threads, chunk, false)?;
        let mut counts = Counts(BTreeMap::new());
        let job = Job { points: self.sample, schema: &schema, parts: &parts };
        executor.run(model, job, &mut counts, &Progress::default(), || {})?;
        Ok(counts.0)
    }
}

/// A sink that keeps only the status counts.
struct Counts(BTreeMap<String, u64>);

#[derive(Clone)]
struct CountStatuses;

impl ChunkEncoder for CountStatuses {
    type Encoded = BTreeMap<String, u64>;

    fn encode(&self, chunk: Chunk) -> Result<Self::Encoded, SinkError> {
        let mut counts = BTreeMap::new();
        for s in chunk.status {
            *counts.entry(s.into_owned()).or_default() += 1;
        }
        Ok(counts)
    }
}

impl Sink for Counts {
    type Encoder = CountStatuses;

    fn encoder(&self) -> CountStatuses {
        CountStatuses
    }

    fn write(&mut self, chunk: BTreeMap<String, u64>) -> Result<(), SinkError> {
        for (s, n) in chunk {
            *self.0.entry(s).or_default() += n;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn study(text: &str) -> Study {
        crate::study::from_text(std::path::Path::new("p.toml"), text).unwrap()
    }

    #[test]
    fn a_small_study_is_counted_whole() {
        // the 3 x 3 grid passes once through eta = rho = 1, where every point is a node
        let s = study(
            "name = \"p\"\nmodel = \"pitch_plane\"\ndescription = \"d\"\n[fixed]\nm_s = 1000.0\nl = 2.6\nchi = 0.5\nk2 = 28000.0\nbeta = 0.09\n[axes]\neta = [0.5, 1.0, 1.5]\nrho = [0.5, 1.0, 1.5]\n",
        );
        let p = preview_statuses(&s, 1).unwrap();
        assert!(p.whole());
        assert_eq!(p.counts.get("ok"), Some(&8), "{:?}", p.counts);
        assert_eq!(p.failing(), 1);
        let degenerate = p.counts.keys().find(|k| k.starts_with("degenerate: eta = rho = 1"));
        assert!(degenerate.is_some(), "{:?}", p.counts);
        assert!(p.render().starts_with("statuses of all 9 points"), "{}", p.render());
    }

    #[test]
    fn a_large_study_is_sampled_and_scaled() {
        // m_n given three ways: where mn_ms disagrees with m_n / m_s the point is over-determined
        let s = study(
            "name = \"q\"\nmodel = \"quarter_car\"\ndescription = \"d\"\n[fixed]\nm_s = 400.0\nm_n = 40.0\np_k = 8.0\nc_copt = 1.0\n[axes]\nmn_ms = [0.05, 0.1, 0.2, 0.4]\nk = { linspace = [10000.0, 50000.0, 100000] }\n",
        );
        let p = preview_statuses(&s, 2).unwrap();
        assert!(!p.whole() && p.evaluated == preview_points(&s) && p.points == 400_000);
        let ok = p.counts.get("ok").copied().unwrap_or(0);
        // a quarter of the points (mn_ms = 0.1) agree; the sample is spread over every axis
        let share = ok as f64 / p.evaluated as f64;
        assert!((share - 0.25).abs() < 0.01, "{share} of {:?}", p.counts);
        assert_eq!(p.failing() + ok, p.evaluated);
        assert!(p.counts.keys().any(|k| k.starts_with("over-determined")), "{:?}", p.counts);
        assert!(p.render().contains("about 300000 points"), "{}", p.render());
    }
}
