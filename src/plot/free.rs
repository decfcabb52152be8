//! Free oscillations of the pitch plane (Figs. 10.16 and 10.22), recomputed from each point's
//! resolved inputs: the bounce z_s(t) and pitch θ(t) of each mode alone, and the node d_j(t)
//! of each mode (10.110), fixed with proportional damping and sweeping through ±∞ without.
//!
//! Initial condition: the body lifted by [`LIFT`] at the front axle with the rear axle at
//! rest and no velocity (z_s(0) = a2/l · h, θ(0) = h/l), as after the front wheels met a
//! step: it excites both modes by similar amounts, the way a road does.

use super::axis::AxisCoord;
use super::figure::{
    AXIS, DrawResult, Figure, NOTE, SAMPLE, TICK, clip, colour, header, legend, sample_line, save, text,
};
use super::{PlotError, Plots, label};
use crate::models::TwoAxle;
use crate::models::pitch_plane::{FreeOscillation, InitialConditions, PitchPlane};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::f64::consts::TAU;
use std::path::PathBuf;

/// Lift h of the body over the front axle at t = 0 \[m\].
pub(crate) const LIFT: f64 = 0.05;
/// Length of the histories \[s\].
const DURATION: f64 = 3.0;
/// Samples of z_s(t) and θ(t) (fewer, longer segments draw smoother lines).
const SAMPLES: usize = 601;
/// Samples of the nodes d_j(t), which pass through infinity twice a period.
const NODE_SAMPLES: usize = 3001;
/// The node axis spans ±this \[m\].
const NODE_CLIP: f64 = 6.0;
/// At most this many points get an image.
const MAX_POINTS: usize = 4;

const INPUTS: [&str; 10] = ["m_s", "J_y", "a1", "a2", "k1", "k2", "c1", "c2", "k3", "c3"];

struct Mode {
    title: String,
    z: Vec<(f64, f64)>,
    theta: Vec<(f64, f64)>,
    node: Vec<Vec<(f64, f64)>>,
}

struct FreePlot {
    title: String,
    subtitle: String,
    modes: [Mode; 2],
    a1: f64,
    a2: f64,
}

/// Draws `free_oscillation`: one image per point.
pub(crate) fn draw(p: &Plots) -> Result<Vec<PathBuf>, PlotError> {
    let t = p.results(&[&["status"][..], &INPUTS].concat())?;
    let get = |name: &str, i: usize| t.num(name).map_or(0.0, |v| v[i]);
    let mut written = Vec::new();
    for (i, point) in t.points().into_iter().enumerate().filter(|&(i, _)| t.ok(i)).take(MAX_POINTS) {
        let v = INPUTS.map(|n| get(n, i));
        let car = PitchPlane::new(v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7])
            .and_then(|c| c.with_interconnection(v[8], v[9]))
            .map_err(|e| p.unsuitable("free_oscillation", format!("point {point}: {e}")))?;
        let fig =
            figure(p, &car, point).map_err(|e| p.unsuitable("free_oscillation", format!("point {point}: {e}")))?;
        written.extend(save(&fig, &p.plots_dir()?, &format!("free_oscillation-{point}"))?);
    }
    if written.is_empty() {
        return Err(p.unsuitable("free_oscillation", "no point evaluated cleanly (status \"ok\")".into()));
    }
    Ok(written)
}

fn figure(p: &Plots, car: &PitchPlane, point: u64) -> Result<FreePlot, crate::models::ModelError> {
    let mut ws = PitchPlane::eigen_workspace();
    let l = car.l();
    let ic = InitialConditions { z_s: car.a2 / l * LIFT, theta: LIFT / l, ..InitialConditions::default() };
    let osc = car.free_oscillation(&mut ws, ic)?;
    let damped = car.damped_modes(&mut ws)?;
    let bounce = car.undamped_modes().bounce_mode;
    let grid = |n: usize| (0..n).map(move |k| DURATION * k as f64 / (n - 1) as f64);
    let times: Vec<f64> = grid(SAMPLES).collect();
    // At t = 0 a mode of a proportionally damped car is at rest: its node is 0/0.
    let node_times: Vec<f64> = grid(NODE_SAMPLES).skip(1).collect();
    let modes = [0, 1].map(|j| {
        let m = damped[j].mode;
        let kind = match bounce {
            Some(b) if usize::from(b) == j + 1 => "bounce, ",
            Some(_) => "pitch, ",
            None => "",
        };
        let states: Vec<_> = times.iter().map(|&t| osc.mode_state(j, t)).collect();
        Mode {
            title: format!(
                "mode {} alone ({kind}f_d = {} Hz, ζ = {})",
                j + 1,
                label::value(m.omega_d / TAU),
                label::value(m.zeta)
            ),
            z: times.iter().zip(&states).map(|(&t, s)| (t, s.z_s)).collect(),
            theta: times.iter().zip(&states).map(|(&t, s)| (t, s.theta)).collect(),
            node: node_runs(&osc, j, &node_times),
        }
    });
    let kind = if car.proportional() {
        "proportional damping (fixed nodes)"
    } else {
        "non-proportional damping (moving nodes)"
    };
    Ok(FreePlot {
        title: format!("{} point {point}: free oscillation, {kind}", p.study.name),
        subtitle: format!(
            "c1 = {} N s/m, c2 = {} N s/m; from rest with the body lifted {} m at the front axle. {}",
            label::value(car.c1),
            label::value(car.c2),
            label::value(LIFT),
            p.study.description
        ),
        modes,
        a1: car.a1,
        a2: car.a2,
    })
}

/// d_j(t) in pieces, cut where it passes through infinity: θ̇_j changes sign and d_j with
/// it (with proportional damping ż_j changes sign at the same instant and d_j stays put).
fn node_runs(osc: &FreeOscillation, j: usize, times: &[f64]) -> Vec<Vec<(f64, f64)>> {
    let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    let mut last: Option<(f64, f64)> = None;
    for &t in times {
        let (theta_dot, d) = (osc.mode_state(j, t).theta_dot, osc.node(j, t));
        if let Some((last_theta_dot, last_d)) = last
            && theta_dot.signum() != last_theta_dot.signum()
            && d.signum() != last_d.signum()
        {
            runs.push(Vec::new());
        }
        last = Some((theta_dot, d));
        runs.last_mut().expect("one run at least").push((t, d));
    }
    runs.iter().flat_map(|r| clip(r, -NODE_CLIP, NODE_CLIP)).collect()
}

fn extent(curves: &[&[(f64, f64)]]) -> f64 {
    let m = curves.iter().flat_map(|c| c.iter()).map(|p| p.1.abs()).filter(|v| v.is_finite()).fold(0.0, f64::max);
    if m > 0.0 { 1.1 * m } else { 1.0 }
}

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<AxisCoord, AxisCoord>>;

/// A panel over the time axis with ±`y` on the left, room for a right axis, and the x labels
/// (with `x_desc`) only on the bottom panel. The mesh is drawn by [`mesh`], after any
/// secondary axis is set, so that the right axis is not a copy of the left one.
fn panel<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: &str,
    y: f64,
    bottom: bool,
) -> Result<Chart<'a, DB>, Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    Ok(ChartBuilder::on(area)
        .caption(caption, text(NOTE))
        .margin(6)
        .margin_left(16)
        .x_label_area_size(if bottom { 56 } else { 30 })
        .y_label_area_size(100)
        .right_y_label_area_size(100)
        .build_cartesian_2d(AxisCoord::linear(0.0, DURATION), AxisCoord::linear(-y, y))?)
}

fn mesh<DB: DrawingBackend>(chart: &mut Chart<'_, DB>, y_desc: &str, x_desc: &str) -> DrawResult
where
    DB::ErrorType: 'static,
{
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .y_labels(5)
        .label_style(text(TICK))
        .axis_desc_style(text(AXIS))
        .bold_line_style(RGBColor(215, 215, 215))
        .light_line_style(RGBColor(244, 244, 244))
        .draw()?;
    Ok(())
}

impl Figure for FreePlot {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let area = header(root, &self.title, &self.subtitle)?;
        let rows = area.split_evenly((3, 1));
        let z_max = extent(&[&self.modes[0].z, &self.modes[1].z]);
        let theta_max = extent(&[&self.modes[0].theta, &self.modes[1].theta]);
        let (zc, tc) = (colour(0), colour(3));
        for (j, mode) in self.modes.iter().enumerate() {
            let secondary = (AxisCoord::linear(0.0, DURATION), AxisCoord::linear(-theta_max, theta_max));
            let mut chart = panel(&rows[j], &mode.title, z_max, false)?.set_secondary_coord(secondary.0, secondary.1);
            mesh(&mut chart, "z_s [m]", "")?;
            chart
                .configure_secondary_axes()
                .y_desc("θ [rad]")
                .y_labels(5)
                .label_style(text(TICK))
                .axis_desc_style(text(AXIS))
                .draw()?;
            let z = LineSeries::new(mode.z.iter().copied(), zc.stroke_width(3));
            chart.draw_series(z)?.label("z_s(t), bounce of G_s").legend(sample_line(zc.stroke_width(3)));
            let theta = DashedLineSeries::new(mode.theta.iter().copied(), 12, 6, tc.stroke_width(3));
            let dashed = move |(x, y): (i32, i32)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (12, 0)], tc.stroke_width(3))
                    + PathElement::new(vec![(18, 0), (SAMPLE, 0)], tc.stroke_width(3))
            };
            chart.draw_secondary_series(theta)?.label("θ(t), pitch (right axis)").legend(dashed);
            legend(&mut chart.configure_series_labels(), SeriesLabelPosition::UpperRight).draw()?;
        }
        let mut chart = panel(&rows[2], "nodes of the two modes (10.110), positive rearward", NODE_CLIP, true)?
            .set_secondary_coord(0.0..1.0, 0.0..1.0);
        mesh(&mut chart, "node d_j [m]", "time t [s]")?;
        let grey = RGBColor(110, 110, 110);
        let beside = text(NOTE).color(&grey).pos(Pos::new(HPos::Left, VPos::Center));
        for (y, name) in [(-self.a1, "front axle"), (self.a2, "rear axle")] {
            chart.draw_series(DashedLineSeries::new(vec![(0.0, y), (DURATION, y)], 8, 6, grey.stroke_width(2)))?;
            // In the free right margin, beside the line's end.
            let (px, py) = chart.backend_coord(&(DURATION, y));
            root.draw_text(name, &beside, (px + 8, py))?;
        }
        for (j, mode) in self.modes.iter().enumerate() {
            let c = colour(if j == 0 { 2 } else { 4 });
            for run in &mode.node {
                chart.draw_series(LineSeries::new(run.iter().copied(), c.stroke_width(3)))?;
            }
            let label = format!("d_{}(t), node of mode {}", j + 1, j + 1);
            chart
                .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
                .label(label)
                .legend(sample_line(c.stroke_width(3)));
        }
        legend(&mut chart.configure_series_labels(), SeriesLabelPosition::UpperRight).draw()?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The car of section 10.7.2 (m_s = 1000 kg, J_y = 1620 kg m², a1 = 1.2 m, a2 = 1.5 m,
    /// k1 = 31.5 kN/m, k2 = 28 kN/m, β = 0.0936 s), whose bounce node is 3.336 m behind G_s.
    fn car() -> PitchPlane {
        PitchPlane::new(1000.0, 1620.0, 1.2, 1.5, 31500.0, 28000.0, 0.0, 0.0)
            .and_then(|c| c.with_proportional_damping(0.0936))
            .unwrap()
    }

    fn runs(car: &PitchPlane) -> Vec<Vec<(f64, f64)>> {
        let mut ws = PitchPlane::eigen_workspace();
        let ic = InitialConditions { z_s: 0.03, theta: 0.02, ..InitialConditions::default() };
        let osc = car.free_oscillation(&mut ws, ic).unwrap();
        let times: Vec<f64> = (1..1000).map(|k| 0.003 * f64::from(k)).collect();
        node_runs(&osc, 0, &times)
    }

    #[test]
    fn nodes_stay_put_with_proportional_damping() {
        let runs = runs(&car());
        assert_eq!(runs.len(), 1, "one unbroken line");
        assert!(runs[0].iter().all(|p| (p.1 - 3.336).abs() < 1e-3), "{:?}", &runs[0][..3]);
    }

    /// Fig. 10.22: c1 − 10 %, c2 + 10 %; the node passes through infinity twice a period
    /// (about 1.15 Hz, so some six times in 3 s).
    #[test]
    fn nodes_pass_through_infinity_without() {
        let c = car();
        let runs = runs(&c.with_damping(0.9 * c.c1, 1.1 * c.c2, 0.0).unwrap());
        assert!(runs.len() >= 5, "{} pieces", runs.len());
        assert!(runs.iter().flatten().all(|p| p.1.abs() <= NODE_CLIP));
    }
}
