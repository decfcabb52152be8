//! The columns of a study's tables: `point`, `status`, every resolved input, then the
//! requested outputs (and, for the frequency-response table, `point`, `f` and the gains).

use crate::schema::{Kind, ModelKind};
use crate::study::Study;

/// One column of an output table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Field {
    /// Column name.
    pub name: &'static str,
    /// Unit for the Parquet field metadata.
    pub unit: &'static str,
    /// Storage.
    pub kind: Kind,
}

/// The columns of a study's results (after `point` and `status`) and frequency-response
/// table (after `point` and `f`).
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// Inputs written, as positions in the model's input list.
    pub inputs: Vec<usize>,
    /// Outputs written, as positions in the model's output list.
    pub outputs: Vec<usize>,
    /// Result columns, inputs then outputs.
    pub fields: Vec<Field>,
    /// Frequency-response columns, when asked for.
    pub frf: Option<Vec<Field>>,
}

impl Layout {
    /// The layout of a study.
    pub fn new(study: &Study) -> Self {
        let model = study.model;
        let road = study.road.is_some();
        let inputs: Vec<usize> = (0..model.inputs().len())
            .filter(|&i| {
                let input = &model.inputs()[i];
                let is_class = matches!(input.kind, Kind::Label(_));
                let layout_only =
                    matches!(input.kind, Kind::Layout) || crate::models::network::ELEMENTS[3..].contains(&input.name);
                if layout_only {
                    return study.given(i);
                }
                !input.road || (road && (!is_class || study.given(i)))
            })
            .collect();
        let outputs = study.output.columns.clone();
        let mut fields: Vec<Field> = inputs
            .iter()
            .map(|&i| {
                let x = &model.inputs()[i];
                Field { name: x.name, unit: x.unit, kind: study.input_kind(i) }
            })
            .collect();
        fields.extend(outputs.iter().map(|&c| {
            let x = &model.outputs()[c];
            Field { name: x.name, unit: x.unit, kind: x.kind }
        }));
        let frf = study.output.frf.map(|_| super::frf::fields(model));
        Self { inputs, outputs, fields, frf }
    }

    /// Name of output column `c` (a position in the model's output list).
    pub fn output_name(&self, c: usize) -> &'static str {
        self.fields[self.inputs.len() + self.outputs.iter().position(|&o| o == c).expect("a written output")].name
    }

    /// The model's output columns that are written.
    pub fn output_names(&self, model: ModelKind) -> Vec<&'static str> {
        self.outputs.iter().map(|&c| model.outputs()[c].name).collect()
    }
}
