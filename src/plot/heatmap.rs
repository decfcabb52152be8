//! Heatmaps over the two longest swept dimensions (x = the later one in file order), one per
//! headline column of the model (the first two present that vary) and per value of the other
//! swept dimensions (at most [`MAX_SLICES`], evenly chosen). Wk-weighted accelerations get the
//! ISO 2631-1 Annex C comfort limits as labelled contours; node positions are clipped, since
//! a node runs to infinity at η = 1.

use super::colour::ColourScale;
use super::contour::{contour, label_point, pieces};
use super::figure::{AXIS, DrawResult, Figure, NOTE, TICK, header, save, text};
use super::frf::evenly;
use super::read::Table;
use super::sweep::Sweep;
use super::{PlotError, Plots, label};
use crate::study::expr::Constraint;
use crate::study::{Best, HeatmapSpec};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::PathBuf;

/// At most this many heatmaps per column when more than two dimensions are swept.
pub(crate) const MAX_SLICES: usize = 4;

/// The upper limits of the ISO 2631-1 Annex C comfort bands [m/s²] (as
/// [`crate::road::iso2631::comfort_label`]).
pub(crate) const ISO_LIMITS: [f64; 5] = [0.315, 0.63, 1.0, 1.6, 2.5];

/// Node positions are coloured within ±this \[m\] and within their 2–98 % quantiles.
const NODE_CLIP: f64 = 5.0;

/// The colour of the feasibility boundaries.
const BOUNDARY: RGBColor = RGBColor(200, 20, 30);

/// A contour piece gets a label when it has at least this many segments.
const LABEL_FROM: usize = 6;

struct Heatmap {
    title: String,
    subtitle: String,
    x: Sweep,
    y: Sweep,
    /// z[row][col], rows along y.
    z: Vec<Vec<f64>>,
    scale: ColourScale,
    bar: String,
    /// Labelled contours of z, and the unit their labels carry.
    contours: Vec<f64>,
    unit: String,
    /// Feasibility boundaries: each constraint's column on the grid and its bound.
    boundaries: Vec<(Vec<Vec<f64>>, f64)>,
    /// Cells outside the feasible set (shaded).
    infeasible: Vec<Vec<bool>>,
    /// The best cell (column, row) and its label.
    best: Option<((usize, usize), String)>,
}

/// What a heatmap draws besides its colours.
struct Extras<'a> {
    /// Contour levels to draw where the values cross them.
    levels: &'a [f64],
    /// The feasible set.
    feasible: &'a [Constraint],
    /// The point to mark.
    best: Best,
    /// The file stem.
    stem: String,
}

/// The grid dimensions on x and y (the two longest swept, y the earlier in file order) and
/// the other swept dimensions.
fn layout(p: &Plots, x: Option<&str>, y: Option<&str>) -> Result<(usize, usize, Vec<usize>), PlotError> {
    let study = p.study;
    let len = |d: usize| study.axes[study.dims[d][0]].values.len();
    let swept: Vec<usize> = (0..study.dims.len()).filter(|&d| len(d) > 1).collect();
    if swept.len() < 2 {
        return Err(p.unsuitable("heatmap", "it needs two swept axes of two or more values each".into()));
    }
    let dim_of =
        |name: &str| swept.iter().copied().find(|&d| study.dims[d].iter().any(|&a| study.axes[a].name == name));
    let chosen = |name: Option<&str>| match name {
        None => Ok(None),
        Some(n) => dim_of(n).map(Some).ok_or_else(|| p.unsuitable("heatmap", format!("`{n}` is not a swept axis"))),
    };
    let (cx, cy) = (chosen(x)?, chosen(y)?);
    let mut longest: Vec<usize> = swept.iter().copied().filter(|&d| Some(d) != cx && Some(d) != cy).collect();
    longest.sort_by_key(|&d| std::cmp::Reverse(len(d)));
    let (xdim, ydim) = match (cx, cy) {
        (Some(x), Some(y)) => (x, y),
        (Some(x), None) => (x, longest[0]),
        (None, Some(y)) => (longest[0], y),
        (None, None) => (longest[0].max(longest[1]), longest[0].min(longest[1])),
    };
    if xdim == ydim {
        return Err(p.unsuitable("heatmap", "x and y are one zip group".into()));
    }
    Ok((xdim, ydim, swept.into_iter().filter(|&d| d != xdim && d != ydim).collect()))
}

/// Whether `values` (one per row, at the rows' dimension `indices`) change along dimension
/// `d` somewhere: two rows alike in every other index whose values differ.
fn varies_along(values: &[f64], indices: &[Vec<usize>], d: usize) -> bool {
    let mut first: std::collections::HashMap<Vec<usize>, f64> = Default::default();
    for (v, idx) in values.iter().zip(indices) {
        if !v.is_finite() {
            continue;
        }
        let mut rest = idx.clone();
        rest[d] = 0;
        let seen = *first.entry(rest).or_insert(*v);
        if (v - seen).abs() > 1e-9 * seen.abs().max(v.abs()) {
            return true;
        }
    }
    false
}

/// One column's values in the (x, y) grid of one slice; NaN where a point failed.
struct Slice<'a> {
    values: &'a [f64],
    indices: &'a [Vec<usize>],
    dims: (usize, usize),
}

impl Slice<'_> {
    fn grid(&self, x: &Sweep, y: &Sweep, slice: &[(usize, usize)]) -> Vec<Vec<f64>> {
        let mut z = vec![vec![f64::NAN; x.values.len()]; y.values.len()];
        for (i, idx) in self.indices.iter().enumerate() {
            if slice.iter().all(|&(d, k)| idx[d] == k) {
                z[idx[self.dims.1]][idx[self.dims.0]] = self.values[i];
            }
        }
        z
    }
}

/// Draws the headline heatmaps of a study (`plots = ["heatmap"]`).
pub(crate) fn draw(p: &Plots) -> Result<Vec<PathBuf>, PlotError> {
    let names = p.study.model.spec().headline;
    let t = p.results(&[&["status"], names].concat())?;
    let (xdim, ydim, rest) = layout(p, None, None)?;
    let indices: Vec<Vec<usize>> = t.points().into_iter().map(|pt| p.dim_indices(pt)).collect();
    // a map of a column that does not depend on one of its axes says nothing (the half
    // car's f_d1 over the seat position)
    let varies = |v: &[f64]| varies_along(v, &indices, xdim) && varies_along(v, &indices, ydim);
    let columns: Vec<&str> = names.iter().copied().filter(|c| t.num(c).is_some_and(varies)).take(2).collect();
    if columns.is_empty() {
        let reason = format!(
            "none of {} is in the results and varies along both axes; add one to `[output] columns`",
            names.join(", ")
        );
        return Err(p.unsuitable("heatmap", reason));
    }
    let mut written = Vec::new();
    for column in columns {
        let wk = column.ends_with("_wk");
        let levels: Vec<f64> = if wk { ISO_LIMITS.to_vec() } else { Vec::new() };
        let extras = Extras { levels: &levels, feasible: &[], best: Best::None, stem: format!("heatmap-{column}") };
        written.extend(draw_column(p, &t, column, (xdim, ydim, &rest), &extras)?);
    }
    Ok(written)
}

/// Draws a heatmap of a chosen column (`plots = [{ heatmap = "rms_travel", x = "c", y = "k" }]`).
pub(crate) fn draw_chosen(p: &Plots, spec: &HeatmapSpec) -> Result<Vec<PathBuf>, PlotError> {
    let mut wanted = vec!["status", spec.column.as_str()];
    wanted.extend(spec.feasible.iter().map(|c| c.column.as_str()));
    let t = p.results(&wanted)?;
    for name in &wanted[1..] {
        if t.num(name).is_none() {
            return Err(p.unsuitable("heatmap", format!("the results have no numeric column `{name}`")));
        }
    }
    let (xdim, ydim, rest) = layout(p, spec.x.as_deref(), spec.y.as_deref())?;
    // the axes always in the name, so that a chosen map never takes the file of a headline
    // one (`{ heatmap = "dlc" }` beside `"heatmap"`)
    let name = |given: &Option<String>, d: usize| {
        given.clone().unwrap_or_else(|| p.study.axes[p.study.dims[d][0]].name.into())
    };
    let stem = format!("heatmap-{}-{}-{}", spec.column, name(&spec.x, xdim), name(&spec.y, ydim));
    let extras = Extras { levels: &spec.levels, feasible: &spec.feasible, best: spec.best, stem };
    draw_column(p, &t, &spec.column, (xdim, ydim, &rest), &extras)
}

/// One column's heatmaps over (x, y), one per slice of the other swept dimensions.
fn draw_column(
    p: &Plots,
    t: &Table,
    column: &str,
    (xdim, ydim, rest): (usize, usize, &[usize]),
    extras: &Extras,
) -> Result<Vec<PathBuf>, PlotError> {
    let study = p.study;
    let indices: Vec<Vec<usize>> = t.points().into_iter().map(|pt| p.dim_indices(pt)).collect();
    let (x, y) = (Sweep::new(study, xdim), Sweep::new(study, ydim));
    let ok_values = |name: &str| -> Vec<f64> {
        let raw = t.num(name).unwrap_or_default();
        raw.iter().enumerate().map(|(i, &v)| if t.ok(i) { v } else { f64::NAN }).collect()
    };
    let values = ok_values(column);
    let limits: Vec<Vec<f64>> = extras.feasible.iter().map(|c| ok_values(&c.column)).collect();
    let (scale, clipped) = colour_range(column, &values);
    let unit = label::unit(t.unit(column));
    let bar = format!("{column} [{unit}]{}", if clipped { ", clipped" } else { "" });
    let mut notes = Vec::new();
    if column.ends_with("_wk") && extras.levels == ISO_LIMITS {
        notes.push("Contours: the ISO 2631-1 Annex C comfort limits.".to_string());
    }
    if !extras.feasible.is_empty() {
        let list: Vec<String> = extras.feasible.iter().map(|c| c.to_string()).collect();
        notes.push(format!("Red: the bounds {}; shaded: outside them.", list.join(", ")));
    }
    let grid = Slice { values: &values, indices: &indices, dims: (xdim, ydim) };
    let mut written = Vec::new();
    for slice in slices(p, rest) {
        let z = grid.grid(&x, &y, &slice);
        let fixed: Vec<(&str, String)> = slice
            .iter()
            .map(|&(d, k)| (study.axes[study.dims[d][0]].name, Sweep::new(study, d).value_text(k)))
            .collect();
        let at: String = fixed.iter().map(|(n, v)| format!(", {} = {v}", label::symbol(n))).collect();
        let stem: String = fixed.iter().fold(extras.stem.clone(), |s, (n, v)| format!("{s}-{n}-{v}"));
        let grids: Vec<Vec<Vec<f64>>> = limits
            .iter()
            .map(|v| Slice { values: v, indices: &indices, dims: (xdim, ydim) }.grid(&x, &y, &slice))
            .collect();
        let infeasible: Vec<Vec<bool>> = (0..y.values.len())
            .map(|r| {
                (0..x.values.len())
                    .map(|c| extras.feasible.iter().zip(&grids).any(|(k, g)| !k.holds(g[r][c])))
                    .collect()
            })
            .collect();
        let best = best_cell(&z, &infeasible, extras.best).map(|(c, r)| {
            let within = if extras.feasible.is_empty() { "" } else { " within them" };
            let words = format!(
                "Marked: the {} {column}{within}, {} {unit} at {} = {}, {} = {}.",
                if extras.best == Best::Max { "greatest" } else { "least" },
                label::value(z[r][c]),
                label::symbol(x.name),
                x.value_text(c),
                label::symbol(y.name),
                y.value_text(r)
            );
            ((c, r), words)
        });
        // levels the values never cross are said, not dropped silently (the ISO limits
        // are the default's, drawn where they fall)
        let (contours, outside): (Vec<f64>, Vec<f64>) = extras.levels.iter().partition(|l| in_range(&z, **l));
        let outside_note = (!outside.is_empty() && extras.levels != ISO_LIMITS).then(|| {
            let finite = z.iter().flatten().copied().filter(|v| v.is_finite());
            let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
            let list: Vec<String> = outside.iter().map(|&l| label::value(l)).collect();
            let (s, verb) = if outside.len() > 1 { ("s", "lie") } else { ("", "lies") };
            format!(
                "Level{s} {} {unit} {verb} outside the values ({} to {} {unit}), not drawn.",
                list.join(", "),
                label::value(lo),
                label::value(hi)
            )
        });
        if let Some(note) = &outside_note {
            p.note(format!("{stem}: {note}"));
        }
        let mut subtitle = label::lead(&study.description);
        for n in notes.iter().chain(outside_note.as_ref()).chain(best.as_ref().map(|b| &b.1)) {
            subtitle = format!("{subtitle}{} ", label::sentence(n));
        }
        let subtitle = subtitle.trim_end().to_string();
        let fig = Heatmap {
            title: format!("{}: {column} over {} and {}{at}", study.name, label::symbol(y.name), label::symbol(x.name)),
            subtitle,
            x: x.clone(),
            y: y.clone(),
            contours,
            unit: unit.clone(),
            boundaries: extras.feasible.iter().zip(grids).map(|(c, g)| (g, c.value)).collect(),
            infeasible,
            best,
            z,
            scale,
            bar: bar.clone(),
        };
        written.extend(save(&fig, &p.plots_dir()?, &stem)?);
    }
    Ok(written)
}

/// The feasible finite cell with the least (or greatest) value.
fn best_cell(z: &[Vec<f64>], infeasible: &[Vec<bool>], best: Best) -> Option<(usize, usize)> {
    let sign = match best {
        Best::Min => 1.0,
        Best::Max => -1.0,
        Best::None => return None,
    };
    let cells = z.iter().enumerate().flat_map(|(r, row)| row.iter().enumerate().map(move |(c, &v)| (c, r, v)));
    cells
        .filter(|&(c, r, v)| v.is_finite() && !infeasible[r][c])
        .min_by(|a, b| (sign * a.2).total_cmp(&(sign * b.2)))
        .map(|(c, r, _)| (c, r))
}

/// The (dimension, index) pairs of each heatmap: up to [`MAX_SLICES`] of the combinations of
/// the other swept dimensions.
fn slices(p: &Plots, rest: &[usize]) -> Vec<Vec<(usize, usize)>> {
    let lens: Vec<usize> = rest.iter().map(|&d| p.study.axes[p.study.dims[d][0]].values.len() as usize).collect();
    let total: usize = lens.iter().product();
    evenly((0..total).collect(), MAX_SLICES)
        .into_iter()
        .map(|mut k| {
            let mut slice = vec![(0, 0); rest.len()];
            for j in (0..rest.len()).rev() {
                slice[j] = (rest[j], k % lens[j]);
                k /= lens[j];
            }
            slice
        })
        .collect()
}

/// The colour range of a column and whether some values fall outside it.
fn colour_range(column: &str, values: &[f64]) -> (ColourScale, bool) {
    let mut finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    finite.sort_by(f64::total_cmp);
    if finite.is_empty() {
        return (ColourScale::new(0.0, 1.0), false);
    }
    let q = |p: f64| finite[((finite.len() - 1) as f64 * p).round() as usize];
    let (mut lo, mut hi) = (finite[0], finite[finite.len() - 1]);
    if column.starts_with("d_") {
        (lo, hi) = (q(0.02).max(-NODE_CLIP), q(0.98).min(NODE_CLIP));
    }
    if hi - lo <= 1e-12 * hi.abs().max(1.0) {
        (lo, hi) = (lo - 0.5, hi + 0.5);
    }
    let clipped = values.iter().any(|v| *v < lo || *v > hi || v.is_infinite());
    (ColourScale::new(lo, hi), clipped)
}

fn in_range(z: &[Vec<f64>], level: f64) -> bool {
    let finite = z.iter().flatten().filter(|v| v.is_finite());
    let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    lo < level && level < hi
}

impl Figure for Heatmap {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let area = header(root, &self.title, &self.subtitle)?;
        let (main, bar) = area.split_horizontally(area.dim_in_pixel().0 - 200);
        let mut chart = ChartBuilder::on(&main)
            .margin(16)
            .x_label_area_size(64)
            .y_label_area_size(100)
            .build_cartesian_2d(self.x.coord(), self.y.coord())?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(self.x.title())
            .y_desc(self.y.title())
            .label_style(text(TICK))
            .axis_desc_style(text(AXIS))
            .draw()?;
        let cells = self.z.iter().enumerate().flat_map(|(r, row)| {
            row.iter().enumerate().map(move |(c, &v)| {
                let ((x0, x1), (y0, y1)) = (self.x.edges(c), self.y.edges(r));
                Rectangle::new([(x0, y0), (x1, y1)], self.scale.colour(v).filled())
            })
        });
        chart.draw_series(cells)?;
        let shade = self.infeasible.iter().enumerate().flat_map(|(r, row)| {
            row.iter().enumerate().filter(|(_, out)| **out).map(move |(c, _)| {
                let ((x0, x1), (y0, y1)) = (self.x.edges(c), self.y.edges(r));
                Rectangle::new([(x0, y0), (x1, y1)], WHITE.mix(0.55).filled())
            })
        });
        chart.draw_series(shade)?;
        let place = |(c, r): (f64, f64)| (self.x.at(c), self.y.at(r));
        for (grid, bound) in &self.boundaries {
            let segments = contour(grid, *bound);
            for (style, width) in [(WHITE, 6), (BOUNDARY, 3)] {
                let lines = segments
                    .iter()
                    .map(|&(a, b)| PathElement::new(vec![place(a), place(b)], style.stroke_width(width)));
                chart.draw_series(lines)?;
            }
        }
        if let Some(((c, r), _)) = &self.best {
            let at = (self.x.at(*c as f64), self.y.at(*r as f64));
            chart.draw_series([EmptyElement::at(at)
                + Circle::new((0, 0), 11, WHITE.stroke_width(5))
                + Circle::new((0, 0), 11, BLACK.stroke_width(2))
                + Cross::new((0, 0), 6, BLACK.stroke_width(2))])?;
        }
        for &level in &self.contours {
            let segments = contour(&self.z, level);
            for (style, width) in [(BLACK, 4), (WHITE, 2)] {
                let lines = segments
                    .iter()
                    .map(|&(a, b)| PathElement::new(vec![place(a), place(b)], style.stroke_width(width)));
                chart.draw_series(lines)?;
            }
            let words = format!("{} {}", label::value(level), self.unit);
            let style = text(NOTE).pos(Pos::new(HPos::Center, VPos::Center));
            let (w, h) = main.estimate_text_size(&words, &style)?;
            let (w, h) = (w as i32 / 2 + 5, h as i32 / 2 + 3);
            let size = (self.x.values.len(), self.y.values.len());
            // Every long piece, and the longest (first) even when short.
            let long = pieces(&segments).into_iter().enumerate().filter(|(k, p)| *k == 0 || p.len() >= LABEL_FROM);
            let labels = long.filter_map(|(_, p)| label_point(&p, size));
            let boxes = labels.map(|at| {
                EmptyElement::at(place(at))
                    + Rectangle::new([(-w, -h), (w, h)], WHITE.mix(0.9).filled())
                    + Text::new(words.clone(), (0, 0), style.clone())
            });
            chart.draw_series(boxes)?;
        }
        self.scale.draw_bar(&bar, &self.bar, 16, 64)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::road::iso2631::comfort_label;

    #[test]
    fn iso_limits_are_where_the_comfort_label_changes() {
        for l in ISO_LIMITS {
            assert_ne!(comfort_label(l * (1.0 - 1e-9)), comfort_label(l * (1.0 + 1e-9)), "{l}");
        }
    }

    #[test]
    fn the_best_cell_is_the_extreme_of_the_feasible_ones() {
        let z = vec![vec![3.0, 1.0, f64::NAN], vec![0.5, 2.0, 4.0]];
        let none = vec![vec![false; 3]; 2];
        assert_eq!(best_cell(&z, &none, Best::Min), Some((0, 1)));
        assert_eq!(best_cell(&z, &none, Best::Max), Some((2, 1)));
        assert_eq!(best_cell(&z, &none, Best::None), None);
        // the least cell infeasible: the next one
        let mut out = none.clone();
        out[1][0] = true;
        assert_eq!(best_cell(&z, &out, Best::Min), Some((1, 0)));
        assert_eq!(best_cell(&z, &vec![vec![true; 3]; 2], Best::Min), None);
    }

    /// A heatmap of known values: z = 0 … 5 over x = 0, 1, 2 and y = 0, 1, one cell missing
    /// and one outside the feasible set.
    fn known() -> Heatmap {
        use crate::plot::sweep::Spacing;
        let sweep = |name: &'static str, n: usize| Sweep {
            name,
            unit: "m",
            values: (0..n).map(|i| i as f64).collect(),
            spacing: Spacing::Linear,
        };
        let mut infeasible = vec![vec![false; 3]; 2];
        infeasible[0][2] = true;
        Heatmap {
            title: "known".into(),
            subtitle: "known cells".into(),
            x: sweep("x", 3),
            y: sweep("y", 2),
            z: vec![vec![0.0, 1.0, 2.0], vec![3.0, f64::NAN, 5.0]],
            scale: ColourScale::new(0.0, 5.0),
            bar: "z [m]".into(),
            contours: Vec::new(),
            unit: "m".into(),
            boundaries: Vec::new(),
            infeasible,
            best: None,
        }
    }

    /// The maps from value to pixel of the heatmap's x and y axes, read off its tick labels
    /// (the colour bar's, right of x = 1000 px, left out).
    fn axes(fig: &Heatmap) -> (impl Fn(f64) -> f64, impl Fn(f64) -> f64) {
        crate::plot::figure::record::linear_axes_where(fig, |r| r.2 < 1000)
    }

    /// Each cell is filled with its value's colour (six values, six colours), the missing
    /// cell grey, the infeasible cell its colour washed with white, and the margins around
    /// the cells background.
    #[test]
    fn known_cells_have_their_colours() {
        use crate::plot::colour::MISSING;
        use crate::plot::figure::record::{at, pixels};
        let fig = known();
        let (px, py) = axes(&fig);
        let image = pixels(&fig);
        let pixel = |x: f64, y: f64| at(&image, (px(x).round() as i32, py(y).round() as i32));
        let near = |got: [u8; 3], want: RGBColor| {
            got.iter().zip([want.0, want.1, want.2]).all(|(&g, w)| (i32::from(g) - i32::from(w)).abs() <= 3)
        };
        let washed = |c: RGBColor| {
            let w = |v: u8| (0.45 * f64::from(v) + 0.55 * 255.0).round() as u8;
            RGBColor(w(c.0), w(c.1), w(c.2))
        };
        for (c, r, want) in [
            (0, 0, fig.scale.colour(0.0)),
            (1, 0, fig.scale.colour(1.0)),
            (2, 0, washed(fig.scale.colour(2.0))),
            (0, 1, fig.scale.colour(3.0)),
            (1, 1, MISSING),
            (2, 1, fig.scale.colour(5.0)),
        ] {
            // the centre of the cell and a point near its corner
            for (dx, dy) in [(0.0, 0.0), (0.4, -0.4)] {
                let got = pixel(c as f64 + dx, r as f64 + dy);
                assert!(near(got, want), "cell ({c}, {r}) at +({dx}, {dy}): {got:?}, not {want:?}");
            }
        }
        let colours: std::collections::HashSet<[u8; 3]> =
            (0..3).flat_map(|c| (0..2).map(move |r| (c, r))).map(|(c, r)| pixel(c as f64, r as f64)).collect();
        assert_eq!(colours.len(), 6, "a colour per value");
        for (x, y) in [(-0.5, 1.5), (2.5, 1.5), (2.5, 0.5), (1.0, 1.5)] {
            for (dx, dy) in [(0, -8), (8, 0)].into_iter().filter(|d| (d.0 > 0) == (x > 2.0)) {
                let p = (px(x).round() as i32 + dx, py(y).round() as i32 + dy);
                assert_eq!(at(&image, p), [255, 255, 255], "outside the cells at {p:?}");
            }
        }
    }

    #[test]
    fn node_colours_are_clipped_to_their_quantiles() {
        let mut v: Vec<f64> = (0..100).map(|i| -0.1 - 0.02 * f64::from(i)).collect();
        v.push(f64::NEG_INFINITY);
        v.push(-1e6);
        let (scale, clipped) = colour_range("d_front", &v);
        assert!(clipped && scale.lo > -NODE_CLIP && scale.hi < -0.1, "{scale:?}");
        let (scale, clipped) = colour_range("dlc", &[0.1, 0.3, 0.2]);
        assert!(!clipped && (scale.lo - 0.1).abs() < 1e-15 && (scale.hi - 0.3).abs() < 1e-15);
    }
}
