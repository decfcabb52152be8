//! The columns of a study's tables as written: `point`, `status`, every resolved input, then
//! the requested outputs; and for the frequency-response table `point`, `f` and the gains.

use super::spec::Field;

/// The columns of a study's results (after `point` and `status`) and of its
/// frequency-response table (after `point` and `f`).
#[derive(Clone, Debug, PartialEq)]
pub struct TableSchema {
    /// Inputs written, as positions in the model's input table.
    pub inputs: Vec<usize>,
    /// Outputs written, as positions in the model's output table.
    pub outputs: Vec<usize>,
    /// Result columns, inputs then outputs.
    pub fields: Vec<Field>,
    /// Frequency-response columns, when asked for.
    pub frf: Option<Vec<Field>>,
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
