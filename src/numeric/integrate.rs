//! Adaptive Gauss–Kronrod quadrature with an error estimate, for integrands that the caller
//! knows where to look at: the interval is first cut at the caller's breakpoints (for a ride
//! model, around each damped resonance, where the integrand lives), then the panel with the
//! largest estimated error is halved until every integral meets its relative tolerance or the
//! panel budget is spent.
//!
//! Each panel is integrated with the 15-point Kronrod rule and its embedded 7-point Gauss
//! rule, the error estimated as in QUADPACK's `qk15` (Piessens, de Doncker-Kapenga, Überhuber
//! and Kahaner, *QUADPACK*, Springer 1983): e = resasc·min(1, (200|K − G|/resasc)^1.5),
//! floored at 50ε·resabs for the rounding of the sum. The integrand is vector-valued: the
//! responses of one model share the costly part of each evaluation (the complex gains), and
//! the refinement runs until every component is within tolerance.
//!
//! Hand-written rather than taken from a crate because the ride integrals need all of: vector
//! integrands evaluated once per node, caller-placed initial panels, no allocation per call
//! (the workspace is reused for every point) and a fixed order of operations, so that the
//! results are bit-identical whatever the thread or the machine.

/// Kronrod nodes on [−1, 1], the non-negative half, descending (QUADPACK `qk15`).
#[allow(clippy::excessive_precision)] // the published digits
const XGK: [f64; 8] = [
    0.991_455_371_120_812_639_206_854_697_526_329,
    0.949_107_912_342_758_524_526_189_684_047_851,
    0.864_864_423_359_769_072_789_712_788_640_926,
    0.741_531_185_599_394_439_863_864_773_280_788,
    0.586_087_235_467_691_130_294_144_845_693_013,
    0.405_845_151_377_397_166_906_606_412_076_961,
    0.207_784_955_007_898_467_600_689_403_773_245,
    0.0,
];

/// Kronrod weights of [`XGK`].
#[allow(clippy::excessive_precision)] // the published digits
const WGK: [f64; 8] = [
    0.022_935_322_010_529_224_963_732_008_058_970,
    0.063_092_092_629_978_553_290_700_663_189_204,
    0.104_790_010_322_250_183_839_876_322_541_518,
    0.140_653_259_715_525_918_745_189_590_510_238,
    0.169_004_726_639_267_902_826_583_426_598_550,
    0.190_350_578_064_785_409_913_256_402_421_014,
    0.204_432_940_075_298_892_414_161_999_234_649,
    0.209_482_141_084_727_828_012_999_174_891_714,
];

/// Gauss weights of the 7-point rule, on the Kronrod nodes 1, 3, 5 and 7 (the centre).
#[allow(clippy::excessive_precision)] // the published digits
const WG: [f64; 4] = [
    0.129_484_966_168_869_693_270_611_432_679_082,
    0.279_705_391_489_276_667_901_467_771_423_780,
    0.381_830_050_505_118_944_950_369_775_488_975,
    0.417_959_183_673_469_387_755_102_040_816_327,
];

/// Evaluations of the integrand per panel.
pub const NODES_PER_PANEL: usize = 15;

/// Largest number of responses integrated together.
pub const MAX_RESPONSES: usize = 16;

/// What an adaptive integration achieved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Integral<const N: usize> {
    /// The integrals.
    pub value: [f64; N],
    /// Their estimated absolute errors.
    pub error: [f64; N],
    /// Whether every integral met its tolerance within the panel budget.
    pub converged: bool,
    /// Panels used.
    pub panels: usize,
}

impl<const N: usize> Integral<N> {
    /// The largest estimated relative error of the integrals (0 for an integral that is 0
    /// with no error; +∞ for one that is 0 with an error).
    pub fn max_relative_error(&self) -> f64 {
        self.value.iter().zip(&self.error).map(|(v, e)| relative(*e, *v)).fold(0.0, f64::max)
    }
}

/// |e/v|, with 0/0 = 0.
pub fn relative(error: f64, value: f64) -> f64 {
    if error == 0.0 { 0.0 } else { error / value.abs() }
}

/// Storage of the panels, allocated once and reused for every integral.
#[derive(Clone, Debug)]
pub struct AdaptiveWorkspace {
    max_panels: usize,
    /// Panel ends.
    ends: Vec<(f64, f64)>,
    /// The panel to the right of each (`usize::MAX` for the last): refinement appends the
    /// right half of a split panel, and this list keeps the order of position.
    next: Vec<usize>,
    /// Per panel, `MAX_RESPONSES` integrals then `MAX_RESPONSES` error estimates.
    data: Vec<f64>,
}

impl AdaptiveWorkspace {
    /// A workspace for at most `max_panels` panels (at least 1).
    pub fn new(max_panels: usize) -> Self {
        let max_panels = max_panels.max(1);
        Self {
            max_panels,
            ends: Vec::with_capacity(max_panels),
            next: Vec::with_capacity(max_panels),
            data: Vec::with_capacity(max_panels * 2 * MAX_RESPONSES),
        }
    }

    /// The panel budget.
    pub fn max_panels(&self) -> usize {
        self.max_panels
    }

    /// ∫ g over [a, b] for each component of g, to a relative tolerance `rtol` per
    /// component. `breaks` are points inside (a, b) where the first panels are cut (any
    /// order; points outside are ignored). The result is a deterministic function of the
    /// arguments.
    ///
    /// # Panics
    /// If `N > MAX_RESPONSES`, or a, b are not finite with a < b.
    pub fn integrate<const N: usize>(
        &mut self,
        mut g: impl FnMut(f64) -> [f64; N],
        a: f64,
        b: f64,
        breaks: &[f64],
        rtol: f64,
    ) -> Integral<N> {
        assert!(N <= MAX_RESPONSES, "at most {MAX_RESPONSES} responses");
        assert!(a.is_finite() && b.is_finite() && a < b, "invalid interval [{a}, {b}]");
        self.ends.clear();
        self.next.clear();
        self.data.clear();
        self.initial_panels(a, b, breaks);
        self.next.extend((1..=self.ends.len()).map(|i| if i == self.ends.len() { usize::MAX } else { i }));
        let mut total = [0.0; N];
        let mut error = [0.0; N];
        for p in 0..self.ends.len() {
            let (x0, x1) = self.ends[p];
            let (v, e) = panel(&mut g, x0, x1);
            self.push_data(&v, &e);
            for r in 0..N {
                total[r] += v[r];
                error[r] += e[r];
            }
        }
        loop {
            if (0..N).all(|r| error[r] <= rtol * total[r].abs()) {
                return self.finish(true);
            }
            if self.ends.len() >= self.max_panels {
                return self.finish(false);
            }
            let Some(worst) = self.worst_panel::<N>(&total) else { return self.finish(false) };
            let (x0, x1) = self.ends[worst];
            let mid = 0.5 * (x0 + x1);
            // a panel that can no longer be halved in floating point cannot improve
            if !(mid > x0 && mid < x1) {
                return self.finish(false);
            }
            let (lv, le) = panel(&mut g, x0, mid);
            let (rv, re) = panel(&mut g, mid, x1);
            for r in 0..N {
                let (old_v, old_e) = (self.value(worst, r), self.err(worst, r));
                total[r] += lv[r] + rv[r] - old_v;
                error[r] += le[r] + re[r] - old_e;
            }
            self.ends[worst] = (x0, mid);
            self.set_data(worst, &lv, &le);
            self.ends.push((mid, x1));
            self.next.push(self.next[worst]);
            self.next[worst] = self.ends.len() - 1;
            self.push_data(&rv, &re);
        }
    }

    /// Cuts [a, b] at the sorted, deduplicated breakpoints inside it.
    fn initial_panels(&mut self, a: f64, b: f64, breaks: &[f64]) {
        // insertion into `ends` keeps the panels sorted; the breakpoints are few
        self.ends.push((a, b));
        for &x in breaks {
            if !(x > a && x < b) || self.ends.len() >= self.max_panels {
                continue;
            }
            let i = self.ends.partition_point(|&(_, hi)| hi <= x);
            let (lo, hi) = self.ends[i];
            if x > lo && x < hi {
                self.ends[i] = (lo, x);
                self.ends.insert(i + 1, (x, hi));
            }
        }
    }

    /// The panel whose error, relative to the tolerance of its component, is largest.
    fn worst_panel<const N: usize>(&self, total: &[f64; N]) -> Option<usize> {
        let mut best: Option<(usize, f64)> = None;
        for p in 0..self.ends.len() {
            let mut score = 0.0f64;
            for (r, t) in total.iter().enumerate() {
                let e = self.err(p, r);
                if e > 0.0 {
                    score = score.max(e / t.abs().max(f64::MIN_POSITIVE));
                }
            }
            if score > 0.0 && best.is_none_or(|(_, s)| score > s) {
                best = Some((p, score));
            }
        }
        best.map(|(p, _)| p)
    }

    /// Sums the panels in order of position, so that the value does not depend on the order
    /// in which they were refined.
    fn finish<const N: usize>(&self, converged: bool) -> Integral<N> {
        let mut value = [0.0; N];
        let mut error = [0.0; N];
        let mut p = 0;
        while p != usize::MAX {
            for r in 0..N {
                value[r] += self.value(p, r);
                error[r] += self.err(p, r);
            }
            p = self.next[p];
        }
        Integral { value, error, converged, panels: self.ends.len() }
    }

    fn value(&self, p: usize, r: usize) -> f64 {
        self.data[p * 2 * MAX_RESPONSES + r]
    }

    fn err(&self, p: usize, r: usize) -> f64 {
        self.data[p * 2 * MAX_RESPONSES + MAX_RESPONSES + r]
    }

    fn push_data<const N: usize>(&mut self, v: &[f64; N], e: &[f64; N]) {
        let start = self.data.len();
        self.data.resize(start + 2 * MAX_RESPONSES, 0.0);
        self.data[start..start + N].copy_from_slice(v);
        self.data[start + MAX_RESPONSES..start + MAX_RESPONSES + N].copy_from_slice(e);
    }

    fn set_data<const N: usize>(&mut self, p: usize, v: &[f64; N], e: &[f64; N]) {
        let start = p * 2 * MAX_RESPONSES;
        self.data[start..start + N].copy_from_slice(v);
        self.data[start + MAX_RESPONSES..start + MAX_RESPONSES + N].copy_from_slice(e);
    }
}

/// The 15-point Kronrod integral of each component over [x0, x1] and its error estimate
/// (QUADPACK `qk15`).
fn panel<const N: usize>(g: &mut impl FnMut(f64) -> [f64; N], x0: f64, x1: f64) -> ([f64; N], [f64; N]) {
    let centre = 0.5 * (x0 + x1);
    let half = 0.5 * (x1 - x0);
    let mut f = [[0.0; N]; 15];
    f[7] = g(centre);
    for j in 0..7 {
        let dx = half * XGK[j];
        f[j] = g(centre - dx);
        f[14 - j] = g(centre + dx);
    }
    let mut value = [0.0; N];
    let mut error = [0.0; N];
    for r in 0..N {
        let mut kronrod = WGK[7] * f[7][r];
        let mut gauss = WG[3] * f[7][r];
        let mut resabs = WGK[7] * f[7][r].abs();
        for j in 0..7 {
            let pair = f[j][r] + f[14 - j][r];
            kronrod += WGK[j] * pair;
            resabs += WGK[j] * (f[j][r].abs() + f[14 - j][r].abs());
            if j % 2 == 1 {
                gauss += WG[j / 2] * pair;
            }
        }
        let mean = 0.5 * kronrod;
        let mut resasc = WGK[7] * (f[7][r] - mean).abs();
        for j in 0..7 {
            resasc += WGK[j] * ((f[j][r] - mean).abs() + (f[14 - j][r] - mean).abs());
        }
        let (kronrod, resabs, resasc) = (kronrod * half, resabs * half.abs(), resasc * half.abs());
        let mut err = ((kronrod - gauss * half).abs()).max(0.0);
        if resasc != 0.0 && err != 0.0 {
            err = resasc * (200.0 * err / resasc).powf(1.5).min(1.0);
        }
        if resabs > f64::MIN_POSITIVE / (50.0 * f64::EPSILON) {
            err = err.max(50.0 * f64::EPSILON * resabs);
        }
        // a non-finite integrand poisons the panel: its error is infinite
        if !kronrod.is_finite() {
            err = f64::INFINITY;
        }
        value[r] = kronrod;
        error[r] = err;
    }
    (value, error)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Polynomials up to degree 22 are integrated exactly by one Kronrod panel; up to degree
    /// 13 the Gauss rule agrees and the panel is converged at once.
    #[test]
    fn kronrod_is_exact_on_polynomials() {
        let mut ws = AdaptiveWorkspace::new(1);
        let r = ws.integrate(|x| [x.powi(22)], -1.0, 2.0, &[], 1e-14);
        assert_relative_eq!(r.value[0], (2f64.powi(23) + 1.0) / 23.0, max_relative = 1e-13);
        assert!(!r.converged, "the Gauss rule cannot confirm degree 22");
        let r = ws.integrate(|x| [x.powi(13) + 2.0], -1.0, 2.0, &[], 1e-12);
        assert_relative_eq!(r.value[0], (2f64.powi(14) - 1.0) / 14.0 + 6.0, max_relative = 1e-14);
        assert!(r.converged && r.panels == 1);
    }

    /// A sharp Lorentzian, ∫ ε/((x − c)² + ε²) over [0, 1] = atan((1 − c)/ε) + atan(c/ε), to
    /// tolerance with and without a breakpoint at the peak.
    #[test]
    fn sharp_peak_to_tolerance() {
        let (c, eps): (f64, f64) = (0.3141, 1e-6);
        let exact = ((1.0 - c) / eps).atan() + (c / eps).atan();
        let mut ws = AdaptiveWorkspace::new(4000);
        let blind = ws.integrate(|x| [eps / ((x - c).powi(2) + eps * eps)], 0.0, 1.0, &[], 1e-10);
        assert!(blind.converged);
        assert_relative_eq!(blind.value[0], exact, max_relative = 1e-10);
        let breaks = [c - 10.0 * eps, c - eps, c, c + eps, c + 10.0 * eps];
        let hinted = ws.integrate(|x| [eps / ((x - c).powi(2) + eps * eps)], 0.0, 1.0, &breaks, 1e-10);
        assert!(hinted.converged);
        assert_relative_eq!(hinted.value[0], exact, max_relative = 1e-10);
        assert!(hinted.error[0] <= 1e-10 * exact);
    }

    /// Out of budget: not converged, with an error estimate above the tolerance.
    #[test]
    fn budget_exhausted_is_reported() {
        let mut ws = AdaptiveWorkspace::new(3);
        let r = ws.integrate(|x| [1.0 / (x * x + 1e-2)], -1.0, 1.0, &[], 1e-14);
        assert!(!r.converged && r.panels == 3);
        let exact = 2.0 * (1.0 / 0.1f64).atan() / 0.1;
        assert!(r.error[0] > 1e-14 * exact);
        assert!((r.value[0] - exact).abs() <= r.error[0], "the estimate covers the true error here");
    }

    /// Components converge independently: a zero component needs no refinement.
    #[test]
    fn vector_components() {
        let mut ws = AdaptiveWorkspace::new(200);
        let r = ws.integrate(|x| [x.exp(), 0.0, (10.0 * x).sin()], 0.0, 3.0, &[1.0, 5.0, -1.0], 1e-12);
        assert!(r.converged);
        assert_relative_eq!(r.value[0], 3f64.exp() - 1.0, max_relative = 1e-12);
        assert_eq!(r.value[1].to_bits(), 0f64.to_bits());
        assert_relative_eq!(r.value[2], (1.0 - (30f64).cos()) / 10.0, max_relative = 1e-11);
        assert!(r.max_relative_error() <= 1e-12 && r.error[1] == 0.0);
    }
}
