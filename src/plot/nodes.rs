//! The nodes of bounce and pitch (Fig. 10.17, exercises 10.10.1–2, the design chart of
//! section 10.7): node positions (positive rearward) versus η (or ρ, when it takes more
//! values), one colour per value of the other, with the axles and G_s marked. Other swept
//! axes are held at their first value. Nodes beyond ±[`Y_CLIP`] (a node at infinity at
//! η = 1) are clipped; a marked point beyond the range is drawn as an arrowhead on the border
//! with its value.

use super::axis::AxisCoord;
use super::figure::{
    AXIS, DrawResult, Figure, NOTE, SAMPLE, TICK, clip, colour, header, legend, quiet_corner, sample_line, save, text,
};
use super::frf::evenly;
use super::{PlotError, Plots, label};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::PathBuf;

/// The y axis spans ±this \[m\].
const Y_CLIP: f64 = 8.0;
/// At most this many curves (evenly chosen).
const MAX_GROUPS: usize = 5;
/// Points are marked when a curve has at most this many.
const MARK_UP_TO: usize = 15;

struct Group {
    label: String,
    /// Per node series, (x, d) sorted by x.
    series: [Vec<(f64, f64)>; 2],
}

struct NodesPlot {
    title: String,
    subtitle: String,
    x_desc: String,
    x: (f64, f64),
    /// Curves are not drawn across η = 1, where a node passes through infinity.
    split_at_one: bool,
    /// Few points: markers, and the d_rear/d_front of the exercise tables.
    marked: bool,
    names: [&'static str; 2],
    groups: Vec<Group>,
    a1: f64,
    a2: f64,
}

/// The distinct values of a swept axis.
fn distinct(study: &crate::study::Study, axis: usize) -> usize {
    let v = &study.axes[axis].values;
    let mut values: Vec<f64> = (0..v.len()).map(|i| v.value(i)).collect();
    values.sort_by(f64::total_cmp);
    values.dedup();
    values.len()
}

/// The x axis (η or ρ, whichever takes more values, η on a tie; else the first swept axis)
/// and the axis of the curves (the other of η, ρ, if swept).
fn choose_axes(p: &Plots) -> Result<(usize, Option<usize>), PlotError> {
    let study = p.study;
    let swept = |name: &str| study.axes.iter().position(|a| a.name == name && a.values.len() > 1);
    match (swept("eta"), swept("rho")) {
        (Some(e), Some(r)) if distinct(study, r) > distinct(study, e) => Ok((r, Some(e))),
        (Some(e), r) => Ok((e, r)),
        (None, Some(r)) => Ok((r, None)),
        (None, None) => match study.axes.iter().position(|a| a.values.len() > 1) {
            Some(a) => Ok((a, None)),
            None => Err(p.unsuitable("nodes", "it needs a swept axis (eta or rho, best)".into())),
        },
    }
}

/// The rows of each curve, sorted by x: one curve per value of `g` (up to [`MAX_GROUPS`],
/// evenly chosen), or a single curve; with the curve's value.
fn curves(rows: &[usize], x: &[f64], g: Option<&[f64]>) -> Vec<(f64, Vec<usize>)> {
    let mut keys: Vec<f64> = g.map(|g| rows.iter().map(|&i| g[i]).collect()).unwrap_or_else(|| vec![f64::NAN]);
    keys.sort_by(f64::total_cmp);
    keys.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 || (a.is_nan() && b.is_nan()));
    let member = |i: usize, k: f64| g.is_none_or(|g| (g[i] - k).abs() <= 1e-12);
    evenly(keys, MAX_GROUPS)
        .into_iter()
        .map(|k| {
            let mut m: Vec<usize> = rows.iter().copied().filter(|&i| member(i, k)).collect();
            m.sort_by(|&i, &j| x[i].total_cmp(&x[j]));
            (k, m)
        })
        .collect()
}

/// Draws `nodes`.
pub(crate) fn draw(p: &Plots) -> Result<Vec<PathBuf>, PlotError> {
    let study = p.study;
    let (x_axis, group_axis) = choose_axes(p)?;
    let (x_name, group_name) = (study.axes[x_axis].name, group_axis.map(|g| study.axes[g].name));
    let mut wanted = vec!["status", "a1", "a2", "d_rear", "d_front", "d_1", "d_2", x_name];
    wanted.extend(group_name);
    let t = p.results(&wanted)?;
    let dim_of = |axis: usize| study.dims.iter().position(|d| d.contains(&axis));
    let used: Vec<usize> = [Some(x_axis), group_axis].into_iter().flatten().filter_map(dim_of).collect();
    let indices: Vec<Vec<usize>> = t.points().into_iter().map(|pt| p.dim_indices(pt)).collect();
    let rows: Vec<usize> = (0..t.rows)
        .filter(|&i| t.ok(i) && indices[i].iter().enumerate().all(|(d, &k)| used.contains(&d) || k == 0))
        .collect();
    let col = |name: &str| t.num(name).unwrap_or_default();
    let x = col(x_name);
    let curves = curves(&rows, x, group_name.map(col));
    let marked = curves.iter().all(|(_, m)| m.len() <= MARK_UP_TO);
    let names = node_columns(&t, marked)?;
    let groups = curves
        .iter()
        .map(|(k, m)| Group {
            label: group_name.map(|n| format!("{} = {}", label::symbol(n), label::value(*k))).unwrap_or_default(),
            series: names.map(|n| m.iter().map(|&i| (x[i], col(n)[i])).collect()),
        })
        .collect();
    let xs = rows.iter().map(|&i| x[i]);
    let (lo, hi) = (xs.clone().fold(f64::INFINITY, f64::min), xs.fold(f64::NEG_INFINITY, f64::max));
    let pad = 0.05 * (hi - lo).max(0.1);
    let first = rows.first().copied().unwrap_or(0);
    let fixed = if study.dims.len() > used.len() { " Other swept axes at their first value." } else { "" };
    let fig = NodesPlot {
        title: format!("{}: nodes of the two modes versus {}", study.name, label::symbol(x_name)),
        subtitle: format!("{}{}", label::lead(&study.description), fixed.trim_start()),
        x_desc: label::titled(x_name, t.unit(x_name)),
        x: (lo - pad, hi + pad),
        split_at_one: x_name == "eta",
        marked,
        names,
        groups,
        a1: col("a1").get(first).copied().unwrap_or(f64::NAN),
        a2: col("a2").get(first).copied().unwrap_or(f64::NAN),
    };
    save(&fig, &p.plots_dir()?, "nodes")
}

/// The node columns drawn: the exercise tables' d_rear, d_front for a few marked points; the
/// modes' d_1, d_2 for curves, since d_rear and d_front swap modes (and jump) at η = 1.
fn node_columns(t: &super::read::Table, marked: bool) -> Result<[&'static str; 2], PlotError> {
    let (rear, modal) = (t.has("d_rear") && t.has("d_front"), t.has("d_1") && t.has("d_2"));
    match (rear, modal) {
        (true, _) if marked || !modal => Ok(["d_rear", "d_front"]),
        (_, true) => Ok(["d_1", "d_2"]),
        _ => Err(PlotError::MissingColumn {
            plot: "nodes",
            column: "`d_rear` and `d_front` (or `d_1` and `d_2`)".into(),
            dir: t.dir.clone(),
            hint: "add them to `[output] columns`",
        }),
    }
}

impl NodesPlot {
    fn describe(&self, s: usize) -> String {
        match self.names[s] {
            "d_rear" => "d_rear, the node behind G_s".into(),
            "d_front" => "d_front, the node ahead of G_s".into(),
            other => format!("{other}, the node of mode {}", &other[2..]),
        }
    }

    /// The pieces of a series drawn as lines: apart across η = 1 when x is η.
    fn pieces(&self, series: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
        let mut pieces: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for (k, &p) in series.iter().enumerate() {
            let crosses = k > 0 && (series[k - 1].0 - 1.0) * (p.0 - 1.0) < 0.0;
            if self.split_at_one && crosses {
                pieces.push(Vec::new());
            }
            pieces.last_mut().expect("one piece at least").push(p);
        }
        pieces.iter().flat_map(|piece| clip(piece, -Y_CLIP, Y_CLIP)).collect()
    }
}

impl Figure for NodesPlot {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let area = header(root, &self.title, &self.subtitle)?;
        let (x, y) = (AxisCoord::linear(self.x.0, self.x.1), AxisCoord::linear(-Y_CLIP, Y_CLIP));
        let points = self.groups.iter().flat_map(|g| g.series.iter().flatten());
        let corner = quiet_corner(points.map(|p| (x.fraction(p.0), y.fraction(p.1).clamp(0.0, 1.0))));
        let mut chart = ChartBuilder::on(&area)
            .margin(16)
            .margin_right(110)
            .x_label_area_size(64)
            .y_label_area_size(90)
            .build_cartesian_2d(x, y)?;
        chart
            .configure_mesh()
            .x_desc(self.x_desc.as_str())
            .y_desc("node position d [m], positive rearward")
            .label_style(text(TICK))
            .axis_desc_style(text(AXIS))
            .bold_line_style(RGBColor(205, 205, 205))
            .light_line_style(RGBColor(240, 240, 240))
            .max_light_lines(1)
            .draw()?;
        self.draw_axles(root, &mut chart)?;
        for (g, group) in self.groups.iter().enumerate() {
            let c = colour(g);
            for (s, series) in group.series.iter().enumerate() {
                self.draw_series(&mut chart, series, c, s == 1)?;
            }
            if group.label.is_empty() {
                continue;
            }
            let r = if self.marked { 5 } else { 0 };
            let entry = chart.draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?.label(group.label.clone());
            entry.legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (SAMPLE, 0)], c.stroke_width(3))
                    + Circle::new((SAMPLE / 2, 0), r, c.filled())
            });
        }
        let style = BLACK.stroke_width(2);
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
            .label(self.describe(0))
            .legend(sample_line(style));
        chart.draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?.label(self.describe(1)).legend(
            move |(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (10, 0)], style)
                    + PathElement::new(vec![(17, 0), (SAMPLE, 0)], style)
            },
        );
        legend(&mut chart.configure_series_labels(), corner).draw()?;
        Ok(())
    }
}

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<AxisCoord, AxisCoord>>;

impl NodesPlot {
    /// The axles (−a1 ahead, +a2 behind) and G_s, labelled in the right margin.
    fn draw_axles<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, chart: &mut Chart<'_, DB>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let grey = RGBColor(90, 90, 90);
        let beside = text(NOTE).color(&grey).pos(Pos::new(HPos::Left, VPos::Center));
        for (y, name) in [(-self.a1, "front axle"), (0.0, "G_s"), (self.a2, "rear axle")] {
            let line = vec![(self.x.0, y), (self.x.1, y)];
            if name == "G_s" {
                chart.draw_series(DashedLineSeries::new(line, 8, 6, grey.stroke_width(1)))?;
            } else {
                chart.draw_series(LineSeries::new(line, grey.stroke_width(2)))?;
            }
            let (px, py) = chart.backend_coord(&(self.x.1, y));
            root.draw_text(name, &beside, (px + 8, py))?;
        }
        Ok(())
    }

    /// One node series of one curve: the clipped line (dashed for the second node) and, for
    /// few points, markers (arrowheads with the value for those beyond the range).
    fn draw_series<DB: DrawingBackend>(
        &self,
        chart: &mut Chart<'_, DB>,
        series: &[(f64, f64)],
        c: RGBColor,
        dashed: bool,
    ) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let width = if self.marked { 2 } else { 3 };
        for run in self.pieces(series) {
            let run = super::figure::thin(run, |p| chart.backend_coord(p), 3);
            if dashed {
                chart.draw_series(DashedLineSeries::new(run, 10, 6, c.stroke_width(width)))?;
            } else {
                chart.draw_series(LineSeries::new(run, c.stroke_width(width)))?;
            }
        }
        if !self.marked {
            return Ok(());
        }
        let inside = series.iter().filter(|p| p.1.abs() <= Y_CLIP);
        chart.draw_series(inside.map(|&p| Circle::new(p, 6, c.filled())))?;
        let beyond = series.iter().filter(|p| p.1.abs() > Y_CLIP && !p.1.is_nan()).map(|&(x, d)| {
            let (edge, tip, below) = if d > 0.0 { (Y_CLIP, -10, true) } else { (-Y_CLIP, 10, false) };
            // The value beside the arrowhead, on the side with room.
            let right = (x - self.x.0) / (self.x.1 - self.x.0) < 0.85;
            let anchor =
                Pos::new(if right { HPos::Left } else { HPos::Right }, if below { VPos::Top } else { VPos::Bottom });
            let at = (if right { 10 } else { -10 }, if below { 4 } else { -4 });
            EmptyElement::at((x, edge))
                + Polygon::new(vec![(0, 0), (-7, -tip), (7, -tip)], c.filled())
                + Text::new(format!("{} m", label::value(d)), at, text(NOTE).color(&c).pos(anchor))
        });
        chart.draw_series(beyond)?;
        Ok(())
    }
}
