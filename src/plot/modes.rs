//! The two mode shapes of the pitch plane on the car's side view (section 10.7, Fig. 10.17):
//! for each of up to [`MAX_PANELS`] points, the body at rest between its axles and displaced
//! in each undamped mode, the displaced line through the mode's node, which is marked with
//! its position (positive rearward from G_s, as the columns `d_1`, `d_2`), frequency and
//! whether it is the bounce or the pitch mode (the node farther from G_s is bounce's). The
//! view spans the wheelbase and the nodes within ±[`VIEW`] m; a node beyond is an arrow at
//! the border with its value. The front of the car is on the left.

use super::axis::AxisCoord;
use super::figure::{AXIS, DrawResult, Figure, NOTE, TICK, colour, header, legend, sample_line, save, text};
use super::frf::evenly;
use super::label::{point_label, varying};
use super::{PlotError, Plots, label};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::PathBuf;

/// At most this many points (panels), evenly chosen.
pub(crate) const MAX_PANELS: usize = 4;
/// Nodes farther than this from G_s \[m\] are outside the view.
const VIEW: f64 = 6.0;
/// The largest displacement drawn over the wheelbase, in units of the wheelbase.
const AMPLITUDE: f64 = 0.12;

struct Panel {
    title: String,
    a1: f64,
    a2: f64,
    /// Per mode: node d \[m\], frequency \[Hz\], bounce?
    modes: [(f64, f64, bool); 2],
}

struct ModesPlot {
    title: String,
    subtitle: String,
    panels: Vec<Panel>,
}

/// Draws `modes`.
pub(crate) fn draw(p: &Plots) -> Result<Vec<PathBuf>, PlotError> {
    let t = p.results(&["status", "a1", "a2", "f_1", "f_2", "d_1", "d_2", "bounce_mode", "J_y", "rho", "eta"])?;
    let need = |name: &'static str| t.require("modes", name, "add it to [output] columns");
    let (a1, a2, f1, f2, d1, d2) = (need("a1")?, need("a2")?, need("f_1")?, need("f_2")?, need("d_1")?, need("d_2")?);
    let bounce = t.num("bounce_mode");
    let rows = evenly((0..t.rows).filter(|&i| t.ok(i) && d1[i].is_finite() && d2[i].is_finite()).collect(), MAX_PANELS);
    if rows.is_empty() {
        return Err(p.unsuitable("modes", "no point has finite nodes (all degenerate or failed)".into()));
    }
    let names = varying(p.study, &t, &rows);
    let panels = rows
        .iter()
        .map(|&i| {
            let b = bounce.map_or(f64::NAN, |v| v[i]);
            // bounce_mode is 1 or 2 (a mode number stored as a float)
            let is_bounce = |mode: f64| (b - mode).abs() < 0.5;
            let title = if names.is_empty() { "the car".to_string() } else { point_label(&t, &names, i) };
            Panel {
                title,
                a1: a1[i],
                a2: a2[i],
                modes: [(d1[i], f1[i], is_bounce(1.0)), (d2[i], f2[i], is_bounce(2.0))],
            }
        })
        .collect();
    let fig = ModesPlot {
        title: format!("{}: the two modes of bounce and pitch, side view", p.study.name),
        subtitle: format!(
            "{}Front on the left; x from G_s, positive rearward. Each mode's body line turns about its node (circle).",
            label::lead(&p.study.description)
        ),
        panels,
    };
    save(&fig, &p.plots_dir()?, "modes")
}

impl Figure for ModesPlot {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let area = header(root, &self.title, &self.subtitle)?;
        let rows = area.split_evenly((self.panels.len(), 1));
        for (panel, cell) in self.panels.iter().zip(rows.iter()) {
            panel.draw(cell, self.panels.len())?;
        }
        Ok(())
    }
}

impl Panel {
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, count: usize) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let l = self.a1 + self.a2;
        let seen = |d: f64| d.abs() <= VIEW;
        let lo = self.modes.iter().map(|m| m.0).filter(|d| seen(*d)).fold(-self.a1, f64::min) - 0.4;
        let hi = self.modes.iter().map(|m| m.0).filter(|d| seen(*d)).fold(self.a2, f64::max) + 0.4;
        let h = 2.2 * AMPLITUDE * l;
        let mut chart = ChartBuilder::on(area)
            .margin(10)
            .margin_right(30)
            .caption(&self.title, text(AXIS))
            .x_label_area_size(if count > 2 { 34 } else { 50 })
            .y_label_area_size(70)
            .build_cartesian_2d(AxisCoord::linear(lo, hi), AxisCoord::linear(-h, h))?;
        chart
            .configure_mesh()
            .disable_y_mesh()
            .x_desc("x from G_s, positive rearward [m]")
            .y_desc("shape [-]")
            .label_style(text(TICK))
            .axis_desc_style(text(NOTE))
            .y_labels(3)
            .bold_line_style(RGBColor(225, 225, 225))
            .light_line_style(RGBColor(245, 245, 245))
            .draw()?;
        // the car at rest: body, axles (wheels) and G_s
        let grey = RGBColor(120, 120, 120);
        chart.draw_series(LineSeries::new([(-self.a1, 0.0), (self.a2, 0.0)], grey.stroke_width(6)))?;
        let wheel_y = -0.75 * h;
        for x in [-self.a1, self.a2] {
            chart.draw_series(LineSeries::new([(x, 0.0), (x, wheel_y)], grey.stroke_width(2)))?;
            chart.draw_series([Circle::new((x, wheel_y), 9, grey.filled())])?;
        }
        let centre = Pos::new(HPos::Center, VPos::Top);
        chart.draw_series([EmptyElement::at((0.0, 0.0))
            + Circle::new((0, 0), 6, BLACK.filled())
            + Text::new("G_s", (0, 10), text(NOTE).pos(centre))])?;
        let ends = [(-self.a1, "front"), (self.a2, "rear")];
        chart.draw_series(
            ends.map(|(x, w)| EmptyElement::at((x, wheel_y)) + Text::new(w, (0, 14), text(NOTE).pos(centre))),
        )?;
        for (j, &(d, f, bounce)) in self.modes.iter().enumerate() {
            let c = colour(j);
            // displacement ∝ (x − d), scaled to AMPLITUDE·l over the wheelbase, G_s up
            let span = (self.a1 + d.abs()).max(self.a2 + d.abs()).max(1e-9);
            let sign = if d > 0.0 { -1.0 } else { 1.0 };
            let y = |x: f64| sign * AMPLITUDE * l * (x - d) / span;
            let kind = if bounce { "bounce" } else { "pitch" };
            let words = format!(
                "mode {}: {kind}, f_{} = {} Hz, node d_{} = {} m",
                j + 1,
                j + 1,
                label::value(f),
                j + 1,
                label::value(d)
            );
            chart
                .draw_series(LineSeries::new([(-self.a1, y(-self.a1)), (self.a2, y(self.a2))], c.stroke_width(4)))?
                .label(words)
                .legend(sample_line(c.stroke_width(4)));
            if seen(d) {
                // the extension to the node, thin, and the node
                let (x0, x1) = if d < -self.a1 {
                    (d, -self.a1)
                } else if d > self.a2 {
                    (self.a2, d)
                } else {
                    (d, d)
                };
                chart.draw_series(DashedLineSeries::new([(x0, y(x0)), (x1, y(x1))], 6, 4, c.stroke_width(2)))?;
                chart.draw_series([EmptyElement::at((d, 0.0)) + Circle::new((0, 0), 8, c.stroke_width(3))])?;
            } else {
                let edge = if d < 0.0 { lo } else { hi };
                let pos = Pos::new(if d < 0.0 { HPos::Left } else { HPos::Right }, VPos::Bottom);
                let arrow = if d < 0.0 { "◀" } else { "▶" };
                chart.draw_series([EmptyElement::at((edge, 0.0))
                    + Text::new(
                        format!("{arrow} node at {} m", label::value(d)),
                        (0, -6 - 20 * j as i32),
                        text(NOTE).color(&c).pos(pos),
                    )])?;
            }
        }
        legend(&mut chart.configure_series_labels(), SeriesLabelPosition::UpperRight).draw()?;
        Ok(())
    }
}
