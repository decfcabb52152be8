//! The undamped modes of a car on tyres (K φ = ω² M φ of the assembled M and K, as the
//! model's geometry gives them: the full car's seven, the half car's four) at one point
//! of the study: a panel per mode, by increasing frequency, with the body's bounce z_s, its
//! front lift a1·θ (and left lift (t1/2)·φ), and the wheel hops as bars, the largest
//! scaled to 1, and the mode named after its dominant motion (roll, an axle's hop or tramp,
//! or in the plane of bounce and pitch, bounce for the mode whose node is farther from G_s
//! and pitch for the other, as in section 10.7). Damping couples the modes; the damped frequencies and ratios of the
//! results table (`f_d*`, `zeta_*`) are for the same motions when the damping is light.

use super::axis::AxisCoord;
use super::figure::{DrawResult, Figure, NOTE, TICK, colour, header, save, text};
use super::label::{point_label, varying};
use super::{PlotError, Plots};
use crate::models::MAX_INPUTS;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::PathBuf;

struct Panel {
    title: String,
    bars: Vec<f64>,
}

struct FullModesPlot {
    title: String,
    subtitle: String,
    /// The bars' names, the body's first.
    parts: &'static [&'static str],
    /// How many of `parts` are the body's.
    body: usize,
    panels: Vec<Panel>,
}

/// What a mode mostly is, from its displacements (the body's `body` parts first, then the
/// wheels, an axle's two together on four corners): `roll`, an axle's `hop` (its wheels
/// together) or `tramp` (in opposition), or `None` for a body mode in the plane of bounce
/// and pitch, which [`in_plane`] names by its node.
fn name(d: &[f64], body: usize) -> Option<String> {
    let big = |v: &[f64]| v.iter().map(|v| v.abs()).fold(0.0, f64::max);
    let (parts, wheels) = d.split_at(body);
    if big(parts) >= big(wheels) {
        let roll = body > 2 && parts[2].abs() > parts[0].abs().max(parts[1].abs());
        return roll.then(|| "roll".to_string());
    }
    let per_axle = wheels.len() / 2;
    let (front, rear) = wheels.split_at(per_axle);
    let (axle, wheels) = if big(front) >= big(rear) { ("front", front) } else { ("rear", rear) };
    match wheels {
        [l, r] => Some(format!("{axle} axle {}", if l * r >= 0.0 { "hop" } else { "tramp" })),
        _ => Some(format!("{axle} axle hop")),
    }
}

/// The body modes in the plane of bounce and pitch, named as the chapter does (section
/// 10.7): each has a node d = z_s/θ from G_s (positive rearward), and the mode whose node is
/// farther from G_s is bounce, the other pitch. `modes` holds (index, node).
fn in_plane(modes: &[(usize, f64)]) -> Vec<(usize, String)> {
    let farthest = modes.iter().max_by(|a, b| a.1.abs().total_cmp(&b.1.abs())).map(|m| m.0);
    modes
        .iter()
        .map(|&(i, d)| {
            let kind = if Some(i) == farthest { "bounce" } else { "pitch" };
            let at = if d.is_finite() { format!(", node {d:+.2} m") } else { String::new() };
            (i, format!("{kind}{at}"))
        })
        .collect()
}

/// Draws `modes` for a model whose geometry gives its undamped modes: the first ok point's.
pub(crate) fn draw(p: &Plots) -> Result<Vec<PathBuf>, PlotError> {
    let Some(spec) = &p.study.model.geometry().modes else {
        return Err(p.unsuitable("modes", "the model has no undamped modes to draw as bars".into()));
    };
    let inputs = p.study.model.inputs();
    let mut wanted: Vec<&str> = inputs.iter().map(|i| i.name).collect();
    wanted.push("status");
    let t = p.results(&wanted)?;
    let Some(row) = (0..t.rows).find(|&i| t.ok(i)) else {
        return Err(p.unsuitable("modes", "no point evaluated cleanly".into()));
    };
    let mut values = [f64::NAN; MAX_INPUTS];
    for (k, input) in inputs.iter().enumerate() {
        if let Some(v) = t.num(input.name) {
            values[k] = v[row];
        }
    }
    let modes =
        (spec.of)(&values).map_err(|e| p.unsuitable("modes", format!("the first ok point is not a valid car: {e}")))?;
    let mut names: Vec<Option<String>> = modes.iter().map(|m| name(&m.bars, spec.body)).collect();
    let plane: Vec<(usize, f64)> =
        (0..modes.len()).filter(|&i| names[i].is_none()).map(|i| (i, modes[i].node)).collect();
    for (i, n) in in_plane(&plane) {
        names[i] = Some(n);
    }
    let panels = modes
        .into_iter()
        .zip(names)
        .enumerate()
        .map(|(k, (m, n))| Panel {
            title: format!("{}: {:.2} Hz, {}", k + 1, m.f, n.unwrap_or_default()),
            bars: m.bars,
        })
        .collect::<Vec<_>>();
    let swept = varying(p.study, &t, &(0..t.rows).collect::<Vec<_>>());
    let at = if swept.is_empty() { String::new() } else { format!(" at {}", point_label(&t, &swept, row)) };
    let count = ["", "one", "two", "three", "four", "five", "six", "seven", "eight"];
    let fig = FullModesPlot {
        title: format!("{}: the {} undamped modes{at}", p.study.name, count.get(panels.len()).unwrap_or(&"")),
        subtitle: spec.note.to_string(),
        parts: spec.parts,
        body: spec.body,
        panels,
    };
    save(&fig, &p.plots_dir()?, "modes")
}

impl Figure for FullModesPlot {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let area = header(root, &self.title, &self.subtitle)?;
        // two rows without an empty cell: the key in a cell of its own when the panels leave
        // one (the full car's seven), else on a line below them (the half car's four)
        let key_cell = self.panels.len() % 2 == 1;
        let cols = (self.panels.len() + usize::from(key_cell)).div_ceil(2);
        let (grid, strip) = if key_cell {
            (area, None)
        } else {
            let (grid, strip) = area.split_vertically(area.dim_in_pixel().1 as i32 - 40);
            (grid, Some(strip))
        };
        let cells = grid.split_evenly((2, cols));
        let n = self.parts.len();
        for (k, (panel, cell)) in self.panels.iter().zip(&cells).enumerate() {
            let x = AxisCoord::categories(self.parts.iter().map(|s| s.to_string()).collect());
            let mut chart = ChartBuilder::on(cell)
                .margin(10)
                .caption(&panel.title, text(NOTE))
                .x_label_area_size(30)
                .y_label_area_size(if k % cols == 0 { 44 } else { 30 })
                .build_cartesian_2d(x, AxisCoord::linear(-1.15, 1.15))?;
            chart
                .configure_mesh()
                .disable_x_mesh()
                .x_labels(n)
                .y_labels(5)
                .label_style(text(TICK - 4.0))
                .bold_line_style(RGBColor(215, 215, 215))
                .light_line_style(RGBColor(243, 243, 243))
                .draw()?;
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(-0.5, 0.0), (n as f64 - 0.5, 0.0)],
                BLACK.stroke_width(1),
            )))?;
            let bars = panel.bars.iter().enumerate().map(|(j, &v)| {
                let c = colour(if j < self.body { 0 } else { 1 });
                Rectangle::new([(j as f64 - 0.35, 0.0), (j as f64 + 0.35, v)], c.mix(0.85).filled())
            });
            chart.draw_series(bars)?;
        }
        let style = text(NOTE).color(&RGBColor(70, 70, 70));
        let side = if self.body > 2 { "the front axle, the left side)" } else { "the front axle)" };
        let key = ["blue: the body (at G_s,", side, "orange: the wheels"];
        match (strip, cells.get(self.panels.len())) {
            (Some(strip), _) => strip.draw_text(&format!("{} {}; {}", key[0], key[1], key[2]), &style, (20, 10))?,
            (None, Some(cell)) => {
                for (k, line) in key.iter().enumerate() {
                    cell.draw_text(line, &style, (20, 60 + 26 * k as i32))?;
                }
            }
            (None, None) => {}
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn modes_are_named_after_their_dominant_motion() {
        assert_eq!(name(&[1.0, 0.2, 0.0, 0.1, 0.1, 0.1, 0.1], 3), None);
        assert_eq!(name(&[0.1, 0.2, -1.0, 0.1, -0.1, 0.1, -0.1], 3).as_deref(), Some("roll"));
        assert_eq!(name(&[0.0, 0.0, 0.01, 0.3, -0.3, 1.0, -1.0], 3).as_deref(), Some("rear axle tramp"));
        assert_eq!(name(&[0.0, 0.01, 0.0, 1.0, 0.98, 0.02, 0.02], 3).as_deref(), Some("front axle hop"));
        // the half car: two body parts, a wheel per axle
        assert_eq!(name(&[1.0, 0.3, 0.1, 0.1], 2), None);
        assert_eq!(name(&[0.0, 0.01, 0.02, 1.0], 2).as_deref(), Some("rear axle hop"));
        // the node farther from G_s is bounce's (d = z_s/θ, positive rearward)
        let named = in_plane(&[(0, 1.0 / 0.675), (1, -1.0 / 0.823)]);
        assert_eq!(named[0].1, "bounce, node +1.48 m");
        assert_eq!(named[1].1, "pitch, node -1.22 m");
    }

    fn known(n: usize, parts: &'static [&'static str], body: usize) -> FullModesPlot {
        let panels = (0..n)
            .map(|k| Panel {
                title: format!("{}: {} Hz", k + 1, k + 1),
                bars: (0..parts.len()).map(|j| if j == k % parts.len() { 1.0 } else { -0.4 }).collect(),
            })
            .collect();
        FullModesPlot { title: "modes".into(), subtitle: "known".into(), parts, body, panels }
    }

    /// The half car's four modes and the full car's seven fill their two rows: each cell of a
    /// grid of 2 × 2 (2 × 4) holds a panel's bars but the full car's key (the half car's grid
    /// of three columns left two cells of six empty), and no texts overlap.
    #[test]
    fn modes_leave_no_cell_empty() {
        use crate::plot::figure::record::{at, overlapping, pixels};
        let half: &'static [&'static str] = &["z_s", "pitch", "front", "rear"];
        let full: &'static [&'static str] = &["z_s", "pitch", "roll", "fl", "fr", "rl", "rr"];
        for (fig, cols) in [(known(4, half, 2), 2), (known(7, full, 3), 4)] {
            let image = pixels(&fig);
            // the bars' blue in every cell of the two rows, but the key's
            let blue = |c: [u8; 3]| c[2] > 150 && c[0] < 120 && c[1] > 90 && c[1] < 160;
            let (top, bottom) = (100, 760);
            let mut filled = 0;
            for row in 0..2 {
                for col in 0..cols {
                    let (x0, x1) = (col * 1200 / cols, (col + 1) * 1200 / cols);
                    let (y0, y1) = (top + row * (bottom - top) / 2, top + (row + 1) * (bottom - top) / 2);
                    let ink =
                        (x0..x1).flat_map(|x| (y0..y1).map(move |y| (x, y))).filter(|&p| blue(at(&image, p))).count();
                    filled += usize::from(ink > 500);
                }
            }
            assert_eq!(filled, fig.panels.len(), "{} panels: {filled} cells hold bars", fig.panels.len());
            assert!(overlapping(&fig).is_empty(), "{:?}", overlapping(&fig));
        }
    }
}
