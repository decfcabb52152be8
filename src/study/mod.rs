//! A study: the declarative description of a design study, read from TOML in two stages
//! (ripgrep's low/high arguments): [`raw`] mirrors the file with unknown keys rejected, and
//! `validate` turns it into a [`Study`] whose every name, value and combination has been
//! checked. Everything downstream takes only [`Study`]. Every error names the key, the line
//! and what would be valid.

pub(crate) mod echo;
pub mod expr;
pub mod keys;
pub mod optimize;
pub mod plausible;
mod plots;
pub mod raw;
pub mod sample;
mod validate;

use crate::models::{ModelConfig, ModelKind};

use crate::models::{MAX_INPUTS, Values};
use crate::table::{Bounded, Field, Kind, Labels, SecondTable, TableSchema, Written};
use std::path::{Path, PathBuf};
use std::sync::Arc;

pub use crate::road::{Band, Method, Road};
pub use optimize::{Optimize, Pareto, Vary};
pub use plots::{Best, HeatmapSpec, LineAxes, LineSpec, PlotKind};
pub use sample::{Distribution, Sample, Sampled, Sensitivity};
pub use validate::{from_text, is_valid_name};

/// Why a study file was refused.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StudyError {
    /// The file could not be read.
    #[error("cannot read study file {path}: {cause}")]
    Io {
        /// The study file.
        path: PathBuf,
        /// The cause.
        cause: std::io::Error,
    },
    /// The TOML does not parse, or an entry does not have the shape of a study (unknown key,
    /// wrong type, missing key); the message names the line and column.
    #[error("{path}: {message}")]
    Syntax {
        /// The study file.
        path: PathBuf,
        /// 1-based line of the mistake (0 when not located), for the file order.
        line: usize,
        /// toml's message, with the line and a snippet.
        message: String,
    },
    /// A key or value is not valid.
    #[error("{path}:{line}: `{key}`: {problem}\n  hint: {hint}")]
    Invalid {
        /// The study file.
        path: PathBuf,
        /// 1-based line of the key (0 when not located).
        line: usize,
        /// The key, with its table (`axes.eta`, `road.band`, …).
        key: String,
        /// What is wrong.
        problem: String,
        /// What would be valid.
        hint: String,
    },
    /// Several errors of one file, in file order (each an [`StudyError::Invalid`] or a
    /// [`StudyError::Syntax`]).
    #[error("{} errors, in file order:\n{}", .0.len(), .0.iter().map(|e| format!("error: {e}")).collect::<Vec<_>>().join("\n"))]
    Many(Vec<StudyError>),
}

/// Where an input's value comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Source {
    /// A constant (`[fixed]` or a scalar in `[road]`).
    Fixed(f64),
    /// An axis, by its position in [`Study::axes`].
    Axis(usize),
    /// A distribution axis, by its position in the sample group's inputs.
    Sampled(usize),
}

/// The values an axis takes.
#[derive(Clone, Debug, PartialEq)]
pub enum AxisValues {
    /// An explicit list (a single value is a one-point list).
    List(Vec<f64>),
    /// n values from a to b inclusive, evenly spaced.
    Linspace {
        /// First value.
        a: f64,
        /// Last value.
        b: f64,
        /// Count (≥ 1).
        n: u64,
    },
    /// n values from a to b inclusive, evenly spaced in log (numpy's `geomspace`).
    Logspace {
        /// First value (> 0).
        a: f64,
        /// Last value (> 0).
        b: f64,
        /// Count (≥ 1).
        n: u64,
    },
}

impl AxisValues {
    /// Number of values.
    pub fn len(&self) -> u64 {
        match self {
            AxisValues::List(v) => v.len() as u64,
            AxisValues::Linspace { n, .. } | AxisValues::Logspace { n, .. } => *n,
        }
    }

    /// Whether the axis is empty (never, once validated).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Value i (endpoints exact, as numpy's `linspace` and `geomspace`).
    pub fn value(&self, i: u64) -> f64 {
        match *self {
            AxisValues::List(ref v) => v[i as usize],
            AxisValues::Linspace { a, b, n } => match i {
                0 => a,
                _ if i + 1 == n => b,
                _ => a + (b - a) * (i as f64 / (n - 1) as f64),
            },
            AxisValues::Logspace { a, b, n } => match i {
                0 => a,
                _ if i + 1 == n => b,
                _ => (a.ln() + (b.ln() - a.ln()) * (i as f64 / (n - 1) as f64)).exp(),
            },
        }
    }
}

/// One swept input.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// The input's position in the model's input list.
    pub input: usize,
    /// Its name.
    pub name: &'static str,
    /// Its values.
    pub values: AxisValues,
}

/// `[output]`, validated.
#[derive(Clone, Debug, PartialEq)]
pub struct Output {
    /// Requested output columns, as positions in the model's output list, in schema order.
    pub columns: Vec<usize>,
    /// Plots to draw.
    pub plots: Vec<PlotKind>,
    /// Heatmaps of chosen columns (the table entries of `plots`).
    pub heatmaps: Vec<HeatmapSpec>,
    /// Line plots of chosen columns (`{ line = "column", x, by, panels }` among `plots`).
    pub line_plots: Vec<LineSpec>,
    /// The outputs of the scatter matrix (`{ scatter = [...] }`; empty: the default ones),
    /// as positions in the model's output list.
    pub scatter: Vec<usize>,
    /// The columns of the `lines` plot (`{ lines = [...] }`; empty: the model's headline
    /// columns), as positions in the model's output list.
    pub lines: Vec<usize>,
    /// The column the terminal summary sorts by (ascending: the best rows first), if any.
    pub summary_sort: Option<String>,
    /// The bounds of the `feasible` column (`[output] feasible`).
    pub feasible: Vec<expr::Constraint>,
    /// The `pareto` column (`[output] pareto`).
    pub pareto: Option<ParetoColumn>,
    /// The grid study whose designs the trade-off plot draws behind its curves
    /// (`[output] cloud`, a folder beside this study's).
    pub cloud: Option<String>,
    /// Frequency-response table: band \[Hz\] and number of log-spaced frequencies.
    pub frf: Option<(f64, f64, usize)>,
    /// Band of the peak search \[Hz\].
    pub peak_band: (f64, f64),
    /// Columns of the terminal summary.
    pub summary: Vec<String>,
    /// Published values per summary column, one per point.
    pub reference: Vec<(String, Vec<f64>)>,
}

/// `[output] pareto`: a boolean column, true where an ok row is not dominated within its
/// group (the rows that share the values of the `by` axes), minimising both columns.
#[derive(Clone, Debug, PartialEq)]
pub struct ParetoColumn {
    /// The two output columns, as positions in the model's output list.
    pub columns: [usize; 2],
    /// The axes that make the groups, as positions in the model's input list.
    pub by: Vec<usize>,
}

/// A validated study.
#[derive(Clone, Debug, PartialEq)]
pub struct Study {
    /// The study file.
    pub path: PathBuf,
    /// Its text, stored in the Parquet metadata.
    pub text: String,
    /// Output folder name.
    pub name: String,
    /// The model.
    pub model: ModelKind,
    /// One-line description.
    pub description: String,
    /// Skipped by folder runs.
    pub manual: bool,
    /// Source of every given input, indexed like `model.inputs()` (`None`: not given).
    pub inputs: Vec<Option<Source>>,
    /// The axes, in file order.
    pub axes: Vec<Axis>,
    /// Dimensions of the grid: each a list of axes advancing together (zip groups), in
    /// nesting order, the last fastest.
    pub dims: Vec<Vec<usize>>,
    /// Random road, when given.
    pub road: Option<Road>,
    /// Outputs.
    pub output: Output,
    /// A design optimisation per point of the axes, instead of a grid of designs.
    pub optimize: Option<Optimize>,
    /// The sample group of the distribution axes (`[sample]`, `[sensitivity]`).
    pub sample: Option<Sample>,
    /// The texts of the model's own label input ([`crate::models::LabelInput`]: the quarter
    /// car's suspension layouts) the study gives, in order of appearance: the input's values
    /// index this list. Empty when the study gives none (the model's plain form).
    pub labels: Arc<[String]>,
    /// The time domain's settings, road and damper curves (a study with `[time]`).
    pub time: Option<std::sync::Arc<crate::models::time::TimeConfig>>,
    /// The names of the entries of the study's table that the model's named label inputs
    /// name ([`crate::models::NamedInput`]: the `[dampers]` curves), in file order: the
    /// inputs' values index this list.
    pub named: Arc<[String]>,
    /// What `check` and `run` say before they start: values that are allowed but may not be
    /// what the study means.
    pub notes: Vec<String>,
}

impl Study {
    /// Reads and validates a study file.
    pub fn load(path: &Path) -> Result<Study, StudyError> {
        let text = std::fs::read_to_string(path).map_err(|cause| StudyError::Io { path: path.to_path_buf(), cause })?;
        from_text(path, &text)
    }

    /// Number of points: of the grid, times the rows of each optimisation's trade-off
    /// curve in an optimisation study. The validator refuses a study whose count does not
    /// fit in a u64, so the products here never saturate.
    pub fn points(&self) -> u64 {
        self.grid_points().saturating_mul(self.optimize.as_ref().map_or(1, Optimize::rows_per_point))
    }

    /// Number of points of the axes and the sample group (the outer points of an
    /// optimisation).
    pub fn grid_points(&self) -> u64 {
        self.dims
            .iter()
            .map(|d| self.axes[d[0]].values.len())
            .fold(1u64, u64::saturating_mul)
            .saturating_mul(self.sample.as_ref().map_or(1, Sample::rows))
    }

    /// The points of the list axes after the sample group: the group is one factor of the
    /// product, so its row at point p is (p / stride) mod its rows (1 without a group).
    pub fn sample_stride(&self) -> u64 {
        let place = self.sample.as_ref().map_or(self.dims.len(), |s| s.place);
        self.dims[place..].iter().map(|d| self.axes[d[0]].values.len()).product()
    }

    /// Whether input `i` is a design input of the optimisation.
    pub fn varied(&self, i: usize) -> bool {
        self.optimize.as_ref().is_some_and(|o| o.vary.iter().any(|v| v.input == i))
    }

    /// Whether input `i` is given (fixed or swept).
    pub fn given(&self, i: usize) -> bool {
        self.inputs[i].is_some() || self.varied(i)
    }

    /// How input `i` is stored: its schema kind, with the model's own label input and its
    /// named ones as labels from the study's own lists of texts.
    pub fn input_kind(&self, i: usize) -> Kind<Labels> {
        let kind = self.model.inputs()[i].kind;
        let texts = match kind {
            Kind::OwnLabel => &self.labels,
            _ => &self.named,
        };
        kind.stored(Some(texts))
    }

    /// The columns of the study's tables: every input the model resolves (those a layout or
    /// a road uses only when the study has them), then the requested outputs; and the
    /// frequency-response columns when asked for.
    pub fn table(&self) -> TableSchema {
        let road = self.road.is_some();
        let unused = self.unused_elements();
        let inputs: Vec<usize> = (0..self.model.inputs().len())
            .filter(|&i| !unused.contains(&self.model.inputs()[i].name))
            .filter(|&i| match self.model.inputs()[i].written {
                Written::Always => true,
                Written::WhenGiven => self.given(i),
                Written::WithRoad => road,
                Written::WithRoadWhenGiven => road && self.given(i),
            })
            .collect();
        let outputs = self.output.columns.clone();
        let mut fields: Vec<Field> = inputs
            .iter()
            .map(|&i| {
                let x = &self.model.inputs()[i];
                Field { name: x.name, unit: x.unit, kind: self.input_kind(i) }
            })
            .collect();
        fields.extend(outputs.iter().map(|&c| {
            let x = &self.model.outputs()[c];
            Field { name: x.name, unit: x.unit, kind: x.kind.stored(None) }
        }));
        let mut outputs = outputs;
        if let Some(opt) = &self.optimize {
            for (slot, field) in opt.extra_fields(self.model) {
                outputs.push(slot);
                fields.push(field);
            }
        }
        if let Some(sample) = &self.sample {
            for (slot, field) in sample.extra_fields(self.model) {
                outputs.push(slot);
                fields.push(field);
            }
        }
        // names that are no column were refused by the validator
        let feasible: Vec<Bounded> =
            self.output.feasible.iter().filter_map(|c| optimize::bounded(self.model, c)).collect();
        if !feasible.is_empty() {
            fields.push(Field { name: "feasible", unit: "", kind: Kind::Bool });
        }
        let pareto = self.output.pareto.is_some();
        if pareto {
            fields.push(Field { name: "pareto", unit: "", kind: Kind::Bool });
        }
        let frf = self.output.frf.map(|_| self.model.spec().frf.to_vec());
        let history = self.time.as_ref().filter(|t| !t.history.is_empty());
        let (frf, second) = match history {
            Some(_) => (Some(crate::models::time::history_fields(self.model).to_vec()), SecondTable::HISTORY),
            None => (frf, SecondTable::FRF),
        };
        TableSchema { inputs, outputs, fields, frf, second, feasible, pareto }
    }

    /// The inputs that none of the study's labels uses (the suspension elements no layout
    /// has), as the model says, so that they are not written as columns of NaN or of a
    /// default.
    fn unused_elements(&self) -> Vec<&'static str> {
        let Some(labels) = &self.model.spec().labels else { return Vec::new() };
        (labels.unused)(&self.labels)
    }

    /// What the model's adapter takes from the study.
    pub fn model_config(&self) -> ModelConfig<'_> {
        ModelConfig {
            columns: &self.output.columns,
            road: self.road.as_ref(),
            w_values: self.w_values(),
            peak_band: self.output.peak_band,
            frf: self.output.frf,
            labels: &self.labels,
            time: self.time.clone(),
        }
    }

    /// Every value the waviness w takes (2 where an ISO class or the default sets it).
    pub fn w_values(&self) -> Vec<f64> {
        match self.model.input_index("w").and_then(|i| self.inputs[i]) {
            Some(Source::Fixed(w)) => vec![w],
            Some(Source::Axis(a)) => {
                let axis = &self.axes[a].values;
                (0..axis.len()).map(|i| axis.value(i)).collect()
            }
            // refused by the validator: the road's weights are computed once per value of w
            Some(Source::Sampled(_)) => unreachable!("w is never sampled"),
            None => vec![2.0],
        }
    }

    /// The given inputs of the first point (fixed values and every axis's first value; NaN
    /// where not given), as the point source gives it; the design inputs of an
    /// optimisation at the centre of their box.
    pub fn first_point(&self) -> Values {
        let mut values = [f64::NAN; MAX_INPUTS];
        for (i, source) in self.inputs.iter().enumerate() {
            values[i] = match source {
                Some(Source::Fixed(v)) => *v,
                Some(Source::Axis(a)) => self.axes[*a].values.value(0),
                Some(Source::Sampled(j)) => self.sample.as_ref().expect("a sample group").value(0, *j),
                None => f64::NAN,
            };
        }
        for v in self.optimize.iter().flat_map(|o| &o.vary) {
            values[v.input] = crate::numeric::constrained::Variable::new(v.lo, v.hi).at(0.5);
        }
        values
    }

    /// A stable 64-bit hash of what determines the results (model, inputs, grid, road,
    /// columns; not the description, plots or comments), hex-encoded.
    pub fn hash(&self) -> String {
        let canonical = format!(
            "{}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}",
            self.model,
            self.inputs,
            self.axes,
            self.dims,
            self.road,
            self.output.columns,
            self.output.frf,
            self.output.peak_band
        ) + &format!("|{:?}", self.labels);
        let canonical = match &self.time {
            // the histories are written beside the rows and do not change them
            Some(t) => {
                canonical
                    + &format!(
                        "|time {} {} {} {} {:?} {:?} {:?} {:?}",
                        t.duration, t.settle, t.rtol, t.lift_off, t.profile, t.band, t.curves, self.named
                    )
            }
            None => canonical,
        };
        // inputs that would be written but no layout uses are left out of the table: a study
        // whose table lost them is not the study whose table had them (its parts differ)
        let dropped: Vec<&str> = self
            .unused_elements()
            .into_iter()
            .filter(|n| self.model.input_index(n).is_some_and(|i| self.model.inputs()[i].written == Written::Always))
            .collect();
        let mut canonical = if dropped.is_empty() { canonical } else { canonical + &format!("|without {dropped:?}") };
        if !self.output.feasible.is_empty() {
            let bounds: Vec<String> = self.output.feasible.iter().map(|c| c.to_string()).collect();
            canonical += &format!("|feasible {bounds:?}");
        }
        if let Some(opt) = &self.optimize {
            canonical += &format!("|optimize {opt:?}");
        }
        if let Some(p) = &self.output.pareto {
            canonical += &format!("|pareto {p:?}");
        }
        if let Some(sample) = &self.sample {
            // the rows, not the indices computed from them (`[sensitivity]`'s outputs and
            // bootstrap can change without recomputing a row)
            let Sample { method, n, seed, inputs, place, sensitivity, .. } = sample;
            canonical += &format!("|sample {method:?} {n} {seed} {inputs:?} {place} {}", sensitivity.is_some());
        }
        format!("{:016x}", fnv1a(canonical.as_bytes()))
    }
}

/// FNV-1a, 64-bit: a tiny stable hash (identity of a study, not security).
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}
