//! The fixed-grid quadrature of `method = "quadrature"`: σ² = ∫ |H(2πf)|² S_h(f) df (10.48)
//! over a band on `n` log-spaced nodes (numpy's `geomspace` of the band, n rounded up to an
//! odd count), Simpson's rule in u = ln f, ∫ g(f) f du. The same sum on every other node is
//! the coarse rule of the error estimate (Richardson's idea: their difference is about the
//! coarse rule's error, an upper estimate of the fine one's); the certified service adds the
//! grid's resolution of the sharpest mode, which a difference of two rules that both miss a
//! peak cannot see. For `band = "full"` the nodes span [`FULL_BAND`] and the tails beyond
//! are added as power laws with the integrand's own log slope at the ends.
//!
//! Everything that depends only on the frequencies (the nodes, Ω², the weights with the road
//! shape f^−w, |Wk|²) is computed once per study by [`FrequencyGrid`]; a point only scales by
//! its B u^(w−1). [`reference_integral`] is an independent slow rule for the tests.

use super::iso2631::wk_squared;
use std::f64::consts::TAU;

/// Node span used for a full band \[Hz\]: far beyond any ride mode, tails added analytically.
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
    /// Node frequencies \[Hz\].
    pub f: Vec<f64>,
    /// Ω² = (2πf)² [rad²/s²].
    pub x: Vec<f64>,
    /// Quadrature weights for ∫ g(f) df: Simpson in ln f times h f \[Hz\].
    pub q: Vec<f64>,
    /// The coarse rule's weights on the same nodes (zero on the odd ones).
    pub q_coarse: Vec<f64>,
    /// |Wk(f)|² at the nodes.
    pub wk2: Vec<f64>,
    /// Ω² and |Wk|² on the even nodes, for kernels that sum the coarse rule on its own.
    pub x_coarse: Vec<f64>,
    /// |Wk|² on the even nodes.
    pub wk2_coarse: Vec<f64>,
    /// Whether the grid stands for [0, ∞) (tails added).
    pub full: bool,
    /// ln-spacing h of the nodes.
    pub h: f64,
}

impl FrequencyGrid {
    /// `n` (rounded up to odd) log-spaced nodes over `[f_lo, f_hi]` Hz, or over
    /// [`FULL_BAND`] when `full`.
    ///
    /// # Panics
    /// If the band is not 0 < f_lo < f_hi or n < 2.
    pub fn new(f_lo: f64, f_hi: f64, n: usize, full: bool) -> Self {
        let (f_lo, f_hi) = if full { FULL_BAND } else { (f_lo, f_hi) };
        assert!(f_lo > 0.0 && f_hi > f_lo && n >= 2, "invalid quadrature band");
        let n = n | 1;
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
        let mut q_coarse = vec![0.0; n];
        for (j, w) in simpson_weights(n.div_ceil(2)).iter().enumerate() {
            q_coarse[2 * j] = w * 2.0 * h * f[2 * j];
        }
        let x: Vec<f64> = f.iter().map(|f| (TAU * f).powi(2)).collect();
        let wk2: Vec<f64> = f.iter().map(|&f| wk_squared(f)).collect();
        let x_coarse = x.iter().step_by(2).copied().collect();
        let wk2_coarse = wk2.iter().step_by(2).copied().collect();
        Self { f, x, q, q_coarse, wk2, x_coarse, wk2_coarse, full, h }
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.f.len()
    }

    /// Whether there are no nodes (never).
    pub fn is_empty(&self) -> bool {
        self.f.is_empty()
    }

    /// Weights for a road of waviness `w`: q_i f_i^−w Ω_i⁴ on every node, and the coarse
    /// rule's on the even nodes. With them, σ² = B u^(w−1) Σ weight_i |H_i|²/Ω_i⁴, and the
    /// quarter car's squared gains all carry a factor p²Ω⁴.
    pub fn road_weights(&self, w: f64) -> (Vec<f64>, Vec<f64>) {
        let weight = |q: f64, f: f64, x: f64| q * f.powf(-w) * x * x;
        let fine = (0..self.len()).map(|i| weight(self.q[i], self.f[i], self.x[i])).collect();
        let coarse = (0..self.len()).step_by(2).map(|i| weight(self.q_coarse[i], self.f[i], self.x[i])).collect();
        (fine, coarse)
    }

    /// ∫ g(f) df of an integrand given by its value at node i, with the grid's weights,
    /// adding the power-law tails of a full band. `None` when a tail does not decay (the
    /// full-band integral diverges).
    pub fn integrate(&self, mut g: impl FnMut(usize) -> f64) -> Option<f64> {
        let ([v], _) = self.integrate_pair(|i| [g(i)]);
        v.is_finite().then_some(v)
    }

    /// The fine and the coarse rule's integrals of `N` integrands at once (for integrands
    /// that share their costly part, the complex gains at a node), tails included for a full
    /// band (+∞ where a tail does not decay). Each is summed in the same order with the same
    /// operations as alone, so the results are bit-identical.
    pub fn integrate_pair<const N: usize>(&self, mut g: impl FnMut(usize) -> [f64; N]) -> ([f64; N], [f64; N]) {
        let n = self.len();
        let (mut fine, mut coarse, mut ends) = ([0.0; N], [0.0; N], [[0.0; 6]; N]);
        for i in 0..n {
            let v = g(i);
            for r in 0..N {
                fine[r] += self.q[i] * v[r];
                coarse[r] += self.q_coarse[i] * v[r];
                let slot = match i {
                    0..=2 => Some(i),
                    _ if i + 3 == n => Some(3),
                    _ if i + 2 == n => Some(4),
                    _ if i + 1 == n => Some(5),
                    _ => None,
                };
                if let Some(k) = slot {
                    ends[r][k] = v[r];
                }
            }
        }
        if self.full {
            for r in 0..N {
                let e = ends[r];
                let (f0, f1, f2) = (self.f[0], self.f[1], self.f[2]);
                let (fa, fb, fc) = (self.f[n - 1], self.f[n - 2], self.f[n - 3]);
                let tails_fine = tail(e[0], e[1], f0, f1, true).zip(tail(e[5], e[4], fa, fb, false));
                let tails_coarse = tail(e[0], e[2], f0, f2, true).zip(tail(e[5], e[3], fa, fc, false));
                fine[r] += tails_fine.map_or(f64::INFINITY, |(a, b)| a + b);
                coarse[r] += tails_coarse.map_or(f64::INFINITY, |(a, b)| a + b);
            }
        }
        (fine, coarse)
    }
}

/// ∫ beyond an end f_end of the nodes of an integrand that behaves as a power law there
/// (g f = C e^{∓αu} in u = ln f), from its values at the end and at the next node inward:
/// g_end f_end / α. `None` when it does not decay.
fn tail(g_end: f64, g_next: f64, f_end: f64, f_next: f64, low: bool) -> Option<f64> {
    if g_end == 0.0 {
        return Some(0.0);
    }
    let du = (f_next / f_end).ln().abs();
    let ratio = (g_next / g_end).ln();
    // log slope of g·f toward the inside; for the low end ln(g1 f1) − ln(g0 f0) = α du
    let alpha = if low { ratio / du + 1.0 } else { ratio / du - 1.0 };
    (alpha > 0.05).then(|| g_end * f_end / alpha)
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

/// Gauss–Legendre nodes and weights, 8 points on [−1, 1] (the positive half).
#[allow(clippy::excessive_precision)] // the published digits
const GL8: [(f64, f64); 4] = [
    (0.183_434_642_495_649_8, 0.362_683_783_378_362_0),
    (0.525_532_409_916_329_0, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
    (0.960_289_856_497_536_2, 0.101_228_536_290_376_3),
];

/// The reference variances of the squared gains `g(Ω)` (per unit road displacement) over
/// the band [lo, hi] Hz on the road `road`, the components in `weighted` weighted by |Wk|²,
/// by [`reference_log`] with panels a quarter of the smallest damping ratio `zeta` wide.
pub fn reference_variances<const N: usize>(
    g: impl Fn(f64) -> [f64; N],
    weighted: [bool; N],
    road: super::RoadPoint,
    lo: f64,
    hi: f64,
    zeta: f64,
) -> [f64; N] {
    std::array::from_fn(|r| {
        reference_log(
            |f| {
                let wk = if weighted[r] { wk_squared(f) } else { 1.0 };
                g(TAU * f)[r] * wk * super::road_psd(road.b, road.w, road.u, f)
            },
            lo,
            hi,
            (zeta / 4.0).min(0.05),
        )
    })
}

/// An independent reference for band integrals of sharp spectra: ∫ g(f) df over [lo, hi] by
/// 8-point Gauss–Legendre on panels uniform in ln f, each at most `width` wide (a quarter of
/// the smallest damping ratio resolves a resonance to about 1e-15). Slow; for the tests and
/// `examples/quadrature_accuracy.rs`.
pub fn reference_log(g: impl Fn(f64) -> f64, lo: f64, hi: f64, width: f64) -> f64 {
    let (a, b) = (lo.ln(), hi.ln());
    let panels = ((b - a) / width).ceil().max(1.0) as usize;
    let h = (b - a) / panels as f64;
    let mut total = 0.0;
    for j in 0..panels {
        let mid = a + h * (j as f64 + 0.5);
        let mut s = 0.0;
        for &(t, w) in &GL8 {
            for u in [mid - 0.5 * h * t, mid + 0.5 * h * t] {
                let f = u.exp();
                s += w * g(f) * f;
            }
        }
        total += 0.5 * h * s;
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// The log-panel reference on a sharp Lorentzian in ln f.
    #[test]
    fn reference_log_on_a_resonance() {
        let (zeta, f0) = (1e-3, 3.0);
        let g = |f: f64| 1.0 / ((1.0 - (f / f0).powi(2)).powi(2) + (2.0 * zeta * f / f0).powi(2));
        // ∫₀^∞ = π f0/(4ζ); the band 1e-4..1e4 f0 misses ~ f0·1e-4 + f0/(3·1e12)
        let got = reference_log(g, 1e-4 * f0, 1e4 * f0, zeta / 4.0);
        assert_relative_eq!(got, std::f64::consts::PI * f0 / (4.0 * zeta) - 1e-4 * f0, max_relative = 1e-9);
    }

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
