//! A heatmap of a chosen column among `[output] plots`: its keys and what it needs of a
//! study (`src/plot/heatmap.rs` draws it).

use super::Need;
use crate::study::Study;
use crate::study::expr::Constraint;

/// A heatmap of a chosen column, `{ heatmap = "rms_travel", x = "c", y = "k", levels = [0.01],
/// feasible = ["dlc <= 0.3"], best = "min" }` in `[output] plots`.
#[derive(Clone, Debug, PartialEq)]
pub struct HeatmapSpec {
    /// The column coloured (an input or a computed output).
    pub column: String,
    /// The axis along x (default: the longer of the two longest swept, the later in file order).
    pub x: Option<String>,
    /// The axis along y.
    pub y: Option<String>,
    /// Contour levels of the column, labelled.
    pub levels: Vec<f64>,
    /// Constraints: the boundary of each drawn, the cells outside any of them shaded.
    pub feasible: Vec<Constraint>,
    /// Which point to mark as the best (within the feasible cells).
    pub best: Best,
}

/// The point a heatmap marks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Best {
    /// The least value (the default).
    Min,
    /// The greatest value.
    Max,
    /// None.
    None,
}

impl HeatmapSpec {
    /// The keys of the table form, for the did-you-mean of an unknown key.
    pub const KEYS: [&'static str; 6] = crate::study::keys::names(crate::study::keys::HEATMAP);

    /// What it needs of a study, in the order they are checked: a grid, numbers to colour
    /// and bound, two swept axes, and the axes it names swept and independent.
    pub fn needs(&self) -> Vec<Need<'_>> {
        let mut needs = vec![Need::Grid, Need::Number(&self.column)];
        needs.extend(self.feasible.iter().map(|c| Need::Number(&c.column)));
        needs.push(Need::Swept(2));
        needs.extend(self.x.as_deref().map(|x| Need::SweptAxis("x", x)));
        needs.extend(self.y.as_deref().map(|y| Need::SweptAxis("y", y)));
        if let (Some(x), Some(y)) = (&self.x, &self.y) {
            needs.push(Need::Independent(("x", x), ("y", y)));
        }
        needs
    }

    /// Whether `study` can draw it: `Err((why not, what to do))` when it cannot.
    pub fn suits(&self, study: &Study) -> Result<(), (String, String)> {
        self.needs().into_iter().try_for_each(|need| need.met(study))
    }
}
