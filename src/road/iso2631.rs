//! ISO 2631-1 whole-body vertical weighting Wk and the Annex C comfort labels.
//!
//! Wk(s) = H_h H_l H_t H_s with (errata, "ISO 2631-1 Wk"): band-limiting high-pass
//! f1 = 0.4 Hz and low-pass f2 = 100 Hz (Q1 = Q2 = 1/√2), the acceleration–velocity transition
//! f3 = f4 = 12.5 Hz with Q4 = 0.63, and the upward step f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz,
//! Q6 = 0.91, gain K = 1. It is realised as a cascade of four second-order sections
//! ([`SECTIONS`]): an expanded transfer function of order 8 is badly conditioned.

use crate::numeric::state_space::{MAX_STATES, Section, StateSpace};
use nalgebra::Complex;
use std::f64::consts::{FRAC_1_SQRT_2, TAU};

/// ISO 2631-1 Annex C comfort labels, by increasing weighted RMS acceleration.
pub const COMFORT_LABELS: &[&str] = &[
    "not uncomfortable",
    "a little uncomfortable",
    "fairly uncomfortable",
    "uncomfortable",
    "very uncomfortable",
    "extremely uncomfortable",
];

const fn w(f: f64) -> f64 {
    TAU * f
}

/// The four sections of Wk: high-pass, low-pass, a–v transition, upward step.
pub const SECTIONS: [Section; 4] = [
    Section { b: [0.0, 0.0, 1.0], a: [w(0.4) * w(0.4), w(0.4) / FRAC_1_SQRT_2] },
    Section { b: [w(100.0) * w(100.0), 0.0, 0.0], a: [w(100.0) * w(100.0), w(100.0) / FRAC_1_SQRT_2] },
    Section { b: [w(12.5) * w(12.5), w(12.5) * w(12.5) / w(12.5), 0.0], a: [w(12.5) * w(12.5), w(12.5) / 0.63] },
    Section { b: [w(2.37) * w(2.37), w(2.37) / 0.91, 1.0], a: [w(3.35) * w(3.35), w(3.35) / 0.91] },
];

/// Wk at frequency f \[Hz\] (complex, K = 1).
pub fn wk(f: f64) -> Complex<f64> {
    let s = Complex::new(0.0, TAU * f);
    SECTIONS.iter().map(|sec| sec.eval(s)).product()
}

/// |Wk(f)|².
pub fn wk_squared(f: f64) -> f64 {
    wk(f).norm_sqr()
}

/// Appends the Wk cascade to `sys`, driven by the output row `input`, for a system in the
/// scaled time τ = ω₀t (ω₀ = 1 for none); returns the weighted signal's output row.
pub fn append_wk(sys: &mut StateSpace, input: &[f64; MAX_STATES], w0: f64) -> [f64; MAX_STATES] {
    sys.append_sections(&SECTIONS, input, w0)
}

/// ISO 2631-1 Annex C comfort label of a weighted RMS acceleration a_w [m/s²], as an index
/// into [`COMFORT_LABELS`]. The standard's bands overlap (0.315–0.63,
/// 0.5–1.0, 0.8–1.6, 1.25–2.5, > 2); a value is labelled by the lowest band that contains it.
pub fn comfort_label(a_w: f64) -> usize {
    const UPPER: [f64; 5] = [0.315, 0.63, 1.0, 1.6, 2.5];
    UPPER.iter().position(|&u| a_w < u).unwrap_or(UPPER.len())
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Errata, ISO 2631-1 Wk table: |Wk| at 0.5 … 63 Hz to the table's three digits.
    #[test]
    fn wk_table() {
        let table = [
            (0.5, 0.418),
            (1.0, 0.482),
            (2.0, 0.531),
            (4.0, 0.967),
            (6.3, 1.054),
            (10.0, 0.988),
            (16.0, 0.769),
            (31.5, 0.405),
            (63.0, 0.186),
        ];
        for (f, value) in table {
            assert!((wk(f).norm() - value).abs() < 5e-4, "|Wk({f})| = {} vs {value}", wk(f).norm());
        }
        assert_relative_eq!(wk_squared(4.0), wk(4.0).norm().powi(2), max_relative = 1e-14);
    }

    /// Annex C: < 0.315 not uncomfortable … > 2 extremely uncomfortable, lowest band first.
    #[test]
    fn comfort_labels() {
        let labels = COMFORT_LABELS;
        let cases =
            [(0.1, 0), (0.4, 1), (0.6, 1), (0.7, 2), (0.9, 2), (1.2, 3), (1.5, 3), (2.0, 4), (2.4, 4), (3.0, 5)];
        for (a_w, want) in cases {
            assert_eq!(comfort_label(a_w), want, "{a_w} m/s² should be {}", labels[want]);
        }
    }
}
