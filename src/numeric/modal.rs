//! Frequency responses by modal superposition. A linear system ẋ = Ax + Bh, y = Cx + Dh
//! whose A = VΛV⁻¹ is diagonalisable has the gains
//!
//! ```text
//! H(iω) = D + Σ_k r_k / (iω − λ_k),   r_k = (C v_k)(V⁻¹B)_k,
//! ```
//!
//! one term per eigenvalue, prepared once per system, so that a gain costs a few real
//! multiplications per mode instead of a complex linear solve. For a real system a complex
//! pair λ, λ̄ has conjugate residues r, r̄ and the pair sums to
//! (α + iωβ)/(|λ|² − ω² − 2iω Re λ) with α = −2 Re(r λ̄), β = 2 Re r; a real eigenvalue
//! gives r/(iω − λ) with r real. [`ModalSum`] stores every term in this one form.
//!
//! The residues are only as good as the eigenvectors' conditioning: near a defective
//! eigenvalue (two modes coalescing) they grow without bound and cancel. The builder of a
//! model's sum checks that (with [`ModalSum::deviation`] against the model's direct solve
//! among others) and the model keeps its direct solve when the sum cannot be trusted.

use nalgebra::Complex;

type C = Complex<f64>;

/// Most terms a [`ModalSum`] holds (a state space of at most this dimension).
pub const MAX_TERMS: usize = 8;

/// The gains of `E` input–output pairs of one real system, as a sum over its modes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModalSum<const E: usize> {
    n: usize,
    /// The denominator of each term, d₀ − d₂ω² + i d₁ω.
    d: [[f64; 3]; MAX_TERMS],
    /// The numerator of each term, α + iωβ, per pair, as (α, α) and (−β, β): a gain's real
    /// and imaginary parts are then updated together, two lanes of one vector operation.
    alpha: [[[f64; 2]; E]; MAX_TERMS],
    beta: [[[f64; 2]; E]; MAX_TERMS],
    /// The direct feedthrough D.
    feed: [f64; E],
}

impl<const E: usize> ModalSum<E> {
    /// A sum with no modes and the real feedthrough `feed`.
    pub fn new(feed: [f64; E]) -> Self {
        Self {
            n: 0,
            d: [[0.0; 3]; MAX_TERMS],
            alpha: [[[0.0; 2]; E]; MAX_TERMS],
            beta: [[[0.0; 2]; E]; MAX_TERMS],
            feed,
        }
    }

    /// Adds the term of eigenvalue λ with the residues r: with Im λ > 0 for the pair λ, λ̄
    /// (the conjugate's residues r̄); with Im λ = 0 a real mode (Re r used). Eigenvalues with
    /// Im λ < 0 are the conjugates of others and are skipped.
    ///
    /// # Panics
    /// Beyond [`MAX_TERMS`] terms.
    pub fn push(&mut self, lambda: C, residue: &[C; E]) {
        if lambda.im < 0.0 {
            return;
        }
        assert!(self.n < MAX_TERMS, "more than {MAX_TERMS} modal terms");
        let t = self.n;
        if lambda.im > 0.0 {
            self.d[t] = [lambda.norm_sqr(), -2.0 * lambda.re, 1.0];
            for (e, r) in residue.iter().enumerate() {
                let (alpha, beta) = (-2.0 * (r.re * lambda.re + r.im * lambda.im), 2.0 * r.re);
                self.alpha[t][e] = [alpha, alpha];
                self.beta[t][e] = [-beta, beta];
            }
        } else {
            self.d[t] = [-lambda.re, 1.0, 0.0];
            for (e, r) in residue.iter().enumerate() {
                self.alpha[t][e] = [r.re; 2];
                self.beta[t][e] = [0.0; 2];
            }
        }
        self.n += 1;
    }

    /// The gains at ω [rad/s] (NaN at an undamped mode's frequency, as a direct solve).
    #[inline]
    pub fn eval(&self, omega: f64) -> [C; E] {
        let mut acc: [[f64; 2]; E] = std::array::from_fn(|e| [self.feed[e], 0.0]);
        let x = omega * omega;
        for t in 0..self.n.min(MAX_TERMS) {
            let [d0, d1, d2] = self.d[t];
            let (dr, di) = (d0 - d2 * x, d1 * omega);
            let scale = 1.0 / (dr * dr + di * di);
            // 1/D = g, and ω/D for the β part: (α + iωβ)g = αg + β(−ω Im g, ω Re g)
            let (gr, gi) = (dr * scale, -di * scale);
            let (g, wg) = ([gr, gi], [omega * gi, omega * gr]);
            accumulate(&mut acc, &self.alpha[t], &self.beta[t], g, wg);
        }
        acc.map(|[re, im]| C::new(re, im))
    }

    /// The largest deviation of the sum from `direct` at the frequencies `omegas`, for gains
    /// that are `inputs` groups of E/inputs outputs each (entry o + g·E/inputs is output o's
    /// gain to input g): per output and frequency, Σ_g |m − d| relative to Σ_g |d| (the
    /// largest the output can reach however its inputs are phased or delayed; the moduli
    /// bounded from above and below, |Re| + |Im| and max(|Re|, |Im|)), floored at
    /// 10⁻³ of that sum's largest over `omegas` (a zero of one output does not count as a
    /// deviation). +∞ when a direct gain is not finite.
    ///
    /// # Panics
    /// With more than 32 frequencies, or `inputs` not a divisor of E.
    pub fn deviation(&self, direct: impl Fn(f64) -> [C; E], omegas: &[f64], inputs: usize) -> f64 {
        assert!(omegas.len() <= 32, "at most 32 check frequencies");
        assert!(inputs > 0 && E.is_multiple_of(inputs), "{inputs} inputs do not divide {E} gains");
        let outputs = E / inputs;
        // per frequency and output: (Σ|d|, Σ|m − d|); the first `outputs` slots used
        let mut sums = [[[0.0f64; 2]; E]; 32];
        let mut scale = [0.0f64; E];
        for (slot, &omega) in sums.iter_mut().zip(omegas) {
            let (d, m) = (direct(omega), self.eval(omega));
            for e in 0..E {
                if !(d[e].re.is_finite() && d[e].im.is_finite()) {
                    return f64::INFINITY;
                }
                // moduli bounded without a square root, the ratio overestimated (at most 2×)
                let diff = m[e] - d[e];
                slot[e % outputs][0] += d[e].re.abs().max(d[e].im.abs());
                slot[e % outputs][1] += diff.re.abs() + diff.im.abs();
            }
            for o in 0..outputs {
                scale[o] = scale[o].max(slot[o][0]);
            }
        }
        let mut worst = 0.0f64;
        for slot in &sums[..omegas.len()] {
            for o in 0..outputs {
                let [size, diff] = slot[o];
                let floor = size.max(1e-3 * scale[o]);
                if diff > 0.0 {
                    worst = worst.max(if floor > 0.0 { diff / floor } else { f64::INFINITY });
                }
            }
        }
        if worst.is_nan() { f64::INFINITY } else { worst }
    }
}

/// acc_e += a_e g + b_e w, lane by lane (real and imaginary part): two-lane SSE2 vectors on
/// x86-64 (its baseline, no detection needed), the same operations in the same order (no
/// fused multiply-add) elsewhere, so the result is the same bit for bit.
#[inline(always)]
fn accumulate<const E: usize>(acc: &mut [[f64; 2]; E], a: &[[f64; 2]; E], b: &[[f64; 2]; E], g: [f64; 2], w: [f64; 2]) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_add_pd, _mm_loadu_pd, _mm_mul_pd, _mm_storeu_pd};
        // SAFETY: SSE2 is part of the x86-64 baseline; every pointer is to a [f64; 2].
        unsafe {
            let (g, w) = (_mm_loadu_pd(g.as_ptr()), _mm_loadu_pd(w.as_ptr()));
            for e in 0..E {
                let term =
                    _mm_add_pd(_mm_mul_pd(_mm_loadu_pd(a[e].as_ptr()), g), _mm_mul_pd(_mm_loadu_pd(b[e].as_ptr()), w));
                _mm_storeu_pd(acc[e].as_mut_ptr(), _mm_add_pd(_mm_loadu_pd(acc[e].as_ptr()), term));
            }
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    for e in 0..E {
        for lane in 0..2 {
            acc[e][lane] += a[e][lane] * g[lane] + b[e][lane] * w[lane];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One oscillator x″ + 2ζω₀x′ + ω₀²x = h as a pair and as two real modes (overdamped):
    /// the sum is 1/(ω₀² − ω² + 2iζω₀ω) either way.
    #[test]
    fn oscillator_as_a_pair_and_as_two_real_modes() {
        for zeta in [0.003, 0.3, 1.7] {
            let w0: f64 = 7.0;
            // eigenvalues of [[0, 1], [−ω₀², −2ζω₀]]: −ζω₀ ± ω₀√(ζ² − 1)
            let disc = C::new(zeta * zeta - 1.0, 0.0).sqrt() * w0;
            let (l1, l2) = (C::new(-zeta * w0, 0.0) + disc, C::new(-zeta * w0, 0.0) - disc);
            // x = 1/((s − λ₁)(s − λ₂)): residues 1/(λ₁ − λ₂) and 1/(λ₂ − λ₁)
            let mut sum = ModalSum::<1>::new([0.0]);
            sum.push(l1, &[(l1 - l2).inv()]);
            sum.push(l2, &[(l2 - l1).inv()]);
            for omega in [0.0, 1.0, w0, 30.0] {
                let want = C::new(w0 * w0 - omega * omega, 2.0 * zeta * w0 * omega).inv();
                let got = sum.eval(omega)[0];
                assert!((got - want).norm() <= 1e-13 * want.norm(), "ζ {zeta}, ω {omega}: {got} vs {want}");
            }
            let direct = |omega: f64| [C::new(w0 * w0 - omega * omega, 2.0 * zeta * w0 * omega).inv()];
            assert!(sum.deviation(direct, &[0.5, w0, 20.0], 1) < 1e-12);
        }
    }

    /// The deviation sees a wrong residue, and a feedthrough is added as it is.
    #[test]
    fn deviation_sees_a_wrong_sum() {
        let l = C::new(-0.5, 4.0);
        let r = C::new(0.2, -1.0);
        let mut sum = ModalSum::<1>::new([3.0]);
        sum.push(l, &[r]);
        sum.push(l.conj(), &[r.conj()]);
        let exact = |omega: f64| {
            let s = C::new(0.0, omega);
            [C::new(3.0, 0.0) + r / (s - l) + r.conj() / (s - l.conj())]
        };
        assert!(sum.deviation(exact, &[0.1, 4.0, 9.0], 1) < 1e-14);
        let off = |omega: f64| [exact(omega)[0] * 1.001];
        assert!(sum.deviation(off, &[0.1, 4.0, 9.0], 1) > 5e-4);
        let nan = |_: f64| [C::new(f64::NAN, 0.0)];
        assert!(sum.deviation(nan, &[1.0], 1).is_infinite());
    }
}
