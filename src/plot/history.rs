//! `history`: the time history of each point of `[output] history` (a time-domain study), four
//! panels against time: the road under each wheel, the seat acceleration plain and
//! Wk-weighted, the travels with the stops' gaps dashed (a curve beyond one is on the stop),
//! and the tyre loads, the intervals off the ground marked red on the zero line. Drawn
//! whenever the study writes histories.

use super::axis::AxisCoord;
use super::figure::{AXIS, DrawResult, Figure, NOTE, SAMPLE, TICK, colour, header, legend, save, text};
use super::read::Table;
use super::{PlotError, Plots, label};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::PathBuf;

/// One panel: named curves against time, and dashed levels.
struct Panel {
    title: String,
    curves: Vec<(String, Vec<(f64, f64)>)>,
    levels: Vec<(String, f64)>,
    /// Intervals drawn as red bars on y = 0 (the wheel off the ground).
    marks: Vec<(f64, f64)>,
}

struct HistoryPlot {
    title: String,
    subtitle: String,
    span: (f64, f64),
    panels: Vec<Panel>,
}

/// The wheel suffixes of a history table with `wheels` wheels.
fn suffixes(wheels: usize) -> &'static [&'static str] {
    match wheels {
        1 => &[""],
        2 => &["_1", "_2"],
        _ => &["_fl", "_fr", "_rl", "_rr"],
    }
}

/// Draws `history`: one figure per chosen point, `history-<point>`.
pub(crate) fn draw(p: &Plots) -> Result<Vec<PathBuf>, PlotError> {
    let study = p.study;
    let Some(time) = study.time.as_ref().filter(|t| !t.history.is_empty()) else {
        return Err(p.unsuitable("history", "the study writes no histories ([output] history)".into()));
    };
    let fields = crate::models::time::history_fields(study.model);
    let names: Vec<&str> = fields.iter().map(|f| f.name).collect();
    let wanted = [&["t"][..], &names].concat();
    let wheels = names.iter().filter(|n| n.starts_with("road")).count();
    let body = if study.model.geometry().body == crate::models::geometry::Body::Corner { "body" } else { "seat" };
    let gaps: Vec<&str> = match wheels {
        1 => vec!["bump_stop_gap", "rebound_stop_gap"],
        _ => vec!["bump_stop_gap1", "rebound_stop_gap1", "bump_stop_gap2", "rebound_stop_gap2"],
    };
    let axes: Vec<&str> = study.axes.iter().map(|a| a.name).collect();
    let inputs = p.results(&[&["status"][..], &gaps, &axes].concat())?;
    let mut written = Vec::new();
    // one part file at a time: histories are long, and a study may write many
    for file in super::read::part_files(&p.dir.history()) {
        // the points' stretches of rows first, then each point's rows alone
        let all = Table::read_rows(&file, &[], (0, usize::MAX))?.points();
        let mut stretches: Vec<(u64, usize, usize)> = Vec::new();
        for (i, &q) in all.iter().enumerate() {
            match stretches.last_mut() {
                Some((last, _, len)) if *last == q => *len += 1,
                _ => stretches.push((q, i, 1)),
            }
        }
        for (point, offset, len) in stretches.into_iter().filter(|s| time.history.binary_search(&s.0).is_ok()) {
            let t = Table::read_rows(&file, &wanted, (offset, len))?;
            let time_of = t.num("t").unwrap_or(&[]);
            let rows: Vec<usize> = (0..t.rows).collect();
            let full = |name: &str| -> Vec<(f64, f64)> {
                t.num(name).map(|v| rows.iter().map(|&i| (time_of[i], v[i])).collect()).unwrap_or_default()
            };
            let series = |name: &str| envelope(&full(name));
            let row = inputs.points().iter().position(|&q| q == point);
            let gap = |name: &str| row.and_then(|r| inputs.num(name).map(|v| v[r])).filter(|g| g.is_finite());
            let sfx = suffixes(wheels);
            let per_wheel = |what: &str| -> Vec<(String, Vec<(f64, f64)>)> {
                sfx.iter().map(|s| (format!("{what}{s}"), series(&format!("{what}{s}")))).collect()
            };
            let mut levels = Vec::new();
            for (axle, pair) in gaps.chunks(2).enumerate() {
                let which = if wheels == 1 { String::new() } else { format!(" (axle {})", axle + 1) };
                if let Some(g) = gap(pair[0]) {
                    levels.push((format!("bump stop{which}"), -g));
                }
                if let Some(g) = gap(pair[1]) {
                    levels.push((format!("rebound stop{which}"), g));
                }
            }
            let mut marks = Vec::new();
            for s in sfx {
                let load = full(&format!("tyre_load{s}"));
                let mut start = None;
                for &(ti, n) in &load {
                    match (n <= 0.0, start) {
                        (true, None) => start = Some(ti),
                        (false, Some(t0)) => {
                            marks.push((t0, ti));
                            start = None;
                        }
                        _ => {}
                    }
                }
                if let (Some(t0), Some(&(t1, _))) = (start, load.last()) {
                    marks.push((t0, t1));
                }
            }
            let acc = vec![
                (format!("{body}_acc"), series(&format!("{body}_acc"))),
                (format!("{body}_acc_wk (ISO 2631-1 Wk)"), series(&format!("{body}_acc_wk"))),
            ];
            let panels = vec![
                Panel { title: "road [m]".into(), curves: per_wheel("road"), levels: vec![], marks: vec![] },
                Panel { title: format!("{body} acc. [m/s²]"), curves: acc, levels: vec![], marks: vec![] },
                Panel { title: "travel z - y [m]".into(), curves: per_wheel("travel"), levels, marks: vec![] },
                Panel { title: "tyre load [N]".into(), curves: per_wheel("tyre_load"), levels: vec![], marks },
            ];
            let span = (time_of[rows[0]], time_of[*rows.last().expect("rows")]);
            let names = label::varying(study, &inputs, &(0..inputs.rows).collect::<Vec<_>>());
            let what = row.map(|r| label::point_label(&inputs, &names, r)).unwrap_or_default();
            let fig = HistoryPlot {
                title: format!("{}: history of point {point}", study.name),
                subtitle: format!(
                    "{what}{}Dashed: the stops' gaps; red on the tyre-load axis: the wheel off the ground.",
                    if what.is_empty() { "" } else { ". " }
                ),
                span,
                panels,
            };
            written.extend(save(&fig, &p.plots_dir()?, &format!("history-{point}"))?);
        }
    }
    Ok(written)
}

/// A long series as the least and largest sample of each of [`BINS`] stretches of time, in
/// time order: what a line of about a pixel per stretch shows, without the aliasing of
/// thousands of sub-pixel segments.
fn envelope(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    if points.len() <= 2 * BINS {
        return points.to_vec();
    }
    let per = points.len().div_ceil(BINS);
    let mut out = Vec::with_capacity(2 * BINS + 2);
    for chunk in points.chunks(per) {
        let lo = chunk.iter().min_by(|a, b| a.1.total_cmp(&b.1)).expect("a chunk");
        let hi = chunk.iter().max_by(|a, b| a.1.total_cmp(&b.1)).expect("a chunk");
        if lo.0 <= hi.0 {
            out.extend([*lo, *hi]);
        } else {
            out.extend([*hi, *lo]);
        }
    }
    out
}

/// Stretches of a long series' envelope (about one per pixel of the plot's width).
const BINS: usize = 1000;

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) =
        values.filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let pad = 0.06 * (hi - lo).max(1e-9 * lo.abs().max(hi.abs())).max(1e-12);
    (lo - pad, hi + pad)
}

impl Figure for HistoryPlot {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let area = header(root, &self.title, &self.subtitle)?;
        let cells = area.split_evenly((self.panels.len(), 1));
        for (k, (panel, cell)) in self.panels.iter().zip(&cells).enumerate() {
            let values =
                panel.curves.iter().flat_map(|c| c.1.iter().map(|p| p.1)).chain(panel.levels.iter().map(|l| l.1));
            let (y0, y1) = range(values.chain(panel.marks.first().map(|_| 0.0)));
            let last = k + 1 == self.panels.len();
            let mut chart = ChartBuilder::on(cell)
                .margin(6)
                .margin_right(24)
                .x_label_area_size(if last { 50 } else { 10 })
                .y_label_area_size(96)
                .build_cartesian_2d(AxisCoord::linear(self.span.0, self.span.1), AxisCoord::linear(y0, y1))?;
            chart
                .configure_mesh()
                .x_desc(if last { "t [s]" } else { "" })
                .x_labels(if last { 10 } else { 0 })
                .y_desc(panel.title.as_str())
                .y_labels(5)
                .label_style(text(TICK))
                .axis_desc_style(text(AXIS * 0.75))
                .bold_line_style(RGBColor(215, 215, 215))
                .light_line_style(RGBColor(243, 243, 243))
                .draw()?;
            for (j, (name, line)) in panel.curves.iter().enumerate() {
                let c = colour(j);
                // a dense zigzag drawn thick grows miter spikes: one pixel wide then
                let width = if line.len() > 400 { 1 } else { 2 };
                chart
                    .draw_series(LineSeries::new(line.iter().copied(), c.stroke_width(width)))?
                    .label(name.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + SAMPLE, y)], c.stroke_width(2)));
            }
            let grey = RGBColor(90, 90, 90);
            for (name, level) in &panel.levels {
                let line = [(self.span.0, *level), (self.span.1, *level)];
                chart
                    .draw_series(DashedLineSeries::new(line, 8, 6, grey.stroke_width(2)))?
                    .label(name.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + SAMPLE, y)], grey.stroke_width(2)));
            }
            let red = RGBColor(200, 30, 30);
            for &(a, b) in &panel.marks {
                chart.draw_series(LineSeries::new([(a, 0.0), (b, 0.0)], red.stroke_width(7)))?;
            }
            legend(&mut chart.configure_series_labels(), SeriesLabelPosition::UpperRight)
                .label_font(text(NOTE * 0.85))
                .draw()?;
        }
        Ok(())
    }
}
