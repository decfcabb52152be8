//! The Sobol' indices of a `[sensitivity]` study, from its complete results: per output,
//! sampled input and point of the other axes, S1 and ST with their bootstrap 95 %
//! half-widths ([`crate::numeric::sensitivity`]), written to `sensitivity/indices.parquet`.
//!
//! Each row's place is known from its point index alone (the sample group is one factor of
//! the product), so the parts are read one at a time, in any order, straight into the
//! per-group arrays the estimators read: point p lies in group (outer, inner) at row
//! (p / `Study::sample_stride`) mod its rows of the Saltelli design.

use super::{bad, read};
use crate::numeric::sensitivity::{Index, indices};
use crate::points::Grid;
use crate::sink::{OutputDir, SinkError};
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

/// Computes the indices of a complete `[sensitivity]` study and writes them; returns them.
pub fn compute(study: &Study, dir: &OutputDir) -> Result<Vec<IndexRow>, SinkError> {
    let Some(sample) = &study.sample else { return Ok(Vec::new()) };
    let Some(spec) = &sample.sensitivity else { return Ok(Vec::new()) };
    let groups = Groups::of(study, sample);
    let d = sample.inputs.len();
    let parts = OutputDir::parts_present(&dir.results());
    let mut rows = Vec::new();
    // one output at a time, so that memory holds one column of the study (8 bytes a row)
    let mut values = vec![f64::NAN; study.grid_points() as usize];
    for &output in &spec.outputs {
        let name = study.model.outputs()[output].name;
        values.fill(f64::NAN);
        let wanted: Vec<String> = vec!["point".into(), "status".into(), name.into()];
        for &j in &parts {
            let path = OutputDir::part_file(&dir.results(), j);
            let df = read(&path, Some(&wanted))?;
            let col = |n: &str| df.column(n).map_err(|e| bad(&path, e));
            let points: Vec<u64> = col("point")?.u64().map_err(|e| bad(&path, e))?.into_no_null_iter().collect();
            let ok = col("status")?.str().map_err(|e| bad(&path, e))?.iter().map(|s| s == Some(crate::table::OK));
            let c = col(name)?.cast(&DataType::Float64).map_err(|e| bad(&path, e))?;
            let c = c.f64().map_err(|e| bad(&path, e))?;
            // a failed row is NaN: its sample is left out
            for ((&p, ok), v) in points.iter().zip(ok).zip(c.iter()) {
                let (g, row) = groups.place(p);
                values[(g * groups.rows + row) as usize] = if ok { v.unwrap_or(f64::NAN) } else { f64::NAN };
            }
        }
        for (g, design) in values.chunks_exact(groups.rows as usize).enumerate() {
            let found = indices(design, d, spec.bootstrap, sample.seed);
            for (input, index) in found.inputs.into_iter().enumerate() {
                rows.push(IndexRow { output, input, group: g as u64, index, samples: found.samples });
            }
        }
    }
    write(study, sample, &groups, &rows, dir)?;
    Ok(rows)
}

/// Writes `sensitivity/indices.parquet`: `output`, `input`, the other axes (as in the
/// results), `S1`, `S1_conf`, `ST`, `ST_conf`, `samples`.
fn write(study: &Study, sample: &Sample, groups: &Groups, rows: &[IndexRow], dir: &OutputDir) -> Result<(), SinkError> {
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
    let mut at = vec![[f64::NAN; crate::table::MAX_INPUTS]; groups.count as usize];
    for (g, values) in at.iter_mut().enumerate() {
        grid.fill(groups.first_point(g as u64), values);
    }
    for axis in &study.axes {
        let column = match study.input_kind(axis.input) {
            Kind::Label(labels) => StringChunked::from_iter_values(
                axis.name.into(),
                rows.iter().map(|r| labels[at[r.group as usize][axis.input] as usize]),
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
    let mut df = DataFrame::new(n, cols).map_err(|e| bad(&path, e))?;
    // a name of this process's own: two shards completing the folder at once each write whole
    let tmp = folder.join(format!(".{INDICES}.{}.tmp", std::process::id()));
    let file = std::fs::File::create(&tmp).map_err(SinkError::io("cannot create", &tmp))?;
    ParquetWriter::new(file).finish(&mut df).map_err(|e| bad(&tmp, e))?;
    std::fs::rename(&tmp, &path).map_err(SinkError::io("cannot rename into place", &path))?;
    Ok(())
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
