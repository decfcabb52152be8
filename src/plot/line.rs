//! A line plot of a chosen column, `{ line = "column", x, by, panels }`: the column against
//! one swept axis, a curve per value of `by` (named in the key below the panels, and at each
//! curve's end by the label placer), a panel per value of `panels` on one y scale so that the
//! panels compare, the other swept axes at their first value; rows not ok ringed black.

use super::axis::AxisCoord;
use super::figure::{AXIS, BOUND, DrawResult, Figure, NOTE, SAMPLE, TICK, colour, header, save, text};
use super::optimum::range;
use super::place::Placer;
use super::sweep::Sweep;
use super::{PlotError, Plots, label};
use crate::study::{LineAxes, LineSpec, Study};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::PathBuf;

/// Curves of at most this many points carry a marker at each.
const MARKED: usize = 40;

/// A curve's name is placed at most this many rings of candidates out from its end.
const END_RINGS: i32 = 3;

/// The height of a line of the key [px].
const KEY_LINE: i32 = 28;

/// One panel: its title (empty when the plot has one panel), each curve's points in x
/// order, and the rows not ok.
pub(crate) struct LinePanel {
    pub title: String,
    pub curves: Vec<Vec<(f64, f64)>>,
    pub failed: Vec<(f64, f64)>,
}

/// A line plot, ready to draw.
pub(crate) struct LinePlot {
    pub title: String,
    pub subtitle: String,
    pub x: Sweep,
    /// The y axis' title, with the column's unit.
    pub y_desc: String,
    /// The curves' names (the values of `by`); one empty name without `by`.
    pub curves: Vec<String>,
    pub panels: Vec<LinePanel>,
}

/// "symbol = value unit" of value `i` of an axis, for the key and the panel titles.
fn named(s: &Sweep, i: usize) -> String {
    let unit = label::unit(s.unit);
    let unit = if unit == "-" { String::new() } else { format!(" {unit}") };
    format!("{} = {}{unit}", label::symbol(s.name), s.value_text(i))
}

/// Draws a chosen line plot.
pub(crate) fn draw(p: &Plots, spec: &LineSpec) -> Result<Vec<PathBuf>, PlotError> {
    let study = p.study;
    let Some(axes) = spec.axes(study) else {
        return Err(p.unsuitable("line", "it needs a swept axis".into()));
    };
    let t = p.results(&["status", spec.column.as_str()])?;
    let v = t.require("line", &spec.column, "add it to [output] columns")?;
    let x = Sweep::of_axis(study, axes.x);
    let (by, panels) = (axes.by.map(|a| Sweep::of_axis(study, a)), axes.panels.map(|a| Sweep::of_axis(study, a)));
    let mut out: Vec<LinePanel> = match &panels {
        Some(s) => (0..s.values.len()).map(|k| named(s, k)).collect(),
        None => vec![String::new()],
    }
    .into_iter()
    .map(|title| LinePanel {
        title,
        curves: vec![Vec::new(); by.as_ref().map_or(1, |s| s.values.len())],
        failed: vec![],
    })
    .collect();
    let (xd, bd, pd) = dims(study, axes);
    let held = held(study, axes);
    for (i, &point) in t.points().iter().enumerate() {
        let idx = p.dim_indices(point);
        if held.iter().any(|&d| idx[d] != 0) || !v[i].is_finite() {
            continue;
        }
        let panel = &mut out[pd.map_or(0, |d| idx[d])];
        let at = (x.centre(idx[xd]), v[i]);
        if t.ok(i) {
            panel.curves[bd.map_or(0, |d| idx[d])].push(at);
        } else {
            panel.failed.push(at);
        }
    }
    out.iter_mut().flat_map(|p| &mut p.curves).for_each(|c| c.sort_by(|a, b| a.0.total_cmp(&b.0)));
    let fig = LinePlot {
        title: format!("{}: {} against {}", study.name, spec.column, label::symbol(x.name)),
        subtitle: subtitle(study, axes, out.iter().any(|p| !p.failed.is_empty())),
        y_desc: label::titled(&spec.column, t.unit(&spec.column)),
        curves: by.as_ref().map_or(vec![String::new()], |s| (0..s.values.len()).map(|k| named(s, k)).collect()),
        x,
        panels: out,
    };
    save(&fig, &p.plots_dir()?, &spec.stem(study))
}

/// The dimensions of x, `by` and `panels`.
fn dims(study: &Study, axes: LineAxes) -> (usize, Option<usize>, Option<usize>) {
    let dim = |a: usize| study.dim_of_axis(a);
    (dim(axes.x), axes.by.map(dim), axes.panels.map(dim))
}

/// The swept dimensions the plot holds at their first value.
fn held(study: &Study, axes: LineAxes) -> Vec<usize> {
    let (xd, bd, pd) = dims(study, axes);
    study.swept_dims().into_iter().filter(|&d| d != xd && Some(d) != bd && Some(d) != pd).collect()
}

/// The subtitle: the description, what the curves and panels are, the values the other swept
/// axes are held at, and the rings when some rows are not ok.
fn subtitle(study: &Study, axes: LineAxes, failed: bool) -> String {
    let symbol = |a: usize| label::symbol(study.axes[a].name);
    let mut words = label::lead(&study.description);
    if let Some(by) = axes.by {
        words.push_str(&format!("A curve per value of {}. ", symbol(by)));
    }
    if let Some(panels) = axes.panels {
        words.push_str(&format!("A panel per value of {}. ", symbol(panels)));
    }
    let held: Vec<String> = held(study, axes).into_iter().map(|d| named(&Sweep::new(study, d), 0)).collect();
    if !held.is_empty() {
        words.push_str(&format!("The other swept axes at their first value: {}. ", held.join(", ")));
    }
    if failed {
        words.push_str("Black rings: rows not ok.");
    }
    words.trim_end().to_string()
}

impl LinePlot {
    /// The y axis every panel shares.
    fn y_axis(&self) -> AxisCoord {
        let all = self.panels.iter().flat_map(|p| p.curves.iter().flatten().chain(&p.failed)).map(|p| p.1);
        let (lo, hi) = range(all);
        AxisCoord::linear(lo, hi)
    }

    /// Where each entry of the key goes in a strip `width` wide (left, top), entry after
    /// entry, a new line when the next would not fit.
    fn key_layout<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<Vec<(i32, i32)>, Box<dyn std::error::Error>>
    where
        DB::ErrorType: 'static,
    {
        let width = root.dim_in_pixel().0 as i32 - 20;
        let (mut x, mut y) = (20, 8);
        let mut at = Vec::new();
        for name in self.curves.iter().filter(|_| self.curves.len() > 1) {
            let w = root.estimate_text_size(name, &text(NOTE))?.0 as i32 + SAMPLE + 36;
            if x > 20 && x + w > width {
                (x, y) = (20, y + KEY_LINE);
            }
            at.push((x, y));
            x += w;
        }
        Ok(at)
    }

    /// The key: a line sample and the name of each curve.
    fn draw_key<DB: DrawingBackend>(&self, strip: &DrawingArea<DB, Shift>, at: &[(i32, i32)]) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        for (g, (&(x, y), name)) in at.iter().zip(&self.curves).enumerate() {
            let c = colour(g);
            strip.draw(&PathElement::new(vec![(x, y + 11), (x + SAMPLE, y + 11)], c.stroke_width(3)))?;
            strip.draw_text(name, &text(NOTE), (x + SAMPLE + 8, y))?;
        }
        Ok(())
    }

    /// One panel in `cell`, its title above it; the x title on the bottom row only, the y
    /// title on the left column only.
    fn draw_panel<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        (panel, cell): (&LinePanel, &DrawingArea<DB, Shift>),
        y: &AxisCoord,
        (bottom, left): (bool, bool),
    ) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let cell = if panel.title.is_empty() {
            cell.clone()
        } else {
            let (top, rest) = cell.split_vertically(28);
            let style = text(NOTE).pos(Pos::new(HPos::Center, VPos::Top));
            top.draw_text(&panel.title, &style, (top.dim_in_pixel().0 as i32 / 2 + 40, 6))?;
            rest
        };
        let (w, h) = cell.dim_in_pixel();
        let mut chart = ChartBuilder::on(&cell)
            .margin(8)
            .margin_right(24)
            .x_label_area_size(if bottom { 52 } else { 28 })
            .y_label_area_size(96)
            .build_cartesian_2d(self.x.coord(), y.clone())?;
        chart
            .configure_mesh()
            .x_desc(if bottom { self.x.title() } else { String::new() })
            .y_desc(if left { self.y_desc.clone() } else { String::new() })
            // a tick label every 90 pixels across and 36 up at most, so that none pile up
            .x_labels((w as usize).saturating_sub(130) / 90)
            .y_labels((h as usize).saturating_sub(if bottom { 60 } else { 36 }) / 36)
            .label_style(text(TICK))
            .axis_desc_style(text(AXIS * 0.8))
            .bold_line_style(RGBColor(215, 215, 215))
            .light_line_style(RGBColor(243, 243, 243))
            .draw()?;
        for (g, curve) in panel.curves.iter().enumerate() {
            let c = colour(g);
            chart.draw_series(LineSeries::new(curve.iter().copied(), c.stroke_width(3)))?;
            if curve.len() <= MARKED {
                chart.draw_series(curve.iter().map(|&p| Circle::new(p, 4, c.filled())))?;
            }
        }
        chart.draw_series(panel.failed.iter().map(|&p| Circle::new(p, 6, BOUND.stroke_width(2))))?;
        if self.curves.len() > 1 {
            let (px, py) = chart.plotting_area().get_pixel_range();
            let pixel = |p: &(f64, f64)| chart.backend_coord(p);
            let markers = panel.curves.iter().flatten().chain(&panel.failed).map(|p| (pixel(p), 6));
            let mut placer = Placer::new((px.start, py.start, px.end, py.end), markers);
            for (g, end) in panel.curves.iter().enumerate().filter_map(|(g, c)| c.last().map(|e| (g, e))) {
                self.label_end(root, &mut placer, &self.curves[g], (pixel(end), colour(g)))?;
            }
        }
        Ok(())
    }

    /// A curve's name at its last point, where the placer finds room near it, with a leader
    /// line when set away from it.
    fn label_end<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        placer: &mut Placer,
        name: &str,
        (anchor, c): ((i32, i32), RGBColor),
    ) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let style = text(NOTE * 0.9).color(&c);
        let (w, h) = root.estimate_text_size(name, &style)?;
        // the key names every curve: a label with no room near its curve's end is left out
        let size = (w as i32 + 4, h as i32 + 2);
        let Some(placed) = placer.place_free(anchor, size, END_RINGS) else { return Ok(()) };
        if placed.leader {
            root.draw(&PathElement::new(vec![anchor, placed.leader_end(anchor, size)], c.mix(0.6).stroke_width(1)))?;
        }
        root.draw(&Text::new(name.to_string(), (placed.at.0 + 2, placed.at.1 + 1), style))?;
        Ok(())
    }
}

impl Figure for LinePlot {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let area = header(root, &self.title, &self.subtitle)?;
        let key = self.key_layout(root)?;
        let key_height = key.last().map_or(0, |k| k.1 + KEY_LINE + 4);
        let (area, strip) = area.split_vertically(area.dim_in_pixel().1 as i32 - key_height);
        let n = self.panels.len();
        let cols = match n {
            1 => 1,
            2 | 4 => 2,
            _ => 3,
        };
        let rows = n.div_ceil(cols);
        let cells = area.split_evenly((rows, cols));
        let y = self.y_axis();
        for (k, cell) in self.panels.iter().zip(&cells).enumerate() {
            self.draw_panel(root, cell, &y, (k + cols >= n, k % cols == 0))?;
        }
        self.draw_key(&strip, &key)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::figure::record::{at, linear_axes, overlapping, pixels};
    use crate::plot::sweep::Spacing;

    /// An axis of values 0, 1, …, n − 1.
    fn across(n: usize) -> Sweep {
        Sweep { name: "u", unit: "m/s", values: (0..n).map(|i| i as f64).collect(), spacing: Spacing::Linear }
    }

    /// One panel of two known curves, y = x and y = 3 − x over x = 0 … 3, and a row not ok
    /// at (1, 2.5).
    fn known() -> LinePlot {
        let rising: Vec<(f64, f64)> = (0..4).map(|i| (f64::from(i), f64::from(i))).collect();
        let falling = rising.iter().map(|&(x, y)| (x, 3.0 - y)).collect();
        LinePlot {
            title: "known".into(),
            subtitle: "known curves".into(),
            x: across(4),
            y_desc: "dlc [-]".into(),
            curves: vec!["c = 1000 N s/m".into(), "c = 2000 N s/m".into()],
            panels: vec![LinePanel { title: String::new(), curves: vec![rising, falling], failed: vec![(1.0, 2.5)] }],
        }
    }

    fn near(got: [u8; 3], want: RGBColor) -> bool {
        got.iter().zip([want.0, want.1, want.2]).all(|(&g, w)| (i32::from(g) - i32::from(w)).abs() <= 12)
    }

    /// The pixels where the known curves run carry their colours (markers and the lines
    /// between them), the row not ok is a dark ring, and the chart is background where no
    /// curve is.
    #[test]
    fn known_curves_are_drawn_where_they_lie() {
        let fig = known();
        let (px, py) = linear_axes(&fig);
        let image = pixels(&fig);
        let pixel = |x: f64, y: f64| at(&image, (px(x).round() as i32, py(y).round() as i32));
        for (x, y, c) in [(0.0, 0.0, 0), (3.0, 3.0, 0), (0.5, 0.5, 0), (2.5, 2.5, 0), (0.0, 3.0, 1), (2.5, 0.5, 1)] {
            assert!(near(pixel(x, y), colour(c)), "curve {c} at ({x}, {y}): {:?}", pixel(x, y));
        }
        let (cx, cy) = (px(1.0).round() as i32, py(2.5).round() as i32);
        assert!(near(at(&image, (cx + 6, cy)), BOUND), "the ring: {:?}", at(&image, (cx + 6, cy)));
        assert!(!near(at(&image, (cx, cy)), BOUND), "the ring is filled");
        for (x, y) in [(0.0, 1.5), (3.0, 1.5), (1.5, 0.3), (1.5, 2.7), (2.0, 0.2)] {
            let got = pixel(x, y);
            assert!(got.iter().all(|&c| c >= 210) && got[0] == got[1] && got[1] == got[2], "({x}, {y}): {got:?}");
        }
    }

    /// Two panels: each curve in the panel of its rows (the second panel has the first curve
    /// only), the key below them, and no two texts overlapping.
    #[test]
    fn curves_go_to_their_panels() {
        let mut fig = known();
        let second = LinePanel {
            title: "k = 2 N/m".into(),
            curves: vec![fig.panels[0].curves[0].clone(), vec![]],
            failed: vec![],
        };
        fig.panels[0].title = "k = 1 N/m".into();
        fig.panels.push(second);
        let image = pixels(&fig);
        let ink = |x0: i32, x1: i32, c: RGBColor| {
            (x0..x1).flat_map(|x| (100..680).map(move |y| (x, y))).filter(|&p| near(at(&image, p), c)).count()
        };
        assert!(ink(0, 600, colour(0)) > 300 && ink(0, 600, colour(1)) > 300, "the first panel holds both curves");
        assert!(ink(600, 1200, colour(0)) > 300, "the second panel holds the first curve");
        assert_eq!(ink(600, 1200, colour(1)), 0, "the second curve is drawn in the second panel");
        assert!(overlapping(&fig).is_empty(), "{:?}", overlapping(&fig));
    }

    /// Six panels of eight curves each, labelled at their ends: no two texts overlap.
    #[test]
    fn crowded_panels_keep_their_texts_apart() {
        let curves: Vec<Vec<(f64, f64)>> = (0..8)
            .map(|g| (0..9).map(|i| (f64::from(i), f64::from(g) * 0.01 + f64::from(i) * 1e-3)).collect())
            .collect();
        let panel = |k: usize| LinePanel { title: format!("k = {k} N/m"), curves: curves.clone(), failed: vec![] };
        let fig = LinePlot {
            title: "crowded".into(),
            subtitle: "eight curves in six panels".into(),
            x: across(9),
            y_desc: "rms_body_acc_wk [m/s²]".into(),
            curves: (0..8).map(|g| format!("c = {} N s/m", 1000 * (g + 1))).collect(),
            panels: (0..6).map(panel).collect(),
        };
        assert!(overlapping(&fig).is_empty(), "{:?}", overlapping(&fig));
    }
}
