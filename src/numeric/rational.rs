//! Exact band integrals of rational spectra: for a real, strictly proper H(s) = N(s)/D(s)
//! whose poles λ_k are simple and in the open left half-plane,
//!
//! ```text
//! ∫_{ω1}^{ω2} |H(iω)|² dω,
//! ```
//!
//! in closed form from the partial fractions of H(s)H(−s) = Σ_j R_j [1/(s − λ_j) − 1/(s + λ_j)]
//! with R_j = N(λ_j) N(−λ_j) / (D'(λ_j) D(−λ_j)) (the caller gives the products
//! N(s)N(−s), functions of s² alone, E(s²)² − s²O(s²)² for N = E(s²) + sO(s²)): each pair
//! integrates to
//! −i [Ln q_j(ω)]_{ω1}^{ω2}, q_j(ω) = (iω − λ_j)/(−iω − λ_j), whose numerator and denominator
//! both stay in the right half-plane, so the principal logarithm is continuous along the
//! path. With λ = −a + ib (a > 0), Ln q = ½ ln((a² + (ω − b)²)/(a² + (ω + b)²)) plus
//! i·atan2(2aω, a² + (b − ω)(b + ω)). A conjugate pair contributes twice the real part of
//! one of its poles' terms. This is exact for any damping ζ > 0, however sharp the peak.
//!
//! The denominator is given by its roots (D = lead·∏(s − λ_k)), so D'(λ_j) and D(−λ_j) are
//! products of root differences; several models share one pole set (a car's modes, with the
//! ISO 2631-1 weighting's poles appended for a weighted output) and several numerators share
//! the logarithms, which depend only on the poles and the band.
//!
//! **Error estimate.** The result is a sum of terms that may cancel (close poles have large
//! opposite residues), and each term depends on roots known only to their accuracy. The
//! estimate adds (i) the rounding of the sum, 32nε Σ|term_j|, (ii) the effect of each root's
//! error δ_j (relative, supplied with the roots) through the band-edge logarithms, whose
//! derivative in λ_j is Σ_edges 1/|iω − λ_j| + 1/|iω + λ_j| (at most 4/a_j, a_j = −Re λ_j
//! the closest the path comes to the pole): δ_j|λ_j||R_j| times that, and (iii) through the
//! residues, which depend on
//! the poles through the factors λ_j − λ_k and −λ_j − λ_k of D'(λ_j)D(−λ_j):
//! |term_j| Σ_k δ_k |λ|_max / (the smallest of those factors). Upper
//! bounds all of them (the moduli by |Re| + |Im| or max(|Re|, |Im|), no square roots).
//! Callers compare the estimate with their tolerance and integrate otherwise when it is too
//! large (coalescing poles).

use nalgebra::Complex;
use std::f64::consts::PI;

/// Largest number of poles (a layout's modes, at most 11, and the weighting's 8 together).
pub const MAX_POLES: usize = 24;

type C = Complex<f64>;

/// |z| ≤ |Re z| + |Im z| ≤ √2 |z|: the error estimates use this cheap upper bound for the
/// moduli they multiply by and [`lower`] for those they divide by, so they stay upper
/// estimates, at most twice the exact-modulus ones, without a square root.
#[inline(always)]
fn upper(z: C) -> f64 {
    z.re.abs() + z.im.abs()
}

/// |z| ≥ max(|Re z|, |Im z|) ≥ |z|/√2.
#[inline(always)]
fn lower(z: C) -> f64 {
    z.re.abs().max(z.im.abs())
}

/// Why a pole set cannot be integrated in closed form.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum PoleError {
    /// A pole on or right of the imaginary axis: the system is not asymptotically stable.
    #[error("a pole is not in the open left half-plane")]
    Unstable,
    /// Two poles coincide (a zero derivative of the denominator) or a value overflowed.
    #[error("the poles are not simple")]
    Degenerate,
    /// More poles than [`MAX_POLES`].
    #[error("too many poles")]
    TooMany,
}

/// A band integral with its estimated absolute error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// The integral.
    pub value: f64,
    /// Its estimated absolute error.
    pub error: f64,
}

/// ∫_{ω1}^{ω2} |N_r(iω)/D(iω)|² dω for `N` numerators at once, over the band
/// 0 ≤ ω1 < ω2 ≤ ∞ [rad/s], for the denominator `lead`·∏(s − λ_k) with the roots `poles`
/// (real, or in exact conjugate pairs) and their relative accuracies `accuracy`.
/// `products(s)` gives every N_r(s)N_r(−s), for real polynomials N_r of degree below that
/// of D; it is evaluated once per representative pole, whose logarithms the numerators
/// share. Only the `wanted` integrals are computed (the others are 0).
pub fn band_integrals<const N: usize>(
    poles: &[C],
    accuracy: &[f64],
    lead: f64,
    band: (f64, f64),
    wanted: &[bool; N],
    products: impl Fn(C) -> [C; N],
) -> Result<[Estimate; N], PoleError> {
    check_poles(poles)?;
    let set = PoleSet::new(poles, accuracy, lead, 0.0, 0.0);
    let mut sum = Sums::<N>::default();
    for j in (0..poles.len()).filter(|&j| poles[j].im >= 0.0) {
        let t = set.term(j, band, f64::INFINITY)?;
        sum.add(wanted, &products(poles[j]), t.weight, t.edge, t.coupling);
    }
    Ok(sum.finish(poles.len()))
}

/// [`band_integrals`] where the numerators marked `weighted` are N_r·F, for a fixed stable
/// filter F given by its second-order sections ([`Filter`], whose own poles' terms depend
/// only on the band and are computed once): the weighted and unweighted responses of a
/// model in one pass over its poles.
pub fn band_integrals_filtered<const N: usize>(
    poles: &[C],
    accuracy: &[f64],
    lead: f64,
    filter: &Filter,
    wanted: &[bool; N],
    weighted: &[bool; N],
    products: impl Fn(C) -> [C; N],
) -> Result<[Estimate; N], PoleError> {
    check_poles(poles)?;
    if poles.len() + filter.poles.len() > MAX_POLES {
        return Err(PoleError::TooMany);
    }
    let plain: [bool; N] = std::array::from_fn(|r| wanted[r] && !weighted[r]);
    let filtered: [bool; N] = std::array::from_fn(|r| wanted[r] && weighted[r]);
    let any_filtered = filtered.iter().any(|&f| f);
    let extra = if any_filtered { filter.accuracy * filter.poles.len() as f64 } else { 0.0 };
    let set = PoleSet::new(poles, accuracy, lead, extra, if any_filtered { filter.largest } else { 0.0 });
    let mut sum = Sums::<N>::default();
    // the model's poles: the filter contributes F(λ)F(−λ) to the weighted residues
    for j in (0..poles.len()).filter(|&j| poles[j].im >= 0.0) {
        let lj = poles[j];
        let separation = if any_filtered {
            filter.poles.iter().map(|&m| lower(lj - m).min(lower(-lj - m))).fold(f64::INFINITY, f64::min)
        } else {
            f64::INFINITY
        };
        let t = set.term(j, filter.band, separation)?;
        let nn = products(lj);
        sum.add(&plain, &nn, t.weight, t.edge, t.coupling);
        if any_filtered {
            let g = filter.spectral(lj);
            sum.add(&filtered, &nn.map(|v| v * g), t.weight, t.edge, t.coupling);
        }
    }
    if !any_filtered {
        return Ok(sum.finish(poles.len()));
    }
    // the filter's poles: the model contributes 1/(D(μ)D(−μ)) and N(μ)N(−μ)
    for rep in &filter.reps {
        let mu = rep.mu;
        let mut dd = C::new(lead * lead, 0.0);
        let mut separation = rep.separation;
        for &lk in poles {
            let (d, e) = (mu - lk, -mu - lk);
            dd *= d * e;
            separation = separation.min(lower(d)).min(lower(e));
        }
        if !(lower(dd) > 0.0 && dd.re.is_finite() && dd.im.is_finite()) {
            return Err(PoleError::Degenerate);
        }
        let inv = dd.inv();
        let coupling = set.total_accuracy * set.largest / separation;
        sum.add(&filtered, &products(mu), rep.constant * inv, rep.edge * upper(inv), coupling);
    }
    Ok(sum.finish(poles.len() + filter.poles.len()))
}

/// The band of a filter, for the unfiltered integrals computed with it.
impl Filter {
    /// The band [ω1, ω2] the filter was prepared for.
    pub fn band(&self) -> (f64, f64) {
        self.band
    }
}

fn check_poles(poles: &[C]) -> Result<(), PoleError> {
    if poles.len() > MAX_POLES {
        return Err(PoleError::TooMany);
    }
    if poles.iter().any(|p| p.re.is_nan() || p.re >= 0.0 || !p.im.is_finite()) {
        return Err(PoleError::Unstable);
    }
    Ok(())
}

/// The poles of a denominator lead·∏(s − λ_k) with their accuracies, and the bounds the
/// error estimate needs.
struct PoleSet<'a> {
    poles: &'a [C],
    accuracy: &'a [f64],
    lead: f64,
    /// Σ δ_k over every pole of the integrand (with a filter's).
    total_accuracy: f64,
    /// max |λ_k| (upper) over every pole.
    largest: f64,
}

/// One representative pole's share: `weight` = multiplicity·(−i)[Ln q]/(D'(λ)D(−λ)), and the
/// error-estimate factors of its terms.
struct Term {
    weight: C,
    /// Multiplies |N(λ)N(−λ)|: the band edges' sensitivity to λ.
    edge: f64,
    /// Multiplies |term|: the residue's sensitivity to the poles.
    coupling: f64,
}

impl<'a> PoleSet<'a> {
    fn new(poles: &'a [C], accuracy: &'a [f64], lead: f64, extra_accuracy: f64, extra_largest: f64) -> Self {
        let largest = poles.iter().map(|&p| upper(p)).fold(extra_largest, f64::max);
        let total_accuracy = accuracy.iter().sum::<f64>() + extra_accuracy;
        Self { poles, accuracy, lead, total_accuracy, largest }
    }

    /// The term of pole j over the band; `separation` bounds the factors of poles outside
    /// this set (a filter's) in the residue's denominator.
    fn term(&self, j: usize, (w1, w2): (f64, f64), separation: f64) -> Result<Term, PoleError> {
        let lj = self.poles[j];
        let mult = if lj.im > 0.0 { 2.0 } else { 1.0 };
        // D'(λ_j) D(−λ_j) = lead² ∏_{k≠j}(λ_j − λ_k) ∏_k(−λ_j − λ_k)
        let mut den = C::new(self.lead * self.lead, 0.0) * (-lj - lj);
        // the smallest factor of the residue's denominator: its sensitivity to the poles
        let mut separation = separation.min(lower(-lj - lj));
        for (k, &lk) in self.poles.iter().enumerate() {
            if k != j {
                let (d, e) = (lj - lk, -lj - lk);
                den *= d * e;
                separation = separation.min(lower(d)).min(lower(e));
            }
        }
        if !(lower(den) > 0.0 && den.re.is_finite() && den.im.is_finite()) {
            return Err(PoleError::Degenerate);
        }
        let inv = den.inv();
        let log_diff = log_q_difference(-lj.re, lj.im, w1, w2);
        // −i (x + iy) = y − ix
        let weight = inv * C::new(log_diff.im, -log_diff.re) * mult;
        let coupling = self.total_accuracy * self.largest / separation;
        let edge = self.accuracy[j] * upper(lj) * edge_slopes(lj, w1, w2) * mult * upper(inv);
        Ok(Term { weight, edge, coupling })
    }
}

/// Σ_edges 1/|iω − λ| + 1/|iω + λ| (each at most 1/a, a = −Re λ): the sensitivity of the
/// band-edge logarithms to the pole (lower bounds of the moduli, so an upper bound).
fn edge_slopes(l: C, w1: f64, w2: f64) -> f64 {
    let (a, b) = (-l.re, l.im);
    let slope = |w: f64| {
        if w == f64::INFINITY { 0.0 } else { 1.0 / a.max((w - b).abs()) + 1.0 / a.max((w + b).abs()) }
    };
    slope(w1) + slope(w2)
}

/// The running sums of [`band_integrals`]: values, moduli (for the rounding) and errors.
struct Sums<const N: usize> {
    value: [f64; N],
    magnitude: [f64; N],
    error: [f64; N],
}

impl<const N: usize> Default for Sums<N> {
    fn default() -> Self {
        Self { value: [0.0; N], magnitude: [0.0; N], error: [0.0; N] }
    }
}

impl<const N: usize> Sums<N> {
    fn add(&mut self, wanted: &[bool; N], nn: &[C; N], weight: C, edge: f64, coupling: f64) {
        for r in (0..N).filter(|&r| wanted[r]) {
            let term = nn[r] * weight;
            let size = upper(term);
            self.value[r] += term.re;
            self.magnitude[r] += size;
            self.error[r] += upper(nn[r]) * edge + size * coupling;
        }
    }

    fn finish(self, poles: usize) -> [Estimate; N] {
        let rounding = 32.0 * poles.max(1) as f64 * f64::EPSILON;
        std::array::from_fn(|r| Estimate { value: self.value[r], error: self.error[r] + rounding * self.magnitude[r] })
    }
}

/// A fixed rational filter F(s) = ∏ (b₂s² + b₁s + b₀)/(s² + a₁s + a₀), each section with a
/// pair of complex poles in the left half-plane, prepared for one band: the terms of its own
/// poles depend only on the band and are computed once (per study, for the ISO 2631-1
/// weighting), so that a weighted integral costs little more than an unweighted one.
#[derive(Clone, Debug)]
pub struct Filter {
    /// (b₀, b₁, b₂) and (a₀, a₁) of each section.
    sections: Vec<([f64; 3], [f64; 2])>,
    /// Every pole.
    poles: Vec<C>,
    /// The representative poles (Im > 0) and their band-dependent parts.
    reps: Vec<FilterPole>,
    /// Relative accuracy of the poles (roots of well-conditioned quadratics).
    accuracy: f64,
    largest: f64,
    band: (f64, f64),
}

#[derive(Clone, Copy, Debug)]
struct FilterPole {
    mu: C,
    /// multiplicity·(−i)[Ln q]·W(μ)W(−μ)/(∏_{k≠m}(μ − μ_k)∏_k(−μ − μ_k)), W the numerator.
    constant: C,
    /// The edge error factor without the model's 1/(D(μ)D(−μ)).
    edge: f64,
    /// The smallest factor of the filter's own part of the denominator.
    separation: f64,
}

impl Filter {
    /// The filter of `sections` ((b₀, b₁, b₂), (a₀, a₁)) over the band [ω1, ω2] [rad/s].
    ///
    /// # Panics
    /// If a section's poles are not a complex pair in the left half-plane.
    pub fn new(sections: &[([f64; 3], [f64; 2])], (w1, w2): (f64, f64)) -> Self {
        let mut poles = Vec::with_capacity(2 * sections.len());
        for &(_, [a0, a1]) in sections {
            let disc = 4.0 * a0 - a1 * a1;
            assert!(disc > 0.0 && a1 > 0.0, "a filter section needs complex poles in the left half-plane");
            let (re, im) = (-0.5 * a1, 0.5 * disc.sqrt());
            poles.push(C::new(re, im));
            poles.push(C::new(re, -im));
        }
        let accuracy = 8.0 * f64::EPSILON;
        let largest = poles.iter().map(|&p| upper(p)).fold(0.0, f64::max);
        let numerator_product = |s: C| -> C {
            let x = s * s;
            sections.iter().map(|&([b0, b1, b2], _)| (x * b2 + b0) * (x * b2 + b0) - x * (b1 * b1)).product()
        };
        let mut reps = Vec::new();
        for (m, &mu) in poles.iter().enumerate().filter(|(_, p)| p.im > 0.0) {
            let mut den = -mu - mu;
            let mut separation = lower(-mu - mu);
            for (k, &mk) in poles.iter().enumerate() {
                if k != m {
                    let (d, e) = (mu - mk, -mu - mk);
                    den *= d * e;
                    separation = separation.min(lower(d)).min(lower(e));
                }
            }
            let log_diff = log_q_difference(-mu.re, mu.im, w1, w2);
            let ww = numerator_product(mu);
            let constant = ww * C::new(log_diff.im, -log_diff.re) * 2.0 / den;
            let edge = accuracy * upper(mu) * edge_slopes(mu, w1, w2) * 2.0 * upper(ww / den);
            reps.push(FilterPole { mu, constant, edge, separation });
        }
        Self { sections: sections.to_vec(), poles, reps, accuracy, largest, band: (w1, w2) }
    }

    /// F(s)F(−s) (|F(iω)|² on the imaginary axis).
    pub fn spectral(&self, s: C) -> C {
        let x = s * s;
        self.sections
            .iter()
            .map(|&([b0, b1, b2], [a0, a1])| {
                let num = (x * b2 + b0) * (x * b2 + b0) - x * (b1 * b1);
                let den = (x + a0) * (x + a0) - x * (a1 * a1);
                num / den
            })
            .product()
    }
}

/// [Ln q(ω)]_{ω1}^{ω2} for the pole λ = −a + ib (a > 0), q = (iω − λ)/(−iω − λ).
///
/// |q|² = (a² + (ω − b)²)/(a² + (ω + b)²), and arg q = arg P(ω) with
/// P(ω) = (a + i(ω − b))(a + i(ω + b)) = a² + (b − ω)(b + ω) + 2iaω, which increases from 0
/// at ω = 0 to π as ω → ∞ (its derivative a/|iω − λ|² + a/|iω + λ|² is positive): the
/// difference of the two ends lies in (0, π) and is the argument of P(ω2)·conj(P(ω1)), one
/// `atan2`.
fn log_q_difference(a: f64, b: f64, w1: f64, w2: f64) -> C {
    let p = |w: f64| C::new(a * a + (b - w) * (b + w), 2.0 * a * w);
    let modulus2 = |w: f64| (a * a + (w - b) * (w - b)) / (a * a + (w + b) * (w + b));
    let p1 = p(w1);
    if w2 == f64::INFINITY {
        // |q| → 1 and arg q → π
        return C::new(-0.5 * modulus2(w1).ln(), PI - p1.im.atan2(p1.re));
    }
    let prod = p(w2) * p1.conj();
    C::new(0.5 * (modulus2(w2) / modulus2(w1)).ln(), prod.im.atan2(prod.re))
}

/// The integral of one numerator N ([`band_integrals`] with `N` = 1), given by its values.
pub fn band_integral(
    poles: &[C],
    accuracy: &[f64],
    lead: f64,
    band: (f64, f64),
    numerator: impl Fn(C) -> C,
) -> Result<Estimate, PoleError> {
    band_integrals(poles, accuracy, lead, band, &[true], |s| [numerator(s) * numerator(-s)]).map(|[e]| e)
}

/// N(s)N(−s) = E(x)² − x O(x)² at x = s² for N(s) = E(s²) + s O(s²), given the even and odd
/// parts' coefficients (ascending in x).
pub fn even_odd_product(even: &[f64], odd: &[f64], x: C) -> C {
    let (e, o) = (eval_complex(even, x), eval_complex(odd, x));
    e * e - x * o * o
}

/// The integral I₄ = (1/2π) ∫ |B(iω)/A(iω)|² dω over the whole real line, for
/// B(s) = b3 s³ + b2 s² + b1 s + b0 and a stable A(s) = a4 s⁴ + … + a0 (coefficients
/// ascending): the n = 4 entry of the table of James, Nichols and Phillips (1947), *Theory
/// of Servomechanisms*, also in Newton, Gould and Kaiser (1957). `None` when A is not stable.
pub fn i4(b: [f64; 4], a: [f64; 5]) -> Option<f64> {
    let [b0, b1, b2, b3] = b;
    let [a0, a1, a2, a3, a4] = a;
    let hurwitz = a1 * a2 * a3 - a0 * a3 * a3 - a1 * a1 * a4;
    if !(a0 > 0.0 && a1 > 0.0 && a3 > 0.0 && a4 > 0.0 && hurwitz > 0.0) {
        return None;
    }
    let num = b3 * b3 * (a0 * a1 * a2 - a0 * a0 * a3)
        + (b2 * b2 - 2.0 * b1 * b3) * a0 * a1 * a4
        + (b1 * b1 - 2.0 * b0 * b2) * a0 * a3 * a4
        + b0 * b0 * (a2 * a3 * a4 - a1 * a4 * a4);
    Some(num / (2.0 * a0 * a4 * hurwitz))
}

/// [`i4`] prepared for one denominator A and several numerators, each result with an
/// estimate of its relative error: the rounding of the Hurwitz determinant and of the
/// numerator, 8ε times the ratio of the sum of their terms' moduli to their modulus (their
/// cancellation), plus the rounding of the quotient.
#[derive(Clone, Copy, Debug)]
pub struct I4 {
    a: [f64; 5],
    /// 2 a₀ a₄ H, H the Hurwitz determinant a₁a₂a₃ − a₀a₃² − a₁²a₄.
    denominator: f64,
    /// Cancellation ratio of H.
    kappa_h: f64,
    /// a₀a₁a₂ − a₀²a₃, a₀a₁a₄, a₀a₃a₄, a₂a₃a₄ − a₁a₄² and the moduli of their terms.
    m: [f64; 4],
    m_abs: [f64; 4],
}

impl I4 {
    /// The denominator A (ascending coefficients); `None` when it is not stable.
    pub fn new(a: [f64; 5]) -> Option<Self> {
        let [a0, a1, a2, a3, a4] = a;
        let h_terms = [a1 * a2 * a3, a0 * a3 * a3, a1 * a1 * a4];
        let hurwitz = h_terms[0] - h_terms[1] - h_terms[2];
        if !(a0 > 0.0 && a1 > 0.0 && a3 > 0.0 && a4 > 0.0 && hurwitz > 0.0) {
            return None;
        }
        let kappa_h = (h_terms[0] + h_terms[1] + h_terms[2]) / hurwitz;
        let (p, q) = (a0 * a1 * a2, a0 * a0 * a3);
        let (r, t) = (a2 * a3 * a4, a1 * a4 * a4);
        let m = [p - q, a0 * a1 * a4, a0 * a3 * a4, r - t];
        let m_abs = [p + q, m[1], m[2], r + t];
        Some(Self { a, denominator: 2.0 * a0 * a4 * hurwitz, kappa_h, m, m_abs })
    }

    /// I₄ of the numerator B (ascending coefficients) and its estimated relative error.
    pub fn of(&self, b: [f64; 4]) -> (f64, f64) {
        debug_assert!(self.a[4] > 0.0);
        let [b0, b1, b2, b3] = b;
        let c = [b3 * b3, b2 * b2 - 2.0 * b1 * b3, b1 * b1 - 2.0 * b0 * b2, b0 * b0];
        let c_abs = [b3 * b3, b2 * b2 + 2.0 * (b1 * b3).abs(), b1 * b1 + 2.0 * (b0 * b2).abs(), b0 * b0];
        let num = c[0] * self.m[0] + c[1] * self.m[1] + c[2] * self.m[2] + c[3] * self.m[3];
        let size: f64 = (0..4).map(|k| c_abs[k] * self.m_abs[k]).sum();
        let rel = 8.0 * f64::EPSILON * (self.kappa_h + size / num.abs() + 2.0);
        (num / self.denominator, if rel.is_finite() { rel } else { f64::INFINITY })
    }
}

/// Value of a real polynomial (ascending coefficients) at a complex point (Horner).
pub fn eval_complex(c: &[f64], s: C) -> C {
    c.iter().rev().fold(C::new(0.0, 0.0), |acc, &ci| acc * s + ci)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// 1/(s + a): ∫_{ω1}^{ω2} 1/(ω² + a²) dω = (atan(ω2/a) − atan(ω1/a))/a.
    #[test]
    fn first_order() {
        let a = 3.0;
        let r = band_integral(&[C::new(-a, 0.0)], &[1e-16], 1.0, (0.5, 40.0), |_| C::new(1.0, 0.0)).unwrap();
        assert_relative_eq!(r.value, ((40.0f64 / a).atan() - (0.5f64 / a).atan()) / a, max_relative = 1e-14);
        assert!(r.error < 1e-14 * r.value);
    }

    /// The full band [0, ∞): π/(2a) for 1/(s + a), and for the oscillator
    /// ∫₀^∞ ω_n⁴/((ω_n² − ω²)² + (2ζω_nω)²) dω = πω_n/(4ζ).
    #[test]
    fn full_band() {
        let a = 2.5;
        let r = band_integral(&[C::new(-a, 0.0)], &[1e-16], 1.0, (0.0, f64::INFINITY), |_| C::new(1.0, 0.0));
        assert_relative_eq!(r.unwrap().value, PI / (2.0 * a), max_relative = 1e-15);
        let (wn, zeta) = (9.0, 0.02);
        let p = C::new(-zeta * wn, wn * (1.0 - zeta * zeta).sqrt());
        let r = band_integral(&[p, p.conj()], &[1e-16; 2], 1.0, (0.0, f64::INFINITY), |_| C::new(wn * wn, 0.0));
        assert_relative_eq!(r.unwrap().value, PI * wn / (4.0 * zeta), max_relative = 1e-13);
    }

    /// A lightly damped oscillator ω_n²/(s² + 2ζω_n s + ω_n²) against adaptive quadrature,
    /// with the band edge on the resonance and ζ from 1e-4 to 1 (overdamped: two real poles).
    #[test]
    fn oscillator_against_quadrature() {
        let wn = 7.0;
        let mut ws = super::super::integrate::AdaptiveWorkspace::new(4000);
        for zeta in [1e-4, 1e-3, 0.05, 0.5, 0.999, 1.5] {
            let disc = C::new(zeta * zeta - 1.0, 0.0).sqrt() * wn;
            let (p1, p2) = (C::new(-zeta * wn, 0.0) + disc, C::new(-zeta * wn, 0.0) - disc);
            let poles = if p1.im == 0.0 { [p1, p2] } else { [p1, p1.conj()] };
            for (w1, w2) in [(0.1, 50.0), (wn, 30.0), (0.0, wn * 0.999)] {
                let exact = band_integral(&poles, &[1e-16, 1e-16], 1.0, (w1, w2), |_| C::new(wn * wn, 0.0)).unwrap();
                let h2 = |w: f64| wn.powi(4) / ((wn * wn - w * w).powi(2) + (2.0 * zeta * wn * w).powi(2));
                let breaks =
                    [wn * (1.0 - 4.0 * zeta), wn * (1.0 - zeta), wn, wn * (1.0 + zeta), wn * (1.0 + 4.0 * zeta)];
                let quad = ws.integrate(|w| [h2(w)], w1, w2, &breaks, 1e-13);
                assert!(quad.converged, "ζ = {zeta}");
                assert_relative_eq!(exact.value, quad.value[0], max_relative = 1e-11);
                // the estimate covers the true error and stays small (a band that stops ten
                // peak widths short of a ζ = 1e-4 resonance is a cancellation of 1e3)
                assert!(exact.error >= (exact.value - quad.value[0]).abs() - 1e-13 * exact.value);
                assert!(exact.error < 1e-10 * exact.value, "ζ = {zeta}: {exact:?}");
            }
        }
    }

    /// A filter prepared once gives the integral of the poles appended to the model's.
    #[test]
    fn filtered_equals_appended() {
        let sections = [([0.0, 0.0, 1.0], [4.0, 2.0]), ([900.0, 30.0, 0.0], [900.0, 40.0])];
        let model = [C::new(-0.5, 6.0), C::new(-0.5, -6.0), C::new(-3.0, 0.0), C::new(-40.0, 0.0)];
        let acc = [1e-15; 4];
        let products = |s: C| [s * s * (-1.0) * 49.0, C::new(7.0, 0.0) * (s * s + 3.0)];
        for band in [(0.3, 50.0), (0.0, f64::INFINITY), (6.0, 6.5)] {
            let filter = Filter::new(&sections, band);
            let got =
                band_integrals_filtered(&model, &acc, 2.0, &filter, &[true, true], &[true, true], products).unwrap();
            let plain =
                band_integrals_filtered(&model, &acc, 2.0, &filter, &[true, true], &[false, false], products).unwrap();
            let direct = band_integrals(&model, &acc, 2.0, band, &[true, true], products).unwrap();
            for (p, d) in plain.iter().zip(direct) {
                assert_eq!(p.value.to_bits(), d.value.to_bits(), "unweighted: the plain integral");
            }
            let mut all = model.to_vec();
            all.extend_from_slice(&filter.poles);
            let all_acc = vec![1e-15; all.len()];
            let weighted = |s: C| {
                let w: C = sections
                    .iter()
                    .map(|&([b0, b1, b2], _)| {
                        let x = s * s;
                        (x * b2 + b0) * (x * b2 + b0) - x * (b1 * b1)
                    })
                    .product();
                products(s).map(|v| v * w)
            };
            let want = band_integrals(&all, &all_acc, 2.0, band, &[true, true], weighted).unwrap();
            for (g, w) in got.iter().zip(want) {
                assert_relative_eq!(g.value, w.value, max_relative = 1e-12);
                assert!(g.error > 0.0 && g.error < 1e-10 * g.value.abs());
            }
        }
    }

    /// I₄ of a known case: 1/((s + 1)⁴) has (1/2π)∫ 1/(1 + ω²)⁴ dω = 5/32; and its prepared
    /// form agrees.
    #[test]
    fn i4_of_a_quadruple_pole() {
        let (b, a) = ([1.0, 0.0, 0.0, 0.0], [1.0, 4.0, 6.0, 4.0, 1.0]);
        assert_relative_eq!(i4(b, a).unwrap(), 5.0 / 32.0, max_relative = 1e-14);
        let (value, rel) = I4::new(a).unwrap().of(b);
        assert_relative_eq!(value, 5.0 / 32.0, max_relative = 1e-14);
        assert!(rel < 1e-14);
        assert!(i4(b, [1.0, -4.0, 6.0, 4.0, 1.0]).is_none());
    }

    /// Close poles cancel, and the estimate says so.
    #[test]
    fn coalescing_poles_raise_the_estimate() {
        let p = C::new(-0.3, 5.0);
        let q = C::new(-0.3, 5.0 + 1e-7);
        let poles = [p, p.conj(), q, q.conj()];
        let one = |_| C::new(1.0, 0.0);
        let r = band_integral(&poles, &[1e-15; 4], 1.0, (0.1, 20.0), one).unwrap();
        assert!(r.error > 1e-6 * r.value.abs(), "{r:?}");
        let equal = [p, p.conj(), p, p.conj()];
        assert_eq!(band_integral(&equal, &[1e-15; 4], 1.0, (0.1, 20.0), one).unwrap_err(), PoleError::Degenerate);
        let axis = [C::new(0.0, 1.0), C::new(0.0, -1.0)];
        assert_eq!(band_integral(&axis, &[0.0; 2], 1.0, (0.1, 2.0), one).unwrap_err(), PoleError::Unstable);
    }
}
