//! The Sobol' indices of a `[sensitivity]` study, from its complete results: per output,
//! sampled input and point of the other axes, S1 and ST with their bootstrap 95 %
//! half-widths ([`crate::numeric::sensitivity`]), written to `sensitivity/indices.parquet`.
//!
//! Each row's place is known from its point index alone (the sample group is one factor of
//! the product), so the parts are read one at a time, in any order, straight into the
//! per-group arrays the estimators read: point p lies in group (outer, inner) at row
//! (p / `Study::sample_stride`) mod its rows of the Saltelli design. The groups are taken a
//! batch at a time, [`BATCH_VALUES`] values at most, so that memory does not grow with the
//! study: a study larger than that reads its parts once a batch.

use super::{StepError, bad, read, stop_asked};
use crate::numeric::sensitivity::{Index, indices_until};
use crate::points::Grid;
use crate::sink::{Manifest, OutputDir, SinkError};
use crate::study::{Sample, Study};
use crate::table::Kind;
use polars::prelude::*;

/// The file name of the indices table in `sensitivity/`.
pub const INDICES: &str = "indices.parquet";

/// One row of the indices table.
#[derive(Clone, Debug, PartialEq)]
pub struct IndexRow {
    /// The output (a position in the model's output list).
    pub output: usize,
    /// The sampled input (a position in the sample group's inputs).
    pub input: usize,
    /// The group: the point of the other axes.
    pub group: u64,
    /// The indices.
    pub index: Index,
    /// Samples used (those whose every row is ok).
    pub samples: usize,
}

/// How a study's points fall into groups of the other axes.
struct Groups {
    /// Points of the axes after the sample group.
    stride: u64,
    /// Rows of the sample group.
    rows: u64,
    /// Number of groups.
    count: u64,
}

impl Groups {
    fn of(study: &Study, sample: &Sample) -> Self {
        let rows = sample.rows();
        Self { stride: study.sample_stride(), rows, count: study.grid_points() / rows }
    }

    /// Point p's group and its row in the group's design.
    fn place(&self, p: u64) -> (u64, u64) {
        let outer = p / (self.stride * self.rows);
        ((outer * self.stride) + p % self.stride, (p / self.stride) % self.rows)
    }

    /// The first point of group g.
    fn first_point(&self, g: u64) -> u64 {
        (g / self.stride) * self.stride * self.rows + g % self.stride
    }
}

/// Values of one output held in memory at once (256 MB).
pub const BATCH_VALUES: u64 = 1 << 25;

/// Computes the indices of a complete `[sensitivity]` study from the parts `manifest`
/// records, writes them and records the step as done; returns them.
pub fn compute(study: &Study, dir: &OutputDir, manifest: &Manifest) -> Result<Vec<IndexRow>, StepError> {
    let Some(sample) = &study.sample else { return Ok(Vec::new()) };
    let Some(spec) = &sample.sensitivity else { return Ok(Vec::new()) };
    let step = super::SENSITIVITY;
    let groups = Groups::of(study, sample);
    let d = sample.inputs.len();
    let parts: Vec<u64> = manifest.parts_done.keys().copied().collect();
    let mut rows = Vec::new();
    let per_batch = (BATCH_VALUES / groups.rows).max(1);
    let mut values = Vec::new();
    // one output and one batch of groups at a time
    for &output in &spec.outputs {
        let name = study.model.outputs()[output].name;
        for first in (0..groups.count).step_by(per_batch as usize) {
            let batch = first..(first + per_batch).min(groups.count);
            values.clear();
            values.resize(((batch.end - batch.start) * groups.rows) as usize, f64::NAN);
            for &j in &parts {
                stop_asked(step)?;
                let path = OutputDir::part_file(&dir.results(), j);
                fill(&groups, &batch, &path, name, &mut values).map_err(StepError::sink(step))?;
            }
            for (k, design) in values.chunks_exact(groups.rows as usize).enumerate() {
                stop_asked(step)?;
                let stop = || crate::eval::stop::requested().is_some();
                let Some(found) = indices_until(design, d, spec.bootstrap, sample.seed, &stop) else {
                    return stop_asked(step).map(|()| Vec::new());
                };
                let group = batch.start + k as u64;
                for (input, index) in found.inputs.into_iter().enumerate() {
                    rows.push(IndexRow { output, input, group, index, samples: found.samples });
                }
            }
        }
    }
    let file = write(study, sample, &groups, &rows, dir).map_err(StepError::sink(step))?;
    Manifest::update(dir, |m| {
        if let Some(s) = m.steps.get_mut(step) {
            s.done = true;
            s.file = Some(file);
        }
        Ok(())
    })
    .map_err(StepError::sink(step))?;
    Ok(rows)
}

/// Places the values of output `name` of one part that fall in the groups of `batch`.
fn fill(
    groups: &Groups,
    batch: &std::ops::Range<u64>,
    path: &std::path::Path,
    name: &str,
    values: &mut [f64],
) -> Result<(), SinkError> {
    let wanted: Vec<String> = vec!["point".into(), "status".into(), name.into()];
    let df = read(path, Some(&wanted))?;
    let col = |n: &str| df.column(n).map_err(|e| bad(path, e));
    let points: Vec<u64> = col("point")?.u64().map_err(|e| bad(path, e))?.into_no_null_iter().collect();
    let ok = col("status")?.str().map_err(|e| bad(path, e))?.iter().map(|s| s == Some(crate::table::OK));
    let c = col(name)?.cast(&DataType::Float64).map_err(|e| bad(path, e))?;
    let c = c.f64().map_err(|e| bad(path, e))?;
    // a failed row is NaN: its sample is left out
    for ((&p, ok), v) in points.iter().zip(ok).zip(c.iter()) {
        let (g, row) = groups.place(p);
        if batch.contains(&g) {
            values[((g - batch.start) * groups.rows + row) as usize] =
                if ok { v.unwrap_or(f64::NAN) } else { f64::NAN };
        }
    }
    Ok(())
}

/// The indices written by the sensitivity step, read back from `sensitivity/indices.parquet`
/// (in the order [`compute`] returns them).
pub fn read_indices(study: &Study, dir: &OutputDir) -> Result<Vec<IndexRow>, SinkError> {
    let Some(sample) = &study.sample else { return Ok(Vec::new()) };
    let path = dir.sensitivity().join(INDICES);
    let df = read(&path, None)?;
    let col = |n: &str| df.column(n).map_err(|e| bad(&path, e));
    let text = |n: &str| -> Result<Vec<String>, SinkError> {
        Ok(col(n)?.str().map_err(|e| bad(&path, e))?.iter().map(|s| s.unwrap_or("").to_string()).collect())
    };
    let num = |n: &str| -> Result<Vec<f64>, SinkError> {
        let c = col(n)?.cast(&DataType::Float64).map_err(|e| bad(&path, e))?;
        Ok(c.f64().map_err(|e| bad(&path, e))?.iter().map(|v| v.unwrap_or(f64::NAN)).collect())
    };
    let (outputs, inputs) = (text("output")?, text("input")?);
    let (s1, s1c, st, stc, samples) = (num("S1")?, num("S1_conf")?, num("ST")?, num("ST_conf")?, num("samples")?);
    let d = sample.inputs.len().max(1);
    let groups = Groups::of(study, sample).count.max(1);
    let mut rows = Vec::with_capacity(outputs.len());
    for i in 0..outputs.len() {
        let output = study.model.outputs().iter().position(|o| o.name == outputs[i]);
        let input = sample.inputs.iter().position(|s| s.name == inputs[i]);
        let (Some(output), Some(input)) = (output, input) else { continue };
        let index = Index { s1: s1[i], s1_conf: s1c[i], st: st[i], st_conf: stc[i] };
        let group = ((i / d) as u64) % groups;
        rows.push(IndexRow { output, input, group, index, samples: samples[i] as usize });
    }
    Ok(rows)
}

/// Writes `sensitivity/indices.parquet`: `output`, `input`, the other axes (as in the
/// results), `S1`, `S1_conf`, `ST`, `ST_conf`, `samples`.
fn write(
    study: &Study,
    sample: &Sample,
    groups: &Groups,
    rows: &[IndexRow],
    dir: &OutputDir,
) -> Result<crate::sink::FileRecord, SinkError> {
    let folder = dir.sensitivity();
    std::fs::create_dir_all(&folder).map_err(SinkError::io("cannot create", &folder))?;
    let path = folder.join(INDICES);
    let n = rows.len();
    let text = |name: &str, f: &dyn Fn(&IndexRow) -> &'static str| {
        StringChunked::from_iter_values(name.into(), rows.iter().map(f)).into_column()
    };
    let num = |name: &str, f: &dyn Fn(&IndexRow) -> f64| {
        Float64Chunked::from_vec(name.into(), rows.iter().map(f).collect()).into_series().into_column()
    };
    let mut cols = vec![
        text("output", &|r| study.model.outputs()[r.output].name),
        text("input", &|r| sample.inputs[r.input].name),
    ];
    // the other axes' values at each group, read from the group's first point
    let grid = Grid::new(study);
    let mut at = vec![[f64::NAN; crate::models::MAX_INPUTS]; groups.count as usize];
    for (g, values) in at.iter_mut().enumerate() {
        grid.fill(groups.first_point(g as u64), values);
    }
    for axis in &study.axes {
        let column = match study.input_kind(axis.input) {
            Kind::Label(labels) => StringChunked::from_iter_values(
                axis.name.into(),
                rows.iter().map(|r| &labels[at[r.group as usize][axis.input] as usize]),
            )
            .into_column(),
            _ => num(axis.name, &|r| at[r.group as usize][axis.input]),
        };
        cols.push(column);
    }
    cols.extend([
        num("S1", &|r| r.index.s1),
        num("S1_conf", &|r| r.index.s1_conf),
        num("ST", &|r| r.index.st),
        num("ST_conf", &|r| r.index.st_conf),
    ]);
    cols.push(UInt32Chunked::from_vec("samples".into(), rows.iter().map(|r| r.samples as u32).collect()).into_column());
    let writing = |e: PolarsError| SinkError::Parquet { action: "writing", path: path.clone(), message: e.to_string() };
    let mut df = DataFrame::new(n, cols).map_err(writing)?;
    // a name of this process's own, removed on failure
    let tmp = dir.temporary("sensitivity-indices");
    let written = write_file(&mut df, &tmp).and_then(|()| crate::sink::verify::record_of(&tmp, n as u64));
    let record = written
        .and_then(|r| {
            std::fs::rename(&tmp, &path).map(|()| r).map_err(SinkError::io("cannot rename into place", &path))
        })
        .inspect_err(|_| {
            let _ = std::fs::remove_file(&tmp);
        })?;
    Ok(record)
}

/// Writes a table to `path`, synced.
fn write_file(df: &mut DataFrame, path: &std::path::Path) -> Result<(), SinkError> {
    let mut file = std::fs::File::create(path).map_err(SinkError::io("cannot create", path))?;
    ParquetWriter::new(&mut file).finish(df).map_err(|e| SinkError::Parquet {
        action: "writing",
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    file.sync_all().map_err(SinkError::io("cannot sync", path))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Groups and rows partition the points: every point has one (group, row), and the
    /// first point of a group is its row 0.
    #[test]
    fn points_fall_into_groups() {
        let groups = Groups { stride: 3, rows: 5, count: 2 * 3 };
        let mut seen = std::collections::BTreeSet::new();
        for p in 0..2 * 5 * 3 {
            let (g, row) = groups.place(p);
            assert!(g < groups.count && row < groups.rows);
            assert!(seen.insert((g, row)), "point {p}");
            if row == 0 {
                assert_eq!(groups.first_point(g), p);
            }
        }
    }
}
