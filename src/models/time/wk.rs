//! The ISO 2631-1 Wk cascade of the seat acceleration, propagated exactly outside the
//! Runge–Kutta steps.
//!
//! Wk is linear and time-invariant, and within one step of the integrator its input, the
//! seat acceleration a(t), is a polynomial: the quartic through its values at the step's five
//! Lobatto nodes ([`LOBATTO`]). The filter's response to a polynomial is the sum of its
//! Taylor series, which this module sums to round-off: over a piece of length h the
//! coefficients of section s, in the scaled states p = ω²x₁, r = ωx₂ of its controllable form
//! (so that its matrix ω[[0, 1], [−1, −q]] has norm of order ω, q = a₁/ω), follow
//!
//! P_{k+1} = hω R_k / (k+1),  R_{k+1} = hω (U_k − P_k − q R_k) / (k+1),
//! Y_k = c_p P_k + c_r R_k + b₂ U_k,
//!
//! with U the section's input series (a's for the first, the previous section's Y for the
//! others). A step is cut into pieces with ρh ≤ [`MAX_RHO_H`] (ρ the largest ω of the
//! cascade, that of the 100 Hz low-pass), so that the integrator's longest step is one piece:
//! after the input's degree the terms fall as (ρh)^k/k!, and the series stops when they are
//! below [`EPSILON`] of every section's state.
//! The weighted acceleration a_w is then a polynomial on each piece, and its integrals
//! (∫a_w², ∫a_w⁴) are taken by [`GAUSS`] quadrature on it. Nothing of Wk enters the
//! integrator's error control: the car's states are controlled, a(t) follows from them, and
//! a_w is exact for the interpolated a(t).

use crate::road::iso2631::SECTIONS;

/// Degree of the input polynomial on a step (the quartic through the five Lobatto nodes).
pub const INPUT_DEGREE: usize = 4;
/// Longest piece, as ρh: a step of the integrator's longest (4 ms) is one piece.
pub const MAX_RHO_H: f64 = 2.6;
/// Most Taylor terms of a piece: after the input's degree they fall at least as (ρh)^j/j!,
/// below [`EPSILON`] within 29 of them for ρh ≤ [`MAX_RHO_H`].
pub const MAX_TERMS: usize = 36;
/// A piece's series stops when the last term of every section's state is this small against
/// the sum so far.
pub const EPSILON: f64 = 1e-17;
/// The five Gauss–Lobatto nodes on [0, 1]: 0, (1 ∓ √(3/7))/2, 1/2, 1.
pub const LOBATTO: [f64; 5] = [0.0, 0.172_673_164_646_011_46, 0.5, 0.827_326_835_353_988_5, 1.0];
/// Their weights: exact for polynomials of degree 7.
pub const LOBATTO_WEIGHTS: [f64; 5] = [1.0 / 20.0, 49.0 / 180.0, 16.0 / 45.0, 49.0 / 180.0, 1.0 / 20.0];
/// Eight-point Gauss–Legendre nodes and weights on [0, 1]: exact for degree 15.
pub const GAUSS: [(f64, f64); 8] = [
    (0.019_855_071_751_231_912, 0.050_614_268_145_188_53),
    (0.101_666_761_293_186_64, 0.111_190_517_226_687_21),
    (0.237_233_795_041_835_5, 0.156_853_322_938_943_44),
    (0.408_282_678_752_175_1, 0.181_341_891_689_180_83),
    (0.591_717_321_247_824_8, 0.181_341_891_689_180_83),
    (0.762_766_204_958_164_5, 0.156_853_322_938_943_44),
    (0.898_333_238_706_813_4, 0.111_190_517_226_687_21),
    (0.980_144_928_248_768_1, 0.050_614_268_145_188_53),
];

/// One section in scaled form: ω, q = a₁/ω, and the output's weights c_p, c_r, b₂.
#[derive(Clone, Copy, Debug)]
struct Scaled {
    omega: f64,
    q: f64,
    cp: f64,
    cr: f64,
    b2: f64,
}

/// The sections in scaled form, slowest first: the product is the same in any order, and in
/// this one a section's series ends within a few terms of the input's degree, except the
/// last's (see [`WkFilter::piece`]).
fn scaled() -> [Scaled; 4] {
    let mut sections = SECTIONS.map(|s| {
        let omega = s.a[0].sqrt();
        Scaled {
            omega,
            q: s.a[1] / omega,
            cp: (s.b[0] - s.b[2] * s.a[0]) / s.a[0],
            cr: (s.b[1] - s.b[2] * s.a[1]) / omega,
            b2: s.b[2],
        }
    });
    sections.sort_by(|a, b| a.omega.total_cmp(&b.omega));
    sections
}

/// a_w on one piece of a step: a polynomial in σ ∈ [0, 1] over step fractions
/// [from, to].
#[derive(Clone, Copy, Debug)]
pub struct Piece<'a> {
    /// Step fraction where the piece starts.
    pub from: f64,
    /// Step fraction where it ends.
    pub to: f64,
    /// a_w = Σ `coeffs[k]` σ^k.
    pub coeffs: &'a [f64],
}

impl Piece<'_> {
    /// a_w at step fraction θ in [from, to].
    pub fn at(&self, theta: f64) -> f64 {
        let sigma = if self.to > self.from { (theta - self.from) / (self.to - self.from) } else { 0.0 };
        crate::numeric::poly::eval(self.coeffs, sigma)
    }

    /// a_w at the [`GAUSS`] nodes of [0, s]: Horner's rule for the eight at once (the same
    /// operations as [`Piece::at`] for each, interleaved so that they vectorise).
    fn at_gauss(&self, s: f64) -> [f64; GAUSS.len()] {
        let x = GAUSS.map(|(x, _)| s * x);
        let mut acc = [0.0; GAUSS.len()];
        for &c in self.coeffs.iter().rev() {
            for (a, &x) in acc.iter_mut().zip(&x) {
                *a = *a * x + c;
            }
        }
        acc
    }

    /// ∫ a_w² dσ over σ ∈ [0, s] (multiply by the piece's duration for time).
    pub fn square(&self, s: f64) -> f64 {
        self.at_gauss(s).iter().zip(&GAUSS).map(|(&a, &(_, w))| w * s * a.powi(2)).sum()
    }

    /// ∫ a_w² dσ and ∫ a_w⁴ dσ over the piece, and the largest |a_w| on it if it exceeds
    /// `best` (else `best`): [`abs_max_above`] on the Gauss nodes and the ends.
    pub fn scan(&self, best: f64) -> (f64, f64, f64) {
        let mut samples = [(0.0, 0.0); GAUSS.len() + 2];
        let (mut two, mut four) = (0.0, 0.0);
        for ((sample, &(x, w)), a) in samples.iter_mut().zip(&GAUSS).zip(self.at_gauss(1.0)) {
            let a2 = a * a;
            two += w * a2;
            four += w * a2 * a2;
            *sample = (x, a);
        }
        samples[GAUSS.len()] = (0.0, self.coeffs[0]);
        samples[GAUSS.len() + 1] = (1.0, self.coeffs.iter().sum());
        (two, four, abs_max_above(self.coeffs, &samples, best))
    }
}

/// The largest |p(σ)| on [0, 1] if the largest of the `samples` (σ, p(σ)) exceeds `best`,
/// refined from that sample by Newton's method on p′ (a step leaving [0, 1] ends it); else
/// `best`. The result is always a value of |p| on [0, 1], so never above the true maximum.
pub fn abs_max_above(coeffs: &[f64], samples: &[(f64, f64)], best: f64) -> f64 {
    let (mut x, value) = samples.iter().fold((0.0, 0.0f64), |m, &(x, v)| if v.abs() > m.1.abs() { (x, v) } else { m });
    if value.abs() <= best {
        return best;
    }
    let n = coeffs.len();
    if n < 3 {
        return value.abs();
    }
    let mut slope = [0.0; MAX_TERMS];
    for (k, d) in slope[..n - 1].iter_mut().enumerate() {
        *d = (k + 1) as f64 * coeffs[k + 1];
    }
    let mut refined = value.abs();
    for _ in 0..8 {
        let (d1, d2) = crate::numeric::poly::eval_with_derivative(&slope[..n - 1], x);
        let next = x - d1 / d2;
        if !(0.0..=1.0).contains(&next) {
            break;
        }
        x = next;
        refined = refined.max(crate::numeric::poly::eval(coeffs, x).abs());
        if (d1 / d2).abs() < 1e-14 {
            break;
        }
    }
    refined
}

/// The cascade's state between steps.
#[derive(Clone, Debug)]
pub struct WkFilter {
    sections: [Scaled; 4],
    rho: f64,
    /// (p, r) of each section.
    state: [[f64; 2]; 4],
    coeffs: [f64; MAX_TERMS],
}

impl Default for WkFilter {
    fn default() -> Self {
        Self::new()
    }
}

impl WkFilter {
    /// At rest.
    pub fn new() -> Self {
        let sections = scaled();
        let rho = sections.iter().fold(0f64, |m, s| m.max(s.omega));
        Self { sections, rho, state: [[0.0; 2]; 4], coeffs: [0.0; MAX_TERMS] }
    }

    /// Back at rest.
    pub fn reset(&mut self) {
        self.state = [[0.0; 2]; 4];
    }

    /// Advances over a step of `h` seconds whose input is a(θ) = Σ `input[k]` θ^k, θ ∈ [0, 1],
    /// handing `visit` the output on each piece of the step in turn.
    pub fn advance(&mut self, h: f64, input: &[f64; INPUT_DEGREE + 1], mut visit: impl FnMut(&Piece)) {
        let pieces = (self.rho * h / MAX_RHO_H).ceil().max(1.0);
        let n = pieces as usize;
        let width = 1.0 / pieces;
        for j in 0..n {
            let from = j as f64 * width;
            let to = if j + 1 == n { 1.0 } else { from + width };
            let u = rebase(input, from, to - from);
            let len = self.piece(h * (to - from), &u);
            visit(&Piece { from, to, coeffs: &self.coeffs[..len] });
        }
    }

    /// Sums the Taylor series over one piece of `h` seconds with input Σ u[k] σ^k: the
    /// output's coefficients into `self.coeffs`, the state to the piece's end. Returns the
    /// number of coefficients.
    ///
    /// Beyond the input's degree a section whose last term is below [`EPSILON`] of its sum,
    /// after every section before it, is done: its further terms, and so its output's, are
    /// dropped, and the loop runs on the later sections only.
    fn piece(&mut self, h: f64, u: &[f64; INPUT_DEGREE + 1]) -> usize {
        let mut current = self.state;
        let mut end = self.state;
        let h_omega = self.sections.map(|s| h * s.omega);
        // the sections before `first` are done
        let mut first = 0;
        for k in 0..MAX_TERMS {
            let mut input = if first == 0 { u.get(k).copied().unwrap_or(0.0) } else { 0.0 };
            let inverse = 1.0 / (k + 1) as f64;
            for s in first..4 {
                let sec = &self.sections[s];
                let [p, r] = current[s];
                let y = sec.cp * p + sec.cr * r + sec.b2 * input;
                let g = h_omega[s] * inverse;
                let term = [g * r, g * (input - p - sec.q * r)];
                current[s] = term;
                end[s][0] += term[0];
                end[s][1] += term[1];
                input = y;
            }
            self.coeffs[k] = input;
            while k >= INPUT_DEGREE
                && first < 4
                && current[first][0].abs() + current[first][1].abs()
                    <= EPSILON * (end[first][0].abs() + end[first][1].abs())
            {
                first += 1;
            }
            if first == 4 {
                self.state = end;
                return k + 1;
            }
        }
        // not reached for ρh ≤ MAX_RHO_H (see MAX_TERMS)
        self.state = end;
        MAX_TERMS
    }
}

/// The coefficients in σ of Σ c[k] θ^k at θ = from + width·σ.
fn rebase(c: &[f64; INPUT_DEGREE + 1], from: f64, width: f64) -> [f64; INPUT_DEGREE + 1] {
    // Horner in θ = from + width σ, on polynomials in σ
    let mut out = [0.0; INPUT_DEGREE + 1];
    for &ck in c.iter().rev() {
        for j in (1..=INPUT_DEGREE).rev() {
            out[j] = out[j] * from + out[j - 1] * width;
        }
        out[0] = out[0] * from + ck;
    }
    out
}

/// The monomial coefficients of the quartic through `values` at the [`LOBATTO`] nodes
/// (Newton's divided differences, expanded).
pub fn quartic_through(values: &[f64; 5]) -> [f64; INPUT_DEGREE + 1] {
    let x = LOBATTO;
    let mut d = *values;
    for level in 1..5 {
        for i in (level..5).rev() {
            d[i] = (d[i] - d[i - 1]) / (x[i] - x[i - level]);
        }
    }
    // p = d0 + (θ − x0)(d1 + (θ − x1)(d2 + (θ − x2)(d3 + (θ − x3) d4)))
    let mut p = [0.0; INPUT_DEGREE + 1];
    p[0] = d[4];
    for k in (0..4).rev() {
        for j in (1..=INPUT_DEGREE).rev() {
            p[j] = p[j - 1] - x[k] * p[j];
        }
        p[0] = d[k] - x[k] * p[0];
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::state_space::Section;
    use crate::road::iso2631::wk;
    use nalgebra::{DMatrix, DVector};

    /// The sections of [`SECTIONS`] in the filter's order (by ω).
    fn in_filter_order(f: &WkFilter) -> [Section; 4] {
        f.sections.map(|s| {
            *SECTIONS.iter().find(|x| (x.a[0].sqrt() - s.omega).abs() <= 1e-12 * s.omega).expect("a section of Wk")
        })
    }

    /// The quadrature rules are what they say: Gauss exact to degree 15 and not 16, Lobatto
    /// to 7 and not 8, their nodes the roots they are.
    #[test]
    fn rules_are_exact_to_their_degree() {
        for d in 0..=16 {
            let gauss: f64 = GAUSS.iter().map(|&(x, w)| w * x.powi(d)).sum();
            let lobatto: f64 = LOBATTO.iter().zip(LOBATTO_WEIGHTS).map(|(&x, w)| w * x.powi(d)).sum();
            let exact = 1.0 / (d + 1) as f64;
            assert_eq!((gauss - exact).abs() < 1e-15, d <= 15, "Gauss, degree {d}");
            assert_eq!((lobatto - exact).abs() < 1e-15, d <= 7, "Lobatto, degree {d}");
        }
        let s = (3.0f64 / 7.0).sqrt() / 2.0;
        assert!((LOBATTO[1] - (0.5 - s)).abs() < 1e-16 && (LOBATTO[3] - (0.5 + s)).abs() < 1e-16);
    }

    /// On the longest piece (a 4 ms step, ρh = [`MAX_RHO_H`]), driven hard (a 40 Hz sine,
    /// the cascade's state that of the steps before), Gauss's ∫a_w² and ∫a_w⁴ are a composite
    /// rule's of 32 cells on the same polynomial to 10⁻¹⁴ and 2·10⁻¹² (seen: 2.5·10⁻¹⁵ and
    /// 6·10⁻¹³): one piece a step loses nothing the tolerances can see. The first step from rest is left out: a_w grows there
    /// as t³ from 0 (Wk's relative degree), its ∫a_w⁴ off by 10⁻⁸ of its own tiny value.
    #[test]
    fn one_long_piece_is_integrated_to_round_off() {
        let h = MAX_RHO_H / WkFilter::new().rho;
        assert!((h - 4e-3).abs() < 2e-4, "the longest piece is the longest step: {h}");
        let w = std::f64::consts::TAU * 40.0;
        let mut filter = WkFilter::new();
        for i in 0..40 {
            let t0 = i as f64 * h;
            let input = quartic_through(&LOBATTO.map(|x| (w * (t0 + x * h)).sin()));
            filter.advance(h, &input, |piece| {
                assert_eq!((piece.from, piece.to), (0.0, 1.0), "one piece a step");
                assert!(piece.coeffs.len() > 20, "a long series: {}", piece.coeffs.len());
                let (two, four, _) = piece.scan(0.0);
                let cells = 32;
                let (mut two_ref, mut four_ref) = (0.0, 0.0);
                for c in 0..cells {
                    for &(x, g) in &GAUSS {
                        let a = piece.at((c as f64 + x) / cells as f64);
                        two_ref += g * a * a / cells as f64;
                        four_ref += g * a.powi(4) / cells as f64;
                    }
                }
                if i > 0 {
                    assert!((two - two_ref).abs() <= 1e-14 * two_ref, "step {i}: ∫a_w² {two} vs {two_ref}");
                    assert!((four - four_ref).abs() <= 2e-12 * four_ref, "step {i}: ∫a_w⁴ {four} vs {four_ref}");
                }
            });
        }
    }

    /// The quartic through five values is the quartic, and rebasing it onto a sub-interval
    /// evaluates the same.
    #[test]
    fn quartic_and_rebase() {
        let p = [0.3, -1.2, 2.5, 0.7, -3.1];
        let f = |t: f64| crate::numeric::poly::eval(&p, t);
        let got = quartic_through(&LOBATTO.map(f));
        for (g, w) in got.iter().zip(&p) {
            assert!((g - w).abs() < 1e-12, "{got:?} vs {p:?}");
        }
        let r = rebase(&p, 0.25, 0.5);
        for s in [0.0, 0.3, 1.0] {
            assert!((crate::numeric::poly::eval(&r, s) - f(0.25 + 0.5 * s)).abs() < 1e-13);
        }
    }

    /// The cascade as one state space in the controllable form of `Drive` (x₁' = x₂,
    /// x₂' = u − a₀x₁ − a₁x₂ per section), augmented with the input polynomial's generator,
    /// and its exact propagator over h by the matrix exponential: an independent reference.
    fn reference(sections: &[Section; 4], state: &DVector<f64>, h: f64, input: &[f64; 5]) -> (DVector<f64>, f64) {
        // states: 8 of the cascade, then z_k = h^k-scaled derivatives of the input, so that
        // u(τ) = Σ c_k (τ/h)^k is z_0 of the chain z_k' = (k+1) z_{k+1} / h
        let n = 8 + 5;
        let mut m = DMatrix::zeros(n, n);
        let mut out = DVector::zeros(n);
        // the input feeding section s, as a row over the states
        let mut feed = DVector::zeros(n);
        feed[8] = 1.0;
        for (s, sec) in sections.iter().enumerate() {
            let (i1, i2) = (2 * s, 2 * s + 1);
            m[(i1, i2)] = 1.0;
            for j in 0..n {
                m[(i2, j)] += feed[j];
            }
            m[(i2, i1)] -= sec.a[0];
            m[(i2, i2)] -= sec.a[1];
            let mut y = feed.clone() * sec.b[2];
            y[i1] += sec.b[0] - sec.b[2] * sec.a[0];
            y[i2] += sec.b[1] - sec.b[2] * sec.a[1];
            feed = y;
        }
        out.copy_from(&feed);
        for k in 0..4 {
            m[(8 + k, 8 + k + 1)] = (k + 1) as f64 / h;
        }
        let mut x = DVector::zeros(n);
        x.rows_mut(0, 8).copy_from(state);
        x.rows_mut(8, 5).copy_from(&DVector::from_column_slice(input));
        // the chain holds the Taylor coefficients of the input at the step's start
        let e = (m * h).exp();
        let end = e * x;
        (end.rows(0, 8).into_owned(), out.dot(&end))
    }

    /// The filter's output now, for an input of value `a` now.
    fn output(f: &WkFilter, a: f64) -> f64 {
        let mut input = a;
        for (sec, [p, r]) in f.sections.iter().zip(&f.state) {
            input = sec.cp * p + sec.cr * r + sec.b2 * input;
        }
        input
    }

    /// The filter's state as the controllable form's x₁, x₂, and back.
    fn unscaled(f: &WkFilter) -> DVector<f64> {
        DVector::from_iterator(
            8,
            f.state.iter().zip(&f.sections).flat_map(|(&[p, r], s)| [p / (s.omega * s.omega), r / s.omega]),
        )
    }
    fn scale(f: &WkFilter, x: &DVector<f64>) -> Vec<f64> {
        f.sections
            .iter()
            .enumerate()
            .flat_map(|(k, s)| [x[2 * k] * s.omega * s.omega, x[2 * k + 1] * s.omega])
            .collect()
    }

    /// Over steps of ρh from 0.01 to 6 (cut into pieces), from rest and from a state, with a
    /// quartic input, the filter's end state and output equal the matrix exponential's.
    #[test]
    fn steps_match_the_matrix_exponential() {
        let input = [0.8, -2.0, 5.0, 1.5, -4.0];
        for h in [1.6e-5, 4e-4, 1.6e-3, 4e-3, 1e-2] {
            let mut f = WkFilter::new();
            // two steps: the second starts from the first's state
            let mut outputs = Vec::new();
            for _ in 0..2 {
                let before = unscaled(&f);
                let mut last = f64::NAN;
                f.advance(h, &input, |piece| last = piece.at(piece.to));
                let (want_state, want_out) = reference(&in_filter_order(&f), &before, h, &input);
                // in the scaled states, whose sizes are those of the sections' signals
                let want = scale(&f, &want_state);
                let got: Vec<f64> = f.state.iter().flatten().copied().collect();
                let size = want.iter().fold(1e-300f64, |m, x| m.max(x.abs()));
                for i in 0..8 {
                    assert!((got[i] - want[i]).abs() <= 1e-12 * size, "h {h}, state {i}: {} vs {}", got[i], want[i]);
                }
                let a1: f64 = input.iter().sum();
                // against the signals' size: a_w is a small difference of the states after a
                // short step from rest (Wk's relative degree is 3)
                let (out, end) = (output(&f, a1), last);
                assert!((out - want_out).abs() <= 1e-12 * size, "h {h}: output {out} vs {want_out}");
                assert!((end - want_out).abs() <= 1e-12 * size, "h {h}: the last piece's end {end} vs {want_out}");
                outputs.push(want_out);
            }
            // the second step starts from the first's state, not from rest
            assert!((outputs[1] - outputs[0]).abs() > 1e-3 * outputs[0].abs());
            // the cascade's order is the filter's choice: the output from rest is that of
            // Wk's own order
            let (_, own) = reference(&SECTIONS, &DVector::zeros(8), h, &input);
            let (_, ordered) = reference(&in_filter_order(&f), &DVector::zeros(8), h, &input);
            let amplitude = input.iter().fold(0f64, |m, x| m.max(x.abs()));
            assert!((own - ordered).abs() <= 1e-12 * amplitude, "h {h}: {own} vs {ordered}");
        }
    }

    /// Driven by a sine sampled at the Lobatto nodes of steps of 0.5 ms, the steady output's
    /// amplitude is |Wk(f)| of the frequency domain, and ∫a_w² over whole periods is |Wk|²/2.
    #[test]
    fn sines_come_out_weighted_by_wk() {
        for f in [0.5, 2.0, 6.3, 16.0, 63.0] {
            let w = std::f64::consts::TAU * f;
            // a whole number of steps of at most 0.5 ms per period
            let per_period = (1.0 / (f * 5e-4)).ceil();
            let h = 1.0 / (f * per_period);
            let mut filter = WkFilter::new();
            // settle 40 s (the 0.4 Hz high-pass decays in a few seconds), then measure whole
            // periods over about 2 s
            let periods = (2.0 * f).ceil();
            let settle = (40.0 * f).ceil() as usize * per_period as usize;
            let measure = periods as usize * per_period as usize;
            let (mut peak, mut square) = (0f64, 0.0);
            for i in 0..settle + measure {
                let t0 = i as f64 * h;
                let input = quartic_through(&LOBATTO.map(|x| (w * (t0 + x * h)).sin()));
                filter.advance(h, &input, |piece| {
                    if i >= settle {
                        let node = |x: f64| piece.at(piece.from + x * (piece.to - piece.from)).abs();
                        peak = LOBATTO.iter().fold(peak, |m, &x| m.max(node(x)));
                        square += piece.square(1.0) * h * (piece.to - piece.from);
                    }
                });
            }
            let gain = wk(f).norm();
            assert!((peak - gain).abs() < 2e-3 * gain, "{f} Hz: peak {peak} vs |Wk| {gain}");
            let rms = (square / (periods / f)).sqrt();
            let want = gain / 2f64.sqrt();
            assert!((rms - want).abs() < 1e-6 * want, "{f} Hz: rms {rms} vs {want}");
        }
    }
}
