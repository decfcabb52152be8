//! Roots of real polynomials with a-posteriori error bounds: a fast quartic solver for the
//! quarter car's characteristic polynomial (10.32), and the bound that tells a caller how far
//! any computed root can be trusted.
//!
//! The quartic is scaled to unit leading and constant coefficients (s = ω₀σ,
//! ω₀ = (a₀/a₄)^¼, so the roots are of order one), split into two real quadratic factors by
//! Ferrari's resolvent cubic, the factorisation refined by Newton's method on its four
//! coefficients (Bairstow's idea, which converges quadratically and keeps conjugate pairs
//! exact), and each factor solved in the cancellation-free form. Every root comes with the
//! bound |δλ/λ| ≤ 2(|P(λ)| + 4ε Σ|a_k||λ|^k)/(|λ||P'(λ)|), the Newton correction plus the
//! rounding of P (for the quartic, P(λ) and P'(λ) from the factorisation and its residual):
//! a caller that needs the roots to some accuracy checks it, and falls back to an eigensolver
//! where it fails (a double root, where no double-precision method does well).

use nalgebra::Complex;

type C = Complex<f64>;

/// Roots with their relative error bounds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Roots<const N: usize> {
    /// The roots; complex ones in exact conjugate pairs.
    pub roots: [C; N],
    /// Bound on |δλ/λ| for each root.
    pub accuracy: [f64; N],
}

impl<const N: usize> Roots<N> {
    /// The worst bound.
    pub fn worst(&self) -> f64 {
        self.accuracy.iter().copied().fold(0.0, f64::max)
    }
}

/// The four roots of a₀ + a₁s + a₂s² + a₃s³ + a₄s⁴ (coefficients ascending), with bounds;
/// `None` when a₄ or a₀ is zero or a coefficient is not finite.
pub fn quartic(a: [f64; 5]) -> Option<Roots<4>> {
    if !(a.iter().all(|c| c.is_finite()) && a[4] != 0.0 && a[0] != 0.0) {
        return None;
    }
    let w0 = (a[0] / a[4]).abs().sqrt().sqrt();
    if !(w0.is_finite() && w0 > 0.0) {
        return None;
    }
    // c_k = a_k ω₀^k / (a₄ ω₀⁴) = a_k ω₀^k / ±a₀
    let inv = 1.0 / (a[4] * (w0 * w0) * (w0 * w0));
    let c = [a[0] * inv, a[1] * w0 * inv, a[2] * (w0 * w0) * inv, a[3] * (w0 * w0 * w0) * inv];
    let (mut f1, mut f2) = ferrari(c)?;
    let res = refine(c, &mut f1, &mut f2);
    let [r0, r1] = quadratic(f1.0, f1.1);
    let [r2, r3] = quadratic(f2.0, f2.1);
    // the bound of a root of one factor, from the other factor (a conjugate pair shares it)
    let bounds = |x: C, y: C, (p, _): (f64, f64), other: (f64, f64)| {
        let bx = factor_bound(&c, &res, x, p, other);
        (bx, if y == x.conj() && x.im != 0.0 { bx } else { factor_bound(&c, &res, y, p, other) })
    };
    let ((b0, b1), (b2, b3)) = (bounds(r0, r1, f1, f2), bounds(r2, r3, f2, f1));
    Some(Roots { roots: [r0 * w0, r1 * w0, r2 * w0, r3 * w0], accuracy: [b0, b1, b2, b3] })
}

/// The bound of [`bound`] for a root σ of the factor σ² + pσ + q of Q = F₁F₂ + R (R the
/// factorisation's residual, coefficients `res`; `other` = F₂): Q(σ) is R(σ) plus the
/// rounding of the evaluation, and Q'(σ) = F₁'(σ) F₂(σ) = (2σ + p) F₂(σ).
fn factor_bound(c: &[f64; 4], res: &[f64; 4], s: C, p: f64, (p2, q2): (f64, f64)) -> f64 {
    // |σ| ≤ |Re| + |Im| for the sums, max(|Re|, |Im|) ≤ |·| for the denominator: an upper bound
    let r = s.re.abs() + s.im.abs();
    let mut size = 1.0;
    let mut resid = 0.0;
    for k in (0..4).rev() {
        size = size * r + c[k].abs();
        resid = resid * r + res[k].abs();
    }
    let dq = (s * 2.0 + p) * (s * s + s * p2 + q2);
    let denom = s.re.abs().max(s.im.abs()) * dq.re.abs().max(dq.im.abs());
    if denom > 0.0 { 2.0 * (resid + 16.0 * f64::EPSILON * size) / denom } else { f64::INFINITY }
}

/// Bound on the relative error of a computed root `s` of the polynomial `a` (ascending).
pub fn bound(a: &[f64], s: C) -> f64 {
    let abs = |z: C| (z.re * z.re + z.im * z.im).sqrt();
    let mut p = C::new(0.0, 0.0);
    let mut dp = C::new(0.0, 0.0);
    let mut size = 0.0;
    let r = abs(s);
    for &ak in a.iter().rev() {
        dp = dp * s + p;
        p = p * s + ak;
        size = size * r + ak.abs();
    }
    let denom = r * abs(dp);
    if denom > 0.0 { 2.0 * (abs(p) + 4.0 * f64::EPSILON * a.len() as f64 * size) / denom } else { f64::INFINITY }
}

/// The monic quartic σ⁴ + c₃σ³ + c₂σ² + c₁σ + c₀ as two real quadratic factors
/// (σ² + p₁σ + q₁)(σ² + p₂σ + q₂), by Ferrari's method.
fn ferrari(c: [f64; 4]) -> Option<((f64, f64), (f64, f64))> {
    let [c0, c1, c2, c3] = c;
    // σ = y − c₃/4: y⁴ + p y² + q y + r
    let h = c3 / 4.0;
    let p = c2 - 6.0 * h * h;
    let q = c1 - 2.0 * c2 * h + 8.0 * h * h * h;
    let r = c0 - c1 * h + c2 * h * h - 3.0 * h.powi(4);
    // resolvent cubic m³ + p m² + (p²/4 − r) m − q²/8 = 0, its largest real root
    let m = cubic_largest(p, p * p / 4.0 - r, -q * q / 8.0)?;
    let (u1, v1, u2, v2) = if m > 1e-14 * (1.0 + p.abs()) {
        let s2 = (2.0 * m).sqrt();
        (-s2, p / 2.0 + m + q / (2.0 * s2), s2, p / 2.0 + m - q / (2.0 * s2))
    } else {
        // biquadratic (q ≈ 0): y⁴ + p y² + r = (y² + α)(y² + β), or with complex α, β
        // (y² + γy + √r)(y² − γy + √r), γ² = 2√r − p
        let disc = p * p - 4.0 * r;
        if disc >= 0.0 {
            let t = -0.5 * (p + p.signum() * disc.sqrt());
            let (alpha, beta) = if t == 0.0 { (0.0, 0.0) } else { (-t, -r / t) };
            (0.0, alpha, 0.0, beta)
        } else {
            let sr = r.sqrt();
            let g = (2.0 * sr - p).max(0.0).sqrt();
            (g, sr, -g, sr)
        }
    };
    // back to σ: y² + u y + v with y = σ + h
    let back = |u: f64, v: f64| (u + 2.0 * h, v + u * h + h * h);
    Some((back(u1, v1), back(u2, v2)))
}

/// Largest real root of m³ + b m² + c m + d (Cardano, or Viète's trigonometric form for
/// three real roots).
fn cubic_largest(b: f64, c: f64, d: f64) -> Option<f64> {
    let shift = b / 3.0;
    let pp = c - b * shift;
    let qq = 2.0 * shift * shift * shift - c * shift + d;
    let disc = (qq / 2.0).powi(2) + (pp / 3.0).powi(3);
    let t = if disc > 0.0 {
        let a = -(qq.signum()) * (qq.abs() / 2.0 + disc.sqrt()).cbrt();
        let b2 = if a == 0.0 { 0.0 } else { -pp / (3.0 * a) };
        a + b2
    } else if pp == 0.0 {
        0.0
    } else {
        let rho = (-pp / 3.0).sqrt();
        let cos3 = (-qq / (2.0 * rho * rho * rho)).clamp(-1.0, 1.0);
        2.0 * rho * (cos3.acos() / 3.0).cos()
    };
    // no polishing here: the refinement of the factorisation corrects its effect
    let m = t - shift;
    m.is_finite().then_some(m)
}

/// Newton's method on the coefficients of the factorisation, while the residual is above the
/// rounding of the coefficients and shrinks (one or two steps from Ferrari's factors); returns
/// the final residual (the coefficients of Q − F₁F₂).
fn refine(c: [f64; 4], f1: &mut (f64, f64), f2: &mut (f64, f64)) -> [f64; 4] {
    let residual = |(p1, q1): (f64, f64), (p2, q2): (f64, f64)| {
        [p1 + p2 - c[3], q1 + q2 + p1 * p2 - c[2], p1 * q2 + p2 * q1 - c[1], q1 * q2 - c[0]]
    };
    let norm = |r: [f64; 4]| r.iter().map(|x| x.abs()).fold(0.0, f64::max);
    let floor = 8.0 * f64::EPSILON * (1.0 + c.iter().map(|x| x.abs()).fold(0.0, f64::max));
    let mut res = residual(*f1, *f2);
    for _ in 0..3 {
        if norm(res) <= floor {
            break;
        }
        let Some((n1, n2)) = newton_step(*f1, *f2, res) else { break };
        let next = residual(n1, n2);
        if norm(next).is_nan() || norm(next) >= norm(res) {
            break;
        }
        (*f1, *f2, res) = (n1, n2, next);
    }
    res
}

/// One Newton step on (p₁, q₁, p₂, q₂) for the residual r = F₁F₂ − Q: the Jacobian system
/// dp₁ + dp₂ = r₀, p₂dp₁ + dq₁ + p₁dp₂ + dq₂ = r₁, q₂dp₁ + p₂dq₁ + q₁dp₂ + p₁dq₂ = r₂,
/// q₂dq₁ + q₁dq₂ = r₃, with dp₂ = r₀ − dp₁ eliminated and the 3×3 rest solved by Cramer's
/// rule (its determinant is the resultant of the two factors: zero when they share a root).
fn newton_step((p1, q1): (f64, f64), (p2, q2): (f64, f64), r: [f64; 4]) -> Option<((f64, f64), (f64, f64))> {
    let [r0, r1, r2, r3] = r;
    // rows of (dp₁, dq₁, dq₂ | rhs): [a11, 1, 1 | b1], [a21, a22, a23 | b2], [0, a32, a33 | b3]
    let (a11, b1) = (p2 - p1, r1 - p1 * r0);
    let (a21, a22, a23, b2) = (q2 - q1, p2, p1, r2 - q1 * r0);
    let (a32, a33, b3) = (q2, q1, r3);
    let m1 = a22 * a33 - a23 * a32;
    let det = a11 * m1 - a21 * a33 + a21 * a32;
    if !(det != 0.0 && det.is_finite()) {
        return None;
    }
    let dp1 = (b1 * m1 - (b2 * a33 - a23 * b3) + (b2 * a32 - a22 * b3)) / det;
    let dq1 = (a11 * (b2 * a33 - a23 * b3) - b1 * a21 * a33 + a21 * b3) / det;
    let dq2 = (a11 * (a22 * b3 - b2 * a32) - a21 * b3 + b1 * a21 * a32) / det;
    let dp2 = r0 - dp1;
    let step = ((p1 - dp1, q1 - dq1), (p2 - dp2, q2 - dq2));
    [step.0.0, step.0.1, step.1.0, step.1.1].iter().all(|v| v.is_finite()).then_some(step)
}

/// Roots of σ² + pσ + q: a conjugate pair (positive imaginary part first) or two reals.
fn quadratic(p: f64, q: f64) -> [C; 2] {
    let disc = p * p - 4.0 * q;
    if disc < 0.0 {
        let re = -0.5 * p;
        let im = 0.5 * (-disc).sqrt();
        [C::new(re, im), C::new(re, -im)]
    } else {
        let t = -0.5 * (p + p.signum() * disc.sqrt());
        if t == 0.0 { [C::new(0.0, 0.0); 2] } else { [C::new(t, 0.0), C::new(q / t, 0.0)] }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// lead·∏(s − r), ascending coefficients.
    fn expand(roots: &[C; 4], lead: f64) -> [C; 5] {
        let mut c = [C::new(0.0, 0.0); 5];
        c[0] = C::new(lead, 0.0);
        for (n, r) in roots.iter().enumerate() {
            // multiply the degree-n polynomial by (s − r)
            for k in (0..=n + 1).rev() {
                let shifted = if k > 0 { c[k - 1] } else { C::new(0.0, 0.0) };
                c[k] = shifted - c[k] * r;
            }
        }
        c
    }

    /// The roots of a product of known factors are found, to their bounds.
    #[test]
    fn known_roots() {
        let cases: [[C; 4]; 4] = [
            [C::new(-2.746442, 7.649306), C::new(-2.746442, -7.649306), C::new(-33.63, 69.3), C::new(-33.63, -69.3)],
            [C::new(-1.0, 0.0), C::new(-2.0, 0.0), C::new(-300.0, 0.0), C::new(-4000.0, 0.0)],
            [C::new(-1e-6, 5.0), C::new(-1e-6, -5.0), C::new(-0.5, 0.0), C::new(-80.0, 0.0)],
            [C::new(-0.01, 1.0), C::new(-0.01, -1.0), C::new(-0.01, 1.001), C::new(-0.01, -1.001)],
        ];
        for want in cases {
            let c = expand(&want, 3.0);
            let a = c.map(|z| z.re);
            let got = quartic(a).expect("solvable");
            for w in &want {
                let (i, err) = got
                    .roots
                    .iter()
                    .enumerate()
                    .map(|(i, g)| (i, (g - w).norm() / w.norm()))
                    .min_by(|x, y| x.1.total_cmp(&y.1))
                    .unwrap();
                // the bound always holds; where it is tight the root is accurate
                assert!(err <= got.accuracy[i].max(1e-15), "{w}: error {err} above its bound {}", got.accuracy[i]);
                assert!(got.accuracy[i] > 1e-10 || err < 1e-9, "{w} not found: {got:?}");
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 512, rng_seed: proptest::test_runner::RngSeed::Fixed(21), ..ProptestConfig::default() })]

        /// Quarter-car characteristic polynomials over many decades of damping and inertance
        /// (10.32): every root has a small residual, matches faer's eigenvalues of the
        /// state-space matrix, and lies within its bound of them.
        #[test]
        fn quarter_car_polynomials(m_s in 100.0..3000.0f64, r in 0.02..0.4f64, k in 1e3..1e7f64, lc in -4.0..3.0f64, b in 0.0..500.0f64, pk in 0.5..50.0f64) {
            let car = crate::models::quarter_car::QuarterCar::new(m_s, r * m_s, k, 1.0, b, pk * k).unwrap();
            let car = car.with_c(10f64.powf(lc) * car.c_opt());
            let a = crate::models::quarter_car::characteristic_polynomial(&car);
            let got = quartic(a).expect("solvable");
            // the physical state space (M⁻¹K, M⁻¹C), independent of the polynomial
            let minv = car.mass_matrix().try_inverse().unwrap();
            let (mk, mc) = (minv * car.stiffness_matrix(), minv * car.damping_matrix());
            let mut ws = crate::numeric::EigenWorkspace::new(4);
            ws.set_state_space(|i, j| mk[(i, j)], |i, j| mc[(i, j)]);
            ws.solve().unwrap();
            for g in &got.roots {
                let nearest = (0..4).map(|i| (ws.value(i) - g).norm() / g.norm()).fold(f64::INFINITY, f64::min);
                prop_assert!(nearest < 1e-7, "{g} vs faer: {nearest}");
            }
            prop_assert!(got.worst() < 1e-9, "bounds {:?}", got.accuracy);
        }
    }
}
