//! Bounded minimisation of a function of one variable: Brent's method (golden section with
//! parabolic steps), as in Brent (1973), *Algorithms for Minimization without Derivatives*,
//! ch. 5, and scipy's `fminbound`. Deterministic, allocation-free, and robust to kinks (a
//! minimax objective such as a peak over a band is non-smooth at its optimum).

/// Result of a bounded minimisation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Minimum {
    /// Abscissa of the minimum.
    pub x: f64,
    /// Value there.
    pub value: f64,
}

const GOLDEN: f64 = 0.381_966_011_250_105_1; // (3 − √5) / 2

/// Minimises `f` on `[lo, hi]` to an absolute tolerance `xtol` on x (plus a relative
/// `1e-12·|x|`). `f` should be unimodal on the interval for the minimum to be global.
///
/// # Panics
/// If `lo > hi` or either bound is not finite.
#[allow(clippy::float_cmp)] // Brent's bookkeeping compares abscissae that are copies, exactly
pub fn brent(mut f: impl FnMut(f64) -> f64, lo: f64, hi: f64, xtol: f64) -> Minimum {
    assert!(lo.is_finite() && hi.is_finite() && lo <= hi, "invalid bracket [{lo}, {hi}]");
    let (mut a, mut b) = (lo, hi);
    let mut x = a + GOLDEN * (b - a);
    let (mut w, mut v) = (x, x);
    let mut fx = f(x);
    let (mut fw, mut fv) = (fx, fx);
    let (mut d, mut e) = (0.0f64, 0.0f64);
    for _ in 0..500 {
        let m = 0.5 * (a + b);
        let tol1 = 1e-12 * x.abs() + xtol / 3.0;
        let tol2 = 2.0 * tol1;
        if (x - m).abs() <= tol2 - 0.5 * (b - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol1 {
            // Try a parabola through x, w, v.
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            if p.abs() < (0.5 * q * e).abs() && p > q * (a - x) && p < q * (b - x) {
                e = d;
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = if m >= x { tol1 } else { -tol1 };
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= m { a - x } else { b - x };
            d = GOLDEN * e;
        }
        let u = if d.abs() >= tol1 { x + d } else { x + tol1.copysign(d) };
        let fu = f(u);
        if fu <= fx {
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            (v, fv, w, fw, x, fx) = (w, fw, x, fx, u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                (v, fv, w, fw) = (w, fw, u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    Minimum { x, value: fx }
}

/// Maximises `f` on `[lo, hi]`; see [`brent`].
pub fn brent_max(mut f: impl FnMut(f64) -> f64, lo: f64, hi: f64, xtol: f64) -> Minimum {
    let m = brent(|x| -f(x), lo, hi, xtol);
    Minimum { x: m.x, value: -m.value }
}

/// Minimises `f` over `[lo, hi]` (both > 0) in the variable ln x: a coarse scan of `n`
/// log-spaced points brackets the best one, then Brent refines between its neighbours.
/// Suited to damping coefficients and frequencies, which span decades.
///
/// # Panics
/// If `lo <= 0`, `hi < lo` or `n < 3`.
pub fn minimize_log_scan(mut f: impl FnMut(f64) -> f64, lo: f64, hi: f64, n: usize, rtol: f64) -> Minimum {
    assert!(lo > 0.0 && hi >= lo && n >= 3, "invalid log scan [{lo}, {hi}] with {n} points");
    let (ulo, uhi) = (lo.ln(), hi.ln());
    let step = (uhi - ulo) / (n - 1) as f64;
    let mut best = (0usize, f64::INFINITY);
    for i in 0..n {
        let value = f((ulo + step * i as f64).exp());
        if value < best.1 {
            best = (i, value);
        }
    }
    let a = ulo + step * best.0.saturating_sub(1) as f64;
    let b = (ulo + step * (best.0 + 1).min(n - 1) as f64).min(uhi);
    let m = brent(|u| f(u.exp()), a, b, rtol);
    Minimum { x: m.x.exp(), value: m.value }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn smooth_minimum() {
        let m = brent(|x| (x - 1.234).powi(2) + 3.0, -10.0, 10.0, 1e-12);
        // a smooth minimum resolves x only to about √ε
        assert_relative_eq!(m.x, 1.234, epsilon = 1e-7);
        assert_relative_eq!(m.value, 3.0, epsilon = 1e-15);
    }

    #[test]
    fn kinked_minimum() {
        let m = brent(|x| (x - 0.3).abs().max(0.5 * (0.3 - x)), 0.0, 1.0, 1e-12);
        assert_relative_eq!(m.x, 0.3, epsilon = 1e-9);
    }

    #[test]
    fn log_scan_over_decades() {
        let m = minimize_log_scan(|x| (x.ln() - 5000f64.ln()).powi(2), 1.0, 1e6, 25, 1e-12);
        assert_relative_eq!(m.x, 5000.0, max_relative = 1e-8);
        let top = brent_max(|x| -(x - 2.0).powi(2), 0.0, 3.0, 1e-12);
        assert_relative_eq!(top.x, 2.0, epsilon = 1e-8);
    }
}
