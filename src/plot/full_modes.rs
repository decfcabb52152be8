//! The full car's seven undamped modes (K φ = ω² M φ of the assembled M and K) at one point
//! of the study: a panel per mode, by increasing frequency, with the body's bounce z_s, its
//! front lift a1·θ and left lift (t1/2)·φ, and the four wheel hops as bars, the largest
//! scaled to 1, and the mode named after its dominant motion (roll, an axle's hop or tramp,
//! or in the plane of bounce and pitch, bounce for the mode whose node is farther from G_s
//! and pitch for the other, as in section 10.7). Damping couples the modes; the damped frequencies and ratios of the
//! results table (`f_d*`, `zeta_*`) are for the same motions when the damping is light.

use super::axis::AxisCoord;
use super::figure::{DrawResult, Figure, NOTE, TICK, colour, header, save, text};
use super::label::{point_label, varying};
use super::{PlotError, Plots};
use crate::models::full_car::FullCar;
use crate::table::MAX_INPUTS;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::PathBuf;

/// The bars of a panel.
const PARTS: [&str; 7] = ["z_s", "pitch", "roll", "fl", "fr", "rl", "rr"];

struct Panel {
    title: String,
    bars: [f64; 7],
}

struct FullModesPlot {
    title: String,
    subtitle: String,
    panels: Vec<Panel>,
}

/// What a mode mostly is, from its displacements (body parts 0–2, wheels 3–6): `roll`, an
/// axle's `hop` (its wheels together) or `tramp` (in opposition), or `None` for a body mode
/// in the plane of bounce and pitch, which [`in_plane`] names by its node.
fn name(d: &[f64; 7]) -> Option<String> {
    let body = d[..3].iter().map(|v| v.abs()).fold(0.0, f64::max);
    let wheels = d[3..].iter().map(|v| v.abs()).fold(0.0, f64::max);
    if body >= wheels {
        return (d[2].abs() > d[0].abs().max(d[1].abs())).then(|| "roll".to_string());
    }
    let (front, rear) = (d[3].abs().max(d[4].abs()), d[5].abs().max(d[6].abs()));
    let (axle, l, r) = if front >= rear { ("front", d[3], d[4]) } else { ("rear", d[5], d[6]) };
    let kind = if l * r >= 0.0 { "hop" } else { "tramp" };
    Some(format!("{axle} axle {kind}"))
}

/// The body modes in the plane of bounce and pitch, named as the chapter does (section
/// 10.7): each has a node d = z_s/θ from G_s (positive rearward), and the mode whose node is
/// farther from G_s is bounce, the other pitch. `modes` holds (index, z_s, θ).
fn in_plane(modes: &[(usize, f64, f64)]) -> Vec<(usize, String)> {
    let node = |z: f64, theta: f64| z / theta;
    let farthest = modes.iter().max_by(|a, b| node(a.1, a.2).abs().total_cmp(&node(b.1, b.2).abs())).map(|m| m.0);
    modes
        .iter()
        .map(|&(i, z, theta)| {
            let d = node(z, theta);
            let kind = if Some(i) == farthest { "bounce" } else { "pitch" };
            let at = if d.is_finite() { format!(", node {d:+.2} m") } else { String::new() };
            (i, format!("{kind}{at}"))
        })
        .collect()
}

/// Draws `modes` for a full-car study: the first ok point's modes.
pub(crate) fn draw(p: &Plots) -> Result<Vec<PathBuf>, PlotError> {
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
    let car = FullCar::from_values(&values)
        .map_err(|e| p.unsuitable("modes", format!("the first ok point is not a valid car: {e}")))?;
    let modes = car.undamped_modes().ok_or_else(|| p.unsuitable("modes", "the mass matrix is singular".into()))?;
    let shapes: Vec<[f64; 7]> = modes.iter().map(|(_, shape)| car.mode_displacements(shape)).collect();
    let mut names: Vec<Option<String>> = shapes.iter().map(name).collect();
    let plane: Vec<(usize, f64, f64)> =
        (0..7).filter(|&i| names[i].is_none()).map(|i| (i, modes[i].1[0], modes[i].1[1])).collect();
    for (i, n) in in_plane(&plane) {
        names[i] = Some(n);
    }
    let panels = modes
        .iter()
        .zip(shapes)
        .zip(names)
        .enumerate()
        .map(|(k, (((f, _), bars), n))| Panel {
            title: format!("{}: {:.2} Hz, {}", k + 1, f, n.unwrap_or_default()),
            bars,
        })
        .collect();
    let swept = varying(p.study, &t, &(0..t.rows).collect::<Vec<_>>());
    let at = if swept.is_empty() { String::new() } else { format!(" at {}", point_label(&t, &swept, row)) };
    let fig = FullModesPlot {
        title: format!("{}: the seven undamped modes{at}", p.study.name),
        subtitle: "Each mode's body bounce z_s, pitch as the front axle's lift a1·θ, roll as the left side's lift \
                   (t1/2)·φ, and wheel hops, the largest scaled to 1. Nodes from G_s, positive rearward; tramp: an \
                   axle's wheels in opposition."
            .to_string(),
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
        let cells = area.split_evenly((2, 4));
        for (k, (panel, cell)) in self.panels.iter().zip(&cells).enumerate() {
            let x = AxisCoord::categories(PARTS.iter().map(|s| s.to_string()).collect());
            let mut chart = ChartBuilder::on(cell)
                .margin(10)
                .caption(&panel.title, text(NOTE))
                .x_label_area_size(30)
                .y_label_area_size(if k % 4 == 0 { 44 } else { 30 })
                .build_cartesian_2d(x, AxisCoord::linear(-1.15, 1.15))?;
            chart
                .configure_mesh()
                .disable_x_mesh()
                .x_labels(PARTS.len())
                .y_labels(5)
                .label_style(text(TICK - 4.0))
                .bold_line_style(RGBColor(215, 215, 215))
                .light_line_style(RGBColor(243, 243, 243))
                .draw()?;
            chart
                .draw_series(std::iter::once(PathElement::new(vec![(-0.5, 0.0), (6.5, 0.0)], BLACK.stroke_width(1))))?;
            let bars = panel.bars.iter().enumerate().map(|(j, &v)| {
                let c = colour(if j < 3 { 0 } else { 1 });
                Rectangle::new([(j as f64 - 0.35, 0.0), (j as f64 + 0.35, v)], c.mix(0.85).filled())
            });
            chart.draw_series(bars)?;
        }
        if let Some(cell) = cells.get(7) {
            let style = text(NOTE).color(&RGBColor(70, 70, 70));
            for (k, line) in
                ["blue: the body (at G_s,", "the front axle, the left side)", "orange: the wheels"].iter().enumerate()
            {
                cell.draw_text(line, &style, (20, 60 + 26 * k as i32))?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn modes_are_named_after_their_dominant_motion() {
        assert_eq!(name(&[1.0, 0.2, 0.0, 0.1, 0.1, 0.1, 0.1]), None);
        assert_eq!(name(&[0.1, 0.2, -1.0, 0.1, -0.1, 0.1, -0.1]).as_deref(), Some("roll"));
        assert_eq!(name(&[0.0, 0.0, 0.01, 0.3, -0.3, 1.0, -1.0]).as_deref(), Some("rear axle tramp"));
        assert_eq!(name(&[0.0, 0.01, 0.0, 1.0, 0.98, 0.02, 0.02]).as_deref(), Some("front axle hop"));
        // the node farther from G_s is bounce's (d = z_s/θ, positive rearward)
        let named = in_plane(&[(0, 1.0, 0.675), (1, 1.0, -0.823)]);
        assert_eq!(named[0].1, "bounce, node +1.48 m");
        assert_eq!(named[1].1, "pitch, node -1.22 m");
    }
}
