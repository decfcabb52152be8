//! One coordinate type for every axis of the plots: linear, logarithmic (frequency, a
//! `logspace` sweep) or categorical (the ISO road class, an irregular list), with tick values
//! chosen for people (1-2-5 per decade on log axes) and labelled by [`super::label::tick`].

use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use std::ops::Range;

/// How values map to the axis.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Scale {
    /// Evenly spaced values.
    Linear,
    /// Evenly spaced logarithms (values > 0).
    Log,
    /// Labels at 0, 1, 2, … (the axis spans −0.5 to n − 0.5).
    Categories(Vec<String>),
}

/// An axis from `lo` to `hi` on a [`Scale`].
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct AxisCoord {
    scale: Scale,
    lo: f64,
    hi: f64,
}

impl AxisCoord {
    /// A linear axis over [lo, hi].
    pub fn linear(lo: f64, hi: f64) -> Self {
        Self { scale: Scale::Linear, lo, hi }
    }

    /// A logarithmic axis over [lo, hi], 0 < lo < hi.
    pub fn log(lo: f64, hi: f64) -> Self {
        Self { scale: Scale::Log, lo, hi }
    }

    /// A categorical axis: label i sits at value i.
    pub fn categories(labels: Vec<String>) -> Self {
        let hi = labels.len() as f64 - 0.5;
        Self { scale: Scale::Categories(labels), lo: -0.5, hi }
    }

    /// Where v falls, 0 at `lo` and 1 at `hi`.
    pub fn fraction(&self, v: f64) -> f64 {
        match self.scale {
            Scale::Log => (v / self.lo).ln() / (self.hi / self.lo).ln(),
            _ => (v - self.lo) / (self.hi - self.lo),
        }
    }
}

/// Tick values 1, 2, 5 (or 1 … 9, or only 1) times powers of ten within [lo, hi]: the
/// densest set with at most `max` values, none two closer than half an even spacing of
/// `max` (8, 9 and 10 × 10⁴ pile up on an axis of one decade).
pub(crate) fn log_ticks(lo: f64, hi: f64, max: usize) -> Vec<f64> {
    let sets: [&[f64]; 4] = [&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0], &[1.0, 2.0, 5.0], &[1.0, 3.0], &[1.0]];
    let (first, last) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let within = |set: &[f64]| -> Vec<f64> {
        (first..=last)
            .flat_map(|e| set.iter().map(move |m| m * 10f64.powi(e)))
            .filter(|v| *v >= lo * (1.0 - 1e-9) && *v <= hi * (1.0 + 1e-9))
            .collect()
    };
    let span = (hi / lo).ln();
    let spread = |t: &[f64]| t.windows(2).all(|w| (w[1] / w[0]).ln() >= 0.5 * span / max as f64);
    for set in sets {
        let ticks = within(set);
        if ticks.len() <= max && spread(&ticks) {
            return ticks;
        }
    }
    within(&[1.0]).into_iter().step_by(2).collect()
}

impl Ranged for AxisCoord {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        // Far-off values (a clipped curve's end, an infinite node) stay representable.
        let t = self.fraction(*value).clamp(-4.0, 5.0);
        let t = if t.is_nan() { 0.0 } else { t };
        limit.0 + (f64::from(limit.1 - limit.0) * t).round() as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        let max = hint.max_num_points();
        match &self.scale {
            Scale::Linear => RangedCoordf64::from(self.lo..self.hi).key_points(hint),
            Scale::Log => log_ticks(self.lo, self.hi, max.max(1)),
            Scale::Categories(labels) => {
                let stride = labels.len().div_ceil(max.max(1)).max(1);
                (0..labels.len()).step_by(stride).map(|i| i as f64).collect()
            }
        }
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

impl ValueFormatter<f64> for AxisCoord {
    fn format_ext(&self, value: &f64) -> String {
        match &self.scale {
            Scale::Categories(labels) => {
                let i = value.round();
                if i >= 0.0 && (i as usize) < labels.len() { labels[i as usize].clone() } else { String::new() }
            }
            _ if self.lo.abs().max(self.hi.abs()) >= 1e6 => super::label::tick_sci(*value),
            // as many decimals as the finest ticks the axis can have need, so that two
            // ticks never read alike (0.2349, 0.23495, 0.235)
            Scale::Linear => super::label::tick_to(*value, (self.hi - self.lo) / 12.0),
            _ => super::label::tick(*value),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_ticks_are_one_two_five_per_decade_when_they_fit() {
        assert_eq!(log_ticks(0.1, 100.0, 4), vec![0.1, 1.0, 10.0, 100.0]);
        let t = log_ticks(500.0, 30000.0, 8);
        assert_eq!(t.len(), 6, "{t:?}");
        assert!((t[0] - 500.0).abs() < 1e-9 && (t[5] - 20000.0).abs() < 1e-6, "{t:?}");
    }

    /// The labels of an axis with at most `max` ticks.
    fn labels(axis: &AxisCoord, max: usize) -> Vec<String> {
        axis.key_points(max).iter().map(|v| axis.format_ext(v)).collect()
    }

    /// Tick labels are distinct on a narrow linear axis (an active bound: 0.235 four times)
    /// and spread on a log axis of one decade (100000 90000 80000 … piled up).
    #[test]
    fn tick_labels_are_distinct_and_spread() {
        for (lo, hi) in [(0.23490, 0.23512), (0.26488, 0.26511), (0.0115, 0.0151), (0.999999, 1.000001), (-3.0, 3.0)] {
            for max in [3, 5, 8, 10] {
                let l = labels(&AxisCoord::linear(lo, hi), max);
                let unique: std::collections::HashSet<&String> = l.iter().collect();
                assert!(l.len() >= 2 && unique.len() == l.len(), "[{lo}, {hi}] at most {max}: {l:?}");
            }
        }
        for (lo, hi) in [(10000.0, 100000.0), (9000.0, 110000.0), (0.03, 0.2), (1.0, 1000.0)] {
            for max in [4, 6, 10] {
                let axis = AxisCoord::log(lo, hi);
                let ticks = axis.key_points(max);
                let l = labels(&axis, max);
                let unique: std::collections::HashSet<&String> = l.iter().collect();
                assert!(l.len() >= 2 && unique.len() == l.len(), "log [{lo}, {hi}]: {l:?}");
                // no two closer than half an even spacing of `max` ticks
                for w in ticks.windows(2) {
                    let gap = axis.fraction(w[1]) - axis.fraction(w[0]);
                    assert!(gap >= 0.5 / max as f64, "log [{lo}, {hi}] at most {max}: {l:?}");
                }
            }
        }
    }

    #[test]
    fn maps_ends_and_categories() {
        let a = AxisCoord::log(1.0, 100.0);
        assert_eq!(a.map(&10.0, (0, 200)), 100);
        let c = AxisCoord::categories(vec!["A".into(), "B".into()]);
        assert_eq!(c.map(&0.0, (0, 100)), 25);
        assert_eq!(c.format_ext(&1.0), "B");
        assert_eq!(AxisCoord::linear(0.0, 1.0).map(&f64::INFINITY, (0, 100)), 500);
    }
}
