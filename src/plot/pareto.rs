//! The comfort/road-holding trade-off of a damper sweep: every point as a grey dot at (Wk
//! body acceleration, dynamic load coefficient), and the Pareto front (the points no other
//! point beats in both, minimising both) as a line, one per unsprung-mass ratio if swept.

use super::axis::AxisCoord;
use super::figure::{DrawResult, Figure, SAMPLE, colour, header, legend, quiet_corner, save, xy_chart};
use super::{PlotError, Plots, label};
use crate::models::ModelKind;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::PathBuf;

/// The columns tried for x (comfort) and y (road holding), best first.
const X_COLUMNS: [&str; 2] = ["rms_body_acc_wk", "rms_body_acc"];
const Y_COLUMNS: [&str; 2] = ["dlc", "rms_tyre_load"];
/// The front is split by this axis when it is swept.
const GROUP_BY: &str = "mn_ms";

struct ParetoPlot {
    title: String,
    subtitle: String,
    x_desc: String,
    y_desc: String,
    points: Vec<(f64, f64)>,
    /// Rows whose search (an optimum column's) did not converge or whose starts disagree:
    /// drawn hollow, left out of the fronts.
    unsure: Vec<(f64, f64)>,
    fronts: Vec<(String, Vec<(f64, f64)>)>,
}

use crate::run::analyze::front;

fn pick<'a>(t: &super::read::Table, names: &[&'a str]) -> Option<&'a str> {
    names.iter().copied().find(|n| t.has(n))
}

/// Draws `pareto`.
pub(crate) fn draw(p: &Plots) -> Result<Vec<PathBuf>, PlotError> {
    p.require_model("pareto", ModelKind::QuarterCar)?;
    let t = p.results(&[&["status", GROUP_BY][..], &X_COLUMNS, &Y_COLUMNS].concat())?;
    let missing = |names: [&str; 2]| PlotError::MissingColumn {
        plot: "pareto",
        column: format!("`{}` or `{}`", names[0], names[1]),
        dir: t.dir.clone(),
        hint: "give the study a `[road]` table and name the column in `[output] columns`",
    };
    let xc = pick(&t, &X_COLUMNS).ok_or_else(|| missing(X_COLUMNS))?;
    let yc = pick(&t, &Y_COLUMNS).ok_or_else(|| missing(Y_COLUMNS))?;
    let (x, y) = (t.num(xc).unwrap_or_default(), t.num(yc).unwrap_or_default());
    let rows: Vec<usize> = (0..t.rows).filter(|&i| t.ok(i) && x[i].is_finite() && y[i].is_finite()).collect();
    let points: Vec<(f64, f64)> = rows.iter().map(|&i| (x[i], y[i])).collect();
    let status = t.text("status");
    let unsure: Vec<(f64, f64)> = (0..t.rows)
        .filter(|&i| status.is_some_and(|s| s[i].starts_with("not converged") || s[i].starts_with("local optimum")))
        .filter(|&i| x[i].is_finite() && y[i].is_finite())
        .map(|i| (x[i], y[i]))
        .collect();
    let swept = p.study.axes.iter().any(|a| a.name == GROUP_BY && a.values.len() > 1);
    let fronts = match t.num(GROUP_BY).filter(|_| swept) {
        Some(g) => {
            let mut values: Vec<f64> = rows.iter().map(|&i| g[i]).collect();
            values.sort_by(f64::total_cmp);
            values.dedup();
            let member = |v: f64| rows.iter().filter(move |&&i| g[i].total_cmp(&v).is_eq()).map(|&i| (x[i], y[i]));
            values.iter().map(|&v| (format!("Pareto front, m_n/m_s = {}", label::value(v)), front(member(v)))).collect()
        }
        None => vec![("Pareto front".to_string(), front(points.iter().copied()))],
    };
    let fig = ParetoPlot {
        title: format!("{}: comfort against road holding", p.study.name),
        subtitle: format!("{} Grey: every point; lower left is better.", label::sentence(&p.study.description)),
        x_desc: format!("{xc} [{}] (comfort)", label::unit(t.unit(xc))),
        y_desc: format!("{yc} [{}] (road holding)", label::unit(t.unit(yc))),
        points,
        unsure,
        fronts,
    };
    save(&fig, &p.plots_dir()?, "pareto")
}

fn padded(values: impl Iterator<Item = f64> + Clone) -> (f64, f64) {
    let lo = values.clone().fold(f64::INFINITY, f64::min);
    let hi = values.fold(f64::NEG_INFINITY, f64::max);
    let pad = 0.04 * (hi - lo).max(1e-12);
    ((lo - pad).max(0.0), hi + pad)
}

impl Figure for ParetoPlot {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let area = header(root, &self.title, &self.subtitle)?;
        let all = || self.points.iter().chain(&self.unsure);
        let (x0, x1) = padded(all().map(|p| p.0));
        let (y0, y1) = padded(all().map(|p| p.1));
        let (x, y) = (AxisCoord::linear(x0, x1), AxisCoord::linear(y0, y1));
        let corner = quiet_corner(self.points.iter().map(|p| (x.fraction(p.0), y.fraction(p.1))));
        let mut chart = xy_chart(&area, (x, y), (&self.x_desc, &self.y_desc))?;
        let grey = RGBColor(175, 175, 175);
        chart
            .draw_series(self.points.iter().map(|&p| Circle::new(p, 2, grey.filled())))?
            .label("design points")
            .legend(move |(x, y)| Circle::new((x + SAMPLE / 2, y), 3, grey.filled()));
        if !self.unsure.is_empty() {
            let dark = RGBColor(110, 110, 110);
            chart
                .draw_series(self.unsure.iter().map(|&p| Circle::new(p, 4, dark.stroke_width(2))))?
                .label("not converged or local optimum (not in the front)")
                .legend(move |(x, y)| Circle::new((x + SAMPLE / 2, y), 4, dark.stroke_width(2)));
        }
        for (k, (name, line)) in self.fronts.iter().enumerate() {
            let c = colour(k);
            // Markers only where they can be told apart.
            let r = if line.len() > 30 { 0 } else { 4 };
            chart.draw_series(LineSeries::new(line.iter().copied(), c.stroke_width(3)))?;
            chart.draw_series(line.iter().map(|&p| Circle::new(p, r, c.filled())))?.label(name.clone()).legend(
                move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (SAMPLE, 0)], c.stroke_width(3))
                        + Circle::new((SAMPLE / 2, 0), r, c.filled())
                },
            );
        }
        legend(&mut chart.configure_series_labels(), corner).draw()?;
        Ok(())
    }
}
