//! The Sobol' indices of a `[sensitivity]` study (`sensitivity/indices.parquet`): one panel
//! per output, two bars per sampled input, the first-order index S1 (what the input does
//! alone) and the total index ST (alone and through its interactions), each with its 95 %
//! bootstrap half-width as an error bar. The gap ST − S1 is the input's interaction. One
//! image per point of the other axes (at most [`MAX_IMAGES`], evenly chosen).

use super::axis::AxisCoord;
use super::figure::{AXIS, DrawResult, Figure, SAMPLE, TICK, colour, header, legend, save, text};
use super::{PlotError, Plots};
use crate::run::analyze::sensitivity::INDICES;
use plotters::coord::Shift;
use plotters::prelude::*;
use polars::prelude::*;
use std::path::PathBuf;

/// Most images drawn (one per point of the other axes).
const MAX_IMAGES: usize = 6;

/// One output's bars: per input (S1, S1_conf, ST, ST_conf).
struct Panel {
    output: String,
    bars: Vec<[f64; 4]>,
}

struct SensitivityPlot {
    title: String,
    subtitle: String,
    inputs: Vec<String>,
    panels: Vec<Panel>,
}

/// Draws `sensitivity`.
pub(crate) fn draw(p: &Plots) -> Result<Vec<PathBuf>, PlotError> {
    let path = p.dir.sensitivity().join(INDICES);
    let read_error = |message: String| PlotError::Read { path: path.clone(), message };
    let file = std::fs::File::open(&path).map_err(|e| {
        read_error(format!("{e} (the indices are computed when the dataset is complete: run `ridestudy analyze DIR`)"))
    })?;
    let df = ParquetReader::new(file).finish().map_err(|e| read_error(e.to_string()))?;
    let text_col = |name: &str| -> Result<Vec<String>, PlotError> {
        let c = df.column(name).map_err(|e| read_error(e.to_string()))?;
        let c = c.cast(&DataType::String).map_err(|e| read_error(e.to_string()))?;
        Ok(c.str().map_err(|e| read_error(e.to_string()))?.iter().map(|s| s.unwrap_or("").to_string()).collect())
    };
    let num_col = |name: &str| -> Result<Vec<f64>, PlotError> {
        let c = df.column(name).map_err(|e| read_error(e.to_string()))?;
        let c = c.cast(&DataType::Float64).map_err(|e| read_error(e.to_string()))?;
        Ok(c.f64().map_err(|e| read_error(e.to_string()))?.iter().map(|v| v.unwrap_or(f64::NAN)).collect())
    };
    let (outputs, inputs) = (text_col("output")?, text_col("input")?);
    let values = [num_col("S1")?, num_col("S1_conf")?, num_col("ST")?, num_col("ST_conf")?];
    let samples = num_col("samples")?;
    // the rows of one point of the other axes share the values of those axes' columns
    let axes: Vec<&str> = p.study.axes.iter().map(|a| a.name).collect();
    let axis_text: Vec<Vec<String>> = axes.iter().map(|a| text_col(a)).collect::<Result<_, _>>()?;
    let key = |i: usize| -> Vec<String> { axis_text.iter().map(|c| c[i].clone()).collect() };
    let mut groups: Vec<(Vec<String>, Vec<usize>)> = Vec::new();
    for i in 0..df.height() {
        let k = key(i);
        match groups.iter_mut().find(|(g, _)| *g == k) {
            Some((_, rows)) => rows.push(i),
            None => groups.push((k, vec![i])),
        }
    }
    let sample =
        p.study.sample.as_ref().ok_or_else(|| p.unsuitable("sensitivity", "the study samples nothing".into()))?;
    let names: Vec<String> = sample.inputs.iter().map(|s| s.name.to_string()).collect();
    let chosen: Vec<usize> = if groups.len() <= MAX_IMAGES {
        (0..groups.len()).collect()
    } else {
        (0..MAX_IMAGES).map(|k| k * (groups.len() - 1) / (MAX_IMAGES - 1)).collect()
    };
    let dir = p.plots_dir()?;
    let mut written = Vec::new();
    for g in chosen {
        let (group, rows) = &groups[g];
        let mut panels: Vec<Panel> = Vec::new();
        for &i in rows {
            let Some(j) = names.iter().position(|n| *n == inputs[i]) else { continue };
            let panel = match panels.iter_mut().position(|pn| pn.output == outputs[i]) {
                Some(k) => &mut panels[k],
                None => {
                    panels.push(Panel { output: outputs[i].clone(), bars: vec![[f64::NAN; 4]; names.len()] });
                    panels.last_mut().expect("pushed")
                }
            };
            panel.bars[j] = [values[0][i], values[1][i], values[2][i], values[3][i]];
        }
        let at: Vec<String> = axes.iter().zip(group).map(|(a, v)| format!("{a} = {v}")).collect();
        let n = rows.first().map_or(0.0, |&i| samples[i]);
        let subtitle = format!(
            "{}S1: the input alone; ST: with its interactions; bars ± 95 % bootstrap half-widths; {} samples of {}.",
            if at.is_empty() { String::new() } else { format!("At {}. ", at.join(", ")) },
            n,
            names.join(", ")
        );
        let fig = SensitivityPlot {
            title: format!("{}: Sobol' sensitivity indices", p.study.name),
            subtitle,
            inputs: names.clone(),
            panels,
        };
        let stem = if groups.len() == 1 {
            "sensitivity".to_string()
        } else {
            let parts: Vec<String> = axes.iter().zip(group).map(|(a, v)| format!("{a}-{v}")).collect();
            format!("sensitivity-{}", parts.join("-"))
        };
        written.extend(save(&fig, &dir, &stem)?);
    }
    Ok(written)
}

impl Figure for SensitivityPlot {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let area = header(root, &self.title, &self.subtitle)?;
        let panels = area.split_evenly((1, self.panels.len().max(1)));
        // one scale for every panel, so that bars compare across outputs
        let ends = self.panels.iter().flat_map(|p| &p.bars).flat_map(|b| [b[0] - b[1], b[2] + b[3]]);
        let lo = ends.clone().filter(|v| v.is_finite()).fold(0.0f64, f64::min).max(-0.5);
        let hi = ends.filter(|v| v.is_finite()).fold(0.1f64, f64::max).min(1.5) * 1.22; // room for the legend
        let names: Vec<String> = self.inputs.iter().map(|n| super::label::symbol(n).to_string()).collect();
        for (k, (panel, area)) in self.panels.iter().zip(&panels).enumerate() {
            // the input names at the largest size at which they do not run together
            let y_area = if k == 0 { 80 } else { 50 };
            let slot = (area.dim_in_pixel().0 as i32 - 32 - y_area) / names.len().max(1) as i32 - 6;
            let fits = |size: f64| {
                names.iter().all(|n| area.estimate_text_size(n, &text(size)).map_or(true, |(w, _)| w as i32 <= slot))
            };
            let size = [TICK, TICK - 2.0, TICK - 4.0, TICK - 6.0].into_iter().find(|&s| fits(s)).unwrap_or(TICK - 7.0);
            let x = AxisCoord::categories(names.clone());
            let y = AxisCoord::linear(lo, hi);
            let mut chart = ChartBuilder::on(area)
                .margin(16)
                .caption(&panel.output, text(AXIS))
                .x_label_area_size(44)
                .y_label_area_size(y_area)
                .build_cartesian_2d(x, y)?;
            chart
                .configure_mesh()
                .disable_x_mesh()
                .x_labels(self.inputs.len())
                .y_desc(if k == 0 { "index (share of the variance)" } else { "" })
                .label_style(text(TICK))
                .x_label_style(text(size))
                .axis_desc_style(text(AXIS))
                .bold_line_style(RGBColor(215, 215, 215))
                .light_line_style(RGBColor(243, 243, 243))
                .draw()?;
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(-0.5, 0.0), (self.inputs.len() as f64 - 0.5, 0.0)],
                BLACK.stroke_width(1),
            )))?;
            for (which, (offset, name)) in [(-0.19, "S1, first order"), (0.19, "ST, total")].into_iter().enumerate() {
                let c = colour(which);
                let bars = panel.bars.iter().enumerate().filter(|(_, b)| b[2 * which].is_finite()).map(|(j, b)| {
                    let x0 = j as f64 + offset - 0.17;
                    Rectangle::new([(x0, 0.0), (x0 + 0.34, b[2 * which])], c.mix(0.85).filled())
                });
                let series = chart.draw_series(bars)?;
                if k == 0 {
                    series
                        .label(name)
                        .legend(move |(x, y)| Rectangle::new([(x, y - 7), (x + SAMPLE, y + 7)], c.mix(0.85).filled()));
                }
                let whiskers =
                    panel.bars.iter().enumerate().filter(|(_, b)| b[2 * which].is_finite()).flat_map(|(j, b)| {
                        let (v, h) = (b[2 * which], b[2 * which + 1]);
                        let xc = j as f64 + offset;
                        [
                            PathElement::new(vec![(xc, v - h), (xc, v + h)], BLACK.stroke_width(2)),
                            PathElement::new(vec![(xc - 0.06, v - h), (xc + 0.06, v - h)], BLACK.stroke_width(2)),
                            PathElement::new(vec![(xc - 0.06, v + h), (xc + 0.06, v + h)], BLACK.stroke_width(2)),
                        ]
                    });
                chart.draw_series(whiskers)?;
            }
            if k == 0 {
                legend(&mut chart.configure_series_labels(), SeriesLabelPosition::UpperRight).draw()?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Four panels of five inputs with the full car's names: no two texts overlap (`beta`,
    /// `k_arb1` and `k_arb2` ran together under the bars).
    #[test]
    fn no_two_texts_overlap() {
        let bars = vec![
            [0.2, 0.05, 0.3, 0.05],
            [0.1, 0.02, 0.2, 0.03],
            [0.8, 0.1, 0.9, 0.1],
            [0.0, 0.01, 0.0, 0.01],
            [0.05, 0.02, 0.1, 0.02],
        ];
        let panels = ["rms_seat_acc_wk", "rms_roll_acc", "dlc_fl", "dlc_rl"]
            .iter()
            .map(|o| Panel { output: o.to_string(), bars: bars.clone() })
            .collect();
        let fig = SensitivityPlot {
            title: "full-car-sensitivity: Sobol' sensitivity indices".into(),
            subtitle: "S1: the input alone; ST: with its interactions.".into(),
            inputs: ["k1", "k2", "beta", "k_arb1", "k_arb2"].iter().map(|s| s.to_string()).collect(),
            panels,
        };
        let clashes = crate::plot::figure::record::overlapping(&fig);
        assert!(clashes.is_empty(), "{clashes:?}");
    }
}
