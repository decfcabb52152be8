//! Real polynomials in ascending powers, `c[0] + c[1] x + c[2] x² + …`, with value and
//! derivative evaluated together (Horner), and the roots of a quadratic computed without
//! cancellation.

/// Value and first derivative of `Σ c[i] xⁱ` at `x` (Horner's scheme).
pub fn eval_with_derivative(c: &[f64], x: f64) -> (f64, f64) {
    let mut value = 0.0;
    let mut slope = 0.0;
    for &ci in c.iter().rev() {
        slope = slope * x + value;
        value = value * x + ci;
    }
    (value, slope)
}

/// Value of `Σ c[i] xⁱ` at `x`.
pub fn eval(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &ci| acc * x + ci)
}

/// Product of two polynomials, written into `out` (length `a.len() + b.len() - 1`).
///
/// # Panics
/// If `out` has the wrong length.
pub fn mul_into(a: &[f64], b: &[f64], out: &mut [f64]) {
    assert_eq!(out.len(), a.len() + b.len() - 1, "product length");
    out.fill(0.0);
    for (i, &ai) in a.iter().enumerate() {
        for (j, &bj) in b.iter().enumerate() {
            out[i + j] += ai * bj;
        }
    }
}

/// Capacity of [`Poly`] in coefficients (degree 23), well above what a layout reaches: each of
/// its at most six springs and inerters raises the degrees by one at most, so its dynamic
/// stiffness has degree ≤ 7 and the car's characteristic polynomial ≤ 11.
pub const POLY_CAP: usize = 24;

/// A real polynomial in ascending powers with a fixed capacity, `Copy`, so that the
/// polynomials of a suspension layout are built per point without allocating.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Poly {
    c: [f64; POLY_CAP],
    len: usize,
}

impl Poly {
    /// The polynomial with these coefficients.
    ///
    /// # Panics
    /// With more than [`POLY_CAP`] coefficients (a layout cannot produce them).
    pub fn new(coeffs: &[f64]) -> Self {
        assert!(coeffs.len() <= POLY_CAP, "polynomial of degree {} above the capacity", coeffs.len() - 1);
        let mut c = [0.0; POLY_CAP];
        c[..coeffs.len()].copy_from_slice(coeffs);
        Self { c, len: coeffs.len() }
    }

    /// The coefficients, ascending.
    pub fn coeffs(&self) -> &[f64] {
        &self.c[..self.len]
    }

    /// The product.
    pub fn mul(&self, other: &Poly) -> Poly {
        let mut out = Poly { c: [0.0; POLY_CAP], len: self.len + other.len - 1 };
        assert!(out.len <= POLY_CAP, "product of degree {} above the capacity", out.len - 1);
        mul_into(self.coeffs(), other.coeffs(), &mut out.c[..out.len]);
        out
    }

    /// The sum.
    pub fn add(&self, other: &Poly) -> Poly {
        let mut out = Poly { c: [0.0; POLY_CAP], len: self.len.max(other.len) };
        for (o, (a, b)) in out.c.iter_mut().zip(self.c.iter().zip(&other.c)) {
            *o = a + b;
        }
        out
    }

    /// The coefficients from `j` on (the polynomial divided by s^j), with zero leading
    /// coefficients trimmed; at least one coefficient is kept.
    pub fn shifted_trimmed(&self, j: usize) -> Poly {
        let mut p = Poly::new(&self.coeffs()[j.min(self.len)..]);
        while p.len > 1 && p.c[p.len - 1] == 0.0 {
            p.len -= 1;
        }
        if p.len == 0 {
            p.len = 1;
        }
        p
    }
}

/// Real roots of `a x² + b x + c = 0`, ascending, computed in the form that avoids
/// cancellation (the small root from the product of the roots). `None` when the roots are
/// complex or `a == 0 && b == 0`.
pub fn quadratic_roots(a: f64, b: f64, c: f64) -> Option<(f64, f64)> {
    if a == 0.0 {
        return (b != 0.0).then(|| {
            let r = -c / b;
            (r, r)
        });
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return None;
    }
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    let (r1, r2) = if q == 0.0 { (0.0, 0.0) } else { (q / a, c / q) };
    Some(if r1 <= r2 { (r1, r2) } else { (r2, r1) })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn horner_value_and_slope() {
        // 1 + 2x + 3x², at x = 2: 17, slope 2 + 6x = 14
        let (v, d) = eval_with_derivative(&[1.0, 2.0, 3.0], 2.0);
        assert_relative_eq!(v, 17.0);
        assert_relative_eq!(d, 14.0);
        assert_relative_eq!(eval(&[1.0, 2.0, 3.0], 2.0), 17.0);
    }

    #[test]
    fn quadratic_small_root_is_accurate() {
        // (x - 1e-9)(x - 1e9) = x² - (1e9 + 1e-9) x + 1
        let (r1, r2) = quadratic_roots(1.0, -(1e9 + 1e-9), 1.0).unwrap();
        assert_relative_eq!(r1, 1e-9, max_relative = 1e-12);
        assert_relative_eq!(r2, 1e9, max_relative = 1e-12);
        assert!(quadratic_roots(1.0, 0.0, 1.0).is_none());
    }

    #[test]
    fn product() {
        let mut out = [0.0; 3];
        mul_into(&[1.0, 1.0], &[-1.0, 1.0], &mut out);
        for (got, want) in out.iter().zip([-1.0, 0.0, 1.0]) {
            assert_relative_eq!(*got, want);
        }
    }

    #[test]
    fn fixed_capacity_polynomials() {
        let (a, b) = (Poly::new(&[1.0, 2.0]), Poly::new(&[0.0, 0.0, 3.0]));
        assert_eq!(a.mul(&b).coeffs(), [0.0, 0.0, 3.0, 6.0]);
        assert_eq!(a.add(&b).coeffs(), [1.0, 2.0, 3.0]);
        assert_eq!(a.mul(&b).shifted_trimmed(2).coeffs(), [3.0, 6.0]);
        assert_eq!(Poly::new(&[0.0, 0.0]).shifted_trimmed(1).coeffs(), [0.0]);
        assert_eq!(Poly::new(&[5.0, 0.0, 0.0]).shifted_trimmed(0).coeffs(), [5.0]);
    }
}
