//! A swept grid dimension as a heatmap axis: its values, how they are spaced (linear, log, or
//! categorical for the road class and irregular lists, placed at equal spacing), the cell
//! edges between them, and the map from fractional index to axis value that places contours.

use super::axis::AxisCoord;
use super::label;
use crate::study::{AxisValues, Study};
use crate::table::Kind;

/// How a swept axis is laid out.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Spacing {
    /// Values evenly spaced.
    Linear,
    /// Values evenly spaced in log.
    Log,
    /// Equal spacing, labelled by these texts.
    Categories(Vec<String>),
}

/// A grid dimension drawn as an axis (the first axis of a zip group names it).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Sweep {
    /// The input's name.
    pub name: &'static str,
    /// The input's unit.
    pub unit: &'static str,
    /// The values, in grid order.
    pub values: Vec<f64>,
    /// The layout.
    pub spacing: Spacing,
}

fn evenly_spaced(v: &[f64]) -> bool {
    let step = v[1] - v[0];
    step > 0.0 && v.windows(2).all(|w| ((w[1] - w[0]) - step).abs() <= 1e-6 * step.abs().max(w[1].abs()))
}

impl Sweep {
    /// The dimension `dim` of a study.
    pub fn new(study: &Study, dim: usize) -> Self {
        Self::of_axis(study, study.dims[dim][0])
    }

    /// The axis at position `axis` of the study's axes (a zip group's member by its own
    /// values).
    pub fn of_axis(study: &Study, axis: usize) -> Self {
        let axis = &study.axes[axis];
        let input = &study.model.inputs()[axis.input];
        let values: Vec<f64> = (0..axis.values.len()).map(|i| axis.values.value(i)).collect();
        let spacing = match (&study.input_kind(axis.input), &axis.values) {
            (Kind::Label(labels), _) => {
                Spacing::Categories(values.iter().map(|&v| labels.get(v as usize).unwrap_or("?").to_string()).collect())
            }
            (_, AxisValues::Logspace { .. }) if values.len() > 1 => Spacing::Log,
            (_, AxisValues::Linspace { .. }) if values.len() > 1 => Spacing::Linear,
            _ if values.len() > 1 && evenly_spaced(&values) => Spacing::Linear,
            _ if values.len() > 1
                && values[0] > 0.0
                && evenly_spaced(&values.iter().map(|v| v.ln()).collect::<Vec<_>>()) =>
            {
                Spacing::Log
            }
            _ => Spacing::Categories(values.iter().map(|&v| label::value(v)).collect()),
        };
        Self { name: axis.name, unit: input.unit, values, spacing }
    }

    /// The axis title.
    pub fn title(&self) -> String {
        label::titled(self.name, self.unit)
    }

    /// The centre of cell i on the axis.
    pub fn centre(&self, i: usize) -> f64 {
        match self.spacing {
            Spacing::Categories(_) => i as f64,
            _ => self.values[i],
        }
    }

    /// The value at fractional index t (0 at the first value, n − 1 at the last).
    pub fn at(&self, t: f64) -> f64 {
        let n = self.values.len();
        let i = (t.floor().max(0.0) as usize).min(n.saturating_sub(2));
        let s = t - i as f64;
        let (a, b) = (self.centre(i), self.centre((i + 1).min(n - 1)));
        match self.spacing {
            Spacing::Log => a * (b / a).powf(s),
            _ => a + s * (b - a),
        }
    }

    /// The edges of cell i: halfway (in the axis' own spacing) to its neighbours.
    pub fn edges(&self, i: usize) -> (f64, f64) {
        let i = i as f64;
        (self.at(i - 0.5), self.at(i + 0.5))
    }

    /// The coordinate of the axis, from the first cell's outer edge to the last's.
    pub fn coord(&self) -> AxisCoord {
        let (lo, hi) = (self.edges(0).0, self.edges(self.values.len() - 1).1);
        match &self.spacing {
            Spacing::Linear => AxisCoord::linear(lo, hi),
            Spacing::Log => AxisCoord::log(lo, hi),
            Spacing::Categories(labels) => AxisCoord::categories(labels.clone()),
        }
    }

    /// The value of cell i as text (for file names and titles).
    pub fn value_text(&self, i: usize) -> String {
        match &self.spacing {
            Spacing::Categories(labels) => labels[i].clone(),
            _ => label::value(self.values[i]).replace('−', "-"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use std::path::Path;

    fn study(axes: &str) -> Study {
        let text = format!(
            "name = \"s\"\nmodel = \"quarter_car\"\n[fixed]\nm_s = 1000.0\nmn_ms = 0.1\np_k = 8\n\
             [axes]\n{axes}\n[road]\nu = 20.0\n"
        );
        crate::study::from_text(Path::new("s.toml"), &text).unwrap()
    }

    #[test]
    fn spacing_follows_the_axis_form() {
        let s =
            study("class = [\"A\", \"C\"]\nk = { linspace = [1e4, 3e4, 3] }\nc = { logspace = [100.0, 10000.0, 3] }");
        let class = Sweep::new(&s, 0);
        assert_eq!(class.spacing, Spacing::Categories(vec!["A".into(), "C".into()]));
        assert_eq!(class.edges(1), (0.5, 1.5));
        let k = Sweep::new(&s, 1);
        assert_eq!(k.spacing, Spacing::Linear);
        assert_relative_eq!(k.edges(0).0, 5e3);
        let c = Sweep::new(&s, 2);
        assert_eq!(c.spacing, Spacing::Log);
        assert_relative_eq!(c.edges(1).1, 3162.2776601683795, epsilon = 1e-9);
        assert_relative_eq!(c.at(1.5), 3162.2776601683795, epsilon = 1e-9);
    }

    #[test]
    fn irregular_lists_are_categories() {
        let s = study("class = [\"B\"]\nk = [1e4, 2e4, 5e4]\nc = [1000.0, 2000.0]");
        assert!(matches!(Sweep::new(&s, 1).spacing, Spacing::Categories(_)));
        assert_eq!(Sweep::new(&s, 2).spacing, Spacing::Linear);
    }
}
