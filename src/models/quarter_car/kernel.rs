//! The quarter car's quadrature kernel, the innermost loop of most studies: for one car,
//! Σ wᵢ·|Hᵢ|²/(p²Ωᵢ⁴) for body acceleration (plain and Wk-weighted), tyre load and travel, as
//! ratios of real polynomials in X = Ω² (10.24, 10.28): about 25 flops and one division per
//! frequency, no complex arithmetic, no allocation.
//!
//! The loop runs over lanes of eight frequencies with eight partial sums per response, summed
//! in a fixed order at the end. The lanes are one AVX-512 register, two AVX2 registers or a
//! plain array (chosen at run time from the CPU); each performs the same IEEE operations in the
//! same order, without fused multiply-add, so every variant gives bit-identical results.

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
    use x86::Avx512;
    if with_wk { sums_impl::<Avx512, true>(car, x, w, wk2) } else { sums_impl::<Avx512, false>(car, x, w, wk2) }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn sums_avx2(car: &QuarterCar, x: &[f64], w: &[f64], wk2: &[f64], with_wk: bool) -> Sums {
    use x86::Avx2;
    if with_wk { sums_impl::<Avx2, true>(car, x, w, wk2) } else { sums_impl::<Avx2, false>(car, x, w, wk2) }
}

/// The kernel on plain arrays (any ISA; the reference for the other variants).
pub fn sums_portable(car: &QuarterCar, x: &[f64], w: &[f64], wk2: &[f64], with_wk: bool) -> Sums {
    if with_wk { sums_impl::<Portable, true>(car, x, w, wk2) } else { sums_impl::<Portable, false>(car, x, w, wk2) }
}

/// The AVX2 variant, for the test that every variant gives the same bits.
#[cfg(all(test, target_arch = "x86_64"))]
fn sums_avx2_checked(car: &QuarterCar, x: &[f64], w: &[f64], wk2: &[f64], with_wk: bool) -> Option<Sums> {
    // SAFETY: AVX2 is checked first.
    std::arch::is_x86_feature_detected!("avx2").then(|| unsafe { sums_avx2(car, x, w, wk2, with_wk) })
}

/// Eight f64 lanes with the arithmetic the kernel needs. Every implementation performs the
/// same IEEE operations lane by lane in the same order (no fused multiply-add), so all of
/// them give the same bits.
trait Lanes: Copy {
    fn splat(v: f64) -> Self;
    /// Loads eight values from the start of `s`.
    fn load(s: &[f64]) -> Self;
    fn add(self, o: Self) -> Self;
    fn sub(self, o: Self) -> Self;
    fn mul(self, o: Self) -> Self;
    fn div(self, o: Self) -> Self;
    /// Sum of the lanes in a fixed pairwise order.
    fn sum(self) -> f64;
}

/// Portable lanes: a plain array.
#[derive(Clone, Copy)]
struct Portable([f64; LANES]);

impl Portable {
    #[inline(always)]
    fn zip(self, o: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let mut r = self.0;
        for (a, b) in r.iter_mut().zip(o.0) {
            *a = f(*a, b);
        }
        Portable(r)
    }
}

/// The lane sum shared by every implementation: ((0+4)+(2+6)) + ((1+5)+(3+7)).
#[inline(always)]
fn pairwise(v: [f64; LANES]) -> f64 {
    ((v[0] + v[4]) + (v[2] + v[6])) + ((v[1] + v[5]) + (v[3] + v[7]))
}

impl Lanes for Portable {
    #[inline(always)]
    fn splat(v: f64) -> Self {
        Portable([v; LANES])
    }
    #[inline(always)]
    fn load(s: &[f64]) -> Self {
        let mut a = [0.0; LANES];
        a.copy_from_slice(&s[..LANES]);
        Portable(a)
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        self.zip(o, |a, b| a + b)
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        self.zip(o, |a, b| a - b)
    }
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        self.zip(o, |a, b| a * b)
    }
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        self.zip(o, |a, b| a / b)
    }
    #[inline(always)]
    fn sum(self) -> f64 {
        pairwise(self.0)
    }
}

#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::{LANES, Lanes, pairwise};
    use std::arch::x86_64::*;

    /// One AVX-512 register.
    #[derive(Clone, Copy)]
    pub(super) struct Avx512(__m512d);

    // SAFETY (all methods): only called from functions compiled with AVX-512F enabled, which
    // `sums` reaches only after checking that the CPU has it; loads are unaligned and read
    // exactly eight values from a slice asserted to hold them.
    impl Lanes for Avx512 {
        #[inline(always)]
        fn splat(v: f64) -> Self {
            Avx512(unsafe { _mm512_set1_pd(v) })
        }
        #[inline(always)]
        fn load(s: &[f64]) -> Self {
            assert!(s.len() >= LANES);
            Avx512(unsafe { _mm512_loadu_pd(s.as_ptr()) })
        }
        #[inline(always)]
        fn add(self, o: Self) -> Self {
            Avx512(unsafe { _mm512_add_pd(self.0, o.0) })
        }
        #[inline(always)]
        fn sub(self, o: Self) -> Self {
            Avx512(unsafe { _mm512_sub_pd(self.0, o.0) })
        }
        #[inline(always)]
        fn mul(self, o: Self) -> Self {
            Avx512(unsafe { _mm512_mul_pd(self.0, o.0) })
        }
        #[inline(always)]
        fn div(self, o: Self) -> Self {
            Avx512(unsafe { _mm512_div_pd(self.0, o.0) })
        }
        #[inline(always)]
        fn sum(self) -> f64 {
            let mut v = [0.0; LANES];
            unsafe { _mm512_storeu_pd(v.as_mut_ptr(), self.0) };
            pairwise(v)
        }
    }

    /// Two AVX2 registers, lanes 0–3 and 4–7.
    #[derive(Clone, Copy)]
    pub(super) struct Avx2(__m256d, __m256d);

    // SAFETY: as for `Avx512`, with AVX2 checked by `sums`.
    impl Lanes for Avx2 {
        #[inline(always)]
        fn splat(v: f64) -> Self {
            unsafe { Avx2(_mm256_set1_pd(v), _mm256_set1_pd(v)) }
        }
        #[inline(always)]
        fn load(s: &[f64]) -> Self {
            assert!(s.len() >= LANES);
            unsafe { Avx2(_mm256_loadu_pd(s.as_ptr()), _mm256_loadu_pd(s.as_ptr().add(4))) }
        }
        #[inline(always)]
        fn add(self, o: Self) -> Self {
            unsafe { Avx2(_mm256_add_pd(self.0, o.0), _mm256_add_pd(self.1, o.1)) }
        }
        #[inline(always)]
        fn sub(self, o: Self) -> Self {
            unsafe { Avx2(_mm256_sub_pd(self.0, o.0), _mm256_sub_pd(self.1, o.1)) }
        }
        #[inline(always)]
        fn mul(self, o: Self) -> Self {
            unsafe { Avx2(_mm256_mul_pd(self.0, o.0), _mm256_mul_pd(self.1, o.1)) }
        }
        #[inline(always)]
        fn div(self, o: Self) -> Self {
            unsafe { Avx2(_mm256_div_pd(self.0, o.0), _mm256_div_pd(self.1, o.1)) }
        }
        #[inline(always)]
        fn sum(self) -> f64 {
            let mut v = [0.0; LANES];
            unsafe {
                _mm256_storeu_pd(v.as_mut_ptr(), self.0);
                _mm256_storeu_pd(v.as_mut_ptr().add(4), self.1);
            }
            pairwise(v)
        }
    }
}

/// Per-car constants of the polynomials, splatted over the lanes.
struct Coefficients<V> {
    k: V,
    b: V,
    p: V,
    mt: V,
    c2: V,
    d2: V,
    d1: V,
    d0: V,
    kmt: V,
    c2mt2: V,
}

impl<V: Lanes> Coefficients<V> {
    #[inline(always)]
    fn new(car: &QuarterCar) -> Self {
        let (ms, mn, k, b, p) = (car.m_s, car.m_n, car.k, car.b, car.p);
        let mt = ms + mn;
        let c2 = car.c * car.c;
        Self {
            k: V::splat(k),
            b: V::splat(b),
            p: V::splat(p),
            mt: V::splat(mt),
            c2: V::splat(c2),
            d2: V::splat(ms * mn + b * mt),
            d1: V::splat(-(p * ms + k * mt + p * b)),
            d0: V::splat(p * k),
            kmt: V::splat(k * mt),
            c2mt2: V::splat(c2 * mt * mt),
        }
    }

    /// (weight/D, k_b² + c²X, t² + c²X M²) at eight nodes.
    #[inline(always)]
    fn terms(&self, x: V, w: V) -> (V, V, V) {
        let kb = self.k.sub(self.b.mul(x));
        let d = self.d2.mul(x).add(self.d1).mul(x).add(self.d0);
        let e = self.p.sub(self.mt.mul(x));
        let c2x = self.c2.mul(x);
        let inv = w.div(d.mul(d).add(c2x.mul(e).mul(e)));
        let t = self.d2.mul(x).sub(self.kmt);
        (inv, kb.mul(kb).add(c2x), t.mul(t).add(self.c2mt2.mul(x)))
    }
}

/// The four running sums.
struct Accumulators<V> {
    acc: V,
    wk: V,
    tyre: V,
    travel: V,
}

impl<V: Lanes> Accumulators<V> {
    #[inline(always)]
    fn add<const WK: bool>(&mut self, co: &Coefficients<V>, x: V, w: V, wk2: V) {
        let (inv, na, nt) = co.terms(x, w);
        let a = inv.mul(na);
        self.acc = self.acc.add(a);
        if WK {
            self.wk = self.wk.add(a.mul(wk2));
        }
        self.tyre = self.tyre.add(inv.mul(nt));
        self.travel = self.travel.add(inv);
    }
}

#[inline(always)]
fn sums_impl<V: Lanes, const WK: bool>(car: &QuarterCar, x: &[f64], w: &[f64], wk2: &[f64]) -> Sums {
    let co = Coefficients::<V>::new(car);
    let zero = V::splat(0.0);
    let mut sums = Accumulators { acc: zero, wk: zero, tyre: zero, travel: zero };
    let full = x.len() / LANES * LANES;
    for i in (0..full).step_by(LANES) {
        sums.add::<WK>(&co, V::load(&x[i..]), V::load(&w[i..]), V::load(&wk2[i..]));
    }
    if full < x.len() {
        // The tail padded with zero weights at a node that exists (a finite integrand).
        let pad = |s: &[f64], fill: f64| {
            let mut a = [fill; LANES];
            a[..s.len() - full].copy_from_slice(&s[full..]);
            V::load(&a)
        };
        sums.add::<WK>(&co, pad(x, x[x.len() - 1]), pad(w, 0.0), pad(wk2, 0.0));
    }
    Sums {
        body_acc: sums.acc.sum(),
        body_acc_wk: if WK { sums.wk.sum() } else { f64::NAN },
        tyre_load: sums.tyre.sum(),
        travel: sums.travel.sum(),
    }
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
        let bits = |s: &Sums| [s.body_acc, s.body_acc_wk, s.tyre_load, s.travel].map(f64::to_bits);
        assert_eq!(bits(&s), bits(&portable));
        #[cfg(target_arch = "x86_64")]
        if let Some(avx2) = sums_avx2_checked(&car, &x, &w, &wk2, true) {
            assert_eq!(bits(&avx2), bits(&portable));
        }
    }
}
