//! Frequency responses (Figs. 10.7–10.13 for the quarter car): the curves the model's
//! geometry names for comfort (the body's or the seat's acceleration) or road holding (the
//! tyre load, one curve per axle where there are two, the rear dashed) over a log frequency
//! axis, one colour per point; for a single corner, the fixed points O, A, B, C (comfort) or
//! O, Â, B̂ (road holding) when the points differ only in c, since every curve then passes
//! through them.

use super::axis::AxisCoord;
use super::figure::{
    AXIS, DrawResult, Figure, SAMPLE, TICK, clip, colour, header, legend, quiet_corner, sample_line, save, text, thin,
};
use super::label::{self, point_label, varying};
use super::read::Table;
use super::sweep::Sweep;
use super::{PlotError, Plots};
use crate::models::geometry::Body;
use crate::models::quarter_car::QuarterCar;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::f64::consts::TAU;
use std::path::PathBuf;

/// At most this many curves (evenly chosen among the points).
const MAX_CURVES: usize = 10;

/// The y axis ends at this multiple of the highest damped curve: the c = 0 and c = ∞ curves
/// go to infinity at their resonances and would flatten the others.
const CLIP_OVER_DAMPED: f64 = 2.5;

struct Curve {
    label: String,
    points: Vec<(f64, f64)>,
    /// c = 0 or c = ∞: drawn dashed, as the limits they are.
    limit: bool,
    /// Which column of the model's family (0 front or the only one, 1 rear: dashed).
    member: usize,
}

struct FrfPlot {
    title: String,
    subtitle: String,
    y_desc: &'static str,
    f: (f64, f64),
    top: f64,
    curves: Vec<Curve>,
    fixed: Vec<(Mark, f64, f64)>,
    /// Columns per point (a curve's colour is its point's).
    members: usize,
}

/// The name of a fixed point: a letter, with a hat for the road-holding ones (drawn apart:
/// the font has no precomposed B̂ and ab_glyph does not place combining marks).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Mark {
    letter: &'static str,
    hat: bool,
    /// Label to the left of the point (where the curves on its right rise steeply).
    left: bool,
}

/// Draws `frf_body_acc` or `frf_tyre_load`: the model's curves of the plot (its geometry's
/// family, one column per axle where it has two), for each chosen point.
pub(crate) fn draw(p: &Plots, plot: &'static str) -> Result<Vec<PathBuf>, PlotError> {
    let geometry = p.study.model.geometry();
    let spec = geometry.frf(plot).ok_or_else(|| p.unsuitable(plot, "the model has no such curves".into()))?;
    let columns: Vec<&str> = spec.columns.iter().map(|c| c.0).collect();
    let frf = p.frf(plot, &[&["f"][..], &columns].concat())?;
    let f = frf.require(plot, "f", "it is written whenever `[output] frf = true`")?;
    let gains = columns
        .iter()
        .map(|c| frf.require(plot, c, "it is written whenever `[output] frf = true`"))
        .collect::<Result<Vec<_>, _>>()?;
    let axes: Vec<&str> = p.study.axes.iter().map(|a| a.name).collect();
    let corner = geometry.body == Body::Corner;
    let car: &[&str] = if corner { &["m_s", "m_n", "k", "c", "b", "p"] } else { &[] };
    let results = p.results(&[&["status"][..], car, &axes].concat())?;
    let (rows, held) = curves_by_axes(p, &results, MAX_CURVES / columns.len());
    let names = varying(p.study, &results, &rows);
    let frf_points = frf.points();
    let curves: Vec<Curve> = rows
        .iter()
        .flat_map(|&i| {
            let point = results.num("point").map_or(0, |v| v[i] as u64);
            let c = results.num("c").map_or(f64::NAN, |v| v[i]);
            let label = point_label(&results, &names, i);
            let (frf, f, frf_points) = (&frf, f, &frf_points);
            gains.iter().zip(spec.columns).enumerate().map(move |(member, (gain, (_, part)))| {
                let points = (0..frf.rows).filter(|&r| frf_points[r] == point).map(|r| (f[r], gain[r])).collect();
                let label = match (label.is_empty(), part.is_empty()) {
                    (_, true) => label.clone(),
                    (true, false) => part.to_string(),
                    (false, false) => format!("{label}, {part}"),
                };
                Curve { label, points, limit: c == 0.0 || c.is_infinite(), member }
            })
        })
        .collect();
    let f_range = (f.iter().copied().fold(f64::INFINITY, f64::min), f.iter().copied().fold(0.0, f64::max));
    let fixed = if corner && names.iter().all(|n| *n == "c" || *n == "c_copt") {
        fixed_points(&results, &rows, plot == "frf_body_acc")
    } else {
        vec![]
    };
    let family = if columns.len() > 1 { "Dashed: the rear axle." } else { "" };
    let fig = FrfPlot {
        title: format!("{}: {}{held}", p.study.name, spec.what),
        subtitle: format!("{}{family}", label::lead(&p.study.description)).trim_end().to_string(),
        y_desc: spec.y_desc,
        f: f_range,
        top: top(&curves),
        curves,
        fixed,
        members: columns.len(),
    };
    save(&fig, &p.plots_dir()?, plot)
}

/// The rows drawn: one curve per value of one swept dimension (the damping's when it is
/// swept, else the last swept one; at most [`MAX_CURVES`], evenly chosen), the other swept
/// dimensions held at their first value, which the returned title suffix names.
fn curves_by_axes(p: &Plots, results: &Table, max: usize) -> (Vec<usize>, String) {
    let study = p.study;
    let len = |d: usize| study.axes[study.dims[d][0]].values.len();
    let swept: Vec<usize> = (0..study.dims.len()).filter(|&d| len(d) > 1).collect();
    let damping =
        swept.iter().copied().find(|&d| study.dims[d].iter().any(|&a| matches!(study.axes[a].name, "c" | "c_copt")));
    let Some(varied) = damping.or(swept.last().copied()) else {
        return ((0..results.rows).filter(|&i| results.ok(i)).collect(), String::new());
    };
    let points = results.points();
    let mut by_value: Vec<Option<usize>> = vec![None; len(varied) as usize];
    for (i, &point) in points.iter().enumerate() {
        let idx = p.dim_indices(point);
        if results.ok(i) && swept.iter().all(|&d| d == varied || idx[d] == 0) {
            by_value[idx[varied]].get_or_insert(i);
        }
    }
    let rows = evenly(by_value.into_iter().flatten().collect(), max);
    let held: Vec<String> = swept
        .iter()
        .filter(|&&d| d != varied)
        .flat_map(|&d| study.dims[d].iter().map(move |&a| (d, a)))
        .map(|(d, a)| {
            let sweep = Sweep::new(study, d);
            let name = study.axes[a].name;
            let value = if a == study.dims[d][0] {
                sweep.value_text(0)
            } else {
                super::label::value(study.axes[a].values.value(0))
            };
            format!("{} = {value}", super::label::symbol(name))
        })
        .collect();
    let held = if held.is_empty() { String::new() } else { format!(" ({})", held.join(", ")) };
    (rows, held)
}

/// The colour of curve `i` of `n`: the palette while it lasts, evenly along viridis beyond.
fn curve_colour(i: usize, n: usize) -> RGBColor {
    if n <= super::figure::PALETTE.len() { colour(i) } else { super::colour::viridis(0.9 * i as f64 / (n - 1) as f64) }
}

/// Up to `n` of `items`, evenly spaced, first and last included.
pub(crate) fn evenly<T: Copy>(items: Vec<T>, n: usize) -> Vec<T> {
    if items.len() <= n || n < 2 {
        return items;
    }
    (0..n).map(|k| items[(k * (items.len() - 1) + (n - 1) / 2) / (n - 1)]).collect()
}

/// The top of the y axis: the highest curve, or a few times the highest damped one.
fn top(curves: &[Curve]) -> f64 {
    let max = |c: &Curve| c.points.iter().map(|p| p.1).filter(|y| y.is_finite()).fold(0.0, f64::max);
    let all = curves.iter().map(max).fold(0.0, f64::max);
    let damped = curves.iter().filter(|c| !c.limit).map(max).fold(0.0, f64::max);
    let top = if damped > 0.0 { all.min(CLIP_OVER_DAMPED * damped) } else { all };
    if top > 0.0 { 1.05 * top } else { 1.0 }
}

/// The fixed points of the car all `rows` share (they differ only in c): name, f \[Hz\], gain.
fn fixed_points(t: &Table, rows: &[usize], comfort: bool) -> Vec<(Mark, f64, f64)> {
    let get = |name: &str, i: usize| t.num(name).map_or(f64::NAN, |v| v[i]);
    let i = rows[0];
    let Ok(car) = QuarterCar::new(get("m_s", i), get("m_n", i), get("k", i), 0.0, get("b", i), get("p", i)) else {
        return vec![];
    };
    let hz = |fp: crate::models::quarter_car::FixedPoint| (fp.omega / TAU, fp.gain);
    let mark = |letter, hat, left| Mark { letter, hat, left };
    let named = if comfort {
        let fp = car.comfort_fixed_points();
        let (o, a, b, c) =
            (mark("O", false, false), mark("A", false, true), mark("B", false, true), mark("C", false, false));
        vec![(o, hz(fp.o)), (a, hz(fp.a)), (b, hz(fp.b)), (c, hz(fp.c))]
    } else {
        let fp = car.road_holding_fixed_points();
        vec![(mark("O", false, false), hz(fp.o)), (mark("A", true, true), hz(fp.a)), (mark("B", true, true), hz(fp.b))]
    };
    named.into_iter().filter(|(_, (f, g))| f.is_finite() && g.is_finite()).map(|(n, (f, g))| (n, f, g)).collect()
}

impl Figure for FrfPlot {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let area = header(root, &self.title, &self.subtitle)?;
        let (x, y) = (AxisCoord::log(self.f.0, self.f.1), AxisCoord::linear(0.0, self.top));
        let corner = quiet_corner(
            self.curves.iter().flat_map(|c| c.points.iter()).map(|p| (x.fraction(p.0), y.fraction(p.1).min(1.0))),
        );
        let mut chart = ChartBuilder::on(&area)
            .margin(16)
            .margin_right(36)
            .x_label_area_size(64)
            .y_label_area_size(90)
            .build_cartesian_2d(x, y)?;
        chart
            .configure_mesh()
            .x_desc("frequency f [Hz]")
            .y_desc(self.y_desc)
            .label_style(text(TICK))
            .axis_desc_style(text(AXIS))
            .bold_line_style(RGBColor(205, 205, 205))
            .light_line_style(RGBColor(238, 238, 238))
            .y_max_light_lines(1)
            .draw()?;
        let points = self.curves.len() / self.members.max(1);
        for (i, curve) in self.curves.iter().enumerate() {
            let dashed = curve.limit || curve.member > 0;
            let style = curve_colour(i / self.members.max(1), points).stroke_width(if dashed { 2 } else { 3 });
            for run in clip(&curve.points, 0.0, self.top) {
                let run = thin(run, |p| chart.backend_coord(p), 3);
                if dashed {
                    chart.draw_series(DashedLineSeries::new(run, 10, 6, style))?;
                } else {
                    chart.draw_series(LineSeries::new(run, style))?;
                }
            }
            let entry = chart.draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?.label(curve.label.clone());
            if dashed {
                let dash = SAMPLE * 2 / 5;
                entry.legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (dash, 0)], style)
                        + PathElement::new(vec![(SAMPLE - dash, 0), (SAMPLE, 0)], style)
                });
            } else {
                entry.legend(sample_line(style));
            }
        }
        let fixed = self.fixed.iter().filter(|p| p.2 <= self.top).map(|&(mark, f, g)| {
            let hat = if mark.hat { "^" } else { "" };
            let x = if mark.left { -22 } else { 6 };
            EmptyElement::at((f.max(self.f.0), g))
                + Circle::new((0, 0), 6, BLACK.stroke_width(2))
                + Text::new(mark.letter, (x, -32), text(AXIS))
                + Text::new(hat, (x + 3, -42), text(AXIS))
        });
        chart.draw_series(fixed)?;
        legend(&mut chart.configure_series_labels(), corner).draw()?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::evenly;

    #[test]
    fn evenly_keeps_the_ends() {
        assert_eq!(evenly((0..41).collect(), 5), vec![0, 10, 20, 30, 40]);
        assert_eq!(evenly(vec![1, 2, 3], 5), vec![1, 2, 3]);
    }
}
