//! The plots of an `[optimize]` study. `optimum`: the optimum per point of the axes against
//! the first swept axis, one panel per design input, one for the objective and one per
//! constrained output with its bound drawn dashed (a curve on it is an active
//! constraint); one line per value of a second swept axis. `pareto`, with a trade-off
//! curve: the ε-constraint curves, objective against the traded column, one per point of
//! the axes.

use super::axis::AxisCoord;
use super::figure::{
    AXIS, BOUND, DrawResult, Figure, NOTE, SAMPLE, TICK, colour, header, legend, quiet_corner, save, text, xy_chart,
};
use super::read::{self, Table};
use super::sweep::Sweep;
use super::{PlotError, Plots, label};
use crate::eval::optimize::NOT_CONVERGED;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::PathBuf;

/// One panel: a column against the swept axis, a line per group, and an optional bound.
pub(crate) struct Panel {
    pub name: String,
    pub unit: String,
    pub lines: Vec<Vec<(f64, f64)>>,
    /// Rows that are not ok (infeasible, an evaluation that failed), drawn as black rings.
    pub failed: Vec<(f64, f64)>,
    /// Rows `not converged` (the best feasible design found), on their group's line and
    /// drawn as hollow markers of its colour: (group, point).
    pub unconverged: Vec<(usize, (f64, f64))>,
    pub bound: Option<(f64, &'static str)>,
    /// A design input's box (its panel spans it, in log where the search does).
    pub span: Option<AxisCoord>,
}

/// Columns against a swept axis, a panel each (the `optimum` and `lines` plots).
pub(crate) struct OptimumPlot {
    pub title: String,
    pub subtitle: String,
    pub sweep: Sweep,
    pub groups: Vec<String>,
    pub panels: Vec<Panel>,
}

/// Draws `optimum`.
pub(crate) fn draw(p: &Plots) -> Result<Vec<PathBuf>, PlotError> {
    let study = p.study;
    let Some(opt) = &study.optimize else {
        return Err(p.unsuitable("optimum", "the study has no [optimize] table".into()));
    };
    let swept: Vec<usize> = (0..study.dims.len()).filter(|&d| study.axes[study.dims[d][0]].values.len() > 1).collect();
    let Some(&xd) = swept.first() else {
        return Err(p.unsuitable("optimum", "it needs a swept axis".into()));
    };
    let mut names: Vec<&str> = opt.vary.iter().map(|v| v.name).collect();
    names.push(opt.objective_name);
    let constrained: Vec<&str> = opt
        .subject_to
        .iter()
        .filter_map(|c| study.model.outputs().iter().find(|o| o.name == c.column).map(|o| o.name))
        .collect();
    names.extend(constrained.iter().copied().filter(|n| *n != opt.objective_name));
    let t = p.results(&[&["status", "pareto_index"][..], &names].concat())?;
    let points = t.points();
    let sweep = Sweep::new(study, xd);
    let group_dim = swept.get(1).copied();
    let groups = groups(study, group_dim);
    let last = opt.pareto.as_ref().map(|c| (c.points - 1) as f64);
    let index = t.num("pareto_index");
    let outer_of = |i: usize| points[i] / opt.rows_per_point();
    let mut panels = Vec::new();
    for name in &names {
        let v = t.require("optimum", name, "the optimisation's columns are always written")?;
        let mut lines = vec![Vec::new(); groups.len()];
        let mut failed = Vec::new();
        let mut unconverged = Vec::new();
        for i in 0..t.rows {
            if let (Some(last), Some(index)) = (last, index)
                && index[i].total_cmp(&last).is_ne()
            {
                continue;
            }
            let idx = p.dim_indices(outer_of(i));
            // the other swept axes at their first value
            let others_first = swept.iter().all(|&d| d == xd || Some(d) == group_dim || idx[d] == 0);
            let g = group_dim.map_or(0, |g| idx[g]);
            if !others_first || g >= groups.len() {
                continue;
            }
            let point = (sweep.centre(idx[xd]), v[i]);
            if t.ok(i) {
                lines[g].push(point);
            } else if not_converged(&t, i) {
                // the best feasible design found: on its line, marked hollow
                lines[g].push(point);
                unconverged.push((g, point));
            } else {
                failed.push(point);
            }
        }
        for line in &mut lines {
            line.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        let bound = opt
            .subject_to
            .iter()
            .find(|c| c.column == *name)
            .map(|c| (c.value, if c.bound == crate::study::expr::Bound::AtMost { "≤" } else { "≥" }));
        let span = opt.vary.iter().find(|v| v.name == *name).map(|v| {
            if crate::numeric::constrained::Variable::new(v.lo, v.hi).log {
                AxisCoord::log(v.lo, v.hi)
            } else {
                AxisCoord::linear(v.lo, v.hi)
            }
        });
        panels.push(Panel {
            name: name.to_string(),
            unit: t.unit(name).to_string(),
            lines,
            failed,
            unconverged,
            bound,
            span,
        });
    }
    let sense = if opt.maximize { "maximum" } else { "minimum" };
    let fig = OptimumPlot {
        title: format!("{}: {sense} of {} per {}", study.name, opt.objective_name, label::symbol(sweep.name)),
        subtitle: format!(
            "{}Dashed black: the bounds (a line on one is an active constraint); hollow: not converged (the best feasible design found); black rings: other rows not ok.",
            label::lead(&study.description)
        ),
        sweep,
        groups,
        panels,
    };
    save(&fig, &p.plots_dir()?, "optimum")
}

/// Whether row `i` is an optimisation's `not converged` (its design is the best feasible one
/// found, so it is drawn, marked).
fn not_converged(t: &Table, i: usize) -> bool {
    t.text("status").is_some_and(|s| s[i] == NOT_CONVERGED)
}

/// The legend labels of the lines, one per value of the grouping dimension (at most eight;
/// one unlabelled line without one).
pub(crate) fn groups(study: &crate::study::Study, group_dim: Option<usize>) -> Vec<String> {
    match group_dim {
        Some(g) => {
            let s = Sweep::new(study, g);
            (0..s.values.len().min(8)).map(|i| format!("{} = {}", label::symbol(s.name), s.value_text(i))).collect()
        }
        None => vec![String::new()],
    }
}

/// The span of a panel's y axis: the finite values, padded.
pub(crate) fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) =
        values.filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    // at least 2 % of the values' size, so that a flat line is drawn flat, not as noise
    let pad = 0.08 * (hi - lo).max(0.25 * 0.02 * lo.abs().max(hi.abs())).max(1e-300);
    (lo - pad, hi + pad)
}

impl OptimumPlot {
    /// The number of columns of panels.
    fn columns(&self) -> usize {
        if self.panels.len() > 3 { 2 } else { 1 }
    }

    /// Panel `k` in `cell`: its column against the sweep, its lines, bound and marked rows,
    /// and the legend where they leave room; the x title on the bottom row only.
    fn draw_panel<DB: DrawingBackend>(&self, k: usize, panel: &Panel, cell: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let (n, cols) = (self.panels.len(), self.columns());
        let all = panel.lines.iter().flatten().chain(&panel.failed).map(|p| p.1);
        let (y0, y1) = range(all.chain(panel.bound.map(|b| b.0)));
        let y = panel.span.clone().unwrap_or(AxisCoord::linear(y0, y1));
        let bottom = k + cols >= n;
        // a tick label every 36 pixels at most, so that labels never pile up
        let height = cell.dim_in_pixel().1 as usize;
        let y_labels = (height.saturating_sub(if bottom { 60 } else { 36 }) / 36).clamp(2, 10);
        let mut chart = ChartBuilder::on(cell)
            .margin(8)
            .margin_right(24)
            .x_label_area_size(if bottom { 52 } else { 28 })
            .y_label_area_size(96)
            .build_cartesian_2d(self.sweep.coord(), y.clone())?;
        let x_desc = if bottom { self.sweep.title() } else { String::new() };
        chart
            .configure_mesh()
            .x_desc(x_desc)
            .y_desc(label::titled(&panel.name, &panel.unit))
            .y_labels(y_labels)
            .label_style(text(TICK))
            .axis_desc_style(text(AXIS * 0.8))
            .bold_line_style(RGBColor(215, 215, 215))
            .light_line_style(RGBColor(243, 243, 243))
            .draw()?;
        if let Some((b, sign)) = panel.bound {
            let (x0, x1) = (self.sweep.edges(0).0, self.sweep.edges(self.sweep.values.len() - 1).1);
            let style = BOUND.stroke_width(2);
            chart
                .draw_series(DashedLineSeries::new([(x0, b), (x1, b)], 8, 6, style))?
                .label(format!("{} {sign} {}", panel.name, label::value(b)))
                .legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (SAMPLE * 2 / 5, 0)], style)
                        + PathElement::new(vec![(SAMPLE * 3 / 5, 0), (SAMPLE, 0)], style)
                });
        }
        for (g, line) in panel.lines.iter().enumerate() {
            let c = colour(g);
            let series = chart.draw_series(LineSeries::new(line.iter().copied(), c.stroke_width(3)))?;
            if k == 0 && !self.groups[g].is_empty() {
                let name = self.groups[g].clone();
                series
                    .label(name)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + SAMPLE, y)], c.stroke_width(3)));
            }
            chart.draw_series(line.iter().map(|&p| Circle::new(p, 3, c.filled())))?;
        }
        if !panel.unconverged.is_empty() {
            chart.draw_series(panel.unconverged.iter().map(|&(_, p)| Circle::new(p, 6, WHITE.filled())))?;
            chart
                .draw_series(panel.unconverged.iter().map(|&(g, p)| Circle::new(p, 6, colour(g).stroke_width(2))))?
                .label(NOT_CONVERGED)
                .legend(|(x, y)| Circle::new((x + SAMPLE / 2, y), 5, BLACK.stroke_width(2)));
        }
        if !panel.failed.is_empty() {
            chart
                .draw_series(panel.failed.iter().map(|&p| Circle::new(p, 6, BOUND.stroke_width(2))))?
                .label("not ok")
                .legend(move |(x, y)| Circle::new((x + SAMPLE / 2, y), 5, BOUND.stroke_width(2)));
        }
        let has_labels = panel.bound.is_some()
            || (k == 0 && self.groups.len() > 1)
            || !panel.unconverged.is_empty()
            || !panel.failed.is_empty();
        if has_labels {
            let xs = self.sweep.coord();
            let pts = panel.lines.iter().flatten().map(|p| (xs.fraction(p.0), y.fraction(p.1)));
            legend(&mut chart.configure_series_labels(), quiet_corner(pts)).label_font(text(NOTE * 0.9)).draw()?;
        }

        Ok(())
    }
}

impl Figure for OptimumPlot {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let area = header(root, &self.title, &self.subtitle)?;
        let cols = self.columns();
        let cells = area.split_evenly((self.panels.len().div_ceil(cols), cols));
        for (k, (panel, cell)) in self.panels.iter().zip(&cells).enumerate() {
            self.draw_panel(k, panel, cell)?;
        }
        Ok(())
    }
}

/// The ε-constraint curves of a study with `[optimize] pareto`.
struct CurvePlot {
    title: String,
    subtitle: String,
    x_desc: String,
    y_desc: String,
    curves: Vec<(String, Vec<(f64, f64)>)>,
    /// The curves' `not converged` rows (on their curve, drawn hollow): (curve, point).
    unconverged: Vec<(usize, (f64, f64))>,
    /// A grid study's designs matching each curve's point of the axes (`[output] cloud`).
    clouds: Vec<Vec<(f64, f64)>>,
    /// The cloud's study, when drawn.
    cloud: Option<String>,
}

/// Draws `pareto` for an optimisation with a trade-off curve: objective (x) against the
/// traded column (y), as the grid's Pareto plot draws comfort against road holding.
pub(crate) fn draw_curves(p: &Plots) -> Result<Vec<PathBuf>, PlotError> {
    let study = p.study;
    let Some((opt, curve)) = study.optimize.as_ref().and_then(|o| o.pareto.as_ref().map(|c| (o, c))) else {
        return Err(p.unsuitable("pareto", "the optimisation has no trade-off curve".into()));
    };
    let (xc, yc) = (opt.objective_name, curve.name);
    let axes: Vec<&str> = study.axes.iter().map(|a| a.name).collect();
    let t = p.results(&[&["status", xc, yc][..], &axes].concat())?;
    let points = t.points();
    let (x, y) = (t.require("pareto", xc, "always written")?, t.require("pareto", yc, "always written")?);
    let mut curves: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    let mut by_outer: std::collections::BTreeMap<u64, Vec<(f64, f64)>> = Default::default();
    let mut first_row: std::collections::BTreeMap<u64, usize> = Default::default();
    let mut unconverged_rows: std::collections::BTreeMap<u64, Vec<(f64, f64)>> = Default::default();
    for i in (0..t.rows).filter(|&i| t.ok(i) || not_converged(&t, i)) {
        by_outer.entry(points[i] / curve.points).or_default().push((x[i], y[i]));
        first_row.entry(points[i] / curve.points).or_insert(i);
        if !t.ok(i) {
            unconverged_rows.entry(points[i] / curve.points).or_default().push((x[i], y[i]));
        }
    }
    let mut unconverged = Vec::new();
    let names = if t.rows == 0 { Vec::new() } else { label::varying(study, &t, &(0..t.rows).collect::<Vec<_>>()) };
    let mut rows_of_curves = Vec::new();
    for (k, (outer, mut line)) in by_outer.into_iter().take(8).enumerate() {
        line.sort_by(|a, b| b.1.total_cmp(&a.1));
        unconverged.extend(unconverged_rows.get(&outer).into_iter().flatten().map(|&p| (k, p)));
        let row = first_row[&outer];
        let name =
            if names.is_empty() { "ε-constraint curve".to_string() } else { label::point_label(&t, &names, row) };
        curves.push((name, line));
        rows_of_curves.push(row);
    }
    let (clouds, cloud) = cloud(p, &t, &axes, (xc, yc), &rows_of_curves)?;
    let cloud_note = match (&study.output.cloud, &cloud) {
        (Some(_), Some(name)) => format!(" Dots: the {name} grid."),
        (Some(name), None) => format!(" ({name}: no results beside this folder to draw.)"),
        _ => String::new(),
    };
    let fig = CurvePlot {
        title: format!("{}: exact trade-off of {xc} against {yc}", study.name),
        subtitle: format!(
            "{}Each point is an optimum with {yc} ≤ ε (hollow: not converged, the best feasible design found); lower left is better.{cloud_note}",
            label::lead(&study.description)
        ),
        x_desc: label::titled(xc, t.unit(xc)),
        y_desc: label::titled(yc, t.unit(yc)),
        curves,
        unconverged,
        clouds,
        cloud,
    };
    save(&fig, &p.plots_dir()?, "pareto")
}

/// The designs of the grid study named by `[output] cloud` (a folder beside this study's)
/// whose values of this study's axes are those of each curve's row, and the study's name;
/// nothing when it has no results there.
type Clouds = (Vec<Vec<(f64, f64)>>, Option<String>);

fn cloud(p: &Plots, t: &Table, axes: &[&str], (xc, yc): (&str, &str), rows: &[usize]) -> Result<Clouds, PlotError> {
    let Some(name) = &p.study.output.cloud else { return Ok((Vec::new(), None)) };
    let root = p.dir.root().parent().unwrap_or(std::path::Path::new(".")).join(name);
    let grid = crate::sink::OutputDir::existing(&root);
    if read::part_files(&grid.results()).is_empty() {
        return Ok((Vec::new(), None));
    }
    let g = Table::read(&grid.results(), &[&["status", xc, yc][..], axes].concat())?;
    let (Some(gx), Some(gy)) = (g.num(xc), g.num(yc)) else { return Ok((Vec::new(), None)) };
    let matches = |i: usize, row: usize| {
        axes.iter().all(|a| match (g.num(a), t.num(a)) {
            (Some(gv), Some(tv)) => (gv[i] - tv[row]).abs() <= 1e-12 * tv[row].abs(),
            _ => true,
        })
    };
    let clouds = rows
        .iter()
        .map(|&row| (0..g.rows).filter(|&i| g.ok(i) && matches(i, row)).map(|i| (gx[i], gy[i])).collect())
        .collect();
    Ok((clouds, Some(name.clone())))
}

impl Figure for CurvePlot {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let area = header(root, &self.title, &self.subtitle)?;
        let all = || self.curves.iter().flat_map(|c| c.1.iter().copied());
        // the axes span the curves and the part of the cloud near them
        let (cx1, cy1) = (
            all().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max) * 1.6,
            all().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max) * 1.6,
        );
        let near = || self.clouds.iter().flatten().copied().filter(|p| p.0 <= cx1 && p.1 <= cy1);
        let ((x0, x1), (y0, y1)) = (range(all().chain(near()).map(|p| p.0)), range(all().chain(near()).map(|p| p.1)));
        let (xa, ya) = (AxisCoord::linear(x0, x1), AxisCoord::linear(y0, y1));
        let corner = quiet_corner(all().map(|p| (xa.fraction(p.0), ya.fraction(p.1))));
        let mut chart = xy_chart(&area, (xa, ya), (&self.x_desc, &self.y_desc))?;
        for (k, cloud) in self.clouds.iter().enumerate() {
            let c = colour(k).mix(0.3);
            let inside = cloud.iter().copied().filter(|p| (x0..=x1).contains(&p.0) && (y0..=y1).contains(&p.1));
            let series = chart.draw_series(inside.map(|p| Circle::new(p, 2, c.filled())))?;
            if k == 0
                && let Some(name) = &self.cloud
            {
                let grey = RGBColor(150, 150, 150);
                series
                    .label(format!("{name} grid designs"))
                    .legend(move |(x, y)| Circle::new((x + SAMPLE / 2, y), 3, grey.filled()));
            }
        }
        for (k, (name, line)) in self.curves.iter().enumerate() {
            let c = colour(k);
            chart.draw_series(LineSeries::new(line.iter().copied(), c.stroke_width(3)))?;
            chart.draw_series(line.iter().map(|&p| Circle::new(p, 4, c.filled())))?.label(name.clone()).legend(
                move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (SAMPLE, 0)], c.stroke_width(3))
                        + Circle::new((SAMPLE / 2, 0), 4, c.filled())
                },
            );
        }
        if !self.unconverged.is_empty() {
            chart.draw_series(self.unconverged.iter().map(|&(_, p)| Circle::new(p, 6, WHITE.filled())))?;
            chart
                .draw_series(self.unconverged.iter().map(|&(k, p)| Circle::new(p, 6, colour(k).stroke_width(2))))?
                .label(NOT_CONVERGED)
                .legend(|(x, y)| Circle::new((x + SAMPLE / 2, y), 5, BLACK.stroke_width(2)));
        }
        legend(&mut chart.configure_series_labels(), corner).draw()?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::figure::record::{overlapping, texts};
    use crate::plot::sweep::Spacing;

    /// An optimum of five panels as a study of two design inputs and two bounds draws them:
    /// the inputs over their log boxes (one decade and a half, three decades), an objective
    /// that barely changes (0.2651 four times), a bound active at every point (0.015 five
    /// times), and a second bound met with room.
    fn known(sweep: Sweep) -> OptimumPlot {
        let n = sweep.values.len();
        let along = |f: &dyn Fn(f64) -> f64| -> Vec<Vec<(f64, f64)>> {
            (0..2).map(|g| (0..n).map(|i| (sweep.centre(i), f(i as f64 + 0.3 * f64::from(g)))).collect()).collect()
        };
        let panel = |name: &str, lines, bound, span| Panel {
            name: name.into(),
            unit: "-".into(),
            lines,
            failed: Vec::new(),
            unconverged: Vec::new(),
            bound,
            span,
        };
        let panels = vec![
            panel("k", along(&|t| 12000.0 + 9000.0 * t), None, Some(AxisCoord::log(9000.0, 110000.0))),
            panel("c", along(&|t| 400.0 * 2f64.powf(t)), None, Some(AxisCoord::log(300.0, 10000.0))),
            panel("rms_body_acc_wk", along(&|t| 0.26488 + 2e-5 * t), None, None),
            panel("dlc", along(&|_| 0.015), Some((0.015, "≤")), None),
            panel("rms_travel", along(&|t| 0.006 + 1e-4 * t), Some((0.01, "≤")), None),
        ];
        let groups = vec!["m_n/m_s = 0.1".into(), "m_n/m_s = 0.2".into()];
        OptimumPlot { title: "optimum".into(), subtitle: "known optima".into(), sweep, groups, panels }
    }

    /// The figure with panel `k` alone drawn, where the whole figure draws it.
    struct Alone<'a>(&'a OptimumPlot, usize);

    impl Figure for Alone<'_> {
        fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
        where
            DB::ErrorType: 'static,
        {
            let (fig, k) = (self.0, self.1);
            let area = header(root, &fig.title, &fig.subtitle)?;
            let cols = fig.columns();
            let cells = area.split_evenly((fig.panels.len().div_ceil(cols), cols));
            fig.draw_panel(k, &fig.panels[k], &cells[k])
        }
    }

    /// The tick labels of a figure of one panel: those along x (the lowest row of numbers)
    /// and those along y.
    fn ticks(fig: &impl Figure) -> (Vec<String>, Vec<String>) {
        let numbers: Vec<(String, i32)> = texts(fig)
            .into_iter()
            .filter(|(t, _)| t.replace('−', "-").parse::<f64>().is_ok())
            .map(|(t, r)| (t, r.3))
            .collect();
        let bottom = numbers.iter().map(|n| n.1).max().unwrap_or(0);
        let (xs, ys): (Vec<_>, Vec<_>) = numbers.into_iter().partition(|n| (n.1 - bottom).abs() <= 3);
        (xs.into_iter().map(|n| n.0).collect(), ys.into_iter().map(|n| n.0).collect())
    }

    /// Every panel of the optimum plots, over a linear and a logarithmic sweep, labels its
    /// ticks on both axes with distinct texts (they repeated 0.015 and 0.2651, and piled up
    /// 100000 90000 80000 on a log axis), and no two texts of the figure touch.
    #[test]
    fn optimum_tick_labels_are_distinct_and_apart() {
        let linear = Sweep { name: "u", unit: "m/s", values: vec![10.0, 20.0, 30.0, 40.0], spacing: Spacing::Linear };
        let log = Sweep {
            name: "k",
            unit: "N/m",
            values: (0..6).map(|i| 10000.0 * 10f64.powf(f64::from(i) / 5.0)).collect(),
            spacing: Spacing::Log,
        };
        for sweep in [linear, log] {
            let fig = known(sweep);
            for k in 0..fig.panels.len() {
                let (xs, ys) = ticks(&Alone(&fig, k));
                for (axis, labels) in [("x", &xs), ("y", &ys)] {
                    let distinct: std::collections::HashSet<&String> = labels.iter().collect();
                    let what = format!("{}, panel {}, {axis}: {labels:?}", fig.sweep.name, fig.panels[k].name);
                    assert!(labels.len() >= 2 && distinct.len() == labels.len(), "{what}");
                }
            }
            assert!(overlapping(&fig).is_empty(), "{}: {:?}", fig.sweep.name, overlapping(&fig));
        }
    }
}
