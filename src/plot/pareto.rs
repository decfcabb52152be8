//! The comfort/road-holding trade-off of a damper sweep: every point as a grey dot at (Wk
//! body acceleration, dynamic load coefficient), and the Pareto front (the points no other
//! point beats in both, minimising both) as a line, one per unsprung-mass ratio if swept.

use super::axis::AxisCoord;
use super::figure::{DrawResult, Figure, SAMPLE, colour, header, legend, quiet_corner, save, xy_chart};
use super::{PlotError, Plots, label};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::PathBuf;

/// The front is split by this axis when it is swept and `[output] pareto` names no `by`.
const GROUP_BY: &str = "mn_ms";

/// At most this many fronts (the first groups, in point order).
const MAX_FRONTS: usize = 8;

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

/// The columns drawn and the axes that split the fronts: `[output] pareto`'s when it is
/// given, else the model's first comfort column and road-holding family the results hold
/// (the worst member of the family, a wheel's or an axle's), split by m_n/m_s when swept.
fn choose<'a>(p: &Plots<'a>, t: &super::read::Table) -> Result<(&'a str, Vec<&'a str>, Vec<&'a str>), PlotError> {
    let study = p.study;
    if let Some(pc) = &study.output.pareto {
        let name = |c: usize| study.model.outputs()[c].name;
        let by = pc.by.iter().map(|&i| study.model.inputs()[i].name).collect();
        return Ok((name(pc.columns[0]), vec![name(pc.columns[1])], by));
    }
    let geometry = study.model.geometry();
    let missing = |what: String| PlotError::MissingColumn {
        plot: "pareto",
        column: what,
        dir: t.dir.clone(),
        hint: "give the study a `[road]` table and name the column in `[output] columns`",
    };
    let xc = geometry.comfort.iter().copied().find(|n| t.has(n));
    let xc = xc.ok_or_else(|| missing(format!("`{}`", geometry.comfort.join("` or `"))))?;
    let family = geometry.road_holding.iter().find(|f| f.iter().all(|n| t.has(n)));
    let family = family.ok_or_else(|| {
        let names: Vec<String> = geometry.road_holding.iter().map(|f| format!("`{}`", f.join("`, `"))).collect();
        missing(names.join(" or "))
    })?;
    let swept = study.axes.iter().any(|a| a.name == GROUP_BY && a.values.len() > 1);
    Ok((xc, family.to_vec(), if swept { vec![GROUP_BY] } else { vec![] }))
}

/// Draws `pareto`.
pub(crate) fn draw(p: &Plots) -> Result<Vec<PathBuf>, PlotError> {
    let geometry = p.study.model.geometry();
    let axes: Vec<&str> = p.study.axes.iter().map(|a| a.name).collect();
    let families = geometry.road_holding.iter().flat_map(|f| f.iter().copied());
    let mut wanted: Vec<&str> =
        ["status"].into_iter().chain(geometry.comfort.iter().copied()).chain(families).collect();
    wanted.extend(&axes);
    if let Some(pc) = &p.study.output.pareto {
        wanted.extend(pc.columns.iter().map(|&c| p.study.model.outputs()[c].name));
    }
    let t = p.results(&wanted)?;
    let (xc, family, by) = choose(p, &t)?;
    let x = t.num(xc).unwrap_or_default();
    let members: Vec<&[f64]> = family.iter().map(|n| t.num(n).unwrap_or_default()).collect();
    // the worst wheel or axle
    let y: Vec<f64> = (0..t.rows).map(|i| members.iter().map(|m| m[i]).fold(f64::NEG_INFINITY, f64::max)).collect();
    let rows: Vec<usize> = (0..t.rows).filter(|&i| t.ok(i) && x[i].is_finite() && y[i].is_finite()).collect();
    let points: Vec<(f64, f64)> = rows.iter().map(|&i| (x[i], y[i])).collect();
    let status = t.text("status");
    let unsure: Vec<(f64, f64)> = (0..t.rows)
        .filter(|&i| status.is_some_and(|s| s[i].starts_with("not converged") || s[i].starts_with("local optimum")))
        .filter(|&i| x[i].is_finite() && y[i].is_finite())
        .map(|i| (x[i], y[i]))
        .collect();
    let mut groups: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for &i in &rows {
        let key = label::point_label(&t, &by, i);
        match groups.iter_mut().find(|g| g.0 == key) {
            Some(g) => g.1.push((x[i], y[i])),
            None => groups.push((key, vec![(x[i], y[i])])),
        }
    }
    let shown = groups.len().min(MAX_FRONTS);
    let more =
        if groups.len() > shown { format!(" The first {shown} of {} fronts.", groups.len()) } else { String::new() };
    let fronts = groups
        .into_iter()
        .take(MAX_FRONTS)
        .map(|(key, members)| {
            let name = if key.is_empty() { "Pareto front".to_string() } else { format!("Pareto front, {key}") };
            (name, front(members))
        })
        .collect();
    let yc = if family.len() > 1 { format!("max({})", family.join(", ")) } else { family[0].to_string() };
    let worst = if family.len() > 1 { " Road holding: the worst axle or wheel." } else { "" };
    let fig = ParetoPlot {
        title: format!("{}: comfort against road holding", p.study.name),
        subtitle: format!("{}Grey: every point; lower left is better.{worst}{more}", label::lead(&p.study.description)),
        x_desc: format!("{xc} [{}] (comfort)", label::unit(t.unit(xc))),
        y_desc: format!("{yc} [{}] (road holding)", label::unit(t.unit(family[0]))),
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
        let corner = quiet_corner(all().map(|p| (x.fraction(p.0), y.fraction(p.1))));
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::figure::record::{at, linear_axes, pixels};

    /// A plot of known points: a front of three at (1, 4), (2, 2), (4, 1), a dominated point
    /// at (2.5, 3), and a not-converged row at (1, 1) (the legend covered it: it was placed
    /// by the converged points only).
    fn known() -> ParetoPlot {
        let front = vec![(1.0, 4.0), (2.0, 2.0), (4.0, 1.0)];
        ParetoPlot {
            title: "known".into(),
            subtitle: "known points".into(),
            x_desc: "comfort".into(),
            y_desc: "road holding".into(),
            points: [front.clone(), vec![(2.5, 3.0)]].concat(),
            unsure: vec![(1.0, 1.0)],
            fronts: vec![("Pareto front".into(), front)],
        }
    }

    /// The pixels where the known points must be drawn carry their colours (the front's
    /// markers, the grey of a dominated point, the dark ring of a row not converged) and the
    /// empty parts of the chart are background.
    #[test]
    fn known_points_are_drawn_where_they_lie() {
        let fig = known();
        let (px, py) = linear_axes(&fig);
        let image = pixels(&fig);
        let pixel = |x: f64, y: f64| at(&image, (px(x).round() as i32, py(y).round() as i32));
        let near = |got: [u8; 3], want: RGBColor| {
            got.iter().zip([want.0, want.1, want.2]).all(|(&g, w)| (i32::from(g) - i32::from(w)).abs() <= 12)
        };
        for (x, y) in [(1.0, 4.0), (2.0, 2.0), (4.0, 1.0)] {
            assert!(near(pixel(x, y), colour(0)), "front marker at ({x}, {y}): {:?}", pixel(x, y));
        }
        // the front's line between two markers
        assert!(near(pixel(3.0, 1.5), colour(0)), "front line at (3, 1.5): {:?}", pixel(3.0, 1.5));
        assert!(near(pixel(2.5, 3.0), RGBColor(175, 175, 175)), "grey point: {:?}", pixel(2.5, 3.0));
        // the ring of the row not converged: dark on its circle, its centre left open
        let (cx, cy) = (px(1.0).round() as i32, py(1.0).round() as i32);
        assert!(near(at(&image, (cx + 4, cy)), RGBColor(110, 110, 110)), "{:?}", at(&image, (cx + 4, cy)));
        assert!(!near(at(&image, (cx, cy)), RGBColor(110, 110, 110)), "the ring is filled");
        // where no data is: white, or a grid line's grey
        for (x, y) in [(3.0, 2.2), (1.4, 2.0), (1.5, 1.1), (3.8, 1.8)] {
            let got = pixel(x, y);
            assert!(got.iter().all(|&c| c >= 210) && got[0] == got[1] && got[1] == got[2], "({x}, {y}): {got:?}");
        }
    }
}
