//! What needs every row of a study: the steps, computed by the run that completes the
//! dataset and by `ridestudy analyze DIR` (after a sharded or Slurm run), each recorded in
//! the manifest as due or done, so that a step cut short (a kill, a full disk, a signal) is
//! finished by the next run and reported by `status` until then:
//! - the Sobol' indices of a `[sensitivity]` study ([`sensitivity`]);
//! - the `pareto` column (`[output] pareto`, here). Two passes over the parts, one part in
//!   memory at a time: the first builds each group's front of the two columns (minimising
//!   both), the second rewrites each part with its rows flagged, through the same sink as the
//!   run (a temporary file renamed into place), so that the files keep their schema and
//!   metadata. The manifest hears of each new file before it replaces the old one and accepts
//!   either until the step is done, so that a crash anywhere leaves every part whole and
//!   verifiable.
//!
//! Both passes read only the parts the manifest records, and stop at a signal between parts.

pub mod sensitivity;

use super::table_meta;
use crate::sink::{ChunkEncoder, Manifest, OutputDir, ParquetSink, Sink, SinkError, StepRecord};
use crate::study::{ParetoColumn, Study};
use crate::table::{Chunk, Kind, TableSchema};
use polars::prelude::*;
use std::borrow::Cow;
use std::collections::BTreeMap;

/// The non-dominated points of `points` (minimising both coordinates), sorted by x with y
/// strictly decreasing: the staircase of a front. Points with a NaN are left out.
pub fn front(points: impl IntoIterator<Item = (f64, f64)>) -> Vec<(f64, f64)> {
    let mut sorted: Vec<(f64, f64)> = points.into_iter().filter(|p| !p.0.is_nan() && !p.1.is_nan()).collect();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut out: Vec<(f64, f64)> = Vec::new();
    for p in sorted {
        if out.last().is_none_or(|last| p.1 < last.1) {
            out.push(p);
        }
    }
    out
}

/// Whether `p` is dominated by a point of the staircase `front` (another point no worse in
/// both coordinates and better in one); a point of the front itself is not.
pub fn dominated(front: &[(f64, f64)], p: (f64, f64)) -> bool {
    if p.0.is_nan() || p.1.is_nan() {
        return true;
    }
    // the last front point with x ≤ p.x has the least y among those
    let k = front.partition_point(|q| q.0 <= p.0);
    k > 0 && {
        let q = front[k - 1];
        q.1 < p.1 || (q.1 <= p.1 && q.0 < p.0)
    }
}

/// The step that fills in the `pareto` column.
pub const PARETO: &str = "pareto";
/// The step that computes the Sobol' indices.
pub const SENSITIVITY: &str = "sensitivity";

/// Why a step did not finish.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StepError {
    /// Reading the parts or writing the step's files failed.
    #[error("the {step} step failed: {source}")]
    Sink {
        /// The step.
        step: &'static str,
        /// The cause.
        source: SinkError,
    },
    /// A signal stopped it between two parts.
    #[error("the {step} step was interrupted by {}", super::signal_name(*signal))]
    Interrupted {
        /// The step.
        step: &'static str,
        /// The signal.
        signal: i32,
    },
}

impl StepError {
    fn sink(step: &'static str) -> impl Fn(SinkError) -> StepError {
        move |source| StepError::Sink { step, source }
    }
}

/// An error when a stop was asked for.
fn stop_asked(step: &'static str) -> Result<(), StepError> {
    match crate::eval::stop::requested() {
        Some(signal) => Err(StepError::Interrupted { step, signal }),
        None => Ok(()),
    }
}

/// The steps a study needs, with what each is asked to compute (the settings the study hash
/// leaves out).
pub fn steps_of(study: &Study) -> Vec<(&'static str, String)> {
    let mut steps = Vec::new();
    if let Some(p) = &study.output.pareto {
        let names: Vec<&str> = p.columns.iter().map(|&c| study.model.outputs()[c].name).collect();
        let by: Vec<&str> = p.by.iter().map(|&i| study.model.inputs()[i].name).collect();
        steps.push((PARETO, format!("columns {names:?} by {by:?}")));
    }
    if let Some(spec) = study.sample.as_ref().and_then(|s| s.sensitivity.as_ref()) {
        let names: Vec<&str> = spec.outputs.iter().map(|&c| study.model.outputs()[c].name).collect();
        steps.push((SENSITIVITY, format!("outputs {names:?}, bootstrap {}", spec.bootstrap)));
    }
    steps
}

/// Brings the manifest's steps in line with the study's: a step it needs is added as due, or
/// made due when asked to compute something else; a step it no longer needs is dropped.
pub fn plan_steps(study: &Study, manifest: &mut Manifest) {
    let wanted = steps_of(study);
    manifest.steps.retain(|name, _| wanted.iter().any(|(n, _)| n == name));
    for (name, spec) in wanted {
        let step = manifest.steps.entry(name.to_string()).or_default();
        if step.spec != spec {
            *step = StepRecord { done: false, spec, file: None };
        }
    }
}

/// What the steps computed.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StepsDone {
    /// The rows on a front, when the pareto step ran.
    pub pareto: Option<u64>,
    /// The Sobol' indices, when the sensitivity step ran.
    pub indices: Option<Vec<sensitivity::IndexRow>>,
}

/// Runs the steps of a complete dataset: those due, or all of them (`analyze`). The steps
/// take the folder's step lock, so that two shards completing the folder at once do not
/// rewrite the same parts together.
pub fn run_steps(study: &Study, dir: &OutputDir, all: bool) -> Result<StepsDone, StepError> {
    let lock_path = dir.private().join("lock-steps");
    let lock = std::fs::File::create(&lock_path)
        .and_then(|f| f.lock().map(|()| f))
        .map_err(|e| StepError::Sink { step: "steps'", source: SinkError::io("cannot lock", &lock_path)(e) })?;
    let mut done = StepsDone::default();
    let manifest = Manifest::read(dir).map_err(StepError::sink(PARETO))?.unwrap_or_default();
    let due = |name: &str| manifest.steps.get(name).is_some_and(|s| all || !s.done);
    if due(PARETO) {
        done.pareto = Some(pareto_column(study, dir, &manifest)?);
    }
    if due(SENSITIVITY) {
        done.indices = Some(sensitivity::compute(study, dir, &manifest)?);
    }
    drop(lock);
    Ok(done)
}

/// Fills in the `pareto` column of a complete study folder; returns the rows on a front.
fn pareto_column(study: &Study, dir: &OutputDir, manifest: &Manifest) -> Result<u64, StepError> {
    let Some(spec) = &study.output.pareto else { return Ok(0) };
    let schema = study.table();
    let sink_error = StepError::sink(PARETO);
    let parts: Vec<u64> = manifest.parts_done.keys().copied().collect();
    // pass 1: each group's front, merged part by part
    let mut fronts: BTreeMap<Vec<u64>, Vec<(f64, f64)>> = BTreeMap::new();
    let mut wanted: Vec<String> = vec!["status".into()];
    wanted.extend(spec.columns.iter().map(|&c| study.model.outputs()[c].name.to_string()));
    wanted.extend(spec.by.iter().map(|&i| study.model.inputs()[i].name.to_string()));
    for &j in &parts {
        stop_asked(PARETO)?;
        let path = OutputDir::part_file(&dir.results(), j);
        let rows = read(&path, Some(&wanted)).and_then(|df| Rows::of(study, spec, &df, &path)).map_err(&sink_error)?;
        let mut local: BTreeMap<Vec<u64>, Vec<(f64, f64)>> = BTreeMap::new();
        for i in (0..rows.xy.len()).filter(|&i| rows.ok[i]) {
            local.entry(rows.group(i)).or_default().push(rows.xy[i]);
        }
        for (g, pts) in local {
            let merged = fronts.remove(&g).unwrap_or_default().into_iter().chain(pts);
            fronts.insert(g, front(merged));
        }
    }
    // pass 2: flag each part's rows and write it back in place; the manifest records the new
    // file (keeping the old one as acceptable) before the rename
    let meta = table_meta(study);
    let folder = dir.clone();
    let on_part = Box::new(move |j: u64, new: crate::sink::PartRecord| {
        Manifest::update(&folder, |m| {
            if let Some(record) = m.parts_done.get_mut(&j) {
                record.previous = record.file.take();
                record.file = new.file;
            }
            Ok(())
        })
        .map(|_| ())
    });
    let writing = TableSchema { frf: None, ..schema.clone() };
    let mut sink = ParquetSink::new(dir.clone(), writing, meta, on_part).map_err(&sink_error)?.rewriting();
    let encoder = sink.encoder();
    let mut on_front = 0;
    let mut flag_part = |j: u64, sink: &mut ParquetSink| -> Result<(), SinkError> {
        let path = OutputDir::part_file(&dir.results(), j);
        let df = read(&path, None)?;
        let rows = Rows::of(study, spec, &df, &path)?;
        let mut chunk = chunk_of(&schema, &df, &path, j)?;
        let flags = chunk.columns.last_mut().expect("the pareto column");
        for (i, flag) in flags.iter_mut().enumerate() {
            let on = rows.ok[i] && fronts.get(&rows.group(i)).is_some_and(|f| !dominated(f, rows.xy[i]));
            on_front += u64::from(on);
            *flag = if on { 1.0 } else { 0.0 };
        }
        sink.write(encoder.encode(chunk)?)
    };
    for &j in &parts {
        let flagged = stop_asked(PARETO).and_then(|()| flag_part(j, &mut sink).map_err(&sink_error));
        if let Err(e) = flagged {
            sink.abandon();
            return Err(e);
        }
    }
    Manifest::update(dir, |m| {
        for record in m.parts_done.values_mut() {
            record.previous = None;
        }
        if let Some(step) = m.steps.get_mut(PARETO) {
            step.done = true;
        }
        Ok(())
    })
    .map_err(&sink_error)?;
    Ok(on_front)
}

/// The two columns, the group keys and the ok flags of one part.
struct Rows {
    xy: Vec<(f64, f64)>,
    keys: Vec<Vec<f64>>,
    ok: Vec<bool>,
}

impl Rows {
    /// The rows of a part's table `df` (read from `path`, which errors name).
    fn of(study: &Study, spec: &ParetoColumn, df: &DataFrame, path: &std::path::Path) -> Result<Rows, SinkError> {
        let name = |i: usize| study.model.inputs()[i].name;
        let outputs = spec.columns.map(|c| study.model.outputs()[c].name);
        let num = |n: &str| -> Result<Vec<f64>, SinkError> {
            let col = df.column(n).map_err(|e| bad(path, e))?;
            let col = col.cast(&DataType::Float64).map_err(|e| bad(path, e))?;
            Ok(col.f64().map_err(|e| bad(path, e))?.iter().map(|v| v.unwrap_or(f64::NAN)).collect())
        };
        let (x, y) = (num(outputs[0])?, num(outputs[1])?);
        let mut keys = vec![Vec::new(); x.len()];
        for &i in &spec.by {
            // a label axis (the road class, a layout) is compared by its text
            let values: Vec<f64> = match study.input_kind(i) {
                Kind::Label(_) => {
                    let col = df.column(name(i)).map_err(|e| bad(path, e))?;
                    let text = col.str().map_err(|e| bad(path, e))?;
                    text.iter().map(|t| crate::study::fnv1a(t.unwrap_or("").as_bytes()) as f64).collect()
                }
                _ => num(name(i))?,
            };
            for (k, v) in keys.iter_mut().zip(values) {
                k.push(v);
            }
        }
        let status = df.column("status").map_err(|e| bad(path, e))?;
        let ok = status.str().map_err(|e| bad(path, e))?.iter().map(|s| s == Some(crate::table::OK)).collect();
        Ok(Rows { xy: x.into_iter().zip(y).collect(), keys, ok })
    }

    fn group(&self, i: usize) -> Vec<u64> {
        self.keys[i].iter().map(|v| v.to_bits()).collect()
    }
}

pub(crate) fn bad(path: &std::path::Path, e: PolarsError) -> SinkError {
    crate::sink::read_error(path, e)
}

pub(crate) fn read(path: &std::path::Path, columns: Option<&[String]>) -> Result<DataFrame, SinkError> {
    let file = std::fs::File::open(path).map_err(SinkError::io("cannot open", path))?;
    let reader = ParquetReader::new(file);
    let reader = match columns {
        Some(c) => reader.with_columns(Some(c.to_vec())),
        None => reader,
    };
    reader.finish().map_err(|e| bad(path, e))
}

/// A whole part's table as the chunk that wrote it (values as the engine holds them: labels
/// as their index, booleans as 1/0, nulls as NaN).
fn chunk_of(schema: &TableSchema, df: &DataFrame, path: &std::path::Path, part: u64) -> Result<Chunk, SinkError> {
    let col = |n: &str| df.column(n).map_err(|e| bad(path, e));
    let points: Vec<u64> = col("point")?.u64().map_err(|e| bad(path, e))?.iter().map(|p| p.unwrap_or(0)).collect();
    let status: Vec<Cow<'static, str>> = col("status")?
        .str()
        .map_err(|e| bad(path, e))?
        .iter()
        .map(|s| Cow::Owned(s.unwrap_or("").to_string()))
        .collect();
    let mut columns = Vec::with_capacity(schema.fields.len());
    for field in &schema.fields {
        let c = col(field.name)?;
        let values: Vec<f64> = match &field.kind {
            Kind::Label(labels) => c
                .str()
                .map_err(|e| bad(path, e))?
                .iter()
                .map(|t| t.and_then(|t| labels.position(t)).map_or(f64::NAN, |i| i as f64))
                .collect(),
            Kind::Bool => c
                .bool()
                .map_err(|e| bad(path, e))?
                .iter()
                .map(|b| b.map_or(f64::NAN, |b| f64::from(u8::from(b))))
                .collect(),
            _ => {
                let c = c.cast(&DataType::Float64).map_err(|e| bad(path, e))?;
                c.f64().map_err(|e| bad(path, e))?.iter().map(|v| v.unwrap_or(f64::NAN)).collect()
            }
        };
        columns.push(values);
    }
    Ok(Chunk { part, last_in_part: true, points, status, columns, frf: None })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_front_keeps_exactly_the_non_dominated_points() {
        let pts = [(1.0, 5.0), (2.0, 3.0), (2.5, 4.0), (3.0, 1.0), (4.0, 1.0), (0.5, 9.0), (f64::NAN, 0.0), (2.0, 3.0)];
        let f = front(pts);
        assert_eq!(f, vec![(0.5, 9.0), (1.0, 5.0), (2.0, 3.0), (3.0, 1.0)]);
        for p in &pts[..6] {
            let brute = pts[..6].iter().any(|q| q.0 <= p.0 && q.1 <= p.1 && q != p);
            assert_eq!(dominated(&f, *p), brute, "{p:?}");
        }
        // a tie in one coordinate: (4, 1) is dominated by (3, 1), (2, 3) twice is not
        assert!(dominated(&f, (4.0, 1.0)) && !dominated(&f, (2.0, 3.0)) && dominated(&f, (f64::NAN, 0.0)));
        // beaten by the first point of the front only, and beaten by none
        assert!(dominated(&f, (0.6, 9.5)) && !dominated(&f, (0.4, 9.5)) && !dominated(&f, (5.0, 0.5)));
    }
}
