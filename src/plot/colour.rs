//! The colour scale of the heatmaps: viridis (perceptually uniform, readable in grey and by
//! most colour-blind readers), and the colour bar that names the column and its unit.

use super::axis::AxisCoord;
use super::figure::{AXIS, DrawResult, TICK, text};
use plotters::coord::Shift;
use plotters::prelude::*;

/// Viridis at nine evenly spaced stops (matplotlib's table).
const VIRIDIS: [(u8, u8, u8); 9] = [
    (68, 1, 84),
    (71, 44, 122),
    (59, 81, 139),
    (44, 113, 142),
    (33, 144, 141),
    (39, 173, 129),
    (92, 200, 99),
    (170, 220, 50),
    (253, 231, 37),
];

/// The colour of cells whose value is missing (a failed point, an undefined node).
pub(crate) const MISSING: RGBColor = RGBColor(215, 215, 215);

/// Viridis at t ∈ [0, 1] (clamped), interpolated linearly between stops.
pub(crate) fn viridis(t: f64) -> RGBColor {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) } * (VIRIDIS.len() - 1) as f64;
    let i = (t.floor() as usize).min(VIRIDIS.len() - 2);
    let s = t - i as f64;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    let mix = |x: u8, y: u8| (f64::from(x) + s * (f64::from(y) - f64::from(x))).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// A colour scale over [lo, hi], linear or logarithmic; values outside take the end colours.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ColourScale {
    /// Value of the first colour.
    pub lo: f64,
    /// Value of the last colour.
    pub hi: f64,
    /// Colours evenly spaced in log (0 < lo < hi).
    pub log: bool,
}

/// Positive values spanning more than this ratio get a logarithmic scale.
pub(crate) const LOG_ABOVE: f64 = 10.0;

impl ColourScale {
    /// The scale of values in [lo, hi]: logarithmic when they are positive and span more
    /// than [`LOG_ABOVE`].
    pub fn new(lo: f64, hi: f64) -> Self {
        Self { lo, hi, log: lo > 0.0 && hi / lo > LOG_ABOVE }
    }

    fn axis(&self) -> AxisCoord {
        if self.log { AxisCoord::log(self.lo, self.hi) } else { AxisCoord::linear(self.lo, self.hi) }
    }

    /// The colour of a value: grey when missing (NaN), an end colour beyond the range (a
    /// node at infinity takes the colour of the farthest nodes).
    pub fn colour(&self, v: f64) -> RGBColor {
        if v.is_nan() { MISSING } else { viridis(self.axis().fraction(v)) }
    }

    /// Draws the bar in `area`, its ticks and `desc` on the right, aligned with a chart that
    /// has the same top margin and bottom label area.
    pub fn draw_bar<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        desc: &str,
        margin: u32,
        bottom: u32,
    ) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let mut bar = ChartBuilder::on(area)
            .margin(margin)
            .margin_left(4)
            .x_label_area_size(bottom)
            .right_y_label_area_size(110)
            .build_cartesian_2d(0.0..1.0, self.axis())?;
        bar.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc(desc)
            .label_style(text(TICK))
            .axis_desc_style(text(AXIS))
            .draw()?;
        let n = 200;
        let at = |k: u32| {
            let t = f64::from(k) / f64::from(n);
            if self.log { self.lo * (self.hi / self.lo).powf(t) } else { self.lo + t * (self.hi - self.lo) }
        };
        bar.draw_series((0..n).map(|k| {
            let (v0, v1) = (at(k), at(k + 1));
            Rectangle::new([(0.0, v0), (1.0, v1)], viridis((f64::from(k) + 0.5) / f64::from(n)).filled())
        }))?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viridis_ends_and_clamps() {
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
        assert_eq!(viridis(7.0), viridis(1.0));
        let s = ColourScale::new(0.0, 2.0);
        assert!(!s.log);
        assert_eq!(s.colour(1.0), RGBColor(33, 144, 141));
        assert_eq!(s.colour(f64::NAN), MISSING);
        assert_eq!(s.colour(f64::INFINITY), viridis(1.0));
        let s = ColourScale::new(0.1, 10.0);
        assert!(s.log);
        assert_eq!(s.colour(1.0), RGBColor(33, 144, 141));
    }
}
