//! What each suspension layout can do: for every layout of a study, the least Wk-weighted
//! RMS body acceleration and the least RMS tyre load its element values reach
//! (`best_rms_body_acc_wk`, `best_rms_tyre_load`), in per cent of the first layout's (the
//! reference, usually `k | c`), one colour per car (the study's other dimension). Lower left
//! is better in both.

use super::axis::AxisCoord;
use super::figure::{AXIS, DrawResult, Figure, NOTE, TICK, colour, header, legend, quiet_corner, save, text};
use super::place::Placer;
use super::{PlotError, Plots, label};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::PathBuf;

/// One car's layouts: (layout, comfort %, road holding %).
type Group = (String, Vec<(String, f64, f64)>);

struct LayoutPlot {
    title: String,
    subtitle: String,
    groups: Vec<Group>,
}

/// Draws `layouts`.
pub(crate) fn draw(p: &Plots) -> Result<Vec<PathBuf>, PlotError> {
    let t = p.results(&["status", "layout", "best_rms_body_acc_wk", "best_rms_tyre_load"])?;
    let hint = "name best_rms_body_acc_wk and best_rms_tyre_load in `[output] columns` and sweep `layout` as an axis";
    let comfort = t.require("layouts", "best_rms_body_acc_wk", hint)?;
    let road = t.require("layouts", "best_rms_tyre_load", hint)?;
    let names = t.text("layout").ok_or_else(|| p.unsuitable("layouts", "the study sweeps no `layout`".into()))?;
    let layout_dim = p.study.dims.iter().position(|d| d.iter().any(|&a| p.study.axes[a].name == "layout"));
    let layout_dim = layout_dim.ok_or_else(|| p.unsuitable("layouts", "`layout` is not an axis".into()))?;
    let points = t.points();
    let mut groups: Vec<(Vec<usize>, Group)> = Vec::new();
    for (row, &point) in points.iter().enumerate() {
        let mut key = p.dim_indices(point);
        key.remove(layout_dim);
        match groups.iter_mut().find(|(k, _)| *k == key) {
            Some((_, g)) => g.1.push((names[row].clone(), comfort[row], road[row])),
            None => groups.push((
                key.clone(),
                (group_name(p, point, layout_dim), vec![(names[row].clone(), comfort[row], road[row])]),
            )),
        }
    }
    let groups: Vec<Group> = groups
        .into_iter()
        .map(|(_, (name, rows))| {
            let (c0, r0) = (rows[0].1, rows[0].2);
            let rel = rows
                .into_iter()
                .filter(|r| r.1.is_finite() && r.2.is_finite())
                .map(|(l, c, r)| (l, 100.0 * c / c0, 100.0 * r / r0))
                .collect();
            (name, rel)
        })
        .collect();
    let reference = names.first().cloned().unwrap_or_default();
    let fig = LayoutPlot {
        title: format!("{}: what each suspension layout can reach", p.study.name),
        subtitle: format!(
            "{}Each layout's elements optimised (k fixed), per cent of the `{reference}` layout's best; lower left is better.",
            label::lead(&p.study.description)
        ),
        groups,
    };
    save(&fig, &p.plots_dir()?, "layouts")
}

/// A car's name: the swept inputs of its dimensions other than the layout's.
fn group_name(p: &Plots, point: u64, layout_dim: usize) -> String {
    let idx = p.dim_indices(point);
    let mut parts = Vec::new();
    for (d, dim) in p.study.dims.iter().enumerate() {
        if d == layout_dim {
            continue;
        }
        if let Some(&a) = dim.first() {
            let axis = &p.study.axes[a];
            let unit = p.study.model.inputs()[axis.input].unit;
            parts.push(
                format!("{} = {} {}", axis.name, label::value(axis.values.value(idx[d] as u64)), unit)
                    .trim_end()
                    .to_string(),
            );
        }
    }
    if parts.is_empty() { "the car".into() } else { parts.join(", ") }
}

impl Figure for LayoutPlot {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let area = header(root, &self.title, &self.subtitle)?;
        let all = || self.groups.iter().flat_map(|g| g.1.iter());
        let span = |f: fn(&(String, f64, f64)) -> f64| {
            let lo = all().map(f).fold(100.0f64, f64::min);
            let hi = all().map(f).fold(100.0f64, f64::max);
            let pad = 0.08 * (hi - lo).max(1.0);
            (lo - pad, hi + pad)
        };
        let (x0, x1) = span(|r| r.1);
        let (y0, y1) = span(|r| r.2);
        let mut chart = ChartBuilder::on(&area)
            .margin(16)
            .margin_right(40)
            .x_label_area_size(64)
            .y_label_area_size(90)
            .build_cartesian_2d(AxisCoord::linear(x0, x1), AxisCoord::linear(y0, y1))?;
        chart
            .configure_mesh()
            .x_desc("least Wk-weighted RMS body acceleration [% of the reference layout] (comfort)")
            .y_desc("least RMS tyre load [% of the reference] (road holding)")
            .label_style(text(TICK))
            .axis_desc_style(text(AXIS))
            .bold_line_style(RGBColor(215, 215, 215))
            .light_line_style(RGBColor(243, 243, 243))
            .draw()?;
        let grey = RGBColor(150, 150, 150);
        chart.draw_series(LineSeries::new([(100.0, y0), (100.0, y1)], grey.stroke_width(1)))?;
        chart.draw_series(LineSeries::new([(x0, 100.0), (x1, 100.0)], grey.stroke_width(1)))?;
        for (k, (name, rows)) in self.groups.iter().enumerate() {
            let c = colour(k);
            chart
                .draw_series(rows.iter().map(|r| Circle::new((r.1, r.2), 7, c.filled())))?
                .label(name.clone())
                .legend(move |(x, y)| Circle::new((x + 15, y), 7, c.filled()));
        }
        let corner = quiet_corner(all().map(|r| ((r.1 - x0) / (x1 - x0), (r.2 - y0) / (y1 - y0))));
        legend(&mut chart.configure_series_labels(), corner).draw()?;
        // the labels, placed in pixels so that none covers another or a point
        let (px, py) = chart.plotting_area().get_pixel_range();
        let pixel = |x: f64, y: f64| chart.backend_coord(&(x, y));
        let markers: Vec<((i32, i32), i32)> = all().map(|r| (pixel(r.1, r.2), 8)).collect();
        let mut placer = Placer::new((px.start, py.start, px.end, py.end), markers);
        for (k, (_, rows)) in self.groups.iter().enumerate() {
            let c = colour(k);
            for r in rows {
                let style = text(NOTE).color(&c);
                let (w, h) = root.estimate_text_size(&r.0, &style)?;
                let anchor = pixel(r.1, r.2);
                let size = (w as i32 + 4, h as i32 + 2);
                let placed = placer.place(anchor, size);
                if placed.leader {
                    let end = placed.leader_end(anchor, size);
                    root.draw(&PathElement::new(vec![anchor, end], c.mix(0.6).stroke_width(1)))?;
                }
                root.draw(&Text::new(r.0.clone(), (placed.at.0 + 2, placed.at.1 + 1), style))?;
            }
        }
        Ok(())
    }
}
