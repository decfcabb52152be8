//! Quadrature of the response variances σ² = ∫ |H(2πf)|² S_h(f) df (10.48) over a band.
//!
//! The integral is taken in u = ln f, ∫ g(f) f du, on `n` log-spaced nodes (numpy's
//! `geomspace` of the band) with composite Simpson weights (the 3/8 rule closes an even
//! count). The integrands are smooth in ln f, with resonance peaks a fraction 2ζ wide, so the
//! error falls as h⁴: at the default 512 points over 0.5–80 Hz it is below 1e-8 relative for
//! the cars of the chapter (README, "Accuracy"). For `band = "full"` the nodes span
//! [`FULL_BAND`] and the tails beyond are added as power laws with the integrand's own log
//! slope at the ends (exact for the asymptotic power laws of these rational gains).
//!
//! Everything that depends only on the frequencies (the nodes, Ω², the weights with the road
//! shape f^−w, |Wk|²) is computed once per study by [`FrequencyGrid`]; a point only scales by
//! its B u^(w−1).

use super::iso2631::wk_squared;
use std::f64::consts::TAU;

/// Node span used for a full band [Hz]: far beyond any ride mode, tails added analytically.
pub const FULL_BAND: (f64, f64) = (1e-3, 1e4);

/// Composite Simpson weights (in units of the step h) for `n ≥ 2` equally spaced nodes:
/// Simpson's 1/3 rule, with the 3/8 rule on the last three intervals when the number of
/// intervals is odd (the trapezoid when n = 2).
pub fn simpson_weights(n: usize) -> Vec<f64> {
    assert!(n >= 2, "Simpson needs at least two nodes");
    let mut w = vec![0.0; n];
    let intervals = n - 1;
    if intervals == 1 {
        w[0] = 0.5;
        w[1] = 0.5;
        return w;
    }
    let (simpson_end, tail) = if intervals.is_multiple_of(2) { (intervals, false) } else { (intervals - 3, true) };
    for i in (0..simpson_end).step_by(2) {
        w[i] += 1.0 / 3.0;
        w[i + 1] += 4.0 / 3.0;
        w[i + 2] += 1.0 / 3.0;
    }
    if tail {
        let s = simpson_end;
        for (k, c) in [3.0 / 8.0, 9.0 / 8.0, 9.0 / 8.0, 3.0 / 8.0].into_iter().enumerate() {
            w[s + k] += c;
        }
    }
    w
}

/// The frequency nodes and weights of one study, shared by all its points.
#[derive(Clone, Debug)]
pub struct FrequencyGrid {
    /// Node frequencies [Hz].
    pub f: Vec<f64>,
    /// Ω² = (2πf)² [rad²/s²].
    pub x: Vec<f64>,
    /// Quadrature weights for ∫ g(f) df: Simpson in ln f times h f [Hz].
    pub q: Vec<f64>,
    /// |Wk(f)|² at the nodes.
    pub wk2: Vec<f64>,
    /// Whether the grid stands for [0, ∞) (tails added).
    pub full: bool,
    /// ln-spacing h of the nodes.
    pub h: f64,
}

impl FrequencyGrid {
    /// `n` log-spaced nodes over `[f_lo, f_hi]` Hz, or over [`FULL_BAND`] when `full`.
    ///
    /// # Panics
    /// If the band is not 0 < f_lo < f_hi or n < 2.
    pub fn new(f_lo: f64, f_hi: f64, n: usize, full: bool) -> Self {
        let (f_lo, f_hi) = if full { FULL_BAND } else { (f_lo, f_hi) };
        assert!(f_lo > 0.0 && f_hi > f_lo && n >= 2, "invalid quadrature band");
        let (a, b) = (f_lo.ln(), f_hi.ln());
        let h = (b - a) / (n - 1) as f64;
        let f: Vec<f64> = (0..n)
            .map(|i| match i {
                0 => f_lo,
                _ if i == n - 1 => f_hi,
                _ => (a + h * i as f64).exp(),
            })
            .collect();
        let q = simpson_weights(n).iter().zip(&f).map(|(w, f)| w * h * f).collect();
        let x = f.iter().map(|f| (TAU * f).powi(2)).collect();
        let wk2 = f.iter().map(|&f| wk_squared(f)).collect();
        Self { f, x, q, wk2, full, h }
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.f.len()
    }

    /// Whether there are no nodes (never).
    pub fn is_empty(&self) -> bool {
        self.f.is_empty()
    }

    /// Weights for a road of waviness `w`: q_i f_i^−w Ω_i⁴. With them, σ² = B u^(w−1) Σ
    /// weight_i |H_i|²/Ω_i⁴, and the quarter car's squared gains all carry a factor p²Ω⁴.
    pub fn road_weights(&self, w: f64) -> Vec<f64> {
        self.q.iter().zip(&self.f).zip(&self.x).map(|((q, f), x)| q * f.powf(-w) * x * x).collect()
    }

    /// ∫ g(f) df of an integrand given by its value at node i, with the grid's weights,
    /// adding the power-law tails of a full band. `None` when a tail does not decay (the
    /// full-band integral diverges).
    pub fn integrate(&self, mut g: impl FnMut(usize) -> f64) -> Option<f64> {
        let [v] = self.integrate_many(|i| [g(i)]);
        v
    }

    /// [`integrate`](Self::integrate) of `N` integrands at once, for integrands that share
    /// their costly part (the complex gains at a node): each is summed in the same order with
    /// the same operations as alone, so the results are bit-identical.
    pub fn integrate_many<const N: usize>(&self, mut g: impl FnMut(usize) -> [f64; N]) -> [Option<f64>; N] {
        let n = self.len();
        let (mut body, mut ends) = ([0.0; N], [[0.0; 4]; N]);
        for i in 0..n {
            let v = g(i);
            for r in 0..N {
                body[r] += self.q[i] * v[r];
                match i {
                    0 | 1 => ends[r][i] = v[r],
                    _ if i + 2 == n => ends[r][2] = v[r],
                    _ if i + 1 == n => ends[r][3] = v[r],
                    _ => {}
                }
            }
        }
        std::array::from_fn(|r| if self.full { self.tails(ends[r]).map(|t| body[r] + t) } else { Some(body[r]) })
    }

    /// The two power-law tails of a full band from the integrand at the first two and the
    /// last two nodes (`[g0, g1, g_{n−2}, g_{n−1}]`).
    pub fn tails(&self, ends: [f64; 4]) -> Option<f64> {
        let n = self.len();
        Some(self.tail(ends[0], ends[1], self.f[0], true)? + self.tail(ends[3], ends[2], self.f[n - 1], false)?)
    }

    /// ∫ beyond an end of the nodes of an integrand that behaves as a power law there:
    /// with g f = C e^{∓αu} beyond the end, the tail is g_end f_end / α.
    fn tail(&self, g_end: f64, g_next: f64, f_end: f64, low: bool) -> Option<f64> {
        if g_end == 0.0 {
            return Some(0.0);
        }
        let ratio = (g_next / g_end).ln();
        // log slope of g·f toward the inside; for the low end ln(g1 f1) − ln(g0 f0) = α h
        let alpha = if low { ratio / self.h + 1.0 } else { ratio / self.h - 1.0 };
        (alpha > 0.05).then(|| g_end * f_end / alpha)
    }
}

/// A slow, independent reference for band integrals: ∫ g(f) df over [lo, hi] by 4-point
/// Gauss–Legendre on `panels` panels uniform in f (a different rule on different nodes from
/// [`FrequencyGrid`]'s), for the accuracy tests and `examples/quadrature_accuracy.rs`.
pub fn reference_integral(g: impl Fn(f64) -> f64, lo: f64, hi: f64, panels: usize) -> f64 {
    const NODES: [(f64, f64); 4] = [
        (-0.861_136_311_594_053, 0.347_854_845_137_454),
        (-0.339_981_043_584_856, 0.652_145_154_862_546),
        (0.339_981_043_584_856, 0.652_145_154_862_546),
        (0.861_136_311_594_053, 0.347_854_845_137_454),
    ];
    let h = (hi - lo) / panels as f64;
    (0..panels)
        .map(|j| {
            let mid = lo + h * (j as f64 + 0.5);
            NODES.iter().map(|&(t, w)| 0.5 * h * w * g(mid + 0.5 * h * t)).sum::<f64>()
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Simpson integrates cubics exactly, for odd and even node counts.
    #[test]
    fn simpson_is_exact_on_cubics() {
        for n in [2usize, 3, 4, 5, 8, 9, 64, 65] {
            let w = simpson_weights(n);
            let h = 1.0 / (n - 1) as f64;
            let integral: f64 =
                w.iter().enumerate().map(|(i, w)| w * h * (i as f64 * h).powi(if n == 2 { 1 } else { 3 })).sum();
            let exact = if n == 2 { 0.5 } else { 0.25 };
            assert_relative_eq!(integral, exact, max_relative = 1e-13);
        }
    }

    /// A resonance-like integrand against its exact integral:
    /// ∫₀^∞ 1/((1 − f²)² + (2ζf)²) df = π/(4ζ).
    #[test]
    fn full_band_with_tails() {
        let zeta = 0.3;
        let grid = FrequencyGrid::new(0.0, 0.0, 1024, true);
        let g = |i: usize| 1.0 / ((1.0 - grid.f[i].powi(2)).powi(2) + (2.0 * zeta * grid.f[i]).powi(2));
        assert_relative_eq!(grid.integrate(g).unwrap(), std::f64::consts::PI / (4.0 * zeta), max_relative = 1e-8);
    }

    /// A non-decaying tail is reported, not summed.
    #[test]
    fn divergent_tail_is_none() {
        let grid = FrequencyGrid::new(0.0, 0.0, 256, true);
        assert!(grid.integrate(|i| 1.0 / grid.f[i]).is_none());
    }
}
