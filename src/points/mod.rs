//! Where a study's points come from. A [`PointSource`] maps a point index to the point's
//! given inputs and walks runs of consecutive points; everything downstream (parts, shards,
//! resume, Slurm, the executor) sees only the index, so a new source (the outer points of an
//! optimisation) needs nothing else. [`Grid`] is the study's source: the product of its
//! factors (a list axis, a zip group, or the sample group of the distribution axes), its
//! points generated from their index and never materialised, so a 10⁹-point study starts at
//! once and memory stays flat; the index enumerates the grid as nested loops over the
//! factors in file order, the last fastest. [`Parts`] cuts the index range into the units
//! that are written, resumed and sharded.

mod parts;
mod spread;

pub use parts::{Part, Parts, Shard};
pub use spread::Spread;

use crate::models::Values;
use crate::study::{AxisValues, Sample, Source, Study};

/// A source of points: point index → given inputs (NaN where not given). Deterministic: the
/// same index gives the same values bit for bit, whatever the thread, part or shard.
pub trait PointSource: Sync {
    /// Number of points.
    fn len(&self) -> u64;

    /// Whether the source has no points.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Writes the given inputs of point `index` into `values`.
    fn fill(&self, index: u64, values: &mut Values);

    /// A walk over consecutive points from `start` (one per chunk of work).
    fn walk(&self, start: u64) -> Box<dyn PointWalk + '_>;
}

/// A walk over consecutive points of a [`PointSource`].
pub trait PointWalk {
    /// The current point's index.
    fn point(&self) -> u64;
    /// The current point's given inputs.
    fn values(&self) -> &Values;
    /// Moves to the next point.
    fn advance(&mut self);
}

impl PointSource for Grid {
    fn len(&self) -> u64 {
        self.total
    }

    fn fill(&self, index: u64, values: &mut Values) {
        Grid::fill(self, index, values);
    }

    fn walk(&self, start: u64) -> Box<dyn PointWalk + '_> {
        Box::new(Cursor::new(self, start))
    }
}

impl PointWalk for Cursor<'_> {
    fn point(&self) -> u64 {
        Cursor::point(self)
    }

    fn values(&self) -> &Values {
        Cursor::values(self)
    }

    fn advance(&mut self) {
        Cursor::advance(self);
    }
}

/// The points of a study: its grid, each point taken `rows` times in a row when an
/// optimisation draws a trade-off curve of `rows` points at each point of the axes (point
/// index = grid index · rows + curve index, as the conventions say).
pub struct StudyPoints {
    grid: Grid,
    rows: u64,
}

impl StudyPoints {
    /// The points of a validated study.
    pub fn new(study: &Study) -> Self {
        Self { grid: Grid::new(study), rows: study.optimize.as_ref().map_or(1, |o| o.rows_per_point()) }
    }
}

impl PointSource for StudyPoints {
    fn len(&self) -> u64 {
        self.grid.len() * self.rows
    }

    fn fill(&self, index: u64, values: &mut Values) {
        self.grid.fill(index / self.rows, values);
    }

    fn walk(&self, start: u64) -> Box<dyn PointWalk + '_> {
        let cursor = Cursor::new(&self.grid, start / self.rows);
        match self.rows {
            1 => Box::new(cursor),
            rows => Box::new(Repeated { cursor, rows, point: start }),
        }
    }
}

/// A walk over a grid whose points are each taken `rows` times.
struct Repeated<'a> {
    cursor: Cursor<'a>,
    rows: u64,
    point: u64,
}

impl PointWalk for Repeated<'_> {
    fn point(&self) -> u64 {
        self.point
    }

    fn values(&self) -> &Values {
        self.cursor.values()
    }

    fn advance(&mut self) {
        self.point += 1;
        if self.point.is_multiple_of(self.rows) {
            self.cursor.advance();
        }
    }
}

/// One factor of a study's points: a dimension of list axes (one axis, or a zip group whose
/// axes advance together), or the sample group of the distribution axes. A study's points
/// are the product of its factors, so a sample group combines with the axes exactly as a
/// zip group does.
#[derive(Clone, Debug)]
enum Factor {
    /// Its length and the (input, values) pairs that advance together.
    Axes { len: u64, members: Vec<(usize, AxisValues)> },
    /// The sample group: row i of it sets every sampled input.
    Sample(Sample),
}

impl Factor {
    fn len(&self) -> u64 {
        match self {
            Factor::Axes { len, .. } => *len,
            Factor::Sample(s) => s.rows(),
        }
    }

    /// Writes the inputs this factor sets at its index `i`.
    fn write(&self, i: u64, values: &mut Values) {
        match self {
            Factor::Axes { members, .. } => {
                for (input, axis) in members {
                    values[*input] = axis.value(i);
                }
            }
            Factor::Sample(s) => {
                for (j, sampled) in s.inputs.iter().enumerate() {
                    values[sampled.input] = s.value(i, j);
                }
            }
        }
    }
}

/// Point index → input values: the product of a study's factors (list axes, zip groups and
/// the sample group), in file order, the last fastest.
#[derive(Clone, Debug)]
pub struct Grid {
    /// Fixed inputs (NaN where not given or swept).
    base: Values,
    dims: Vec<Factor>,
    total: u64,
}

impl Grid {
    /// The grid of a validated study.
    pub fn new(study: &Study) -> Self {
        let mut base = [f64::NAN; crate::models::MAX_INPUTS];
        for (i, source) in study.inputs.iter().enumerate() {
            if let Some(Source::Fixed(v)) = source {
                base[i] = *v;
            }
        }
        let mut dims: Vec<Factor> = study
            .dims
            .iter()
            .map(|members| Factor::Axes {
                len: study.axes[members[0]].values.len(),
                members: members.iter().map(|&a| (study.axes[a].input, study.axes[a].values.clone())).collect(),
            })
            .collect();
        if let Some(sample) = &study.sample {
            dims.insert(sample.place, Factor::Sample(sample.clone()));
        }
        let total = dims.iter().map(Factor::len).product();
        Self { base, dims, total }
    }

    /// Number of points.
    pub fn len(&self) -> u64 {
        self.total
    }

    /// Whether the grid is empty (never, for a validated study).
    pub fn is_empty(&self) -> bool {
        self.total == 0
    }

    /// Writes the inputs of point `index` into `values` (given inputs; NaN elsewhere).
    ///
    /// # Panics
    /// If `index >= self.len()`.
    pub fn fill(&self, index: u64, values: &mut Values) {
        assert!(index < self.total, "point {index} outside a grid of {}", self.total);
        *values = self.base;
        let mut rest = index;
        for dim in self.dims.iter().rev() {
            let i = rest % dim.len();
            rest /= dim.len();
            dim.write(i, values);
        }
    }
}

/// Walks consecutive points of a grid like an odometer, so that the per-point cost is one
/// increment (and a recomputed axis value only where an index changed), not a division per
/// dimension.
#[derive(Clone, Debug)]
pub struct Cursor<'a> {
    grid: &'a Grid,
    index: Vec<u64>,
    values: Values,
    point: u64,
    /// The sample group's walk, when the grid has one.
    sampled: Option<SampleWalk>,
}

/// A cursor's memory of the sample group: the walk at the current sample and that sample's
/// values in A and B, so that the next row of its Saltelli design costs a copy and the next
/// sample a step of the walk ([`crate::numeric::sample::Walker`]).
#[derive(Clone, Debug)]
struct SampleWalk {
    walker: crate::numeric::sample::Walker,
    design: Vec<f64>,
}

impl SampleWalk {
    fn new(sample: &Sample, row: u64) -> Self {
        let walker = sample.walker(sample.row(row).0);
        let mut design = vec![0.0; 2 * sample.inputs.len()];
        sample.design(&walker, &mut design);
        Self { walker, design }
    }

    /// Writes the sampled inputs of row `row` of the group.
    fn write(&mut self, sample: &Sample, row: u64, values: &mut Values) {
        let (i, block) = sample.row(row);
        if i != self.walker.index() {
            self.walker.seek(i);
            sample.design(&self.walker, &mut self.design);
        }
        for (j, s) in sample.inputs.iter().enumerate() {
            values[s.input] = sample.design_value(&self.design, block, j);
        }
    }
}

impl<'a> Cursor<'a> {
    /// A cursor at `point`.
    ///
    /// # Panics
    /// If `point >= grid.len()`.
    pub fn new(grid: &'a Grid, point: u64) -> Self {
        let mut values = [f64::NAN; crate::models::MAX_INPUTS];
        grid.fill(point, &mut values);
        let mut index = vec![0; grid.dims.len()];
        let mut rest = point;
        let mut sampled = None;
        for (d, dim) in grid.dims.iter().enumerate().rev() {
            index[d] = rest % dim.len();
            rest /= dim.len();
            if let Factor::Sample(s) = dim {
                sampled = Some(SampleWalk::new(s, index[d]));
            }
        }
        Self { grid, index, values, point, sampled }
    }

    /// The current point's index.
    pub fn point(&self) -> u64 {
        self.point
    }

    /// The current point's given inputs (NaN where not given).
    pub fn values(&self) -> &Values {
        &self.values
    }

    /// Moves to the next point (the last dimension fastest); a no-op past the end.
    pub fn advance(&mut self) {
        self.point += 1;
        for d in (0..self.grid.dims.len()).rev() {
            let dim = &self.grid.dims[d];
            self.index[d] += 1;
            let wrapped = self.index[d] == dim.len();
            if wrapped {
                self.index[d] = 0;
            }
            match (dim, self.sampled.as_mut()) {
                (Factor::Sample(s), Some(walk)) => walk.write(s, self.index[d], &mut self.values),
                _ => dim.write(self.index[d], &mut self.values),
            }
            if !wrapped {
                return;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn study(axes: &str) -> Study {
        let text = format!(
            "name = \"g\"\nmodel = \"quarter_car\"\n[fixed]\n{}p_k = 8\nc_copt = 1\n[axes]\n{axes}",
            if axes.contains("m_s =") { "" } else { "m_s = 1000.0\n" }
        );
        crate::study::from_text(Path::new("g.toml"), &text).unwrap()
    }

    #[test]
    fn last_axis_fastest_and_zip_groups() {
        let s =
            study("k = [1.0, 2.0]\nmn_ms = [0.1, 0.2, 0.3]\nb = [0.0, 5.0, 9.0]\n[grid]\nzip = [[\"mn_ms\", \"b\"]]\n");
        let g = Grid::new(&s);
        assert_eq!(g.len(), 6);
        let mut v = [f64::NAN; crate::models::MAX_INPUTS];
        let mut seen = Vec::new();
        for i in 0..6 {
            g.fill(i, &mut v);
            seen.push((v[2], v[6], v[4]));
        }
        let expected =
            [(1.0, 0.1, 0.0), (1.0, 0.2, 5.0), (1.0, 0.3, 9.0), (2.0, 0.1, 0.0), (2.0, 0.2, 5.0), (2.0, 0.3, 9.0)];
        for (got, want) in seen.iter().zip(expected) {
            assert!(
                (got.0 - want.0).abs() < 1e-15 && (got.1 - want.1).abs() < 1e-15 && (got.2 - want.2).abs() < 1e-15,
                "{seen:?}"
            );
        }
    }

    #[test]
    fn spaced_axes_hit_their_endpoints() {
        let s = study("k = { logspace = [1e4, 1e5, 7] }\nmn_ms = { linspace = [0.05, 0.2, 4] }\n");
        let g = Grid::new(&s);
        let mut v = [f64::NAN; crate::models::MAX_INPUTS];
        g.fill(g.len() - 1, &mut v);
        assert_eq!(v[2].to_bits(), 1e5f64.to_bits());
        assert_eq!(v[6].to_bits(), 0.2f64.to_bits());
        g.fill(0, &mut v);
        assert_eq!(v[2].to_bits(), 1e4f64.to_bits());
        g.fill(4, &mut v);
        assert!((v[2] / (1e4 * 10f64.powf(1.0 / 6.0)) - 1.0).abs() < 1e-14);
    }

    /// The cursor visits exactly the points `fill` describes, bit for bit.
    #[test]
    fn cursor_agrees_with_fill() {
        let s = study(
            "k = [1.0, 2.0, 3.0]\nmn_ms = { linspace = [0.05, 0.2, 4] }\nb = { logspace = [1.0, 9.0, 3] }\n[grid]\nzip = [[\"k\", \"b\"]]\n",
        );
        let g = Grid::new(&s);
        for start in [0, 3, 7] {
            let mut cursor = Cursor::new(&g, start);
            let mut v = [f64::NAN; crate::models::MAX_INPUTS];
            for p in start..g.len() {
                g.fill(p, &mut v);
                assert_eq!(cursor.point(), p);
                assert!(v.iter().zip(cursor.values()).all(|(a, b)| a.to_bits() == b.to_bits()), "point {p}");
                cursor.advance();
            }
        }
    }

    /// With a sample group (plain, and a Saltelli design, between two list axes), the
    /// cursor's walk gives exactly what `fill` computes afresh, wherever it starts.
    #[test]
    fn cursor_agrees_with_fill_over_samples() {
        for (method, sensitivity) in [("sobol", ""), ("sobol", "[sensitivity]\noutputs = [\"f_u1\"]\n"), ("lhs", "")] {
            let s = study(&format!(
                "b = [0.0, 3.0]\nk = {{ log_uniform = [1e4, 5e4] }}\nm_s = {{ uniform = [300.0, 500.0] }}\nmn_ms = [0.1, 0.2, 0.3]\n[sample]\nmethod = \"{method}\"\nn = 16\nseed = 7\n{sensitivity}"
            ));
            let g = Grid::new(&s);
            let rows = if sensitivity.is_empty() { 16 } else { 64 };
            assert_eq!(g.len(), 2 * rows * 3);
            for start in [0, 5, 3 * rows - 1] {
                let mut cursor = Cursor::new(&g, start);
                let mut v = [f64::NAN; crate::models::MAX_INPUTS];
                for p in start..g.len() {
                    g.fill(p, &mut v);
                    assert!(
                        v.iter().zip(cursor.values()).all(|(a, b)| a.to_bits() == b.to_bits()),
                        "{method} point {p}"
                    );
                    cursor.advance();
                }
            }
        }
    }

    #[test]
    fn billion_point_grid_costs_nothing() {
        let s = study(
            "k = { linspace = [1e4, 1e5, 1000] }\nmn_ms = { linspace = [0.05, 0.2, 1000] }\nb = { linspace = [0.0, 100.0, 1000] }\n",
        );
        let g = Grid::new(&s);
        assert_eq!(g.len(), 1_000_000_000);
        let mut v = [f64::NAN; crate::models::MAX_INPUTS];
        g.fill(999_999_999, &mut v);
        assert_eq!(v[4].to_bits(), 100f64.to_bits());
    }
}
