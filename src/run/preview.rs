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
    /// The status of the first point (point 0, always evaluated).
    pub first: Option<String>,
    /// The plausibility notes ([`crate::study::plausible`]) on the points resolved and the
    /// rows evaluated.
    pub notes: Vec<String>,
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

    /// Whether every point evaluated failed ([`holds_a_result`] of none).
    pub fn all_fail(&self) -> bool {
        self.evaluated > 0 && !self.counts.keys().any(|s| holds_a_result(s))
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

/// Whether a row of this status holds a result: `ok`, or an optimisation's `infeasible` (the
/// least violating design) or `not converged` (the best design found). Any other status is
/// a failed point, and a study none of whose points holds a result is an error.
pub fn holds_a_result(status: &str) -> bool {
    use crate::eval::optimize::{INFEASIBLE, NOT_CONVERGED};
    status == crate::table::OK || status.starts_with(INFEASIBLE) || status.starts_with(NOT_CONVERGED)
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
    preview(study, threads, preview_points(study))
}

/// The preview with `evaluated` of its points evaluated (at most [`preview_points`]; point
/// 0 first; none: the notes on the inputs only), and [`preview_points`] resolved for the
/// notes on the inputs.
pub fn preview(study: &Study, threads: usize, evaluated: u64) -> Result<StatusPreview, RunError> {
    let grid = StudyPoints::new(study);
    let resolved = Spread::new(&grid, preview_points(study));
    let sample = Spread::new(&grid, evaluated.min(preview_points(study)));
    let evaluated = crate::points::PointSource::len(&sample);
    let stats = match evaluated {
        0 => Stats::default(),
        _ => eval::with_model(study, Preview { study, sample: &sample, threads })?,
    };
    let mut notes = crate::study::plausible::input_notes(study, resolved_points(study, &resolved).iter());
    let edges: Vec<(&str, u64, u64, u64)> =
        stats.watched.iter().filter(|w| w.edge).map(|w| (w.name, w.at_lo, w.at_hi, w.ok)).collect();
    let ranges: Vec<(&str, f64, f64)> = stats.watched.iter().map(|w| (w.name, w.min, w.max)).collect();
    notes.extend(crate::study::plausible::output_notes(study, &edges, &ranges));
    Ok(StatusPreview {
        evaluated,
        points: study.points(),
        counts: stats.counts,
        first: stats.first.map(|f| f.1),
        notes,
    })
}

/// The points of `sample` that resolve, the design inputs of an optimisation at the centre
/// of their box.
fn resolved_points(study: &Study, sample: &Spread) -> Vec<crate::models::Values> {
    let centre = study.first_point();
    let n = crate::points::PointSource::len(sample);
    (0..n)
        .filter_map(|p| {
            let mut v = [f64::NAN; crate::models::MAX_INPUTS];
            crate::points::PointSource::fill(sample, p, &mut v);
            for vary in study.optimize.iter().flat_map(|o| &o.vary) {
                v[vary.input] = centre[vary.input];
            }
            study.model.resolve(&mut v).ok().map(|_| v)
        })
        .collect()
}

struct Preview<'a> {
    study: &'a Study,
    sample: &'a Spread<'a>,
    threads: usize,
}

impl ModelVisitor for Preview<'_> {
    type Output = Result<Stats, RunError>;

    fn visit<M: PointModel>(self, model: &M) -> Self::Output {
        let mut schema = self.study.table();
        schema.frf = None;
        let n = crate::points::PointSource::len(self.sample);
        let parts = [Part { index: 0, start: 0, end: n }];
        let chunk = if self.study.time.is_some() { 1 } else { 1024 };
        let executor = Executor::new(self.threads, chunk, false)?;
        let mut stats = Gather { stats: Stats::watching(self.study, &schema) };
        let job = Job { points: self.sample, schema: &schema, parts: &parts };
        executor.run(model, job, &mut stats, &Progress::default(), || {})?;
        Ok(stats.stats)
    }
}

/// What a preview keeps of its rows: the status counts, the first point's status, and a few
/// statistics of the columns the notes look at.
#[derive(Clone, Debug, Default)]
struct Stats {
    counts: BTreeMap<String, u64>,
    /// The least point evaluated and its status.
    first: Option<(u64, String)>,
    watched: Vec<Watched>,
}

/// A column the notes look at: a peak frequency (`edge`: how often it sits on an edge of
/// the peak band) or a heatmap's column (its range).
#[derive(Clone, Copy, Debug)]
struct Watched {
    name: &'static str,
    /// Its place in a chunk's columns.
    at: usize,
    edge: bool,
    band: (f64, f64),
    ok: u64,
    at_lo: u64,
    at_hi: u64,
    min: f64,
    max: f64,
}

impl Stats {
    fn watching(study: &Study, schema: &crate::table::TableSchema) -> Stats {
        let watched = schema
            .fields
            .iter()
            .enumerate()
            .filter_map(|(at, field)| {
                let name = field.name;
                let edge = name.starts_with("f_peak_");
                let heatmap = study.output.heatmaps.iter().any(|h| h.column == name && !h.levels.is_empty());
                (edge || heatmap).then_some(Watched {
                    name,
                    at,
                    edge,
                    band: study.output.peak_band,
                    ok: 0,
                    at_lo: 0,
                    at_hi: 0,
                    min: f64::INFINITY,
                    max: f64::NEG_INFINITY,
                })
            })
            .collect();
        Stats { watched, ..Stats::default() }
    }

    fn merge(&mut self, other: Stats) {
        for (s, n) in other.counts {
            *self.counts.entry(s).or_default() += n;
        }
        if let Some(f) = other.first
            && self.first.as_ref().is_none_or(|mine| f.0 < mine.0)
        {
            self.first = Some(f);
        }
        for (w, o) in self.watched.iter_mut().zip(other.watched) {
            (w.ok, w.at_lo, w.at_hi) = (w.ok + o.ok, w.at_lo + o.at_lo, w.at_hi + o.at_hi);
            (w.min, w.max) = (w.min.min(o.min), w.max.max(o.max));
        }
    }
}

/// A sink that keeps the [`Stats`].
struct Gather {
    stats: Stats,
}

#[derive(Clone)]
struct Encode(Stats);

impl ChunkEncoder for Encode {
    type Encoded = Stats;

    fn encode(&self, chunk: Chunk) -> Result<Self::Encoded, SinkError> {
        let mut stats = self.0.clone();
        for (row, s) in chunk.status.iter().enumerate() {
            *stats.counts.entry(s.to_string()).or_default() += 1;
            if s != crate::table::OK {
                continue;
            }
            for w in &mut stats.watched {
                let Some(&v) = chunk.columns.get(w.at).and_then(|c| c.get(row)) else { continue };
                if !v.is_finite() {
                    continue;
                }
                let near = |edge: f64| (v - edge).abs() <= 1e-6 * edge.abs();
                w.ok += 1;
                w.at_lo += u64::from(w.edge && near(w.band.0));
                w.at_hi += u64::from(w.edge && near(w.band.1));
                (w.min, w.max) = (w.min.min(v), w.max.max(v));
            }
        }
        if let Some(row) = (0..chunk.points.len()).min_by_key(|&r| chunk.points[r]) {
            stats.first = Some((chunk.points[row], chunk.status[row].to_string()));
        }
        Ok(stats)
    }
}

impl Sink for Gather {
    type Encoder = Encode;

    fn encoder(&self) -> Encode {
        let fresh =
            |w: &Watched| Watched { ok: 0, at_lo: 0, at_hi: 0, min: f64::INFINITY, max: f64::NEG_INFINITY, ..*w };
        Encode(Stats { counts: BTreeMap::new(), first: None, watched: self.stats.watched.iter().map(fresh).collect() })
    }

    fn write(&mut self, chunk: Stats) -> Result<(), SinkError> {
        self.stats.merge(chunk);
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
