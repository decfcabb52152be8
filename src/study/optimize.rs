//! `[optimize]`, validated: the design inputs and their bounds, the objective, the
//! constraints and the optional ε-constraint trade-off curve; and the columns an
//! optimisation adds to the model's outputs (`evaluations`, `pareto_index`,
//! `pareto_epsilon`), placed after the model's own outputs in the output slots.

use super::expr::{self, Constraint};
use crate::models::ModelKind;
use crate::table::{Bounded, ColumnRef, Field, Kind};

/// One design input of an optimisation.
#[derive(Clone, Debug, PartialEq)]
pub struct Vary {
    /// The input's position in the model's input list.
    pub input: usize,
    /// Its name.
    pub name: &'static str,
    /// Lower bound.
    pub lo: f64,
    /// Upper bound (> lo).
    pub hi: f64,
}

/// `pareto = { against, points }`.
#[derive(Clone, Debug, PartialEq)]
pub struct Pareto {
    /// The output traded against the objective (a position in the model's output list).
    pub against: usize,
    /// Its name.
    pub name: &'static str,
    /// Points of the curve per point of the axes.
    pub points: u64,
}

/// `[optimize]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Optimize {
    /// The design inputs, in file order.
    pub vary: Vec<Vary>,
    /// The objective (a position in the model's output list).
    pub objective: usize,
    /// Its name.
    pub objective_name: &'static str,
    /// Maximise instead of minimise.
    pub maximize: bool,
    /// Constraints on inputs or outputs.
    pub subject_to: Vec<Constraint>,
    /// The trade-off curve.
    pub pareto: Option<Pareto>,
    /// COBYLA starts from the R_d sequence (the centre of the box the first).
    pub starts: usize,
    /// Evaluations allowed per start.
    pub max_evaluations: usize,
}

/// Default of `[optimize] starts`.
pub const DEFAULT_STARTS: usize = 4;
/// Default of `[optimize] max_evaluations`.
pub const DEFAULT_MAX_EVALUATIONS: usize = 1000;

/// The columns an optimisation adds after the model's outputs, in slot order.
pub const EXTRA: [&str; 3] = ["evaluations", "pareto_index", "pareto_epsilon"];

impl Optimize {
    /// Rows per point of the axes (the curve's points, or 1).
    pub fn rows_per_point(&self) -> u64 {
        self.pareto.as_ref().map_or(1, |p| p.points)
    }

    /// The output slot of extra column `k` of [`EXTRA`] for `model`.
    pub fn extra_slot(model: ModelKind, k: usize) -> usize {
        model.outputs().len() + k
    }

    /// The extra columns written (slot, field): `evaluations`, and with a curve its index
    /// and ε (in the unit of the column it bounds).
    pub fn extra_fields(&self, model: ModelKind) -> Vec<(usize, Field)> {
        let mut fields = vec![(Self::extra_slot(model, 0), Field { name: EXTRA[0], unit: "1", kind: Kind::U32 })];
        if let Some(p) = &self.pareto {
            fields.push((Self::extra_slot(model, 1), Field { name: EXTRA[1], unit: "1", kind: Kind::U32 }));
            let unit = model.outputs()[p.against].unit;
            fields.push((Self::extra_slot(model, 2), Field { name: EXTRA[2], unit, kind: Kind::F64 }));
        }
        fields
    }

    /// The outputs the search needs (objective, constrained outputs, the curve's column),
    /// as positions in the model's output list, sorted and without repeats: computed
    /// whatever `[output]` asks, and all that the search's evaluations compute.
    pub fn searched_outputs(&self, model: ModelKind) -> Vec<usize> {
        let bounded = self.bounds(model).into_iter().filter_map(|b| match b.column {
            ColumnRef::Output(c) => Some(c),
            ColumnRef::Input(_) => None,
        });
        let mut outputs: Vec<usize> =
            std::iter::once(self.objective).chain(bounded).chain(self.pareto.as_ref().map(|p| p.against)).collect();
        outputs.sort_unstable();
        outputs.dedup();
        outputs
    }

    /// The constraints as bounds on the model's columns.
    pub fn bounds(&self, model: ModelKind) -> Vec<Bounded> {
        self.subject_to.iter().filter_map(|c| bounded(model, c)).collect()
    }
}

/// A constraint expression as a bound on one of the model's columns (an input, the resolved
/// value, before an output of the same name); `None` when it names neither.
pub fn bounded(model: ModelKind, c: &Constraint) -> Option<Bounded> {
    let column = match (model.input_index(&c.column), model.output_index(&c.column)) {
        (Some(i), _) => ColumnRef::Input(i),
        (None, Some(o)) => ColumnRef::Output(o),
        (None, None) => return None,
    };
    Some(Bounded { column, at_most: c.bound == expr::Bound::AtMost, value: c.value })
}
