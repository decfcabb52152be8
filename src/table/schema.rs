//! The columns of a study's tables as written: `point`, `status`, every resolved input, then
//! the requested outputs (and `feasible`, when the study bounds some columns, and
//! `pareto`, when it asks for it); and for the
//! frequency-response table `point`, `f` and the gains.

use super::spec::Field;

/// The columns of a study's results (after `point` and `status`) and of its
/// frequency-response table (after `point` and `f`).
#[derive(Clone, Debug, PartialEq)]
pub struct TableSchema {
    /// Inputs written, as positions in the model's input table.
    pub inputs: Vec<usize>,
    /// Outputs written, as positions in the model's output table.
    pub outputs: Vec<usize>,
    /// Result columns, inputs then outputs (then `feasible`, when `feasible` is not empty).
    pub fields: Vec<Field>,
    /// Frequency-response columns, when asked for (or a time-domain study's history
    /// columns: the second table is described by `second`).
    pub frf: Option<Vec<Field>>,
    /// Which second table `frf` describes: its folder and its second key column.
    pub second: SecondTable,
    /// The bounds of the `feasible` column (`[output] feasible`): a row is feasible when its
    /// status is ok and every bound holds.
    pub feasible: Vec<Bounded>,
    /// Whether the table ends with the `pareto` column, which is written null and filled in
    /// once every row is present (`run::analyze`).
    pub pareto: bool,
}

/// The table of rows per point beside the results: the frequency responses (`frf/`, one row
/// per frequency) or a time-domain study's histories (`history/`, one row per sample, for
/// the chosen points only, so that a part may have none).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SecondTable {
    /// The folder.
    pub dir: &'static str,
    /// The column after `point`, with its unit.
    pub key: (&'static str, &'static str),
    /// Whether every point has rows (a part's file then exists whenever its results do).
    pub every_point: bool,
}

impl SecondTable {
    /// `frf/`: `point`, `f` \[Hz\], the gains.
    pub const FRF: SecondTable = SecondTable { dir: "frf", key: ("f", "Hz"), every_point: true };
    /// `history/`: `point`, `t` \[s\], the signals.
    pub const HISTORY: SecondTable = SecondTable { dir: "history", key: ("t", "s"), every_point: false };
}

/// The column a bound applies to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColumnRef {
    /// A position in the model's input table (the resolved value).
    Input(usize),
    /// A position in the model's output table.
    Output(usize),
}

/// `column <= value` (or `>=` when not `at_most`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounded {
    /// The column.
    pub column: ColumnRef,
    /// `<=` (else `>=`).
    pub at_most: bool,
    /// The bound.
    pub value: f64,
}

impl Bounded {
    /// Whether the row's `inputs` and `outputs` meet the bound (never with NaN).
    pub fn holds(&self, inputs: &[f64], outputs: &[f64]) -> bool {
        let v = match self.column {
            ColumnRef::Input(i) => inputs[i],
            ColumnRef::Output(c) => outputs[c],
        };
        if self.at_most { v <= self.value } else { v >= self.value }
    }
}

impl TableSchema {
    /// Name of output column `c` (a position in the model's output table).
    ///
    /// # Panics
    /// If `c` is not written.
    pub fn output_name(&self, c: usize) -> &'static str {
        self.fields[self.inputs.len() + self.outputs.iter().position(|&o| o == c).expect("a written output")].name
    }

    /// The names of the written outputs, in table order.
    pub fn output_names(&self) -> Vec<&'static str> {
        self.fields[self.inputs.len()..].iter().map(|f| f.name).collect()
    }
}
