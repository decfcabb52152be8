//! A line plot of a chosen column among `[output] plots`, `{ line = "dlc", x = "u", by = "c",
//! panels = "k" }`: the column against one swept axis, a curve per value of a second, a panel
//! per value of a third, the other swept axes at their first value. Its keys, what it needs
//! of a study and the axes it draws (`src/plot/line.rs` draws it).

use super::Need;
use crate::study::Study;

/// A line plot of a chosen column.
#[derive(Clone, Debug, PartialEq)]
pub struct LineSpec {
    /// The column drawn (an input or a computed output).
    pub column: String,
    /// The axis across (default: the first swept axis, in file order, that is neither
    /// `by` nor `panels` nor zipped with them).
    pub x: Option<String>,
    /// A curve per value of this axis (default: one curve).
    pub by: Option<String>,
    /// A panel per value of this axis (default: one panel).
    pub panels: Option<String>,
}

/// The axes a line plot draws, as positions in the study's axes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LineAxes {
    /// The axis across.
    pub x: usize,
    /// The axis of the curves.
    pub by: Option<usize>,
    /// The axis of the panels.
    pub panels: Option<usize>,
}

impl LineSpec {
    /// The keys of the table, for the did-you-mean of an unknown key.
    pub const KEYS: [&'static str; 4] = crate::study::keys::names(crate::study::keys::LINE);

    /// At most this many curves (the palette's colours).
    pub const MOST_CURVES: usize = 8;

    /// At most this many panels (two rows of three).
    pub const MOST_PANELS: usize = 6;

    /// The axes the keys name, with their keys.
    fn named(&self) -> Vec<(&'static str, &str)> {
        let keys = [("x", &self.x), ("by", &self.by), ("panels", &self.panels)];
        keys.into_iter().filter_map(|(k, v)| v.as_deref().map(|v| (k, v))).collect()
    }

    /// What it needs of a study, in the order they are checked: a grid, a number to draw,
    /// the axes named swept and independent of one another, a swept axis for x and each of
    /// `by` and `panels`, and no more curves and panels than it draws.
    pub fn needs(&self) -> Vec<Need<'_>> {
        let named = self.named();
        let mut needs = vec![Need::Grid, Need::Number(&self.column)];
        needs.extend(named.iter().map(|&(key, axis)| Need::SweptAxis(key, axis)));
        for (i, &a) in named.iter().enumerate() {
            needs.extend(named[i + 1..].iter().map(|&b| Need::Independent(a, b)));
        }
        needs.push(Need::Swept(1 + named_beside_x(&named)));
        needs.extend(self.by.as_deref().map(|a| Need::AtMost("by", a, Self::MOST_CURVES, "curves")));
        needs.extend(self.panels.as_deref().map(|a| Need::AtMost("panels", a, Self::MOST_PANELS, "panels")));
        needs
    }

    /// Whether `study` can draw it: `Err((why not, what to do))` when it cannot.
    pub fn suits(&self, study: &Study) -> Result<(), (String, String)> {
        self.needs().into_iter().try_for_each(|need| need.met(study))
    }

    /// The axes it draws; `None` when the study cannot draw it ([`LineSpec::suits`] says why).
    pub fn axes(&self, study: &Study) -> Option<LineAxes> {
        let index = |name: &Option<String>| match name {
            None => Some(None),
            Some(n) => study.axes.iter().position(|a| a.name == n).map(Some),
        };
        let (x, by, panels) = (index(&self.x)?, index(&self.by)?, index(&self.panels)?);
        let taken: Vec<usize> = [by, panels].into_iter().flatten().map(|a| study.dim_of_axis(a)).collect();
        let first_free = || {
            let d = study.swept_dims().into_iter().find(|d| !taken.contains(d))?;
            Some(study.dims[d][0])
        };
        Some(LineAxes { x: x.or_else(first_free)?, by, panels })
    }

    /// The name of its files, `line-<column>-<x>[-by-<by>][-panels-<panels>]` (the axes it
    /// draws, so that two line plots never share one).
    pub fn stem(&self, study: &Study) -> String {
        let Some(axes) = self.axes(study) else { return format!("line-{}", self.column) };
        let name = |a: usize| study.axes[a].name;
        let mut stem = format!("line-{}-{}", self.column, name(axes.x));
        stem.extend(axes.by.map(|a| format!("-by-{}", name(a))));
        stem.extend(axes.panels.map(|a| format!("-panels-{}", name(a))));
        stem
    }

    /// How `check` names it: `line of dlc against u, by c, in panels of k`.
    pub fn describe(&self, study: &Study) -> String {
        let Some(axes) = self.axes(study) else { return format!("line of {}", self.column) };
        let name = |a: usize| study.axes[a].name;
        let mut text = format!("line of {} against {}", self.column, name(axes.x));
        text.extend(axes.by.map(|a| format!(", by {}", name(a))));
        text.extend(axes.panels.map(|a| format!(", in panels of {}", name(a))));
        text
    }
}

/// How many of `by` and `panels` the keys name (each takes a swept axis beside x's).
fn named_beside_x(named: &[(&'static str, &str)]) -> usize {
    named.iter().filter(|(key, _)| *key != "x").count()
}
