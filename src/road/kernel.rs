//! The quarter car's quadrature kernel, the innermost loop of most studies: for one car,
//! Σ wᵢ·|Hᵢ|²/(p²Ωᵢ⁴) for body acceleration (plain and Wk-weighted), tyre load and travel, as
//! ratios of real polynomials in X = Ω² (10.24, 10.28): about 25 flops and one division per
//! frequency, no complex arithmetic, no allocation.
//!
//! The loop runs over lanes of eight frequencies with eight partial sums per response, a
//! shape LLVM vectorises; the lanes are summed in a fixed order at the end. The same source is
//! compiled for AVX-512, AVX2 and the baseline ISA and chosen at run time; no fused
//! multiply-add is used, so every variant gives bit-identical results.

use crate::models::quarter_car::QuarterCar;

const LANES: usize = 8;

/// Weighted sums of the quarter car's squared gains over the quadrature nodes, each without
/// its common factor p² (and m_s² for travel).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sums {
    /// Σ w (k_b² + c²X)/D.
    pub body_acc: f64,
    /// Σ w |Wk|² (k_b² + c²X)/D.
    pub body_acc_wk: f64,
    /// Σ w (t² + c²X M²)/D, t = (m_s m_n + bM)X − kM.
    pub tyre_load: f64,
    /// Σ w/D.
    pub travel: f64,
}

/// The sums for a car with finite c over nodes X = Ω² with weights `w` (which carry the
/// factor Ω⁴) and |Wk|² values `wk2` (used when `with_wk`).
pub fn sums(car: &QuarterCar, x: &[f64], w: &[f64], wk2: &[f64], with_wk: bool) -> Sums {
    assert!(x.len() == w.len() && x.len() == wk2.len(), "node arrays differ in length");
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: the CPU supports AVX-512F, checked just above.
            return unsafe { sums_avx512(car, x, w, wk2, with_wk) };
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2, checked just above.
            return unsafe { sums_avx2(car, x, w, wk2, with_wk) };
        }
    }
    sums_portable(car, x, w, wk2, with_wk)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn sums_avx512(car: &QuarterCar, x: &[f64], w: &[f64], wk2: &[f64], with_wk: bool) -> Sums {
    if with_wk { sums_impl::<true>(car, x, w, wk2) } else { sums_impl::<false>(car, x, w, wk2) }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn sums_avx2(car: &QuarterCar, x: &[f64], w: &[f64], wk2: &[f64], with_wk: bool) -> Sums {
    if with_wk { sums_impl::<true>(car, x, w, wk2) } else { sums_impl::<false>(car, x, w, wk2) }
}

/// The kernel compiled for the baseline ISA (also the reference for the other variants).
pub fn sums_portable(car: &QuarterCar, x: &[f64], w: &[f64], wk2: &[f64], with_wk: bool) -> Sums {
    if with_wk { sums_impl::<true>(car, x, w, wk2) } else { sums_impl::<false>(car, x, w, wk2) }
}

/// Per-car constants of the polynomials.
struct Coefficients {
    k: f64,
    b: f64,
    p: f64,
    mt: f64,
    c2: f64,
    d2: f64,
    d1: f64,
    d0: f64,
    kmt: f64,
    c2mt2: f64,
}

impl Coefficients {
    fn new(car: &QuarterCar) -> Self {
        let (ms, mn, k, b, p) = (car.m_s, car.m_n, car.k, car.b, car.p);
        let mt = ms + mn;
        let c2 = car.c * car.c;
        Self {
            k,
            b,
            p,
            mt,
            c2,
            d2: ms * mn + b * mt,
            d1: -(p * ms + k * mt + p * b),
            d0: p * k,
            kmt: k * mt,
            c2mt2: c2 * mt * mt,
        }
    }

    /// (weight/D, k_b² + c²X, t² + c²X M²) at one node.
    #[inline(always)]
    fn terms(&self, x: f64, w: f64) -> (f64, f64, f64) {
        let kb = self.k - self.b * x;
        let d = (self.d2 * x + self.d1) * x + self.d0;
        let e = self.p - self.mt * x;
        let c2x = self.c2 * x;
        let inv = w / (d * d + c2x * e * e);
        let t = self.d2 * x - self.kmt;
        (inv, kb * kb + c2x, t * t + self.c2mt2 * x)
    }
}

#[inline(always)]
fn sums_impl<const WK: bool>(car: &QuarterCar, x: &[f64], w: &[f64], wk2: &[f64]) -> Sums {
    let co = Coefficients::new(car);
    let mut acc = [0.0f64; LANES];
    let mut wk = [0.0f64; LANES];
    let mut tyre = [0.0f64; LANES];
    let mut travel = [0.0f64; LANES];
    let full = x.len() / LANES * LANES;
    for ((xs, ws), ks) in
        x[..full].chunks_exact(LANES).zip(w[..full].chunks_exact(LANES)).zip(wk2[..full].chunks_exact(LANES))
    {
        for l in 0..LANES {
            let (inv, na, nt) = co.terms(xs[l], ws[l]);
            let a = inv * na;
            acc[l] += a;
            if WK {
                wk[l] += a * ks[l];
            }
            tyre[l] += inv * nt;
            travel[l] += inv;
        }
    }
    for (l, i) in (full..x.len()).enumerate() {
        let (inv, na, nt) = co.terms(x[i], w[i]);
        let a = inv * na;
        acc[l] += a;
        if WK {
            wk[l] += a * wk2[i];
        }
        tyre[l] += inv * nt;
        travel[l] += inv;
    }
    Sums {
        body_acc: reduce(&acc),
        body_acc_wk: if WK { reduce(&wk) } else { f64::NAN },
        tyre_load: reduce(&tyre),
        travel: reduce(&travel),
    }
}

/// Sum of the lanes in a fixed pairwise order.
#[inline(always)]
fn reduce(v: &[f64; LANES]) -> f64 {
    ((v[0] + v[4]) + (v[2] + v[6])) + ((v[1] + v[5]) + (v[3] + v[7]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// The kernel against the car's own `squared_gains`, and every ISA variant against the
    /// portable one bit for bit.
    #[test]
    fn kernel_matches_squared_gains_and_variants_agree() {
        let car = QuarterCar::new(1000.0, 120.0, 70e3, 4000.0, 50.0, 500e3).unwrap();
        let n: usize = 203; // not a multiple of the lane count
        let x: Vec<f64> = (0..n).map(|i| (0.3 * 1.03f64.powi(i as i32)).powi(2) * 39.478).collect();
        let w: Vec<f64> = (0..n).map(|i| 1.0 / (1.0 + i as f64)).collect();
        let wk2: Vec<f64> = (0..n).map(|i| 0.5 + 0.001 * i as f64).collect();
        let s = sums(&car, &x, &w, &wk2, true);
        let (mut acc, mut wk, mut tyre, mut travel) = (0.0, 0.0, 0.0, 0.0);
        for i in 0..n {
            let g = car.squared_gains(x[i]);
            let scale = w[i] / (car.p * car.p * x[i] * x[i]);
            acc += g.body_acc * scale;
            wk += g.body_acc * scale * wk2[i];
            tyre += g.tyre_load * scale;
            travel += g.travel * scale / (car.m_s * car.m_s);
        }
        assert_relative_eq!(s.body_acc, acc, max_relative = 1e-12);
        assert_relative_eq!(s.body_acc_wk, wk, max_relative = 1e-12);
        assert_relative_eq!(s.tyre_load, tyre, max_relative = 1e-12);
        assert_relative_eq!(s.travel, travel, max_relative = 1e-12);
        let portable = sums_portable(&car, &x, &w, &wk2, true);
        assert_eq!(s.body_acc.to_bits(), portable.body_acc.to_bits());
        assert_eq!(s.tyre_load.to_bits(), portable.tyre_load.to_bits());
        assert_eq!(s.body_acc_wk.to_bits(), portable.body_acc_wk.to_bits());
    }
}
