//! A scatter matrix of a sampled study: one column of panels per sampled input (on a log
//! axis when it is drawn log-uniformly), one row per output (those of
//! `{ scatter = [...] }`, or the `[sensitivity]` outputs, or else the model's headline
//! columns the study computes), each ok sample a dot. A trend
//! across a panel is what the input does to the output; a band of even height, an input
//! that does not matter. Coloured by the first list axis of several values, when there is
//! one. At most [`MAX_DOTS`] dots per panel, evenly chosen; of a Saltelli design only the
//! A and B rows (the AB rows repeat their coordinates).

use super::axis::AxisCoord;
use super::figure::{DrawResult, Figure, NOTE, colour, header, legend, save, text};
use super::{PlotError, Plots, label};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::PathBuf;

/// Most dots drawn per panel.
const MAX_DOTS: usize = 3000;
/// Most outputs (rows of panels).
const MAX_OUTPUTS: usize = 4;

struct ScatterPlot {
    title: String,
    subtitle: String,
    /// Per input: name with unit, axis, values.
    inputs: Vec<(String, AxisCoord, Vec<f64>)>,
    /// Per output: name with unit, axis, values.
    outputs: Vec<(String, AxisCoord, Vec<f64>)>,
    /// The colour group of each dot, and the groups' names.
    group: Vec<usize>,
    groups: Vec<String>,
}

/// The outputs a scatter matrix draws for `p`'s study.
fn outputs(p: &Plots) -> Vec<&'static str> {
    let study = p.study;
    if !study.output.scatter.is_empty() {
        return study.output.scatter.iter().map(|&c| study.model.outputs()[c].name).collect();
    }
    if let Some(s) = study.sample.as_ref().and_then(|s| s.sensitivity.as_ref()) {
        return s.outputs.iter().map(|&c| study.model.outputs()[c].name).take(MAX_OUTPUTS).collect();
    }
    let computed = study.table().output_names();
    study.model.spec().headline.iter().copied().filter(|n| computed.contains(n)).take(MAX_OUTPUTS).collect()
}

/// Draws `scatter`.
pub(crate) fn draw(p: &Plots) -> Result<Vec<PathBuf>, PlotError> {
    let sample = p.study.sample.as_ref().ok_or_else(|| p.unsuitable("scatter", "the study samples nothing".into()))?;
    let names = outputs(p);
    if names.is_empty() {
        return Err(p.unsuitable("scatter", "the study computes none of the model's headline columns".into()));
    }
    let colour_by = p.study.axes.iter().find(|a| a.values.len() > 1).map(|a| a.name);
    let mut wanted: Vec<&str> = vec!["status", "block"];
    wanted.extend(sample.inputs.iter().map(|s| s.name));
    wanted.extend(&names);
    wanted.extend(colour_by);
    let t = p.results(&wanted)?;
    let blocks = t.text("block");
    let rows: Vec<usize> = (0..t.rows)
        .filter(|&i| t.ok(i) && blocks.is_none_or(|b| b[i] == "A" || b[i] == "B"))
        .filter(|&i| names.iter().all(|n| t.num(n).is_some_and(|v| v[i].is_finite())))
        .collect();
    if rows.is_empty() {
        return Err(p.unsuitable("scatter", "no row is ok".into()));
    }
    let usable = rows.len();
    let stride = rows.len().div_ceil(MAX_DOTS).max(1);
    let rows: Vec<usize> = rows.into_iter().step_by(stride).collect();
    let column =
        |name: &str| -> Vec<f64> { t.num(name).map(|v| rows.iter().map(|&i| v[i]).collect()).unwrap_or_default() };
    let inputs = sample
        .inputs
        .iter()
        .map(|s| {
            let (lo, hi) = s.distribution.bounds();
            let axis = if s.distribution.is_log() { AxisCoord::log(lo, hi) } else { AxisCoord::linear(lo, hi) };
            (label::titled(s.name, t.unit(s.name)), axis, column(s.name))
        })
        .collect();
    let outputs = names
        .iter()
        .map(|&n| {
            let v = column(n);
            let (lo, hi) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
            let pad = 0.05 * (hi - lo).max(hi.abs() * 1e-9).max(1e-300);
            let axis = if lo > 0.0 && hi / lo > 10.0 {
                AxisCoord::log(lo / 1.1, hi * 1.1)
            } else {
                AxisCoord::linear(lo - pad, hi + pad)
            };
            (label::titled(n, t.unit(n)), axis, v)
        })
        .collect();
    let (group, groups) = match colour_by.and_then(|a| t.num(a).map(|v| (a, v))) {
        Some((a, v)) => {
            let mut values: Vec<f64> = rows.iter().map(|&i| v[i]).collect();
            values.sort_by(f64::total_cmp);
            values.dedup();
            let group =
                rows.iter().map(|&i| values.iter().position(|x| x.total_cmp(&v[i]).is_eq()).unwrap_or(0)).collect();
            (group, values.iter().map(|x| format!("{} = {}", label::symbol(a), label::value(*x))).collect())
        }
        None => (vec![0; rows.len()], Vec::new()),
    };
    let method = match sample.method {
        crate::numeric::sample::Method::Sobol => "scrambled Sobol'",
        crate::numeric::sample::Method::Lhs => "Latin hypercube",
        crate::numeric::sample::Method::Random => "random",
    };
    // n is the study's: a Saltelli design's A and B rows are 2n designs
    let designs = match sample.sensitivity {
        Some(_) => format!("n = {} {method} samples, their A and B rows: {usable} ok designs", sample.n),
        None => format!("n = {} {method} samples: {usable} ok designs", sample.n),
    };
    let fig = ScatterPlot {
        title: format!("{}: sampled inputs against outputs", p.study.name),
        subtitle: format!(
            "{}{designs} ({} drawn). A trend is what the input does; an even band, an input that does not matter.",
            label::lead(&p.study.description),
            group.len()
        ),
        inputs,
        outputs,
        group,
        groups,
    };
    save(&fig, &p.plots_dir()?, "scatter")
}

/// The size of a row's title (drawn upright beside the row): the notes' size, smaller when
/// the title would run into the next row's.
fn desc_size<DB: DrawingBackend>(cell: &DrawingArea<DB, Shift>, title: &str) -> f64 {
    let room = cell.dim_in_pixel().1 as i32 - 24;
    let fits = |size: f64| cell.estimate_text_size(title, &text(size)).map_or(true, |(w, _)| (w as i32) <= room);
    [NOTE, NOTE - 1.0, NOTE - 2.0, NOTE - 3.0, NOTE - 4.0].into_iter().find(|&s| fits(s)).unwrap_or(NOTE - 5.0)
}

impl Figure for ScatterPlot {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let area = header(root, &self.title, &self.subtitle)?;
        let cells = area.split_evenly((self.outputs.len(), self.inputs.len()));
        let (rows, cols) = (self.outputs.len(), self.inputs.len());
        for (r, (y_name, y_axis, y)) in self.outputs.iter().enumerate() {
            for (c, (x_name, x_axis, x)) in self.inputs.iter().enumerate() {
                let cell = &cells[r * cols + c];
                let mut chart = ChartBuilder::on(cell)
                    .margin(6)
                    // room for the last column's rightmost tick label
                    .margin_right(if c + 1 == cols { 22 } else { 6 })
                    .x_label_area_size(if r + 1 == rows { 48 } else { 22 })
                    .y_label_area_size(if c == 0 { 86 } else { 46 })
                    .build_cartesian_2d(x_axis.clone(), y_axis.clone())?;
                chart
                    .configure_mesh()
                    .x_labels(3)
                    .y_labels(4)
                    .x_desc(if r + 1 == rows { x_name.as_str() } else { "" })
                    .y_desc(if c == 0 { y_name.as_str() } else { "" })
                    .label_style(text(13.0))
                    .axis_desc_style(text(desc_size(cell, y_name)))
                    .bold_line_style(RGBColor(225, 225, 225))
                    .light_line_style(RGBColor(246, 246, 246))
                    .draw()?;
                let dots = x
                    .iter()
                    .zip(y)
                    .zip(&self.group)
                    .map(|((&a, &b), &g)| Circle::new((a, b), 1, colour(g).mix(0.6).filled()));
                chart.draw_series(dots)?;
                if r == 0 && c + 1 == cols && !self.groups.is_empty() {
                    for (g, name) in self.groups.iter().enumerate() {
                        let col = colour(g);
                        chart
                            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
                            .label(name.clone())
                            .legend(move |(px, py)| Circle::new((px + 10, py), 4, col.filled()));
                    }
                    legend(&mut chart.configure_series_labels(), SeriesLabelPosition::UpperRight).draw()?;
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The scatter matrix of the full-car study's shape (five inputs, four outputs with long
    /// names and units): no two texts overlap (the rows' y titles ran into each other).
    #[test]
    fn no_two_texts_overlap() {
        let input = |name: &str, lo: f64, hi: f64| {
            let v: Vec<f64> = (0..200).map(|i| lo + (hi - lo) * f64::from(i) / 199.0).collect();
            (name.to_string(), AxisCoord::linear(lo, hi), v)
        };
        let fig = ScatterPlot {
            title: "full-car-sensitivity: sampled inputs against outputs".into(),
            subtitle: "Which of the springs, dampers and anti-roll bars drives seat comfort, roll and each corner's \
                       road holding: Sobol' indices of the full car on isotropic class C tracks. n = 256 scrambled \
                       Sobol' samples, their A and B rows: 512 ok designs (512 drawn). A trend is what the input \
                       does; an even band, an input that does not matter."
                .into(),
            inputs: vec![
                input("k1 [N/m]", 18000.0, 32000.0),
                input("k2 [N/m]", 16000.0, 30000.0),
                input("β [s]", 0.035, 0.135),
                input("k_arb1 [N/m]", 0.0, 40000.0),
                input("k_arb2 [N/m]", 0.0, 20000.0),
            ],
            outputs: vec![
                input("rms_seat_acc_wk [m/s²]", 0.75, 1.25),
                input("rms_roll_acc [rad/s²]", 1.3, 2.1),
                input("dlc_fl [-]", 0.215, 0.29),
                input("dlc_rl [-]", 0.245, 0.35),
            ],
            group: vec![0; 200],
            groups: Vec::new(),
        };
        let clashes = crate::plot::figure::record::overlapping(&fig);
        assert!(clashes.is_empty(), "{clashes:?}");
    }
}
